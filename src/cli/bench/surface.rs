//! `molfocus bench surface`: what a solvent-excluded surface costs. Its build (the signed
//! distance grid, `surface::ses`) at the default resolution for its size, with the 1.4 Å probe:
//! adenylate kinase (3,341 atoms), the protein of adk_oplsaa, copies of adenylate kinase tiled
//! to 10,000 and 30,000 atoms, beside PyMOL's surface of the same atoms in the same run where
//! PyMOL is installed (`show surface` then `png ..., ray=1`, less the same without the
//! surface); its rebuild per frame of adk_dims.dcd; and the frame in each depth-of-field mode
//! against the cartoon's, drawn in turn.

use super::data;
use crate::cli::stats::{median, ms};
use crate::headless::HeadlessRenderer;
use crate::optics::{DofMode, Lens, LookAt};
use crate::render::DepthOfFieldSettings;
use crate::representation::style::Representation;
use crate::scene::Molecule;
use crate::selection::Selection;
use crate::structure::Structure;
use crate::surface::{default_resolution, ses};
use glam::Vec4;
use std::error::Error;
use std::time::{Duration, Instant};

/// The atoms' spheres: centre and van der Waals radius, Å.
fn spheres(structure: &Structure, atoms: impl Iterator<Item = usize>) -> Vec<Vec4> {
    atoms
        .map(|i| {
            let atom = &structure.atoms[i];
            atom.position.extend(atom.element.vdw_radius_angstrom())
        })
        .collect()
}

/// A minimal PDB of some atoms of a structure (for PyMOL): name, residue, chain, position,
/// element.
fn pdb_text(structure: &Structure, atoms: &[usize]) -> String {
    let mut out = String::new();
    for (k, &i) in atoms.iter().enumerate() {
        let a = &structure.atoms[i];
        let residue = &structure.residues[a.residue as usize];
        let p = a.position;
        out += &format!(
            "ATOM  {:>5} {:<4} {:>3} A{:>4}    {:>8.3}{:>8.3}{:>8.3}  1.00  0.00          {:>2}\n",
            (k + 1) % 100_000,
            a.name.as_str(),
            residue.name.as_str(),
            residue.number % 10_000,
            p.x,
            p.y,
            p.z,
            a.element.symbol()
        );
    }
    out + "END\n"
}

/// PyMOL's surface of a PDB file, ms: `show surface` and a ray-traced PNG of `size`, less the
/// same without the surface, the faster of two runs each; None where PyMOL does not run.
fn pymol_surface(path: &std::path::Path, (width, height): (u32, u32)) -> Option<f64> {
    let script = r#"
import sys, time
import pymol
pymol.finish_launching(["pymol", "-cq"])
from pymol import cmd
path, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def run(surface):
    cmd.reinitialize()
    cmd.load(path, "m")
    cmd.hide("everything")
    cmd.show("cartoon")
    cmd.orient()
    start = time.perf_counter()
    if surface:
        cmd.show("surface")
    cmd.png(path + ".png", width=width, height=height, ray=1)
    return time.perf_counter() - start
base = min(run(False) for _ in range(2))
surface = min(run(True) for _ in range(2))
print((surface - base) * 1000.0)
"#;
    let output = std::process::Command::new("python3")
        .args(["-c", script, &path.to_string_lossy(), &width.to_string(), &height.to_string()])
        .output()
        .ok()?;
    let _ = std::fs::remove_file(path.with_extension("pdb.png"));
    String::from_utf8_lossy(&output.stdout).lines().last()?.trim().parse().ok()
}

pub fn run(size: (u32, u32), frames: usize) -> Result<(), Box<dyn Error>> {
    let adk = data::load("adk_open.pdb")?.structure;
    let solvated = data::load("adk_oplsaa.pdb")?.structure;
    let protein: Vec<usize> =
        "protein".parse::<Selection>()?.evaluate(&solvated).indices().map(|i| i as usize).collect();
    let (tiled_3, tiled_9) = (adk.replicate(3), adk.replicate(9));
    let all = |s: &Structure| (0..s.atoms.len()).collect::<Vec<_>>();
    let cases = [
        ("adk_open.pdb", &adk, all(&adk)),
        ("adk_oplsaa.pdb protein", &solvated, protein),
        ("adk_open.pdb x 3", &tiled_3, all(&tiled_3)),
        ("adk_open.pdb x 9", &tiled_9, all(&tiled_9)),
    ];
    println!("molfocus bench surface (solvent-excluded, probe 1.4 Å; the grid's values on every core)");
    println!();
    println!(
        "{:<26} {:>8} {:>8} {:>12} {:>10} {:>9} {:>11} {:>10} {:>8}",
        "structure", "atoms", "grid Å", "grid points", "median ms", "fastest", "inside %", "PyMOL ms", "PyMOL /"
    );
    let folder = std::env::temp_dir().join(format!("molfocus-bench-surface-{}", std::process::id()));
    std::fs::create_dir_all(&folder)?;
    for (name, structure, indices) in &cases {
        let atoms = spheres(structure, indices.iter().copied());
        let atoms = &atoms;
        let spacing = default_resolution(atoms.len());
        let runs = if atoms.len() > 20_000 { 3 } else { 7 };
        let mut last = None;
        let times: Vec<Duration> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                last = Some(std::hint::black_box(ses::solvent_excluded(atoms, 1.4, spacing)));
                start.elapsed()
            })
            .collect();
        let field = last.expect("runs > 0")?;
        let fastest = times.iter().min().copied().unwrap_or_default();
        let inside = field.values.iter().filter(|v| **v < 0.0).count() as f64 / field.values.len() as f64;
        let pdb = folder.join(format!("{}.pdb", name.replace([' ', '.'], "_")));
        std::fs::write(&pdb, pdb_text(structure, indices))?;
        let median = ms(median(times));
        let (pymol, ratio) = match pymol_surface(&pdb, size) {
            Some(p) => (format!("{p:.0}"), format!("{:.1}", p / median)),
            None => ("-".into(), "-".into()),
        };
        println!(
            "{name:<26} {:>8} {spacing:>8.1} {:>12} {median:>10.1} {:>9.1} {:>11.1} {pymol:>10} {ratio:>8}",
            atoms.len(),
            field.values.len(),
            ms(fastest),
            100.0 * inside
        );
    }
    let _ = std::fs::remove_dir_all(&folder);
    println!(
        "(medians of 7 runs, 3 past 20,000 atoms, and the fastest; PyMOL: its surface and a {}x{} ray-traced image less the same without, the faster of two; - where it is not installed)",
        size.0, size.1
    );
    println!();
    trajectory_rebuild()?;
    println!();
    mode_frames(size, frames)
}

