//! mmCIF (PDBx) reader of our own: a CIF 1.1 tokenizer (bare words, quoted strings, `;` text
//! fields, comments) that reads the `_atom_site` category, as a loop or as single items, and
//! skips every other category without building it.
//!
//! Names follow what PyMOL, ChimeraX and the PDB's own PDB-format files show: `auth_` atom,
//! residue, sequence and chain identifiers where present, `label_` ones otherwise; the label
//! asym id is kept as the segment. The first model (`pdbx_PDB_model_num`) is read, the others
//! counted. A row that cannot be read is skipped with a warning naming its line. The
//! secondary structure comes from `_struct_conf` (helices) and `_struct_sheet_range` (strands)
//! where they stand before the atoms, as the PDB and gemmi write them; the periodic box from
//! `_cell` (lengths and angles).

use super::records::{Assembler, AtomRecord, Skipped, check_position};
use super::secondary::{self, SecondaryRecord, SecondaryStructure};
use super::{Element, LoadError, Structure, UnitCell};
use glam::Vec3;
use std::collections::HashSet;

pub(super) fn parse(path: &str, text: &[u8]) -> Result<(Structure, Vec<String>), LoadError> {
    let error = |line: usize, message: String| LoadError::Line { path: path.to_string(), line, message };
    let mut tokens = Tokens { text, at: 0, line: 1 };
    let mut tags: Vec<&[u8]> = Vec::new();
    let mut rows: Option<AtomSite> = None;
    // Find `_atom_site` items: a loop whose tags are the category's, or tag-value pairs.
    let mut single: Vec<(&[u8], Token)> = Vec::new();
    let mut secondary_records = Vec::new();
    // Categories of one row are written as tag-value pairs rather than loops.
    let mut secondary_items: Vec<(SecondaryLoop, &[u8], Token)> = Vec::new();
    // `_cell.length_a` .. `_cell.angle_gamma`, as the six numbers CRYST1 holds.
    let mut cell = [None::<f64>; 6];
    while let Some(token) = tokens.next().map_err(|(line, m)| error(line, m))? {
        match token.kind {
            Kind::Loop => {
                tags.clear();
                while let Some(tag) = tokens.peek_tag() {
                    tags.push(tag);
                }
                if tags.first().is_some_and(|t| is_atom_site(t)) {
                    rows = Some(AtomSite::new(&tags));
                    break;
                }
                if let Some(kind) = tags.first().and_then(|t| SecondaryLoop::of(t)) {
                    let table = loop_rows(&mut tokens, tags.len()).map_err(|(line, m)| error(line, m))?;
                    secondary_records.extend(table.iter().filter_map(|row| kind.record(&tags, row)));
                }
            }
            Kind::Tag if SecondaryLoop::of(token.text).is_some() => {
                let value = tokens.next().map_err(|(line, m)| error(line, m))?.filter(|v| v.kind == Kind::Value);
                if let (Some(kind), Some(value)) = (SecondaryLoop::of(token.text), value) {
                    secondary_items.push((kind, token.text, value));
                }
            }
            Kind::Tag if cell_item(token.text).is_some() => {
                let value = tokens.next().map_err(|(line, m)| error(line, m))?.filter(|v| v.kind == Kind::Value);
                if let (Some(k), Some(number)) = (cell_item(token.text), value.and_then(|v| v.value()?.parse().ok())) {
                    cell[k] = Some(number);
                }
            }
            Kind::Tag if is_atom_site(token.text) => {
                let value = tokens
                    .next()
                    .map_err(|(line, m)| error(line, m))?
                    .filter(|v| v.kind == Kind::Value)
                    .ok_or_else(|| error(token.line, "a tag without a value".into()))?;
                single.push((token.text, value));
            }
            _ => {}
        }
    }
    let mut atoms = Assembler::new(text.len() / 80);
    let mut skipped = Skipped::default();
    let mut models = Models::default();
    let mut warnings = Vec::new();
    if let Some(site) = rows {
        let mut row: Vec<Token> = Vec::with_capacity(site.width);
        loop {
            row.clear();
            while row.len() < site.width {
                match tokens.next().map_err(|(line, m)| error(line, m))? {
                    Some(t) if t.kind == Kind::Value => row.push(t),
                    _ => break,
                }
            }
            if row.is_empty() {
                break;
            }
            let line = row[0].line;
            if row.len() < site.width {
                skipped.add(line, "the last row of the atom_site loop is cut short");
                break;
            }
            site.push(&row, line, &mut atoms, &mut models, &mut skipped);
        }
    } else if !single.is_empty() {
        let tags: Vec<&[u8]> = single.iter().map(|(t, _)| *t).collect();
        let row: Vec<Token> = single.iter().map(|(_, v)| *v).collect();
        AtomSite::new(&tags).push(&row, row[0].line, &mut atoms, &mut models, &mut skipped);
    }
    if atoms.atom_count() == 0 {
        return Err(match skipped.reasons().next() {
            Some((reason, line)) => {
                error(line, format!("no readable atom in the atom_site category; the first row fails: {reason}"))
            }
            None => LoadError::Empty { path: path.to_string() },
        });
    }
    skipped.into_warnings(&mut warnings);
    for kind in [SecondaryLoop::Conf, SecondaryLoop::SheetRange] {
        let items: Vec<&(SecondaryLoop, &[u8], Token)> =
            secondary_items.iter().filter(|(k, _, _)| *k == kind).collect();
        let tags: Vec<&[u8]> = items.iter().map(|(_, t, _)| *t).collect();
        let row: Vec<Token> = items.iter().map(|(_, _, v)| *v).collect();
        secondary_records.extend(kind.record(&tags, &row));
    }
    let mut structure = atoms.finish(models.count(), &mut warnings);
    structure.secondary = secondary::assign(&structure, &secondary_records, &mut warnings);
    if let [Some(a), Some(b), Some(c), Some(alpha), Some(beta), Some(gamma)] = cell {
        structure.cell = UnitCell::from_lengths_angles([a, b, c], [alpha, beta, gamma]);
    }
    Ok((structure, warnings))
}

