//! `molfocus render`: one image without a window.

use super::args::SceneArgs;
use super::io::{at_optional_frame, load_molecule, report_lens_mask, save_npy, save_png};
use crate::headless::HeadlessRenderer;
use crate::render::FrameCapture;
use crate::scene::Molecule;
use clap::Args;
use std::error::Error;
use std::path::{Path, PathBuf};

/// `molfocus render`: one image of a structure (or a trajectory frame).
#[derive(Args)]
pub struct RenderArgs {
    /// Structure file.
    file: PathBuf,
    /// Output PNG.
    #[arg(short, long, value_name = "PNG")]
    output: PathBuf,
    /// Also writes the sharp frame's view depth as NumPy's .npy (float32, height x width, Å
    /// along the camera's forward axis from the eye, NaN where nothing is drawn), at the pixels'
    /// centres, whatever the mode: the Z pass a compositor takes.
    #[arg(long, value_name = "NPY")]
    depth: Option<PathBuf>,
    #[command(flatten)]
    pub(super) image: ImageArgs,
}

/// What an image shows and how it is sampled, wherever it goes: the options of `render`
/// besides its files, which the Python package reads too.
#[derive(Args)]
pub struct ImageArgs {
    /// Trajectory of the structure (XTC, DCD, multi-model PDB, multi-frame GRO); with a
    /// multi-model or multi-frame structure file, the file itself.
    #[arg(long, value_name = "TRAJ")]
    pub traj: Option<PathBuf>,
    /// Trajectory frame to render, counting from 1 as the frame display does.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub frame: Option<i64>,
    /// Antialiasing: N x N samples per pixel, filtered in linear light (1: none). The
    /// reference mode takes them from its lens samples at no extra cost.
    #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=crate::pixels::supersample::MAX_SUPERSAMPLE as i64))]
    pub supersample: u32,
    /// The scene: size, camera, style, lens.
    #[command(flatten)]
    pub scene: SceneArgs,
}

impl ImageArgs {
    /// The molecule at `--frame` of `--traj` (or of `file`'s own models), or as it is.
    pub fn at_frame(&self, molecule: Molecule, file: Option<&Path>) -> Result<Molecule, Box<dyn Error>> {
        if self.frame.is_none() && self.traj.is_some() {
            return Err("--traj needs --frame N (which frame to render)".into());
        }
        // Frames are opened over the molecule as `--pbc` shows it.
        let molecule = molecule.with_pbc(&self.scene.style.pbc)?;
        // The cartoon keeps the first frame's secondary structure, as playback and movies do:
        // DSSP of the structure's own positions where the file has no records.
        let molecule = match (self.frame, &molecule.structure.secondary) {
            (Some(_), None) => molecule.with_secondary(crate::secondary::SecondarySource::Dssp),
            _ => molecule,
        };
        at_optional_frame(molecule, self.traj.as_deref().or(file), self.frame)
    }

    /// Sets `renderer` up as `render` does for `molecule` (read from `file`, if from a file):
    /// the trajectory frame, the scene and the antialiasing.
    pub fn configure(
        &self,
        renderer: &mut HeadlessRenderer,
        molecule: Molecule,
        file: Option<&Path>,
    ) -> Result<(), Box<dyn Error>> {
        self.scene.configure(renderer, self.at_frame(molecule, file)?)?;
        renderer.set_supersample(self.supersample)?;
        Ok(())
    }

    /// A new renderer set up as [`ImageArgs::configure`] sets one up.
    pub fn renderer(&self, molecule: Molecule, file: Option<&Path>) -> Result<HeadlessRenderer, Box<dyn Error>> {
        let mut renderer = HeadlessRenderer::new(self.scene.width, self.scene.height)?;
        self.configure(&mut renderer, molecule, file)?;
        Ok(renderer)
    }
}

/// Renders the image and saves it as PNG.
pub fn run(args: RenderArgs) -> Result<(), Box<dyn Error>> {
    let mut renderer = args.image.renderer(load_molecule(Some(&args.file))?, Some(&args.file))?;
    let frame = renderer.render()?;
    report(&frame);
    save_png(&frame.to_image(), &args.output)?;
    if let Some(path) = &args.depth {
        save_npy(&renderer.render_view_depth()?, frame.width, frame.height, path)?;
    }
    Ok(())
}

/// Says what a frame's lens-mask counters tell (on stderr), if it has them.
pub fn report(frame: &FrameCapture) {
    if let Some(stats) = &frame.lens_mask {
        report_lens_mask(stats);
    }
}
