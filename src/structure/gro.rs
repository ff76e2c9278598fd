//! GROMACS GRO reader: fixed columns, coordinates in nm (converted to Å), no elements (they
//! are inferred from atom names), no chains. A file may hold several frames back to back.
//!
//! Columns of an atom line: residue number 1-5, residue name 6-10, atom name 11-15, atom
//! number 16-20, then x, y, z of `w` characters each (`w` = 8 for `%8.3f`; GROMACS writes wider
//! fields at higher precision, so `w` is read off the distance between decimal points).
//!
//! The last line of a frame is the box: `v1(x) v2(y) v3(z)` for a rectangular box, followed by
//! `v1(y) v1(z) v2(x) v2(z) v3(x) v3(y)` for a triclinic one (nm).

use super::records::ElementCache;
use super::{LoadError, ShortName, Structure, StructureBuilder, UnitCell, infer_element};
use glam::Vec3;

const NM_TO_ANGSTROM: f32 = 10.0;

pub(super) fn parse(path: &str, text: &str) -> Result<(Structure, Vec<String>), LoadError> {
    let err = |line: usize, message: String| LoadError::Line { path: path.to_string(), line, message };
    let lines: Vec<&str> = text.lines().collect();
    let count_line =
        lines.get(1).ok_or_else(|| err(lines.len() + 1, "file ends before the atom count (line 2)".into()))?;
    let atom_count: usize = count_line
        .trim()
        .parse()
        .map_err(|_| err(2, format!("expected the number of atoms, found {:?}", count_line.trim())))?;
    // The count is the file's word only; the lines are what it has shown.
    if atom_count > lines.len().saturating_sub(3) {
        return Err(err(
            2,
            format!(
                "line 2 announces {atom_count} atoms, but only {} lines follow it (one an atom and the box line)",
                lines.len().saturating_sub(2)
            ),
        ));
    }
    let field_width = lines.get(2).map_or(8, |l| coordinate_width(l));
    let mut builder = StructureBuilder::with_capacity(atom_count);
    let mut previous_residue: Option<(&str, &str)> = None;
    let mut elements = ElementCache::new();
    for i in 0..atom_count {
        let line_number = i + 3;
        let line = lines.get(i + 2).ok_or_else(|| {
            err(line_number, format!("file ends after {i} of the {atom_count} atoms line 2 announces"))
        })?;
        let atom = parse_atom_line(line, field_width).map_err(|m| err(line_number, m))?;
        if previous_residue != Some((atom.residue_number, atom.residue_name)) {
            let number = atom.residue_number.trim().parse().map_err(|_| {
                err(line_number, format!("invalid residue number {:?} (columns 1-5)", atom.residue_number))
            })?;
            builder.begin_residue(ShortName::new(atom.residue_name), number, None);
            previous_residue = Some((atom.residue_number, atom.residue_name));
        }
        let (name, residue) = (ShortName::new(atom.name), ShortName::new(atom.residue_name));
        let element = elements.get(name, residue, || infer_element(atom.name, atom.residue_name));
        builder.push_atom(name, element, atom.position, 0.0, false);
    }
    let box_line = atom_count + 3;
    if lines.len() < box_line {
        return Err(err(box_line, "file ends before the box vectors line".into()));
    }
    let frame_lines = atom_count + 3;
    let mut warnings = Vec::new();
    let frames = lines.len() / frame_lines;
    let rest = lines.len() % frame_lines;
    if rest > 0 && lines[frames * frame_lines..].iter().any(|l| !l.trim().is_empty()) {
        warnings.push(format!(
            "{path}: the last {rest} line(s) after frame {frames} do not make a whole frame and were ignored"
        ));
    }
    let mut structure = builder.finish(frames);
    structure.cell = parse_box(lines[box_line - 1]);
    Ok((structure, warnings))
}

/// The box a GRO box line states; `None` for no box (zeros) or a line that is not one.
pub(crate) fn parse_box(line: &str) -> Option<UnitCell> {
    let numbers: Vec<f32> = line.split_whitespace().map(str::parse).collect::<Result<_, _>>().ok()?;
    let v = |k: usize| numbers.get(k).copied().unwrap_or(0.0) * NM_TO_ANGSTROM;
    if numbers.len() != 3 && numbers.len() != 9 {
        return None;
    }
    UnitCell::from_vectors(Vec3::new(v(0), v(3), v(4)), Vec3::new(v(5), v(1), v(6)), Vec3::new(v(7), v(8), v(2)))
}

struct AtomLine<'a> {
    residue_number: &'a str,
    residue_name: &'a str,
    name: &'a str,
    position: Vec3,
}

pub(crate) fn coordinate_width(line: &str) -> usize {
    let dots: Vec<usize> = line.match_indices('.').map(|(i, _)| i).filter(|&i| i >= 20).take(2).collect();
    match dots.as_slice() {
        [a, b] if b - a >= 5 => b - a,
        _ => 8,
    }
}

