//! The standard look-at perspective camera (right-handed, vertical field of view), as
//! molfocus and other renderers define it, so that renders are reproducible and comparable.

use crate::optics::OpticsError;
use glam::{Mat4, Vec2, Vec3};

/// Near plane of every molfocus camera, in Å. Depth is reverse-Z with an infinite far plane,
/// so a pixel's depth value is `NEAR_PLANE_ANGSTROM / view depth`.
pub const NEAR_PLANE_ANGSTROM: f32 = 0.1;

/// The vertical field of view a camera has unless told otherwise, degrees.
pub const DEFAULT_FOV_Y_DEGREES: f32 = 40.0;

/// A camera at `eye` looking at `target`, with `up` roughly upwards on screen; Å.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LookAt {
    /// Camera position, Å.
    pub eye: Vec3,
    /// The point looked at, Å.
    pub target: Vec3,
    /// Up vector (need not be orthogonal to the view direction).
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub fov_y_degrees: f32,
}

impl LookAt {
    /// Frames a sphere (centre, radius in Å) from +z, looking down -z with +y up, close
    /// enough that the sphere fills the narrower of the two fields of view.
    pub fn framing(centre: Vec3, radius: f32, fov_y_degrees: f32, aspect: f32) -> Self {
        let fov_y = fov_y_degrees.to_radians();
        let fov_x = 2.0 * ((fov_y * 0.5).tan() * aspect).atan();
        let half_fov = 0.5 * fov_y.min(fov_x);
        let distance = radius.max(1.0) / half_fov.sin() * 1.02;
        Self { eye: centre + Vec3::Z * distance, target: centre, up: Vec3::Y, fov_y_degrees }
    }

    /// Checks what a user could get wrong on the command line.
    pub fn validate(&self) -> Result<(), OpticsError> {
        let finite = [self.eye, self.target, self.up].iter().all(|v| v.is_finite());
        if !finite || !self.fov_y_degrees.is_finite() {
            return Err(OpticsError::NotFinite);
        }
        let forward = self.target - self.eye;
        if forward.length() < 1e-4 {
            return Err(OpticsError::EyeIsTarget(self.eye));
        }
        if self.up.length() < 1e-6 || forward.normalize().cross(self.up.normalize()).length() < 1e-4 {
            return Err(OpticsError::Up(self.up));
        }
        if !(self.fov_y_degrees > 0.5 && self.fov_y_degrees < 179.0) {
            return Err(OpticsError::FieldOfView(self.fov_y_degrees));
        }
        Ok(())
    }

    /// The view matrix (right-handed, looking down -Z).
    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.target, self.up)
    }

    /// Bevy's infinite reverse-Z perspective for an image of the given aspect (width/height).
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_infinite_reverse_rh(self.fov_y_degrees.to_radians(), aspect, NEAR_PLANE_ANGSTROM)
    }

    /// Distance of a point in front of the camera along the viewing direction, in Å.
    pub fn view_depth(&self, point: Vec3) -> f32 {
        -self.view_from_world().transform_point3(point).z
    }

    /// Where a point lands in an image of `size` pixels (x right, y down, pixel centres at
    /// half-integers); `None` behind the camera.
    pub fn project_to_pixel(&self, point: Vec3, size: Vec2) -> Option<Vec2> {
        let clip = self.clip_from_view(size.x / size.y) * self.view_from_world() * point.extend(1.0);
        (clip.w > 0.0).then(|| {
            let ndc = clip.truncate().truncate() / clip.w;
            Vec2::new((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y)
        })
    }

    /// Size of one pixel, in Å, in the plane at view depth `depth`.
    pub fn pixel_size_at(&self, depth: f32, image_height: f32) -> f32 {
        2.0 * depth * (self.fov_y_degrees.to_radians() * 0.5).tan() / image_height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn framing_fits_the_sphere() {
        let look = LookAt::framing(Vec3::new(1.0, 2.0, 3.0), 10.0, 40.0, 16.0 / 9.0);
        assert!(look.validate().is_ok());
        let d = look.view_depth(look.target);
        assert!((d * (20f32).to_radians().sin() - 10.0 * 1.02).abs() < 1e-3);
        let size = Vec2::new(1600.0, 900.0);
        let top = look.project_to_pixel(look.target + Vec3::Y * 10.0, size).unwrap();
        assert!(top.y > 0.0 && top.y < 450.0);
        assert!((look.project_to_pixel(look.target, size).unwrap() - size * 0.5).length() < 1e-3);
    }

    #[test]
    fn bad_cameras_are_rejected() {
        let good = LookAt { eye: Vec3::Z * 10.0, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
        assert!(good.validate().is_ok());
        assert!(LookAt { target: good.eye, ..good }.validate().is_err());
        assert!(LookAt { up: Vec3::Z, ..good }.validate().is_err());
        assert!(LookAt { fov_y_degrees: 0.0, ..good }.validate().is_err());
        assert!(LookAt { fov_y_degrees: f32::NAN, ..good }.validate().is_err());
    }

    #[test]
    fn pixel_size_matches_projection() {
        let look = LookAt { eye: Vec3::Z * 100.0, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
        let size = Vec2::new(640.0, 480.0);
        let a = look.project_to_pixel(Vec3::ZERO, size).unwrap();
        let b = look.project_to_pixel(Vec3::X, size).unwrap();
        assert!(((b.x - a.x) * look.pixel_size_at(100.0, 480.0) - 1.0).abs() < 1e-4);
    }
}
