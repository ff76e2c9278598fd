//! Rendering without a window: the same scene and render plugins as the app, pumped frame by
//! frame, every frame read back. `molfocus render`, `bench` and the tests use it.

use crate::annotate::Annotations;
use crate::annotate::overlay::{self, Palette};
use crate::annotate::text::TextPainter;
use crate::movie::MovieMoment;
use crate::occlusion::OcclusionSettings;
use crate::optics::{LookAt, OpticsError, Outline};
use crate::pixels::matte::matte_srgb8;
use crate::pixels::supersample::{MAX_SUPERSAMPLE, downsample_depth, downsample_srgb8};
use crate::playback::Playback;
use crate::render::camera::{background_color, look_transform, molecule_camera, projection};
use crate::render::reference::ReferenceProgress;
use crate::render::{
    CaptureView, DepthOfFieldSettings, DofMode, FrameCapture, LensMaskBudget, MoleculeView, PixelJitter, Shading,
    WaitForGpuEachFrame,
};
use crate::representation::style::Representation;
use crate::scene::annotations::camera_annotations;
use crate::scene::{
    AmbientOcclusion, AtomPosition, AtomRevision, ColorScheme, Coloring, Highlight, Molecule, MoleculeEntities,
    MoleculeStyle, SceneAnnotations,
};
use crate::trajectory::{FrameStream, Trajectory, TrajectoryError};
use bevy::app::{PluginGroupBuilder, PluginsState};
use bevy::camera::RenderTarget;
use bevy::ecs::system::RunSystemOnce;
use bevy::log::LogPlugin;
use bevy::prelude::*;
use bevy::render::pipelined_rendering::PipelinedRenderingPlugin;
use bevy::render::render_resource::TextureFormat;
use bevy::render::{RenderApp, RenderPlugin};
use bevy::window::ExitCondition;
use bevy::winit::WinitPlugin;
use image::RgbaImage;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

/// How long a frame of a trajectory may take to decode before a render gives up on it.
const FRAME_DECODE_TIMEOUT: Duration = Duration::from_secs(120);
/// Frames to wait for the first complete image (pipelines compile synchronously headless, so
/// two or three suffice; the rest is a margin for slow drivers).
const MAX_FRAMES_UNTIL_READY: u32 = 120;
/// Lens samples of the reference drawn per update: a reference image is drawn over several
/// updates (summed as the window sums its samples), so that a render reports its progress and
/// can be stopped between them.
const REFERENCE_SAMPLES_PER_UPDATE: u32 = 64;
/// The largest image side the renderer draws, pixels.
pub const MAX_IMAGE_SIDE: u32 = 16384;

/// Why a headless render failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "the renderer produced no image of the molecule within {0} frames; is a Vulkan driver installed? (without a GPU: Mesa's lavapipe, Debian package mesa-vulkan-drivers)"
    )]
    /// No complete image within this many frames.
    NotReady(u32),
    #[error("{positions} positions for the molecule's {atoms} atoms")]
    /// Positions that are not one per atom.
    PositionCount {
        /// Positions given.
        positions: usize,
        /// Atoms of the molecule.
        atoms: usize,
    },
    #[error(transparent)]
    /// Outline settings out of range.
    Outline(#[from] crate::optics::outline::OutlineError),
    #[error("stopped before the image was complete")]
    /// The caller's report asked to stop.
    Stopped,
    #[error("image size {0}x{1} is outside 1..={MAX_IMAGE_SIDE} pixels per side")]
    /// The image size asked for (width, height).
    BadSize(u32, u32),
    #[error(transparent)]
    /// The camera or lens cannot be set.
    Camera(#[from] OpticsError),
    #[error(transparent)]
    /// A trajectory frame under the play head could not be read.
    Trajectory(#[from] TrajectoryError),
    #[error(
        "supersampling {factor} x {factor} of a {width}x{height} image needs a {}x{} image; the most is {MAX_IMAGE_SIDE} per side (and {MAX_SUPERSAMPLE} x {MAX_SUPERSAMPLE} samples)",
        width * factor, height * factor
    )]
    /// Supersampling that cannot be rendered at this size.
    BadSupersample {
        /// Samples per pixel side asked for.
        factor: u32,
        /// Image width, pixels.
        width: u32,
        /// Image height, pixels.
        height: u32,
    },
}

