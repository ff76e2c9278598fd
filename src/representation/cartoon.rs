//! The cartoon: a smooth backbone curve through each polymer chain's trace atoms (CA; P for
//! nucleic acids). Coil, turns and nucleic acids are a round tube of ray-cast spheres joined by
//! cylinders; helices and strands are flat ribbons of ray-cast elliptic capsules
//! ([`RibbonSection`], shaders/ribbon.wgsl), each strand ending in an arrow head. Every
//! depth-of-field pass draws both exactly as it draws atoms and bonds. Plain Rust.
//!
//! Two stages: [`Trace`] (per structure and style: which atoms the curve runs through, in runs
//! without a gap, each residue's piece of secondary structure and the atoms that orient its
//! ribbon), then [`Cartoon::build`] (per frame: the curve through the trace atoms' current
//! positions).

use crate::selection::words::{is_nucleic, is_protein};
use crate::structure::{Element, SecondaryStructure, Structure};
use glam::Vec3;

/// Curve segments a residue of tube: the curve is cut into this many segments between two
/// trace atoms.
pub const SEGMENTS_PER_RESIDUE: u32 = 6;
/// A ribbon twists (a helix's faces the helix's outside, a strand's turns with its sheet), and
/// each of its straight segments keeps one orientation, so that its edge steps by its
/// half-width times the twist at every joint; a span with a ribbon is cut this many times finer,
/// which makes each step as much smaller.
pub const RIBBON_REFINEMENT: u32 = 2;
/// Radius of coil, turns and nucleic-acid backbones, Å.
pub const COIL_RADIUS: f32 = 0.25;
/// Half the width of helices' and strands' ribbons, Å (ChimeraX's are 2 Å wide).
pub const RIBBON_HALF_WIDTH: f32 = 1.0;
/// Half the thickness of the ribbons, Å (ChimeraX's are 0.4 Å thick).
pub const RIBBON_HALF_THICKNESS: f32 = 0.2;
/// Half the width of an arrow head's base (the last residue of a strand), Å: it tapers to the
/// next residue's section.
pub const ARROW_HALF_WIDTH: f32 = 1.8;
/// The longest CA-CA distance that joins two residues, Å (trans 3.8, cis 2.9); longer is a
/// chain break.
const MAX_CA_STEP: f32 = 4.5;
/// The longest P-P distance that joins two nucleotides, Å (about 6-7 in a helix).
const MAX_P_STEP: f32 = 8.0;

/// A cross-section of the curve: half its width and half its thickness, Å (equal: round).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Half the width, Å.
    pub half_width: f32,
    /// Half the thickness, Å.
    pub half_thickness: f32,
}

impl Section {
    const COIL: Section = Section { half_width: COIL_RADIUS, half_thickness: COIL_RADIUS };
    const RIBBON: Section = Section { half_width: RIBBON_HALF_WIDTH, half_thickness: RIBBON_HALF_THICKNESS };
    const ARROW: Section = Section { half_width: ARROW_HALF_WIDTH, half_thickness: RIBBON_HALF_THICKNESS };

    /// Half-width `half_width`, as thin for its width as `self`.
    fn scaled_to(self, half_width: f32) -> Section {
        Section { half_width, half_thickness: half_width * self.half_thickness / self.half_width }
    }

    fn is_round(self) -> bool {
        self.half_width == self.half_thickness
    }
}

/// A flat ribbon segment as the GPU and picking ray-cast it (shaders/ribbon.wgsl): a rounded
/// cone flattened along its thin axis `normal` to `thinness` (thickness over width) and along
/// its length as much, tapering from one node's half-width to the other's, with half-ellipsoid
/// ends or, at an arrow head's base, a flat first end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RibbonSection {
    /// The thin axis, unit, perpendicular to the segment.
    pub normal: Vec3,
    /// Thickness over width, (0, 1].
    pub thinness: f32,
    /// The first end is a flat face.
    pub flat_start: bool,
    /// Whether the bond before it and the bond after it (in the drawn bonds' order) are the
    /// ribbon segments it joins at its ends, whose shading normals it blends into there.
    pub joins: [bool; 2],
}

impl RibbonSection {
    /// The thinness is packed in this many steps (shaders/ribbon.wgsl `RIBBON_THINNESS_STEPS`),
    /// in the low bits of the packed word's last byte.
    pub const THINNESS_STEPS: u32 = 31;
    /// The top bits of that byte: joins the previous bond (`RIBBON_JOINS_PREVIOUS`), the next
    /// (`RIBBON_JOINS_NEXT`), a flat first end (`RIBBON_FLAT_START`).
    pub const JOINS_PREVIOUS: u32 = 0x20;
    /// See [`Self::JOINS_PREVIOUS`].
    pub const JOINS_NEXT: u32 = 0x40;
    /// See [`Self::JOINS_PREVIOUS`].
    pub const FLAT_START: u32 = 0x80;
    // The steps are their own mask, below the flags.
    const _MASK: () =
        assert!((Self::THINNESS_STEPS + 1).is_power_of_two() && Self::THINNESS_STEPS < Self::JOINS_PREVIOUS);