/// Which of the six `_cell` numbers a tag names (lengths a, b, c, then angles alpha, beta, gamma).
fn cell_item(tag: &[u8]) -> Option<usize> {
    const ITEMS: [&[u8]; 6] = [b"length_a", b"length_b", b"length_c", b"angle_alpha", b"angle_beta", b"angle_gamma"];
    let item = tag.get(..6).filter(|p| p.eq_ignore_ascii_case(b"_cell.")).map(|_| &tag[6..])?;
    ITEMS.iter().position(|name| item.eq_ignore_ascii_case(name))
}

/// The rows of a loop of `width` tags, up to the first token that is no value (left unread).
fn loop_rows<'a>(tokens: &mut Tokens<'a>, width: usize) -> Result<Vec<Vec<Token<'a>>>, (usize, String)> {
    let mut values = Vec::new();
    loop {
        let (at, line) = (tokens.at, tokens.line);
        match tokens.next()? {
            Some(t) if t.kind == Kind::Value => values.push(t),
            _ => {
                (tokens.at, tokens.line) = (at, line);
                break;
            }
        }
    }
    Ok(values.chunks_exact(width.max(1)).map(<[Token]>::to_vec).collect())
}

/// The two categories that state secondary structure.
#[derive(Clone, Copy, PartialEq, Eq)]
enum SecondaryLoop {
    /// `_struct_conf`: helices (and turns, which are left to DSSP's reading).
    Conf,
    /// `_struct_sheet_range`: strands.
    SheetRange,
}

impl SecondaryLoop {
    fn of(tag: &[u8]) -> Option<SecondaryLoop> {
        let lower = tag.to_ascii_lowercase();
        if lower.starts_with(b"_struct_conf.") {
            Some(SecondaryLoop::Conf)
        } else if lower.starts_with(b"_struct_sheet_range.") {
            Some(SecondaryLoop::SheetRange)
        } else {
            None
        }
    }

    /// A row as a run of residues (by the `auth_` chain and number, as the atoms are read).
    fn record(self, tags: &[&[u8]], row: &[Token]) -> Option<SecondaryRecord> {
        let field = |name: &str| {
            let column = tags.iter().position(|t| {
                t.split(|&c| c == b'.').nth(1).is_some_and(|n| n.eq_ignore_ascii_case(name.as_bytes()))
            })?;
            row[column].value()
        };
        let kind = match self {
            SecondaryLoop::SheetRange => SecondaryStructure::Strand,
            SecondaryLoop::Conf => {
                let conf = field("conf_type_id")?.to_ascii_uppercase();
                if !conf.starts_with("HELX") {
                    return None;
                }
                match field("pdbx_PDB_helix_class").and_then(|c| c.parse().ok()) {
                    Some(class) => secondary::helix_class(class),
                    None if conf.contains("3T") => SecondaryStructure::Helix310,
                    None if conf.contains("PI") => SecondaryStructure::PiHelix,
                    None => SecondaryStructure::AlphaHelix,
                }
            }
        };
        let residue = |end: &str| {
            let number = field(&format!("{end}_auth_seq_id")).or_else(|| field(&format!("{end}_label_seq_id")))?;
            let code = field(&format!("pdbx_{end}_PDB_ins_code")).and_then(|c| c.chars().next());
            Some((number.parse().ok()?, code))
        };
        let chain = field("beg_auth_asym_id").or_else(|| field("beg_label_asym_id"))?;
        Some(SecondaryRecord {
            line: row.first()?.line,
            kind,
            chain: chain.to_string(),
            first: residue("beg")?,
            last: residue("end")?,
        })
    }
}

