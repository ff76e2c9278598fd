//! GROMACS XTC trajectories through `molly`: the frame index is built on open by reading each
//! frame's header and skipping its compressed positions; frames are decoded on demand. molly
//! panics on some malformed input (a header whose atom counts disagree, a corrupted
//! compressed block): every call into it is guarded, and a bad frame is an error naming it.

use super::{FrameInfo, FrameSource, Input, TrajectoryError, guarded, input_len};
use crate::structure::UnitCell;
use glam::Vec3;
use molly::XTCReader;
use molly::selection::AtomSelection;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

const NM_TO_ANGSTROM: f32 = 10.0;

pub struct XtcSource<R> {
    reader: XTCReader<R>,
    path: PathBuf,
    atom_count: usize,
    /// Byte offset of each whole frame.
    offsets: Vec<u64>,
    frame: molly::Frame,
}

impl<R: Input> XtcSource<R> {
    pub fn open(path: &Path, mut file: R, warnings: &mut Vec<String>) -> Result<Self, TrajectoryError> {
        let fail = |m: String| TrajectoryError::file(path, m);
        let size = input_len(&mut file).map_err(|e| fail(format!("cannot read: {e}")))?;
        if size == 0 {
            return Err(fail("the file is empty".into()));
        }
        let mut reader = XTCReader::new(file);
        let mut offsets = Vec::new();
        let mut atom_count = None;
        let mut start = 0u64;
        while start < size {
            let scanned = guarded(|| {
                let header = reader.read_header().map_err(|e| e.to_string())?;
                let end = skip_positions(&mut reader.file, &header).map_err(|e| e.to_string())?;
                Ok((header.natoms, end))
            });
            let problem = match scanned {
                Ok((natoms, end)) if end <= size && atom_count.is_none_or(|n| n == natoms) => {
                    atom_count = Some(natoms);
                    offsets.push(start);
                    start = end;
                    continue;
                }
                Ok((_, end)) if end > size => "it is truncated".to_string(),
                Ok((natoms, _)) => {
                    format!("it has {natoms} atoms where the frames before it have {}", atom_count.unwrap_or(0))
                }
                Err(e) => e,
            };
            if offsets.is_empty() {
                return Err(fail(format!("not a readable XTC file: frame 1: {problem}")));
            }
            warnings.push(format!(
                "{}: frame {} and what follows it cannot be read ({problem}); the {} frames before it are read",
                path.display(),
                offsets.len() + 1,
                offsets.len()
            ));
            break;
        }
        let atom_count = atom_count.ok_or_else(|| fail("the file holds no frame".into()))?;
        Ok(Self { reader, path: path.to_path_buf(), atom_count, offsets, frame: molly::Frame::default() })
    }
}

impl<R: Input> FrameSource for XtcSource<R> {
    fn atom_count(&self) -> usize {
        self.atom_count
    }

    fn frame_count(&self) -> usize {
        self.offsets.len()
    }

    fn read_frame(&mut self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError> {
        let offset = *self
            .offsets
            .get(index)
            .ok_or_else(|| TrajectoryError::out_of_range(&self.path, index, self.offsets.len()))?;
        let (reader, frame) = (&mut self.reader, &mut self.frame);
        guarded(|| {
            reader.file.seek(SeekFrom::Start(offset)).map_err(|e| e.to_string())?;
            reader.read_frame_with_selection(frame, &AtomSelection::All).map_err(|e| e.to_string())
        })
        .map_err(|m| TrajectoryError::frame(&self.path, index, m))?;
        if self.frame.natoms() != self.atom_count {
            return Err(TrajectoryError::frame(
                &self.path,
                index,
                format!("decoded {} atoms, expected {}: the data is corrupted", self.frame.natoms(), self.atom_count),
            ));
        }
        out.clear();
        out.extend(self.frame.coords().map(|[x, y, z]| Vec3::new(x, y, z) * NM_TO_ANGSTROM));
        if out.iter().any(|p| !p.is_finite()) {
            return Err(TrajectoryError::frame(&self.path, index, "non-finite coordinates: the data is corrupted"));
        }
        let [a, b, c] = self.frame.boxvec_cols_2d().map(|v| Vec3::from_array(v) * NM_TO_ANGSTROM);
        Ok(FrameInfo {
            time_ps: Some(self.frame.time),
            step: Some(self.frame.step as u64),
            cell: UnitCell::from_vectors(a, b, c),
        })
    }
}

/// molly's `XTCReader::skip_positions` for any input (molly offers it for files only): past a
/// frame's positions, to the next frame's start, given the header just read. Up to 9 atoms are
/// stored plain; more are compressed, with the byte count after 32 bytes of parameters.
fn skip_positions(file: &mut (impl Read + Seek), header: &molly::Header) -> std::io::Result<u64> {
    let skip = if header.natoms <= 9 {
        header.natoms as u64 * 3 * 4
    } else {
        file.seek(SeekFrom::Current(32))?;
        let nbytes = molly::reader::read_nbytes(file, header.magic)?;
        (nbytes + molly::padding(nbytes)) as u64
    };
    let skip = i64::try_from(skip).map_err(|_| std::io::Error::other("frame size out of range"))?;
    file.seek(SeekFrom::Current(skip))
}
