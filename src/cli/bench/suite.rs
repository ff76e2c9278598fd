//! `molfocus bench --suite`: the project's headline figures as one table from one run, on
//! whatever GPU (or CPU rasterizer) the machine has, with its name: frame times of the sharp
//! frame, coverage, lens-mask and the 16- and 64-sample reference in both standard views, lit
//! and flat, their ratios and coverage's quality against the 256-sample reference; then load
//! times, the million-atom frame and the CPU work of its frames that grows with the atoms. It is
//! what anyone with a GPU runs to report numbers.

use super::data;
use crate::cli::stats::{median, ms};
use crate::headless::HeadlessRenderer;
use crate::optics::{Lens, LookAt};
use crate::pixels::quality::{LinearImage, psnr, ssim};
use crate::render::{DepthOfFieldSettings, DofMode, FrameCapture, Shading};
use crate::scene::Molecule;
use bevy::math::Vec3;
use bevy::render::renderer::RenderAdapterInfo;
use std::error::Error;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The standard views of the README: adk_open.pdb seen from +z, focused 120 Å away.
pub(super) const STANDARD_TARGET: Vec3 = Vec3::new(-3.7, 9.6, 14.3);
pub(super) const STANDARD_EYE: Vec3 = Vec3::new(-3.7, 9.6, 134.3);
pub(super) const STANDARD_VIEWS: [(&str, f32); 2] = [("moderate", 10.0), ("strong", 30.0)];
const LENS_MASK_SAMPLES: u32 = 64;
const QUALITY_REFERENCE_SAMPLES: u32 = 256;

pub fn run(sizes: &[(u32, u32)], frames: usize) -> Result<(), Box<dyn Error>> {
    let adk = Molecule::new("adk_open.pdb", data::load("adk_open.pdb")?);
    let (w0, h0) = sizes[0];
    let mut renderer = HeadlessRenderer::new(w0, h0)?;
    renderer.set_molecule(adk);
    println!("molfocus bench --suite on {}", device_name(&mut renderer));
    println!();
    println!(
        "{:<9} {:<5} {:>9} {:>8} {:>9} {:>10} {:>9} {:>9} {:>7} {:>7} {:>8} {:>8} {:>7} {:>7}",
        "view",
        "light",
        "size",
        "sharp",
        "coverage",
        "lens-mask",
        "ref-16",
        "ref-64",
        "cov/",
        "lit/",
        "mask/",
        "mask/",
        "cov",
        "cov"
    );
    println!(
        "{:<9} {:<5} {:>9} {:>8} {:>9} {:>10} {:>9} {:>9} {:>7} {:>7} {:>8} {:>8} {:>7} {:>7}",
        "", "", "", "ms", "ms", "64 ms", "ms", "ms", "sharp", "flat", "ref-16", "ref-64", "SSIM", "PSNR"
    );
    for &(width, height) in sizes {
        renderer.resize(width, height)?;
        let look = LookAt { eye: STANDARD_EYE, target: STANDARD_TARGET, up: Vec3::Y, fov_y_degrees: 40.0 };
        renderer.set_camera(&look)?;
        for (view, aperture) in STANDARD_VIEWS {
            let lens = Lens { focus_distance: 120.0, aperture_radius: aperture };
            let rows = measure(&mut renderer, lens, frames, (width, height) == sizes[0])?;
            let flat_coverage = rows[0].coverage;
            for (shading, row) in SHADINGS.into_iter().zip(rows) {
                let ratio = |a: Duration, b: Duration| format!("{:.2}", a.as_secs_f64() / b.as_secs_f64());
                let (quality_ssim, quality_psnr) =
                    row.quality.map_or(("-".into(), "-".into()), |(s, p)| (format!("{s:.3}"), format!("{p:.1}")));
                println!(
                    "{view:<9} {:<5} {:>9} {:>8.1} {:>9.1} {:>10.1} {:>9.1} {:>9.1} {:>7} {:>7} {:>8} {:>8} {quality_ssim:>7} {quality_psnr:>7}",
                    if shading == Shading::Lit { "lit" } else { "flat" },
                    format!("{width}x{height}"),
                    ms(row.sharp),
                    ms(row.coverage),
                    ms(row.lens_mask),
                    ms(row.reference_16),
                    ms(row.reference_64),
                    ratio(row.coverage, row.sharp),
                    ratio(row.coverage, flat_coverage),
                    ratio(row.lens_mask, row.reference_16),
                    ratio(row.lens_mask, row.reference_64),
                );
            }
        }
    }
    println!();
    println!(
        "(sharp and coverage: medians of {frames} rounds drawing the four of them in turn, so that the ratios hold while the machine's speed drifts; lens-mask: median of {} frames; the references over one frame each; coverage's quality against the {QUALITY_REFERENCE_SAMPLES}-sample reference at the first size)",
        lens_mask_frames(frames)
    );
    println!();
    loads_and_a_million_atoms(&mut renderer, sizes[0], frames)
}