/// A renderer without a window: set the scene, then [`HeadlessRenderer::render`] returns
/// the frame read back.
pub struct HeadlessRenderer {
    app: App,
    camera: Entity,
    frames: Receiver<FrameCapture>,
    capture: CaptureView,
    /// The image size asked for, and the samples per pixel side (`set_supersample`).
    size: UVec2,
    supersample: u32,
    /// How many times larger than `size` the camera's target is now.
    target_factor: u32,
    /// What the image is drawn over.
    background: Background,
    /// Outlines as asked for, their width in the image's pixels (the camera's are the
    /// target's, `target_factor` times as many).
    outline: Option<Outline>,
}

/// What an image is drawn over: an opaque sRGB colour, or nothing (an image with straight
/// alpha, `--background transparent`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Background {
    /// An opaque colour, sRGB.
    Color([u8; 3]),
    /// Transparent: the frame is drawn on black and on white and matted
    /// ([`crate::pixels::matte`]), so it costs two renders.
    Transparent,
}

impl Background {
    /// The colour the camera clears to and labels take their palette from: black for a
    /// transparent image (its renders on black and white are made apart; light text in a dark
    /// halo reads over any colour).
    pub fn backdrop(self) -> [u8; 3] {
        match self {
            Background::Color(rgb) => rgb,
            Background::Transparent => [0; 3],
        }
    }
}

static LOGGING_INSTALLED: AtomicBool = AtomicBool::new(false);

/// Bevy's default plugins without a window system or a Ctrl-C handler, with synchronous
/// pipeline compilation and without pipelined rendering, so that `App::update` renders
/// exactly one frame.
pub fn headless_default_plugins() -> PluginGroupBuilder {
    let plugins = DefaultPlugins
        .build()
        .disable::<WinitPlugin>()
        .disable::<PipelinedRenderingPlugin>()
        // A headless renderer's owner (`record`) decides what Ctrl-C means: Bevy's handler
        // would ask an app that is never run to exit.
        .disable::<bevy::app::TerminalCtrlCHandlerPlugin>()
        .set(WindowPlugin { primary_window: None, exit_condition: ExitCondition::DontExit, ..default() })
        .set(RenderPlugin { synchronous_pipeline_compilation: true, ..default() });
    // One global logger per process; later renderers (tests make many) log through it.
    if LOGGING_INSTALLED.swap(true, Ordering::SeqCst) {
        plugins.disable::<LogPlugin>()
    } else {
        let level = LOG_LEVELS[LOG_LEVEL.load(Ordering::SeqCst) as usize].1;
        plugins.set(LogPlugin { level, filter: "wgpu=error,naga=warn".into(), ..default() })
    }
}

/// The levels of the renderer's log by name, the least said first.
const LOG_LEVELS: [(&str, bevy::log::Level); 5] = [
    ("error", bevy::log::Level::ERROR),
    ("warn", bevy::log::Level::WARN),
    ("info", bevy::log::Level::INFO),
    ("debug", bevy::log::Level::DEBUG),
    ("trace", bevy::log::Level::TRACE),
];

/// The level the process's log is installed at, an index into [`LOG_LEVELS`] (`warn`).
static LOG_LEVEL: AtomicU8 = AtomicU8::new(1);

/// How much of the renderer's log (Bevy, wgpu) reaches stderr, by name (`error`, `warn`,
/// `info`, `debug`, `trace`): for a process's renderers, so before the first.
pub fn set_log_level(name: &str) -> Result<(), String> {
    let index = LOG_LEVELS
        .iter()
        .position(|(n, _)| *n == name.trim().to_ascii_lowercase())
        .ok_or_else(|| format!("log level {name:?}: use {}", LOG_LEVELS.map(|(n, _)| n).join(", ")))?;
    if LOGGING_INSTALLED.load(Ordering::SeqCst) {
        return Err("the log level is set before the first scene (the process's log is installed with it)".into());
    }
    LOG_LEVEL.store(index as u8, Ordering::SeqCst);
    Ok(())
}

/// Checks an image size against [`MAX_IMAGE_SIDE`].
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    if !(1..=MAX_IMAGE_SIDE).contains(&width) || !(1..=MAX_IMAGE_SIDE).contains(&height) {
        return Err(RenderError::BadSize(width, height));
    }
    Ok(())
}

/// Whether `factor` x `factor` samples a pixel of a `width` x `height` image can be rendered.
fn check_supersample(factor: u32, width: u32, height: u32) -> Result<(), RenderError> {
    let bad = RenderError::BadSupersample { factor, width, height };
    if !(1..=MAX_SUPERSAMPLE).contains(&factor) {
        return Err(bad);
    }
    check_size(width * factor, height * factor).map_err(|_| bad)
}

