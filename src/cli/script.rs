//! The command line driven from a script (the Python package): a scene kept between images,
//! whose options are read by the same parsers as `molfocus render`'s and `record`'s, so that an
//! image from a script is the image the command line makes of the same scene.
//!
//! A second image of an unchanged scene reuses the renderer as it stands (no upload); new
//! positions move the atoms in place, as trajectory playback does; other changed options
//! configure the kept renderer as `render` configures a new one.

use super::record::{RecordArgs, Watch, run_with};
use super::render::{ImageArgs, report};
use crate::headless::HeadlessRenderer;
use crate::pbc::PbcMode;
use crate::render::FrameCapture;
use crate::scene::Molecule;
use crate::selection::Selection;
use crate::structure::table::AtomColumns;
use clap::{Args, Command, FromArgMatches};
use glam::Vec3;
use std::error::Error;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// A scene a script builds and renders.
pub struct ScriptScene {
    /// The molecule as read or handed over.
    molecule: Molecule,
    /// Positions set since (structure order, Å): kept apart, so that moving the atoms copies
    /// no structure; a molecule is made with them only when a renderer is configured.
    positions: Option<Vec<Vec3>>,
    /// Bumped whenever the positions change.
    positions_revision: u64,
    renderer: Option<Shown>,
}

/// The kept renderer and what it shows.
struct Shown {
    renderer: HeadlessRenderer,
    size: (u32, u32),
    options: Vec<String>,
    positions_revision: u64,
    /// Whether it shows a trajectory frame (`--frame`) rather than the scene's positions.
    shows_frame: bool,
}

/// Parses `options` as the arguments of the command line's `Args` type `A`, under `name`.
fn parse<A: Args + FromArgMatches>(name: &'static str, options: &[String]) -> Result<A, Box<dyn Error>> {
    let command = A::augment_args(Command::new(name).no_binary_name(true));
    let matches = command.try_get_matches_from(options).map_err(|e| e.render().to_string())?;
    Ok(A::from_arg_matches(&matches)?)
}

/// The long option names of `A`, as the command line spells them (without `--`).
fn long_options<A: Args>() -> Vec<String> {
    A::augment_args(Command::new("options")).get_arguments().filter_map(|a| a.get_long().map(str::to_string)).collect()
}

impl ScriptScene {
    /// A scene of the structure in `path`, read as `molfocus render` reads it.
    pub fn open(path: &Path) -> Result<Self, Box<dyn Error>> {
        Ok(Self::new(super::io::load_molecule(Some(path))?))
    }

    /// A scene of a structure handed over as columns.
    pub fn from_columns(name: &str, columns: &AtomColumns) -> Result<Self, Box<dyn Error>> {
        let structure = Arc::new(columns.structure()?);
        Ok(Self::new(Molecule::of_structure(name, structure)))
    }

    fn new(molecule: Molecule) -> Self {
        Self { molecule, positions: None, positions_revision: 0, renderer: None }
    }

    /// The atoms' positions, Å, in structure order.
    pub fn positions(&self) -> Vec<Vec3> {
        match &self.positions {
            Some(positions) => positions.clone(),
            None => self.molecule.structure.atoms.iter().map(|a| a.position).collect(),
        }
    }

    /// The molecule with the positions set since it was read.
    fn current(&self) -> Molecule {
        match &self.positions {
            Some(positions) => self.molecule.clone().with_positions(positions),
            None => self.molecule.clone(),
        }
    }

    /// The atom count.
    pub fn atom_count(&self) -> usize {
        self.molecule.structure.atoms.len()
    }

    /// Moves every atom (structure order, Å); the count must match and every value be finite.
    pub fn set_positions(&mut self, positions: &[Vec3]) -> Result<(), Box<dyn Error>> {
        let atoms = self.atom_count();
        if positions.len() != atoms {
            return Err(format!("positions: {} rows for {atoms} atoms", positions.len()).into());
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(format!("positions: atom {i} is at {}, not a finite point", positions[i]).into());
        }
        self.positions = Some(positions.to_vec());
        self.positions_revision += 1;
        // Moved in place where the renderer shows the scene's positions; one showing a
        // trajectory frame is configured anew by the next render.
        if let Some(shown) = self.renderer.as_mut().filter(|s| !s.shows_frame) {
            shown.renderer.set_atom_positions(positions)?;
            shown.positions_revision = self.positions_revision;
        }
        Ok(())
    }

