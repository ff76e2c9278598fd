//! A movie rendered in shards, as on a Slurm job array or a Dask cluster: shard K of N renders
//! its contiguous range of the frames into a folder as PNG files named by global frame number,
//! then writes a manifest (`shard_K_of_N.json`: the movie's size, rate and frame count, and each
//! frame file's length and CRC-32) last, under its final name only when every frame is on disk.
//! [`check`] reads a folder of shards back and refuses it, naming what is wrong, unless every
//! shard is there, finished, of the same movie, and every frame file is as its shard wrote it.
//! Plain Rust.

use serde::{Deserialize, Serialize};
use std::io::Read;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Which shard of how many: `K/N`, K from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let bad = || format!("--shard {text:?}: expected K/N with 1 <= K <= N (3/8: the third of eight)");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    /// Its frames of a movie of `total`: the K-th of N contiguous ranges whose lengths differ by
    /// at most one, `floor((K - 1) T / N) .. floor(K T / N)`.
    pub fn frames(&self, total: usize) -> Result<Range<usize>, String> {
        if self.count > total {
            return Err(format!(
                "--shard {}/{}: the movie has {total} frames, fewer than {} shards",
                self.index, self.count, self.count
            ));
        }
        let at = |k: usize| k * total / self.count;
        Ok(at(self.index - 1)..at(self.index))
    }

    /// The manifest's name in the shard folder.
    pub fn manifest_name(&self) -> String {
        format!("shard_{}_of_{}.json", self.index, self.count)
    }
}

/// The file of frame `frame` (global, from 0) in a shard folder.
pub fn frame_name(frame: usize) -> String {
    format!("frame_{frame:07}.png")
}

/// The PNG pattern a shard's frames are written by (`record`'s `%07d`).
pub fn frame_pattern(folder: &Path) -> String {
    folder.join("frame_%07d.png").to_string_lossy().into_owned()
}

/// One frame file as its shard wrote it.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FrameFile {
    /// Its global frame number.
    pub frame: usize,
    /// Its length, bytes.
    pub bytes: u64,
    /// The CRC-32 (IEEE) of its bytes.
    pub crc32: u32,
}

/// The movie a shard belongs to: what every shard of it shares.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Movie {
    /// Its frame count, all shards together.
    pub total: usize,
    /// Frame size, pixels.
    pub width: u32,
    /// Frame size, pixels.
    pub height: u32,
    /// Frames per second.
    pub fps: f32,
    /// A CRC-32 of its settings (the camera path file and every option but where the frames
    /// go), so that shards of two cuts of one path are told apart.
    pub settings: u32,
}

/// What a finished shard wrote.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// K, from 1.
    pub shard: usize,
    /// N.
    pub shards: usize,
    /// The movie.
    pub movie: Movie,
    /// Its frames, in order.
    pub frames: Vec<FrameFile>,
}

/// A file's length and CRC-32.
fn fingerprint(path: &Path) -> std::io::Result<(u64, u32)> {
    let mut file = std::fs::File::open(path)?;
    let (mut hasher, mut bytes, mut buffer) = (crc32fast::Hasher::new(), 0u64, vec![0u8; 1 << 16]);
    loop {
        let read = file.read(&mut buffer)?;
        if read == 0 {
            return Ok((bytes, hasher.finalize()));
        }
        hasher.update(&buffer[..read]);
        bytes += read as u64;
    }
}

