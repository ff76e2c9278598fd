//! Decoding off the main thread: a [`FrameStream`] owns a decoder thread that reads the frames
//! it is asked for, newest wish first, and sends them back; the stream keeps the frames around
//! the play head and hands emptied buffers back to the decoder, so that steady playback
//! allocates nothing.

use super::{FrameInfo, Trajectory, TrajectoryError};
use glam::Vec3;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, Sender, TryRecvError, channel};
use std::thread::JoinHandle;

/// A frame the decoder read.
pub struct Decoded {
    /// Its index, from 0.
    pub index: usize,
    /// Atom positions, Å.
    pub positions: Vec<Vec3>,
    /// Its time and step.
    pub info: FrameInfo,
}

/// A trajectory read on a decoder thread, ahead of where it is wanted.
pub struct FrameStream {
    /// The file.
    pub path: PathBuf,
    /// Frames in the file.
    pub frame_count: usize,
    /// Atoms per frame.
    pub atom_count: usize,
    /// What the reader tolerated.
    pub warnings: Vec<String>,
    wishes: Sender<Vec<usize>>,
    recycle: Sender<Vec<Vec3>>,
    decoded: Receiver<(usize, Result<Decoded, TrajectoryError>)>,
    frames: HashMap<usize, Decoded>,
    /// Asked for and not yet back.
    pending: Vec<usize>,
    failed: HashMap<usize, TrajectoryError>,
    decoder: Option<JoinHandle<()>>,
}

impl FrameStream {
    /// Starts the decoder thread over this trajectory.
    pub fn new(trajectory: Trajectory) -> Self {
        let Trajectory { mut source, path, warnings } = trajectory;
        let (frame_count, atom_count) = (source.frame_count(), source.atom_count());
        let (wishes, wished) = channel::<Vec<usize>>();
        let (recycle, recycled) = channel::<Vec<Vec3>>();
        let (send, decoded) = channel();
        let decoder = std::thread::Builder::new()
            .name("molfocus trajectory decoder".into())
            .spawn(move || {
                let mut queue: Vec<usize> = Vec::new();
                let mut spare: Vec<Vec<Vec3>> = Vec::new();
                loop {
                    if queue.is_empty() {
                        match wished.recv() {
                            Ok(wish) => queue = wish,
                            Err(_) => return,
                        }
                    }
                    loop {
                        match wished.try_recv() {
                            Ok(wish) => queue = wish,
                            Err(TryRecvError::Empty) => break,
                            Err(TryRecvError::Disconnected) => return,
                        }
                    }
                    spare.extend(recycled.try_iter());
                    if queue.is_empty() {
                        continue;
                    }
                    let index = queue.remove(0);
                    let mut positions = spare.pop().unwrap_or_default();
                    let result =
                        source.read_frame(index, &mut positions).map(|info| Decoded { index, positions, info });
                    if send.send((index, result)).is_err() {
                        return;
                    }
                }
            })
            .expect("the decoder thread starts");
        Self {
            path,
            frame_count,
            atom_count,
            warnings,
            wishes,
            recycle,
            decoded,
            frames: HashMap::new(),
            pending: Vec::new(),
            failed: HashMap::new(),
            decoder: Some(decoder),
        }
    }

    /// Asks for these frames, most urgent first; frames held but no longer wanted are let go.
    pub fn want(&mut self, wanted: &[usize]) {
        // Called every frame: nothing is allocated unless the wish changed.
        let recycle = &self.recycle;
        self.frames.retain(|index, frame| {
            let keep = wanted.contains(index);
            if !keep {
                let _ = recycle.send(std::mem::take(&mut frame.positions));
            }
            keep
        });
        let (frames, failed, count) = (&self.frames, &self.failed, self.frame_count);
        let missing =
            || wanted.iter().copied().filter(move |i| *i < count && !frames.contains_key(i) && !failed.contains_key(i));
        if !missing().eq(self.pending.iter().copied()) {
            self.pending = missing().collect();
            let _ = self.wishes.send(self.pending.clone());
        }
    }

    /// Takes in what the decoder finished. Returns the errors of frames that failed since the
    /// last call (each frame fails once; it is not asked for again).
    pub fn receive(&mut self) -> Vec<TrajectoryError> {
        let arrived: Vec<_> = self.decoded.try_iter().collect();
        arrived.into_iter().filter_map(|(index, result)| self.take_in(index, result)).collect()
    }

    fn take_in(&mut self, index: usize, result: Result<Decoded, TrajectoryError>) -> Option<TrajectoryError> {
        self.pending.retain(|&i| i != index);
        match result {
            Ok(frame) => {
                if let Some(old) = self.frames.insert(index, frame) {
                    let _ = self.recycle.send(old.positions);
                }
                None
            }
            Err(error) => {
                self.failed.insert(index, error.clone());
                Some(error)
            }
        }
    }

    /// Frame `index`, if decoded and still kept.
    pub fn get(&self, index: usize) -> Option<&Decoded> {
        self.frames.get(&index)
    }

    /// Why frame `index` could not be read, if it failed.
    pub fn failed(&self, index: usize) -> Option<&TrajectoryError> {
        self.failed.get(&index)
    }

    /// Waits (up to `timeout`) until frame `index` is decoded or has failed: for headless renders
    /// and tests, which must not race the decoder.
    pub fn wait_for(&mut self, index: usize, timeout: std::time::Duration) -> Result<&Decoded, TrajectoryError> {
        let start = std::time::Instant::now();
        let mut wanted: Vec<usize> = self.frames.keys().copied().collect();
        wanted.insert(0, index);
        self.want(&wanted);
        while !self.frames.contains_key(&index) {
            if let Some(error) = self.failed.get(&index) {
                return Err(error.clone());
            }
            if start.elapsed() > timeout {
                return Err(TrajectoryError::frame(&self.path, index, "the decoder did not deliver the frame in time"));
            }
            if let Ok((i, result)) = self.decoded.recv_timeout(std::time::Duration::from_millis(50)) {
                self.take_in(i, result);
            }
        }
        Ok(&self.frames[&index])
    }
}

impl Drop for FrameStream {
    fn drop(&mut self) {
        // Closing the wish channel stops the decoder after its current frame.
        let (closed, _) = channel();
        self.wishes = closed;
        if let Some(decoder) = self.decoder.take() {
            let _ = decoder.join();
        }
    }
}

/// Opens (and indexes) a trajectory on a thread of its own, by `open`: a big file does not
/// freeze the window while its frame index is built.
pub fn open_in_background(
    open: impl FnOnce() -> Result<Trajectory, TrajectoryError> + Send + 'static,
) -> Receiver<Result<FrameStream, TrajectoryError>> {
    let (send, receive) = channel();
    std::thread::spawn(move || {
        let _ = send.send(open().map(FrameStream::new));
    });
    receive
}