    /// The eye and target that frame the atoms `selection` selects (centred, all in view for
    /// any image at least as wide as tall), as the command line frames a molecule: where the
    /// atoms are now, or at frame `frame` (from 1) of `trajectory` (default: the scene's own
    /// file's models), shown as `pbc` shows them: where a render with `frame=` and `pbc=` will
    /// draw them.
    pub fn framing(
        &self,
        selection: &str,
        fov_y_degrees: f32,
        trajectory: Option<&Path>,
        frame: Option<i64>,
        pbc: &PbcMode,
    ) -> Result<(Vec3, Vec3), Box<dyn Error>> {
        let selection: Selection = selection.parse()?;
        let molecule = self.current().with_pbc(pbc)?;
        let molecule = super::io::at_optional_frame(molecule, trajectory.or(self.molecule.path.as_deref()), frame)?;
        let structure = &molecule.structure;
        let atoms = selection.atoms(structure)?;
        let centre = atoms.centroid(structure);
        let radius = atoms.indices().map(|i| structure.atoms[i as usize].position.distance(centre)).fold(0.0, f32::max);
        let look = crate::optics::LookAt::framing(centre, radius + 2.0, fov_y_degrees, 1.0);
        Ok((look.eye, look.target))
    }

    /// One image, as `molfocus render FILE` with these options draws it (`--traj`, `--frame`,
    /// `--supersample` and every scene option). Lens-mask's counters go to stderr as there.
    pub fn render(&mut self, options: &[String]) -> Result<FrameCapture, Box<dyn Error>> {
        self.render_reporting(options, &mut |_, _| ControlFlow::Continue(()))
    }

    /// [`ScriptScene::render`], counting the reference's lens samples into `watch` as they are
    /// drawn and stopping where it is cancelled.
    pub fn render_watched(&mut self, options: &[String], watch: &Watch) -> Result<FrameCapture, Box<dyn Error>> {
        self.render_reporting(options, &mut |done, all| {
            watch.done.store(done as usize, Ordering::SeqCst);
            watch.total.store(all as usize, Ordering::SeqCst);
            match watch.cancel.load(Ordering::SeqCst) {
                true => ControlFlow::Break(()),
                false => ControlFlow::Continue(()),
            }
        })
    }

    fn render_reporting(
        &mut self,
        options: &[String],
        samples: &mut dyn FnMut(u32, u32) -> ControlFlow<()>,
    ) -> Result<FrameCapture, Box<dyn Error>> {
        let frame = self.renderer_for(options)?.render_reporting(samples)?;
        report(&frame);
        Ok(frame)
    }

    /// The image of [`ScriptScene::render`] and the sharp frame's view depth that `render
    /// --depth` writes ([`HeadlessRenderer::render_view_depth`]).
    pub fn render_with_depth(&mut self, options: &[String]) -> Result<(FrameCapture, Vec<f32>), Box<dyn Error>> {
        let frame = self.render(options)?;
        let depth = self.renderer_for(options)?.render_view_depth()?;
        Ok((frame, depth))
    }

    /// The renderer, set up for these `render` options (kept from the last call when they are
    /// the same and the atoms have not moved since).
    fn renderer_for(&mut self, options: &[String]) -> Result<&mut HeadlessRenderer, Box<dyn Error>> {
        let args: ImageArgs = parse("render", options)?;
        let size = (args.scene.width, args.scene.height);
        let current = self
            .renderer
            .as_ref()
            .is_some_and(|s| s.size == size && s.options == options && s.positions_revision == self.positions_revision);
        if !current {
            let mut shown = match self.renderer.take().filter(|s| s.size == size) {
                Some(shown) => shown,
                None => Shown {
                    renderer: HeadlessRenderer::new(size.0, size.1)?,
                    size,
                    options: Vec::new(),
                    positions_revision: 0,
                    shows_frame: false,
                },
            };
            args.configure(&mut shown.renderer, self.current(), self.molecule.path.as_deref())?;
            shown.options = options.to_vec();
            shown.positions_revision = self.positions_revision;
            shown.shows_frame = args.frame.is_some();
            self.renderer = Some(shown);
        }
        Ok(&mut self.renderer.as_mut().expect("set above").renderer)
    }

