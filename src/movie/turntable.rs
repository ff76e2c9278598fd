//! `molfocus record --turntable DEGREES --seconds S FILE`: the camera circles the molecule's
//! vertical axis at constant angular speed, focused on its centre or on a selection.

use super::Shot;
use crate::optics::{DofMode, Lens, LookAt};
use glam::{Quat, Vec3};

/// A turntable movie.
#[derive(Clone, Debug, PartialEq)]
pub struct Turntable {
    /// The camera at the start of the turn.
    pub start: LookAt,
    /// How far the camera turns, degrees.
    pub degrees: f32,
    /// How long the turn takes, s.
    pub seconds: f32,
    /// Lens aperture radius, Å.
    pub aperture_radius: f32,
    /// The depth-of-field mode.
    pub mode: DofMode,
}

impl Turntable {
    /// The shot at `t`; `focus_point` is where the focus selection's centroid is now (None:
    /// the centre of the turn).
    pub fn shot(&self, t: f32, focus_point: Option<Vec3>) -> Shot {
        let angle = (self.degrees * (t / self.seconds).clamp(0.0, 1.0)).to_radians();
        let offset = Quat::from_axis_angle(self.start.up.normalize(), angle) * (self.start.eye - self.start.target);
        let look = LookAt { eye: self.start.target + offset, ..self.start };
        let focus_distance = focus_point.map_or(offset.length(), |p| look.view_depth(p)).max(0.01);
        Shot {
            look,
            lens: Lens { focus_distance, aperture_radius: self.aperture_radius },
            mode: self.mode,
            frame: None,
            style: None,
            label: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_at_constant_speed_on_a_circle() {
        let start = LookAt {
            eye: Vec3::new(1.0, 2.0, 103.0),
            target: Vec3::new(1.0, 2.0, 3.0),
            up: Vec3::Y,
            fov_y_degrees: 40.0,
        };
        let turn = Turntable { start, degrees: 360.0, seconds: 8.0, aperture_radius: 5.0, mode: DofMode::Coverage };
        let angles: Vec<f32> = (0..=8)
            .map(|i| {
                let shot = turn.shot(i as f32, None);
                assert!((shot.look.eye.distance(start.target) - 100.0).abs() < 1e-3);
                assert!((shot.lens.focus_distance - 100.0).abs() < 1e-3);
                let d = shot.look.eye - start.target;
                d.x.atan2(d.z).to_degrees().rem_euclid(360.0)
            })
            .collect();
        for (i, a) in angles.iter().enumerate().take(8) {
            assert!((a - 45.0 * i as f32).abs() < 1e-2, "{angles:?}");
        }
        assert!(turn.shot(8.0, None).look.eye.distance(start.eye) < 1e-3, "a full turn comes back");
    }
}
