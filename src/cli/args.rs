//! The options the headless commands share: image, camera, look, lens, ambient occlusion, and
//! how their values are parsed. Errors name the option.

use crate::annotate::{AnnotationSpecs, Annotations, DistanceSpec, LabelSpec};
use crate::headless::{Background, HeadlessRenderer};
use crate::occlusion::{OcclusionSettings, OcclusionSettingsError};
use crate::optics::outline::OutlineError;
use crate::optics::{DEFAULT_F_NUMBER, DEFAULT_FOV_Y_DEGREES, DofMode, Lens, LookAt, OpticsError, Outline};
use crate::pbc::PbcMode;
use crate::render::{DepthOfFieldSettings, Shading};
use crate::representation::style::{Representation, StyleError, StyleSizes};
use crate::scene::{ColorScheme, Molecule};
use crate::secondary::SecondarySource;
use crate::selection::Selection;
use crate::structure::Structure;
use bevy::math::Vec3;
use clap::{Args, ValueEnum};
use std::error::Error;

/// How a headless image looks: image size, camera, shading, colours.
#[derive(Args, Clone)]
pub struct SceneArgs {
    /// Image width, pixels.
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height, pixels.
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Camera position, Å (default: the molecule's oriented view, along its smallest principal
    /// axis with its longest across the image; `compare`: framing it from +z).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point looked at, Å (default: the molecule's centre).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Camera up vector (default: the oriented view's, or +Y where --eye is given or `compare`
    /// measures).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_vec3, allow_hyphen_values = true)]
    pub up: Option<Vec3>,
    /// Vertical field of view, degrees.
    #[arg(long, value_name = "DEGREES_VERTICAL", default_value_t = DEFAULT_FOV_Y_DEGREES, allow_hyphen_values = true)]
    pub fov: f32,
    /// How the atoms look.
    #[command(flatten)]
    pub style: StyleArgs,
    /// The lens: mode, focus, aperture.
    #[command(flatten)]
    pub lens: LensArgs,
}

/// How the atoms look, headless: shading, colours, radii, overlays.
#[derive(Args, Clone, Debug)]
pub struct StyleArgs {
    /// A figure preset: `illustrative` is a white background, outlines, flat shading and
    /// ambient occlusion; options given with it win.
    #[arg(long, value_enum)]
    pub look: Option<FigureLook>,
    /// Shading of the atoms [default: lit; flat in the illustrative look].
    #[arg(long, value_enum)]
    pub shading: Option<Shading>,
    /// Background colour, sRGB 0-255, or `transparent`: a PNG with straight alpha which,
    /// composited over any colour in linear light, is the image rendered on that colour
    /// (blurred edges included; it costs two renders, on black and on white) [default: 0,0,0;
    /// 255,255,255 in the illustrative look].
    #[arg(long, value_name = "R,G,B|transparent", value_parser = parse_background)]
    pub background: Option<Background>,
    /// Outlines: silhouettes around the molecule and where its depth jumps, drawn as geometry
    /// (each primitive's halo) so that every depth-of-field mode blurs them as what they outline.
    #[arg(long)]
    pub outline: bool,
    /// The outline's width past the silhouette, pixels.
    #[arg(long, value_name = "PIXELS", default_value_t = Outline::DEFAULT_WIDTH_PIXELS, requires = "outline", allow_hyphen_values = true)]
    pub outline_width: f32,
    /// The outline's colour, sRGB 0-255.
    #[arg(long, value_name = "R,G,B", value_parser = parse_rgb, default_value = "0,0,0", requires = "outline")]
    pub outline_color: [u8; 3],
    /// How much farther than an object's silhouette what lies behind it must be to be outlined, Å.
    #[arg(long, value_name = "ANGSTROM", default_value_t = Outline::DEFAULT_DEPTH_JUMP, requires = "outline", allow_hyphen_values = true)]
    pub outline_depth_jump: f32,
    /// auto (carbon by chain, the rest by element; the default, `compare`'s is element) |
    /// element | chain | residue | bfactor | ss (secondary structure) | R,G,B (one sRGB colour
    /// for all atoms).
    #[arg(long, value_name = "SCHEME", value_parser = parse_color_scheme)]
    pub color: Option<ColorScheme>,
    /// Styles and sizes.
    #[command(flatten)]
    pub representation: RepresentationArgs,
    /// Where the secondary structure (the selection words helix, sheet, coil) comes from: the
    /// file's records (DSSP where it has none), or DSSP whatever the file says.
    #[arg(long, value_enum, default_value_t = SecondarySource::File)]
    pub ss: SecondarySource,
    /// Assign the secondary structure by DSSP afresh for every trajectory frame (the cartoon and
    /// `--color ss` follow it), rather than keeping the first frame's.
    #[arg(long)]
    pub ss_per_frame: bool,
    /// Molecules across the periodic box: `whole` makes every molecule whole (MDAnalysis's
    /// unwrap); `center:SELECTION` also puts the selection's centre at the box centre and wraps
    /// the other molecules into the box around it; `off` shows the file's coordinates.
    #[arg(long, value_name = "whole|center:SEL|off", default_value = "off", value_parser = parse_pbc)]
    pub pbc: PbcMode,
    /// Show the focal plane as the viewer's overlay does: a cyan line where it cuts the atoms,
    /// a cyan wash over what lies behind it.
    #[arg(long)]
    pub focal_plane: bool,
    /// Tint these atoms as the viewer tints its selection (VMD's selection language: A:42,
    /// `sidechain and within 5 of resname ATP`).
    #[arg(long, value_name = "SELECTION")]
    pub highlight: Option<String>,
    /// Whether these set up a measurement (`compare`): its fixed look, spheres and no occlusion,
    /// where no option says otherwise, rather than the viewer's.
    #[arg(skip)]
    pub measuring: bool,
    /// Ambient occlusion.
    #[command(flatten)]
    pub occlusion: OcclusionArgs,
    /// Labels and distances.
    #[command(flatten)]
    pub annotations: AnnotationArgs,
}

/// Labels and distances drawn over the image (the window's and the headless commands').
#[derive(Args, Clone, Debug, Default)]
pub struct AnnotationArgs {
    /// Label a selection's residues (repeat it): `SELECTION[:FORMAT]`, the format after the
    /// last colon, `{resname}{resid}` by default; fields `{resname}` `{resid}` `{chain}`
    /// `{name}` `{index}` `{element}` and free text (`{name}` or `{index}` labels each atom).
    /// A label sits beside its residue's CA, drawn crisp over the image.
    #[arg(long, value_name = "SEL[:FORMAT]")]
    pub label: Vec<String>,
    /// Show the labels whose anchor the molecule hides too.
    #[arg(long)]
    pub label_occluded: bool,
    /// Draw the distance between two selections' centres (each one atom, or the centroid of
    /// several) as a dashed line with its length in Å; repeat it for more.
    #[arg(long, num_args = 2, value_names = ["SEL1", "SEL2"], action = clap::ArgAction::Append)]
    pub distance: Vec<String>,
}

impl AnnotationArgs {
    /// Checks the labels' selections and formats and the distances' selections.
    pub fn validate(&self) -> Result<(), Box<dyn Error>> {
        self.specs().map(|_| ())
    }