/// The surface rebuilt for frames of adk_dims.dcd over adk_open.pdb, as playback rebuilds it.
fn trajectory_rebuild() -> Result<(), Box<dyn Error>> {
    let loaded = data::load("adk_open.pdb")?;
    let structure = &loaded.structure;
    let mut trajectory = crate::trajectory::open(&data::file("adk_dims.dcd")?, structure.atoms.len())?;
    let atoms: Vec<u32> = (0..structure.atoms.len() as u32).collect();
    let mut positions = Vec::new();
    let count = trajectory.source.frame_count().min(20);
    let mut times = Vec::with_capacity(count);
    for frame in 0..count {
        trajectory.source.read_frame(frame, &mut positions)?;
        let spheres = positions.iter().zip(&structure.atoms).map(|(p, a)| p.extend(a.element.vdw_radius_angstrom()));
        let group = [(atoms.clone(), spheres.collect())];
        let start = Instant::now();
        let built = crate::scene::surface::build(&group, 1.4, None);
        times.push(start.elapsed());
        std::hint::black_box(built);
    }
    println!("rebuild per trajectory frame: adk_dims.dcd over adk_open.pdb, {} atoms, {count} frames", atoms.len());
    println!(
        "median {:.1} ms, fastest {:.1} ms",
        ms(median(times.clone())),
        ms(times.iter().min().copied().unwrap_or_default())
    );
    Ok(())
}

/// The frame of adk_open.pdb as a surface against its cartoon in each mode, drawn in turn: the
/// standard view's depth of field (focus on the centre, an aperture of a quarter of the
/// molecule's radius).
fn mode_frames((width, height): (u32, u32), frames: usize) -> Result<(), Box<dyn Error>> {
    let loaded = data::load("adk_open.pdb")?;
    let (centre, radius) = loaded.structure.bounding_sphere().unwrap_or_default();
    let mut renderer = HeadlessRenderer::new(width, height)?;
    let look = LookAt::framing(centre, radius, 40.0, width as f32 / height as f32);
    renderer.set_camera(&look)?;
    renderer.set_molecule(Molecule::new("adk", loaded));
    let lens = Lens { focus_distance: look.eye.distance(look.target), aperture_radius: radius * 0.25 };
    let style = |texts: &[&str]| -> Result<Representation, Box<dyn Error>> {
        let mut r = Representation::default();
        for t in texts {
            r.add(t)?;
        }
        Ok(r)
    };
    let styles = [style(&["cartoon"])?, style(&["surface"])?];
    // (The reference adds its samples over frames; a frame of it is a few sharp frames.)
    let modes = [(DofMode::Off, 1), (DofMode::Coverage, 1), (DofMode::LensMask, 64)];
    println!(
        "frames of adk_open.pdb at {width}x{height}, focus {:.0} Å, aperture {:.1} Å",
        lens.focus_distance, lens.aperture_radius
    );
    println!("{:<12} {:>12} {:>12} {:>10}", "mode", "cartoon ms", "surface ms", "/ cartoon");
    renderer.set_benchmark_mode(true);
    for (mode, samples) in modes {
        renderer.set_depth_of_field(Some(DepthOfFieldSettings::new(mode, lens, samples)))?;
        let mut times = [Vec::new(), Vec::new()];
        for _ in 0..frames {
            for (style, times) in styles.iter().zip(&mut times) {
                renderer.set_style(style.clone());
                renderer.timed_frame();
                times.push(renderer.timed_frame());
            }
        }
        let [cartoon, surface] = times.map(median);
        let name = if samples > 1 { format!("{}-{samples}", mode.name()) } else { mode.name().to_string() };
        println!(
            "{name:<12} {:>12.1} {:>12.1} {:>10.2}",
            ms(cartoon),
            ms(surface),
            surface.as_secs_f64() / cartoon.as_secs_f64()
        );
    }
    renderer.set_benchmark_mode(false);
    println!("(medians of {frames} rounds drawing each style in turn after one settling frame)");
    Ok(())
}
