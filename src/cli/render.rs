//! `molfocus render`: one image without a window.

use super::args::SceneArgs;
use super::io::{at_trajectory_frame, load_molecule, report_lens_mask, save_png};
use clap::Args;
use std::error::Error;
use std::path::PathBuf;

/// `molfocus render`: one image of a structure (or a trajectory frame).
#[derive(Args)]
pub struct RenderArgs {
    /// Structure file.
    file: PathBuf,
    /// Output PNG.
    #[arg(short, long, value_name = "PNG")]
    output: PathBuf,
    /// Trajectory of the structure (XTC, DCD, multi-model PDB, multi-frame GRO); with a
    /// multi-model or multi-frame structure file, the file itself.
    #[arg(long, value_name = "TRAJ")]
    traj: Option<PathBuf>,
    /// Trajectory frame to render, counting from 1 as the frame display does.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    frame: Option<i64>,
    /// Antialiasing: N x N samples per pixel, filtered in linear light (1: none). The
    /// reference mode takes them from its lens samples at no extra cost.
    #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=crate::pixels::supersample::MAX_SUPERSAMPLE as i64))]
    supersample: u32,
    #[command(flatten)]
    pub(super) scene: SceneArgs,
}

/// Renders the image and saves it as PNG.
pub fn run(args: RenderArgs) -> Result<(), Box<dyn Error>> {
    let mut molecule = load_molecule(Some(&args.file))?;
    if let Some(frame) = args.frame {
        let trajectory = args.traj.as_deref().unwrap_or(&args.file);
        molecule = at_trajectory_frame(molecule, trajectory, frame)?;
    } else if args.traj.is_some() {
        return Err("--traj needs --frame N (which frame to render)".into());
    }
    let mut renderer = args.scene.renderer(molecule)?;
    renderer.set_supersample(args.supersample)?;
    let frame = renderer.render()?;
    if let Some(stats) = frame.lens_mask {
        report_lens_mask(&stats);
    }
    save_png(&frame.to_image(), &args.output)?;
    Ok(())
}