fn target_image(app: &mut App, width: u32, height: u32) -> RenderTarget {
    let image = Image::new_target_texture(width, height, TextureFormat::Rgba8UnormSrgb, None);
    RenderTarget::Image(app.world_mut().resource_mut::<Assets<Image>>().add(image).into())
}

impl HeadlessRenderer {
    /// A renderer drawing `width` x `height` images (pipelines are compiled on the first render).
    pub fn new(width: u32, height: u32) -> Result<Self, RenderError> {
        check_size(width, height)?;
        let mut app = App::new();
        app.add_plugins((headless_default_plugins(), crate::MolfocusPlugins));
        while app.plugins_state() == PluginsState::Adding {
            bevy::tasks::tick_global_task_pools_on_main_thread();
        }
        app.finish();
        app.cleanup();
        let (sender, frames) = channel();
        let capture = CaptureView(sender);
        let target = target_image(&mut app, width, height);
        let look = LookAt { eye: Vec3::Z * 50.0, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
        let camera =
            app.world_mut().spawn((molecule_camera(&look, Shading::Lit, [0, 0, 0]), target, capture.clone())).id();
        Ok(Self {
            app,
            camera,
            frames,
            capture,
            size: UVec2::new(width, height),
            supersample: 1,
            target_factor: 1,
            background: Background::Color([0; 3]),
            outline: None,
        })
    }

    /// Renders into a new image of this size from the next frame on.
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), RenderError> {
        check_size(width, height)?;
        check_supersample(self.supersample, width, height)?;
        self.size = UVec2::new(width, height);
        self.target_factor = 0;
        self.apply_sampling();
        Ok(())
    }

    /// Antialiasing: `factor` x `factor` samples per pixel (1: none), filtered in linear
    /// light. The reference and lens-mask take them by moving each lens sample within its
    /// pixel instead, at no extra cost; the other modes render an image `factor` times larger.
    pub fn set_supersample(&mut self, factor: u32) -> Result<(), RenderError> {
        check_supersample(factor, self.size.x, self.size.y)?;
        self.supersample = factor;
        self.apply_sampling();
        Ok(())
    }

    /// The camera's target and pixel jitter for the supersampling and mode asked for.
    fn apply_sampling(&mut self) {
        // The modes that draw lens samples jitter them instead of rendering a larger image.
        let samples_lens = self
            .app
            .world()
            .entity(self.camera)
            .get::<DepthOfFieldSettings>()
            .is_some_and(|d| matches!(d.mode, DofMode::Reference | DofMode::LensMask));
        let jitter = self.supersample > 1 && samples_lens;
        let factor = if jitter { 1 } else { self.supersample };
        let mut camera = self.app.world_mut().entity_mut(self.camera);
        if jitter != camera.contains::<PixelJitter>() {
            match jitter {
                true => camera.insert(PixelJitter),
                false => camera.remove::<PixelJitter>(),
            };
        }
        if factor != self.target_factor {
            let target = target_image(&mut self.app, self.size.x * factor, self.size.y * factor);
            self.app.world_mut().entity_mut(self.camera).insert(target);
            self.target_factor = factor;
            self.apply_outline();
        }
    }

    /// Runs frames without waiting for anything (an empty scene has nothing to wait for).
    pub fn run_frames(&mut self, frames: u32) {
        for _ in 0..frames {
            self.app.update();
        }
        self.frames.try_iter().for_each(drop);
    }

    /// Shows this molecule from the next frame on.
    pub fn set_molecule(&mut self, molecule: Molecule) {
        self.app.world_mut().insert_resource(molecule);
    }

    /// Moves the atoms of the molecule (structure order, Å) in place, as trajectory playback
    /// does; the molecule must have been set, and the positions be as many as its atoms.
    pub fn set_atom_positions(&mut self, positions: &[Vec3]) -> Result<(), RenderError> {
        if self.app.world().resource::<MoleculeEntities>().atoms.len() != positions.len() {
            self.update_main_world();
        }
        let atoms = self.app.world().get_resource::<Molecule>().map_or(0, |m| m.structure.atoms.len());
        if positions.len() != atoms {
            return Err(RenderError::PositionCount { positions: positions.len(), atoms });
        }
        let world = self.app.world_mut();
        let atoms = std::mem::take(&mut world.resource_mut::<MoleculeEntities>().atoms);
        for (&entity, &p) in atoms.iter().zip(positions) {
            if let Some(mut position) = world.get_mut::<AtomPosition>(entity) {
                position.0 = p;
            }
        }
        world.resource_mut::<MoleculeEntities>().atoms = atoms;
        world.resource_mut::<AtomRevision>().geometry += 1;
        Ok(())
    }