    /// What these ask for, parsed; the error names the option.
    pub fn specs(&self) -> Result<AnnotationSpecs, Box<dyn Error>> {
        let label = |t: &String| LabelSpec::parse(t).map(|s| (t.clone(), s)).map_err(|e| format!("--label {t:?}: {e}"));
        let distance = |p: &[String]| DistanceSpec::parse(&p[0], &p[1]).map_err(|e| format!("--distance: {e}"));
        Ok(AnnotationSpecs {
            labels: self.label.iter().map(label).collect::<Result<_, _>>()?,
            distances: self.distance.chunks(2).map(distance).collect::<Result<_, _>>()?,
            show_occluded: self.label_occluded,
        })
    }

    /// The labels and distances these ask for on `structure`; a label selection that names no
    /// atom labels nothing, with a warning.
    pub fn annotations(&self, structure: &Structure) -> Result<Annotations, Box<dyn Error>> {
        let (annotations, warnings) = self.specs()?.resolve(structure)?;
        for warning in warnings {
            eprintln!("molfocus: warning: {warning}");
        }
        Ok(annotations)
    }
}

/// How atoms and bonds are drawn: styles and sizes.
#[derive(Args, Clone, Debug)]
pub struct RepresentationArgs {
    /// spheres | ball-and-stick | licorice | cartoon | surface | hidden for every atom, or STYLE:SELECTION
    /// to restyle a selection in VMD's language (repeat it: `--style cartoon --style
    /// licorice:"same residue as within 5 of resname ATP" --style hidden:water`; later ones win;
    /// cartoon draws the backbone of protein and nucleic chains and hides their atoms, which a
    /// later style shows beside it; surface wraps the atoms each surface style leaves styled so
    /// in one solvent-excluded surface: `--style surface:"chain A" --style surface:"chain B"`
    /// gives two that meet at the interface).
    #[arg(long, value_name = "STYLE[:SELECTION]")]
    pub style: Vec<String>,
    /// Spheres: multiplies the van der Waals radii.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub radius_scale: f32,
    /// Ball-and-stick: the atoms' radius, times their van der Waals radius.
    #[arg(long, default_value_t = crate::representation::style::BALL_AND_STICK_ATOM_SCALE, allow_hyphen_values = true)]
    pub atom_scale: f32,
    /// Every bond's radius, Å (default: 0.15 ball-and-stick, 0.25 licorice).
    #[arg(long, value_name = "ANGSTROM", allow_hyphen_values = true)]
    pub bond_radius: Option<f32>,
    /// Surfaces: the solvent probe's radius, Å (0 to 10; 0 gives the van der Waals surface).
    #[arg(long, value_name = "ANGSTROM", default_value_t = crate::representation::style::PROBE_RADIUS, allow_hyphen_values = true)]
    pub probe: f32,
    /// Surfaces: the grid spacing, Å (0.1 to 5; default by each surface's atoms: 0.5 up to
    /// 20,000, 0.8 to 100,000, 1.3 to 500,000, 2 beyond, as Mol* chooses).
    #[arg(long, value_name = "ANGSTROM", allow_hyphen_values = true)]
    pub surface_resolution: Option<f32>,
}

impl RepresentationArgs {
    /// The styles and sizes these options ask for (selections not yet resolved); the error
    /// names the option.
    pub fn representation(&self) -> Result<Representation, Box<dyn Error>> {
        let sizes = StyleSizes {
            radius_scale: self.radius_scale,
            atom_scale: self.atom_scale,
            bond_radius: self.bond_radius,
            probe: self.probe,
            surface_resolution: self.surface_resolution,
        };
        sizes.validate().map_err(|e| match e {
            StyleError::Size { name, .. } | StyleError::Range { name, .. } => {
                format!("--{}: {e}", name.replace(' ', "-"))
            }
            e => e.to_string(),
        })?;
        let mut representation = Representation { sizes, ..Default::default() };
        for text in &self.style {
            representation.add(text).map_err(|e| format!("--style {e}"))?;
        }
        Ok(representation)
    }
}

/// Ambient occlusion, worked out per atom so that every depth-of-field mode shades it alike.
#[derive(Args, Clone, Debug)]
pub struct OcclusionArgs {
    /// Per-atom ambient occlusion: crevices and pockets darkened by the atoms around them (on
    /// unless switched off; `compare` measures without it unless switched on).
    #[arg(long, value_enum)]
    pub ao: Option<Switch>,
    /// How far from an atom's surface other atoms shadow it, Å (0 to 20).
    #[arg(long, value_name = "ANGSTROM", default_value_t = crate::occlusion::DEFAULT_RADIUS_ANGSTROM, allow_hyphen_values = true)]
    pub ao_radius: f32,
    /// How dark the occlusion is, 0 (none) to 1 (full).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub ao_strength: f32,
}

/// A feature switched on or off on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Switch {
    /// On.
    On,
    /// Off.
    Off,
}

