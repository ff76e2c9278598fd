//! The curve through a trace's atoms at their current positions (per frame): a Catmull-Rom
//! spline cut into nodes and segments, each with its cross-section.

use super::*;
use crate::primitive::ribbon::RibbonSection;
use glam::Vec3;

/// A point of the curve, coloured as its residue: on the tube a sphere that caps its segments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartoonNode {
    /// On the curve, Å.
    pub position: Vec3,
    /// The sphere drawn there, Å: the tube's radius; 0 between ribbon segments, whose own ends
    /// join them.
    pub radius: f32,
    /// The curve's section there.
    pub section: Section,
    /// The trace atom of its residue, whose colour it takes and whose residue a click on it
    /// picks.
    pub atom: u32,
    /// Whether its sphere only fills the joint between two segments that hold the surface
    /// there (the crease on the outside of a bend): a blur shell of it would add to theirs
    /// (coverage skips them).
    pub joint: bool,
}

impl CartoonNode {
    /// The sphere that stands for it in ambient occlusion: its own, or between ribbon segments
    /// the ribbon's bulk (the geometric mean of its half-axes).
    pub fn occluding_sphere(&self) -> glam::Vec4 {
        let bulk = (self.section.half_width * self.section.half_thickness).sqrt();
        self.position.extend(if self.radius > 0.0 { self.radius } else { bulk })
    }

    /// Its sphere as the GPU holds it: the radius of its sphere, or where it has none (between
    /// ribbon segments) minus its half-width, which no sphere pass draws (they draw radii above
    /// 0) and which the ribbon segments it joins taper to (src/primitive/segment.wgsl `segment_view`).
    pub fn gpu_sphere(&self) -> glam::Vec4 {
        self.position.extend(if self.radius > 0.0 { self.radius } else { -self.section.half_width })
    }
}

/// A segment between two consecutive nodes: a cylinder capped by their spheres, or a flat
/// ribbon capsule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartoonSegment {
    /// Its nodes, indices into [`Cartoon::nodes`].
    pub nodes: [u32; 2],
    /// Its radius, Å: a cylinder's the thinner node's, so that the spheres cap it; a ribbon's
    /// the larger half-width of its ends (it tapers from one node's half-width to the other's).
    pub radius: f32,
    /// A ribbon's section.
    pub ribbon: Option<RibbonSection>,
}

/// The cartoon, as spheres, cylinders and ribbon capsules.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cartoon {
    /// The curve's points.
    pub nodes: Vec<CartoonNode>,
    /// The segments between them.
    pub segments: Vec<CartoonSegment>,
    /// Each trace atom and the node at it (the curve passes through it), by trace atom.
    trace_nodes: Vec<[u32; 2]>,
}