    /// As the GPU reads it (`GpuBond::ribbon`): the thin axis as three signed bytes (snorm8,
    /// `unpack4x8snorm`), then the thinness in [`Self::THINNESS_STEPS`] (at least one: 0 is a
    /// round bond) with the flags.
    pub fn pack(self) -> u32 {
        let byte = |v: f32| (((v.clamp(-1.0, 1.0) * 127.0).round() as i8) as u8) as u32;
        let steps = Self::THINNESS_STEPS as f32;
        let thinness = ((self.thinness * steps).round() as u32).clamp(1, Self::THINNESS_STEPS);
        let flag = |on: bool, bit: u32| if on { bit } else { 0 };
        let flags = flag(self.flat_start, Self::FLAT_START)
            | flag(self.joins[0], Self::JOINS_PREVIOUS)
            | flag(self.joins[1], Self::JOINS_NEXT);
        byte(self.normal.x) | byte(self.normal.y) << 8 | byte(self.normal.z) << 16 | (thinness | flags) << 24
    }

    /// The section a packed word holds, as the GPU reads it (None: a round bond). The normal
    /// is left as the bytes give it; the shapes make it perpendicular to their axis.
    pub fn unpack(packed: u32) -> Option<RibbonSection> {
        let last = packed >> 24;
        let thinness = last & Self::THINNESS_STEPS;
        let byte = |shift: u32| (((packed >> shift) as u8 as i8) as f32 / 127.0).max(-1.0);
        (thinness != 0).then(|| RibbonSection {
            normal: Vec3::new(byte(0), byte(8), byte(16)),
            thinness: thinness as f32 / Self::THINNESS_STEPS as f32,
            flat_start: last & Self::FLAT_START != 0,
            joins: [last & Self::JOINS_PREVIOUS != 0, last & Self::JOINS_NEXT != 0],
        })
    }
}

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

    fn section(self) -> Section {
        match self {
            Piece::Helix | Piece::Strand => Section::RIBBON,
            Piece::Coil => Section::COIL,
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
    /// Each residue's C and O, whose C=O bond lies across its ribbon (along a helix's axis, in
    /// a sheet's plane), as ChimeraX and Mol* orient ribbons; a run where a residue lacks
    /// them (a CA-only trace, nucleic acids) has none, and its ribbon lies across the curve's
    /// bends instead.
    pub guides: Vec<[u32; 2]>,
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

/// A protein residue's C and O (by structure index).
fn carbonyl(structure: &Structure, residue: u32) -> Option<[u32; 2]> {
    let r = &structure.residues[residue as usize];
    let named = |name: &str| (r.atoms.start..r.atoms.end).find(|&i| structure.atoms[i as usize].name.as_str() == name);
    Some([named("C")?, named("O")?])
}

/// Whether the cartoon's curve runs through residue `residue`: a protein residue, a nucleotide
/// with its P, or a polymer residue of a CA-only trace (or one missing backbone atoms), which
/// VMD's rule alone would call hetero.
pub fn is_traced(structure: &Structure, residue: u32) -> bool {
    trace_atom(structure, residue).is_some()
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
                run.guides.extend(carbonyl(structure, residue));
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
        // A run's guides are all its residues' or none.
        for run in &mut runs {
            if run.guides.len() != run.atoms.len() {
                run.guides.clear();
            }
        }
        Trace { runs, tethers }
    }

    /// Every trace atom.
    pub fn atoms(&self) -> impl Iterator<Item = u32> + '_ {
        self.runs.iter().flat_map(|run| run.atoms.iter().copied())
    }
}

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
    /// 0) and which the ribbon segments it joins taper to (shaders/bonds.wgsl `view_bond`).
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