fn is_atom_site(tag: &[u8]) -> bool {
    tag.len() > 11 && tag[..11].eq_ignore_ascii_case(b"_atom_site.")
}

/// Which column of the loop holds each item molfocus reads.
struct AtomSite {
    width: usize,
    group: Option<usize>,
    symbol: Option<usize>,
    atom: Option<usize>,
    alt: Option<usize>,
    residue: Option<usize>,
    chain: Option<usize>,
    segment: Option<usize>,
    sequence: Option<usize>,
    insertion: Option<usize>,
    xyz: [Option<usize>; 3],
    b: Option<usize>,
    occupancy: Option<usize>,
    serial: Option<usize>,
    model: Option<usize>,
}

impl AtomSite {
    fn new(tags: &[&[u8]]) -> Self {
        let find =
            |name: &str| tags.iter().position(|t| is_atom_site(t) && t[11..].eq_ignore_ascii_case(name.as_bytes()));
        let either = |auth: &str, label: &str| find(auth).or_else(|| find(label));
        Self {
            width: tags.len(),
            group: find("group_PDB"),
            symbol: find("type_symbol"),
            atom: either("auth_atom_id", "label_atom_id"),
            alt: find("label_alt_id"),
            residue: either("auth_comp_id", "label_comp_id"),
            chain: either("auth_asym_id", "label_asym_id"),
            segment: find("label_asym_id"),
            sequence: either("auth_seq_id", "label_seq_id"),
            insertion: find("pdbx_PDB_ins_code"),
            xyz: [find("Cartn_x"), find("Cartn_y"), find("Cartn_z")],
            b: find("B_iso_or_equiv"),
            occupancy: find("occupancy"),
            serial: find("id"),
            model: find("pdbx_PDB_model_num"),
        }
    }

    fn push(&self, row: &[Token], line: usize, atoms: &mut Assembler, models: &mut Models, skipped: &mut Skipped) {
        let text = |column: Option<usize>| column.and_then(|c| row[c].value()).unwrap_or("");
        if !models.is_first(text(self.model)) {
            return;
        }
        match self.record(&text) {
            Ok(atom) => {
                atoms.push(line, &atom);
            }
            Err(reason) => skipped.add(line, reason),
        }
    }

    fn record<'a>(&self, text: &impl Fn(Option<usize>) -> &'a str) -> Result<AtomRecord<'a>, &'static str> {
        // A row the dictionary does not allow (group_PDB is ATOM or HETATM, where a file has it).
        let group = text(self.group);
        if self.group.is_some() && !(group.eq_ignore_ascii_case("ATOM") || group.eq_ignore_ascii_case("HETATM")) {
            return Err("group_PDB is neither ATOM nor HETATM");
        }
        let mut xyz = [0.0f32; 3];
        for (value, column) in xyz.iter_mut().zip(self.xyz) {
            *value = text(column).parse().map_err(|_| "unreadable coordinates (Cartn_x, _y, _z)")?;
        }
        let position = check_position(Vec3::from_array(xyz))?;
        let name = text(self.atom);
        if name.is_empty() {
            return Err("no atom name (auth_atom_id, label_atom_id)");
        }
        let sequence = text(self.sequence);
        let residue_number = if sequence.is_empty() {
            0
        } else {
            sequence.parse().map_err(|_| "unreadable residue number (auth_seq_id)")?
        };
        let alt = text(self.alt);
        let residue = text(self.residue);
        Ok(AtomRecord {
            name,
            alt_loc: alt.bytes().next(),
            residue_name: if residue.is_empty() { "UNK" } else { residue },
            residue_number,
            insertion_code: text(self.insertion).chars().next(),
            chain: text(self.chain),
            segment: text(self.segment),
            position,
            b_factor: text(self.b).parse::<f32>().ok().filter(|b| b.is_finite()).unwrap_or(0.0),
            occupancy: text(self.occupancy).parse::<f32>().ok().filter(|o| o.is_finite()).unwrap_or(1.0),
            serial: text(self.serial).parse().ok(),
            element: Element::from_symbol(text(self.symbol)),
            hetero: group.eq_ignore_ascii_case("HETATM"),
        })
    }
}

