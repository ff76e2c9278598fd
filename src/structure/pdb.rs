//! PDB reader of our own: fixed columns, as gemmi, VMD's plugins and Mol* read them, with the
//! tolerance that files written in the wild need.
//!
//! What writers do that the format's text does not foresee, and how it is read here:
//! - more than 99,999 atoms or 9,999 residues: hybrid-36 fields (gemmi, OpenMM, CHARMM-GUI),
//!   `*****` serials (VMD), or numbers written modulo 100,000 / 10,000 (MDAnalysis, mdtraj,
//!   GROMACS); wrapped residue numbers are unwrapped so that every residue stays distinct;
//! - no element column (CHARMM, NAMD, GROMACS): the element is inferred from the names;
//! - segment identifiers (columns 73-76) and blank chains (CHARMM, NAMD): chains are split
//!   where the chain or the segment changes, and after `TER`;
//! - four-letter residue names (CHARMM's `TIP3`) reaching into column 21;
//! - CRLF line ends, tabs (a line with tabs is read by its words), missing `END`/`ENDMDL`;
//! - alternate locations: the first of each residue is kept, and the others are skipped with
//!   one warning;
//! - `CRYST1` is the periodic box; cryo-EM's `1.000 1.000 1.000` placeholder is no box;
//! - records molfocus does not use (`REMARK`s without numbers, `ANISOU`, ...) are ignored.
//!
//! An atom record that cannot be read is skipped with a warning naming its line; only a file
//! with no readable atom is refused. Only the first model is read; the others are counted.

use super::records::{Assembler, AtomRecord, Skipped, check_position};
use super::secondary::{self, SecondaryRecord, SecondaryStructure};
use super::{Element, LoadError, Structure, UnitCell, hybrid36};
use glam::Vec3;

/// Bytes of the shortest atom record that holds coordinates (columns 1-54).
const MIN_ATOM_RECORD: usize = 54;

pub(super) fn parse(path: &str, text: &[u8]) -> Result<(Structure, Vec<String>), LoadError> {
    // Each atom record is at least a coordinate line long: a bound the file has shown.
    let mut atoms = Assembler::new(text.len() / (MIN_ATOM_RECORD + 1));
    let mut skipped = Skipped::default();
    let mut serials = Serials::default();
    let mut numbers = ResidueNumbers::default();
    let mut conects: Vec<(usize, &[u8])> = Vec::new();
    let mut secondary_records = Vec::new();
    let mut unreadable_secondary = Vec::new();
    let mut model_count = 0usize;
    let mut first_model_done = false;
    let mut cell = None;
    for (index, line) in text.split(|&b| b == b'\n').enumerate() {
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let number = index + 1;
        if record_is(line, b"MODEL") {
            model_count += 1;
            first_model_done |= atoms.atom_count() > 0;
            continue;
        }
        if record_is(line, b"HELIX ") || record_is(line, b"SHEET ") {
            match secondary_record(line, number) {
                Some(record) => secondary_records.push(record),
                None => unreadable_secondary.push(number.to_string()),
            }
            continue;
        }
        if first_model_done {
            continue;
        }
        if is_atom_record(line) {
            match read_atom(line, &mut numbers) {
                Ok(mut atom) => {
                    let serial = serials.next(line.get(6..11).unwrap_or(b""));
                    atom.serial = i32::try_from(serial).ok();
                    if atoms.push(number, &atom) {
                        serials.record(serial, atoms.atom_count() as u32 - 1);
                    }
                }
                Err(reason) => skipped.add(number, reason),
            }
        } else if record_is(line, b"TER") {
            atoms.end_chain();
            numbers.reset();
        } else if record_is(line, b"ENDMDL") {
            first_model_done |= atoms.atom_count() > 0;
        } else if record_is(line, b"CONECT") {
            conects.push((number, line));
        } else if record_is(line, b"CRYST1") && cell.is_none() {
            cell = Some(cryst1(line));
        } else if line == b"END" || record_is(line, b"END ") {
            break;
        }
    }
    if atoms.atom_count() == 0 {
        return Err(match skipped.reasons().next() {
            Some((reason, line)) => LoadError::Line {
                path: path.to_string(),
                line,
                message: format!("no readable atom record in the file; the first one fails: {reason}"),
            },
            None => LoadError::Empty { path: path.to_string() },
        });
    }
    let mut warnings = Vec::new();
    if serials.starred > 0 {
        warnings.push(format!(
            "{} atom serial(s) are not numbers (`*****`, as VMD writes past 99,999); they were counted on from the one before",
            serials.starred
        ));
    }
    skipped.into_warnings(&mut warnings);
    let bonds = serials.bonds(&conects, &mut warnings);
    if !unreadable_secondary.is_empty() {
        warnings.push(format!(
            "{} HELIX/SHEET record(s) could not be read and were ignored (line {})",
            unreadable_secondary.len(),
            unreadable_secondary.join(", ")
        ));
    }
    let mut structure = atoms.finish(model_count.max(1), &mut warnings);
    structure.bonds = bonds;
    structure.cell = cell.flatten();
    structure.secondary = secondary::assign(&structure, &secondary_records, &mut warnings);
    Ok((structure, warnings))
}