/// Centripetal Catmull-Rom (Barry-Goldman's pyramid with knots spaced by the square root of the
/// chord, which neither overshoots nor makes cusps on the uneven CA spacing of cis peptides and
/// breaks): the point at `t` in [0, 1] of the span from p[1] to p[2].
pub(super) fn catmull_rom(p: [Vec3; 4], t: f32) -> Vec3 {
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

/// The section at `t` of the span from residue `a` to residue `b` of a run: a strand's last
/// residue starts an arrow head that tapers to the next residue's width; other changes of width
/// blend smoothly (smoothstep) across the span. A ribbon keeps its thickness over width where
/// it narrows into the tube (the tube's end sphere takes it in): a change of that ratio would
/// step the thickness at every joint of the taper, where its segments meet.
pub(super) fn span_section(a: Piece, b: Piece, t: f32) -> Section {
    let width = |p: Piece| p.section().half_width;
    if a == Piece::Strand && b != Piece::Strand {
        return Section::ARROW.scaled_to(ARROW_HALF_WIDTH + (width(b) - ARROW_HALF_WIDTH) * t);
    }
    let blend = width(a) + (width(b) - width(a)) * t * t * (3.0 - 2.0 * t);
    match (a, b) {
        (Piece::Coil, Piece::Coil) => Section::COIL,
        _ => Section::RIBBON.scaled_to(blend),
    }
}

/// Per residue of a run, the direction its ribbon's width takes: its C=O, or without guides the
/// curve's binormal at it (across its bend: along a helix's axis, in a sheet's plane, where the
/// CA zigzag folds across it); each made perpendicular to the curve and turned to agree with
/// the previous one (a strand's C=O alternate).
pub(super) fn width_guides(run: &TraceRun, points: &[Vec3], position: &impl Fn(u32) -> Vec3) -> Vec<Vec3> {
    let last = points.len() - 1;
    let mut guides: Vec<Vec3> = Vec::with_capacity(points.len());
    for i in 0..points.len() {
        let (before, after) = (points[i.saturating_sub(1)], points[(i + 1).min(last)]);
        let tangent = (after - before).normalize_or_zero();
        let guide = match run.guides.get(i) {
            Some(&[c, o]) => position(o) - position(c),
            None if last >= 2 => {
                let m = i.clamp(1, last - 1);
                (points[m] - points[m - 1]).cross(points[m + 1] - points[m])
            }
            None => Vec3::ZERO,
        };
        let across = (guide - tangent * guide.dot(tangent)).normalize_or_zero();
        let previous = guides.last().copied().unwrap_or(Vec3::ZERO);
        let across = if across == Vec3::ZERO { previous } else { across };
        guides.push(if across.dot(previous) < 0.0 { -across } else { across });
    }
    // Each residue's C=O leans its own way off the chain's twist (a strand's alternate about
    // the sheet's plane): their [1 2 1] average twists the ribbon no more than the chain does.
    let raw = guides.clone();
    for (i, guide) in guides.iter_mut().enumerate() {
        let smooth = raw[i.saturating_sub(1)] + 2.0 * raw[i] + raw[(i + 1).min(last)];
        *guide = smooth.try_normalize().unwrap_or(raw[i]);
    }
    guides
}

impl Cartoon {
    /// The node the curve has at trace atom `atom`, if the atom is on it.
    pub fn node_at(&self, atom: u32) -> Option<u32> {
        // Trace atoms come in structure order, chain by chain.
        let k = self.trace_nodes.binary_search_by_key(&atom, |pair| pair[0]).ok()?;
        Some(self.trace_nodes[k][1])
    }

    /// The cartoon through the trace atoms at `position(atom)` (their current positions: a
    /// trajectory frame's), into `self` (its vectors reused).
    pub fn build(&mut self, trace: &Trace, position: impl Fn(u32) -> Vec3) {
        self.nodes.clear();
        self.segments.clear();
        self.trace_nodes.clear();
        let mut widths: Vec<Vec3> = Vec::new();
        for run in &trace.runs {
            let points: Vec<Vec3> = run.atoms.iter().map(|&a| position(a)).collect();
            let guides = width_guides(run, &points, &position);
            let last = points.len() - 1;
            // Beyond the ends, the curve continues straight: the reflected neighbours.
            let point = |i: isize| match i {
                -1 if last > 0 => 2.0 * points[0] - points[1],
                i if i as usize > last && last > 0 => 2.0 * points[last] - points[last - 1],
                i => points[(i.max(0) as usize).min(last)],
            };
            let first = self.nodes.len() as u32;
            widths.clear();
            // The first segment of each arrow head, whose base is a flat face.
            let mut arrow_bases = Vec::new();
            for span in 0..last {
                let i = span as isize;
                let controls = [point(i - 1), point(i), point(i + 1), point(i + 2)];
                let (a, b) = (run.pieces[span], run.pieces[span + 1]);
                // An arrow head is its strand's, whole.
                let arrow = a == Piece::Strand && b != Piece::Strand;
                let n = SEGMENTS_PER_RESIDUE * if (a, b) == (Piece::Coil, Piece::Coil) { 1 } else { RIBBON_REFINEMENT };
                self.trace_nodes.push([run.atoms[span], self.nodes.len() as u32]);
                if arrow {
                    // The strand ends where its arrow head's base starts, wider: two nodes.
                    let (position, section) = (points[span], a.section());
                    self.nodes.push(CartoonNode {
                        position,
                        radius: 0.0,
                        section,
                        atom: run.atoms[span],
                        joint: false,
                    });
                    widths.push(guides[span]);
                    arrow_bases.push(self.nodes.len());
                }
                for k in 0..n {
                    let t = k as f32 / n as f32;
                    let atom = if 2 * k < n || arrow { run.atoms[span] } else { run.atoms[span + 1] };
                    let section = span_section(a, b, t);
                    let position = catmull_rom(controls, t);
                    self.nodes.push(CartoonNode { position, radius: 0.0, section, atom, joint: false });
                    widths.push(guides[span].lerp(guides[span + 1], t));
                }
            }
            let (section, atom) = (run.pieces[last].section(), run.atoms[last]);
            self.trace_nodes.push([atom, self.nodes.len() as u32]);
            self.nodes.push(CartoonNode { position: points[last], radius: 0.0, section, atom, joint: false });
            widths.push(guides[last]);
            self.join_run(first as usize, &widths, &arrow_bases);
        }
    }

    /// The segments between the nodes of the run from `first` (each node's width direction in
    /// `widths`; `arrow_bases` the nodes where an arrow head starts beside its strand's end),
    /// and the spheres that cap the tube's.
    pub(super) fn join_run(&mut self, first: usize, widths: &[Vec3], arrow_bases: &[usize]) {
        let count = self.nodes.len() - first;
        if count == 1 {
            self.nodes[first].radius = COIL_RADIUS;
            return;
        }
        // Per node, the segments on its two sides.
        let mut sides: Vec<[Option<CartoonSegment>; 2]> = vec![[None; 2]; count];
        for k in 0..count - 1 {
            if arrow_bases.contains(&(first + k + 1)) {
                continue;
            }
            let segment = self.segment(first + k, widths[k] + widths[k + 1], arrow_bases.contains(&(first + k)));
            sides[k][1] = Some(segment);
            sides[k + 1][0] = Some(segment);
            self.segments.push(segment);
        }
        // A node touching a cylinder is a sphere of the tube; it only fills a joint where each
        // side's segment holds the surface (a cylinder of its radius, or a ribbon).
        for (node, sides) in self.nodes[first..].iter_mut().zip(&sides) {
            let tube = sides.iter().flatten().any(|s| s.ribbon.is_none());
            node.radius = if tube { node.section.half_width } else { 0.0 };
            node.joint = tube && sides.iter().all(|s| s.is_some_and(|s| s.ribbon.is_some() || s.radius == node.radius));
        }
        // Consecutive ribbon segments blend their shading across the joint, except into an
        // arrow head's flat base.
        let start = self.segments.len() - sides.iter().filter(|s| s[1].is_some()).count();
        for k in start + 1..self.segments.len() {
            let [before, after] = [self.segments[k - 1].ribbon, self.segments[k].ribbon];
            if let (Some(before), Some(after)) = (before, after)
                && !after.flat_start
            {
                self.segments[k - 1].ribbon = Some(RibbonSection { joins: [before.joins[0], true], ..before });
                self.segments[k].ribbon = Some(RibbonSection { joins: [true, after.joins[1]], ..after });
            }
        }
    }

    /// The segment from node `k` to the next, whose ends' width directions sum to `across`: a
    /// cylinder where both ends are round, else a ribbon tapering from one end's half-width to
    /// the other's, as thin for its width as its wider end.
    pub(super) fn segment(&self, k: usize, across: Vec3, flat_start: bool) -> CartoonSegment {
        let (a, b) = (self.nodes[k], self.nodes[k + 1]);
        let nodes = [k as u32, k as u32 + 1];
        if a.section.is_round() && b.section.is_round() {
            let radius = a.section.half_width.min(b.section.half_width);
            return CartoonSegment { nodes, radius, ribbon: None };
        }
        let wider = if b.section.half_width > a.section.half_width { b.section } else { a.section };
        let axis = (b.position - a.position).normalize_or_zero();
        let normal = axis.cross(across).try_normalize().unwrap_or_else(|| axis.any_orthonormal_vector());
        let thinness = wider.half_thickness / wider.half_width;
        let ribbon = RibbonSection { normal, thinness, flat_start, joins: [false; 2] };
        CartoonSegment { nodes, radius: wider.half_width, ribbon: Some(ribbon) }
    }
}