/// The section at `t` of the span from residue `a` to residue `b` of a run: a strand's last
/// residue starts an arrow head that tapers to the next residue's width; other changes of width
/// blend smoothly (smoothstep) across the span. A ribbon keeps its thickness over width where
/// it narrows into the tube (the tube's end sphere takes it in): a change of that ratio would
/// step the thickness at every joint of the taper, where its segments meet.
fn span_section(a: Piece, b: Piece, t: f32) -> Section {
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
fn width_guides(run: &TraceRun, points: &[Vec3], position: &impl Fn(u32) -> Vec3) -> Vec<Vec3> {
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
    fn join_run(&mut self, first: usize, widths: &[Vec3], arrow_bases: &[usize]) {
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
    fn segment(&self, k: usize, across: Vec3, flat_start: bool) -> CartoonSegment {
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
                // C=O along the helix's axis, as in an alpha helix.
                ("O", Element::O, Vec3::new(0.5, 0.0, 2.0)),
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
        assert_eq!(cartoon.segments.len(), 11 * (SEGMENTS_PER_RESIDUE * RIBBON_REFINEMENT) as usize);
        for ca in trace.atoms() {
            let d = distance_to_axis(&cartoon, structure.atoms[ca as usize].position);
            assert!(d < 1.0e-4, "CA {ca} is {d} Å off the axis");
        }
        // Every segment joins the next at a shared node; a helix is all ribbon, whose ends join
        // its segments (no spheres).
        for pair in cartoon.segments.windows(2) {
            assert_eq!(pair[0].nodes[1], pair[1].nodes[0]);
        }
        assert!(cartoon.nodes.iter().all(|n| n.radius == 0.0 && n.section == Section::RIBBON));
        for s in &cartoon.segments {
            let [a, b] = s.nodes.map(|k| cartoon.nodes[k as usize].position);
            // The segments are short against the helix radius: a smooth curve.
            assert!(a.distance(b) < 0.8, "{}", a.distance(b));
            let ribbon = s.ribbon.expect("a helix's segments are ribbons");
            assert_eq!((s.radius, ribbon.thinness), (RIBBON_HALF_WIDTH, 0.2));
            assert!(!ribbon.flat_start && ribbon.normal.dot(b - a).abs() < 1e-4);
        }
    }

    /// The ribbon faces away from a helix's axis (its width along the axis), oriented by the
    /// C=O bonds or, in a CA-only trace, by the curve's bends.
    #[test]
    fn helix_ribbons_face_away_from_the_axis_with_or_without_carbonyls() {
        let structure = helix(12);
        let secondary = vec![SecondaryStructure::AlphaHelix; 13];
        let (mut trace, mut cartoon) = cartoon_of(&structure, &secondary);
        assert_eq!(trace.runs[0].guides.len(), 12);
        for guided in [true, false] {
            if !guided {
                trace.runs[0].guides.clear();
                cartoon.build(&trace, |a| structure.atoms[a as usize].position);
            }
            // The curve runs straight past the ends: the first and last residue's segments bend
            // less than the helix.
            let per_residue = (SEGMENTS_PER_RESIDUE * RIBBON_REFINEMENT) as usize;
            let inner = per_residue..cartoon.segments.len() - per_residue;
            for s in &cartoon.segments[inner] {
                let [a, b] = s.nodes.map(|k| cartoon.nodes[k as usize].position);
                let radial = ((a + b) * 0.5 * Vec3::new(1.0, 1.0, 0.0)).normalize();
                let normal = s.ribbon.unwrap().normal;
                assert!(normal.dot(radial).abs() > 0.9, "guided {guided}: normal {normal} against {radial}");
            }
        }
        // Packed as the GPU reads it, the section comes back to a byte's rounding.
        let section = cartoon.segments[7].ribbon.unwrap();
        let unpacked = RibbonSection::unpack(section.pack()).unwrap();
        assert!(unpacked.normal.distance(section.normal) < 0.01 && (unpacked.thinness - 0.2).abs() < 0.01);
        assert!(unpacked.joins == [true, true] && !unpacked.flat_start);
        let arrow = RibbonSection { flat_start: true, thinness: 1.0e-6, joins: [false, true], ..section };
        let back = RibbonSection::unpack(arrow.pack()).unwrap();
        assert_eq!((back.flat_start, back.joins, back.thinness), (true, [false, true], 1.0 / 31.0));
        assert_eq!(RibbonSection::unpack(0), None);
    }

    #[test]
    fn strands_end_in_an_arrow_head_and_pieces_blend() {
        let structure = helix(6);
        use SecondaryStructure::*;
        let secondary = [Coil, Strand, Strand, Strand, Coil, Coil];
        let (_, cartoon) = cartoon_of(&structure, &secondary);
        let (n, fine) = (SEGMENTS_PER_RESIDUE as usize, (SEGMENTS_PER_RESIDUE * RIBBON_REFINEMENT) as usize);
        // Spans with a ribbon are cut finer than the tube's. The arrow starts with two nodes at
        // its base: the strand's end and the arrow head's base.
        let starts = [0, fine, 2 * fine, 3 * fine + 1, 4 * fine + 1];
        let width = |span: usize, k: usize| cartoon.nodes[starts[span] + k].section.half_width;
        assert_eq!(cartoon.nodes.len(), 4 * fine + n + 2);
        assert_eq!(width(0, 0), COIL_RADIUS);
        assert_eq!(width(1, 0), RIBBON_HALF_WIDTH);
        assert!(width(0, fine / 2) > COIL_RADIUS && width(0, fine / 2) < RIBBON_HALF_WIDTH);
        // The strand's end, then the arrow's base at the last strand residue, tapering to coil
        // at the next.
        assert_eq!(cartoon.nodes[starts[3] - 1].position, cartoon.nodes[starts[3]].position);
        assert_eq!(cartoon.nodes[starts[3] - 1].section, Section::RIBBON);
        assert_eq!(width(3, 0), ARROW_HALF_WIDTH);
        assert!((1..fine).all(|k| width(3, k) < width(3, k - 1)));
        assert_eq!(width(4, 0), COIL_RADIUS);
        // Colour and picking follow the nearer residue, except on the arrow head.
        assert_eq!(cartoon.nodes[fine / 2 - 1].atom, 1);
        assert_eq!(cartoon.nodes[fine / 2].atom, 5);
        assert!((0..fine).all(|k| cartoon.nodes[starts[3] + k].atom == 13));
        // The segment from node `k`; none joins the strand's end to the arrow's base.
        let from = |node: usize| cartoon.segments.iter().find(|s| s.nodes[0] as usize == node).copied();
        let segment = |span: usize, k: usize| from(starts[span] + k).unwrap();
        assert_eq!(cartoon.segments.len(), cartoon.nodes.len() - 2);
        assert!(from(starts[3] - 1).is_none());
        // The arrow head's base is a flat face, and its ribbon narrows, segment by segment.
        let base = segment(3, 0).ribbon.unwrap();
        assert!(base.flat_start && segment(3, 0).radius == ARROW_HALF_WIDTH);
        assert!((1..fine).all(|k| !segment(3, k).ribbon.unwrap().flat_start));
        assert!((1..fine).all(|k| segment(3, k).radius < segment(3, k - 1).radius));
        // Ribbon segments blend their shading into each other, not into the flat base or a tube.
        assert_eq!(base.joins, [false, true]);
        assert_eq!(segment(2, fine - 1).ribbon.unwrap().joins, [true, false]);
        assert_eq!(segment(0, 0).ribbon.unwrap().joins, [false, true]);
        assert_eq!(segment(3, fine - 1).ribbon.unwrap().joins, [true, false]);
        // Coil is a tube: spheres capping cylinders, and the joints between them only fill
        // creases; where the tube meets a ribbon the sphere is the tube's end. The nodes within
        // ribbons have none: on the GPU they hold their half-width, negative.
        assert!(segment(4, 1).ribbon.is_none() && cartoon.nodes[starts[4] + 1].radius == COIL_RADIUS);
        assert!(cartoon.nodes[starts[4] + 1].joint);
        assert!(cartoon.nodes[starts[4]].radius == COIL_RADIUS && cartoon.nodes[starts[4]].joint);
        assert!(segment(0, 0).ribbon.is_some() && cartoon.nodes[0].radius == 0.0);
        let inner = cartoon.nodes[starts[1] + 2];
        assert!(inner.radius == 0.0 && inner.gpu_sphere().w == -RIBBON_HALF_WIDTH);
    }

    /// Too short a helix to bend, a CA-only one, or one whose atoms sit at one place: a ribbon
    /// with a finite orientation, never NaN.
    #[test]
    fn ribbons_without_bends_or_guides_or_length_stay_finite() {
        let secondary = vec![SecondaryStructure::AlphaHelix; 3];
        let mut structure = helix(2);
        for guided in [true, false] {
            let (mut trace, _) = cartoon_of(&structure, &secondary);
            if !guided {
                trace.runs[0].guides.clear();
            }
            let mut cartoon = Cartoon::default();
            cartoon.build(&trace, |a| structure.atoms[a as usize].position);
            assert_eq!(cartoon.segments.len(), (SEGMENTS_PER_RESIDUE * RIBBON_REFINEMENT) as usize);
            for s in &cartoon.segments {
                let ribbon = s.ribbon.unwrap();
                assert!(ribbon.normal.is_finite() && (ribbon.normal.length() - 1.0).abs() < 1e-4, "{ribbon:?}");
            }
        }
        for atom in &mut structure.atoms {
            atom.position = Vec3::ONE;
        }
        let (_, cartoon) = cartoon_of(&structure, &secondary);
        assert!(cartoon.segments.iter().all(|s| s.ribbon.unwrap().normal.is_finite()));
        assert!(cartoon.nodes.iter().all(|n| n.position.is_finite()));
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
