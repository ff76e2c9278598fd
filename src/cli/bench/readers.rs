//! `molfocus bench --readers`: how fast the structure readers read real files, side by side
//! with gemmi's `read_structure` in the same run (through Python, when `import gemmi` works),
//! and how fast and how frugally the bad files are refused.
//!
//! Gzipped inputs are inflated to a temporary folder first, so that both readers parse the
//! same plain text and the figures compare parsers, not inflaters.

use super::status_bytes;
use crate::cli::stats::{median, ms};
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
    "tests/data/adk_open.pdb",
    "tests/data/adk_oplsaa.pdb",
    "tests/data/adk_oplsaa.gro",
    "tests/data/writers/water_box_gemmi.pdb.gz",
    "tests/data/writers/water_box_mdtraj.pdb.gz",
    "tests/data/writers/water_box_gemmi.cif.gz",
    "tests/data/writers/adk_oplsaa_gemmi.cif.gz",
];

pub fn run(files: Vec<PathBuf>) -> Result<(), Box<dyn Error>> {
    let files: Vec<PathBuf> = if files.is_empty() { DEFAULT_FILES.iter().map(PathBuf::from).collect() } else { files };
    let scratch = std::env::temp_dir().join(format!("molfocus-bench-readers-{}", std::process::id()));
    std::fs::create_dir_all(&scratch)?;
    let result = compare_readers(&files, &scratch).and_then(|()| bad_files(&scratch));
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

/// Hostile files (truncated, oversized counts, gzip bombs, binary junk), each refused or read: time, and the peak
/// resident memory it added.
fn bad_files(scratch: &Path) -> Result<(), Box<dyn Error>> {
    let bomb = scratch.join("bomb.pdb.gz");
    write_gzip_bomb(&bomb, 4096)?;
    let cases: [(&str, PathBuf); 4] = [
        ("gzip bomb (4 GiB inflated)", bomb),
        ("GRO count 2147483647", PathBuf::from("tests/data/bad/huge_count.gro")),
        ("garbage atom record", PathBuf::from("tests/data/bad/garbage_atom.pdb")),
        ("cryo-EM CRYST1", PathBuf::from("tests/data/writers/cryo_em_cell.pdb")),
    ];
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

/// `members` gzip members of 1 MiB of blanks each: 1 KiB on disk per MiB inflated.
fn write_gzip_bomb(path: &Path, members: usize) -> std::io::Result<()> {
    let mut member = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    member.write_all(&vec![b' '; 1 << 20])?;
    let member = member.finish()?;
    let mut file = std::io::BufWriter::new(std::fs::File::create(path)?);
    for _ in 0..members {
        file.write_all(&member)?;
    }
    file.flush()
}

/// Resets the peak resident size (VmHWM) to the current one (Linux: `clear_refs` 5).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}
