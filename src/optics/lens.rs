//! The thin lens of docs/method.md ("The thin lens"): focus distance and aperture radius in
//! scene units (Å), the circle of confusion, and the f-number interface.

use crate::optics::OpticsError;

/// A thin lens. Computations use the aperture radius `a`; f-numbers map onto it through
/// [`Lens::from_f_number`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lens {
    /// View depth of the plane in perfect focus, Å.
    pub focus_distance: f32,
    /// Lens (aperture) radius `a`, Å. Zero is a pinhole: everything sharp.
    pub aperture_radius: f32,
}

/// Sensor height of the 35-mm-equivalent camera the f-number interface assumes, mm.
pub const SENSOR_HEIGHT_MM: f32 = 24.0;

/// The f-number a lens has unless told otherwise (`render`, `record`, `compare`): a blur that
/// shows.
pub const DEFAULT_F_NUMBER: f32 = 2.0;

/// The f-number the viewer opens with: a gentle blur, the molecule's middle sharp and its near
/// and far sides soft (about 25 and 10 px circles of confusion for adk framed at 1280x720).
pub const VIEWER_F_NUMBER: f32 = 4.0;

impl Lens {
    /// The lens of a 35-mm-equivalent camera (sensor height [`SENSOR_HEIGHT_MM`]) with the
    /// given vertical field of view at f-number `n`, photographing the molecule at a scale of
    /// 1 Å to 1 mm: focal length `f = (h / 2) / tan(fov / 2)` mm and aperture radius
    /// `a = f / (2 n)`, read in Å. At 40 degrees, f/1.65 gives a = 10 Å.
    pub fn from_f_number(focus_distance: f32, f_number: f32, fov_y_degrees: f32) -> Self {
        Self { focus_distance, aperture_radius: focal_length_mm(fov_y_degrees) / (2.0 * f_number) }
    }

    /// The f-number of this lens under the mapping of [`Lens::from_f_number`].
    pub fn f_number(&self, fov_y_degrees: f32) -> f32 {
        focal_length_mm(fov_y_degrees) / (2.0 * self.aperture_radius)
    }

    /// Checks that focus distance and aperture are finite, the focus positive and the aperture
    /// not negative.
    pub fn validate(&self) -> Result<(), OpticsError> {
        if !(self.focus_distance.is_finite() && self.focus_distance > 0.0) {
            return Err(OpticsError::FocusDistance(self.focus_distance));
        }
        if !(self.aperture_radius.is_finite() && self.aperture_radius >= 0.0) {
            return Err(OpticsError::ApertureRadius(self.aperture_radius));
        }
        if self.aperture_radius > 1.0e4 {
            return Err(OpticsError::AbsurdAperture(self.aperture_radius));
        }
        Ok(())
    }

    /// Radius of the circle of confusion, in the plane at view depth `depth` (object space):
    /// `c(z) = a |z - z_f| / z_f`.
    pub fn coc_radius(&self, depth: f32) -> f32 {
        self.aperture_radius * (depth - self.focus_distance).abs() / self.focus_distance
    }

    /// The same in pixels: `c_px(z) = c(z) (H / 2) / (z tan(fov / 2))`.
    pub fn coc_radius_pixels(&self, depth: f32, fov_y_degrees: f32, image_height: f32) -> f32 {
        self.coc_pixels(depth, pixels_per_unit(fov_y_degrees, image_height))
    }

    /// The same for a camera that shows `pixels_per_unit` pixels per Å at depth 1 Å:
    /// `c_px(z) = c(z) p / z`.
    pub fn coc_pixels(&self, depth: f32, pixels_per_unit: f32) -> f32 {
        self.coc_radius(depth) * pixels_per_unit / depth
    }

