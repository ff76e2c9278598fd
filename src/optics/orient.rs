//! The first view of a structure, as PyMOL's `orient` and Mol*'s reset make it: looking along
//! the points' smallest principal axis with the largest across the screen, close enough that
//! they fill most of the view. Plain Rust.

use super::camera::LookAt;
use glam::{DMat3, DVec3, Vec3};

/// Margin around the points in the oriented view: they fill about nine tenths of the field of
/// view in its tighter direction.
const FILL_MARGIN: f32 = 1.1;

/// Room left around atom centres for what is drawn about them (a van der Waals radius, a
/// cartoon's width), Å.
const DRAWN_RADIUS: f32 = 2.0;

/// The eigenvalues (descending) and unit eigenvectors of a symmetric 3x3 matrix, by cyclic
/// Jacobi rotations (Golub & Van Loan, Algorithm 8.4.3): each rotation zeroes one
/// off-diagonal pair; a few sweeps converge to machine precision.
fn symmetric_eigen(mut a: DMat3) -> ([f64; 3], [DVec3; 3]) {
    let mut v = DMat3::IDENTITY;
    for _ in 0..16 {
        let off = a.x_axis.y.powi(2) + a.x_axis.z.powi(2) + a.y_axis.z.powi(2);
        if off < 1e-30 * (a.x_axis.x.powi(2) + a.y_axis.y.powi(2) + a.z_axis.z.powi(2)).max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            let apq = a.col(q)[p];
            if apq.abs() < 1e-300 {
                continue;
            }
            let theta = (a.col(q)[q] - a.col(p)[p]) / (2.0 * apq);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            let mut j = DMat3::IDENTITY;
            *j.col_mut(p) = DVec3::ZERO;
            *j.col_mut(q) = DVec3::ZERO;
            j.col_mut(p)[p] = c;
            j.col_mut(p)[q] = -s;
            j.col_mut(q)[p] = s;
            j.col_mut(q)[q] = c;
            a = j.transpose() * a * j;
            v *= j;
        }
    }
    let mut pairs = [(a.x_axis.x, v.x_axis), (a.y_axis.y, v.y_axis), (a.z_axis.z, v.z_axis)];
    pairs.sort_by(|x, y| y.0.total_cmp(&x.0));
    (pairs.map(|p| p.0), pairs.map(|p| p.1.normalize()))
}