/// The model numbers the rows name: the first one is read, the others are counted.
#[derive(Default)]
struct Models {
    first: Option<String>,
    seen: HashSet<String>,
}

impl Models {
    fn is_first(&mut self, model: &str) -> bool {
        let first = self.first.get_or_insert_with(|| model.to_string());
        if first != model && !self.seen.contains(model) {
            self.seen.insert(model.to_string());
        }
        first == model
    }

    fn count(&self) -> usize {
        self.seen.len() + 1
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Data,
    Loop,
    Tag,
    Value,
}

#[derive(Clone, Copy, Debug)]
struct Token<'a> {
    kind: Kind,
    text: &'a [u8],
    line: usize,
    /// A quoted or text-field value: `?` and `.` in it are text, not "unknown".
    quoted: bool,
}

impl<'a> Token<'a> {
    /// The value as text; `None` for CIF's unknown (`?`) and inapplicable (`.`).
    fn value(&self) -> Option<&'a str> {
        if !self.quoted && (self.text == b"?" || self.text == b".") {
            return None;
        }
        std::str::from_utf8(self.text).ok()
    }
}

struct Tokens<'a> {
    text: &'a [u8],
    at: usize,
    line: usize,
}

impl<'a> Tokens<'a> {
    fn skip_blanks_and_comments(&mut self) {
        while let Some(&c) = self.text.get(self.at) {
            match c {
                b'\n' => {
                    self.line += 1;
                    self.at += 1;
                }
                // Every blank that ends a bare word (form feeds too), or a word could be empty
                // and the tokenizer stand still.
                c if c.is_ascii_whitespace() => self.at += 1,
                b'#' => {
                    while self.text.get(self.at).is_some_and(|&c| c != b'\n') {
                        self.at += 1;
                    }
                }
                _ => return,
            }
        }
    }