struct Row {
    sharp: Duration,
    coverage: Duration,
    lens_mask: Duration,
    reference_16: Duration,
    reference_64: Duration,
    /// Coverage's SSIM and PSNR against the quality reference, where measured.
    quality: Option<(f64, f64)>,
}

pub(super) fn settings(mode: DofMode, lens: Lens, samples: u32) -> Option<DepthOfFieldSettings> {
    (mode != DofMode::Off).then_some(DepthOfFieldSettings::new(mode, lens, samples))
}

/// Median frame time of a mode drawn again and again.
fn timed(
    renderer: &mut HeadlessRenderer,
    settings: Option<DepthOfFieldSettings>,
    frames: usize,
) -> Result<(Duration, FrameCapture), Box<dyn Error>> {
    renderer.set_depth_of_field(settings)?;
    let frame = renderer.render()?;
    renderer.set_benchmark_mode(true);
    let time = median((0..frames).map(|_| renderer.timed_frame()));
    renderer.set_benchmark_mode(false);
    Ok((time, frame))
}

/// The reference accumulates its samples once per setting: timed over that one frame.
pub(super) fn reference(
    renderer: &mut HeadlessRenderer,
    lens: Lens,
    samples: u32,
) -> Result<(Duration, FrameCapture), Box<dyn Error>> {
    renderer.set_depth_of_field(settings(DofMode::Reference, lens, samples))?;
    let start = Instant::now();
    let frame = renderer.render()?;
    Ok((start.elapsed(), frame))
}

/// The shadings of the table, flat first (the lit/flat ratio's denominator).
const SHADINGS: [Shading; 2] = [Shading::Flat, Shading::Lit];

/// Lens-mask frames are slow on a CPU rasterizer: fewer of them.
fn lens_mask_frames(frames: usize) -> usize {
    frames.div_ceil(3)
}

/// Median frame times of several (shading, depth of field) settings drawn in turn, one frame
/// of each per round, so that the machine's drift (a CPU rasterizer's frame times wander by
/// tens of percent over a minute) falls on all of them alike and their ratios hold. Returns
/// the times and a frame of each.
fn timed_in_turn(
    renderer: &mut HeadlessRenderer,
    variants: &[(Shading, Option<DepthOfFieldSettings>)],
    rounds: usize,
) -> Result<Vec<(Duration, FrameCapture)>, Box<dyn Error>> {
    let mut frames = Vec::new();
    for &(shading, settings) in variants {
        renderer.set_shading(shading);
        renderer.set_depth_of_field(settings)?;
        frames.push(renderer.render()?);
    }
    renderer.set_benchmark_mode(true);
    let mut times = vec![Vec::with_capacity(rounds); variants.len()];
    for _ in 0..rounds {
        for (&(shading, settings), times) in variants.iter().zip(&mut times) {
            renderer.set_shading(shading);
            renderer.set_depth_of_field(settings)?;
            times.push(renderer.timed_frame());
        }
    }
    renderer.set_benchmark_mode(false);
    Ok(times.into_iter().map(median).zip(frames).collect())
}

/// Both shadings' rows of one view: sharp and coverage frames drawn in turn, then lens-mask and
/// the references per shading.
fn measure(
    renderer: &mut HeadlessRenderer,
    lens: Lens,
    frames: usize,
    quality: bool,
) -> Result<[Row; 2], Box<dyn Error>> {
    let coverage = settings(DofMode::Coverage, lens, 1);
    let variants: Vec<(Shading, Option<DepthOfFieldSettings>)> =
        SHADINGS.into_iter().flat_map(|shading| [(shading, None), (shading, coverage)]).collect();
    let timed_frames = timed_in_turn(renderer, &variants, frames)?;
    let mut row = |index: usize| -> Result<Row, Box<dyn Error>> {
        let [(sharp, _), (coverage, coverage_frame)] = &timed_frames[2 * index..2 * index + 2] else {
            unreachable!("a sharp and a coverage frame per shading")
        };
        renderer.set_shading(SHADINGS[index]);
        let (lens_mask, _) =
            timed(renderer, settings(DofMode::LensMask, lens, LENS_MASK_SAMPLES), lens_mask_frames(frames))?;
        let (reference_16, _) = reference(renderer, lens, 16)?;
        let (reference_64, _) = reference(renderer, lens, 64)?;
        let quality = if quality {
            let (_, truth) = reference(renderer, lens, QUALITY_REFERENCE_SAMPLES)?;
            let image = |f: &FrameCapture| LinearImage::from_srgb8(&f.rgba, f.width, f.height);
            let (ours, truth) = (image(coverage_frame), image(&truth));
            Some((ssim(&ours, &truth, None), psnr(&ours, &truth, None)))
        } else {
            None
        };
        Ok(Row { sharp: *sharp, coverage: *coverage, lens_mask, reference_16, reference_64, quality })
    };
    Ok([row(0)?, row(1)?])
}