/// The points' principal axes, largest spread first, as a right-handed frame: the third (the
/// smallest) turned towards +z and the first towards +x, so that a view along it is as near
/// the old +z default as the structure allows and the same structure always gets the same view.
pub fn principal_axes(points: &[Vec3]) -> Option<[Vec3; 3]> {
    if points.is_empty() {
        return None;
    }
    let mean = points.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / points.len() as f64;
    let mut covariance = DMat3::ZERO;
    for p in points {
        let d = p.as_dvec3() - mean;
        covariance += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    let (_, [mut first, _, mut third]) = symmetric_eigen(covariance / points.len() as f64);
    if third.z < 0.0 {
        third = -third;
    }
    if first.x < 0.0 {
        first = -first;
    }
    let second = third.cross(first);
    Some([first.as_vec3(), second.as_vec3(), third.as_vec3()])
}

impl LookAt {
    /// A structure's first view (the viewer's, `render`'s, `record`'s) from its atom centres
    /// (those neither water nor ions: `selection::words::solute_atoms`): [`LookAt::orienting`]
    /// with room for what is drawn around them.
    pub fn opening(points: &[Vec3], fov_y_degrees: f32, aspect: f32) -> Option<Self> {
        Self::orienting(points, DRAWN_RADIUS, fov_y_degrees, aspect)
    }

    /// The oriented first view of `points` (each within `radius` of what is drawn around it,
    /// Å): the eye on the smallest principal axis, the largest across the screen, the view
    /// centred across the screen on the points' centroid (where the drawn molecule's weight
    /// is: a lopsided molecule framed by its box looks off centre) and in depth on the middle
    /// of their box, and as close as lets every point, grown by `radius`, into nine tenths of
    /// the field of view (in perspective: a point nearer the eye needs more room).
    pub fn orienting(points: &[Vec3], radius: f32, fov_y_degrees: f32, aspect: f32) -> Option<Self> {
        let axes = principal_axes(points)?;
        let along = |p: Vec3| Vec3::new(p.dot(axes[0]), p.dot(axes[1]), p.dot(axes[2]));
        let (lo, hi) = points.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), &p| {
            let q = along(p);
            (lo.min(q), hi.max(q))
        });
        let mean = points.iter().map(|&p| along(p).as_dvec3()).sum::<glam::DVec3>() / points.len() as f64;
        let middle = Vec3::new(mean.x as f32, mean.y as f32, (lo.z + hi.z) * 0.5);
        let centre = axes[0] * middle.x + axes[1] * middle.y + axes[2] * middle.z;
        let tan_y = (fov_y_degrees.to_radians() * 0.5).tan() / FILL_MARGIN;
        let tan_x = tan_y * aspect;
        // A point at (x, y) across and z towards the eye from the centre shows inside the view
        // when the eye is at least z + |x| / tan_x (and |y| / tan_y) from the centre.
        let distance = points
            .iter()
            .map(|&p| {
                let q = along(p) - middle;
                let (x, y) = (q.x.abs() + radius, q.y.abs() + radius);
                q.z + radius + (x / tan_x).max(y / tan_y)
            })
            .fold(radius.max(1.0) / tan_y, f32::max);
        Some(Self { eye: centre + axes[2] * distance, target: centre, up: axes[1], fov_y_degrees })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A slab 40 x 10 x 2 Å, turned about every axis, on a grid of points.
    fn slab(rotation: glam::Quat) -> Vec<Vec3> {
        let mut points = Vec::new();
        for i in 0..=40 {
            for j in 0..=10 {
                for k in 0..=2 {
                    points.push(rotation * Vec3::new(i as f32 - 20.0, j as f32 - 5.0, k as f32 - 1.0) + Vec3::ONE);
                }
            }
        }
        points
    }

    #[test]
    fn the_eigenvectors_of_a_symmetric_matrix_diagonalise_it() {
        let a = DMat3::from_cols(DVec3::new(4.0, 1.0, -2.0), DVec3::new(1.0, 2.0, 0.5), DVec3::new(-2.0, 0.5, 3.0));
        let (values, vectors) = symmetric_eigen(a);
        assert!(values[0] >= values[1] && values[1] >= values[2]);
        for (value, vector) in values.iter().zip(vectors) {
            assert!((a * vector - vector * *value).length() < 1e-10, "{value} {vector}");
        }
        assert!((values.iter().sum::<f64>() - 9.0).abs() < 1e-10, "the trace");
    }

    #[test]
    fn a_slab_is_seen_face_on_with_its_length_across_the_screen() {
        let rotation = glam::Quat::from_euler(glam::EulerRot::XYZ, 0.7, -0.4, 1.1);
        let points = slab(rotation);
        let [first, second, third] = principal_axes(&points).unwrap();
        assert!(first.dot(rotation * Vec3::X).abs() > 0.9999, "the length");
        assert!(third.dot(rotation * Vec3::Z).abs() > 0.9999, "the thickness");
        assert!((first.cross(second) - third).length() < 1e-5, "right-handed");
        let look = LookAt::orienting(&points, 0.0, 40.0, 16.0 / 9.0).unwrap();
        let size = glam::Vec2::new(1600.0, 900.0);
        let projected: Vec<_> = points.iter().map(|&p| look.project_to_pixel(p, size).unwrap()).collect();
        let (lo, hi) = projected
            .iter()
            .fold((glam::Vec2::INFINITY, glam::Vec2::NEG_INFINITY), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        // Across the screen, most of its width, centred.
        let extent = hi - lo;
        assert!(extent.x > 0.8 * size.x && extent.x < size.x, "{extent}");
        assert!(extent.x > 3.0 * extent.y, "{extent}");
        assert!(((lo + hi) * 0.5 - size * 0.5).length() < 0.03 * size.x, "{lo} {hi}");
        // The same points give the same view, whatever their order.
        let mut reversed = points.clone();
        reversed.reverse();
        let again = LookAt::orienting(&reversed, 0.0, 40.0, 16.0 / 9.0).unwrap();
        assert!((again.eye - look.eye).length() < 1e-3 && (again.up - look.up).length() < 1e-4);
        assert!(LookAt::orienting(&[], 0.0, 40.0, 1.0).is_none());
        assert!(LookAt::orienting(&[Vec3::ONE], 2.0, 40.0, 1.0).unwrap().validate().is_ok());
    }
}
