//! Entry point of the structure room: picks the reader from the file name and content,
//! undoes gzip, bzip2, xz or zstd (told by the magic bytes, within bounds), and rejects files
//! without atoms.

use super::{LoadError, Structure, gro, mmcif, pdb};
pub use crate::compression::MAX_TEXT_BYTES;
use crate::compression::{self, Sniffed};
use std::io::Read;
use std::path::Path;

/// The structure file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PDB.
    Pdb,
    /// PDBx/mmCIF.
    Mmcif,
    /// GROMACS GRO.
    Gro,
}

impl Format {
    /// The format's name, for messages.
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
    /// The structure (the first model).
    pub structure: Structure,
    /// The format it was read as.
    pub format: Format,
    /// What the reader tolerated, one line per kind.
    pub warnings: Vec<String>,
}

/// Reads a structure file (optionally compressed), its format told by its extension.
pub fn load_path(path: &Path) -> Result<Loaded, LoadError> {
    let name = path.display().to_string();
    let io_error = |source| LoadError::Io { path: name.clone(), source };
    let file = std::fs::File::open(path).map_err(io_error)?;
    let size = file.metadata().map_err(io_error)?.len();
    if size > MAX_TEXT_BYTES {
        return Err(LoadError::TooLarge { path: name, limit: MAX_TEXT_BYTES });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    file.take(MAX_TEXT_BYTES).read_to_end(&mut bytes).map_err(io_error)?;
    load_bytes(&name, &bytes)
}

/// Loads from memory; `name` is the file name (its extension, less a compression one, picks
/// the reader) used in messages. Compressed data is told by its first bytes, whatever the name.
pub fn load_bytes(name: &str, bytes: &[u8]) -> Result<Loaded, LoadError> {
    let family = family_from_name(name)?;
    // A compressed stream, a tar of one file, or both (a .tar.gz), undone in turn.
    let mut text = std::borrow::Cow::Borrowed(bytes);
    for _ in 0..2 {
        text = match compression::sniff(&text) {
            Sniffed::Plain => break,
            Sniffed::Compressed(codec) => {
                let mut out = Vec::with_capacity(text.len().saturating_mul(4).min(compression::CHECK_AFTER as usize));
                compression::decompress(codec, &text[..], &mut out)
                    .map_err(|source| LoadError::Decompress { path: name.to_string(), source })?;
                out.into()
            }
            Sniffed::Tar => compression::tar_member(&text)
                .map_err(|what| LoadError::Archive { path: name.to_string(), what })?
                .to_vec()
                .into(),
            Sniffed::Unsupported(what) => return Err(LoadError::Unsupported { path: name.to_string(), what }),
        };
    }
    let text = &text[..];
    let (structure, format, warnings) = match family {
        Family::Gro => {
            let (s, w) = gro::parse(name, &String::from_utf8_lossy(text))?;
            (s, Format::Gro, w)
        }
        Family::PdbOrMmcif if looks_like_mmcif(text) => {
            let (s, w) = mmcif::parse(name, text)?;
            (s, Format::Mmcif, w)
        }
        Family::PdbOrMmcif => {
            let (s, w) = pdb::parse(name, text)?;
            (s, Format::Pdb, w)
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
    let stem = compression::strip_extension(&lower);
    let extension = Path::new(stem).extension().and_then(|e| e.to_str()).unwrap_or("");
    match extension {
        "pdb" | "ent" | "pdb1" | "cif" | "mmcif" | "pdbx" => Ok(Family::PdbOrMmcif),
        "gro" => Ok(Family::Gro),
        _ => Err(LoadError::UnknownFormat { path: name.to_string(), extension: extension.to_string() }),
    }
}

/// mmCIF files start with a `data_` block (after comments); PDB files never have one.
fn looks_like_mmcif(text: &[u8]) -> bool {
    text.split(|&b| b == b'\n')
        .map(<[u8]>::trim_ascii_start)
        .find(|l| !l.is_empty() && !l.starts_with(b"#"))
        .is_some_and(|l| l.starts_with(b"data_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extension_picks_the_family_and_content_the_dialect() {
        assert!(matches!(family_from_name("a.PDB.gz"), Ok(Family::PdbOrMmcif)));
        assert!(matches!(family_from_name("a.gro.zst"), Ok(Family::Gro)));
        assert!(matches!(family_from_name("a.cif.bz2"), Ok(Family::PdbOrMmcif)));
        assert!(matches!(family_from_name("a.gro"), Ok(Family::Gro)));
        let err = family_from_name("x/a.xyz").err().unwrap().to_string();
        assert!(err.contains("x/a.xyz") && err.contains("\"xyz\""), "{err}");
        assert!(looks_like_mmcif(b"# comment\n\ndata_4X8U\n"));
        assert!(!looks_like_mmcif(b"REMARK data_\nATOM"));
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

    /// 1 GiB of blanks in 1 MiB gzip members (about 1 MB on disk): refused after 32 MiB.
    #[test]
    fn a_gzip_bomb_is_refused_early() {
        use std::io::Write;
        let mut member = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        member.write_all(&vec![b' '; 1 << 20]).unwrap();
        let member = member.finish().unwrap();
        let bomb = member.repeat(1024);
        let started = std::time::Instant::now();
        let err = load_bytes("bomb.pdb.gz", &bomb).unwrap_err();
        assert!(
            matches!(&err, LoadError::Decompress { source: compression::DecompressError::Bomb { inflated, .. }, .. } if *inflated < 40 << 20),
            "{err}"
        );
        assert!(err.to_string().starts_with("bomb.pdb.gz: "), "{err}");
        assert!(started.elapsed().as_secs_f32() < 2.0);
    }

    #[test]
    fn archives_molfocus_does_not_read_are_named() {
        let err = load_bytes("x.pdb", b"PK\x03\x04\x14\x00 rest of a zip").unwrap_err().to_string();
        assert!(err.starts_with("x.pdb: ") && err.contains("zip archive"), "{err}");
        let err = load_bytes("x.pdb.bz2", b"BZh9 truncated").unwrap_err().to_string();
        assert!(err.starts_with("x.pdb.bz2: ") && err.contains("bzip2"), "{err}");
    }

    #[test]
    fn a_file_without_atoms_is_an_error() {
        let err = load_bytes("empty.pdb", b"REMARK 1\nEND\n").unwrap_err();
        assert!(matches!(err, LoadError::Empty { .. }), "{err}");
    }
}
