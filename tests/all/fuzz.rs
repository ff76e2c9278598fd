//! Deterministic mutation fuzzing of every reader, from memory: small real files of each
//! format (PDB; PDB in gzip, bzip2, xz and zstd; mmCIF, GRO, XTC, DCD, multi-model PDB; a
//! zstd multi-frame GRO) are bit-flipped, truncated,
//! given extreme counts, duplicated and deleted lines and garbage numbers. Every input must
//! return `Ok` or a non-empty error naming the file, never panic, and finish within a second;
//! what a structure reader keeps also goes through bond perception.
//! Inputs that once failed are kept in `tests/data/fuzz/` and replayed first.

use super::support::data;
use bevy::math::Vec3;
use molfocus::compression::Codec;
use molfocus::structure::load_bytes;
use molfocus::trajectory::{dcd, open_input};
use std::io::Cursor;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::{Duration, Instant};

/// SplitMix64: a fixed sequence, so that every run tries the same inputs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const EXTREMES: [&str; 10] =
    ["2147483647", "-2147483648", "18446744073709551615", "0", "-1", "99999", "1e300", "nan", "-inf", "*****"];

/// One mutation of `seed`, chosen by `rng`.
fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = seed.to_vec();
    match rng.below(7) {
        0 => {
            for _ in 0..1 + rng.below(8) {
                let at = rng.below(out.len());
                out[at] ^= 1 << rng.below(8);
            }
        }
        1 => out.truncate(rng.below(out.len())),
        2 => {
            // An extreme number over a run of digits (a count, a serial, a coordinate).
            let at = rng.below(out.len());
            let start = (at..out.len()).find(|&i| out[i].is_ascii_digit()).unwrap_or(at);
            let end = (start..out.len()).find(|&i| !out[i].is_ascii_digit() && out[i] != b'.').unwrap_or(out.len());
            out.splice(start..end, EXTREMES[rng.below(EXTREMES.len())].bytes());
        }
        3 | 4 => {
            let lines: Vec<&[u8]> = seed.split_inclusive(|&b| b == b'\n').collect();
            let pick = rng.below(lines.len());
            let duplicate = rng.below(2) == 0;
            out = lines
                .iter()
                .enumerate()
                .flat_map(|(i, l)| {
                    let copies = if i != pick {
                        1
                    } else if duplicate {
                        2 + rng.below(3)
                    } else {
                        0
                    };
                    std::iter::repeat_n(*l, copies)
                })
                .flatten()
                .copied()
                .collect();
        }
        5 => {
            // Binary formats: an extreme 32-bit word (a count or a record length).
            let at = rng.below(out.len().saturating_sub(4)) & !3;
            let word = [i32::MAX, i32::MIN, -1, 0, 84, 1 << 24][rng.below(6)];
            if at + 4 <= out.len() {
                out[at..at + 4].copy_from_slice(&word.to_le_bytes());
            }
        }
        _ => {
            let at = rng.below(out.len());
            for _ in 0..1 + rng.below(16) {
                out.insert(at.min(out.len()), rng.next() as u8);
            }
        }
    }
    out
}

fn compressed(codec: Codec, bytes: &[u8]) -> Vec<u8> {
    molfocus::compression::compress(codec, bytes).unwrap()
}

fn head(name: &str, lines: usize) -> Vec<u8> {
    let text = std::fs::read_to_string(data(name)).unwrap();
    text.split_inclusive('\n').take(lines).collect::<String>().into_bytes()
}

/// A 10-atom, 3-frame CHARMM DCD with unit cells.
fn small_dcd() -> Vec<u8> {
    let frames: Vec<Vec<Vec3>> = (0..3).map(|f| (0..10).map(|i| Vec3::splat((i + f) as f32)).collect()).collect();
    let layout =
        dcd::DcdLayout { big_endian: false, charmm: true, unit_cell: true, time_step_akma: 1.0, steps_per_frame: 10 };
    let mut out = Vec::new();
    dcd::write(&mut out, layout, 10, frames.iter().map(Vec::as_slice)).unwrap();
    out
}

/// What one input does: a structure reader, or a trajectory opened and read for a topology.
#[derive(Clone, Copy)]
enum Reader {
    Structure,
    Trajectory { atoms: usize },
}

/// Runs one input; `Err` describes a failure of the contract (panic, empty error, time).
fn check(name: &str, reader: Reader, input: &[u8]) -> Result<Duration, String> {
    let started = Instant::now();
    let outcome = catch_unwind(AssertUnwindSafe(|| match reader {
        // What the reader keeps goes on to bond perception (mutated CONECT records and heaps).
        Reader::Structure => load_bytes(name, input)
            .map(|loaded| drop(molfocus::representation::bonds::perceive(&loaded.structure)))
            .map_err(|e| e.to_string()),
        Reader::Trajectory { atoms } => {
            let mut opened =
                open_input(Path::new(name), Cursor::new(input.to_vec()), atoms).map_err(|e| e.to_string())?;
            let mut out = Vec::new();
            for frame in 0..opened.source.frame_count() {
                // A bad frame is an error for that frame; the others still read.
                if let Err(e) = opened.source.read_frame(frame, &mut out) {
                    let message = e.to_string();
                    if !message.contains(name) {
                        return Err(format!("frame error without the file name: {message}"));
                    }
                }
            }
            Ok(())
        }
    }));
    let elapsed = started.elapsed();
    match outcome {
        Err(_) => Err("panicked".into()),
        Ok(Err(message)) if message.trim().is_empty() || !message.contains(name) => {
            Err(format!("error without the file's name: {message:?}"))
        }
        Ok(_) if elapsed > Duration::from_secs(1) => Err(format!("took {elapsed:?}")),
        Ok(_) => Ok(elapsed),
    }
}

