//! The cartoon: a smooth backbone curve through each polymer chain's trace atoms (CA; P for
//! nucleic acids), drawn as a tube of ray-cast spheres joined by cylinders, so that every
//! depth-of-field pass draws it exactly as it draws atoms and bonds. Helices and strands are
//! thicker than coil, and each strand ends in a tapered arrow head. Plain Rust.
//!
//! Two stages: [`Trace`] (per structure and style: which atoms the curve runs through, in runs
//! without a gap, and each residue's piece of secondary structure), then [`Cartoon::build`]
//! (per frame: the curve through the trace atoms' current positions).

use crate::selection::words::{is_nucleic, is_protein};
use crate::structure::{Element, SecondaryStructure, Structure};
use glam::Vec3;

/// Curve segments a residue: the tube is cut into this many cylinders between two trace atoms.
pub const SEGMENTS_PER_RESIDUE: u32 = 6;
/// Where the radius changes (arrow heads, a helix's ends) the spheres of a tapering tube meet in
/// creases that shading shows; a span there is cut this many times finer, which flattens each
/// crease by as much.
pub const TAPER_REFINEMENT: u32 = 4;
/// Radius of coil, turns and nucleic-acid backbones, Å.
pub const COIL_RADIUS: f32 = 0.25;
/// Radius of helices, Å.
pub const HELIX_RADIUS: f32 = 0.6;
/// Radius of strands, Å.
pub const STRAND_RADIUS: f32 = 0.5;
/// Radius of an arrow head's base (the last residue of a strand), Å: it tapers to coil's
/// radius at the next residue.
pub const ARROW_RADIUS: f32 = 1.0;
/// The longest CA-CA distance that joins two residues, Å (trans 3.8, cis 2.9); longer is a
/// chain break.
const MAX_CA_STEP: f32 = 4.5;
/// The longest P-P distance that joins two nucleotides, Å (about 6-7 in a helix).
const MAX_P_STEP: f32 = 8.0;

/// What part of the secondary structure a residue draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Piece {
    /// H, G, I.
    Helix,
    /// E (an isolated bridge, B, is drawn as coil, as ChimeraX and PyMOL draw it).
    Strand,
    /// Everything else, and nucleic acids.
    Coil,
}

impl Piece {
    fn of(secondary: SecondaryStructure) -> Piece {
        match secondary {
            s if s.is_helix() => Piece::Helix,
            SecondaryStructure::Strand => Piece::Strand,
            _ => Piece::Coil,
        }
    }

    fn radius(self) -> f32 {
        match self {
            Piece::Helix => HELIX_RADIUS,
            Piece::Strand => STRAND_RADIUS,
            Piece::Coil => COIL_RADIUS,
        }
    }
}

/// One stretch of a chain the curve runs through without a break.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TraceRun {
    /// The trace atom of each residue, in chain order (structure indices).
    pub atoms: Vec<u32>,
    /// Each residue's piece.
    pub pieces: Vec<Piece>,
}

/// The curve's control atoms: runs of consecutive residues whose trace atoms are close enough
/// to be joined.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// The runs, chain by chain.
    pub runs: Vec<TraceRun>,
    /// Per nucleotide on the curve, its P and its sugar's C4': where a tether joins bases drawn
    /// beside the tube to it, as ChimeraX tethers them.
    pub tethers: Vec<[u32; 2]>,
}

/// The atom a residue's curve runs through, and the longest step to the next one: CA for a
/// protein residue (or a residue of the file's polymer records that has one, as a CA-only
/// trace does), P for a nucleotide.
fn trace_atom(structure: &Structure, residue: u32) -> Option<(u32, f32)> {
    let r = &structure.residues[residue as usize];
    let named = |name: &str| {
        (r.atoms.start..r.atoms.end).find(|&i| {
            let atom = &structure.atoms[i as usize];
            atom.name.as_str() == name && atom.element != Element::CA
        })
    };
    let hetero = structure.atoms.get(r.atoms.start as usize).is_some_and(|a| a.hetero);
    if (is_protein(structure, r) || !hetero)
        && let Some(ca) = named("CA")
    {
        return Some((ca, MAX_CA_STEP));
    }
    if is_nucleic(structure, r) {
        return named("P").map(|p| (p, MAX_P_STEP));
    }
    None
}