    /// Plays this trajectory over the molecule, as the window does: a movie set with
    /// [`Self::play_movie`] moves its play head, and each render shows the frame under it.
    pub fn set_trajectory(&mut self, trajectory: Trajectory) {
        self.app.world_mut().insert_resource(Playback::new(FrameStream::new(trajectory)));
    }

    /// Shows this moment of a movie, through the systems the window's preview uses: the
    /// camera, lens, focus and trajectory frame follow it (and [`Self::set_movie_time`]).
    pub fn play_movie(&mut self, moment: MovieMoment) {
        self.app.world_mut().insert_resource(moment);
    }

    /// Moves the movie set with [`Self::play_movie`] to `time`, s.
    pub fn set_movie_time(&mut self, time: f32) {
        if let Some(mut moment) = self.app.world_mut().get_resource_mut::<MovieMoment>() {
            moment.time = time;
        }
    }

    /// Places the camera; the error says why a look cannot be used.
    pub fn set_camera(&mut self, look: &LookAt) -> Result<(), RenderError> {
        look.validate()?;
        let mut camera = self.app.world_mut().entity_mut(self.camera);
        camera.insert((look_transform(look), projection(look)));
        Ok(())
    }

    /// Flat or lit shading.
    pub fn set_shading(&mut self, shading: Shading) {
        self.molecule_view().shading = shading;
    }

    /// Marks where the focal plane cuts the atoms, as the window's overlay does.
    pub fn set_focal_plane_overlay(&mut self, show: bool) {
        self.molecule_view().show_focal_plane = show;
    }

    /// Outlines (`None`: none), drawn as every primitive's halo in every mode.
    pub fn set_outline(&mut self, outline: Option<Outline>) -> Result<(), RenderError> {
        if let Some(outline) = &outline {
            outline.validate()?;
        }
        self.outline = outline;
        self.apply_outline();
        Ok(())
    }

    /// The camera's outlines: as wide in the target's pixels as asked in the image's.
    fn apply_outline(&mut self) {
        let factor = self.target_factor.max(1) as f32;
        let outline = self.outline.map(|o| Outline { width_pixels: o.width_pixels * factor, ..o });
        self.molecule_view().outline = outline;
    }