    /// For benchmarks: `frames` renders, each timed, by a renderer made as `molfocus render`
    /// makes its one (after one untimed render that compiles the pipelines): the command
    /// line's frame time, to hold a script's against.
    pub fn command_line_frame_times(&self, options: &[String], frames: usize) -> Result<Vec<Duration>, Box<dyn Error>> {
        let args: ImageArgs = parse("render", options)?;
        let mut renderer = args.renderer(self.current(), self.molecule.path.as_deref())?;
        renderer.render()?;
        (0..frames)
            .map(|_| {
                let start = Instant::now();
                renderer.render()?;
                Ok(start.elapsed())
            })
            .collect()
    }

    /// A movie, as `molfocus record INPUT` with these options records it, of this scene's
    /// molecule (`input` is the camera path file, or with `--turntable` any name).
    /// `watch` counts its frames and stops it.
    pub fn record(&self, input: &str, options: &[String], watch: &Watch) -> Result<(), Box<dyn Error>> {
        run_with(record_args(input, options)?, Some(self.current()), watch)
    }

    /// The frames of the movie [`ScriptScene::record`] would record with these options, all
    /// shards together.
    pub fn frame_count(&self, input: &str, options: &[String]) -> Result<usize, Box<dyn Error>> {
        super::record::frame_count(&record_args(input, options)?, Some(self.current()))
    }

    /// The file the scene was read from, if any.
    pub fn path(&self) -> Option<&PathBuf> {
        self.molecule.path.as_ref()
    }
}

/// `record`'s arguments: the camera path file (or any name, for a turntable) and options.
fn record_args(input: &str, options: &[String]) -> Result<RecordArgs, Box<dyn Error>> {
    let mut argv = vec![input.to_string()];
    argv.extend_from_slice(options);
    parse("record", &argv)
}

/// Checks a `--style NAME[:SELECTION]`: the style's name and the selection's syntax.
pub fn check_style(text: &str) -> Result<(), String> {
    crate::representation::style::Representation::default().add(text).map_err(|e| format!("--style {e}"))
}

/// Checks a `--label SEL[:FORMAT]` as the command line reads it (the selection's syntax, the
/// format's fields).
pub fn check_label(text: &str) -> Result<(), String> {
    crate::annotate::LabelSpec::parse(text).map(|_| ()).map_err(|e| format!("--label {text:?}: {e}"))
}

/// `molfocus join FOLDER -o OUTPUT`, for a script that gathered a movie's shards there.
pub fn join(folder: &Path, output: &str) -> Result<(), Box<dyn Error>> {
    super::join::write_movie(&super::join::JoinArgs { folder: folder.to_path_buf(), output: output.to_string() })?;
    Ok(())
}

/// The long options `render` takes besides its files, the ones a script's `render` reads.
pub fn render_options() -> Vec<String> {
    long_options::<ImageArgs>()
}

/// The long options `record` takes.
pub fn record_options() -> Vec<String> {
    long_options::<RecordArgs>()
}

/// RGBA bytes (a `width` x `height` image, top row first) as PNG bytes, as `render` writes them.
pub fn png_bytes(width: u32, height: u32, rgba: Vec<u8>) -> Result<Vec<u8>, String> {
    let bytes = rgba.len();
    let image = image::RgbaImage::from_raw(width, height, rgba)
        .ok_or_else(|| format!("{bytes} bytes are not a {width}x{height} RGBA image"))?;
    let mut png = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png).map_err(|e| e.to_string())?;
    Ok(png)
}
