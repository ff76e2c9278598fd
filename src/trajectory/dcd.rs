//! DCD trajectories (CHARMM, NAMD and X-PLOR), our own reader: Fortran unformatted records
//! (a 4-byte length before and after each), either byte order (told by the first record's
//! length, 84), CHARMM's optional unit-cell block before each frame and its 4th dimension.
//! Frames have a fixed size, so the frame count comes from the file size (headers are often
//! wrong: adk_dims.dcd claims 500 frames and holds 98) and frame `i` is at a computed offset.
//! Fixed atoms (a header with NAMNF > 0) are refused with a clear message.
//!
//! Header: record 1 = "CORD" + 20 int32 ICNTRL (NSET, ISTART, NSAVC, ..., NAMNF at 8, DELTA at
//! 9: a float for CHARMM, a double over 9-10 for X-PLOR, the unit-cell flag at 10, the 4D flag
//! at 11, the CHARMM version at 19); record 2 = titles; record 3 = NATOM.

use super::{FrameInfo, FrameSource, Input, TrajectoryError, input_len};
use crate::structure::UnitCell;
use glam::Vec3;
use std::io::{Read, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// CHARMM's AKMA time unit, ps.
const AKMA_PS: f64 = 0.048_888_21;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Endian {
    Little,
    Big,
}

impl Endian {
    fn i32(self, b: [u8; 4]) -> i32 {
        match self {
            Endian::Little => i32::from_le_bytes(b),
            Endian::Big => i32::from_be_bytes(b),
        }
    }

    fn f32(self, b: [u8; 4]) -> f32 {
        f32::from_bits(self.i32(b) as u32)
    }

    /// The double in the 8 bytes `b` (a slice of that length).
    fn f64(self, b: &[u8]) -> f64 {
        let bytes: [u8; 8] = b.try_into().unwrap_or([0; 8]);
        match self {
            Endian::Little => f64::from_le_bytes(bytes),
            Endian::Big => f64::from_be_bytes(bytes),
        }
    }
}

/// The layout the header describes.
#[derive(Clone, Debug, PartialEq)]
pub struct DcdHeader {
    /// Atoms per frame.
    pub atom_count: usize,
    /// NSET: what the header claims.
    pub claimed_frames: usize,
    /// The step of the first frame.
    pub first_step: i64,
    /// Integration steps between frames.
    pub steps_per_frame: i64,
    /// Integration time step, ps.
    pub time_step_ps: f64,
    /// CHARMM (version 24) rather than X-PLOR.
    pub charmm: bool,
    /// A unit-cell block before every frame.
    pub unit_cell: bool,
    /// A fourth coordinate block per frame (skipped).
    pub four_dims: bool,
}

/// A DCD file opened for random access (CHARMM and X-PLOR, either byte order).
pub struct DcdSource<R> {
    file: R,
    path: PathBuf,
    endian: Endian,
    header: DcdHeader,
    first_frame: u64,
    frame_bytes: u64,
    frames: usize,
    raw: Vec<u8>,
}

fn read_exact(file: &mut impl Read, buf: &mut [u8]) -> std::io::Result<()> {
    file.read_exact(buf)
}

impl<R: Input> DcdSource<R> {
    /// Reads and checks the header; frames are read on demand.
    pub fn open(path: &Path, mut file: R, warnings: &mut Vec<String>) -> Result<Self, TrajectoryError> {
        let fail = |m: String| TrajectoryError::file(path, m);
        let size = input_len(&mut file).map_err(|e| fail(format!("cannot read: {e}")))?;
        if size == 0 {
            return Err(fail("the file is empty".into()));
        }
        let mut first = [0u8; 92];
        read_exact(&mut file, &mut first).map_err(|_| fail(format!("too short for a DCD header ({size} bytes)")))?;
        let marker = [first[0], first[1], first[2], first[3]];
        let endian = match (i32::from_le_bytes(marker), i32::from_be_bytes(marker)) {
            (84, _) => Endian::Little,
            (_, 84) => Endian::Big,
            _ => return Err(fail("not a DCD file: it does not start with the 84-byte CORD record".into())),
        };
        if &first[4..8] != b"CORD" {
            return Err(fail(format!("not a DCD coordinate file: magic {:?}, expected \"CORD\"", &first[4..8])));
        }
        let word = |i: usize| [first[8 + 4 * i], first[9 + 4 * i], first[10 + 4 * i], first[11 + 4 * i]];
        let icntrl = |i: usize| endian.i32(word(i));
        if endian.i32([first[88], first[89], first[90], first[91]]) != 84 {
            return Err(fail("corrupted header: the first record's end marker is not 84".into()));
        }
        let charmm = icntrl(19) != 0;
        let time_step_akma = if charmm {
            endian.f32(word(9)) as f64
        } else {
            let (a, b) = (word(9), word(10));
            endian.f64(&[a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]])
        };
        if icntrl(8) != 0 {
            return Err(fail(format!(
                "{} fixed atoms (NAMNF): DCD files with fixed atoms are not supported",
                icntrl(8)
            )));
        }
        // Titles: a record of NTITLE and NTITLE lines of 80 characters.
        let titles = read_record(&mut file, endian, size).map_err(|m| fail(format!("title record: {m}")))?;
        if titles.len() < 4 {
            return Err(fail("corrupted title record".into()));
        }
        let atoms = read_record(&mut file, endian, size).map_err(|m| fail(format!("atom count record: {m}")))?;
        if atoms.len() != 4 {
            return Err(fail(format!("corrupted atom count record ({} bytes, expected 4)", atoms.len())));
        }
        let atom_count = endian.i32([atoms[0], atoms[1], atoms[2], atoms[3]]);
        if atom_count <= 0 {
            return Err(fail(format!("the header gives {atom_count} atoms")));
        }
        let atom_count = atom_count as usize;
        let header = DcdHeader {
            atom_count,
            claimed_frames: icntrl(0).max(0) as usize,
            first_step: icntrl(1) as i64,
            steps_per_frame: icntrl(2) as i64,
            time_step_ps: time_step_akma * AKMA_PS,
            charmm,
            unit_cell: charmm && icntrl(10) == 1,
            four_dims: charmm && icntrl(11) == 1,
        };
        let first_frame = file.stream_position().map_err(|e| fail(e.to_string()))?;
        let coordinate_record = 8 + 4 * atom_count as u64;
        let frame_bytes =
            if header.unit_cell { 56 } else { 0 } + coordinate_record * if header.four_dims { 4 } else { 3 };
        let body = size - first_frame;
        let frames = (body / frame_bytes) as usize;
        let rest = body % frame_bytes;
        if rest != 0 {
            warnings.push(format!(
                "{}: the last frame (frame {}) is truncated ({rest} of {frame_bytes} bytes); the {frames} frames before it are read",
                path.display(),
                frames + 1
            ));
        }
        if header.claimed_frames != frames && rest == 0 {
            warnings.push(format!(
                "{}: the header claims {} frames, the file holds {frames} (trusting the file size)",
                path.display(),
                header.claimed_frames
            ));
        }
        Ok(Self { file, path: path.to_path_buf(), endian, header, first_frame, frame_bytes, frames, raw: Vec::new() })
    }

    /// The header as read.
    pub fn header(&self) -> &DcdHeader {
        &self.header
    }
}