/// Read times of the project's larger test files, and the frames of a million atoms.
fn loads_and_a_million_atoms(
    renderer: &mut HeadlessRenderer,
    (width, height): (u32, u32),
    frames: usize,
) -> Result<(), Box<dyn Error>> {
    for file in ["adk_oplsaa.pdb", "adk_oplsaa.gro", "writers/water_box_gemmi.pdb.gz"] {
        let start = Instant::now();
        let loaded = data::load(file)?;
        println!("load {file}: {} atoms in {:.1} ms", loaded.structure.atoms.len(), ms(start.elapsed()));
    }
    let box_ = data::load("adk_oplsaa.pdb")?;
    let million = Arc::new(box_.structure.replicate(21));
    let (centre, radius) = million.bounding_sphere().unwrap_or_default();
    let atoms = million.atoms.len();
    renderer.resize(width, height)?;
    renderer.set_shading(Shading::Lit);
    renderer.set_camera(&LookAt::framing(centre, radius + 2.0, 40.0, width as f32 / height as f32))?;
    let start = Instant::now();
    renderer.set_molecule(Molecule { structure: million.clone(), ..Molecule::new("million", box_) });
    renderer.update_main_world();
    let spawn = start.elapsed();
    let (sharp, _) = timed(renderer, None, frames)?;
    let lens = Lens { focus_distance: radius * 2.5, aperture_radius: 10.0 };
    let (coverage, _) = timed(renderer, settings(DofMode::Coverage, lens, 1), frames)?;
    println!(
        "{atoms} atoms (adk_oplsaa x 21): spawn {:.0} ms; {width}x{height} lit: sharp {:.0} ms, coverage {:.0} ms",
        ms(spawn),
        ms(sharp),
        ms(coverage)
    );
    million_cpu_parts(&million, centre);
    Ok(())
}

/// The CPU work of a frame that grows with the atoms, each part alone (medians of 5): the draw
/// order (view depths and their sort, when the camera or the atoms move in coverage and
/// lens-mask) and the ambient occlusion (each trajectory frame, off the frame loop in the window).
fn million_cpu_parts(structure: &crate::structure::Structure, centre: Vec3) {
    let spheres: Vec<bevy::math::Vec4> =
        structure.atoms.iter().map(|a| a.position.extend(a.element.vdw_radius_angstrom())).collect();
    let time = |work: &mut dyn FnMut()| {
        let runs: Vec<Duration> = (0..5)
            .map(|_| {
                let start = Instant::now();
                work();
                start.elapsed()
            })
            .collect();
        median(runs)
    };
    let (eye, forward) = (centre + Vec3::Z * 500.0, -Vec3::Z);
    let mut sorter = crate::render::draw::depth_order::DepthSorter::default();
    let order = time(&mut || {
        std::hint::black_box(sorter.back_to_front(spheres.iter().map(|s| forward.dot(s.truncate() - eye))));
    });
    let settings = crate::occlusion::OcclusionSettings { enabled: true, ..Default::default() };
    let occlusion = time(&mut || {
        std::hint::black_box(settings.packed(&spheres));
    });
    println!(
        "per-frame CPU work at {} atoms: draw order (depths and sort) {:.0} ms, ambient occlusion {:.0} ms",
        spheres.len(),
        ms(order),
        ms(occlusion)
    );
}

pub(super) fn device_name(renderer: &mut HeadlessRenderer) -> String {
    let world = renderer.world_mut();
    world.get_resource::<RenderAdapterInfo>().map_or_else(
        || "an unnamed device".to_string(),
        |info| format!("{} ({:?}, driver {} {})", info.name, info.device_type, info.driver, info.driver_info),
    )
}