/// The box a `CRYST1` record states: lengths a, b, c in columns 7-15, 16-24, 25-33 (Å), angles
/// alpha, beta, gamma in 34-40, 41-47, 48-54 (degrees); `None` for a placeholder or a record
/// that cannot be read.
pub(crate) fn cryst1(line: &[u8]) -> Option<UnitCell> {
    let field = |from: usize, to: usize| line.get(from..to.min(line.len())).and_then(float).map(f64::from);
    let lengths = [field(6, 15)?, field(15, 24)?, field(24, 33)?];
    let angles = [field(33, 40)?, field(40, 47)?, field(47, 54)?];
    UnitCell::from_lengths_angles(lengths, angles)
}

/// A `HELIX` or `SHEET` record: its chain and first and last residues by their columns
/// (HELIX 20, 22-26, 32, 34-38 and its class in 39-40; SHEET 22, 23-27, 33, 34-38).
fn secondary_record(line: &[u8], number: usize) -> Option<SecondaryRecord> {
    let text = std::str::from_utf8(line).ok()?;
    let helix = text.starts_with("HELIX");
    let (chain, first, last) = if helix { (19, 21, 33) } else { (21, 22, 33) };
    let residue = |at: usize| {
        let number = hybrid36::decode(line.get(at..at + 4)?, 4)?;
        let code = line.get(at + 4).filter(|c| c.is_ascii_alphanumeric()).map(|&c| c as char);
        Some((i32::try_from(number).ok()?, code))
    };
    let kind = if helix {
        secondary::helix_class(text.get(38..40).and_then(|c| c.trim().parse().ok()).unwrap_or(1))
    } else {
        SecondaryStructure::Strand
    };
    Some(SecondaryRecord {
        line: number,
        kind,
        chain: text.get(chain..chain + 1)?.trim().to_string(),
        first: residue(first)?,
        last: residue(last)?,
    })
}

/// `ATOM  ` (or `ATOM` and a tab) and `HETATM` records.
pub(crate) fn is_atom_record(line: &[u8]) -> bool {
    record_is(line, b"HETATM") || (record_is(line, b"ATOM") && matches!(line.get(4), Some(b' ' | b'\t')))
}

/// `line.starts_with(name)` for a record name known at compile time, compared as an array
/// (inlined, where a slice comparison calls `memcmp` on every line).
fn record_is<const N: usize>(line: &[u8], name: &[u8; N]) -> bool {
    line.first_chunk::<N>() == Some(name)
}

/// Reads an `ATOM`/`HETATM` record by its columns, or by its words where it holds tabs or its
/// columns do not hold numbers.
fn read_atom<'a>(line: &'a [u8], numbers: &mut ResidueNumbers) -> Result<AtomRecord<'a>, &'static str> {
    let fixed = if line.contains(&b'\t') { Err("tabs in the record") } else { read_columns(line, numbers) };
    fixed.or_else(|reason| read_words(line, numbers).ok_or(reason))
}

fn column(line: &[u8], from: usize, to: usize) -> &[u8] {
    line.get(from..to.min(line.len())).unwrap_or(b"")
}

/// A field of an ASCII record as trimmed text.
fn text(line: &str, from: usize, to: usize) -> &str {
    line.get(from..to.min(line.len())).unwrap_or("").trim_ascii()
}

