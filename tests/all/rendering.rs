//! Headless renders on the real renderer (lavapipe in CI), checked against analytic geometry.

use super::support::{atoms, data, pixel_ray, pixel_size, ray_sphere};
use bevy::math::{Vec2, Vec3};
use molfocus::headless::HeadlessRenderer;
use molfocus::optics::{LookAt, NEAR_PLANE_ANGSTROM};
use molfocus::render::{FrameCapture, Shading};
use molfocus::representation::style::{Representation, StyleSizes};
use molfocus::scene::{ColorScheme, Molecule};
use molfocus::structure::Element;

const W: u32 = 320;
const H: u32 = 240;

fn size() -> Vec2 {
    Vec2::new(W as f32, H as f32)
}

fn look() -> LookAt {
    LookAt { eye: Vec3::new(1.0, 2.0, 40.0), target: Vec3::new(1.0, 2.0, 0.0), up: Vec3::Y, fov_y_degrees: 40.0 }
}

/// Renders spheres of the given elements (radius = vdW * scale), flat white unless coloured.
fn render(list: &[(Element, Vec3)], scale: f32, shading: Shading, coloring: ColorScheme) -> FrameCapture {
    let mut r = HeadlessRenderer::new(W, H).unwrap();
    r.set_camera(&look()).unwrap();
    r.set_shading(shading);
    r.set_coloring(coloring);
    r.set_style(Representation {
        sizes: StyleSizes { radius_scale: scale, ..Default::default() },
        ..Default::default()
    });
    r.set_molecule(Molecule::new("test", atoms(list)));
    r.render().unwrap()
}

fn is_lit(frame: &FrameCapture, x: u32, y: u32) -> bool {
    frame.pixel(x, y)[..3] != [0, 0, 0]
}

#[test]
fn a_sphere_covers_its_predicted_silhouette() {
    // Off-centre, so that the silhouette is a perspective ellipse, not a circle.
    let centre = Vec3::new(7.0, -3.0, -5.0);
    let radius = 4.0;
    let frame = render(&[(Element::C, centre)], radius / 1.7, Shading::Flat, ColorScheme::Uniform([255; 3]));
    let (mut predicted, mut rendered, mut far_misses) = (0, 0, 0);
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&look(), size(), x, y);
            let (hit, margin) = ray_sphere(o, d, centre.as_dvec3(), radius as f64);
            let inside = hit.is_some();
            predicted += inside as u32;
            rendered += is_lit(&frame, x, y) as u32;
            let px = pixel_size(&look(), H, (centre - look().eye).length() as f64);
            if inside != is_lit(&frame, x, y) && margin.abs() > px {
                far_misses += 1;
            }
        }
    }
    assert_eq!(far_misses, 0, "pixels wrong by more than 1 px from the silhouette");
    let area_error = (rendered as f64 - predicted as f64).abs() / predicted as f64;
    assert!(predicted > 2000 && area_error < 0.01, "predicted {predicted}, rendered {rendered}");
    // Flat white is exactly white: no tonemapping, no dithering.
    let p = look().project_to_pixel(centre, size()).unwrap();
    assert_eq!(frame.pixel(p.x as u32, p.y as u32), [255, 255, 255, 255]);
}

#[test]
fn written_depth_is_the_analytic_reverse_z_depth() {
    let centre = Vec3::new(-4.0, 5.0, -10.0);
    let radius = 6.0;
    let frame = render(&[(Element::C, centre)], radius / 1.7, Shading::Flat, ColorScheme::Element);
    let view = look().view_from_world().as_dmat4();
    let (mut checked, mut worst) = (0, 0.0f64);
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&look(), size(), x, y);
            let (hit, margin) = ray_sphere(o, d, centre.as_dvec3(), radius as f64);
            let depth = frame.depth_at(x, y) as f64;
            match hit {
                Some(t) if margin < -0.2 => {
                    let view_z = -view.transform_point3(o + d * t).z;
                    let expected = NEAR_PLANE_ANGSTROM as f64 / view_z;
                    worst = worst.max((depth - expected).abs() / expected);
                    checked += 1;
                }
                None if margin > 0.2 => assert_eq!(depth, 0.0, "background keeps the cleared depth"),
                _ => {}
            }
        }
    }
    assert!(checked > 1000, "{checked}");
    assert!(worst < 1e-4, "worst relative depth error {worst}");
}