impl OcclusionArgs {
    /// The occlusion settings these options ask for (on where `--ao` is not given, unless
    /// `measuring`), their ranges checked.
    pub fn settings(&self, measuring: bool) -> Result<OcclusionSettings, Box<dyn Error>> {
        let settings = OcclusionSettings {
            enabled: self.ao.map_or(!measuring, |ao| ao == Switch::On),
            radius_angstrom: self.ao_radius,
            strength: self.ao_strength,
        };
        settings.validate().map_err(flagged(|e| match e {
            OcclusionSettingsError::Radius(_) => "--ao-radius",
            OcclusionSettingsError::Strength(_) => "--ao-strength",
        }))?;
        Ok(settings)
    }
}

/// A settings error as the command line reports it: the option it names (`flag_of`), then
/// the error.
fn flagged<E: std::fmt::Display>(flag_of: impl Fn(&E) -> &'static str) -> impl Fn(E) -> String {
    move |e| format!("{}: {e}", flag_of(&e))
}

/// Figure presets (`--look`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FigureLook {
    /// White background, outlines, flat shading, ambient occlusion: the look of textbook and
    /// cover figures (ChimeraX's silhouettes, Goodsell's style).
    Illustrative,
}

impl StyleArgs {
    /// Checks the style options' ranges; the error names the option.
    pub fn validate(&self) -> Result<(), Box<dyn Error>> {
        self.representation.representation()?;
        self.occlusion.settings(self.measuring && !self.illustrative())?;
        self.outline()?;
        self.annotations.validate()
    }

