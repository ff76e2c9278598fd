//! `molfocus bench --readers`: how fast the structure readers read real files, side by side
//! with gemmi's `read_structure` in the same run (through Python, when `import gemmi` works),
//! and how fast and how frugally the bad files are refused.
//!
//! Gzipped inputs are inflated to a temporary folder first, so that both readers parse the
//! same plain text and the figures compare parsers, not inflaters. The decoders are measured on
//! their own: the water box compressed by each format's default level, loaded, and decoded
//! beside the format's own C tool (`gzip`, `bzip2`, `xz`, `zstd`, where installed).

use super::data;
use super::status_bytes;
use crate::cli::stats::{median, ms};
use crate::compression::{self, Codec};
use crate::structure::load_path;
use std::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Timed reads per file (the median is reported).
const RUNS: usize = 5;

/// The project's own test files that stand for what users open.
const DEFAULT_FILES: [&str; 7] = [
    "adk_open.pdb",
    "adk_oplsaa.pdb",
    "adk_oplsaa.gro",
    "writers/water_box_gemmi.pdb.gz",
    "writers/water_box_mdtraj.pdb.gz",
    "writers/water_box_gemmi.cif.gz",
    "writers/adk_oplsaa_gemmi.cif.gz",
];

pub fn run(files: Vec<PathBuf>) -> Result<(), Box<dyn Error>> {
    let files: Vec<PathBuf> = match files.is_empty() {
        true => DEFAULT_FILES.iter().map(|f| data::file(f)).collect::<Result<_, _>>()?,
        false => files,
    };
    let scratch = std::env::temp_dir().join(format!("molfocus-bench-readers-{}", std::process::id()));
    std::fs::create_dir_all(&scratch)?;
    let result = compare_readers(&files, &scratch).and_then(|()| {
        // The water box in each format, made once for both tables.
        let water_box = std::fs::read(plain_copy(&data::file(DECODER_FILE)?, &scratch)?)?;
        let compressed = Codec::ALL.map(|codec| compression::compress(codec, &water_box).map(|data| (codec, data)));
        let compressed: Vec<(Codec, Vec<u8>)> = compressed.into_iter().collect::<Result<_, _>>()?;
        compare_decoders(&scratch, water_box.len(), &compressed)?;
        bad_files(&scratch, &compressed)
    });
    let _ = std::fs::remove_dir_all(&scratch);
    result
}

fn compare_readers(files: &[PathBuf], scratch: &Path) -> Result<(), Box<dyn Error>> {
    let gemmi = gemmi_available();
    println!("molfocus bench --readers: median of {RUNS} reads, plain text (gzip inflated beforehand)");
    if !gemmi {
        println!("(gemmi not found: `pip install gemmi` adds its times)");
    }
    println!("{:<28} {:>9} {:>8} {:>12} {:>9} {:>8}", "file", "atoms", "MB", "molfocus ms", "gemmi ms", "ratio");
    for file in files {
        let plain = plain_copy(file, scratch)?;
        let atoms = load_path(&plain)?.structure.atoms.len();
        let ours = median((0..RUNS).map(|_| {
            let start = Instant::now();
            let _ = load_path(&plain);
            start.elapsed()
        }));
        let theirs = if gemmi && !is_gro(&plain) { gemmi_read_ms(&plain) } else { None };
        let name = file.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let size = std::fs::metadata(&plain)?.len() as f64 / 1e6;
        let (theirs_text, ratio) = match theirs {
            Some(t) => (format!("{t:.1}"), format!("{:.2}x", ms(ours) / t)),
            None => ("-".into(), "-".into()),
        };
        println!("{name:<28} {atoms:>9} {size:>8.1} {:>12.1} {theirs_text:>9} {ratio:>8}", ms(ours));
    }
    Ok(())
}

fn is_gro(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gro"))
}

/// The file itself, or its inflated text in `scratch` under the name without `.gz`.
fn plain_copy(file: &Path, scratch: &Path) -> Result<PathBuf, Box<dyn Error>> {
    if !file.extension().is_some_and(|e| e.eq_ignore_ascii_case("gz")) {
        return Ok(file.to_path_buf());
    }
    let name = file.file_stem().ok_or("a .gz file without a name")?;
    let plain = scratch.join(name);
    let mut text = Vec::new();
    std::io::Read::read_to_end(&mut flate2::read::MultiGzDecoder::new(std::fs::File::open(file)?), &mut text)?;
    std::fs::write(&plain, text)?;
    Ok(plain)
}

/// The water box (132,303 atoms) in each format at its tool's default level.
const DECODER_FILE: &str = "writers/water_box_gemmi.pdb.gz";