    /// The depth of field: the view depths (near, far) between which the circle of confusion is
    /// at most `max_pixels` in an image `image_height` pixels high ([`Lens::blurred_beyond`]
    /// with `p = H / (2 tan(fov / 2))`).
    pub fn depth_of_field(&self, fov_y_degrees: f32, image_height: f32, max_pixels: f32) -> (f32, f32) {
        self.blurred_beyond(pixels_per_unit(fov_y_degrees, image_height), max_pixels)
    }

    /// The view depths (near, far) outside which every point is blurred by at least
    /// `min_pixels` on the screen, for a camera that shows `pixels_per_unit` pixels per Å at
    /// depth 1 Å (`P[1][1] H / 2`). On each side of the focal plane `c_px` grows with the
    /// distance from it: behind it `c_px(z) = (a p / z_f)(1 - z_f / z)` passes m at
    /// `z_f / (1 - m z_f / (a p))` (never, where `m z_f >= a p`), in front
    /// `c_px = (a p / z_f)(z_f / z - 1)` at `z_f / (1 + m z_f / (a p))`. A pinhole blurs
    /// nothing: (0, infinity).
    pub fn blurred_beyond(&self, pixels_per_unit: f32, min_pixels: f32) -> (f32, f32) {
        let (z_f, a) = (self.focus_distance, self.aperture_radius);
        if !(a > 0.0 && pixels_per_unit > 0.0) {
            return (0.0, f32::INFINITY);
        }
        let k = min_pixels * z_f / (a * pixels_per_unit);
        (z_f / (1.0 + k), if k < 1.0 { z_f / (1.0 - k) } else { f32::INFINITY })
    }
}

/// Pixels per Å at depth 1 Å of a camera of this field of view and image height:
/// `p = H / (2 tan(fov / 2))`.
pub fn pixels_per_unit(fov_y_degrees: f32, image_height: f32) -> f32 {
    0.5 * image_height / (0.5 * fov_y_degrees.to_radians()).tan()
}

fn focal_length_mm(fov_y_degrees: f32) -> f32 {
    0.5 * SENSOR_HEIGHT_MM / (0.5 * fov_y_degrees.to_radians()).tan()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn past_the_blurred_depths_the_circle_of_confusion_passes_its_bound() {
        let lens = Lens { focus_distance: 120.0, aperture_radius: 30.0 };
        let p = pixels_per_unit(40.0, 360.0);
        let (near, far) = lens.blurred_beyond(p, 4.0);
        let pixels = |z: f32| lens.coc_pixels(z, p);
        for z in [near, far] {
            assert!((pixels(z) - 4.0).abs() < 1e-3, "{z}: {} px", pixels(z));
        }
        for z in [near - 0.5, far + 0.5] {
            assert!(pixels(z) > 4.0, "{z}");
        }
        for z in [near + 0.5, 120.0, far - 0.5] {
            assert!(pixels(z) < 4.0, "{z}");
        }
        let pinhole = Lens { aperture_radius: 0.0, ..lens };
        assert_eq!(pinhole.blurred_beyond(p, 4.0), (0.0, f32::INFINITY));
        // A lens that never blurs 4 px behind the focus: nothing there is far enough.
        let weak = Lens { aperture_radius: 0.5, ..lens };
        assert_eq!(weak.blurred_beyond(p, 4.0).1, f32::INFINITY);
    }

    #[test]
    fn circle_of_confusion() {
        let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        assert_eq!(lens.coc_radius(120.0), 0.0);
        assert!((lens.coc_radius(150.0) - 2.5).abs() < 1e-6);
        assert!((lens.coc_radius(90.0) - 2.5).abs() < 1e-6);
        // The standard moderate view: about 16 px at the back, 25 px at the front of adk.
        // (adk_open.pdb spans view depths of about 92-150 Å there.)
        let back = lens.coc_radius_pixels(150.0, 40.0, 720.0);
        let front = lens.coc_radius_pixels(92.0, 40.0, 720.0);
        assert!((15.0..18.0).contains(&back) && (23.0..28.0).contains(&front), "{back} {front}");
    }

    #[test]
    fn the_depth_of_field_ends_where_the_coc_reaches_the_limit() {
        let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        let (near, far) = lens.depth_of_field(40.0, 720.0, 1.0);
        assert!(near < 120.0 && far > 120.0);
        assert!((lens.coc_radius_pixels(near, 40.0, 720.0) - 1.0).abs() < 1e-3);
        assert!((lens.coc_radius_pixels(far, 40.0, 720.0) - 1.0).abs() < 1e-3);
        let pinhole = Lens { aperture_radius: 0.0, ..lens };
        assert_eq!(pinhole.depth_of_field(40.0, 720.0, 1.0), (0.0, f32::INFINITY));
        // A tiny aperture is sharp out to infinity: the CoC tends to a / z_f * H / (2 tan).
        let tiny = Lens { aperture_radius: 0.05, ..lens };
        assert_eq!(tiny.depth_of_field(40.0, 720.0, 1.0).1, f32::INFINITY);
    }

    #[test]
    fn f_numbers_map_onto_the_aperture_and_back() {
        let lens = Lens::from_f_number(120.0, 1.65, 40.0);
        assert!((lens.aperture_radius - 10.0).abs() < 0.01, "{}", lens.aperture_radius);
        assert!((lens.f_number(40.0) - 1.65).abs() < 1e-4);
    }

    #[test]
    fn absurd_lenses_are_rejected() {
        let ok = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        assert!(ok.validate().is_ok());
        assert!(Lens { aperture_radius: 0.0, ..ok }.validate().is_ok());
        for bad in [
            Lens { focus_distance: 0.0, ..ok },
            Lens { focus_distance: f32::NAN, ..ok },
            Lens { focus_distance: -5.0, ..ok },
            Lens { aperture_radius: -1.0, ..ok },
            Lens { aperture_radius: f32::INFINITY, ..ok },
        ] {
            assert!(bad.validate().is_err(), "{bad:?}");
        }
    }
}

