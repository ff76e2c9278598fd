//! Trajectories as plain Rust: frames of atom positions (Å) read one at a time, by index,
//! from XTC (through `molly`), DCD (CHARMM and NAMD/X-PLOR, either endianness, with or without
//! unit cells), multi-model PDB and multi-frame GRO files. Opening builds a frame index, so
//! any frame is one seek away; a whole trajectory is never in memory. [`FrameStream`] decodes
//! on its own thread and prefetches ahead of the play head.

pub mod dcd;
mod stream;
mod text;
mod xtc;

pub use stream::{Decoded, FrameStream, open_in_background};

use crate::compression::{self, Sniffed, Spooled};
use crate::structure::UnitCell;
use glam::Vec3;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// What a trajectory is read from: a file, or bytes in memory (`std::io::Cursor`, for tests and
/// fuzzing without temporary files).
pub trait Input: Read + Seek + Send + 'static {}
impl<T: Read + Seek + Send + 'static> Input for T {}

/// The length of an input, leaving it at its start.
fn input_len(input: &mut impl Input) -> std::io::Result<u64> {
    let len = input.seek(SeekFrom::End(0))?;
    input.seek(SeekFrom::Start(0))?;
    Ok(len)
}

/// What a frame says about itself besides positions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameInfo {
    /// Simulation time, ps, where the format records it.
    pub time_ps: Option<f32>,
    /// Integration step, where the format records it.
    pub step: Option<u64>,
    /// The periodic box, where the frame states one.
    pub cell: Option<UnitCell>,
}

/// A trajectory file opened for random access.
pub trait FrameSource: Send {
    /// Atoms per frame.
    fn atom_count(&self) -> usize;
    /// Frames in the file.
    fn frame_count(&self) -> usize;
    /// Reads frame `index` (0-based) into `out`, resized to [`FrameSource::atom_count`], in Å.
    fn read_frame(&mut self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError>;
}

/// Why a trajectory (or one of its frames) could not be read; names the file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    /// A problem with the file as a whole.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// 1-based frame number in the message, as users count.
    #[error("{path}: frame {}: {message}", frame + 1)]
    Frame {
        /// The file.
        path: PathBuf,
        /// The frame, from 0.
        frame: usize,
        /// What is wrong.
        message: String,
    },
}

impl TrajectoryError {
    /// A problem with the file as a whole.
    pub fn file(path: &Path, message: impl Into<String>) -> Self {
        Self::File { path: path.to_path_buf(), message: message.into() }
    }

    /// A problem with frame `frame` (0-based).
    pub fn frame(path: &Path, frame: usize, message: impl Into<String>) -> Self {
        Self::Frame { path: path.to_path_buf(), frame, message: message.into() }
    }

    /// Frame `frame` (0-based) asked for of a file with `frame_count` frames.
    pub fn out_of_range(path: &Path, frame: usize, frame_count: usize) -> Self {
        Self::frame(path, frame, format!("out of range: the file holds {frame_count} frames"))
    }
}

/// An opened trajectory and what the reader tolerated (a truncated last frame, a header that
/// disagrees with the file size).
pub struct Trajectory {
    /// The reader.
    pub source: Box<dyn FrameSource>,
    /// The file.
    pub path: PathBuf,
    /// What the reader tolerated.
    pub warnings: Vec<String>,
}

impl std::fmt::Debug for Trajectory {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Trajectory")
            .field("path", &self.path)
            .field("frames", &self.source.frame_count())
            .field("atoms", &self.source.atom_count())
            .finish()
    }
}

/// The trajectory formats, by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrajectoryFormat {
    /// GROMACS XTC (compressed).
    Xtc,
    /// CHARMM/NAMD/X-PLOR DCD.
    Dcd,
    /// The models of a multi-model PDB file.
    PdbModels,
    /// The frames of a multi-frame GRO file.
    GroFrames,
}

impl TrajectoryFormat {
    /// The format a file's extension names.
    pub fn of(path: &Path) -> Option<Self> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "xtc" => Some(Self::Xtc),
            "dcd" => Some(Self::Dcd),
            "pdb" | "ent" => Some(Self::PdbModels),
            "gro" => Some(Self::GroFrames),
            _ => None,
        }
    }
}