    fn molecule_view(&mut self) -> Mut<'_, MoleculeView> {
        self.app.world_mut().get_mut::<MoleculeView>(self.camera).expect("the renderer's camera is a molecule view")
    }

    /// What the image is drawn over.
    pub fn set_background(&mut self, background: Background) {
        self.background = background;
        self.clear_to(background.backdrop());
    }

    fn clear_to(&mut self, rgb: [u8; 3]) {
        let mut camera = self.app.world_mut().entity_mut(self.camera);
        if let Some(mut camera) = camera.get_mut::<Camera>() {
            camera.clear_color = ClearColorConfig::Custom(background_color(rgb));
        }
    }

    /// Depth of field of the camera (`None`: sharp). A reference image's samples are drawn
    /// [`REFERENCE_SAMPLES_PER_UPDATE`] an update, all within one [`Self::render`].
    pub fn set_depth_of_field(&mut self, settings: Option<DepthOfFieldSettings>) -> Result<(), RenderError> {
        let mut camera = self.app.world_mut().entity_mut(self.camera);
        match settings {
            Some(settings) => {
                settings.validate()?;
                let per_update = settings.samples.min(REFERENCE_SAMPLES_PER_UPDATE);
                camera.insert(DepthOfFieldSettings { samples_per_frame: per_update, ..settings });
            }
            None => {
                camera.remove::<DepthOfFieldSettings>();
            }
        }
        self.apply_sampling();
        Ok(())
    }

    /// The lens-mask mode's fragment pool, in fragments per pixel. `None`: the default, which
    /// the renderer doubles after a frame that lost fragments (and [`Self::render`] redraws it).
    pub fn set_lens_mask_budget(&mut self, budget: Option<u32>) {
        let mut camera = self.app.world_mut().entity_mut(self.camera);
        match budget {
            Some(b) => camera.insert(LensMaskBudget(b)),
            None => camera.remove::<LensMaskBudget>(),
        };
    }

    /// Colours the atoms by this scheme.
    pub fn set_coloring(&mut self, scheme: ColorScheme) {
        self.app.world_mut().insert_resource(Coloring(scheme));
    }

    /// Tints these atoms (structure indices) as the window tints its selection.
    pub fn set_highlight(&mut self, atoms: Vec<u32>) {
        self.app.world_mut().insert_resource(Highlight(atoms));
    }

    /// Ambient occlusion, worked out in the frame that renders (each frame has its own).
    pub fn set_ambient_occlusion(&mut self, settings: OcclusionSettings) {
        self.app.world_mut().insert_resource(AmbientOcclusion(settings));
    }

    /// Assigns the secondary structure afresh for every frame (`--ss-per-frame`), or keeps the
    /// structure's.
    pub fn set_secondary_per_frame(&mut self, on: bool) {
        self.app.world_mut().insert_resource(crate::scene::SecondaryPerFrame(on));
    }

    /// Draws atoms and bonds in these styles, at these sizes.
    pub fn set_style(&mut self, representation: Representation) {
        self.app.world_mut().insert_resource(MoleculeStyle(representation));
    }

    /// The main world, for what the setters above do not cover (extra meshes in tests).
    pub fn world_mut(&mut self) -> &mut World {
        self.app.world_mut()
    }

    /// Runs the main world's schedules once without rendering: spawns and styles a newly set
    /// molecule (benchmarks time this apart from the first frame).
    pub fn update_main_world(&mut self) {
        self.app.world_mut().run_schedule(Main);
    }

    /// Renders until a frame shows the current state (pipelines compiled, atom data
    /// uploaded, the trajectory frame under the play head decoded) and returns it. In the lens-mask mode without a set budget, a frame that lost
    /// fragments to a full pool is drawn again with a pool twice the size.
    pub fn render(&mut self) -> Result<FrameCapture, RenderError> {
        self.render_reporting(&mut |_, _| ControlFlow::Continue(()))
    }

    /// [`Self::render`], telling `report` after each update how many of the reference's lens
    /// samples are summed, of how many (0 of 0 in the other modes); a `Break` stops the render
    /// with [`RenderError::Stopped`].
    pub fn render_reporting(
        &mut self,
        report: &mut dyn FnMut(u32, u32) -> ControlFlow<()>,
    ) -> Result<FrameCapture, RenderError> {
        let mut frame = match self.background {
            Background::Color(_) => self.render_opaque(report)?,
            // On black, then on white, each counting half of the reference's samples.
            Background::Transparent => {
                self.clear_to([0; 3]);
                let black = self.render_opaque(&mut |done, all| report(done, 2 * all))?;
                self.clear_to([255; 3]);
                let mut white = self.render_opaque(&mut |done, all| report(all + done, 2 * all))?;
                self.clear_to([0; 3]);
                white.rgba = matte_srgb8(&black.rgba, &white.rgba);
                white
            }
        };
        self.draw_annotations(&mut frame);
        Ok(frame)
    }

    /// The sharp frame's view depth at each pixel's centre (`render --depth`): Å along the
    /// camera's forward axis from the eye, NaN where nothing is drawn, row-major, top row
    /// first. Drawn as a frame of its own, pinhole and without antialiasing, whatever the mode
    /// and supersampling, which are as they were afterwards.
    pub fn render_view_depth(&mut self) -> Result<Vec<f32>, RenderError> {
        let dof = self.app.world().entity(self.camera).get::<DepthOfFieldSettings>().copied();
        let supersample = std::mem::replace(&mut self.supersample, 1);
        let frame =
            self.set_depth_of_field(None).and_then(|()| self.render_opaque(&mut |_, _| ControlFlow::Continue(())));
        self.supersample = supersample;
        self.set_depth_of_field(dof)?;
        Ok(frame?.view_depths())
    }

    /// One frame on the camera's own (opaque) background, antialiased.
    fn render_opaque(
        &mut self,
        report: &mut dyn FnMut(u32, u32) -> ControlFlow<()>,
    ) -> Result<FrameCapture, RenderError> {
        self.app.world().resource::<ReferenceProgress>().0.store(0, Ordering::Relaxed);
        // The render world doubles a pool that lost fragments, up to its limit.
        let doublings = (LensMaskBudget::MAX_GROWN / LensMaskBudget::DEFAULT.0).ilog2();
        let mut frame = self.render_once(report)?;
        for _ in 0..doublings {
            let lost = frame.lens_mask.is_some_and(|s| s.lost_fragments > 0);
            if !lost || self.app.world().entity(self.camera).contains::<LensMaskBudget>() {
                break;
            }
            frame = self.render_once(report)?;
        }
        let factor = self.target_factor;
        if factor > 1 {
            let (w, h) = (self.size.x, self.size.y);
            frame.rgba = downsample_srgb8(&frame.rgba, w, h, factor);
            frame.depth = downsample_depth(&frame.depth, w, h, factor);
            (frame.width, frame.height) = (w, h);
        }
        Ok(frame)
    }

    /// Labels and distances to draw over every image from now on (none: the image as drawn).
    pub fn set_annotations(&mut self, annotations: Annotations) {
        self.app.world_mut().resource_mut::<SceneAnnotations>().0 = annotations;
    }

    /// Draws the labels and distances over a finished frame, where there are any.
    fn draw_annotations(&mut self, frame: &mut FrameCapture) {
        if self.app.world().resource::<SceneAnnotations>().0.is_empty() {
            return;
        }
        let size = Vec2::new(frame.width as f32, frame.height as f32);
        let world = self.app.world_mut();
        let Ok((labels, lines)) = world.run_system_once_with(camera_annotations, (self.camera, size)) else { return };
        let background = self.background.backdrop();
        let mut image = RgbaImage::from_raw(frame.width, frame.height, std::mem::take(&mut frame.rgba))
            .expect("capture size matches its pixels");
        overlay::draw(&mut image, &TextPainter::default(), &labels, &lines, Palette::for_background(background));
        frame.rgba = image.into_raw();
    }

    /// The reference's lens samples of the image being drawn: (per update, all), where it draws.
    fn reference_samples(&self) -> Option<(u32, u32)> {
        let dof = self.app.world().entity(self.camera).get::<DepthOfFieldSettings>()?;
        (dof.mode == DofMode::Reference).then_some((dof.samples_per_frame.max(1), dof.samples))
    }

    fn render_once(
        &mut self,
        report: &mut dyn FnMut(u32, u32) -> ControlFlow<()>,
    ) -> Result<FrameCapture, RenderError> {
        let updates = self.reference_samples().map_or(0, |(per_update, all)| all.div_ceil(per_update));
        let limit = MAX_FRAMES_UNTIL_READY + updates;
        for _ in 0..limit {
            self.app.update();
            let (done, all) = match self.reference_samples() {
                Some((_, all)) => (self.app.world().resource::<ReferenceProgress>().0.load(Ordering::Relaxed), all),
                None => (0, 0),
            };
            if report(done, all).is_break() {
                return Err(RenderError::Stopped);
            }
            // A movie may have changed the mode, and with it how antialiasing is done.
            self.apply_sampling();
            let trajectory_shown = self.wait_for_trajectory_frame()?;
            let wanted = *self.app.world().resource::<AtomRevision>();
            let size = self.size * self.target_factor;
            if let Some(frame) = self.frames.try_iter().last()
                && trajectory_shown
                && frame.atoms_drawn
                && frame.atoms == wanted
                && (frame.width, frame.height) == (size.x, size.y)
            {
                return Ok(frame);
            }
        }
        Err(RenderError::NotReady(limit))
    }

    /// Whether the atoms show the trajectory frame under the play head (or there is no
    /// trajectory). If not, waits until that frame is decoded, so that the next update shows
    /// it: a render never races the decoder.
    fn wait_for_trajectory_frame(&mut self) -> Result<bool, RenderError> {
        let Some(mut playback) = self.app.world_mut().get_resource_mut::<Playback>() else { return Ok(true) };
        if playback.shows_head() {
            return Ok(true);
        }
        playback.wait_for_head(FRAME_DECODE_TIMEOUT)?;
        Ok(false)
    }

    /// For benchmarks: stop reading frames back, and make every frame wait for the GPU so
    /// that [`Self::timed_frame`] measures the whole frame.
    pub fn set_benchmark_mode(&mut self, on: bool) {
        let world = self.app.world_mut();
        if on {
            world.entity_mut(self.camera).remove::<CaptureView>();
        } else {
            world.entity_mut(self.camera).insert(self.capture.clone());
        }
        let render_world = self.app.sub_app_mut(RenderApp).world_mut();
        if on {
            render_world.insert_resource(WaitForGpuEachFrame);
        } else {
            render_world.remove_resource::<WaitForGpuEachFrame>();
        }
    }

    /// One frame, timed from the start of the update to the GPU's end of work (in benchmark
    /// mode).
    pub fn timed_frame(&mut self) -> Duration {
        let start = Instant::now();
        self.app.update();
        start.elapsed()
    }
}
