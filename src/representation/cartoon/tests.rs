use super::*;
use crate::primitive::ribbon::RibbonSection;
use crate::structure::{Element, SecondaryStructure, ShortName, Structure, StructureBuilder};
use glam::Vec3;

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
