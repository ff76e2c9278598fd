//! The periodic box a simulation ran in, as its files state it: GRO's box line, PDB's `CRYST1`,
//! the XTC box and the DCD unit cell. Held as three box vectors in the coordinates' own frame
//! (lengths and angles give GROMACS's reduced form, `a` along x and `b` in the xy plane; a
//! CHARMM box matrix keeps its own orientation), with the inverse that gives box coordinates.

use glam::{DVec3, Mat3, Vec3};

/// Below this length (Å) a stated box is a placeholder, not a box: cryo-EM and modelling tools
/// write `CRYST1 1.000 1.000 1.000`, and an engine without a box writes zeros.
const PLACEHOLDER_ANGSTROM: f64 = 2.0;

/// A periodic box: three box vectors, Å.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitCell {
    /// The box vectors `a`, `b` and `c`.
    pub vectors: [Vec3; 3],
    /// The inverse of the matrix whose columns are the box vectors.
    inverse: Mat3,
}

impl UnitCell {
    /// The box of vectors `a`, `b`, `c` (Å); `None` for a placeholder (a vector shorter than
    /// 2 Å) or a box that is flat or left-handed.
    pub fn from_vectors(a: Vec3, b: Vec3, c: Vec3) -> Option<Self> {
        let finite = a.is_finite() && b.is_finite() && c.is_finite();
        let real = [a, b, c].iter().all(|v| f64::from(v.length()) >= PLACEHOLDER_ANGSTROM);
        let volume = a.dot(b.cross(c));
        let solid = volume > 1e-3 * a.length() * b.length() * c.length();
        (finite && real && solid).then(|| Self { vectors: [a, b, c], inverse: Mat3::from_cols(a, b, c).inverse() })
    }

    /// The box of edge lengths `a`, `b`, `c` (Å) and angles `alpha` (between b and c), `beta`
    /// (a, c) and `gamma` (a, b) in degrees, as `CRYST1` and DCD state it: the reduced vectors
    /// a = (a, 0, 0), b = b (cos γ, sin γ, 0), c = c (cos β, (cos α - cos β cos γ) / sin γ, z).
    pub fn from_lengths_angles(lengths: [f64; 3], angles_degrees: [f64; 3]) -> Option<Self> {
        // cos 90° is exactly 0, not 6e-17: an orthorhombic box stays exactly orthorhombic.
        let cos = |degrees: f64| if degrees == 90.0 { 0.0 } else { degrees.to_radians().cos() };
        let [la, lb, lc] = lengths;
        let [alpha, beta, gamma] = angles_degrees.map(cos);
        let sin_gamma = (1.0 - gamma * gamma).sqrt();
        // A non-finite angle (NaN) is no box either.
        if sin_gamma.is_nan() || sin_gamma <= 1e-6 {
            return None;
        }
        let a = DVec3::new(la, 0.0, 0.0);
        let b = DVec3::new(lb * gamma, lb * sin_gamma, 0.0);
        let (cx, cy) = (lc * beta, lc * (alpha - beta * gamma) / sin_gamma);
        let cz2 = lc * lc - cx * cx - cy * cy;
        if cz2.is_nan() || cz2 <= 0.0 {
            return None;
        }
        Self::from_vectors(a.as_vec3(), b.as_vec3(), DVec3::new(cx, cy, cz2.sqrt()).as_vec3())
    }

    /// The edge lengths a, b, c (Å) and the angles alpha (between b and c), beta (a, c) and
    /// gamma (a, b) in degrees, as `CRYST1` and MDAnalysis's `dimensions` state a box.
    pub fn lengths_angles(&self) -> [f32; 6] {
        let [a, b, c] = self.vectors;
        let angle = |u: Vec3, v: Vec3| u.angle_between(v).to_degrees();
        [a.length(), b.length(), c.length(), angle(b, c), angle(a, c), angle(a, b)]
    }

    /// The box centre: half the sum of the box vectors.
    pub fn centre(&self) -> Vec3 {
        (self.vectors[0] + self.vectors[1] + self.vectors[2]) * 0.5
    }

    /// The box's heights: the distance between each pair of opposite faces (`V / |b × c|` for the
    /// faces `a` crosses, and so on). No vector shorter than half the least height has two
    /// minimum images.
    pub fn heights(&self) -> [f32; 3] {
        let [a, b, c] = self.vectors;
        let volume = a.dot(b.cross(c)).abs();
        [volume / b.cross(c).length(), volume / c.cross(a).length(), volume / a.cross(b).length()]
    }

