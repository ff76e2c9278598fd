//! Labels and distances over renders: read back by OCR (tesseract) where they should be, hidden
//! behind the molecule unless asked, absent without changing a pixel where there are none.

use crate::support::{data, molfocus, project};
use bevy::math::{Vec2, Vec3};
use molfocus::optics::LookAt;
use molfocus::structure::{Structure, load_path};
use std::path::{Path, PathBuf};
use std::process::Command;

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("molfocus-annotations-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A view of `structure` from +z at its centre, as the renders below are told to look.
fn look_from_z(structure: &Structure, distance: f32) -> LookAt {
    let (low, high) = structure.bounds().unwrap();
    let target = (low + high) * 0.5;
    LookAt { eye: target + Vec3::Z * distance, target, up: Vec3::Y, fov_y_degrees: 40.0 }
}

fn camera_args(look: &LookAt) -> Vec<String> {
    let v = |p: Vec3| format!("{},{},{}", p.x, p.y, p.z);
    ["--eye", &v(look.eye), "--target", &v(look.target), "--up", &v(look.up)].map(String::from).to_vec()
}

fn render(file: &Path, out: &Path, args: &[String]) -> String {
    let mut all = vec!["render".to_string(), file.display().to_string(), "-o".into(), out.display().to_string()];
    all.extend_from_slice(args);
    let result = molfocus(&all.iter().map(String::as_str).collect::<Vec<_>>());
    let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
    assert!(result.status.success(), "{all:?}: {stderr}");
    stderr
}

/// A word tesseract read and the centre of its box, pixels.
struct Word {
    text: String,
    centre: Vec2,
}

/// The words tesseract reads in `png` after keeping only the pixels `ink` says are text (a
/// binarisation: the labels' fill, without the molecule behind them), in sparse-text mode.
fn ocr(png: &Path, ink: impl Fn([u8; 3]) -> bool) -> Vec<Word> {
    let image = image::open(png).unwrap().to_rgb8();
    let binary = image::GrayImage::from_fn(image.width(), image.height(), |x, y| {
        image::Luma([if ink(image.get_pixel(x, y).0) { 0 } else { 255 }])
    });
    let path = png.with_extension("ocr.png");
    binary.save(&path).unwrap();
    let found = Command::new("sh").arg("-c").arg("command -v tesseract").output();
    assert!(found.is_ok_and(|o| o.status.success()), "the OCR test needs tesseract (apt-get install tesseract-ocr)");
    let out = Command::new("tesseract").arg(&path).args(["stdout", "--psm", "11", "tsv"]).output().unwrap();
    assert!(out.status.success(), "tesseract: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .skip(1)
        .filter_map(|line| {
            let f: Vec<&str> = line.split('\t').collect();
            let text = f.get(11)?.trim();
            if text.is_empty() {
                return None;
            }
            let n = |i: usize| f.get(i)?.parse::<f32>().ok();
            Some(Word { text: text.to_string(), centre: Vec2::new(n(6)? + n(8)? * 0.5, n(7)? + n(9)? * 0.5) })
        })
        .collect()
}

#[test]
fn ocr_reads_the_labels_beside_their_anchors_on_black_and_on_white() {
    let file = data("1hvr.pdb");
    let structure = load_path(&file).unwrap().structure;
    let look = look_from_z(&structure, 85.0);
    let size = Vec2::new(1920.0, 1080.0);
    // The labels asked for, by an independent reckoning: each chain's residues 10, 25, 50, 80
    // as resname + number, at the projection of their CA.
    let expected: Vec<(String, (f64, f64))> = structure
        .atoms
        .iter()
        .filter(|a| a.name.as_str() == "CA" && [10, 25, 50, 80].contains(&structure.residue_of(a).number))
        .map(|a| {
            let r = structure.residue_of(a);
            (format!("{}{}", r.name, r.number), project(&look, size, a.position))
        })
        .collect();
    assert_eq!(expected.len(), 8, "two chains of HIV protease");
    let dir = out_dir("ocr");
    // Thresholds for the fill: tesseract reads some binarisations better than others, and a
    // label counts as read where one of them reads it.
    for (background, name) in [("0,0,0", "black"), ("255,255,255", "white")] {
        let png = dir.join(format!("{name}.png"));
        let mut args = camera_args(&look);
        args.extend(
            ["--width", "1920", "--height", "1080", "--dof", "off", "--background", background].map(String::from),
        );
        args.extend(["--label", "name CA and resid 10 25 50 80", "--label-occluded"].map(String::from));
        render(&file, &png, &args);
        let light = name == "black";
        let mut read = vec![false; expected.len()];
        let mut seen = Vec::new();
        for threshold in [150u8, 180, 210] {
            let words = ocr(&png, |p| match light {
                true => p.iter().all(|&c| c > threshold),
                false => p.iter().all(|&c| c < 255 - threshold),
            });
            for (k, (text, (x, y))) in expected.iter().enumerate() {
                let anchor = Vec2::new(*x as f32, *y as f32);
                read[k] |= words.iter().any(|w| w.text == *text && w.centre.distance(anchor) <= 40.0);
            }
            seen.extend(words.into_iter().map(|w| format!("{} at {:.0},{:.0}", w.text, w.centre.x, w.centre.y)));
        }
        let count = read.iter().filter(|&&r| r).count();
        let missed: Vec<&String> = expected.iter().zip(&read).filter(|(_, r)| !**r).map(|(e, _)| &e.0).collect();
        assert!(
            count * 10 >= expected.len() * 9,
            "on {name}, OCR read {count} of 8 by their anchors; missed {missed:?} of {expected:?}; read {seen:?}"
        );
    }
}

#[test]
fn a_label_behind_the_molecule_is_hidden_unless_asked_and_none_changes_nothing() {
    let file = data("adk_open.pdb");
    let structure = load_path(&file).unwrap().structure;
    let look = look_from_z(&structure, 120.0);
    // The CA nearest the eye and the one farthest, behind the whole protein in spheres.
    let cas: Vec<usize> = (0..structure.atoms.len()).filter(|&i| structure.atoms[i].name.as_str() == "CA").collect();
    let by_z = |i: &&usize| structure.atoms[**i].position.z;
    let front = *cas.iter().max_by(|a, b| by_z(a).total_cmp(&by_z(b))).unwrap();
    let back = *cas.iter().min_by(|a, b| by_z(a).total_cmp(&by_z(b))).unwrap();
    let dir = out_dir("hidden");
    let mut base = camera_args(&look);
    base.extend(
        ["--width", "480", "--height", "270", "--dof", "off", "--style", "spheres", "--supersample", "1"]
            .map(String::from),
    );
    let image = |name: &str, extra: &[&str]| {
        let png = dir.join(format!("{name}.png"));
        let mut args = base.clone();
        args.extend(extra.iter().map(|s| s.to_string()));
        let stderr = render(&file, &png, &args);
        (std::fs::read(&png).unwrap(), stderr)
    };
    let (plain, _) = image("plain", &[]);
    let (nothing, warning) = image("nothing", &["--label", "resname XYZ"]);
    assert!(plain == nothing, "a label of nothing draws nothing");
    assert!(warning.contains("names no atom"), "{warning}");
    let label = |i: usize| format!("index {i}:{{index}}");
    let (front_image, _) = image("front", &["--label", &label(front)]);
    let (back_image, _) = image("back", &["--label", &label(back)]);
    let (back_shown, _) = image("back-shown", &["--label", &label(back), "--label-occluded"]);
    assert!(front_image != plain, "the front atom's label shows");
    assert!(back_image == plain, "the back atom's label is hidden by the protein");
    assert!(back_shown != plain, "--label-occluded shows it");
}

#[test]
fn a_distance_line_is_captioned_with_its_length_in_every_frame() {
    let (pdb, dcd) = (data("adk_open.pdb"), data("adk_dims.dcd"));
    let structure = load_path(&pdb).unwrap().structure;
    let (a, b) = ("resid 30 and name CA", "resid 160 and name CA");
    let index = |resid: i32| {
        structure.atoms.iter().position(|x| x.name.as_str() == "CA" && structure.residue_of(x).number == resid).unwrap()
    };
    let (ia, ib) = (index(30), index(160));
    let mut frames = molfocus::trajectory::open(&dcd, structure.atoms.len()).unwrap();
    let dir = out_dir("distance");
    for frame in [1usize, 50, 98] {
        let mut positions = Vec::new();
        frames.source.read_frame(frame - 1, &mut positions).unwrap();
        let expected = positions[ia].as_dvec3().distance(positions[ib].as_dvec3());
        let png = dir.join(format!("{frame}.png"));
        let args: Vec<String> = [
            "--traj",
            &dcd.display().to_string(),
            "--frame",
            &frame.to_string(),
            "--width",
            "1920",
            "--height",
            "1080",
            "--dof",
            "off",
            "--style",
            "cartoon",
            "--distance",
            a,
            b,
            "--background",
            "255,255,255",
        ]
        .map(String::from)
        .to_vec();
        render(&pdb, &png, &args);
        // The caption, read back: one decimal and the unit.
        let mut read = Vec::new();
        for threshold in [150u8, 180, 210] {
            read.extend(ocr(&png, |p| p.iter().all(|&c| c < 255 - threshold)).into_iter().map(|w| w.text));
        }
        // OCR may take the Å for a letter or digit of its own after the number.
        let want = format!("{expected:.1}");
        assert!(read.iter().any(|w| w.starts_with(&want)), "frame {frame}: {want} Å expected, OCR read {read:?}");
    }
}

/// `--background transparent` in every mode: the straight-alpha PNG composited over a colour in
/// linear light is the render on that colour, blurred edges and labels included, to the 8-bit
/// rounding of each blended layer; nothing drawn is transparent, the molecule's middle opaque.
#[test]
fn a_transparent_render_composited_over_a_colour_is_the_render_on_that_colour() {
    let file = data("1hvr.pdb");
    let dir = out_dir("transparent");
    let colour = [200u8, 60, 30];
    for mode in ["off", "coverage", "lens-mask", "reference", "bevy-gaussian", "bevy-bokeh"] {
        // A label on the transparent image takes the palette of a dark background, as it does
        // on the dark red: there it is compared too; over white and black, without.
        let render_on = |background: &str, label: &str| {
            let png = dir.join(format!("{mode}-{}-{}.png", background.replace(',', "-"), label.len()));
            let args: Vec<String> = ["--width", "320", "--height", "180", "--dof", mode, "--focus", "resname XK2"]
                .into_iter()
                .chain(["--f-number", "2.8", "--background", background, "--label", label])
                .chain(if mode == "reference" { &["--samples", "32"][..] } else { &[] }.iter().copied())
                .map(String::from)
                .collect();
            render(&file, &png, &args);
            image::open(&png).unwrap().to_rgba8()
        };
        // Levels by which the transparent render composited over `rgb` differs from the render
        // on `rgb`, each channel of each pixel.
        let diffs = |rgb: [u8; 3], label: &str| -> Vec<u8> {
            let transparent = render_on("transparent", label);
            let opaque = render_on(&format!("{},{},{}", rgb[0], rgb[1], rgb[2]), label);
            let composited = molfocus::pixels::matte::over_srgb8(transparent.as_raw(), rgb);
            let pairs = composited.iter().zip(opaque.as_raw()).enumerate().filter(|(i, _)| i % 4 != 3);
            pairs.map(|(_, (a, b))| a.abs_diff(*b)).collect()
        };
        let coloured = diffs(colour, "resname XK2:{resname}");
        let worst = *coloured.iter().max().unwrap();
        let mean = coloured.iter().map(|&d| d as f64).sum::<f64>() / coloured.len() as f64;
        assert!(
            worst <= 8 && mean < 0.15,
            "{mode}: composited over the colour, {worst} worst and {mean:.3} mean levels from the render on it"
        );
        // Over white and over black, within one level on 99.9 % of the pixels' channels (Bevy's
        // blurs, an image filter of 8-bit layers, only as above).
        let exact = ["off", "coverage", "lens-mask", "reference"].contains(&mode);
        for rgb in [[255u8; 3], [0; 3]].into_iter().filter(|_| exact) {
            let d = diffs(rgb, "resname NONE");
            let off = d.iter().filter(|&&x| x > 1).count() as f64 / d.len() as f64;
            assert!(off <= 0.001, "{mode} over {rgb:?}: {:.3} % of channels more than one level off", 100.0 * off);
        }
        let alpha: Vec<u8> = render_on("transparent", "resname NONE").pixels().map(|p| p[3]).collect();
        assert_eq!(alpha[0], 0, "{mode}: the corner is background");
        assert!(alpha.iter().filter(|&&a| a >= 250).count() > 500, "{mode}: the molecule is opaque where it is drawn");
        if mode != "off" {
            let partial = alpha.iter().filter(|&&a| a > 10 && a < 245).count();
            assert!(partial > 500, "{mode}: blurred edges are partly transparent ({partial} pixels)");
        }
    }
}
