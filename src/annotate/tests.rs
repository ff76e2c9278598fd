use super::layout::{Rect, Wanted, place};
use super::overlay::{Palette, ScreenLabel, ScreenLine, draw};
use super::text::TextPainter;
use super::*;
use crate::structure::load_bytes;
use glam::Vec2;

fn adk() -> Structure {
    load_bytes(crate::app::DEFAULT_MOLECULE.0, crate::app::DEFAULT_MOLECULE.1).unwrap().structure
}

#[test]
fn a_format_names_the_residue_by_default_and_its_fields_where_asked() {
    let s = adk();
    let spec = LabelSpec::parse("resid 10 and name O").unwrap();
    let labels = spec.labels(&s);
    assert_eq!(labels.len(), 1);
    let residue = &s.residues[s.atoms[labels[0].atom as usize].residue as usize];
    assert_eq!(labels[0].text, format!("{}{}", residue.name, residue.number));
    // Anchored at the residue's CA, though the selection picked its O.
    assert_eq!(s.atoms[labels[0].atom as usize].name.as_str(), "CA");
    let spec = LabelSpec::parse("resid 10:{name} of {resname} {{{index}}}").unwrap();
    let labels = spec.labels(&s);
    assert_eq!(labels.len(), (s.residues[9].atoms.end - s.residues[9].atoms.start) as usize, "one per atom");
    let first = s.residues[9].atoms.start;
    assert_eq!(labels[0].text, format!("{} of {} {{{first}}}", s.atoms[first as usize].name, s.residues[9].name));
}

#[test]
fn the_format_follows_the_last_colon_and_a_residue_shorthand_is_a_selection() {
    let s = adk();
    let shorthand = LabelSpec::parse("4AKE:42").unwrap();
    assert_eq!(shorthand.format, LabelFormat::default());
    assert_eq!(shorthand.labels(&s).len(), 1);
    let braces = LabelSpec::parse("resname ALA:{resname}").unwrap();
    assert_eq!(braces.labels(&s)[0].text, "ALA", "a word before a colon and a field is still the selection");
    assert_eq!(LabelSpec::parse("resid 10:20").unwrap().labels(&s).len(), 11, "a range, not a format");
    let free = LabelSpec::parse("resid 42:the lid").unwrap();
    assert_eq!(free.labels(&s)[0].text, "the lid");
    let error = LabelSpec::parse("resid 42:{resnum}").unwrap_err().to_string();
    assert!(error.contains("{resnum}") && error.contains("{resname}"), "{error}");
    assert!(LabelSpec::parse("resid 42 andd:{resname}").is_err());
    assert!(LabelSpec::parse("resid 9999").unwrap().labels(&s).is_empty(), "names nothing: no label");
}

#[test]
fn a_distance_is_between_centroids_in_f64() {
    let s = adk();
    let d = DistanceSpec::parse("resid 10 and name CA", "resid 20").unwrap().resolve(&s).unwrap();
    let position = |i: u32| s.atoms[i as usize].position;
    let a = s.atoms[d.a[0] as usize].position.as_dvec3();
    let b = d.b.iter().map(|&i| position(i).as_dvec3()).sum::<glam::DVec3>() / d.b.len() as f64;
    assert!((d.length(position) - a.distance(b)).abs() < 1e-9);
    assert_eq!(Distance::caption(2.9449), "2.9 Å");
    let empty = DistanceSpec::parse("resid 10", "resname XYZ").unwrap().resolve(&s).unwrap_err().to_string();
    assert!(empty.contains("XYZ"), "{empty}");
}

#[test]
fn labels_are_moved_apart_and_kept_on_the_image() {
    let size = Vec2::new(40.0, 12.0);
    let wanted = [Wanted { anchor: Vec2::new(100.0, 100.0), size }; 4];
    let boxes = place(&wanted, Vec2::new(400.0, 300.0), 2.0);
    for (i, a) in boxes.iter().enumerate() {
        assert!(a.centre().distance(Vec2::new(100.0, 100.0)) < 40.0, "{a:?} stays by its anchor");
        for b in &boxes[i + 1..] {
            let apart = a.max.x <= b.min.x || b.max.x <= a.min.x || a.max.y <= b.min.y || b.max.y <= a.min.y;
            assert!(apart, "{a:?} overlaps {b:?}");
        }
    }
    // At the top edge, the label goes below its anchor rather than off the image.
    let edge = place(&[Wanted { anchor: Vec2::new(100.0, 3.0), size }], Vec2::new(400.0, 300.0), 2.0);
    assert!(edge[0].min.y >= 0.0 && edge[0] != Rect::centred(Vec2::new(100.0, -6.0), size));
}

#[test]
fn text_is_drawn_where_it_is_placed_in_the_background_opposite() {
    let painter = TextPainter::default();
    let (w, h) = painter.measure("ASP25", 27.0);
    assert!(w > 60.0 && w < 110.0 && h > 25.0 && h < 40.0, "{w} x {h}");
    for (background, ink) in [([0u8, 0, 0], 255u8), ([255, 255, 255], 0)] {
        let mut image =
            image::RgbaImage::from_pixel(1920, 1080, image::Rgba([background[0], background[1], background[2], 255]));
        let label = ScreenLabel { text: "ASP25".into(), anchor: Vec2::new(600.0, 500.0), depth: 10.0 };
        let line = ScreenLine { ends: [Vec2::new(100.0, 900.0), Vec2::new(500.0, 900.0)], caption: "2.9 Å".into() };
        draw(&mut image, &painter, &[label], &[line], Palette::for_background(background));
        let inked: Vec<(u32, u32)> = image
            .enumerate_pixels()
            .filter(|(_, _, p)| p[0].abs_diff(ink) < 40 && p[1].abs_diff(ink) < 40)
            .map(|(x, y, _)| (x, y))
            .collect();
        let near = |cx: f32, cy: f32| {
            inked.iter().filter(|&&(x, y)| (x as f32 - cx).abs() < 60.0 && (y as f32 - cy).abs() < 40.0).count()
        };
        assert!(near(600.0, 480.0) > 100, "the label's ink above its anchor");
        assert!(near(300.0, 880.0) > 50, "the caption by its line's middle");
        // The dashes: gold on black, dark gold on white, with gaps between them.
        let row: Vec<bool> = (100..500).map(|x| image.get_pixel(x, 900)[2] != background[2]).collect();
        let dashes = row.windows(2).filter(|w| w[0] && !w[1]).count();
        assert!((15..=40).contains(&dashes), "{dashes} dashes");
    }
}
