//! Outlines as geometry (docs/method.md "Outlines"): every primitive drawn with an outline has
//! a halo, a copy of it in the outline's colour, unlit, grown about its own centre so that its
//! silhouette reaches the outline's width past the primitive's, and counted a depth bias
//! farther than its surface in every depth test. The halo shows only where what lies behind the
//! primitive is farther than the bias (around the molecule, and where its depth steps), as
//! QuteMol's halos and ChimeraX's silhouettes do. Being geometry at its primitive's depth, it is
//! blurred as its primitive is in every depth-of-field mode, and lens-mask and the reference
//! meet the same halo with every lens ray. The shaders build the halos from their primitives as
//! these functions do (shaders/primitives.wgsl `halo_sphere`, `halo_bias`), so that the draw order
//! sorts them where they are drawn.

use bevy::math::Vec3;

/// How outlines are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outline {
    /// Width past the silhouette, pixels.
    pub width_pixels: f32,
    /// sRGB colour.
    pub color: [u8; 3],
    /// How much farther than a primitive's silhouette the surface behind it must lie to be
    /// outlined, Å (ChimeraX's depth jump, in Å rather than as a fraction of the scene).
    pub depth_jump: f32,
}

/// An outline setting out of range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum OutlineError {
    /// The width is not in (0, MAX_WIDTH_PIXELS].
    #[error("outline width {0} pixels: must be above 0 and at most {max}", max = Outline::MAX_WIDTH_PIXELS)]
    Width(f32),
    /// The depth jump is not in (0, MAX_DEPTH_JUMP].
    #[error("outline depth jump {0} Å: must be above 0 and at most {max}", max = Outline::MAX_DEPTH_JUMP)]
    DepthJump(f32),
}

impl Outline {
    /// One pixel, as ChimeraX and Mol* draw silhouettes.
    pub const DEFAULT_WIDTH_PIXELS: f32 = 1.0;
    /// About ChimeraX's default jump (3 % of the depth) for a protein of 50 Å.
    pub const DEFAULT_DEPTH_JUMP: f32 = 1.5;
    /// Widths beyond this are blobs, not outlines.
    pub const MAX_WIDTH_PIXELS: f32 = 32.0;
    /// Jumps beyond this outline only the molecule's rim.
    pub const MAX_DEPTH_JUMP: f32 = 1000.0;

    /// Black, one pixel, the default jump.
    pub const DEFAULT: Outline =
        Outline { width_pixels: Self::DEFAULT_WIDTH_PIXELS, color: [0; 3], depth_jump: Self::DEFAULT_DEPTH_JUMP };

    /// Checks the ranges; the error names the setting.
    pub fn validate(&self) -> Result<(), OutlineError> {
        if !(self.width_pixels > 0.0 && self.width_pixels <= Self::MAX_WIDTH_PIXELS) {
            return Err(OutlineError::Width(self.width_pixels));
        }
        if !(self.depth_jump > 0.0 && self.depth_jump <= Self::MAX_DEPTH_JUMP) {
            return Err(OutlineError::DepthJump(self.depth_jump));
        }
        Ok(())
    }

    /// The outline's width as the angle it spans from the eye, radians, for an image
    /// `height_pixels` high whose projection has the vertical focal length `p11`
    /// (`clip_from_view[1][1]`): a pixel at the centre spans 2 / (p11 H).
    pub fn angle(&self, p11: f32, height_pixels: f32) -> f32 {
        self.width_pixels * 2.0 / (p11 * height_pixels.max(1.0))
    }
}

/// The radius of the halo of a sphere (or of a round section) of `radius` at `distance` from
/// the eye: seen under its angle plus `angle`,
/// d sin(asin(r / d) + θ) = d (r/d cos θ + √(1 − r²/d²) sin θ).
pub fn halo_radius(radius: f32, distance: f32, angle: f32) -> f32 {
    let sine = (radius / distance).min(1.0);
    distance * (sine * angle.cos() + (1.0 - sine * sine).sqrt() * angle.sin())
}