#[test]
fn intersecting_spheres_occlude_along_the_true_intersection_curve() {
    let (a, b) = (Vec3::new(-1.5, 2.0, 0.0), Vec3::new(3.5, 2.0, -2.0));
    let radius = 5.0;
    // Two oxygens of the same radius, told apart by chain colour.
    let frame = render(&[(Element::O, a), (Element::O, b)], radius / 1.52, Shading::Flat, ColorScheme::Chain);
    let colour_a = frame.pixel(look().project_to_pixel(a - Vec3::X * 3.0, size()).unwrap().x as u32, H / 2);
    let colour_b = frame.pixel(look().project_to_pixel(b + Vec3::X * 3.0, size()).unwrap().x as u32, H / 2);
    assert_ne!(colour_a, colour_b);
    let mut wrong = 0;
    let mut boundary_pixels = 0;
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&look(), size(), x, y);
            let (ha, ma) = ray_sphere(o, d, a.as_dvec3(), radius as f64);
            let (hb, mb) = ray_sphere(o, d, b.as_dvec3(), radius as f64);
            let px = pixel_size(&look(), H, 40.0);
            if ma.abs() < px || mb.abs() < px {
                continue;
            }
            let expected = match (ha, hb) {
                (Some(ta), Some(tb)) => {
                    if (ta - tb).abs() < 0.05 {
                        boundary_pixels += 1;
                        continue;
                    }
                    Some(if ta < tb { colour_a } else { colour_b })
                }
                (Some(_), None) => Some(colour_a),
                (None, Some(_)) => Some(colour_b),
                (None, None) => None,
            };
            let got = frame.pixel(x, y);
            let ok = match expected {
                Some(c) => got == c,
                None => got[..3] == [0, 0, 0],
            };
            wrong += (!ok) as u32;
        }
    }
    assert!(boundary_pixels > 0, "the view must show the intersection curve");
    assert_eq!(wrong, 0);
}

#[test]
fn lit_differs_from_flat_only_by_shading() {
    let list = [(Element::C, Vec3::new(0.0, 2.0, 0.0)), (Element::O, Vec3::new(4.0, 3.0, -3.0))];
    let flat = render(&list, 2.0, Shading::Flat, ColorScheme::Element);
    let lit = render(&list, 2.0, Shading::Lit, ColorScheme::Element);
    assert_eq!(flat.depth, lit.depth, "same geometry, same depth");
    let mut lit_values = std::collections::HashSet::new();
    for y in 0..H {
        for x in 0..W {
            assert_eq!(is_lit(&flat, x, y), is_lit(&lit, x, y), "coverage differs at {x},{y}");
            let f = flat.pixel(x, y);
            if is_lit(&flat, x, y) {
                assert!(f == [0x90, 0x90, 0x90, 255] || f == [0xFF, 0x0D, 0x0D, 255], "flat is the CPK colour: {f:?}");
                lit_values.insert(lit.pixel(x, y));
            }
        }
    }
    assert!(lit_values.len() > 100, "lighting varies over the spheres");
}

#[test]
fn spheres_and_bevy_meshes_share_the_depth_buffer() {
    use bevy::prelude::*;
    let centre = Vec3::new(1.0, 2.0, 0.0);
    let radius = 6.0;
    let mut r = HeadlessRenderer::new(W, H).unwrap();
    r.set_camera(&look()).unwrap();
    r.set_shading(Shading::Flat);
    r.set_coloring(ColorScheme::Uniform([255, 255, 255]));
    r.set_style(Representation {
        sizes: StyleSizes { radius_scale: radius / 1.7, ..Default::default() },
        ..Default::default()
    });
    r.set_molecule(Molecule::new("one", atoms(&[(Element::C, centre)])));
    // An unlit blue plane through the sphere's centre, tilted 45 degrees about y.
    let world = r.world_mut();
    let mesh = world.resource_mut::<Assets<Mesh>>().add(Plane3d::new(Vec3::Z, Vec2::splat(1000.0)));
    let material = world.resource_mut::<Assets<StandardMaterial>>().add(StandardMaterial {
        base_color: Color::srgb_u8(0, 0, 255),
        unlit: true,
        ..default()
    });
    let tilt = Quat::from_rotation_y(std::f32::consts::FRAC_PI_4);
    world.spawn((Mesh3d(mesh), MeshMaterial3d(material), Transform::from_translation(centre).with_rotation(tilt)));
    // The mesh pipeline compiles on the first frames; render until it shows.
    let mut frame = r.render().unwrap();
    for _ in 0..20 {
        if frame.pixel(2, H / 2) == [0, 0, 255, 255] {
            break;
        }
        frame = r.render().unwrap();
    }
    let normal = (tilt * Vec3::Z).as_dvec3();
    let (mut sphere_px, mut plane_px, mut wrong) = (0, 0, 0);
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&look(), size(), x, y);
            let (hit, margin) = ray_sphere(o, d, centre.as_dvec3(), radius as f64);
            let t_plane = (centre.as_dvec3() - o).dot(normal) / d.dot(normal);
            if margin.abs() < 0.2 || hit.is_some_and(|t| (t - t_plane).abs() < 0.1) {
                continue;
            }
            let sphere_wins = hit.is_some_and(|t| t < t_plane);
            let expected = if sphere_wins { [255, 255, 255, 255] } else { [0, 0, 255, 255] };
            if sphere_wins {
                sphere_px += 1
            } else {
                plane_px += 1
            }
            wrong += (frame.pixel(x, y) != expected) as u32;
        }
    }
    assert!(sphere_px > 1000 && plane_px > 1000, "{sphere_px} {plane_px}");
    assert_eq!(wrong, 0);
}