    /// The next tag if the next token is one (for a loop's header).
    fn peek_tag(&mut self) -> Option<&'a [u8]> {
        self.skip_blanks_and_comments();
        if self.text.get(self.at) != Some(&b'_') {
            return None;
        }
        self.next().ok().flatten().map(|t| t.text)
    }

    fn next(&mut self) -> Result<Option<Token<'a>>, (usize, String)> {
        self.skip_blanks_and_comments();
        let Some(&first) = self.text.get(self.at) else { return Ok(None) };
        let line = self.line;
        let at_line_start = self.at == 0 || self.text[self.at - 1] == b'\n';
        if first == b';' && at_line_start {
            // A text field: up to the next line that starts with `;`.
            let body = self.at + 1;
            let mut end = body;
            loop {
                match self.text[end..].iter().position(|&c| c == b'\n') {
                    Some(i) => {
                        end += i + 1;
                        self.line += 1;
                        if self.text.get(end) == Some(&b';') {
                            self.at = end + 1;
                            let value =
                                self.text[body..end - 1].strip_suffix(b"\r").unwrap_or(&self.text[body..end - 1]);
                            return Ok(Some(Token { kind: Kind::Value, text: value, line, quoted: true }));
                        }
                    }
                    None => return Err((line, "a text field (;) that is never closed".into())),
                }
            }
        }
        if first == b'\'' || first == b'"' {
            // A quote ends at the same quote followed by a blank or the end of the line.
            let body = self.at + 1;
            let mut end = body;
            loop {
                match self.text.get(end) {
                    Some(&c) if c == first && self.text.get(end + 1).is_none_or(|n| n.is_ascii_whitespace()) => {
                        self.at = end + 1;
                        return Ok(Some(Token { kind: Kind::Value, text: &self.text[body..end], line, quoted: true }));
                    }
                    Some(b'\n') | None => return Err((line, "a quoted value that is never closed".into())),
                    Some(_) => end += 1,
                }
            }
        }
        let start = self.at;
        while self.text.get(self.at).is_some_and(|c| !c.is_ascii_whitespace()) {
            self.at += 1;
        }
        let word = &self.text[start..self.at];
        let kind = if first == b'_' {
            Kind::Tag
        } else if word.eq_ignore_ascii_case(b"loop_") {
            Kind::Loop
        } else if word.len() >= 5 && word[..5].eq_ignore_ascii_case(b"data_") {
            Kind::Data
        } else {
            Kind::Value
        };
        Ok(Some(Token { kind, text: word, line, quoted: false }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CIF: &str = "data_T\n#\nloop_\n_atom_site.group_PDB\n_atom_site.id\n_atom_site.type_symbol\n\
_atom_site.label_atom_id\n_atom_site.label_alt_id\n_atom_site.label_comp_id\n_atom_site.label_asym_id\n\
_atom_site.auth_seq_id\n_atom_site.pdbx_PDB_ins_code\n_atom_site.Cartn_x\n_atom_site.Cartn_y\n\
_atom_site.Cartn_z\n_atom_site.B_iso_or_equiv\n_atom_site.auth_asym_id\n_atom_site.pdbx_PDB_model_num\n\
ATOM 1 C CA . ALA A 7 ? 1.0 2.0 3.0 9.5 H 1\n\
HETATM 2 O \"O'\" . HOH B 8 A 4 5 6 0 H 1\n\
ATOM 3 C CA . ALA A 7 ? 1 1 1 0 H 2\n#\nloop_\n_other.x\n;text\n;\n";

    #[test]
    fn atom_site_loop() {
        let (s, warnings) = parse("t.cif", CIF.as_bytes()).unwrap();
        assert!(warnings.is_empty(), "{warnings:?}");
        assert_eq!((s.atoms.len(), s.model_count), (2, 2));
        assert_eq!(
            (s.atoms[0].element, s.atoms[0].position, s.atoms[0].b_factor),
            (Element::C, Vec3::new(1.0, 2.0, 3.0), 9.5)
        );
        assert_eq!((s.atoms[1].name.as_str(), s.atoms[1].hetero), ("O'", true));
        assert_eq!((s.residues[1].number, s.residues[1].insertion_code), (8, Some('A')));
        assert_eq!((s.chains[0].id.as_str(), s.chains[0].segment.as_str()), ("H", "A"));
    }

    #[test]
    fn struct_conf_and_sheet_ranges_before_the_atoms_give_the_secondary_structure() {
        let header = "data_T\nloop_\n_struct_conf.conf_type_id\n_struct_conf.beg_auth_asym_id\n\
_struct_conf.beg_auth_seq_id\n_struct_conf.end_auth_asym_id\n_struct_conf.end_auth_seq_id\n\
_struct_conf.pdbx_PDB_helix_class\nHELX_P H 7 H 7 5\nTURN_P H 8 H 8 ?\n#\n\
_struct_sheet_range.sheet_id A\n_struct_sheet_range.beg_auth_asym_id H\n_struct_sheet_range.beg_auth_seq_id 8\n\
_struct_sheet_range.pdbx_beg_PDB_ins_code A\n_struct_sheet_range.end_auth_seq_id 8\n\
_struct_sheet_range.pdbx_end_PDB_ins_code A\n";
        let text = CIF.replacen("data_T\n", header, 1);
        let (s, warnings) = parse("t.cif", text.as_bytes()).unwrap();
        assert_eq!(s.atoms.len(), 2, "the atom loop after them is still read");
        let letters: String = s.secondary.as_ref().unwrap().iter().map(|ss| ss.letter()).collect();
        assert_eq!(letters, "GE", "{warnings:?}");
    }

    #[test]
    fn bad_rows_are_skipped_and_named() {
        let text = CIF.replace("4 5 6", "4 x 6");
        let (s, warnings) = parse("t.cif", text.as_bytes()).unwrap();
        assert_eq!(s.atoms.len(), 1);
        assert!(warnings[0].contains("line 20"), "{warnings:?}");
        let text = CIF.replacen("\nHETATM 2", "\nWRONG 2", 1);
        let (s, warnings) = parse("t.cif", text.as_bytes()).unwrap();
        assert_eq!(s.atoms.len(), 1);
        assert!(warnings[0].contains("neither ATOM nor HETATM") && warnings[0].contains("line 20"), "{warnings:?}");
        let e = parse("t.cif", b"data_x\n_atom_site.Cartn_x 'open\n").unwrap_err().to_string();
        assert!(e.starts_with("t.cif:2:"), "{e}");
        assert!(matches!(parse("e.cif", b"data_x\n_cell.a 1\n"), Err(LoadError::Empty { .. })));
    }
}
