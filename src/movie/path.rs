//! Camera path files: keyframes at times (s) with a look-at camera, focus (a selection
//! or a distance), lens and depth-of-field mode, an optional trajectory frame, and the easing
//! of the segment each starts. RON, human-editable, versioned; see `docs/camera-path.md`.
//! Evaluating a path at a time gives the shot: camera (eye and target on a C1 spline, the up
//! vector from the slerped key orientations, so no flips), lens (eased between keys) and
//! trajectory frame. Plain Rust.

use super::spline::{Easing, ease_in_out, interpolate, interpolate_scalar, segment};
use crate::occlusion::OcclusionSettings;
use crate::optics::{DEFAULT_F_NUMBER, DofMode, Lens, LookAt};
use crate::selection::Selection;
use crate::structure::Structure;
use glam::{Mat4, Quat, Vec3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The path-file version this build reads and writes.
pub const PATH_VERSION: u32 = 1;

/// Where a keyframe puts the focal plane.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Focus {
    /// View depth of the plane in focus, Å.
    Distance(f32),
    /// The view depth of the centroid of the atoms a selection names (as `--focus`: `"42"`,
    /// `"resname ATP and noh"`), following them as they move.
    Residues(String),
}

fn default_up() -> Vec3 {
    Vec3::Y
}

fn default_fov() -> f32 {
    40.0
}

/// A keyframe: where the camera is at a time, and optionally the lens, mode and frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Keyframe {
    /// Seconds from the start of the movie.
    pub time: f32,
    /// Camera position, Å.
    pub eye: Vec3,
    /// The point the camera looks at, Å.
    pub target: Vec3,
    /// Camera up vector.
    #[serde(default = "default_up")]
    pub up: Vec3,
    /// Vertical field of view, degrees.
    #[serde(default = "default_fov")]
    pub fov: f32,
    /// Default: the distance from eye to target.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub focus: Option<Focus>,
    /// Lens radius, Å; or `f_number`. Default: the previous keyframe's lens (f/2 at the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aperture: Option<f32>,
    /// The lens as an f-number, 35 mm equivalent (`aperture` wins when both are given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub f_number: Option<f32>,
    /// Default: the previous keyframe's mode (coverage at the first).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dof: Option<DofMode>,
    /// Trajectory frame at this time, counting from 1 (fractions blend neighbouring frames).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<f32>,
    /// Styles from this keyframe on, as `--style` takes them (`["spheres", "licorice:resname
    /// ATP"]`); styles switch, they do not blend. Default: the previous keyframe's (the
    /// command line's before the first that sets one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub style: Option<Vec<String>>,
    /// Labels from this keyframe on, as `--label` takes them (`["resname XK2:{resname}",
    /// "A:25"]`, `[]` for none). Default: the previous keyframe's (the command line's before
    /// the first that sets them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<Vec<String>>,
    /// How the segment from this keyframe to the next moves.
    #[serde(default)]
    pub easing: Easing,
}

/// A camera path file (docs/camera-path.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraPath {
    /// The file format's version ([`PATH_VERSION`]).
    pub version: u32,
    /// Structure file, relative to the path file (default: the embedded adenylate kinase).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub structure: Option<PathBuf>,
    /// Trajectory file, relative to the path file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<PathBuf>,
    /// Trajectory frames per second of movie time where no keyframe names a frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory_rate: Option<f32>,
    /// Ambient occlusion for the whole movie (default: the `record` command's `--ao` options).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ambient_occlusion: Option<OcclusionSettings>,
    /// The keyframes, at increasing times.
    pub keyframes: Vec<Keyframe>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
/// A path file that cannot be read, with the file and where in it.
pub struct PathError {
    /// The file.
    pub path: String,
    /// What is wrong, with line and column where known.
    pub message: String,
}