/// The camera of one lens sample of the accumulation reference (docs/method.md "The
/// reference"): the eye moved by `sample` (Å, in the camera's right/up plane) and the frustum
/// sheared so that the plane at `focus_distance` maps to the same pixels for every sample.
/// Returns (view_from_world, clip_from_view) for the sample.
pub fn lens_sample_camera(
    view_from_world: glam::Mat4,
    clip_from_view: glam::Mat4,
    sample: glam::Vec2,
    focus_distance: f32,
) -> (glam::Mat4, glam::Mat4) {
    use glam::{Mat4, Vec4};
    let moved = Mat4::from_translation(-sample.extend(0.0)) * view_from_world;
    // x'' = x' - (p.x / z_f) z'  (z' < 0 in front): a point at depth z_f lands where the
    // pinhole camera puts it.
    let shear = Mat4::from_cols(
        Vec4::X,
        Vec4::Y,
        Vec4::new(-sample.x / focus_distance, -sample.y / focus_distance, 1.0, 0.0),
        Vec4::W,
    );
    (moved, clip_from_view * shear)
}

/// Where in its pixel lens sample `k` of the reference looks when it antialiases, in pixels
/// from the centre, in [-0.5, 0.5)²: the Halton (2, 3) sequence, so that any run of samples
/// spreads evenly over the pixel (a one-pixel box filter, as supersampling's) and
/// independently of the lens pattern.
pub fn pixel_jitter(k: u32) -> glam::Vec2 {
    let radical_inverse = |mut i: u32, base: u32| {
        let (mut f, mut r) = (1.0f32, 0.0f32);
        while i > 0 {
            f /= base as f32;
            r += f * (i % base) as f32;
            i /= base;
        }
        r
    };
    glam::Vec2::new(radical_inverse(k + 1, 2), radical_inverse(k + 1, 3)) - 0.5
}