fn parse_atom_line(line: &str, width: usize) -> Result<AtomLine<'_>, String> {
    if !line.is_ascii() {
        return Err("atom line holds non-ASCII characters".into());
    }
    let name = line.get(10..15).unwrap_or("").trim();
    if name.is_empty() {
        return Err("atom name missing (columns 11-15)".into());
    }
    Ok(AtomLine {
        position: parse_position(line, width)?,
        residue_number: &line[0..5],
        residue_name: line[5..10].trim(),
        name,
    })
}

/// The x, y, z fields (nm, `width` characters each from column 21) of an atom line, in Å.
pub(crate) fn parse_position(line: &str, width: usize) -> Result<Vec3, String> {
    let needed = 20 + 3 * width;
    if line.len() < needed || !line.is_char_boundary(needed) {
        return Err(format!("atom line too short: {} characters, coordinates need columns 21-{needed}", line.len()));
    }
    let mut xyz = [0.0f32; 3];
    for (k, value) in xyz.iter_mut().enumerate() {
        let (start, end) = (20 + k * width, 20 + (k + 1) * width);
        let field = line.get(start..end).unwrap_or("").trim();
        *value = field.parse().map_err(|_| {
            format!("invalid {} coordinate {field:?} (columns {}-{end})", ["x", "y", "z"][k], start + 1)
        })?;
    }
    Ok(Vec3::from_array(xyz) * NM_TO_ANGSTROM)
}

#[cfg(test)]
#[allow(clippy::approx_constant, reason = "6.28 is a water coordinate of the test files, not an approximation of tau")]
mod tests {
    use super::*;

    const WATER: &str = "water\n    3\n    1SOL     OW    1   0.230   0.628   0.113\n    1SOL    HW1    2   0.137   0.626   0.150\n    2NA+     NA    3   0.231   0.589   0.021\n   1.0 1.0 1.0\n";

    #[test]
    fn reads_residues_elements_and_converts_nm() {
        let (s, warnings) = parse("w.gro", WATER).unwrap();
        assert!(warnings.is_empty());
        assert_eq!(s.atoms.len(), 3);
        assert_eq!(s.residues.len(), 2);
        assert_eq!(s.atoms[0].element.symbol(), "O");
        assert_eq!(s.atoms[1].element.symbol(), "H");
        assert_eq!(s.atoms[2].element.symbol(), "Na");
        assert!((s.atoms[0].position - Vec3::new(2.30, 6.28, 1.13)).length() < 1e-5);
        assert_eq!(s.model_count, 1);
        assert_eq!(s.cell.unwrap().vectors, [Vec3::X * 10.0, Vec3::Y * 10.0, Vec3::Z * 10.0]);
    }

    #[test]
    fn triclinic_and_missing_boxes() {
        // GROMACS's rhombic dodecahedron (xy-square) of 5 nm.
        let cell =
            parse_box("   5.00000   5.00000   3.53553   0.00000   0.00000   0.00000   0.00000   2.50000   2.50000")
                .unwrap();
        assert_eq!(cell.vectors[2], Vec3::new(25.0, 25.0, 35.3553));
        assert_eq!(parse_box("   0.00000   0.00000   0.00000"), None);
        assert_eq!(parse_box("   5.0 5.0"), None);
        assert_eq!(parse_box("   5.0 5.0 x"), None);
    }

    #[test]
    fn wide_precision_fields() {
        let text = "t\n1\n    1SOL     OW    1   0.23000   0.62800   0.11300\n1 1 1\n";
        let (s, _) = parse("p.gro", text).unwrap();
        assert!((s.atoms[0].position - Vec3::new(2.3, 6.28, 1.13)).length() < 1e-5);
    }

    #[test]
    fn errors_name_the_line() {
        let short = WATER.replace("   0.150", "");
        let e = parse("w.gro", &short).unwrap_err().to_string();
        assert!(e.starts_with("w.gro:4: atom line too short"), "{e}");
        let e = parse("w.gro", &WATER.replace("    3\n", "    4\n")).unwrap_err().to_string();
        assert!(e.starts_with("w.gro:2: line 2 announces 4 atoms, but only 4 lines follow"), "{e}");
        let e = parse("w.gro", &WATER.replace("    3\n", "2147483647\n")).unwrap_err().to_string();
        assert!(e.contains("announces 2147483647 atoms"), "{e}");
        let e = parse("w.gro", "title\nmany\n").unwrap_err().to_string();
        assert!(e.starts_with("w.gro:2: expected the number of atoms"), "{e}");
        let e = parse("w.gro", &WATER.replace("0.628", "0.6x8")).unwrap_err().to_string();
        assert!(e.contains("invalid y coordinate"), "{e}");
    }
}
