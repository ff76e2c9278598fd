//! `molfocus compare`: the same view in every depth-of-field mode, against the accumulation
//! reference, with numbers (docs/method.md "How quality is measured"): frame time, PSNR and
//! SSIM over the whole image and over the silhouette band, and the sample count at which the
//! reference itself reaches the coverage mode's quality.

use super::args::{SceneArgs, check_samples};
use super::io::{load_molecule, report_lens_mask, save_png};
use super::stats::{median, ms};
use crate::headless::HeadlessRenderer;
use crate::pixels::quality::{LinearImage, psnr, silhouette_band, ssim};
use crate::render::{DepthOfFieldSettings, DofMode, FrameCapture};
use clap::Args;
use serde::Serialize;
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

/// One mode's image scored against the reference (PSNR infinite where it is the reference;
/// JSON writes it as null).
#[derive(Serialize, Clone, Debug)]
struct Row {
    mode: String,
    frame_ms: f64,
    psnr: f64,
    ssim: f64,
    band_psnr: f64,
    band_ssim: f64,
}

/// Every mode of one view against the reference, and the reference's own convergence.
#[derive(Serialize)]
struct Report {
    /// sharp, coverage, the two Bevy baselines, lens-mask, the reference itself.
    modes: Vec<Row>,
    /// The reference at 1, 2, 4, ... samples, below the measuring reference's count.
    reference_ladder: Vec<Row>,
    /// The first rung of the ladder that reaches coverage's SSIM.
    equal_quality_reference: Option<String>,
    /// That rung's frame time over coverage's.
    equal_quality_speedup: Option<f64>,
    band_pixels: usize,
    #[serde(skip)]
    header: String,
    #[serde(skip)]
    lens_mask_samples: u32,
    #[serde(skip)]
    reference_samples: u32,
}

impl Report {
    fn mode(&self, mode: DofMode) -> &Row {
        row_of(&self.modes, mode)
    }

    fn rung(&self, samples: u32) -> Option<&Row> {
        self.reference_ladder.iter().find(|r| r.mode == format!("reference-{samples}"))
    }

    fn text(&self) -> String {
        let mut out = format!("{}\n\n", self.header);
        out.push_str(&table(self.modes.iter().chain(&self.reference_ladder)));
        let (sharp, coverage, mask) =
            (self.mode(DofMode::Off), self.mode(DofMode::Coverage), self.mode(DofMode::LensMask));
        let _ = writeln!(out, "\ncoverage frame time: {:.2}x the sharp frame", coverage.frame_ms / sharp.frame_ms);
        if let Some(r) = self.rung(self.lens_mask_samples) {
            let _ = writeln!(
                out,
                "{}: {:.1} ms, {:.2}x the frame time of the reference with the same samples",
                mask.mode,
                mask.frame_ms,
                mask.frame_ms / r.frame_ms
            );
        }
        if let Some(r) = self.rung(16) {
            let _ = writeln!(out, "{} / reference-16 frame time: {:.2}", mask.mode, mask.frame_ms / r.frame_ms);
        }
        let equal = self
            .equal_quality_reference
            .as_ref()
            .and_then(|name| self.reference_ladder.iter().find(|r| &r.mode == name));
        match (equal, self.equal_quality_speedup) {
            (Some(e), Some(s)) => {
                let _ = writeln!(
                    out,
                    "the reference first matches coverage's SSIM {:.4} at {} ({:.4}, {:.1} ms): equal-quality speed-up {s:.1}x",
                    coverage.ssim, e.mode, e.ssim, e.frame_ms
                );
            }
            _ => {
                let _ = writeln!(
                    out,
                    "no reference below {} samples reaches coverage's SSIM {:.4}",
                    self.reference_samples, coverage.ssim
                );
            }
        }
        out
    }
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
            r.mode, r.frame_ms, r.psnr, r.ssim, r.band_psnr, r.band_ssim
        );
    }
    out
}

fn image_of(frame: &FrameCapture) -> LinearImage {
    LinearImage::from_srgb8(&frame.rgba, frame.width, frame.height)
}

/// Scores images against the reference, over the whole image and over the silhouette band.
struct Scorer {
    reference: LinearImage,
    band: Vec<bool>,
}

impl Scorer {
    fn score(&self, frame: &FrameCapture, mode: String, frame_time: Duration) -> Row {
        let image = image_of(frame);
        Row {
            mode,
            frame_ms: ms(frame_time),
            psnr: psnr(&image, &self.reference, None),
            ssim: ssim(&image, &self.reference, None),
            band_psnr: psnr(&image, &self.reference, Some(&self.band)),
            band_ssim: ssim(&image, &self.reference, Some(&self.band)),
        }
    }
}

