//! The cartoon on the real renderer: the tube and ribbons the GPU draws against an f64 ray cast
//! of the scene's own spheres, cylinders and ribbon shapes (depth against sticks included), every depth-of-field mode
//! against the reference, ambient occlusion on the tube, trajectory frames, and bad input.

use super::support::{data, lens_mask_against_reference, linear, molfocus, pixel_ray, ray_sphere, standard_view};
use bevy::math::{DVec3, Vec2, Vec3};
use molfocus::headless::HeadlessRenderer;
use molfocus::occlusion::OcclusionSettings;
use molfocus::optics::{Lens, LookAt};
use molfocus::pixels::quality::{psnr, ssim};
use molfocus::primitive::ribbon::RibbonSection;
use molfocus::render::{DofMode, FrameCapture, Shading};
use molfocus::representation::style::Representation;
use molfocus::scene::{AtomColor, AtomIndex, AtomPosition, AtomRadius, CartoonShape, DrawnBonds, Molecule};

fn cartoon(rules: &[&str]) -> Representation {
    let mut representation = Representation::default();
    for text in std::iter::once(&"cartoon").chain(rules) {
        representation.add(text).unwrap();
    }
    representation
}

/// Where the ray enters the cylinder of `radius` around a-b between its ends (the flat ends
/// are not surfaces: spheres cap them), f64: the roots of |w + t u|² = r² for the parts w, u
/// of origin - a and dir perpendicular to the axis.
fn ray_cylinder(origin: DVec3, dir: DVec3, a: DVec3, b: DVec3, radius: f64) -> Option<(f64, f64)> {
    let axis = (b - a).normalize();
    let length = (b - a).length();
    let w = (origin - a) - axis * (origin - a).dot(axis);
    let u = dir - axis * dir.dot(axis);
    let (qa, qb, qc) = (u.dot(u), 2.0 * w.dot(u), w.dot(w) - radius * radius);
    let disc = qb * qb - 4.0 * qa * qc;
    if disc < 0.0 || qa < 1e-18 {
        return None;
    }
    let t = (-qb - disc.sqrt()) / (2.0 * qa);
    let along = (origin + dir * t - a).dot(axis);
    (t > 0.0 && (0.0..=length).contains(&along)).then_some((t, along / length))
}

/// A ribbon segment as its definition has it (src/primitive/ribbon/ribbon.wgsl): the points whose image
/// under stretching by 1/s along the thin axis n and along the axis lies in the convex hull of
/// the spheres of radii `radii` at the stretched segment's ends (cut at a flat start's end).
struct RibbonShape {
    a: DVec3,
    axis: DVec3,
    length: f64,
    radii: [f64; 2],
    normal: DVec3,
    thinness: f64,
    flat_start: bool,
}

impl RibbonShape {
    fn new(a: DVec3, b: DVec3, radii: [f64; 2], section: RibbonSection) -> RibbonShape {
        let axis = (b - a).normalize();
        let n = section.normal.as_dvec3();
        let normal = (n - axis * n.dot(axis)).normalize();
        let (length, thinness, flat_start) = ((b - a).length(), section.thinness as f64, section.flat_start);
        RibbonShape { a, axis, length, radii, normal, thinness, flat_start }
    }

    /// In the hull of two circles (the stretched shape's half-plane through the axis): in either
    /// circle, or in the quadrilateral of their centres and the points where their outer
    /// tangent touches them (its normal leans by sin β = (R_a - R_b) / d).
    fn contains(&self, p: DVec3) -> bool {
        let rel = p - self.a;
        let along = rel.dot(self.axis);
        if self.flat_start && along < 0.0 {
            return false;
        }
        let y = along / self.thinness;
        let thin = rel.dot(self.normal) / self.thinness;
        let x = ((rel - self.axis * along - self.normal * rel.dot(self.normal)).length_squared() + thin * thin).sqrt();
        let d = self.length / self.thinness;
        let [ra, rb] = self.radii;
        let sin = (ra - rb) / d;
        let cos = (1.0 - sin * sin).sqrt();
        let across = -x * sin + y * cos;
        x.hypot(y) <= ra || x.hypot(y - d) <= rb || ((0.0..=d * cos).contains(&across) && x * cos + y * sin <= ra)
    }