/// How much farther than its surface a halo of radius `r_h` at `distance` counts in every
/// depth test (view depth, Å): the depth jump, or, where more, what keeps the grown halo behind
/// its own primitive. A sphere of radius r seen under α = asin(r / d) and its halo seen under
/// α + θ: along the ray grazing the sphere the halo's entry lies d √(sin²(α + θ) − sin²α)
/// ≈ √(2 r d θ) before the sphere's, so the bias is 1.5 √(2 r_h d θ) at least.
pub fn halo_bias(r_h: f32, distance: f32, angle: f32, depth_jump: f32) -> f32 {
    depth_jump.max(1.5 * (2.0 * r_h * distance * angle).sqrt())
}

/// The halo of the sphere at `centre` of `radius` (negative: a cartoon node that is no sphere
/// of its own, whose size its ribbons read; zero: hidden, as it stays) seen from `eye`: its
/// radius (its centre is the sphere's) and its depth bias.
pub fn halo_sphere(centre: Vec3, radius: f32, eye: Vec3, angle: f32, depth_jump: f32) -> (f32, f32) {
    let r = radius.abs();
    let d = centre.distance(eye);
    let grown = if r == 0.0 || d <= r { radius } else { radius.signum() * halo_radius(r, d, angle) };
    (grown, halo_bias(grown.abs(), d, angle, depth_jump))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The silhouette of a halo, seen from the eye, reaches the outline's angle past the
    /// sphere's, and with its bias the halo lies behind the sphere along every ray that meets
    /// the sphere.
    #[test]
    fn a_halo_is_wider_by_the_angle_and_behind_its_sphere() {
        let eye = Vec3::ZERO;
        for (centre, r, angle) in [
            (Vec3::new(3.0, -2.0, -100.0), 1.7, 1.0e-3),
            (Vec3::new(0.0, 0.0, -20.0), 2.0, 3.0e-3),
            (Vec3::new(50.0, 10.0, -900.0), 0.25, 5.0e-4),
            (Vec3::new(0.0, 4.0, -12.0), 6.0, 2.0e-2),
        ] {
            let (big, bias) = halo_sphere(centre, r, eye, angle, 0.1);
            let d = centre.length() as f64;
            let seen = (r as f64 / d).asin();
            let seen_halo = (big as f64 / d).asin();
            assert!((seen_halo - seen - angle as f64).abs() < 2e-6, "{seen_halo} - {seen} against {angle}");
            // Rays at angles β within the sphere's silhouette: the halo's entry, with its bias,
            // is farther (view depth is the distance along the ray times cos β).
            for k in 0..=100 {
                let beta = seen * k as f64 / 100.0;
                let entry = |radius: f64| d * beta.cos() - (radius * radius - (d * beta.sin()).powi(2)).max(0.0).sqrt();
                let (sphere, halo) = (entry(r as f64) * beta.cos(), entry(big as f64) * beta.cos() + bias as f64);
                assert!(halo > sphere, "β {beta}: the halo is behind its sphere");
            }
        }
        let hidden = Vec3::new(1.0, 2.0, -30.0);
        assert_eq!(halo_sphere(hidden, 0.0, eye, 1e-3, 1.5), (0.0, 1.5));
        let (negative, _) = halo_sphere(hidden, -1.0, eye, 1e-3, 1.5);
        assert!(negative < -1.0, "a node's size grows and keeps its sign");
    }

    #[test]
    fn ranges_are_checked() {
        assert!(Outline::DEFAULT.validate().is_ok());
        assert_eq!(Outline { width_pixels: 0.0, ..Outline::DEFAULT }.validate(), Err(OutlineError::Width(0.0)));
        let jump = Outline { depth_jump: f32::NAN, ..Outline::DEFAULT }.validate().unwrap_err();
        assert!(matches!(jump, OutlineError::DepthJump(_)) && jump.to_string().contains("jump"));
        // A pixel of a 720-line image with a 40° field of view.
        let p11 = 1.0 / 20f32.to_radians().tan();
        assert!((Outline::DEFAULT.angle(p11, 720.0) - 2.0 * 20f32.to_radians().tan() / 720.0).abs() < 1e-9);
    }
}