/// Opens a trajectory for a topology of `topology_atoms` atoms. An atom-count mismatch is an
/// error with both numbers; a file without a single whole frame is an error.
pub fn open(path: &Path, topology_atoms: usize) -> Result<Trajectory, TrajectoryError> {
    let file = std::fs::File::open(path).map_err(|e| TrajectoryError::file(path, format!("cannot open: {e}")))?;
    open_input(path, file, topology_atoms)
}

/// [`open`] on any input; `path` names it in messages and its extension (less a compression
/// one) picks the reader. A compressed input (gzip, bzip2, xz, zstd: told by its first bytes) is
/// undone into a spool first, within the structure readers' bounds, since frames are read by
/// seeking.
pub fn open_input(path: &Path, mut input: impl Input, topology_atoms: usize) -> Result<Trajectory, TrajectoryError> {
    let name = path.to_string_lossy();
    let format = Path::new(compression::strip_extension(&name));
    let format = TrajectoryFormat::of(format).ok_or_else(|| {
        TrajectoryError::file(
            path,
            "unknown trajectory type; molfocus reads .xtc, .dcd, multi-model .pdb and .gro, optionally compressed (.gz, .bz2, .xz, .zst)",
        )
    })?;
    let io_error = |e: std::io::Error| TrajectoryError::file(path, format!("cannot read: {e}"));
    let mut head = Vec::with_capacity(compression::SNIFF_BYTES);
    (&mut input).take(compression::SNIFF_BYTES as u64).read_to_end(&mut head).map_err(io_error)?;
    input.seek(SeekFrom::Start(0)).map_err(io_error)?;
    match compression::sniff(&head) {
        Sniffed::Plain => open_format(path, format, input, topology_atoms),
        Sniffed::Compressed(codec) => {
            let spool = Spooled::decompress(codec, input).map_err(|e| TrajectoryError::file(path, e.to_string()))?;
            open_format(path, format, spool, topology_atoms)
        }
        Sniffed::Tar => Err(TrajectoryError::file(path, "a tar archive: unpack it first")),
        Sniffed::Unsupported(what) => Err(TrajectoryError::file(path, compression::not_read(what))),
    }
}

/// Opens `input` as `format`, checking it against the topology.
fn open_format(
    path: &Path,
    format: TrajectoryFormat,
    input: impl Input,
    topology_atoms: usize,
) -> Result<Trajectory, TrajectoryError> {
    let mut warnings = Vec::new();
    let source: Box<dyn FrameSource> = match format {
        TrajectoryFormat::Xtc => Box::new(xtc::XtcSource::open(path, input, &mut warnings)?),
        TrajectoryFormat::Dcd => Box::new(dcd::DcdSource::open(path, input, &mut warnings)?),
        TrajectoryFormat::PdbModels => Box::new(text::TextFrames::open_pdb(path, input, &mut warnings)?),
        TrajectoryFormat::GroFrames => Box::new(text::TextFrames::open_gro(path, input, &mut warnings)?),
    };
    if source.atom_count() != topology_atoms {
        return Err(TrajectoryError::file(
            path,
            format!(
                "the trajectory has {} atoms per frame, the structure has {topology_atoms}: they do not belong together",
                source.atom_count()
            ),
        ));
    }
    if source.frame_count() == 0 {
        return Err(TrajectoryError::file(path, "the file holds no complete frame"));
    }
    Ok(Trajectory { source, path: path.to_path_buf(), warnings })
}

thread_local! {
    /// Set while a guarded decoder runs on this thread: its panics are errors, not crashes.
    static DECODING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs a third-party decoder, turning a panic on malformed input into an error (and keeping
/// the panic's message off the terminal: the error names the file and frame instead).
fn guarded<T>(decode: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    static QUIET_HOOK: std::sync::Once = std::sync::Once::new();
    QUIET_HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !DECODING.with(|d| d.get()) {
                default(info);
            }
        }));
    });
    DECODING.with(|d| d.set(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(decode));
    DECODING.with(|d| d.set(false));
    result.unwrap_or_else(|_| Err("the data is corrupted (the decoder gave up)".into()))
}