/// `clip_from_view` with its image moved by `offset` pixels (x right, y down) of a viewport
/// of `size` pixels: clip x' = x + o_ndc w, which moves every projected point by o_ndc.
pub fn jitter_projection(clip_from_view: glam::Mat4, offset: glam::Vec2, size: glam::Vec2) -> glam::Mat4 {
    let ndc = glam::Vec2::new(2.0 * offset.x / size.x, -2.0 * offset.y / size.y);
    let shift =
        glam::Mat4::from_cols(glam::Vec4::X, glam::Vec4::Y, glam::Vec4::Z, glam::Vec4::new(ndc.x, ndc.y, 0.0, 1.0));
    shift * clip_from_view
}

#[cfg(test)]
mod jitter_tests {
    use super::*;
    use glam::{Mat4, Vec2, Vec3};

    #[test]
    fn jitter_covers_the_pixel_evenly() {
        let offsets: Vec<Vec2> = (0..64).map(pixel_jitter).collect();
        assert!(offsets.iter().all(|o| o.x >= -0.5 && o.x < 0.5 && o.y >= -0.5 && o.y < 0.5));
        let mean = offsets.iter().sum::<Vec2>() / 64.0;
        assert!(mean.length() < 0.02, "{mean}");
        // Every quarter of the pixel gets a quarter of the samples, to a few.
        let quarter = offsets.iter().filter(|o| o.x < 0.0 && o.y < 0.0).count();
        assert!((14..=18).contains(&quarter), "{quarter}");
    }

    #[test]
    fn a_jittered_projection_moves_every_point_by_the_offset() {
        let clip = Mat4::perspective_infinite_reverse_rh(0.7, 16.0 / 9.0, 0.1);
        let size = Vec2::new(640.0, 360.0);
        let jittered = jitter_projection(clip, Vec2::new(0.25, -0.5), size);
        for p in [Vec3::new(1.0, 2.0, -30.0), Vec3::new(-7.0, 0.5, -300.0)] {
            let pixel = |m: Mat4| {
                let ndc = m.project_point3(p);
                Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y)
            };
            assert!((pixel(jittered) - pixel(clip) - Vec2::new(0.25, -0.5)).length() < 1e-3);
            assert_eq!(jittered.project_point3(p).z, clip.project_point3(p).z, "depth stays");
        }
    }
}

#[cfg(test)]
mod sample_camera_tests {
    use super::*;
    use crate::optics::LookAt;
    use glam::{Vec2, Vec3};

    #[test]
    fn the_focal_plane_stays_put_and_other_depths_trace_their_circle_of_confusion() {
        let look = LookAt { eye: Vec3::new(0.0, 0.0, 120.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
        let (view, clip) = (look.view_from_world(), look.clip_from_view(1.0));
        let lens = Lens { focus_distance: 120.0, aperture_radius: 10.0 };
        let project = |v: glam::Mat4, c: glam::Mat4, p: Vec3| {
            let h = c * v * p.extend(1.0);
            Vec2::new(h.x, h.y) / h.w
        };
        let in_focus = Vec3::new(7.0, -3.0, 0.0);
        let behind = Vec3::new(0.0, 0.0, -30.0);
        let pinhole_behind = project(view, clip, behind);
        for angle in [0.0f32, 1.0, 2.5, 4.0] {
            let sample = Vec2::new(angle.cos(), angle.sin()) * lens.aperture_radius;
            let (v, c) = lens_sample_camera(view, clip, sample, lens.focus_distance);
            assert!((project(v, c, in_focus) - project(view, clip, in_focus)).length() < 1e-5);
            // In pixels of a 720-high image, the displacement is the CoC radius.
            let shift_px = (project(v, c, behind) - pinhole_behind).length() * 360.0;
            let coc_px = lens.coc_radius_pixels(150.0, 40.0, 720.0);
            assert!((shift_px - coc_px).abs() < 1e-2, "{shift_px} vs {coc_px}");
        }
    }
}
