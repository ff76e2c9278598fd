//! The command line: `molfocus [FILE]` opens the viewer; `render`, `compare`, `record` and
//! `bench` run headless, each in its own module, on the options of [`args`] and the files of
//! [`io`].

pub mod args;
pub mod bench;
pub mod compare;
pub mod info;
pub mod io;
pub mod join;
pub mod record;
pub mod render;
pub mod script;
pub mod stats;

use crate::app::{Screenshot, ViewerOptions, run_viewer};
use crate::optics::DofMode;
use crate::secondary::SecondarySource;
use args::{AnnotationArgs, OcclusionArgs, RepresentationArgs};
use clap::{Args, Parser, Subcommand};
use std::error::Error;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "molfocus", version, about = "Molecular viewer with object-based depth of field")]
#[command(args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    view: ViewArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Open the viewer (the default).
    View(ViewArgs),
    /// Render one image without a window.
    Render(render::RenderArgs),
    /// Measure load time, frame time and memory.
    Bench(bench::BenchArgs),
    /// Render one view in every depth-of-field mode and measure each against the reference.
    Compare(compare::CompareArgs),
    /// Record a movie from a camera path file (or a turntable) to MP4, GIF or PNG frames.
    Record(record::RecordArgs),
    /// What a structure holds, or what a selection selects in it (text or JSON).
    Info(info::InfoArgs),
    /// Make the movie from the shards `record --shard K/N` rendered, once all are there.
    Join(join::JoinArgs),
}

#[derive(Args)]
struct ViewArgs {
    /// Structure file: PDB, mmCIF (.cif, .pdbx) or GRO, optionally compressed (gz, bz2, xz, zst). Default: the
    /// embedded adenylate kinase (PDB 4AKE).
    file: Option<PathBuf>,
    /// Save a screenshot of the 3D view at the window's size (the panel put away) here once the
    /// molecule is drawn, then exit.
    #[arg(long, value_name = "PNG")]
    screenshot: Option<PathBuf>,
    /// Depth-of-field mode to start in (D switches it off and on).
    #[arg(long, value_enum, default_value_t = DofMode::Coverage)]
    dof: DofMode,
    /// Lens (aperture) radius to start with, Å (default f/4).
    #[arg(long, value_name = "ANGSTROM", allow_hyphen_values = true)]
    aperture: Option<f32>,
    /// Atoms to select at start, in VMD's selection language (A:42, `protein and name CA`,
    /// `within 5 of resname HEM`); the focus pulls to them.
    #[arg(long, value_name = "SEL")]
    select: Option<String>,
    /// Where the secondary structure comes from (the words helix, sheet and coil; `--color
    /// ss`): the file's records (DSSP where it has none), or DSSP whatever the file says.
    #[arg(long, value_enum, default_value_t = SecondarySource::File)]
    ss: SecondarySource,
    /// Assign the secondary structure by DSSP afresh for every trajectory frame (the cartoon and
    /// `--color ss` follow it; the panel switches it), rather than keeping the first frame's.
    #[arg(long)]
    ss_per_frame: bool,
    /// Molecules across the periodic box: `whole` makes every molecule whole; `center:SEL`
    /// also centres the selection in the box and wraps the other molecules around it; `off`
    /// shows the file's coordinates (the panel switches it).
    #[arg(long, value_name = "whole|center:SEL|off", default_value = "off", value_parser = args::parse_pbc)]
    pbc: crate::pbc::PbcMode,
    /// Start with the focal-plane overlay on.
    #[arg(long)]
    focal_plane: bool,
    /// Start with outlines (black, one pixel; the panel switches them).
    #[arg(long)]
    outline: bool,
    /// Write the viewer's state (selection, hovered atom, focus, camera) to this file whenever it
    /// changes, for scripts and tests.
    #[arg(long, value_name = "PATH")]
    state_file: Option<PathBuf>,
    /// Trajectory to play over the structure: XTC, DCD, multi-model PDB or multi-frame GRO
    /// (a multi-model PDB or multi-frame GRO file plays by itself).
    #[arg(long, value_name = "TRAJ")]
    traj: Option<PathBuf>,
    #[command(flatten)]
    occlusion: OcclusionArgs,
    #[command(flatten)]
    representation: RepresentationArgs,
    #[command(flatten)]
    annotations: AnnotationArgs,
    /// Save a screenshot of the window as shown, panel included, here once the molecule is
    /// drawn, then exit (`--screenshot` saves the 3D view alone).
    #[arg(long, value_name = "PNG")]
    screenshot_ui: Option<PathBuf>,
}

/// Parses the command line and runs the command; errors are printed, not panicked.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => view(cli.view),
        Some(Command::View(args)) => view(args),
        Some(Command::Render(args)) => render::run(args),
        Some(Command::Bench(args)) => bench::run(args),
        Some(Command::Compare(args)) => compare::run(args),
        Some(Command::Record(args)) => record::run(args),
        Some(Command::Info(args)) => info::run(args),
        Some(Command::Join(args)) => join::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("molfocus: error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn view(args: ViewArgs) -> Result<(), Box<dyn Error>> {
    if let Some(a) = args.aperture.filter(|a| !(a.is_finite() && *a >= 0.0)) {
        return Err(format!("--aperture {a} must be zero or a positive number of Å").into());
    }
    let select = args
        .select
        .map(|s| s.parse::<crate::selection::Selection>().map_err(|e| format!("--select: {e}")))
        .transpose()?;
    let screenshot = match (args.screenshot, args.screenshot_ui) {
        (Some(_), Some(_)) => return Err("--screenshot and --screenshot-ui: one screenshot at a time".into()),
        (Some(path), None) => Some(Screenshot { path, with_ui: false }),
        (None, Some(path)) => Some(Screenshot { path, with_ui: true }),
        (None, None) => None,
    };
    let exit = run_viewer(ViewerOptions {
        file: args.file,
        screenshot,
        annotations: args.annotations.specs()?,
        dof: args.dof,
        aperture: args.aperture,
        select,
        secondary: args.ss,
        secondary_per_frame: args.ss_per_frame,
        pbc: args.pbc,
        show_focal_plane: args.focal_plane,
        outline: args.outline,
        state_file: args.state_file,
        trajectory: args.traj,
        occlusion: args.occlusion.settings(false)?,
        style: args.representation.representation()?,
        opening_look: args.representation.style.is_empty(),
    });
    if exit.is_error() {
        return Err("the viewer stopped with an error".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::math::Vec3;
    use clap::Parser;
    use std::path::Path;

    #[test]
    fn the_command_line_parses() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
        let cli =
            Cli::try_parse_from(["molfocus", "render", "a.pdb", "-o", "x.png", "--eye", "0,0,50", "--color", "1,2,3"])
                .unwrap();
        assert!(matches!(cli.command, Some(Command::Render(_))));
        let cli =
            Cli::try_parse_from(["molfocus", "render", "a.pdb", "-o", "x.png", "--target", "-3.7,9.6,14.3"]).unwrap();
        let Some(Command::Render(render)) = cli.command else { panic!("render") };
        assert_eq!(render.image.scene.target, Some(Vec3::new(-3.7, 9.6, 14.3)));
        let cli = Cli::try_parse_from(["molfocus", "a.pdb"]).unwrap();
        assert_eq!(cli.view.file.as_deref(), Some(Path::new("a.pdb")));
    }
}
