//! Text trajectories: the models of a multi-model PDB file (MODEL ... ENDMDL) and the frames of
//! a multi-frame GRO file. Opening scans the file once for the byte range of every frame;
//! reading a frame reads that range into a reused buffer and parses only the coordinates.

use super::{FrameInfo, FrameSource, Input, TrajectoryError};
use crate::structure::gro::{coordinate_width, parse_box, parse_position};
use crate::structure::pdb::{cryst1, float, is_atom_record};
use glam::Vec3;
use std::io::{BufRead, BufReader, SeekFrom};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    PdbModels,
    GroFrames,
}

pub struct TextFrames<R> {
    file: R,
    path: PathBuf,
    kind: Kind,
    atom_count: usize,
    /// Byte range of each whole frame, and its 1-based first line.
    frames: Vec<(u64, u64, usize)>,
    buffer: Vec<u8>,
}

/// Lines of a file with the byte offset each starts at and its 1-based number.
struct Lines<R> {
    reader: BufReader<R>,
    offset: u64,
    number: usize,
    line: Vec<u8>,
}

impl<R: Input> Lines<R> {
    fn next(&mut self) -> std::io::Result<Option<(u64, usize, &[u8])>> {
        self.line.clear();
        let read = self.reader.read_until(b'\n', &mut self.line)?;
        if read == 0 {
            return Ok(None);
        }
        let start = self.offset;
        self.offset += read as u64;
        self.number += 1;
        let trimmed = self.line.strip_suffix(b"\n").unwrap_or(&self.line);
        Ok(Some((start, self.number, trimmed.strip_suffix(b"\r").unwrap_or(trimmed))))
    }
}

impl<R: Input> Lines<R> {
    fn new(input: R) -> Self {
        Lines { reader: BufReader::new(input), offset: 0, number: 0, line: Vec::new() }
    }

    /// The input again, for reading frames once the scan is done.
    fn into_input(self) -> R {
        self.reader.into_inner()
    }
}

impl<R: Input> TextFrames<R> {
    pub fn open_pdb(path: &Path, input: R, warnings: &mut Vec<String>) -> Result<Self, TrajectoryError> {
        let io = |e: std::io::Error| TrajectoryError::file(path, format!("cannot read: {e}"));
        let mut lines = Lines::new(input);
        // (start offset, first line, atoms so far) of the model being scanned.
        let mut open: Option<(u64, usize, usize)> = None;
        let mut frames = Vec::new();
        let mut counts = Vec::new();
        let mut end_of_atoms = 0u64;
        let mut loose_atoms = 0usize;
        while let Some((start, number, line)) = lines.next().map_err(io)? {
            if line.starts_with(b"MODEL") {
                open = Some((start, number, 0));
            } else if line.starts_with(b"ENDMDL") {
                if let Some((from, first, atoms)) = open.take() {
                    frames.push((from, start, first));
                    counts.push(atoms);
                }
            } else if is_atom_record(line) {
                match &mut open {
                    Some((_, _, atoms)) => *atoms += 1,
                    None => loose_atoms += 1,
                }
                end_of_atoms = lines.offset;
            }
        }
        if let Some((_, first, atoms)) = open {
            warnings.push(format!(
                "{}:{first}: model {} has no ENDMDL (the file is truncated?); its {atoms} atoms are not played",
                path.display(),
                frames.len() + 1
            ));
        }
        // A file without MODEL records is one frame.
        if frames.is_empty() && loose_atoms > 0 {
            frames.push((0, end_of_atoms, 1));
            counts.push(loose_atoms);
        }
        let atom_count = *counts.first().ok_or_else(|| TrajectoryError::file(path, "no models with atoms"))?;
        if let Some(bad) = counts.iter().position(|&c| c != atom_count) {
            warnings.push(format!(
                "{}:{}: model {} has {} atoms where model 1 has {atom_count}; it and the models after it are not played",
                path.display(),
                frames[bad].2,
                bad + 1,
                counts[bad]
            ));
            frames.truncate(bad);
        }
        Ok(Self {
            file: lines.into_input(),
            path: path.to_path_buf(),
            kind: Kind::PdbModels,
            atom_count,
            frames,
            buffer: Vec::new(),
        })
    }

