//! PDB and mmCIF through pdbtbx, behind a tolerance layer for MD-written PDB files.
//!
//! pdbtbx 0.12 rejects what CHARMM, NAMD and GROMACS write: `REMARK` lines without a remark
//! number ("Invalid data in field") and `ATOM` lines that end before the element column
//! ("Line too short"). Its own element guess also reads a blank element column from the atom
//! name, so an alpha carbon `CA` becomes calcium. Before pdbtbx sees a PDB file we therefore
//! blank unnumbered REMARKs (keeping line numbers, so pdbtbx's messages still point at the
//! right line), pad atom records to 80 columns and fill an empty element column with
//! [`infer_element`]. Everything else, and every real error, is pdbtbx's.

use super::{Element, Format, LoadError, ShortName, Structure, StructureBuilder, infer_element};
use glam::Vec3;
use pdbtbx::{ErrorLevel, PDBError, ReadOptions, StrictnessLevel};

pub(super) fn parse(path: &str, text: &str, format: Format) -> Result<(Structure, Vec<String>), LoadError> {
    let (input, mut warnings, model_count, no_chain_ids) = match format {
        Format::Pdb => {
            let clean = sanitize_pdb(text);
            (clean.text, clean.warnings, clean.model_count, clean.no_chain_ids)
        }
        _ => (text.to_string(), Vec::new(), 1, false),
    };
    let mut options = ReadOptions::new();
    options
        .set_format(if format == Format::Mmcif { pdbtbx::Format::Mmcif } else { pdbtbx::Format::Pdb })
        .set_level(StrictnessLevel::Loose)
        .set_only_first_model(true);
    // pdbtbx panics on some malformed input we do not foresee; a panic must not take the app
    // down with it.
    let read =
        std::panic::catch_unwind(|| options.read_raw(std::io::BufReader::new(input.as_bytes()))).map_err(|panic| {
            let reason =
                panic.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| panic.downcast_ref::<String>().cloned());
            LoadError::Parse {
                path: path.to_string(),
                format: format.name(),
                message: format!("pdbtbx could not parse it ({})", reason.unwrap_or_else(|| "internal error".into())),
            }
        })?;
    let (pdb, notes) = read.map_err(|errors| {
        if errors.iter().any(|e| e.short_description() == "No Atoms") {
            LoadError::Empty { path: path.to_string() }
        } else {
            LoadError::Parse { path: path.to_string(), format: format.name(), message: describe(&errors) }
        }
    })?;
    warnings.extend(summarise(&notes));
    let model_count = if format == Format::Mmcif { pdb.model_count() } else { model_count };
    Ok((to_structure(&pdb, model_count, no_chain_ids), warnings))
}

/// The breaking errors first (they are why the file was rejected), each once.
fn describe(errors: &[PDBError]) -> String {
    let mut sorted: Vec<&PDBError> = errors.iter().collect();
    sorted.sort_by_key(|e| e.level());
    sorted.iter().take(5).map(|e| e.to_string().trim_end().to_string()).collect::<Vec<_>>().join("\n")
}

/// pdbtbx repeats a warning for every line it applies to; keep the first of each kind.
fn summarise(notes: &[PDBError]) -> Vec<String> {
    let mut seen: Vec<(&str, usize, String)> = Vec::new();
    for note in notes.iter().filter(|n| n.level() != ErrorLevel::GeneralWarning) {
        match seen.iter_mut().find(|(kind, _, _)| *kind == note.short_description()) {
            Some((_, count, _)) => *count += 1,
            None => seen.push((note.short_description(), 1, note.to_string().trim_end().to_string())),
        }
    }
    seen.into_iter()
        .map(|(_, count, first)| if count > 1 { format!("{first}\n({count} times in all)") } else { first })
        .collect()
}

struct Sanitized {
    text: String,
    warnings: Vec<String>,
    model_count: usize,
    /// No atom record names a chain (column 22): pdbtbx then invents A, B, ... per TER, which
    /// the file never said, so the chains keep empty identifiers.
    no_chain_ids: bool,
}

fn sanitize_pdb(text: &str) -> Sanitized {
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    let mut blanked_remarks: Vec<usize> = Vec::new();
    let mut unnamed_residues: Vec<usize> = Vec::new();
    let mut serials: Vec<i64> = Vec::new();
    let mut conects: Vec<(usize, &str)> = Vec::new();
    let mut model_count = 0;
    let mut no_chain_ids = true;
    for (index, line) in text.lines().enumerate() {
        let is_atom = line.starts_with("ATOM  ") || line.starts_with("HETATM");
        if is_atom && line.is_ascii() {
            no_chain_ids &= line.get(21..22).is_none_or(|c| c == " ");
            if push_atom_record(&mut out, line) {
                unnamed_residues.push(index + 1);
            }
            serials.extend(line.get(6..11).and_then(|f| f.trim().parse::<i64>().ok()));
        } else if line.starts_with("REMARK") && !has_remark_number(line) {
            blanked_remarks.push(index + 1);
        } else {
            if line.starts_with("MODEL ") {
                model_count += 1;
            }
            if line.starts_with("CONECT") {
                conects.push((index + 1, line));
            }
            out.push_str(line);
        }
        out.push('\n');
    }
    let mut warnings = Vec::new();
    if let Some(first) = blanked_remarks.first() {
        warnings.push(format!(
            "ignored {} REMARK line(s) without a remark number (first on line {first})",
            blanked_remarks.len()
        ));
    }
    if let Some(first) = unnamed_residues.first() {
        warnings.push(format!(
            "{} atom record(s) without a residue name were read as residue UNK (first on line {first})",
            unnamed_residues.len()
        ));
    }
    warnings.extend(check_conects(&conects, &mut serials));
    Sanitized { text: out, warnings, model_count: model_count.max(1), no_chain_ids }
}

