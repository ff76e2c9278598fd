//! Entry point of the structure room: picks the reader from the file name and content,
//! undoes gzip, and rejects files without atoms.

use super::{LoadError, Structure, gro, pdb};
use std::io::Read;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Pdb,
    Mmcif,
    Gro,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Pdb => "PDB",
            Format::Mmcif => "mmCIF",
            Format::Gro => "GRO",
        }
    }
}

/// A loaded structure and what the readers noticed but tolerated (shown once to the user).
#[derive(Debug)]
pub struct Loaded {
    pub structure: Structure,
    pub format: Format,
    pub warnings: Vec<String>,
}

pub fn load_path(path: &Path) -> Result<Loaded, LoadError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| LoadError::Io { path: name.clone(), source })?;
    load_bytes(&name, &bytes)
}

/// Loads from memory; `name` is the file name (its extension picks the reader) used in
/// messages.
pub fn load_bytes(name: &str, bytes: &[u8]) -> Result<Loaded, LoadError> {
    let family = family_from_name(name)?;
    let io_error = |source| LoadError::Io { path: name.to_string(), source };
    let text = if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut text = String::new();
        flate2::read::MultiGzDecoder::new(bytes).read_to_string(&mut text).map_err(io_error)?;
        text
    } else {
        String::from_utf8_lossy(bytes).into_owned()
    };
    let (structure, format, warnings) = match family {
        Family::Gro => {
            let (s, w) = gro::parse(name, &text)?;
            (s, Format::Gro, w)
        }
        Family::PdbOrMmcif => {
            let format = if looks_like_mmcif(&text) { Format::Mmcif } else { Format::Pdb };
            let (s, w) = pdb::parse(name, &text, format)?;
            (s, format, w)
        }
    };
    if structure.atoms.is_empty() {
        return Err(LoadError::Empty { path: name.to_string() });
    }
    Ok(Loaded { structure, format, warnings })
}

enum Family {
    PdbOrMmcif,
    Gro,
}

fn family_from_name(name: &str) -> Result<Family, LoadError> {
    let lower = name.to_ascii_lowercase();
    let stem = lower.strip_suffix(".gz").unwrap_or(&lower);
    let extension = Path::new(stem).extension().and_then(|e| e.to_str()).unwrap_or("");
    match extension {
        "pdb" | "ent" | "pdb1" | "cif" | "mmcif" | "pdbx" => Ok(Family::PdbOrMmcif),
        "gro" => Ok(Family::Gro),
        _ => Err(LoadError::UnknownFormat { path: name.to_string(), extension: extension.to_string() }),
    }
}

/// mmCIF files start with a `data_` block (after comments); PDB files never have one.
fn looks_like_mmcif(text: &str) -> bool {
    text.lines()
        .map(str::trim_start)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .is_some_and(|l| l.starts_with("data_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extension_picks_the_family_and_content_the_dialect() {
        assert!(matches!(family_from_name("a.PDB.gz"), Ok(Family::PdbOrMmcif)));
        assert!(matches!(family_from_name("a.gro"), Ok(Family::Gro)));
        let err = family_from_name("x/a.xyz").err().unwrap().to_string();
        assert!(err.contains("x/a.xyz") && err.contains("\"xyz\""), "{err}");
        assert!(looks_like_mmcif("# comment\n\ndata_4X8U\n"));
        assert!(!looks_like_mmcif("REMARK data_\nATOM"));
    }

    #[test]
    fn gzip_is_undone_whatever_the_name() {
        use std::io::Write;
        let pdb = "ATOM      1  CA  ALA A   1       1.000   2.000   3.000  1.00  0.00           C\nEND\n";
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(pdb.as_bytes()).unwrap();
        let loaded = load_bytes("x.pdb.gz", &gz.finish().unwrap()).unwrap();
        assert_eq!(loaded.structure.atoms.len(), 1);
        assert_eq!(loaded.structure.atoms[0].position, glam::Vec3::new(1.0, 2.0, 3.0));
    }

    #[test]
    fn a_file_without_atoms_is_an_error() {
        let err = load_bytes("empty.pdb", b"REMARK 1\nEND\n").unwrap_err();
        assert!(matches!(err, LoadError::Empty { .. }), "{err}");
    }
}