    /// `p` in box coordinates `f`: `p = f.x a + f.y b + f.z c`.
    pub fn fractional(&self, p: Vec3) -> Vec3 {
        self.inverse * p
    }

    /// The lattice translation `n.x a + n.y b + n.z c`.
    pub fn translation(&self, n: Vec3) -> Vec3 {
        n.x * self.vectors[0] + n.y * self.vectors[1] + n.z * self.vectors[2]
    }

    /// The image of the vector `d` with box coordinates in [-1/2, 1/2]: `d - M round(M⁻¹ d)`.
    /// Any image of a vector shorter than half the least height (a bond, in any box) comes
    /// back to that vector.
    pub fn minimum_image(&self, d: Vec3) -> Vec3 {
        d - self.translation(self.fractional(d).round())
    }

    /// The translation that puts `p` into the box (box coordinates in [0, 1)).
    pub fn into_box(&self, p: Vec3) -> Vec3 {
        -self.translation(self.fractional(p).floor())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_orthorhombic_box_from_lengths_is_exactly_diagonal() {
        let cell = UnitCell::from_lengths_angles([80.0, 70.0, 60.0], [90.0; 3]).unwrap();
        assert_eq!(cell.vectors, [Vec3::new(80.0, 0.0, 0.0), Vec3::new(0.0, 70.0, 0.0), Vec3::new(0.0, 0.0, 60.0)]);
        assert!((cell.fractional(Vec3::new(40.0, -70.0, 90.0)) - Vec3::new(0.5, -1.0, 1.5)).length() < 1e-6);
        assert_eq!(cell.heights(), [80.0, 70.0, 60.0]);
        assert_eq!(cell.centre(), Vec3::new(40.0, 35.0, 30.0));
    }

    #[test]
    fn a_rhombic_dodecahedron_keeps_its_lengths_and_angles() {
        // GROMACS's xy-square rhombic dodecahedron of edge 50 Å: angles 60, 60, 90.
        let cell = UnitCell::from_lengths_angles([50.0; 3], [60.0, 60.0, 90.0]).unwrap();
        let [a, b, c] = cell.vectors;
        for v in [a, b, c] {
            assert!((v.length() - 50.0).abs() < 1e-3, "{v}");
        }
        let [.., alpha, beta, gamma] = cell.lengths_angles();
        assert!((alpha - 60.0).abs() < 1e-3 && (beta - 60.0).abs() < 1e-3 && (gamma - 90.0).abs() < 1e-3);
        // Its volume is that of the cube it replaces times 1/sqrt(2).
        let volume = a.dot(b.cross(c));
        assert!((volume / 125_000.0 - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-4);
    }

    #[test]
    fn minimum_image_and_into_box_in_a_triclinic_box() {
        let cell = UnitCell::from_lengths_angles([50.0; 3], [60.0, 60.0, 90.0]).unwrap();
        let [a, b, c] = cell.vectors;
        let bond = Vec3::new(0.9, -1.1, 0.4);
        for shift in [a, b, c, a - c, b + c - a, -a - b - c] {
            let image = cell.minimum_image(bond + shift);
            assert!((image - bond).length() < 1e-3, "{shift}: {image}");
        }
        for p in [Vec3::new(-3.0, 77.0, 12.0), Vec3::new(140.0, -20.0, -60.0)] {
            let f = cell.fractional(p + cell.into_box(p));
            assert!(f.cmpge(Vec3::splat(-1e-5)).all() && f.cmplt(Vec3::splat(1.0 + 1e-5)).all(), "{p}: {f}");
        }
    }

    #[test]
    fn placeholders_and_impossible_boxes_are_no_box() {
        assert_eq!(UnitCell::from_lengths_angles([1.0; 3], [90.0; 3]), None);
        assert_eq!(UnitCell::from_lengths_angles([0.0; 3], [90.0; 3]), None);
        assert_eq!(UnitCell::from_lengths_angles([50.0; 3], [90.0, 90.0, 0.0]), None);
        assert_eq!(UnitCell::from_lengths_angles([50.0; 3], [170.0, 10.0, 90.0]), None);
        assert_eq!(UnitCell::from_vectors(Vec3::X * 50.0, Vec3::Y * 50.0, Vec3::new(50.0, 50.0, 0.0)), None);
        assert_eq!(UnitCell::from_vectors(Vec3::X * 50.0, Vec3::Z * 50.0, Vec3::Y * 50.0), None, "left-handed");
        assert_eq!(UnitCell::from_vectors(Vec3::X * f32::NAN, Vec3::Y * 50.0, Vec3::Z * 50.0), None);
    }
}