    pub fn open_gro(path: &Path, input: R, warnings: &mut Vec<String>) -> Result<Self, TrajectoryError> {
        let io = |e: std::io::Error| TrajectoryError::file(path, format!("cannot read: {e}"));
        let mut lines = Lines::new(input);
        let mut frames = Vec::new();
        let mut atom_count = None;
        while let Some((start, first, title)) = lines.next().map_err(io)? {
            if title.iter().all(u8::is_ascii_whitespace) {
                continue;
            }
            let truncated = |what: &str| {
                format!(
                    "{}:{first}: frame {} {what}; the frames before it are played",
                    path.display(),
                    frames.len() + 1
                )
            };
            let Some((_, count_line, count)) = lines.next().map_err(io)? else {
                warnings.push(truncated("ends after its title"));
                break;
            };
            let Some(count) = std::str::from_utf8(count).ok().and_then(|c| c.trim().parse::<usize>().ok()) else {
                warnings.push(format!(
                    "{}:{count_line}: expected the atom count of frame {}; it and what follows are not played",
                    path.display(),
                    frames.len() + 1
                ));
                break;
            };
            if atom_count.is_some_and(|n| n != count) {
                warnings.push(truncated(&format!("has {count} atoms, not {}", atom_count.unwrap_or(0))));
                break;
            }
            atom_count = Some(count);
            let mut whole = true;
            for _ in 0..=count {
                if lines.next().map_err(io)?.is_none() {
                    whole = false;
                    break;
                }
            }
            if !whole {
                warnings.push(truncated("is truncated"));
                break;
            }
            frames.push((start, lines.offset, first));
        }
        let atom_count = atom_count.ok_or_else(|| TrajectoryError::file(path, "no GRO frame"))?;
        Ok(Self {
            file: lines.into_input(),
            path: path.to_path_buf(),
            kind: Kind::GroFrames,
            atom_count,
            frames,
            buffer: Vec::new(),
        })
    }

    fn parse_pdb(&self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError> {
        let first_line = self.frames[index].2;
        out.clear();
        let mut cell = None;
        for (k, line) in self.buffer.split(|&b| b == b'\n').enumerate() {
            if line.starts_with(b"CRYST1") {
                cell = cryst1(line);
            }
            if !is_atom_record(line) {
                continue;
            }
            // The structure reader's record and column rules, so that models count the same atoms.
            let field = |from: usize, to: usize| line.get(from..to).and_then(float);
            match (field(30, 38), field(38, 46), field(46, 54)) {
                (Some(x), Some(y), Some(z)) => out.push(Vec3::new(x, y, z)),
                _ => {
                    return Err(TrajectoryError::frame(
                        &self.path,
                        index,
                        format!("line {}: invalid coordinates (columns 31-54)", first_line + k),
                    ));
                }
            }
        }
        Ok(FrameInfo { cell, ..FrameInfo::default() })
    }

    fn parse_gro(&self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError> {
        let first_line = self.frames[index].2;
        let text = std::str::from_utf8(&self.buffer)
            .map_err(|_| TrajectoryError::frame(&self.path, index, "the frame is not text"))?;
        let mut lines = text.lines();
        let title = lines.next().unwrap_or("");
        lines.next();
        out.clear();
        let mut width = None;
        for (k, line) in lines.by_ref().take(self.atom_count).enumerate() {
            let width = *width.get_or_insert_with(|| coordinate_width(line));
            let position = parse_position(line, width)
                .map_err(|m| TrajectoryError::frame(&self.path, index, format!("line {}: {m}", first_line + 2 + k)))?;
            out.push(position);
        }
        let cell = lines.next().and_then(parse_box);
        // GROMACS writes the time into the title as "t= 10.00000".
        let time_ps = title.split("t=").nth(1).and_then(|t| t.split_whitespace().next()).and_then(|t| t.parse().ok());
        Ok(FrameInfo { time_ps, step: None, cell })
    }
}

impl<R: Input> FrameSource for TextFrames<R> {
    fn atom_count(&self) -> usize {
        self.atom_count
    }

    fn frame_count(&self) -> usize {
        self.frames.len()
    }

    fn read_frame(&mut self, index: usize, out: &mut Vec<Vec3>) -> Result<FrameInfo, TrajectoryError> {
        let &(start, end, _) = self
            .frames
            .get(index)
            .ok_or_else(|| TrajectoryError::out_of_range(&self.path, index, self.frames.len()))?;
        self.buffer.resize((end - start) as usize, 0);
        self.file
            .seek(SeekFrom::Start(start))
            .and_then(|_| self.file.read_exact(&mut self.buffer))
            .map_err(|e| TrajectoryError::frame(&self.path, index, format!("cannot read: {e}")))?;
        let info = match self.kind {
            Kind::PdbModels => self.parse_pdb(index, out)?,
            Kind::GroFrames => self.parse_gro(index, out)?,
        };
        if out.len() != self.atom_count {
            return Err(TrajectoryError::frame(
                &self.path,
                index,
                format!("holds {} atoms, expected {}", out.len(), self.atom_count),
            ));
        }
        Ok(info)
    }
}