impl Trace {
    /// The trace through the residues whose trace atom `drawn` takes (by structure index),
    /// with their secondary structure (by residue index). A residue without a trace atom, or
    /// too far from the previous one, ends a run.
    pub fn new(structure: &Structure, secondary: &[SecondaryStructure], drawn: impl Fn(u32) -> bool) -> Trace {
        let mut runs = Vec::new();
        let mut tethers = Vec::new();
        for chain in &structure.chains {
            let mut run = TraceRun::default();
            let mut previous: Option<(Vec3, f32)> = None;
            for residue in chain.residues.clone() {
                let here = trace_atom(structure, residue).filter(|&(atom, _)| drawn(atom));
                let Some((atom, step)) = here else {
                    runs.extend((!run.atoms.is_empty()).then(|| std::mem::take(&mut run)));
                    previous = None;
                    continue;
                };
                let position = structure.atoms[atom as usize].position;
                // A protein residue after a nucleotide (or the reverse) changes the step.
                if previous.is_some_and(|(p, s)| s != step || p.distance(position) > step) {
                    runs.push(std::mem::take(&mut run));
                }
                run.atoms.push(atom);
                run.pieces.push(Piece::of(secondary.get(residue as usize).copied().unwrap_or_default()));
                if step == MAX_P_STEP {
                    let r = &structure.residues[residue as usize];
                    let sugar = (r.atoms.start..r.atoms.end)
                        .find(|&i| matches!(structure.atoms[i as usize].name.as_str(), "C4'" | "C4*"));
                    tethers.extend(sugar.map(|sugar| [atom, sugar]));
                }
                previous = Some((position, step));
            }
            runs.extend((!run.atoms.is_empty()).then_some(run));
        }
        Trace { runs, tethers }
    }

    /// Every trace atom.
    pub fn atoms(&self) -> impl Iterator<Item = u32> + '_ {
        self.runs.iter().flat_map(|run| run.atoms.iter().copied())
    }
}

/// A point of the tube's axis: a sphere, coloured as its residue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartoonNode {
    /// On the curve, Å.
    pub position: Vec3,
    /// The tube's radius there, Å.
    pub radius: f32,
    /// The trace atom of its residue, whose colour it takes and whose residue a click on it
    /// picks.
    pub atom: u32,
    /// Whether it only fills the joint between two segments of its own radius (the crease on
    /// the outside of a bend): the segments hold the tube's surface there, and a blur shell
    /// of it would add to theirs (coverage skips them).
    pub joint: bool,
}

/// A cylinder between two consecutive nodes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartoonSegment {
    /// Its nodes, indices into [`Cartoon::nodes`].
    pub nodes: [u32; 2],
    /// Its radius, Å: the thinner node's, so that the spheres cap it.
    pub radius: f32,
}

/// The tube, as spheres and cylinders.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cartoon {
    /// The curve's points.
    pub nodes: Vec<CartoonNode>,
    /// The cylinders between them.
    pub segments: Vec<CartoonSegment>,
    /// Each trace atom and the node at it (the curve passes through it), by trace atom.
    trace_nodes: Vec<[u32; 2]>,
}

/// Centripetal Catmull-Rom (Barry-Goldman's pyramid with knots spaced by the square root of the
/// chord, which neither overshoots nor makes cusps on the uneven CA spacing of cis peptides and
/// breaks): the point at `t` in [0, 1] of the span from p[1] to p[2].
fn catmull_rom(p: [Vec3; 4], t: f32) -> Vec3 {
    let knot = |a: Vec3, b: Vec3| a.distance(b).sqrt().max(1.0e-4);
    let t1 = knot(p[0], p[1]);
    let t2 = t1 + knot(p[1], p[2]);
    let t3 = t2 + knot(p[2], p[3]);
    let u = t1 + (t2 - t1) * t;
    let lerp = |a: Vec3, b: Vec3, t0: f32, t1: f32| a * ((t1 - u) / (t1 - t0)) + b * ((u - t0) / (t1 - t0));
    let a1 = lerp(p[0], p[1], 0.0, t1);
    let a2 = lerp(p[1], p[2], t1, t2);
    let a3 = lerp(p[2], p[3], t2, t3);
    let b1 = lerp(a1, a2, 0.0, t2);
    let b2 = lerp(a2, a3, t1, t3);
    lerp(b1, b2, t1, t2)
}

