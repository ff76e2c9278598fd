//! `molfocus compare`: the same view in every depth-of-field mode, against the accumulation
//! reference, with numbers (docs/method.md "How quality is measured"): frame time, PSNR and
//! SSIM over the whole image and over the silhouette band, and the sample count at which the
//! reference itself reaches the coverage mode's quality.

use super::args::{SceneArgs, check_samples};
use super::io::{load_molecule, report_lens_mask, save_png};
use super::stats::median;
use crate::headless::HeadlessRenderer;
use crate::optics::NEAR_PLANE_ANGSTROM;
use crate::quality::{LinearImage, psnr, silhouette_band, ssim};
use crate::render::{DepthOfFieldSettings, DofMode, FrameCapture};
use clap::Args;
use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// `molfocus compare`: one view in several modes against the many-sample reference.
#[derive(Args)]
pub struct CompareArgs {
    /// Structure file.
    file: PathBuf,
    #[command(flatten)]
    scene: SceneArgs,
    /// Lens samples of the reference the modes are measured against.
    #[arg(long, default_value_t = 1024)]
    reference_samples: u32,
    /// Lens samples of the lens-mask mode.
    #[arg(long, default_value_t = 64)]
    lens_samples: u32,
    /// Timed frames per mode (the reference is timed over one frame).
    #[arg(long, default_value_t = 5)]
    frames: usize,
    /// Silhouette band: pixels within this many pixels of a depth discontinuity.
    #[arg(long, default_value_t = 3)]
    band_radius: u32,
    /// Write each mode's image and its difference to the reference (x4) here.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the results as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Depth discontinuities of at least this many Å bound the silhouette band.
const BAND_DEPTH_JUMP: f32 = 2.0;

struct Row {
    mode: String,
    frame_time: Duration,
    psnr: f64,
    ssim: f64,
    band_psnr: f64,
    band_ssim: f64,
}

fn image_of(frame: &FrameCapture) -> LinearImage {
    LinearImage::from_srgb8(&frame.rgba, frame.width, frame.height)
}

/// Renders the modes and prints their times and image quality.
pub fn run(args: CompareArgs) -> Result<(), Box<dyn Error>> {
    if args.frames == 0 || !(1..=crate::optics::MAX_SAMPLES).contains(&args.reference_samples) {
        return Err("--frames must be positive and --reference-samples 1..=65536".into());
    }
    let lens_samples = check_samples(Some(args.lens_samples.into()), DofMode::LensMask)
        .map_err(|e| e.to_string().replace("--samples", "--lens-samples"))?;
    let molecule = load_molecule(Some(&args.file))?;
    let look = args.scene.look_at(&molecule.structure)?;
    let lens = args.scene.lens.lens(&look, &molecule.structure)?;
    let mut renderer = args.scene.renderer(molecule)?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let settings =
        |mode, samples| Some(DepthOfFieldSettings::new(mode, lens, samples)).filter(|_| mode != DofMode::Off);

    // The pinhole depth buffer gives the silhouette band.
    renderer.set_depth_of_field(None)?;
    let pinhole = renderer.render()?;
    let view_depth: Vec<f32> =
        pinhole.depth.iter().map(|&d| if d > 0.0 { NEAR_PLANE_ANGSTROM / d } else { f32::INFINITY }).collect();
    let band = silhouette_band(&view_depth, pinhole.width, pinhole.height, args.band_radius, BAND_DEPTH_JUMP);

    let timed_reference =
        |renderer: &mut HeadlessRenderer, samples| -> Result<(FrameCapture, Duration), Box<dyn Error>> {
            renderer.set_depth_of_field(settings(DofMode::Reference, samples))?;
            let start = Instant::now();
            let frame = renderer.render()?;
            Ok((frame, start.elapsed()))
        };
    let (reference_frame, reference_time) = timed_reference(&mut renderer, args.reference_samples)?;
    let reference = image_of(&reference_frame);
    let score = |frame: &FrameCapture, mode: String, frame_time| {
        let image = image_of(frame);
        Row {
            mode,
            frame_time,
            psnr: psnr(&image, &reference, None),
            ssim: ssim(&image, &reference, None),
            band_psnr: psnr(&image, &reference, Some(&band)),
            band_ssim: ssim(&image, &reference, Some(&band)),
        }
    };
    let mut rows = Vec::new();
    let save = |name: &str, frame: &FrameCapture| -> Result<(), Box<dyn Error>> {
        if let Some(dir) = &args.out {
            save_png(&frame.to_image(), &dir.join(format!("{name}.png")))?;
            let diff = image_of(frame).diff_srgb8(&reference, 4.0);
            let diff = image::RgbaImage::from_raw(frame.width, frame.height, diff).expect("same size");
            save_png(&diff, &dir.join(format!("{name}-diff.png")))?;
        }
        Ok(())
    };
    for mode in [DofMode::Off, DofMode::Coverage, DofMode::BevyGaussian, DofMode::BevyBokeh] {
        renderer.set_depth_of_field(settings(mode, 1))?;
        let frame = renderer.render()?;
        renderer.set_benchmark_mode(true);
        let times: Vec<Duration> = (0..args.frames).map(|_| renderer.timed_frame()).collect();
        renderer.set_benchmark_mode(false);
        save(mode.name(), &frame)?;
        rows.push(score(&frame, mode.name().to_string(), median(times)));
    }
    let lens_mask_name = format!("lens-mask-{}", args.lens_samples);
    {
        renderer.set_depth_of_field(settings(DofMode::LensMask, lens_samples))?;
        let frame = renderer.render()?;
        if let Some(stats) = &frame.lens_mask {
            report_lens_mask(stats);
        }
        renderer.set_benchmark_mode(true);
        let times: Vec<Duration> = (0..args.frames).map(|_| renderer.timed_frame()).collect();
        renderer.set_benchmark_mode(false);
        save(&lens_mask_name, &frame)?;
        rows.push(score(&frame, lens_mask_name.clone(), median(times)));
    }
    save("reference", &reference_frame)?;
    let coverage_ssim = rows[1].ssim;
    let coverage_time = rows[1].frame_time;

    // The reference's own convergence: the fewest samples that match the coverage mode.
    let mut ladder = Vec::new();
    let mut samples = 1;
    while samples < args.reference_samples {
        let (frame, time) = timed_reference(&mut renderer, samples)?;
        ladder.push(score(&frame, format!("reference-{samples}"), time));
        samples *= 2;
    }
    let equal = ladder.iter().find(|r| r.ssim >= coverage_ssim);
    rows.push(Row {
        mode: format!("reference-{}", args.reference_samples),
        frame_time: reference_time,
        psnr: f64::INFINITY,
        ssim: 1.0,
        band_psnr: f64::INFINITY,
        band_ssim: 1.0,
    });

    let band_pixels = band.iter().filter(|&&b| b).count();
    let speedup = equal.map(|e| e.frame_time.as_secs_f64() / coverage_time.as_secs_f64());
    let sharp_time = rows[0].frame_time;
    if args.json {
        println!("{}", to_json(&rows, &ladder, equal, speedup, band_pixels));
    } else {
        println!(
            "molfocus compare: {}x{}, focus {:.1} Å, aperture {:.2} Å, against a {}-sample reference; band {} px ({} pixels)",
            pinhole.width,
            pinhole.height,
            lens.focus_distance,
            lens.aperture_radius,
            args.reference_samples,
            args.band_radius,
            band_pixels
        );
        println!();
        print!("{}", table(rows.iter().chain(&ladder)));
        println!();
        println!("coverage frame time: {:.2}x the sharp frame", coverage_time.as_secs_f64() / sharp_time.as_secs_f64());
        let lens_mask = rows.iter().find(|r| r.mode == lens_mask_name);
        let same_samples = ladder.iter().find(|r| r.mode == format!("reference-{}", args.lens_samples));
        let sixteen = ladder.iter().find(|r| r.mode == "reference-16");
        if let (Some(m), Some(r)) = (lens_mask, same_samples) {
            println!(
                "{lens_mask_name}: {:.1} ms, {:.2}x the frame time of the reference with the same samples",
                m.frame_time.as_secs_f64() * 1000.0,
                m.frame_time.as_secs_f64() / r.frame_time.as_secs_f64()
            );
        }
        if let (Some(m), Some(r)) = (lens_mask, sixteen) {
            println!(
                "{lens_mask_name} / reference-16 frame time: {:.2}",
                m.frame_time.as_secs_f64() / r.frame_time.as_secs_f64()
            );
        }
        match (equal, speedup) {
            (Some(e), Some(s)) => println!(
                "the reference first matches coverage's SSIM {:.4} at {} ({:.4}, {:.1} ms): equal-quality speed-up {s:.1}x",
                coverage_ssim,
                e.mode,
                e.ssim,
                e.frame_time.as_secs_f64() * 1000.0
            ),
            _ => println!(
                "no reference below {} samples reaches coverage's SSIM {coverage_ssim:.4}",
                args.reference_samples
            ),
        }
    }
    Ok(())
}

fn table<'a>(rows: impl Iterator<Item = &'a Row>) -> String {
    let mut out = format!(
        "{:<16} {:>11} {:>9} {:>8} {:>11} {:>10}\n",
        "mode", "frame ms", "PSNR dB", "SSIM", "band PSNR", "band SSIM"
    );
    for r in rows {
        let _ = writeln!(
            out,
            "{:<16} {:>11.2} {:>9.2} {:>8.4} {:>11.2} {:>10.4}",
            r.mode,
            r.frame_time.as_secs_f64() * 1000.0,
            r.psnr,
            r.ssim,
            r.band_psnr,
            r.band_ssim
        );
    }
    out
}

fn to_json(rows: &[Row], ladder: &[Row], equal: Option<&Row>, speedup: Option<f64>, band_pixels: usize) -> String {
    let number = |v: f64| if v.is_finite() { format!("{v:.6}") } else { "null".into() };
    let row = |r: &Row| {
        format!(
            "{{\"mode\":\"{}\",\"frame_ms\":{},\"psnr\":{},\"ssim\":{},\"band_psnr\":{},\"band_ssim\":{}}}",
            r.mode,
            number(r.frame_time.as_secs_f64() * 1000.0),
            number(r.psnr),
            number(r.ssim),
            number(r.band_psnr),
            number(r.band_ssim)
        )
    };
    format!(
        "{{\"modes\":[{}],\"reference_ladder\":[{}],\"equal_quality_reference\":{},\"equal_quality_speedup\":{},\"band_pixels\":{band_pixels}}}",
        rows.iter().map(row).collect::<Vec<_>>().join(","),
        ladder.iter().map(row).collect::<Vec<_>>().join(","),
        equal.map_or("null".into(), |e| format!("\"{}\"", e.mode)),
        speedup.map_or("null".into(), number)
    )
}