/// What a path shows at one time: camera, lens, mode and trajectory frame (1-based).
#[derive(Clone, Debug, PartialEq)]
pub struct Shot {
    /// Where the camera is and looks.
    pub look: LookAt,
    /// Focus distance and aperture.
    pub lens: Lens,
    /// The depth-of-field mode.
    pub mode: DofMode,
    /// The trajectory frame shown (from 1; fractions blend), if the movie plays one.
    pub frame: Option<f32>,
    /// The styles from the last keyframe that set them (`--style` texts), if any did.
    pub style: Option<Vec<String>>,
    /// The labels from the last keyframe that set them (`--label` texts), if any did.
    pub label: Option<Vec<String>>,
}

fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

impl CameraPath {
    /// Reads and checks a path file; errors give the line and column.
    pub fn load(path: &Path) -> Result<Self, PathError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| PathError { path: name.clone(), message: format!("cannot read: {e}") })?;
        Self::parse(&name, &text)
    }

    /// Reads path text (`name` is the file it came from, for errors) and checks it.
    pub fn parse(name: &str, text: &str) -> Result<Self, PathError> {
        let fail = |message: String| PathError { path: name.to_string(), message };
        let parsed: CameraPath = ron_options().from_str(text).map_err(|e| {
            fail(format!("{}:{}: {} (see docs/camera-path.md)", e.span.start.line, e.span.start.col, e.code))
        })?;
        parsed.check().map_err(fail)?;
        Ok(parsed)
    }

    /// The path as RON text.
    pub fn to_ron(&self) -> String {
        let pretty = ron::ser::PrettyConfig::default().struct_names(false);
        ron_options().to_string_pretty(self, pretty).expect("a camera path serializes")
    }

    /// Writes the path file.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        let partial = path.with_extension("partial");
        std::fs::write(&partial, self.to_ron())?;
        std::fs::rename(partial, path)
    }

    fn check(&self) -> Result<(), String> {
        if self.version != PATH_VERSION {
            return Err(format!("version {} is not one molfocus reads (it reads {PATH_VERSION})", self.version));
        }
        if let Some(occlusion) = &self.ambient_occlusion {
            occlusion.validate().map_err(|e| format!("ambient_occlusion: {e}"))?;
        }
        if self.keyframes.len() < 2 {
            return Err(format!("a camera path needs at least 2 keyframes, this one has {}", self.keyframes.len()));
        }
        for (i, key) in self.keyframes.iter().enumerate() {
            let at = |m: String| format!("keyframe {} (time {}): {m}", i + 1, key.time);
            if !key.time.is_finite() || key.time < 0.0 {
                return Err(at("time must be a number of seconds, 0 or more".into()));
            }
            if i > 0 && key.time <= self.keyframes[i - 1].time {
                return Err(at("keyframe times must increase".into()));
            }
            LookAt { eye: key.eye, target: key.target, up: key.up, fov_y_degrees: key.fov }
                .validate()
                .map_err(|e| at(e.to_string()))?;
            if let Some(a) = key.aperture.filter(|a| !(a.is_finite() && *a >= 0.0)) {
                return Err(at(format!("aperture {a} must be zero or a positive number of Å")));
            }
            if let Some(n) = key.f_number.filter(|n| !(n.is_finite() && *n > 0.0)) {
                return Err(at(format!("f_number {n} must be positive")));
            }
            if let Some(Focus::Distance(d)) =
                key.focus.as_ref().filter(|f| matches!(f, Focus::Distance(d) if !(d.is_finite() && *d > 0.0)))
            {
                return Err(at(format!("focus distance {d} must be a positive number of Å")));
            }
            if let Some(Focus::Residues(s)) = &key.focus {
                s.parse::<Selection>().map_err(|e| at(e.to_string()))?;
            }
            for text in key.style.iter().flatten() {
                crate::representation::style::Representation::default()
                    .add(text)
                    .map_err(|e| at(format!("style {e}")))?;
            }
            for text in key.label.iter().flatten() {
                crate::annotate::LabelSpec::parse(text).map_err(|e| at(format!("label {text:?}: {e}")))?;
            }
            if let Some(f) = key.frame.filter(|f| !(f.is_finite() && *f >= 1.0)) {
                return Err(at(format!("frame {f} must be 1 or more")));
            }
        }
        if let Some(rate) = self.trajectory_rate.filter(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(format!("trajectory_rate {rate} must be positive"));
        }
        Ok(())
    }

    /// A file path named in the path file, resolved against the path file's folder.
    pub fn resolve(path_file: &Path, named: &Path) -> PathBuf {
        path_file.parent().map_or_else(|| named.to_path_buf(), |dir| dir.join(named))
    }

    /// Whether the path moves through trajectory frames (a rate, or a keyframe's frame).
    pub fn plays_trajectory(&self) -> bool {
        self.trajectory_rate.is_some() || self.keyframes.iter().any(|k| k.frame.is_some())
    }

    /// The time of the last keyframe, s.
    pub fn duration(&self) -> f32 {
        self.keyframes.last().map_or(0.0, |k| k.time)
    }

    fn times(&self) -> Vec<f32> {
        self.keyframes.iter().map(|k| k.time).collect()
    }

    /// The atoms each focus keyframe selects, resolved against `structure` (a selection that
    /// selects nothing is an error naming the keyframe).
    pub fn focus_atoms(&self, structure: &Structure) -> Result<Vec<Option<Vec<u32>>>, String> {
        self.keyframes
            .iter()
            .enumerate()
            .map(|(i, key)| match &key.focus {
                Some(Focus::Residues(text)) => {
                    let selection: Selection = text.parse().map_err(|e| format!("keyframe {}: {e}", i + 1))?;
                    selection
                        .atoms(structure)
                        .map(|atoms| Some(atoms.indices().collect()))
                        .map_err(|e| format!("keyframe {}: focus {text}: {e}", i + 1))
                }
                _ => Ok(None),
            })
            .collect()
    }

    /// The shot at time `t`. `focus_point` gives the centroid of a focus keyframe's atoms
    /// (by keyframe index) where the atoms are at this time.
    pub fn shot(&self, t: f32, focus_point: impl Fn(usize) -> Option<Vec3>) -> Shot {
        let keys = &self.keyframes;
        let times = self.times();
        let easings: Vec<Easing> = keys.iter().map(|k| k.easing).collect();
        let channel = |f: &dyn Fn(&Keyframe) -> Vec3| -> Vec3 {
            let points: Vec<Vec3> = keys.iter().map(f).collect();
            interpolate(&times, &points, &easings, t)
        };
        let eye = channel(&|k| k.eye);
        let target = channel(&|k| k.target);
        let fov = interpolate_scalar(&times, &keys.iter().map(|k| k.fov).collect::<Vec<_>>(), &easings, t);
        let (k, s) = segment(&times, t);
        let up = self.up_at(k, s);
        let look = LookAt { eye, target, up, fov_y_degrees: fov };
        // Focus and lens ease from key to key (a focus pull), evaluated with this camera.
        let focus_at = |i: usize| match &keys[i].focus {
            Some(Focus::Distance(d)) => *d,
            Some(Focus::Residues(_)) => focus_point(i).map_or(eye.distance(target), |p| look.view_depth(p)),
            None => (target - eye).dot((target - eye).normalize_or_zero()),
        };
        let pull = ease_in_out(s);
        let next = (k + 1).min(keys.len() - 1);
        let focus_distance = (focus_at(k) + (focus_at(next) - focus_at(k)) * pull).max(0.01);
        let (a0, a1) = (self.aperture_of(k), self.aperture_of(next));
        let lens = Lens { focus_distance, aperture_radius: a0 + (a1 - a0) * pull };
        // A segment between a sharp key and a blurred one is drawn with depth of field, its
        // aperture opening from zero: the blur fades in rather than switching on.
        let mode = match self.mode_of(k) {
            DofMode::Off => self.mode_of(next),
            mode => mode,
        };
        let style = keys[..=k].iter().rev().find_map(|key| key.style.clone());
        let label = keys[..=k].iter().rev().find_map(|key| key.label.clone());
        Shot { look, lens, mode, frame: self.frame_at(t), style, label }
    }

    /// Orientation of each key (looking from eye to target), slerped the short way round,
    /// gives the up vector between keys.
    fn up_at(&self, k: usize, s: f32) -> Vec3 {
        let orientation =
            |key: &Keyframe| Quat::from_mat4(&Mat4::look_at_rh(key.eye, key.target, key.up).inverse()).normalize();
        let keys = &self.keyframes;
        let q0 = orientation(&keys[k]);
        let mut q1 = orientation(&keys[(k + 1).min(keys.len() - 1)]);
        if q0.dot(q1) < 0.0 {
            q1 = -q1;
        }
        q0.slerp(q1, ease_in_out(s)) * Vec3::Y
    }

    /// The mode keyframe `index` sets or keeps from the keyframes before it (coverage at first).
    pub fn mode_of(&self, index: usize) -> DofMode {
        self.keyframes[..=index].iter().rev().find_map(|key| key.dof).unwrap_or(DofMode::Coverage)
    }

    /// The key's lens radius; zero where its mode is off.
    fn aperture_of(&self, index: usize) -> f32 {
        if self.mode_of(index) == DofMode::Off {
            return 0.0;
        }
        self.keyframes[..=index]
            .iter()
            .rev()
            .find_map(|key| match (key.aperture, key.f_number) {
                (Some(a), _) => Some(a),
                (None, Some(n)) => Some(Lens::from_f_number(1.0, n, key.fov).aperture_radius),
                _ => None,
            })
            .unwrap_or_else(|| Lens::from_f_number(1.0, DEFAULT_F_NUMBER, self.keyframes[0].fov).aperture_radius)
    }

    /// The trajectory frame (1-based, fractional) at time `t`: linear between the keyframes
    /// that name one, else `1 + rate t`; None without either.
    fn frame_at(&self, t: f32) -> Option<f32> {
        let keyed: Vec<(f32, f32)> = self.keyframes.iter().filter_map(|k| k.frame.map(|f| (k.time, f))).collect();
        match keyed.as_slice() {
            [] => self.trajectory_rate.map(|rate| 1.0 + rate * t),
            [(_, f)] => Some(*f),
            _ => {
                let times: Vec<f32> = keyed.iter().map(|k| k.0).collect();
                let frames: Vec<f32> = keyed.iter().map(|k| k.1).collect();
                Some(interpolate_scalar(&times, &frames, &vec![Easing::Linear; keyed.len()], t))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A path file names a mode as RON names enum variants: the command line's name in
    /// CamelCase (`lens-mask`, `LensMask`), every one listed in docs/camera-path.md.
    #[test]
    fn path_files_spell_every_mode_as_the_command_line_does_in_camel_case() {
        let guide = include_str!("../../docs/camera-path.md");
        for (name, mode) in DofMode::ALL {
            let camel: String = name.split('-').map(|word| word[..1].to_ascii_uppercase() + &word[1..]).collect();
            let written = ron::to_string(&mode).unwrap();
            assert_eq!(written, camel, "{name}");
            assert_eq!(ron::from_str::<DofMode>(&camel).unwrap(), mode);
            assert!(guide.contains(&camel), "docs/camera-path.md does not list {camel}");
        }
    }

    const EXAMPLE: &str = r#"
    // Two keys: a dolly in with a focus pull onto residue 42.
    (
        version: 1,
        structure: "adk_open.pdb",
        ambient_occlusion: (enabled: true, radius_angstrom: 5, strength: 1),
        keyframes: [
            (time: 0, eye: (0, 0, 150), target: (0, 0, 0), f_number: 2.8, dof: Coverage),
            (time: 4, eye: (40, 0, 90), target: (0, 5, 0), focus: Residues("42"), easing: EaseInOut),
        ],
    )
    "#;

    #[test]
    fn reads_a_documented_example_and_round_trips() {
        let path = CameraPath::parse("example.ron", EXAMPLE).unwrap();
        assert_eq!(path.keyframes.len(), 2);
        assert_eq!(path.structure.as_deref(), Some(Path::new("adk_open.pdb")));
        assert_eq!(path.keyframes[1].focus, Some(Focus::Residues("42".into())));
        let occlusion = OcclusionSettings { enabled: true, radius_angstrom: 5.0, strength: 1.0 };
        assert_eq!(path.ambient_occlusion, Some(occlusion));
        assert_eq!(CameraPath::parse("again.ron", &path.to_ron()).unwrap(), path);
    }

    #[test]
    fn the_shipped_example_reads() {
        let example = include_str!("../../examples/adk_flythrough.ron");
        let path = CameraPath::parse("examples/adk_flythrough.ron", example).unwrap();
        assert_eq!((path.keyframes.len(), path.duration()), (4, 6.0));
    }

    #[test]
    fn bad_files_say_where_and_why() {
        let cases = [
            ("(version: 1, keyframes: [(time: 0, eye: (0, 0, 1), target: (0, 0, 0))])", "at least 2 keyframes"),
            ("(version: 2, keyframes: [])", "version 2"),
            (
                "(version: 1, ambient_occlusion: (enabled: true, radius_angstrom: 99, strength: 1), keyframes: [])",
                "ambient_occlusion: ambient occlusion radius",
            ),
            ("(version: 1,\n keyframes: [(time: 0, eye: (0, 0), target: (0, 0, 0))])", "2:"),
            (
                "(version: 1, keyframes: [(time: 1, eye: (0,0,5), target: (0,0,0)), (time: 1, eye: (0,0,6), target: (0,0,0))])",
                "keyframe 2 (time 1): keyframe times must increase",
            ),
            (
                "(version: 1, keyframes: [(time: 0, eye: (0,0,5), target: (0,0,5)), (time: 1, eye: (0,0,6), target: (0,0,0))])",
                "same point",
            ),
            (
                "(version: 1, keyframes: [(time: 0, eye: (0,0,5), target: (0,0,0), focus: Residues(\"A:\")), (time: 1, eye: (0,0,6), target: (0,0,0))])",
                "unknown word \"A:\" at column 1",
            ),
        ];
        for (text, needle) in cases {
            let error = CameraPath::parse("bad.ron", text).unwrap_err().to_string();
            assert!(error.starts_with("bad.ron: ") && error.contains(needle), "{error}");
        }
    }

    #[test]
    fn shots_hit_the_keys_and_pull_focus_smoothly() {
        let path = CameraPath::parse("example.ron", EXAMPLE).unwrap();
        let residue = Vec3::new(5.0, 5.0, -10.0);
        let at = |t: f32| path.shot(t, |_| Some(residue));
        let start = at(0.0);
        assert_eq!(start.look.eye, Vec3::new(0.0, 0.0, 150.0));
        assert!((start.lens.focus_distance - 150.0).abs() < 1e-3);
        assert!((start.lens.aperture_radius - Lens::from_f_number(1.0, 2.8, 40.0).aperture_radius).abs() < 1e-5);
        let end = at(4.0);
        assert!(end.look.eye.distance(Vec3::new(40.0, 0.0, 90.0)) < 1e-4);
        assert!((end.lens.focus_distance - end.look.view_depth(residue)).abs() < 1e-3);
        assert_eq!(end.mode, DofMode::Coverage);
        // The up vector stays up (no flip) all the way.
        assert!((0..=40).all(|i| at(i as f32 * 0.1).look.up.y > 0.9));
        assert_eq!(start.frame, None);
    }

    #[test]
    fn blur_fades_in_from_a_sharp_key() {
        let text = EXAMPLE.replace("dof: Coverage", "dof: Off").replace("EaseInOut)", "EaseInOut, dof: Coverage)");
        let path = CameraPath::parse("sharp-start.ron", &text).unwrap();
        let at = |t: f32| path.shot(t, |_| None);
        assert_eq!((at(0.0).lens.aperture_radius, at(0.0).mode), (0.0, DofMode::Coverage));
        let apertures: Vec<f32> = (0..=8).map(|i| at(i as f32 * 0.5).lens.aperture_radius).collect();
        assert!(apertures.windows(2).all(|w| w[1] >= w[0]) && apertures[8] > 0.0, "{apertures:?}");
    }
}