/// A decimal field as PDB writers print it (`%8.3f`), parsed from its bytes: the digits as an
/// integer over a power of ten, exact in f64 and so correctly rounded to f32 but in the rare
/// case where rounding twice differs from rounding once (about one value in 2^29). Anything
/// else (exponents, long mantissas) goes to the standard parser.
pub(crate) fn float(field: &[u8]) -> Option<f32> {
    let field = field.trim_ascii();
    let (negative, digits) = match field.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, field),
    };
    let (mut mantissa, mut decimals, mut seen_point, mut count) = (0u64, 0i32, false, 0);
    for &b in digits {
        match b {
            b'0'..=b'9' if count < 15 => {
                mantissa = mantissa * 10 + (b - b'0') as u64;
                count += 1;
                decimals += seen_point as i32;
            }
            b'.' if !seen_point => seen_point = true,
            _ => return std::str::from_utf8(field).ok()?.parse().ok(),
        }
    }
    if count == 0 {
        return None;
    }
    let value = mantissa as f64 / POWERS_OF_TEN[decimals as usize];
    Some(if negative { -value } else { value } as f32)
}

const POWERS_OF_TEN: [f64; 16] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];

fn read_columns<'a>(bytes: &'a [u8], numbers: &mut ResidueNumbers) -> Result<AtomRecord<'a>, &'static str> {
    let line = std::str::from_utf8(bytes).ok().filter(|l| l.is_ascii()).ok_or("non-ASCII characters in the record")?;
    if line.len() < MIN_ATOM_RECORD {
        return Err("the record ends before its coordinates (columns 31-54)");
    }
    let coordinate = |from| float(&bytes[from..from + 8]).ok_or("unreadable coordinates (columns 31-54)");
    let position = check_position(Vec3::new(coordinate(30)?, coordinate(38)?, coordinate(46)?))?;
    let residue_number = hybrid36::decode(&bytes[22..26], 4).ok_or("unreadable residue number (columns 23-26)")?;
    let name = text(line, 12, 16);
    if name.is_empty() {
        return Err("no atom name (columns 13-16)");
    }
    let alt_loc = bytes[16];
    let insertion_code = bytes[26];
    let residue_name = text(line, 17, 21);
    let (chain, segment) = (text(line, 21, 22), text(line, 72, 76));
    Ok(AtomRecord {
        name,
        alt_loc: (alt_loc != b' ').then_some(alt_loc),
        residue_name: if residue_name.is_empty() { "UNK" } else { residue_name },
        residue_number: numbers.unwrap(residue_number, chain, segment),
        insertion_code: (insertion_code != b' ').then_some(insertion_code as char),
        chain,
        segment,
        position,
        b_factor: float(column(bytes, 60, 66)).filter(|b| b.is_finite()).unwrap_or(0.0),
        occupancy: float(column(bytes, 54, 60)).filter(|o| o.is_finite()).unwrap_or(1.0),
        serial: None,
        element: element(text(line, 76, 78)),
        hetero: line.starts_with("HETATM"),
    })
}

/// The element column, when it names one (some writers put charges or junk there).
fn element(symbol: &str) -> Option<Element> {
    (symbol.bytes().all(|b| b.is_ascii_alphabetic())).then(|| Element::from_symbol(symbol)).flatten()
}