    fn illustrative(&self) -> bool {
        self.look == Some(FigureLook::Illustrative)
    }

    /// The shading asked for, or the look's.
    pub fn shading(&self) -> Shading {
        self.shading.unwrap_or(if self.illustrative() { Shading::Flat } else { Shading::Lit })
    }

    /// The background asked for, or the look's.
    pub fn background(&self) -> Background {
        self.background.unwrap_or(Background::Color(if self.illustrative() { [255; 3] } else { [0; 3] }))
    }

    /// The outlines asked for (or the look's), their ranges checked; the error names the option.
    pub fn outline(&self) -> Result<Option<Outline>, Box<dyn Error>> {
        if !self.outline && !self.illustrative() {
            return Ok(None);
        }
        let outline = Outline {
            width_pixels: self.outline_width,
            color: self.outline_color,
            depth_jump: self.outline_depth_jump,
        };
        outline.validate().map_err(flagged(|e| match e {
            OutlineError::Width(_) => "--outline-width",
            OutlineError::DepthJump(_) => "--outline-depth-jump",
        }))?;
        Ok(Some(outline))
    }

    /// Applies these to a renderer about to show `structure`: where no `--style` is given, the
    /// structure's opening look (spheres when `measuring`).
    pub fn apply(&self, renderer: &mut HeadlessRenderer, structure: &Structure) -> Result<(), Box<dyn Error>> {
        renderer.set_shading(self.shading());
        renderer.set_background(self.background());
        renderer.set_outline(self.outline()?)?;
        let default = if self.measuring { ColorScheme::Element } else { ColorScheme::Auto };
        renderer.set_coloring(self.color.unwrap_or(default));
        let mut representation = self.representation.representation()?;
        if self.representation.style.is_empty() && !self.measuring {
            representation = Representation::opening(structure, representation.sizes);
        }
        if let Some(problem) = representation.atom_styles(structure).1.first() {
            return Err(format!("--style: {problem}").into());
        }
        renderer.set_style(representation);
        renderer.set_focal_plane_overlay(self.focal_plane);
        renderer.set_secondary_per_frame(self.ss_per_frame);
        renderer.set_ambient_occlusion(self.occlusion.settings(self.measuring && !self.illustrative())?);
        if let Some(selection) = &self.highlight {
            let selection: Selection = selection.parse().map_err(|e| format!("--highlight: {e}"))?;
            let atoms = selection.atoms(structure).map_err(|e| format!("--highlight: {e}"))?;
            renderer.set_highlight(atoms.indices().collect());
        }
        renderer.set_annotations(self.annotations.annotations(structure)?);
        Ok(())
    }
}

/// Depth of field: the mode and the thin lens.
#[derive(Args, Clone)]
pub struct LensArgs {
    /// Depth-of-field mode.
    #[arg(long, value_enum, default_value_t = DofMode::Off)]
    pub dof: DofMode,
    /// View depth of the plane in focus, Å (default: the distance from eye to target).
    #[arg(long, value_name = "ANGSTROM", allow_hyphen_values = true)]
    pub focus_distance: Option<f32>,
    /// Focus on a selection (VMD's language: A:42, 40-50, `resname HEM and name FE`): the focal
    /// plane through the view depth of its atoms' centroid.
    #[arg(long, value_name = "SELECTION", conflicts_with = "focus_distance")]
    pub focus: Option<String>,
    /// Lens (aperture) radius, Å.
    #[arg(long, value_name = "ANGSTROM", allow_hyphen_values = true, conflicts_with = "f_number")]
    pub aperture: Option<f32>,
    /// f-number of a 35-mm-equivalent camera with the same field of view, the molecule at
    /// 1 Å to 1 mm (aperture radius = focal length / 2N). Default f/2 when neither is given.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub f_number: Option<f32>,
    /// Lens samples of the reference and lens-mask modes (default 256 and 64).
    #[arg(long, allow_hyphen_values = true)]
    pub samples: Option<i64>,
    /// Lens-mask fragment pool, fragments per pixel of the image (default 16): larger images
    /// are drawn in bands that fit the pool; a band that overflows it degrades, counted.
    #[arg(long, value_name = "FRAGMENTS", value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub lens_mask_budget: Option<u32>,
}