#[test]
fn a_real_molecule_in_flat_element_colours() {
    let loaded = molfocus::structure::load_path(&data("adk_open.pdb")).unwrap();
    let (centre, radius) = loaded.structure.bounding_sphere().unwrap();
    let look = LookAt::framing(centre, radius + 2.0, 40.0, W as f32 / H as f32);
    let mut r = HeadlessRenderer::new(W, H).unwrap();
    r.set_camera(&look).unwrap();
    r.set_shading(Shading::Flat);
    r.set_molecule(Molecule::new("adk", loaded));
    let frame = r.render().unwrap();
    let cpk: Vec<[u8; 4]> = ["C", "N", "O", "S", "H"]
        .iter()
        .map(|s| {
            let c = Element::from_symbol(s).unwrap().cpk_color();
            [c[0], c[1], c[2], 255]
        })
        .collect();
    let mut covered = 0;
    for y in 0..H {
        for x in 0..W {
            let p = frame.pixel(x, y);
            if p != [0, 0, 0, 255] {
                covered += 1;
                assert!(cpk.contains(&p), "{p:?} at {x},{y} is no element colour");
            }
        }
    }
    let fraction = covered as f64 / (W * H) as f64;
    assert!((0.15..0.7).contains(&fraction), "molecule covers {fraction}");
    // Hydrogens dominate the surface of an all-atom protein.
    let white = frame.rgba.chunks(4).filter(|p| p[..3] == [255, 255, 255]).count();
    assert!(white as f64 > 0.3 * covered as f64);
}

#[test]
fn renderer_rejects_absurd_sizes_and_cameras() {
    assert!(HeadlessRenderer::new(0, 10).is_err());
    assert!(HeadlessRenderer::new(10, 100_000).is_err());
    let mut r = HeadlessRenderer::new(8, 8).unwrap();
    let bad = LookAt { eye: Vec3::ZERO, target: Vec3::ZERO, up: Vec3::Y, fov_y_degrees: 40.0 };
    assert!(r.set_camera(&bad).is_err());
}

/// `render --depth`: the sharp frame's view depth at the pixels' centres (Å along the forward
/// axis, NaN where nothing is drawn), the same whatever the mode and antialiasing, which it
/// leaves as they were.
#[test]
fn the_view_depth_is_the_analytic_depth_at_pixel_centres_in_every_mode() {
    use molfocus::optics::{DofMode, Lens};
    use molfocus::render::DepthOfFieldSettings;
    // A carbon and an oxygen at three times their van der Waals radii, one partly before the other.
    let scale = 3.0;
    let list = [(Element::C, Vec3::new(-3.0, 1.0, 2.0)), (Element::O, Vec3::new(4.0, 3.0, -6.0))];
    let spheres = list.map(|(e, c)| (c, e.vdw_radius_angstrom() * scale));
    let mut r = HeadlessRenderer::new(W, H).unwrap();
    r.set_camera(&look()).unwrap();
    r.set_shading(Shading::Flat);
    r.set_style(Representation {
        sizes: StyleSizes { radius_scale: scale, ..Default::default() },
        ..Default::default()
    });
    r.set_molecule(Molecule::new("test", atoms(&list)));
    let sharp = r.render_view_depth().unwrap();
    let lens = Lens { focus_distance: 30.0, aperture_radius: 4.0 };
    r.set_supersample(3).unwrap();
    r.set_depth_of_field(Some(DepthOfFieldSettings::new(DofMode::Coverage, lens, 1))).unwrap();
    let blurred = r.render().unwrap();
    let depth = r.render_view_depth().unwrap();
    assert!(sharp.iter().zip(&depth).all(|(a, b)| a.to_bits() == b.to_bits()), "the mode does not change the depth");
    assert!(r.render().unwrap().rgba == blurred.rgba, "the mode and supersampling are as they were");
    let forward = (look().target - look().eye).as_dvec3().normalize();
    let (mut checked, mut background, mut worst) = (0, 0, 0.0f64);
    for y in 0..H {
        for x in 0..W {
            let (o, d) = pixel_ray(&look(), size(), x, y);
            let hits: Vec<_> =
                spheres.iter().map(|&(c, radius)| ray_sphere(o, d, c.as_dvec3(), radius as f64)).collect();
            let nearest = hits.iter().filter_map(|(t, _)| *t).fold(f64::INFINITY, f64::min);
            let clear = hits.iter().all(|&(_, margin)| margin.abs() > 0.05);
            let value = depth[(y * W + x) as usize] as f64;
            if !clear {
                continue;
            }
            if nearest.is_finite() {
                let expected = (d * nearest).dot(forward);
                worst = worst.max((value - expected).abs() / expected);
                checked += 1;
            } else {
                assert!(value.is_nan(), "({x}, {y}): nothing is drawn there, not {value}");
                background += 1;
            }
        }
    }
    assert!(checked > 5000 && background > 5000, "{checked} drawn, {background} background pixels");
    assert!(worst < 1e-4, "worst relative view-depth error {worst}");
}