/// The tube's radius at `t` of the span from residue `a` to residue `b` of a run: a strand's
/// last residue starts an arrow head that tapers to the next residue's radius; other changes
/// blend smoothly (smoothstep) across the span.
fn span_radius(a: Piece, b: Piece, t: f32) -> f32 {
    if a == Piece::Strand && b != Piece::Strand {
        return ARROW_RADIUS + (b.radius() - ARROW_RADIUS) * t;
    }
    let smooth = t * t * (3.0 - 2.0 * t);
    a.radius() + (b.radius() - a.radius()) * smooth
}

impl Cartoon {
    /// The node the curve has at trace atom `atom`, if the atom is on it.
    pub fn node_at(&self, atom: u32) -> Option<u32> {
        // Trace atoms come in structure order, chain by chain.
        let k = self.trace_nodes.binary_search_by_key(&atom, |pair| pair[0]).ok()?;
        Some(self.trace_nodes[k][1])
    }

    /// The tube through the trace atoms at `position(atom)` (their current positions: a
    /// trajectory frame's), into `self` (its vectors reused).
    pub fn build(&mut self, trace: &Trace, position: impl Fn(u32) -> Vec3) {
        self.nodes.clear();
        self.segments.clear();
        self.trace_nodes.clear();
        for run in &trace.runs {
            let points: Vec<Vec3> = run.atoms.iter().map(|&a| position(a)).collect();
            let last = points.len() - 1;
            // Beyond the ends, the curve continues straight: the reflected neighbours.
            let point = |i: isize| match i {
                -1 if last > 0 => 2.0 * points[0] - points[1],
                i if i as usize > last && last > 0 => 2.0 * points[last] - points[last - 1],
                i => points[(i.max(0) as usize).min(last)],
            };
            let first = self.nodes.len() as u32;
            for span in 0..last {
                let i = span as isize;
                let controls = [point(i - 1), point(i), point(i + 1), point(i + 2)];
                let (a, b) = (run.pieces[span], run.pieces[span + 1]);
                // An arrow head is its strand's, whole.
                let arrow = a == Piece::Strand && b != Piece::Strand;
                let n = SEGMENTS_PER_RESIDUE * if a == b { 1 } else { TAPER_REFINEMENT };
                self.trace_nodes.push([run.atoms[span], self.nodes.len() as u32]);
                for k in 0..n {
                    let t = k as f32 / n as f32;
                    let atom = if 2 * k < n || arrow { run.atoms[span] } else { run.atoms[span + 1] };
                    let node = CartoonNode {
                        position: catmull_rom(controls, t),
                        radius: span_radius(a, b, t),
                        atom,
                        joint: false,
                    };
                    self.nodes.push(node);
                }
            }
            let (radius, atom) = (run.pieces[last].radius(), run.atoms[last]);
            self.trace_nodes.push([atom, self.nodes.len() as u32]);
            self.nodes.push(CartoonNode { position: points[last], radius, atom, joint: false });
            let count = self.nodes.len() as u32;
            for k in first..count - 1 {
                let radius = self.nodes[k as usize].radius.min(self.nodes[k as usize + 1].radius);
                self.segments.push(CartoonSegment { nodes: [k, k + 1], radius });
            }
            for k in first as usize + 1..(count as usize).saturating_sub(1) {
                let radius = self.nodes[k].radius;
                self.nodes[k].joint = self.nodes[k - 1].radius == radius && self.nodes[k + 1].radius == radius;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::{ShortName, StructureBuilder};

    /// A chain of `n` residues with backbone atoms on an ideal alpha helix (CA radius 2.3 Å,
    /// 100° and 1.5 Å a residue), then a water.
    fn helix(n: usize) -> Structure {
        let mut b = StructureBuilder::with_capacity(4 * n + 1);
        b.begin_chain_in_segment("A", "");
        for i in 0..n {
            b.begin_residue(ShortName::new("ALA"), i as i32 + 1, None);
            let angle = (i as f32 * 100.0).to_radians();
            let ca = Vec3::new(2.3 * angle.cos(), 2.3 * angle.sin(), 1.5 * i as f32);
            for (name, element, offset) in [
                ("N", Element::N, Vec3::new(-0.5, 0.0, -0.8)),
                ("CA", Element::C, Vec3::ZERO),
                ("C", Element::C, Vec3::new(0.5, 0.0, 0.8)),
                ("O", Element::O, Vec3::new(1.4, 0.0, 1.0)),
            ] {
                b.push_atom(ShortName::new(name), element, ca + offset, 0.0, false);
            }
        }
        b.begin_chain_in_segment("W", "");
        b.begin_residue(ShortName::new("HOH"), 1, None);
        b.push_atom(ShortName::new("O"), Element::O, Vec3::splat(30.0), 0.0, true);
        b.finish(1)
    }

    fn cartoon_of(structure: &Structure, secondary: &[SecondaryStructure]) -> (Trace, Cartoon) {
        let trace = Trace::new(structure, secondary, |_| true);
        let mut cartoon = Cartoon::default();
        cartoon.build(&trace, |a| structure.atoms[a as usize].position);
        (trace, cartoon)
    }

    /// The distance from `p` to the polyline of the nodes.
    fn distance_to_axis(cartoon: &Cartoon, p: Vec3) -> f32 {
        cartoon
            .segments
            .iter()
            .map(|s| {
                let [a, b] = s.nodes.map(|k| cartoon.nodes[k as usize].position);
                let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-12)).clamp(0.0, 1.0);
                p.distance(a + (b - a) * t)
            })
            .fold(f32::INFINITY, f32::min)
    }

    #[test]
    fn the_axis_runs_through_every_ca_in_enough_joined_segments() {
        let structure = helix(12);
        let secondary = vec![SecondaryStructure::AlphaHelix; 13];
        let (trace, cartoon) = cartoon_of(&structure, &secondary);
        assert_eq!(trace.runs.len(), 1, "the water has no trace atom");
        assert_eq!(trace.runs[0].atoms.len(), 12);
        assert!(trace.atoms().all(|a| structure.atoms[a as usize].name.as_str() == "CA"));
        assert_eq!(cartoon.segments.len(), 11 * SEGMENTS_PER_RESIDUE as usize);
        for ca in trace.atoms() {
            let d = distance_to_axis(&cartoon, structure.atoms[ca as usize].position);
            assert!(d < 1.0e-4, "CA {ca} is {d} Å off the axis");
        }
        // Every segment joins the next at a shared node, and the spheres there cap the joint.
        for pair in cartoon.segments.windows(2) {
            assert_eq!(pair[0].nodes[1], pair[1].nodes[0]);
        }
        for s in &cartoon.segments {
            let [a, b] = s.nodes.map(|k| cartoon.nodes[k as usize]);
            assert!(s.radius <= a.radius.min(b.radius) && s.radius > 0.0);
            // The segments are short against the helix radius: a smooth curve.
            assert!(a.position.distance(b.position) < 0.8, "{}", a.position.distance(b.position));
        }
        assert!(cartoon.nodes.iter().all(|n| n.radius == HELIX_RADIUS));
        // The ends are the tube's caps; the rest only fill joints.
        let joints: Vec<bool> = cartoon.nodes.iter().map(|n| n.joint).collect();
        assert!(!joints[0] && !joints[joints.len() - 1] && joints[1..joints.len() - 1].iter().all(|&j| j));
    }

    #[test]
    fn strands_end_in_an_arrow_head_and_pieces_blend() {
        let structure = helix(6);
        use SecondaryStructure::*;
        let secondary = [Coil, Strand, Strand, Strand, Coil, Coil];
        let (_, cartoon) = cartoon_of(&structure, &secondary);
        let (n, fine) = (SEGMENTS_PER_RESIDUE as usize, (SEGMENTS_PER_RESIDUE * TAPER_REFINEMENT) as usize);
        // Spans 0 (coil to strand) and 3 (the arrow) taper, finer; 1 and 2 do not.
        let starts = [0, fine, fine + n, fine + 2 * n, 2 * fine + 2 * n];
        let radius = |span: usize, k: usize| cartoon.nodes[starts[span] + k].radius;
        assert_eq!(cartoon.nodes.len(), 2 * fine + 3 * n + 1);
        assert_eq!(radius(0, 0), COIL_RADIUS);
        assert_eq!(radius(1, 0), STRAND_RADIUS);
        assert!(radius(0, fine / 2) > COIL_RADIUS && radius(0, fine / 2) < STRAND_RADIUS);
        // The arrow's base at the last strand residue, tapering to coil at the next.
        assert_eq!(radius(3, 0), ARROW_RADIUS);
        assert!((1..fine).all(|k| radius(3, k) < radius(3, k - 1)));
        assert_eq!(radius(4, 0), COIL_RADIUS);
        // Colour and picking follow the nearer residue, except on the arrow head.
        assert_eq!(cartoon.nodes[fine / 2 - 1].atom, 1);
        assert_eq!(cartoon.nodes[fine / 2].atom, 5);
        assert!((0..fine).all(|k| cartoon.nodes[starts[3] + k].atom == 13));
        // Tapering spheres are the surface itself, not joints.
        assert!((0..fine).all(|k| !cartoon.nodes[starts[3] + k].joint));
        assert!(cartoon.nodes[starts[1] + 2].joint);
    }

    #[test]
    fn breaks_missing_atoms_single_residues_and_undrawn_residues_split_the_curve() {
        let mut structure = helix(10);
        let secondary = vec![SecondaryStructure::Coil; 11];
        // A chain break: residues 5 on moved 10 Å away.
        for atom in &mut structure.atoms[20..40] {
            atom.position += Vec3::new(10.0, 0.0, 0.0);
        }
        // Residue 2 has lost its CA (renamed); 7 and 9 are not drawn, which leaves 8 alone.
        structure.atoms[9].name = ShortName::new("CX");
        let trace = Trace::new(&structure, &secondary, |atom| atom / 4 != 7 && atom / 4 != 9);
        let lengths: Vec<usize> = trace.runs.iter().map(|r| r.atoms.len()).collect();
        assert_eq!(lengths, [2, 2, 2, 1]);
        let mut cartoon = Cartoon::default();
        cartoon.build(&trace, |a| structure.atoms[a as usize].position);
        // A run of one residue is one sphere, and no segment crosses a break.
        assert_eq!(cartoon.nodes.len(), 3 * (SEGMENTS_PER_RESIDUE as usize + 1) + 1);
        assert_eq!(cartoon.segments.len(), 3 * SEGMENTS_PER_RESIDUE as usize);
        for s in &cartoon.segments {
            let [a, b] = s.nodes.map(|k| cartoon.nodes[k as usize].position);
            assert!(a.distance(b) < 1.0);
        }
    }

    #[test]
    fn a_ca_only_trace_and_nucleic_acids_have_curves_and_calcium_has_none() {
        let mut b = StructureBuilder::with_capacity(8);
        b.begin_chain_in_segment("A", "");
        for i in 0..3 {
            b.begin_residue(ShortName::new("GLY"), i + 1, None);
            b.push_atom(ShortName::new("CA"), Element::C, Vec3::new(3.8 * i as f32, 0.0, 0.0), 0.0, false);
        }
        b.begin_residue(ShortName::new("CA"), 4, None);
        b.push_atom(ShortName::new("CA"), Element::CA, Vec3::new(11.4, 1.0, 0.0), 0.0, true);
        b.begin_chain_in_segment("B", "");
        for i in 0..2 {
            b.begin_residue(ShortName::new("DA"), i + 1, None);
            for name in ["P", "C3'", "C4'", "C5'", "O3'"] {
                let p = Vec3::new(6.5 * i as f32, 20.0, name.len() as f32 * 0.5);
                b.push_atom(ShortName::new(name), Element::C, p, 0.0, false);
            }
        }
        let structure = b.finish(1);
        let trace = Trace::new(&structure, &[], |_| true);
        let lengths: Vec<usize> = trace.runs.iter().map(|r| r.atoms.len()).collect();
        assert_eq!(lengths, [3, 2]);
        assert_eq!(trace.runs[1].atoms, [4, 9]);
        // Each nucleotide's P tethers its sugar's C4'; the curve has a node at every P.
        assert_eq!(trace.tethers, [[4, 6], [9, 11]]);
        let mut cartoon = Cartoon::default();
        cartoon.build(&trace, |a| structure.atoms[a as usize].position);
        for p in [4, 9] {
            let node = cartoon.nodes[cartoon.node_at(p).unwrap() as usize];
            assert_eq!((node.position, node.atom), (structure.atoms[p as usize].position, p));
        }
        assert_eq!(cartoon.node_at(5), None);
        assert!(trace.runs.iter().all(|r| r.pieces.iter().all(|&p| p == Piece::Coil)));
    }
}