/// A record read by whitespace-separated words: `ATOM serial name resname [chain] resseq[icode]
/// x y z [occupancy [b [segment] [element]]]`; the coordinates are the first three numbers with
/// a decimal point.
fn read_words<'a>(line: &'a [u8], numbers: &mut ResidueNumbers) -> Option<AtomRecord<'a>> {
    let line = std::str::from_utf8(line).ok()?;
    let words: Vec<&str> = line.split_ascii_whitespace().collect();
    let is_coordinate = |w: &&str| w.contains('.') && w.parse::<f32>().is_ok();
    let x = (1..words.len().saturating_sub(2)).find(|&i| words[i..i + 3].iter().all(is_coordinate))?;
    let (record, serial_glued) = words[0].split_at(words[0].len().min(6));
    let mut head: Vec<&str> = words[1..x].to_vec();
    if serial_glued.is_empty() && !head.is_empty() {
        head.remove(0);
    }
    let (name, residue_name, chain, sequence) = match head.as_slice() {
        [name, residue, chain, sequence] => (*name, *residue, *chain, *sequence),
        [name, residue, sequence] => (*name, *residue, "", *sequence),
        _ => return None,
    };
    let digits = sequence.trim_end_matches(|c: char| c.is_ascii_alphabetic());
    let insertion_code = sequence[digits.len()..].chars().next();
    let residue_number = hybrid36::decode(digits.as_bytes(), 4)?;
    let coordinate = |i: usize| words[i].parse::<f32>().ok();
    let position = check_position(Vec3::new(coordinate(x)?, coordinate(x + 1)?, coordinate(x + 2)?)).ok()?;
    let tail = &words[x + 3..];
    Some(AtomRecord {
        name,
        alt_loc: None,
        residue_name,
        residue_number: numbers.unwrap(residue_number, chain, ""),
        insertion_code,
        chain,
        segment: "",
        position,
        b_factor: tail.get(1).and_then(|b| b.parse::<f32>().ok()).filter(|b| b.is_finite()).unwrap_or(0.0),
        occupancy: tail.first().and_then(|o| o.parse::<f32>().ok()).filter(|o| o.is_finite()).unwrap_or(1.0),
        serial: None,
        element: tail.get(2..).and_then(|rest| rest.last()).and_then(|e| element(e)),
        hetero: record.starts_with("HETATM"),
    })
}

/// Residue numbers written modulo 10,000 (mdtraj, MDAnalysis): a drop from the top of the
/// range to its bottom inside one chain is a wrap, and later numbers get 10,000 added.
#[derive(Default)]
struct ResidueNumbers {
    previous: Option<i64>,
    offset: i64,
    /// The chain and segment the numbers count in (their first eight bytes: PDB's fields
    /// are one and four).
    chain: (u64, u64),
}

fn packed(text: &str) -> u64 {
    let mut bytes = [0u8; 8];
    let n = text.len().min(8);
    bytes[..n].copy_from_slice(&text.as_bytes()[..n]);
    u64::from_le_bytes(bytes)
}

impl ResidueNumbers {
    fn unwrap(&mut self, raw: i64, chain: &str, segment: &str) -> i32 {
        let key = (packed(chain), packed(segment));
        if self.chain != key {
            self.reset();
            self.chain = key;
        }
        if self.previous.is_some_and(|previous| previous >= 9000 && raw < 1000 && raw < previous) {
            self.offset += 10_000;
        }
        self.previous = Some(raw);
        (raw + self.offset).clamp(i32::MIN as i64, i32::MAX as i64) as i32
    }

    fn reset(&mut self) {
        *self = Self::default();
    }
}

/// Atom serials as written, for resolving CONECT records: hybrid-36, or counted on from the
/// previous atom where a writer starred them. Files that wrap serials modulo 100,000 repeat
/// them; a CONECT field then names the first atom with that serial (writers put CONECT
/// records for ligands, which come before the solvent that makes a file that long).
#[derive(Default)]
struct Serials {
    /// (serial, atom index) of every kept atom.
    known: Vec<(i64, u32)>,
    previous: Option<i64>,
    starred: usize,
}

impl Serials {
    fn next(&mut self, field: &[u8]) -> i64 {
        let serial = hybrid36::decode(field, 5).unwrap_or_else(|| {
            self.starred += 1;
            self.previous.map_or(1, |p| p + 1)
        });
        self.previous = Some(serial);
        serial
    }

    fn record(&mut self, serial: i64, atom: u32) {
        self.known.push((serial, atom));
    }