impl LensArgs {
    /// The lens for a camera; errors name the offending option.
    pub fn lens(&self, look: &LookAt, structure: &Structure) -> Result<Lens, Box<dyn Error>> {
        let focus_distance = match (&self.focus, self.focus_distance) {
            (Some(selection), _) => {
                let selection: Selection = selection.parse().map_err(|e| format!("--focus: {e}"))?;
                look.view_depth(selection.centroid(structure).map_err(|e| format!("--focus: {e}"))?)
            }
            (None, Some(distance)) => distance,
            (None, None) => look.eye.distance(look.target),
        };
        let lens = match (self.aperture, self.f_number) {
            (Some(a), _) => Lens { focus_distance, aperture_radius: a },
            (None, Some(n)) => {
                if !(n.is_finite() && n > 0.0) {
                    return Err(format!("--f-number {n} must be a positive number").into());
                }
                Lens::from_f_number(focus_distance, n, look.fov_y_degrees)
            }
            (None, None) => Lens::from_f_number(focus_distance, DEFAULT_F_NUMBER, look.fov_y_degrees),
        };
        lens.validate().map_err(with_flag)?;
        Ok(lens)
    }

    /// The depth-of-field settings for a camera (mode `off` keeps the lens, for the focal-plane
    /// overlay).
    pub fn settings(&self, look: &LookAt, structure: &Structure) -> Result<DepthOfFieldSettings, Box<dyn Error>> {
        let mode = self.dof;
        let samples = check_samples(self.samples, mode)?;
        let lens = self.lens(look, structure)?;
        Ok(DepthOfFieldSettings::new(mode, lens, samples))
    }
}

/// An optics error with the option it is about.
fn with_flag(e: OpticsError) -> String {
    let flag = match e {
        OpticsError::FocusDistance(_) => "--focus-distance",
        OpticsError::ApertureRadius(_) | OpticsError::AbsurdAperture(_) => "--aperture",
        OpticsError::NotFinite => "--eye/--target/--up/--fov",
        OpticsError::EyeIsTarget(_) => "--eye/--target",
        OpticsError::Up(_) => "--up",
        OpticsError::FieldOfView(_) => "--fov",
        OpticsError::Samples(_) | OpticsError::SamplesPerFrame => "--samples",
    };
    format!("{flag}: {e}")
}

/// `--samples`, or the mode's default; the reference takes up to 65536, lens-mask 256.
pub fn check_samples(samples: Option<i64>, mode: DofMode) -> Result<u32, Box<dyn Error>> {
    let max = mode.max_samples() as i64;
    match samples {
        None => Ok(mode.default_samples()),
        Some(n) if (1..=max).contains(&n) => Ok(n as u32),
        Some(n) => Err(format!("--samples {n} must be 1..={max} for --dof {}", mode.name()).into()),
    }
}

impl SceneArgs {
    /// The camera: as given, with what is missing framed on the molecule (its oriented view,
    /// or from +z when measuring).
    pub fn look_at(&self, structure: &Structure) -> Result<LookAt, Box<dyn Error>> {
        self.validate()?;
        let aspect = self.width as f32 / self.height.max(1) as f32;
        let framed = match self.style.measuring {
            false => opening_view(structure, self.fov, aspect),
            true => {
                let (centre, radius) = structure.bounding_sphere().unwrap_or((Vec3::ZERO, 10.0));
                LookAt::framing(centre, radius + 2.0, self.fov, aspect)
            }
        };
        let target = self.target.unwrap_or(framed.target);
        let eye = self.eye.unwrap_or(target + (framed.eye - framed.target));
        let up = self.up.unwrap_or(if self.eye.is_some() { Vec3::Y } else { framed.up });
        let look = LookAt { eye, target, up, fov_y_degrees: self.fov };
        look.validate().map_err(with_flag)?;
        Ok(look)
    }

    /// Checks the scene options (image size, camera, lens); the error names the option.
    pub fn validate(&self) -> Result<(), Box<dyn Error>> {
        crate::headless::check_size(self.width, self.height)?;
        self.style.validate()
    }