    /// Where the ray first enters it, by brute force: steps of 0.005 Å through its bounding
    /// sphere, then bisection. The distance and the axial fraction there.
    fn first_entry(&self, origin: DVec3, dir: DVec3) -> Option<(f64, f64)> {
        let centre = self.a + self.axis * (0.5 * self.length);
        let (bound, _) = ray_sphere(origin, dir, centre, 0.5 * self.length + self.radii[0].max(self.radii[1]));
        let start = bound?;
        let end = start + self.length + 2.0 * self.radii[0].max(self.radii[1]);
        let step = 0.005;
        let mut t = start;
        while t < end {
            if self.contains(origin + dir * (t + step)) {
                let (mut low, mut high) = (t, t + step);
                for _ in 0..40 {
                    let mid = 0.5 * (low + high);
                    if self.contains(origin + dir * mid) { high = mid } else { low = mid }
                }
                return Some((high, (origin + dir * high - self.a).dot(self.axis) / self.length));
            }
            t += step;
        }
        None
    }
}

/// The flat colour of what each pixel's ray meets first among the scene's spheres (atoms and
/// cartoon nodes), cylinders (bonds and the tube's segments) and ribbon segments, each bond's
/// half its end's colour.
fn ray_cast(r: &mut HeadlessRenderer, look: &LookAt, width: u32, height: u32) -> Vec<Option<[u8; 3]>> {
    let world = r.world_mut();
    let mut spheres: Vec<(DVec3, f64, [u8; 3])> = Vec::new();
    let mut query = world.query::<(&AtomIndex, &AtomPosition, &AtomRadius, &AtomColor)>();
    let mut atoms: Vec<_> = query.iter(world).map(|(i, p, r, c)| (i.0, p.0, r.0, c.0)).collect();
    atoms.sort_by_key(|a| a.0);
    spheres.extend(atoms.iter().map(|a| (a.1.as_dvec3(), a.2 as f64, [a.3[0], a.3[1], a.3[2]])));
    let shape = world.resource::<CartoonShape>();
    let mut half_widths = vec![0.0; spheres.len()];
    for (node, color) in shape.cartoon.nodes.iter().zip(&shape.colors) {
        spheres.push((node.position.as_dvec3(), node.radius as f64, [color[0], color[1], color[2]]));
        half_widths.push(node.section.half_width as f64);
    }
    // Each segment's ends and radius, and a ribbon's section as the GPU reads it.
    let cylinders = world.resource::<DrawnBonds>().0.iter().chain(&shape.tube).map(|b| (b.atoms, b.radius, None));
    let ribbons = shape.ribbons.iter().map(|r| (r.nodes, r.radius, RibbonSection::unpack(r.section.pack())));
    let bonds: Vec<_> = cylinders.chain(ribbons).collect();
    assert!(!shape.tube.is_empty() && spheres.len() > atoms.len());
    assert!(!shape.ribbons.is_empty(), "helices and strands are ribbons");
    let size = Vec2::new(width as f32, height as f32);
    let mut out = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let (origin, dir) = pixel_ray(look, size, x, y);
            let mut best: Option<(f64, [u8; 3])> = None;
            let mut keep = |t: f64, color: [u8; 3]| {
                if best.is_none_or(|(b, _)| t < b) {
                    best = Some((t, color));
                }
            };
            for &(centre, radius, color) in spheres.iter().filter(|s| s.1 > 0.0) {
                if let (Some(t), _) = ray_sphere(origin, dir, centre, radius) {
                    keep(t, color);
                }
            }
            for &(ends, radius, section) in &bonds {
                let [a, b] = ends.map(|i| spheres[i as usize]);
                let hit = match section {
                    Some(section) => {
                        let radii = ends.map(|i| half_widths[i as usize]);
                        RibbonShape::new(a.0, b.0, radii, section).first_entry(origin, dir)
                    }
                    None => ray_cylinder(origin, dir, a.0, b.0, radius as f64),
                };
                if let Some((t, along)) = hit {
                    keep(t, if along < 0.5 { a.2 } else { b.2 });
                }
            }
            out.push(best.map(|b| b.1));
        }
    }
    out
}

/// A close-up of adenylate kinase's core: strands with arrow heads, helices, coil.
fn close_up() -> LookAt {
    LookAt { eye: Vec3::new(-3.7, 9.6, 50.0), target: Vec3::new(-3.7, 9.6, 14.3), up: Vec3::Y, fov_y_degrees: 30.0 }
}