/// Writes shard `shard`'s manifest into `folder` once its frames `frames` are there: to a
/// temporary name, renamed, so that a manifest is only ever whole.
pub fn write_manifest(folder: &Path, shard: Shard, frames: Range<usize>, movie: Movie) -> Result<(), String> {
    let frames = frames
        .map(|frame| {
            let path = folder.join(frame_name(frame));
            let (bytes, crc32) = fingerprint(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok(FrameFile { frame, bytes, crc32 })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let manifest = Manifest { shard: shard.index, shards: shard.count, movie, frames };
    let path = folder.join(shard.manifest_name());
    let partial = path.with_extension("json.partial");
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| e.to_string())?;
    std::fs::write(&partial, text + "\n")
        .and_then(|()| std::fs::rename(&partial, &path))
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Removes shard `shard`'s manifest from `folder`, if there: a shard being rendered again is
/// not finished until it writes a new one.
pub fn forget_manifest(folder: &Path, shard: Shard) -> Result<(), String> {
    let path = folder.join(shard.manifest_name());
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(format!("{}: {e}", path.display())),
        _ => Ok(()),
    }
}

/// A folder of shards, checked whole: the movie's size, rate and frames, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    /// Frame size, pixels.
    pub width: u32,
    /// Frame size, pixels.
    pub height: u32,
    /// Frames per second.
    pub fps: f32,
    /// Every frame file, in movie order.
    pub frames: Vec<PathBuf>,
}

/// Checks that `folder` holds every shard of one movie, finished, and every frame file as its
/// shard wrote it; the error names each shard or frame that is not.
pub fn check(folder: &Path) -> Result<Checked, String> {
    let entries = std::fs::read_dir(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let mut manifests = Vec::new();
    for entry in entries {
        let name = entry.map_err(|e| format!("{}: {e}", folder.display()))?.file_name();
        let name = name.to_string_lossy();
        let Some(shard) = name.strip_prefix("shard_").and_then(|n| n.strip_suffix(".json")) else { continue };
        let Some((k, n)) = shard.split_once("_of_") else { continue };
        let path = folder.join(&*name);
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let manifest: Manifest = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a shard manifest molfocus wrote: {e}", path.display()))?;
        if (manifest.shard.to_string(), manifest.shards.to_string()) != (k.to_string(), n.to_string()) {
            return Err(format!("{}: it says it is shard {} of {}", path.display(), manifest.shard, manifest.shards));
        }
        manifests.push(manifest);
    }
    let first = manifests.first().ok_or_else(|| {
        format!(
            "{}: no shard manifest (shard_K_of_N.json) here: run `molfocus record ... --shard K/N -o {}` for K = 1..N first",
            folder.display(),
            folder.display()
        )
    })?;
    let (n, movie) = (first.shards, first.movie);
    if let Some(other) = manifests.iter().find(|m| (m.shards, m.movie) != (n, movie)) {
        let describe = |m: &Manifest| {
            let Movie { total, width, height, fps, settings } = m.movie;
            format!(
                "shard {} of {} is {total} frames of {width}x{height} at {fps} fps, settings {settings:08x}",
                m.shard, m.shards
            )
        };
        return Err(format!(
            "{}: shards of different movies: {}, {}: render each movie into a folder of its own",
            folder.display(),
            describe(first),
            describe(other)
        ));
    }
    let Movie { total, width, height, fps, .. } = movie;
    manifests.sort_by_key(|m| m.shard);
    let missing: Vec<String> =
        (1..=n).filter(|k| manifests.binary_search_by_key(k, |m| m.shard).is_err()).map(|k| k.to_string()).collect();
    if !missing.is_empty() {
        return Err(format!(
            "{}: shard(s) {} of {n} missing or unfinished (no shard_K_of_{n}.json): render them again with --shard K/{n}",
            folder.display(),
            missing.join(", ")
        ));
    }
    let mut frames = Vec::with_capacity(total);
    let mut problems = Vec::new();
    for manifest in &manifests {
        let shard = Shard { index: manifest.shard, count: n };
        let wanted = shard.frames(total)?;
        if manifest.frames.iter().map(|f| f.frame).ne(wanted.clone()) {
            return Err(format!(
                "{}: shard {} of {n} does not list frames {}..{}",
                folder.display(),
                manifest.shard,
                wanted.start,
                wanted.end
            ));
        }
        for file in &manifest.frames {
            let path = folder.join(frame_name(file.frame));
            match fingerprint(&path) {
                Ok((bytes, crc32)) if (bytes, crc32) == (file.bytes, file.crc32) => {}
                Ok((bytes, _)) => problems.push(format!(
                    "frame {} ({}) is not what shard {} wrote: {bytes} bytes, it wrote {}{}",
                    file.frame,
                    path.display(),
                    manifest.shard,
                    file.bytes,
                    if bytes == file.bytes { " with another checksum" } else { "" }
                )),
                Err(e) => problems.push(format!("frame {} ({}): {e}", file.frame, path.display())),
            }
            frames.push(path);
        }
    }
    if !problems.is_empty() {
        let shown = problems.len().min(5);
        let more =
            if problems.len() > shown { format!("; and {} more", problems.len() - shown) } else { String::new() };
        return Err(format!("{}: {}{more}: render their shards again", folder.display(), problems[..shown].join("; ")));
    }
    Ok(Checked { width, height, fps, frames })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_tile_the_movie_in_ranges_a_frame_apart_at_most() {
        for (total, n) in [(60, 4), (61, 4), (7, 7), (1000, 3)] {
            let ranges: Vec<Range<usize>> =
                (1..=n).map(|k| Shard { index: k, count: n }.frames(total).unwrap()).collect();
            assert_eq!(ranges[0].start, 0);
            assert_eq!(ranges[n - 1].end, total);
            assert!(ranges.windows(2).all(|w| w[0].end == w[1].start));
            let lengths: Vec<usize> = ranges.iter().map(|r| r.len()).collect();
            assert!(lengths.iter().max().unwrap() - lengths.iter().min().unwrap() <= 1, "{lengths:?}");
        }
        assert!(Shard { index: 1, count: 8 }.frames(4).unwrap_err().contains("fewer than 8 shards"));
        assert_eq!("3/8".parse::<Shard>(), Ok(Shard { index: 3, count: 8 }));
        for bad in ["0/4", "5/4", "3", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn a_folder_is_joined_only_whole() {
        let folder = std::env::temp_dir().join(format!("molfocus-shards-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::create_dir_all(&folder).unwrap();
        let movie = Movie { total: 5, width: 4, height: 2, fps: 30.0, settings: 7 };
        for k in 1..=2 {
            let shard = Shard { index: k, count: 2 };
            let frames = shard.frames(5).unwrap();
            for frame in frames.clone() {
                std::fs::write(folder.join(frame_name(frame)), format!("frame {frame}")).unwrap();
            }
            write_manifest(&folder, shard, frames, movie).unwrap();
        }
        let checked = check(&folder).unwrap();
        assert_eq!(checked.frames.len(), 5);
        assert!(checked.frames[4].ends_with("frame_0000004.png"));
        std::fs::write(folder.join(frame_name(3)), "fram").unwrap();
        let error = check(&folder).unwrap_err();
        assert!(error.contains("frame 3") && error.contains("4 bytes, it wrote 7"), "{error}");
        // Shard 2 of another cut of the movie (same length, other settings).
        std::fs::write(folder.join(frame_name(3)), "frame 3").unwrap();
        let frames = Shard { index: 2, count: 2 }.frames(5).unwrap();
        write_manifest(&folder, Shard { index: 2, count: 2 }, frames, Movie { settings: 8, ..movie }).unwrap();
        let error = check(&folder).unwrap_err();
        assert!(error.contains("shards of different movies") && error.contains("settings 00000008"), "{error}");
        forget_manifest(&folder, Shard { index: 2, count: 2 }).unwrap();
        let error = check(&folder).unwrap_err();
        assert!(error.contains("shard(s) 2 of 2 missing"), "{error}");
        let _ = std::fs::remove_dir_all(&folder);
        assert!(check(&folder).is_err());
    }
}