    /// A headless renderer showing `molecule` as these arguments say.
    pub fn renderer(&self, molecule: Molecule) -> Result<HeadlessRenderer, Box<dyn Error>> {
        let mut renderer = HeadlessRenderer::new(self.width, self.height)?;
        self.configure(&mut renderer, molecule)?;
        Ok(renderer)
    }

    /// Sets everything but the image size on `renderer` as these arguments say, and shows
    /// `molecule` (a renderer kept between images, as the Python package keeps one).
    pub fn configure(&self, renderer: &mut HeadlessRenderer, molecule: Molecule) -> Result<(), Box<dyn Error>> {
        let molecule = molecule.with_pbc(&self.style.pbc)?.with_secondary(self.style.ss);
        super::io::report_pbc_note(&molecule);
        let look = self.look_at(&molecule.structure)?;
        let dof = self.lens.settings(&look, &molecule.structure)?;
        renderer.set_camera(&look)?;
        renderer.set_depth_of_field(Some(dof))?;
        renderer.set_lens_mask_budget(self.lens.lens_mask_budget);
        self.style.apply(renderer, &molecule.structure)?;
        renderer.set_molecule(molecule);
        Ok(())
    }
}

/// A structure's first view where no camera is given ([`LookAt::opening`] of its solute), as
/// the viewer opens it.
pub fn opening_view(structure: &Structure, fov_y_degrees: f32, aspect: f32) -> LookAt {
    let points = crate::selection::words::solute_positions(structure);
    LookAt::opening(&points, fov_y_degrees, aspect)
        .unwrap_or_else(|| LookAt::framing(Vec3::ZERO, 10.0, fov_y_degrees, aspect))
}

fn parse_numbers<const N: usize>(s: &str) -> Result<[f32; N], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!("expected {N} comma-separated numbers, got {s:?}"));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("{p:?} is not a finite number"))?;
    }
    Ok(out)
}

/// Reads `x,y,z`.
pub fn parse_vec3(s: &str) -> Result<Vec3, String> {
    parse_numbers::<3>(s).map(Vec3::from_array)
}

/// Reads a colour as `r,g,b`, whole numbers 0-255.
pub fn parse_rgb(s: &str) -> Result<[u8; 3], String> {
    let v = parse_numbers::<3>(s)?;
    if v.iter().any(|c| !(0.0..=255.0).contains(c) || c.fract() != 0.0) {
        return Err(format!("colour components must be whole numbers 0-255, got {s:?}"));
    }
    Ok(v.map(|c| c as u8))
}

/// Reads a background: `transparent` or a colour.
pub fn parse_background(s: &str) -> Result<Background, String> {
    match s.trim().eq_ignore_ascii_case("transparent") {
        true => Ok(Background::Transparent),
        false => parse_rgb(s).map(Background::Color).map_err(|e| format!("{e}, or transparent")),
    }
}

/// Reads a `--pbc` mode.
pub fn parse_pbc(s: &str) -> Result<PbcMode, String> {
    s.parse()
}

/// Reads a colour scheme by the name the help lists.
pub fn parse_color_scheme(s: &str) -> Result<ColorScheme, String> {
    if let Some((_, scheme)) = ColorScheme::NAMED.iter().find(|(name, _)| name.eq_ignore_ascii_case(s)) {
        return Ok(*scheme);
    }
    parse_rgb(s)
        .map(ColorScheme::Uniform)
        .map_err(|_| format!("unknown colouring {s:?}: use auto, element, chain, residue, bfactor, ss or R,G,B"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vectors_colours_and_schemes() {
        assert_eq!(parse_vec3("-3.7, 9.6,14.3").unwrap(), Vec3::new(-3.7, 9.6, 14.3));
        assert!(parse_vec3("1,2").is_err());
        assert!(parse_vec3("1,2,nan").is_err());
        assert_eq!(parse_rgb("255,0,12").unwrap(), [255, 0, 12]);
        assert!(parse_rgb("256,0,0").is_err());
        assert!(parse_rgb("1.5,0,0").is_err());
        assert_eq!(parse_color_scheme("chain").unwrap(), ColorScheme::Chain);
        assert_eq!(parse_color_scheme("255,255,255").unwrap(), ColorScheme::Uniform([255; 3]));
        assert!(parse_color_scheme("rainbow").unwrap_err().contains("rainbow"));
    }
}