/// Every pixel of a sharp, flat close-up shows the colour of what an f64 ray cast of the same
/// spheres and cylinders meets first: no cracks at the joints, tapers or arrow heads, and the
/// sticks of the side chains in front of or behind the tube as their depth says.
#[test]
fn the_drawn_cartoon_is_the_ray_cast_one_with_sticks_in_depth() {
    let (width, height) = (320, 180);
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let mut r = HeadlessRenderer::new(width, height).unwrap();
    r.set_camera(&close_up()).unwrap();
    r.set_shading(Shading::Flat);
    r.set_coloring(molfocus::scene::ColorScheme::SecondaryStructure);
    r.set_style(cartoon(&["licorice:resname ARG LYS and not backbone"]));
    r.set_molecule(Molecule::new("adk", loaded));
    let frame = r.render().unwrap();
    let expected = ray_cast(&mut r, &close_up(), width, height);
    let (mut covered, mut wrong) = (0, 0);
    for (i, want) in expected.iter().enumerate() {
        let got = [frame.rgba[4 * i], frame.rgba[4 * i + 1], frame.rgba[4 * i + 2]];
        let want = want.unwrap_or([0, 0, 0]);
        covered += (want != [0, 0, 0]) as usize;
        wrong += (got.iter().zip(&want).any(|(g, w)| g.abs_diff(*w) > 2)) as usize;
    }
    // Only pixels whose centre grazes a silhouette or a seam between two primitives' colours
    // may go either way.
    assert!(covered > width as usize * height as usize / 3, "{covered} pixels show the cartoon");
    assert!(wrong * 200 < covered, "{wrong} of {covered} pixels differ from the ray cast");
}

/// The cartoon hides its residues' atoms (a spheres render covers far more) and a later style
/// shows some of them beside it.
#[test]
fn the_cartoon_hides_its_atoms_unless_a_later_style_shows_them() {
    let mut r = standard_view(320, 180);
    r.set_shading(Shading::Flat);
    let lit = |frame: &FrameCapture| frame.rgba.chunks(4).filter(|p| p[..3].iter().any(|&c| c > 0)).count();
    r.set_style(Representation::default());
    let spheres = lit(&r.render().unwrap());
    r.set_style(cartoon(&[]));
    let tube = lit(&r.render().unwrap());
    r.set_style(cartoon(&["licorice:resid 100 to 160 and not backbone"]));
    let both = lit(&r.render().unwrap());
    assert!(tube * 2 < spheres && tube > 1000, "cartoon {tube} pixels, spheres {spheres}");
    assert!(both > tube + 100, "side chains add pixels: {both} vs {tube}");
}

/// Depth of field in the strong standard view: coverage close to the 256-sample reference,
/// lens-mask equal to the reference with its samples (lit and occluded too), nothing degraded.
#[test]
fn every_mode_blurs_the_cartoon_as_the_reference_does() {
    let mut r = standard_view(320, 180);
    r.set_style(cartoon(&[]));
    r.set_coloring(molfocus::scene::ColorScheme::SecondaryStructure);
    let lens = Lens { focus_distance: 120.0, aperture_radius: 30.0 };
    let render = |r: &mut HeadlessRenderer, mode, samples| {
        r.set_depth_of_field(Some(molfocus::render::DepthOfFieldSettings::new(mode, lens, samples))).unwrap();
        linear(&r.render().unwrap())
    };
    let reference = render(&mut r, DofMode::Reference, 256);
    let coverage = render(&mut r, DofMode::Coverage, 1);
    let (s, p) = (ssim(&coverage, &reference, None), psnr(&coverage, &reference, None));
    assert!(s > 0.93 && p > 25.0, "coverage SSIM {s}, PSNR {p}");
    r.set_ambient_occlusion(OcclusionSettings { enabled: true, ..Default::default() });
    for shading in [Shading::Flat, Shading::Lit] {
        r.set_shading(shading);
        let (mask, differences, mean) = lens_mask_against_reference(&mut r, lens, 64);
        assert!(mean < 0.25, "{shading:?}: mean absolute difference {mean} of 255");
        let off = differences.chunks(4).filter(|px| px[..3].iter().any(|&d| d > 12.0)).count();
        assert!(off <= 3, "{shading:?}: {off} pixels differ by more than 12 of 255");
        let stats = mask.lens_mask.unwrap();
        assert_eq!((stats.degraded_pixels, stats.lost_fragments), (0, 0), "{stats:?}");
    }
}