/// Bonds are not drawn yet, but a CONECT record that names atoms the file lacks is a sign of
/// a broken file the user should hear about (first such record only).
fn check_conects(conects: &[(usize, &str)], serials: &mut [i64]) -> Option<String> {
    serials.sort_unstable();
    conects.iter().find_map(|&(line_number, line)| {
        let fields = (6..31).step_by(5).filter_map(|start| line.get(start..(start + 5).min(line.len())));
        let missing: Vec<String> = fields
            .map(str::trim)
            .filter(|f| !f.is_empty())
            .filter(|f| f.parse::<i64>().map_or(true, |n| serials.binary_search(&n).is_err()))
            .map(str::to_string)
            .collect();
        (!missing.is_empty()).then(|| {
            format!("CONECT record on line {line_number} names atoms the file does not have ({}); bonds from CONECT are not used", missing.join(", "))
        })
    })
}

/// `REMARK nnn ...` with a number in columns 8-10.
fn has_remark_number(line: &str) -> bool {
    line.get(7..10).is_some_and(|field| field.trim().parse::<usize>().is_ok())
}

/// Pads an ASCII atom record to 80 columns, fills a blank element column (77-78) and a blank
/// residue name (pdbtbx panics on one); returns whether the residue name was blank.
fn push_atom_record(out: &mut String, line: &str) -> bool {
    let line = line.trim_end_matches('\r');
    let start = out.len();
    out.push_str(line);
    while out.len() - start < 80 {
        out.push(' ');
    }
    let unnamed = out[start + 17..start + 20].trim().is_empty();
    if unnamed {
        out.replace_range(start + 17..start + 20, "UNK");
    }
    let record = &out[start..];
    if record[76..78].trim().is_empty() {
        let element = infer_element(&record[12..16], &record[17..21]);
        if element != Element::UNKNOWN {
            let symbol = element.symbol();
            let field = if symbol.len() == 1 {
                [b' ', symbol.as_bytes()[0]]
            } else {
                [symbol.as_bytes()[0], symbol.as_bytes()[1]]
            };
            let field = [field[0].to_ascii_uppercase(), field[1].to_ascii_uppercase()];
            out.replace_range(start + 76..start + 78, std::str::from_utf8(&field).unwrap_or("  "));
        }
    }
    unnamed
}

fn to_structure(pdb: &pdbtbx::PDB, model_count: usize, no_chain_ids: bool) -> Structure {
    let mut builder = StructureBuilder::with_capacity(pdb.atom_count());
    for chain in pdb.chains() {
        builder.begin_chain(if no_chain_ids { "" } else { chain.id() });
        for residue in chain.residues() {
            let (number, insertion) = residue.id();
            builder.begin_residue(
                ShortName::new(residue.name().unwrap_or("")),
                number as i32,
                insertion.and_then(|s| s.chars().next()),
            );
            // Atoms without an alternate location, plus the first alternative (as PyMOL and
            // ChimeraX show altloc A by default).
            let first_alt = residue.conformers().find_map(|c| c.alternative_location());
            for conformer in residue
                .conformers()
                .filter(|c| c.alternative_location().is_none() || c.alternative_location() == first_alt)
            {
                for atom in conformer.atoms() {
                    let (x, y, z) = atom.pos();
                    let element = atom
                        .element()
                        .and_then(|e| Element::from_symbol(e.symbol()))
                        .unwrap_or_else(|| infer_element(atom.name(), conformer.name()));
                    builder.push_atom(
                        ShortName::new(atom.name()),
                        element,
                        Vec3::new(x as f32, y as f32, z as f32),
                        atom.b_factor() as f32,
                        atom.hetero(),
                    );
                }
            }
        }
    }
    builder.finish(model_count)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn md_lines_are_padded_and_given_elements() {
        let s = sanitize_pdb(
            "REMARK ADENYLATE KINASE\nREMARK   2 RESOLUTION\nREMARK\nATOM      1 CA   MET     1     -11.921  26.307  10.410  1.00 38.38      4AKE\nMODEL 2\n",
        );
        let lines: Vec<&str> = s.text.lines().collect();
        assert_eq!(lines.len(), 5, "line numbers are kept");
        assert_eq!(lines[0], "");
        assert_eq!(lines[1], "REMARK   2 RESOLUTION");
        assert_eq!(lines[2], "", "a bare REMARK carries nothing");
        assert_eq!(lines[3].len(), 80);
        assert_eq!(&lines[3][76..78], " C");
        assert_eq!(s.model_count, 1);
        assert!(s.warnings[0].contains("line 1"), "{:?}", s.warnings);
    }

    #[test]
    fn given_elements_are_kept() {
        let s = sanitize_pdb("HETATM    1 CA    CA A   1       0.000   0.000   0.000  1.00  0.00          CA\n");
        assert_eq!(&s.text.lines().next().unwrap()[76..78], "CA");
    }
}