/// Each decoder's load of the water box against the gzipped file's (`compressed` starts with
/// gzip), and its decoding alone
/// against the C tool's (`TOOL -dc FILE > /dev/null`, process start included: about 1 ms).
fn compare_decoders(scratch: &Path, text_bytes: usize, compressed: &[(Codec, Vec<u8>)]) -> Result<(), Box<dyn Error>> {
    println!();
    println!("decoders: {} ({:.1} MB of text), median of {RUNS}", DECODER_FILE, text_bytes as f64 / 1e6);
    println!(
        "{:<8} {:>8} {:>9} {:>10} {:>11} {:>9} {:>8}",
        "format", "MB", "load ms", "vs gzip", "decode ms", "C tool ms", "vs C"
    );
    let files: Vec<PathBuf> =
        compressed.iter().map(|(codec, _)| scratch.join(format!("water_box.pdb.{}", codec.extension()))).collect();
    for (file, (_, data)) in files.iter().zip(compressed) {
        std::fs::write(file, data)?;
    }
    // Loads interleaved, one of each format a round, so that the ratios to gzip's do not drift.
    let mut loads = vec![Vec::with_capacity(RUNS); files.len()];
    for _ in 0..RUNS {
        for (times, file) in loads.iter_mut().zip(&files) {
            let start = Instant::now();
            let _ = load_path(file);
            times.push(start.elapsed());
        }
    }
    let loads: Vec<_> = loads.into_iter().map(median).collect();
    for ((&(codec, ref data), file), &load) in compressed.iter().zip(&files).zip(&loads) {
        let decode = median((0..RUNS).map(|_| {
            let start = Instant::now();
            let _ = compression::decompress(codec, &data[..], &mut std::io::sink());
            start.elapsed()
        }));
        let tool = c_tool_ms(codec, file);
        let gzip = loads[0];
        let (tool_text, versus) = match tool {
            Some(t) => (format!("{t:.1}"), format!("{:.2}x", ms(decode) / t)),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{:<8} {:>8.2} {:>9.1} {:>9.2}x {:>11.1} {tool_text:>9} {versus:>8}",
            codec.name(),
            data.len() as f64 / 1e6,
            ms(load),
            ms(load) / ms(gzip),
            ms(decode)
        );
    }
    Ok(())
}

/// The median time of the format's own C tool (named as the format is: `gzip`, `bzip2`, `xz`,
/// `zstd`) decoding `file` to nowhere, where installed.
fn c_tool_ms(codec: Codec, file: &Path) -> Option<f64> {
    let tool = codec.name();
    let times: Option<Vec<_>> = (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            let out = Command::new(tool).arg("-dc").arg(file).stdout(std::process::Stdio::null()).status().ok()?;
            out.success().then(|| start.elapsed())
        })
        .collect();
    Some(ms(median(times?)))
}

fn gemmi_available() -> bool {
    Command::new("python3").args(["-c", "import gemmi"]).output().is_ok_and(|o| o.status.success())
}

/// gemmi's median read time in ms, timed inside Python (interpreter start not counted).
fn gemmi_read_ms(path: &Path) -> Option<f64> {
    let script = format!(
        "import gemmi, time, sys\nts = []\nfor _ in range({RUNS}):\n    t = time.perf_counter()\n    gemmi.read_structure(sys.argv[1])\n    ts.append(time.perf_counter() - t)\nprint(sorted(ts)[len(ts) // 2] * 1000)"
    );
    let out = Command::new("python3").args(["-c", &script]).arg(path).output().ok()?;
    String::from_utf8_lossy(&out.stdout).trim().parse().ok()
}

/// Hostile files (bombs and truncated streams of each compressed format, `compressed` being the
/// water box in each, oversized counts, binary junk), each refused or read: time, and the peak
/// resident memory it added.
fn bad_files(scratch: &Path, compressed: &[(Codec, Vec<u8>)]) -> Result<(), Box<dyn Error>> {
    let mut cases: Vec<(String, PathBuf)> = Vec::new();
    let blanks = vec![b' '; 1 << 20];
    for (codec, whole) in compressed {
        let bomb = scratch.join(format!("bomb.pdb.{}", codec.extension()));
        write_bomb(&compression::compress(*codec, &blanks)?, &bomb, 4096)?;
        cases.push((format!("{} bomb (4 GiB)", codec.name()), bomb));
        let cut = scratch.join(format!("cut.pdb.{}", codec.extension()));
        std::fs::write(&cut, &whole[..whole.len() / 2])?;
        cases.push((format!("{} cut in half", codec.name()), cut));
    }
    for (what, path) in [
        ("GRO count 2147483647", "bad/huge_count.gro"),
        ("garbage atom record", "bad/garbage_atom.pdb"),
        ("cryo-EM CRYST1", "writers/cryo_em_cell.pdb"),
    ] {
        cases.push((what.to_string(), data::file(path)?));
    }
    println!();
    println!("{:<28} {:>9} {:>14} outcome", "bad or odd file", "ms", "peak +MB");
    for (what, path) in cases {
        reset_peak_memory();
        let before = status_bytes("VmRSS:");
        let start = Instant::now();
        let outcome = match load_path(&path) {
            Ok(loaded) => format!("read: {} atoms", loaded.structure.atoms.len()),
            Err(e) => format!("refused: {}", e.to_string().lines().next().unwrap_or("")),
        };
        let elapsed = start.elapsed();
        let peak = match (before, status_bytes("VmHWM:")) {
            (Some(before), Some(peak)) => format!("{:.1}", peak.saturating_sub(before) as f64 / 1e6),
            _ => "-".into(),
        };
        println!("{what:<28} {:>9.1} {peak:>14} {outcome}", ms(elapsed));
    }
    Ok(())
}

/// `members` copies of one compressed stream (of 1 MiB of blanks): a file that decompresses,
/// as its tool reads concatenated streams, to `members` MiB.
fn write_bomb(stream: &[u8], path: &Path, members: usize) -> std::io::Result<()> {
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    for _ in 0..members {
        file.write_all(stream)?;
    }
    file.flush()
}

/// Resets the peak resident size (VmHWM) to the current one (Linux: `clear_refs` 5).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}