/// A tube seen end-on, in focus at its middle and blurred before and behind: its joints' spheres
/// have no shells (their cylinders' bands hold the blur) and no cores once blurred. Its light
/// stays near the reference's: coverage keeps about seven tenths of it here (the bands of a
/// tube seen end-on are short on the screen), where shells at every joint gave four times too
/// much.
#[test]
fn a_blurred_tube_seen_end_on_keeps_its_coverage() {
    let mut b = molfocus::structure::StructureBuilder::with_capacity(12);
    b.begin_chain("A");
    for i in 0..12 {
        b.begin_residue(molfocus::structure::ShortName::new("GLY"), i + 1, None);
        let p = Vec3::new(0.0, 0.0, -3.8 * i as f32);
        b.push_atom(molfocus::structure::ShortName::new("CA"), molfocus::structure::Element::C, p, 0.0, false);
    }
    let loaded = molfocus::structure::Loaded {
        structure: b.finish(1),
        format: molfocus::structure::Format::Pdb,
        warnings: vec![],
    };
    let look = LookAt { eye: Vec3::new(0.0, 0.0, 30.0), target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 20.0 };
    let mut r = HeadlessRenderer::new(160, 160).unwrap();
    r.set_camera(&look).unwrap();
    r.set_shading(Shading::Flat);
    r.set_coloring(molfocus::scene::ColorScheme::Uniform([255; 3]));
    r.set_style(cartoon(&[]));
    r.set_molecule(Molecule::new("rod", loaded));
    let lens = Lens { focus_distance: 60.0, aperture_radius: 2.0 };
    let light = |r: &mut HeadlessRenderer, mode, samples| {
        r.set_depth_of_field(Some(molfocus::render::DepthOfFieldSettings::new(mode, lens, samples))).unwrap();
        linear(&r.render().unwrap()).rgb.iter().map(|p| p[0] as f64).sum::<f64>()
    };
    let reference = light(&mut r, DofMode::Reference, 256);
    let coverage = light(&mut r, DofMode::Coverage, 1);
    assert!(reference > 50.0, "the rod is in the picture: {reference}");
    let ratio = coverage / reference;
    assert!((0.5..1.5).contains(&ratio), "coverage {coverage} against the reference's {reference}");
}

/// Ambient occlusion reaches the tube: it darkens the sharp cartoon where the chain packs and
/// leaves it nearly alone where it does not (a thin tube shadows little: a few percent).
#[test]
fn ambient_occlusion_shades_the_cartoon() {
    let mut r = standard_view(320, 180);
    r.set_shading(Shading::Flat);
    r.set_style(cartoon(&[]));
    let off = r.render().unwrap();
    r.set_ambient_occlusion(OcclusionSettings { enabled: true, ..Default::default() });
    let on = r.render().unwrap();
    let darkening: Vec<u8> = on
        .rgba
        .chunks(4)
        .zip(off.rgba.chunks(4))
        .filter(|(_, b)| b[0] > 0)
        .map(|(a, b)| b[0].saturating_sub(a[0]))
        .collect();
    let count = |f: &dyn Fn(u8) -> bool| darkening.iter().filter(|&&d| f(d)).count();
    let (lit, shaded, open) = (darkening.len(), count(&|d| d > 8), count(&|d| d < 3));
    assert!(shaded * 5 > lit && open * 10 > lit, "of {lit} pixels {shaded} darkened, {open} nearly not");
}

/// adk_open.pdb, and the positions of frame `index` (from 0) of adk_dims.dcd.
fn adk_at_frame(index: usize) -> (Molecule, Vec<Vec3>) {
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let mut frames = molfocus::trajectory::open(&data("adk_dims.dcd"), loaded.structure.atoms.len()).unwrap();
    let mut positions = Vec::new();
    frames.source.read_frame(index, &mut positions).unwrap();
    (Molecule::new("adk", loaded), positions)
}

/// The tube follows the atoms: a frame's positions draw the cartoon a fresh renderer draws of
/// a structure with the atoms there.
#[test]
fn the_cartoon_follows_each_frame() {
    let (molecule, positions) = adk_at_frame(60);
    // The first frame's secondary structure, as playback keeps it (the file has no records).
    let molecule = molecule.with_secondary(molfocus::secondary::SecondarySource::Dssp);
    let mut r = standard_view(240, 135);
    r.set_style(cartoon(&[]));
    let first = r.render().unwrap();
    r.set_atom_positions(&positions).unwrap();
    let moved = r.render().unwrap();
    let mut fresh = standard_view(240, 135);
    fresh.set_style(cartoon(&[]));
    fresh.set_molecule(molecule.with_positions(&positions));
    assert!(moved.rgba != first.rgba, "frame 60 differs from the structure");
    assert!(moved.rgba == fresh.render().unwrap().rgba);
}