    /// The bonds CONECT records state between atoms the file has (each pair once), and one
    /// warning for records naming atoms it does not have.
    fn bonds(mut self, conects: &[(usize, &[u8])], warnings: &mut Vec<String>) -> Vec<[u32; 2]> {
        if conects.is_empty() {
            return Vec::new();
        }
        self.known.sort_unstable();
        let find = |serial: i64| {
            let first = self.known.partition_point(|&(s, _)| s < serial);
            self.known.get(first).filter(|&&(s, _)| s == serial).map(|&(_, atom)| atom)
        };
        let mut bonds = Vec::new();
        let mut broken: Option<(usize, usize)> = None;
        for &(number, line) in conects {
            let fields = (6..31).step_by(5).map(|start| column(line, start, start + 5));
            let mut serials = fields.filter(|f| !f.trim_ascii().is_empty()).map(|f| hybrid36::decode(f, 5));
            let Some(from) = serials.next().flatten().and_then(find) else {
                broken.get_or_insert((number, 0)).1 += 1;
                continue;
            };
            for to in serials {
                match to.and_then(find) {
                    Some(to) if to != from => bonds.push([from.min(to), from.max(to)]),
                    Some(_) => {}
                    None => broken.get_or_insert((number, 0)).1 += 1,
                }
            }
        }
        if let Some((first, count)) = broken {
            warnings.push(format!(
                "{count} CONECT field(s) name atoms the file does not have (first on line {first}); those bonds are left out"
            ));
        }
        bonds.sort_unstable();
        bonds.dedup();
        bonds
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> (Structure, Vec<String>) {
        parse("t.pdb", text.as_bytes()).unwrap()
    }

    const ALA: &str = "ATOM      1  CA  ALA A   1       1.000   2.000   3.000  1.00 20.00           C\n";

    #[test]
    fn fixed_columns() {
        let (s, warnings) = read(ALA);
        assert!(warnings.is_empty(), "{warnings:?}");
        let a = &s.atoms[0];
        assert_eq!(
            (a.name.as_str(), a.element, a.position, a.b_factor),
            ("CA", Element::C, Vec3::new(1.0, 2.0, 3.0), 20.0)
        );
        assert_eq!(s.chains[0].id, "A");
        assert_eq!((s.residues[0].name.as_str(), s.residues[0].number), ("ALA", 1));
    }

    #[test]
    fn helix_and_sheet_records_give_residues_their_secondary_structure() {
        let atom = |serial: usize, residue: usize, code: char| {
            format!(
                "ATOM  {serial:>5}  CA  ALA A{residue:>4}{code}      1.000   2.000   3.000  0.50 20.00           C\n"
            )
        };
        let mut text = String::new();
        text.push_str("HELIX    1   1 ALA A    2  ALA A    3  5                                   2\n");
        text.push_str("SHEET    1   A 2 ALA A   4A ALA A   5  0\n");
        text.push_str("HELIX    2   2 ALA B    1  ALA B    9  1                                   9\n");
        for (k, (residue, code)) in [(1, ' '), (2, ' '), (3, ' '), (4, 'A'), (5, ' '), (6, ' ')].into_iter().enumerate()
        {
            text.push_str(&atom(k + 1, residue, code));
        }
        let (s, warnings) = read(&text);
        let letters: String = s.secondary.as_ref().unwrap().iter().map(|ss| ss.letter()).collect();
        assert_eq!(letters, "-GGEE-");
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("line 3"), "the record naming chain B, which the file lacks: {warnings:?}");
        assert_eq!((s.atoms[0].occupancy, s.atoms[3].serial, s.atoms[3].alt_loc), (0.5, 4, None));
        assert!(read(ALA).0.secondary.is_none(), "no records, no secondary structure");
    }

    #[test]
    fn md_records_segments_and_cryo_em_cells() {
        let text = "CRYST1    1.000    1.000    1.000  90.00  90.00  90.00 P 1\r\nREMARK\r\n\
ATOM      1 N    MET     1     -11.921  26.307  10.410  1.00 38.38      PROA\r\n\
ATOM      2 OH2  TIP3    2       0.000   0.000   0.000  1.00  0.00      SOLV\r\n";
        let (s, warnings) = read(text);
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!(s.atoms[0].element, Element::N);
        assert_eq!(s.atoms[1].element, Element::O);
        assert_eq!(s.residues[1].name.as_str(), "TIP3");
        let segments: Vec<(&str, &str)> = s.chains.iter().map(|c| (c.id.as_str(), c.segment.as_str())).collect();
        assert_eq!(segments, [("", "PROA"), ("", "SOLV")]);
    }