/// One Fortran record's payload, checking that its two length markers agree; a length longer
/// than the file is refused before anything is allocated for it.
fn read_record(file: &mut impl Read, endian: Endian, file_size: u64) -> Result<Vec<u8>, String> {
    let mut marker = [0u8; 4];
    read_exact(file, &mut marker).map_err(|_| "the file ends inside the header".to_string())?;
    let length = endian.i32(marker);
    if length < 0 || length as u64 > file_size {
        return Err(format!("implausible record length {length}"));
    }
    let mut payload = vec![0u8; length as usize];
    read_exact(file, &mut payload).map_err(|_| "the file ends inside the header".to_string())?;
    read_exact(file, &mut marker).map_err(|_| "the file ends inside the header".to_string())?;
    if endian.i32(marker) != length {
        return Err("record length markers disagree".into());
    }
    Ok(payload)
}

impl<R: Input> FrameSource for DcdSource<R> {
    fn atom_count(&self) -> usize {
        self.header.atom_count
    }

    fn frame_count(&self) -> usize {
        self.frames
    }

    fn read_frame(&mut self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError> {
        let fail = |m: String| TrajectoryError::frame(&self.path, index, m);
        if index >= self.frames {
            return Err(TrajectoryError::out_of_range(&self.path, index, self.frames));
        }
        let n = self.header.atom_count;
        self.raw.resize(self.frame_bytes as usize, 0);
        self.file
            .seek(SeekFrom::Start(self.first_frame + index as u64 * self.frame_bytes))
            .and_then(|_| self.file.read_exact(&mut self.raw))
            .map_err(|e| TrajectoryError::frame(&self.path, index, format!("cannot read: {e}")))?;
        let endian = self.endian;
        let int_at = |raw: &[u8], at: usize| endian.i32([raw[at], raw[at + 1], raw[at + 2], raw[at + 3]]);
        let mut at = 0;
        let mut cell = None;
        if self.header.unit_cell {
            if int_at(&self.raw, 0) != 48 || int_at(&self.raw, 52) != 48 {
                return Err(fail("corrupted unit cell record".into()));
            }
            let values: Vec<f64> = self.raw[4..52].chunks_exact(8).map(|b| endian.f64(b)).collect();
            cell = unit_cell(&values);
            at = 56;
        }
        let record = 4 * n;
        out.resize(n, Vec3::ZERO);
        for axis in 0..3 {
            if int_at(&self.raw, at) != record as i32 || int_at(&self.raw, at + 4 + record) != record as i32 {
                return Err(fail(format!("corrupted {} coordinate record", ["x", "y", "z"][axis])));
            }
            let values = &self.raw[at + 4..at + 4 + record];
            for (p, b) in out.iter_mut().zip(values.chunks_exact(4)) {
                p[axis] = endian.f32([b[0], b[1], b[2], b[3]]);
            }
            at += record + 8;
        }
        let h = &self.header;
        let step = h.first_step + index as i64 * h.steps_per_frame;
        let timed = h.time_step_ps > 0.0 && h.steps_per_frame > 0;
        Ok(FrameInfo {
            time_ps: timed.then_some((step as f64 * h.time_step_ps) as f32),
            step: (h.steps_per_frame > 0 && step >= 0).then_some(step as u64),
            cell,
        })
    }
}

/// The box of a CHARMM unit-cell record, six doubles read as VMD and MDAnalysis read them:
/// `A, gamma, B, beta, alpha, C` (Å), the angles as their cosines where all three lie in
/// [-1, 1] (NAMD after 2.5, CHARMM) or in degrees (NAMD 2.5); where a value is negative or an
/// "angle" passes 180, the record is CHARMM's symmetric box matrix (c36 and later) `h11, h12,
/// h22, h13, h23, h33`, whose columns are the box vectors in the coordinates' frame.
fn unit_cell(values: &[f64]) -> Option<UnitCell> {
    let &[a, gamma, b, beta, alpha, c] = values else { return None };
    let angles = [alpha, beta, gamma];
    if angles.iter().all(|x| (-1.0..=1.0).contains(x)) {
        // 90 - asin(cos θ) rather than acos: a right angle comes out exactly 90.
        return UnitCell::from_lengths_angles([a, b, c], angles.map(|cosine| 90.0 - cosine.asin().to_degrees()));
    }
    if values.iter().any(|&v| v < 0.0) || angles.iter().any(|&x| x > 180.0) {
        let [h11, h12, h22, h13, h23, h33] = [a, gamma, b, beta, alpha, c].map(|v| v as f32);
        let column = |x: f32, y: f32, z: f32| glam::Vec3::new(x, y, z);
        return UnitCell::from_vectors(column(h11, h12, h13), column(h12, h22, h23), column(h13, h23, h33));
    }
    UnitCell::from_lengths_angles([a, b, c], angles)
}

/// How [`write()`] lays a DCD file out (for tests and benchmark inputs).
#[derive(Clone, Copy, Debug)]
pub struct DcdLayout {
    /// Big-endian rather than little-endian.
    pub big_endian: bool,
    /// CHARMM (version 24) rather than X-PLOR.
    pub charmm: bool,
    /// A unit-cell block before every frame (CHARMM only).
    pub unit_cell: bool,
    /// Integration time step in AKMA units and steps per frame.
    pub time_step_akma: f32,
    /// Integration steps between frames.
    pub steps_per_frame: i32,
}

/// Writes frames (Å) as a DCD file.
pub fn write<'a>(
    out: &mut impl Write,
    layout: DcdLayout,
    atom_count: usize,
    frames: impl ExactSizeIterator<Item = &'a [Vec3]>,
) -> std::io::Result<()> {
    let int = |v: i32| if layout.big_endian { v.to_be_bytes() } else { v.to_le_bytes() };
    let float = |v: f32| int(v.to_bits() as i32);
    let record = |out: &mut dyn Write, payload: &[u8]| -> std::io::Result<()> {
        out.write_all(&int(payload.len() as i32))?;
        out.write_all(payload)?;
        out.write_all(&int(payload.len() as i32))
    };
    let mut icntrl = [[0u8; 4]; 20];
    icntrl[0] = int(frames.len() as i32);
    icntrl[2] = int(layout.steps_per_frame);
    if layout.charmm {
        icntrl[9] = float(layout.time_step_akma);
        icntrl[10] = int(layout.unit_cell as i32);
        icntrl[19] = int(24);
    } else {
        let bytes = if layout.big_endian {
            (layout.time_step_akma as f64).to_be_bytes()
        } else {
            (layout.time_step_akma as f64).to_le_bytes()
        };
        icntrl[9].copy_from_slice(&bytes[..4]);
        icntrl[10].copy_from_slice(&bytes[4..]);
    }
    let mut first = b"CORD".to_vec();
    first.extend(icntrl.iter().flatten());
    record(out, &first)?;
    let mut titles = int(1).to_vec();
    titles.extend(format!("{:<80}", "REMARKS written by molfocus").as_bytes());
    record(out, &titles)?;
    record(out, &int(atom_count as i32))?;
    let mut payload = Vec::with_capacity(4 * atom_count);
    for frame in frames {
        assert_eq!(frame.len(), atom_count, "every frame has the atom count");
        if layout.charmm && layout.unit_cell {
            let cell: Vec<u8> = [50.0f64, 90.0, 50.0, 90.0, 90.0, 50.0]
                .iter()
                .flat_map(|v| if layout.big_endian { v.to_be_bytes() } else { v.to_le_bytes() })
                .collect();
            record(out, &cell)?;
        }
        for axis in 0..3 {
            payload.clear();
            payload.extend(frame.iter().flat_map(|p| float(p[axis])));
            record(out, &payload)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Cursor;

    fn frames(atoms: usize, count: usize) -> Vec<Vec<Vec3>> {
        (0..count)
            .map(|f| (0..atoms).map(|i| Vec3::new(i as f32, f as f32, -(i as f32) * 0.5 + 0.25)).collect())
            .collect()
    }

    /// The file as bytes in memory, its last `cut` bytes cut off.
    fn written(layout: DcdLayout, frames: &[Vec<Vec3>], cut: usize) -> Cursor<Vec<u8>> {
        let mut bytes = Vec::new();
        write(&mut bytes, layout, frames[0].len(), frames.iter().map(|f| f.as_slice())).unwrap();
        bytes.truncate(bytes.len() - cut);
        Cursor::new(bytes)
    }

    /// A valid first record followed by a title record that claims `length` bytes.
    fn title_record_of(length: i32) -> Vec<u8> {
        let mut bytes = written(
            DcdLayout { big_endian: false, charmm: true, unit_cell: false, time_step_akma: 1.0, steps_per_frame: 1 },
            &frames(2, 1),
            0,
        )
        .into_inner();
        bytes[92..96].copy_from_slice(&length.to_le_bytes());
        bytes
    }

    fn path() -> &'static Path {
        Path::new("t.dcd")
    }

    #[test]
    fn every_layout_reads_back_what_was_written() {
        let data = frames(7, 5);
        for big_endian in [false, true] {
            for (charmm, unit_cell) in [(true, true), (true, false), (false, false)] {
                let layout =
                    DcdLayout { big_endian, charmm, unit_cell, time_step_akma: 20.454_83, steps_per_frame: 10 };
                let mut warnings = Vec::new();
                let mut source = DcdSource::open(path(), written(layout, &data, 0), &mut warnings).unwrap();
                assert!(warnings.is_empty(), "{warnings:?}");
                assert_eq!((source.frame_count(), source.atom_count()), (5, 7));
                assert_eq!((source.header().charmm, source.header().unit_cell), (charmm, unit_cell));
                let mut out = Vec::new();
                for (i, frame) in data.iter().enumerate().rev() {
                    let info = source.read_frame(i, &mut out).unwrap();
                    assert_eq!(&out, frame, "{layout:?} frame {i}");
                    // 20.45483 AKMA is 1 ps; 10 steps a frame.
                    assert!((info.time_ps.unwrap() - 10.0 * i as f32).abs() < 1e-3, "{info:?}");
                    let cube = UnitCell::from_lengths_angles([50.0; 3], [90.0; 3]);
                    assert_eq!(info.cell, if charmm && unit_cell { cube } else { None }, "{layout:?}");
                }
                assert!(source.read_frame(5, &mut out).is_err());
            }
        }
    }

    #[test]
    fn unit_cells_in_each_convention() {
        let cube = UnitCell::from_lengths_angles([50.0; 3], [90.0; 3]);
        assert_eq!(unit_cell(&[50.0, 0.0, 50.0, 0.0, 0.0, 50.0]), cube, "cosines");
        assert_eq!(unit_cell(&[50.0, 90.0, 50.0, 90.0, 90.0, 50.0]), cube, "degrees");
        assert_eq!(unit_cell(&[0.0; 6]), None, "no box");
        // CHARMM c36's box matrix (MDAnalysisTests' tip125_tric_C36.dcd, frame 1): its columns,
        // of lengths 35.446, 35.062 and 34.159 Å as MDAnalysis reads them.
        let matrix = [
            30.841835874369185,
            14.578634601928778,
            31.78008803979591,
            9.626322604979867,
            -2.6081501523385464,
            32.670090342078865,
        ];
        let cell = unit_cell(&matrix).unwrap();
        let lengths = cell.vectors.map(|v| v.length());
        for (got, want) in lengths.iter().zip([35.446, 35.0616, 34.1585]) {
            assert!((got - want).abs() < 1e-3, "{lengths:?}");
        }
        assert!(
            (cell.vectors[0] - Vec3::new(30.841836, 14.578635, 9.626323)).length() < 1e-5,
            "the matrix's first column"
        );
    }

    #[test]
    fn a_truncated_last_frame_is_reported_and_the_rest_play() {
        let layout =
            DcdLayout { big_endian: false, charmm: true, unit_cell: true, time_step_akma: 1.0, steps_per_frame: 1 };
        let mut warnings = Vec::new();
        let source = DcdSource::open(path(), written(layout, &frames(4, 3), 10), &mut warnings).unwrap();
        assert_eq!(source.frame_count(), 2);
        assert!(warnings.iter().any(|w| w.contains("frame 3") && w.contains("truncated")), "{warnings:?}");
    }

    #[test]
    fn bad_files_are_clear_errors() {
        let cases: [(&str, Vec<u8>, &str); 4] = [
            ("empty", vec![], "empty"),
            ("magic", vec![7u8; 200], "not a DCD file"),
            ("short", 84i32.to_le_bytes().to_vec(), "too short"),
            ("title", title_record_of(i32::MAX), "implausible record length"),
        ];
        for (name, bytes, needle) in cases {
            let error = DcdSource::open(path(), Cursor::new(bytes), &mut Vec::new()).err().unwrap().to_string();
            assert!(error.contains(needle) && error.starts_with("t.dcd: "), "{name}: {error}");
        }
    }
}