/// A mode's frame and its median frame time over `frames` timed frames.
fn measure(renderer: &mut HeadlessRenderer, frames: usize) -> Result<(FrameCapture, Duration), Box<dyn Error>> {
    let frame = renderer.render()?;
    renderer.set_benchmark_mode(true);
    let times: Vec<Duration> = (0..frames).map(|_| renderer.timed_frame()).collect();
    renderer.set_benchmark_mode(false);
    Ok((frame, median(times)))
}

/// The reference's frame, timed over that one frame (it is slow, and converges as it draws).
fn measure_reference(renderer: &mut HeadlessRenderer) -> Result<(FrameCapture, Duration), Box<dyn Error>> {
    let start = Instant::now();
    let frame = renderer.render()?;
    Ok((frame, start.elapsed()))
}

/// The row of `mode` (lens-mask's and the reference's names carry their sample counts).
fn row_of(rows: &[Row], mode: DofMode) -> &Row {
    rows.iter().find(|r| r.mode.starts_with(mode.name())).expect("every mode is measured")
}

/// Renders the modes and prints their times and image quality.
pub fn run(mut args: CompareArgs) -> Result<(), Box<dyn Error>> {
    args.scene.style.measuring = true;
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
    let set_mode = |renderer: &mut HeadlessRenderer, mode: DofMode, samples: u32| {
        let settings = (mode != DofMode::Off).then(|| DepthOfFieldSettings::new(mode, lens, samples));
        renderer.set_depth_of_field(settings)
    };

    // The pinhole depth buffer gives the silhouette band.
    set_mode(&mut renderer, DofMode::Off, 1)?;
    let pinhole = renderer.render()?;
    let band =
        silhouette_band(&pinhole.view_depths(), pinhole.width, pinhole.height, args.band_radius, BAND_DEPTH_JUMP);
    set_mode(&mut renderer, DofMode::Reference, args.reference_samples)?;
    let (reference_frame, reference_time) = measure_reference(&mut renderer)?;
    let scorer = Scorer { reference: image_of(&reference_frame), band };
    let save = |name: &str, frame: &FrameCapture| -> Result<(), Box<dyn Error>> {
        if let Some(dir) = &args.out {
            save_png(&frame.to_image(), &dir.join(format!("{name}.png")))?;
            let diff = image_of(frame).diff_srgb8(&scorer.reference, 4.0);
            let diff = image::RgbaImage::from_raw(frame.width, frame.height, diff).expect("same size");
            save_png(&diff, &dir.join(format!("{name}-diff.png")))?;
        }
        Ok(())
    };

    let mut modes = Vec::new();
    for (mode, samples) in [
        (DofMode::Off, 1),
        (DofMode::Coverage, 1),
        (DofMode::BevyGaussian, 1),
        (DofMode::BevyBokeh, 1),
        (DofMode::LensMask, lens_samples),
    ] {
        set_mode(&mut renderer, mode, samples)?;
        let (frame, time) = measure(&mut renderer, args.frames)?;
        let name = if mode == DofMode::LensMask {
            format!("lens-mask-{}", args.lens_samples)
        } else {
            mode.name().to_string()
        };
        if let Some(stats) = frame.lens_mask.as_ref().filter(|_| mode == DofMode::LensMask) {
            report_lens_mask(stats);
        }
        save(&name, &frame)?;
        modes.push(scorer.score(&frame, name, time));
    }
    save("reference", &reference_frame)?;
    modes.push(Row {
        mode: format!("reference-{}", args.reference_samples),
        frame_ms: ms(reference_time),
        psnr: f64::INFINITY,
        ssim: 1.0,
        band_psnr: f64::INFINITY,
        band_ssim: 1.0,
    });

    // The reference's own convergence: the fewest samples that match the coverage mode.
    let coverage = row_of(&modes, DofMode::Coverage).clone();
    let mut reference_ladder = Vec::new();
    let mut samples = 1;
    while samples < args.reference_samples {
        set_mode(&mut renderer, DofMode::Reference, samples)?;
        let (frame, time) = measure_reference(&mut renderer)?;
        reference_ladder.push(scorer.score(&frame, format!("reference-{samples}"), time));
        samples *= 2;
    }
    let equal = reference_ladder.iter().find(|r| r.ssim >= coverage.ssim);
    let report = Report {
        equal_quality_reference: equal.map(|e| e.mode.clone()),
        equal_quality_speedup: equal.map(|e| e.frame_ms / coverage.frame_ms),
        band_pixels: scorer.band.iter().filter(|&&b| b).count(),
        header: String::new(),
        lens_mask_samples: args.lens_samples,
        reference_samples: args.reference_samples,
        modes,
        reference_ladder,
    };
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        let header = format!(
            "molfocus compare: {}x{}, focus {:.1} Å, aperture {:.2} Å, against a {}-sample reference; band {} px ({} pixels)",
            pinhole.width,
            pinhole.height,
            lens.focus_distance,
            lens.aperture_radius,
            args.reference_samples,
            args.band_radius,
            report.band_pixels
        );
        print!("{}", Report { header, ..report }.text());
    }
    Ok(())
}