/// `--ss-per-frame`: each frame's own DSSP assignment shapes and colours the cartoon (a fresh
/// scene of the atoms there, assigned there, is the same picture), where by default the first
/// frame's holds.
#[test]
fn secondary_structure_per_frame_follows_the_atoms() {
    let (molecule, positions) = adk_at_frame(97);
    let first = molfocus::secondary::dssp::assign(&molecule.structure);
    let moved = molecule.clone().with_positions(&positions);
    let last = molfocus::secondary::dssp::assign(&moved.structure);
    assert!(first != last, "the test needs a frame whose assignment differs");
    let scene = |per_frame: bool| {
        let mut r = standard_view(240, 135);
        r.set_style(cartoon(&[]));
        r.set_coloring(molfocus::scene::ColorScheme::SecondaryStructure);
        r.set_secondary_per_frame(per_frame);
        r.render().unwrap();
        r.set_atom_positions(&positions).unwrap();
        r.render().unwrap()
    };
    // A fresh scene of the atoms where the frame puts them, with the secondary structure
    // assigned there (per frame) or at the structure's positions (the default).
    let fresh = |molecule: Molecule| {
        let mut r = standard_view(240, 135);
        r.set_style(cartoon(&[]));
        r.set_coloring(molfocus::scene::ColorScheme::SecondaryStructure);
        r.set_molecule(molecule);
        r.render().unwrap()
    };
    let dssp = molfocus::secondary::SecondarySource::Dssp;
    let own = fresh(moved.with_secondary(dssp));
    let kept = fresh(molecule.with_secondary(dssp).with_positions(&positions));
    assert!(own.rgba != kept.rgba, "the two assignments draw differently");
    assert!(scene(true).rgba == own.rgba, "per frame: the frame's own assignment");
    assert!(scene(false).rgba == kept.rgba, "by default the first frame's holds");
}

/// A nucleic acid opens as a tube through its P atoms (every P on the curve) with its bases as
/// sticks beside it, each sugar tethered to the tube.
#[test]
fn nucleic_acids_open_as_a_tube_through_their_phosphates_with_their_bases() {
    let loaded = molfocus::structure::load_path(&data("rna_1k5i.pdb")).unwrap();
    let molecule = Molecule::new("rna", loaded);
    let structure = &molecule.structure.clone();
    let opening = Representation::opening(structure, Default::default());
    assert_eq!(opening.base, molfocus::representation::style::Style::Cartoon);
    assert!(opening.texts()[1].starts_with("licorice:nucleic"), "{:?}", opening.texts());
    let trace = molfocus::representation::cartoon::Trace::new(structure, &[], |_| true);
    let phosphates = structure.atoms.iter().filter(|a| a.name.as_str() == "P").count();
    assert_eq!(trace.atoms().count(), phosphates);
    assert!(trace.atoms().all(|a| structure.atoms[a as usize].name.as_str() == "P"));
    let mut r = standard_view(160, 90);
    r.set_camera(&molfocus::cli::args::opening_view(structure, 40.0, 16.0 / 9.0)).unwrap();
    r.set_shading(Shading::Flat);
    let lit = |r: &mut HeadlessRenderer| r.render().unwrap().rgba.chunks(4).filter(|p| p[0] > 0).count();
    r.set_molecule(molecule);
    r.set_style(cartoon(&[]));
    let tube = lit(&mut r);
    r.set_style(opening);
    let with_bases = lit(&mut r);
    assert!(tube > 250 && with_bases > tube + 300, "tube {tube} pixels, with bases {with_bases}");
    // Each drawn sugar is tethered to its P's node on the tube.
    let shape = r.world_mut().resource::<CartoonShape>();
    let tethers = shape.tube.len() + shape.ribbons.len() - shape.cartoon.segments.len();
    assert_eq!(tethers, phosphates);
}

/// A CA-only trace, a chain of one residue, residues without backbone atoms and a HELIX record
/// for residues the file lacks: a cartoon where one can be drawn, a warning naming the record,
/// never a panic.
#[test]
fn awkward_chains_draw_what_can_be_drawn() {
    let path = data("cartoon_awkward.pdb");
    let out = std::env::temp_dir().join("molfocus_cartoon_awkward.png");
    let result = molfocus(&[
        "render",
        path.to_str().unwrap(),
        "--style",
        "cartoon",
        "--width",
        "160",
        "--height",
        "90",
        "-o",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert!(result.status.success(), "{stderr}");
    assert!(stderr.contains("secondary-structure record") && !stderr.contains("panicked"), "{stderr}");
    let image = image::open(&out).unwrap().to_rgba8();
    let lit = image.pixels().filter(|p| p.0[..3].iter().any(|&c| c > 0)).count();
    assert!(lit > 200, "the trace is drawn: {lit} pixels");
    // `info` counts the trace's residues as the chain's, not as hetero groups.
    let info = molfocus(&["info", path.to_str().unwrap(), "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&info.stdout).unwrap();
    assert_eq!(json["hetero"], serde_json::json!({}), "{}", json["hetero"]);
}