/// Writes a failing input where it can be kept as a regression case.
fn keep(name: &str, index: usize, input: &[u8]) -> String {
    let dir = std::env::temp_dir().join("molfocus-fuzz-failures");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{index}-{name}"));
    std::fs::write(&path, input).unwrap();
    path.display().to_string()
}

#[test]
fn sixty_thousand_mutated_files_never_panic_or_hang() {
    let pdb = head("adk_open.pdb", 80);
    let mut models = head("nmr_neopetrosiamide.pdb", 0);
    let nmr = std::fs::read_to_string(data("nmr_neopetrosiamide.pdb")).unwrap();
    let model_lines: Vec<&str> =
        nmr.lines().filter(|l| l.starts_with("MODEL") || l.starts_with("ATOM") || l.starts_with("ENDMDL")).collect();
    for model in model_lines.split_inclusive(|l| l.starts_with("ENDMDL")).take(3) {
        for line in
            model.iter().filter(|l| !l.starts_with("ATOM") || l[6..11].trim().parse::<u32>().is_ok_and(|s| s <= 20))
        {
            models.extend_from_slice(line.as_bytes());
            models.push(b'\n');
        }
    }
    let hybrid = {
        let text = std::fs::read(data("writers/water_box_gemmi.pdb.gz")).unwrap();
        let text = load_text(&text);
        let lines: Vec<&str> = text.lines().collect();
        let mut sample = lines[..4].join("\n");
        sample.push('\n');
        sample.push_str(&lines[99_995..100_010].join("\n"));
        sample.push_str("\nCONECT99999A0000\nEND\n");
        sample.into_bytes()
    };
    let seeds: Vec<(&str, Reader, Vec<u8>)> = vec![
        ("seed.pdb", Reader::Structure, pdb.clone()),
        ("hybrid36.pdb", Reader::Structure, hybrid),
        ("cryo.pdb", Reader::Structure, head("writers/cryo_em_cell.pdb", 40)),
        ("conect.pdb", Reader::Structure, std::fs::read(data("bad/conect_error.pdb")).unwrap()),
        ("seed.pdb.gz", Reader::Structure, compressed(Codec::Gzip, &pdb)),
        ("seed.pdb.bz2", Reader::Structure, compressed(Codec::Bzip2, &pdb)),
        ("seed.pdb.xz", Reader::Structure, compressed(Codec::Xz, &pdb)),
        ("seed.pdb.zst", Reader::Structure, compressed(Codec::Zstd, &pdb)),
        ("seed.cif", Reader::Structure, std::fs::read(data("4x8u.pdbx")).unwrap()),
        ("seed.gro", Reader::Structure, std::fs::read(data("two_water_gro_multiframe.gro")).unwrap()),
        ("models.pdb", Reader::Structure, models.clone()),
        ("models.pdb", Reader::Trajectory { atoms: 20 }, models),
        ("frames.gro", Reader::Trajectory { atoms: 6 }, std::fs::read(data("two_water_gro_multiframe.gro")).unwrap()),
        (
            "frames.gro.zst",
            Reader::Trajectory { atoms: 6 },
            compressed(Codec::Zstd, &std::fs::read(data("two_water_gro_multiframe.gro")).unwrap()),
        ),
        (
            "seed.xtc",
            Reader::Trajectory { atoms: 10 },
            std::fs::read(data("xtc_test_only_10_frame_10_atoms.xtc")).unwrap(),
        ),
        ("seed.dcd", Reader::Trajectory { atoms: 10 }, small_dcd()),
    ];
    for (name, reader, seed) in &seeds {
        check(name, *reader, seed).unwrap_or_else(|e| panic!("the unmutated seed {name} fails: {e}"));
    }
    let mut failures = Vec::new();
    // Regression corpus: inputs that once failed, named `<anything>-<reader name>`.
    for entry in std::fs::read_dir(data("fuzz")).unwrap() {
        let path = entry.unwrap().path();
        let file = path.file_name().unwrap().to_str().unwrap().to_string();
        if file == "README.md" {
            continue;
        }
        let name = file.rsplit_once('-').map_or(file.as_str(), |(_, n)| n);
        let (_, reader, _) = seeds.iter().find(|(n, _, _)| *n == name).expect("a corpus file names its seed");
        if let Err(e) = check(name, *reader, &std::fs::read(&path).unwrap()) {
            failures.push(format!("{}: {e}", path.display()));
        }
    }
    let mut rng = Rng(0x6d6f_6c66_6f63_7573);
    let mut slowest = Duration::ZERO;
    const INPUTS: usize = 60_000;
    for index in 0..INPUTS {
        let (name, reader, seed) = &seeds[index % seeds.len()];
        let input = mutate(seed, &mut rng);
        match check(name, *reader, &input) {
            Ok(elapsed) => slowest = slowest.max(elapsed),
            Err(e) => failures.push(format!("input {index} ({name}, kept at {}): {e}", keep(name, index, &input))),
        }
    }
    assert!(failures.is_empty(), "{} of {INPUTS} inputs failed:\n{}", failures.len(), failures.join("\n"));
    eprintln!("fuzz: {INPUTS} inputs, slowest {slowest:?}");
}

fn load_text(gz: &[u8]) -> String {
    use std::io::Read;
    let mut text = String::new();
    flate2::read::GzDecoder::new(gz).read_to_string(&mut text).unwrap();
    text
}