    #[test]
    fn hybrid_36_wrapped_and_starred_numbers() {
        let record = |serial: &str, residue: &str| {
            format!("ATOM  {serial:>5}  OW  SOL  {residue:>4}       0.000   0.000   0.000  1.00  0.00           O\n")
        };
        let hybrid = [record("99999", "9999"), record("A0000", "A000"), record("A0001", "A001")].concat();
        let (s, _) = read(&format!("{hybrid}CONECT99999A0000\nCONECTA0001A0000\n"));
        let numbers: Vec<i32> = s.residues.iter().map(|r| r.number).collect();
        assert_eq!(numbers, [9999, 10_000, 10_001]);
        assert_eq!(s.bonds, [[0, 1], [1, 2]]);
        let wrapped = [record("99999", "9998"), record("0", "9999"), record("1", "0"), record("2", "1")].concat();
        let (s, _) = read(&format!("{wrapped}CONECT    0    1\n"));
        let numbers: Vec<i32> = s.residues.iter().map(|r| r.number).collect();
        assert_eq!(numbers, [9998, 9999, 10_000, 10_001]);
        assert_eq!(s.bonds, [[1, 2]], "a repeated serial names its first atom");
        let (s, warnings) = read(&[record("99999", "1"), record("*****", "2")].concat());
        assert_eq!(s.atoms.len(), 2);
        assert!(warnings[0].contains("*****"), "{warnings:?}");
    }

    #[test]
    fn alternate_locations_keep_the_first() {
        let text = "ATOM      1  CA AALA A   1       1.000   2.000   3.000  0.60 20.00           C\n\
ATOM      2  CA BALA A   1       1.500   2.000   3.000  0.40 20.00           C\n\
ATOM      3  CB AALA A   1       1.000   3.000   3.000  0.60 20.00           C\n";
        let (s, warnings) = read(text);
        assert_eq!(s.atoms.len(), 2);
        assert_eq!(s.atoms[1].name.as_str(), "CB");
        assert!(warnings.iter().any(|w| w.contains("alternate") && w.contains("line 2")), "{warnings:?}");
    }

    #[test]
    fn bad_lines_are_skipped_and_named() {
        let garbage = "ATOM  ***** CA   ALA A9999    1e300   2.000   3.000  1.00 20.00           C\n";
        let (s, warnings) = read(&format!("{ALA}{garbage}{ALA}"));
        assert_eq!(s.atoms.len(), 2);
        assert!(warnings.iter().any(|w| w.contains("line 2")), "{warnings:?}");
        let e = parse("bad.pdb", garbage.as_bytes()).unwrap_err().to_string();
        assert!(e.starts_with("bad.pdb:1: no readable atom"), "{e}");
        assert!(matches!(parse("e.pdb", b"REMARK 1\nEND\n"), Err(LoadError::Empty { .. })));
    }

    #[test]
    fn fixed_point_fields_parse_as_the_standard_parser_does() {
        for field in ["  52.017", " -11.921", "   0.000", "-0.5", "9999.999", "  1.00", "38.38", "+3.25", "7"] {
            assert_eq!(float(field.as_bytes()), field.trim().parse::<f32>().ok(), "{field:?}");
        }
        assert_eq!(float(b"1e3"), Some(1000.0));
        for bad in [&b"   "[..], b"-", b".", b"1.2.3", b"x"] {
            assert_eq!(float(bad), None, "{:?}", std::str::from_utf8(bad));
        }
    }

    #[test]
    fn tabs_and_words() {
        let (s, _) = read("ATOM\t1\tCA\tALA\tA\t7B\t1.5\t2.5\t3.5\t1.00\t9.00\tC\n");
        let (a, r) = (&s.atoms[0], &s.residues[0]);
        assert_eq!(
            (a.name.as_str(), a.position, a.b_factor, a.element),
            ("CA", Vec3::new(1.5, 2.5, 3.5), 9.0, Element::C)
        );
        assert_eq!((r.number, r.insertion_code, s.chains[0].id.as_str()), (7, Some('B'), "A"));
    }

    #[test]
    fn models_after_the_first_are_counted_not_read() {
        let text = format!("MODEL        1\n{ALA}ENDMDL\nMODEL        2\n{ALA}{ALA}ENDMDL\n");
        let (s, _) = read(&text);
        assert_eq!((s.atoms.len(), s.model_count), (1, 2));
        let (s, _) = read(&format!("{ALA}TER\n{ALA}"));
        assert_eq!(s.chains.len(), 2, "TER ends a chain");
    }
}
