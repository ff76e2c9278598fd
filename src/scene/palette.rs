//! Colour schemes: element (Jmol CPK), chain, residue type, B-factor and secondary structure.
//! Plain functions of the structure, so they are tested without a GPU or an ECS.

use crate::secondary::{SecondarySource, secondary_structure};
use crate::structure::{Atom, Element, Residue, SecondaryStructure, Structure};
use std::borrow::Cow;

/// How atoms are coloured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ColorScheme {
    /// Jmol's CPK colours.
    #[default]
    Element,
    /// By chain, from a palette.
    Chain,
    /// Acidic, basic, polar, hydrophobic, nucleic, water, ion, other.
    ResidueType,
    /// Blue (lowest B-factor in the structure) through white to red (highest).
    BFactor,
    /// By secondary structure (the file's records, DSSP where it has none), in Jmol's
    /// "structure" colours; hetero residues by element.
    SecondaryStructure,
    /// One sRGB colour for every atom.
    Uniform([u8; 3]),
    /// As ChimeraX's and Mol*'s first look colours: carbon (and a polymer's backbone
    /// phosphorus) by chain, and so the cartoon, which takes its CA's (P's) colour; every other
    /// element by element.
    Auto,
}

impl ColorScheme {
    /// The schemes with a name, by that name.
    pub const NAMED: [(&'static str, ColorScheme); 6] = [
        ("auto", ColorScheme::Auto),
        ("element", ColorScheme::Element),
        ("chain", ColorScheme::Chain),
        ("residue", ColorScheme::ResidueType),
        ("bfactor", ColorScheme::BFactor),
        ("ss", ColorScheme::SecondaryStructure),
    ];

    /// The scheme's name (command line and panel).
    pub fn label(self) -> &'static str {
        match self {
            ColorScheme::Element => "element",
            ColorScheme::Chain => "chain",
            ColorScheme::ResidueType => "residue",
            ColorScheme::BFactor => "bfactor",
            ColorScheme::SecondaryStructure => "ss",
            ColorScheme::Uniform(_) => "uniform",
            ColorScheme::Auto => "auto",
        }
    }
}

/// Distinct, colour-blind-aware chain colours (Okabe-Ito, then Tableau).
const CHAIN_COLORS: [[u8; 3]; 12] = [
    [0x56, 0xB4, 0xE9],
    [0xE6, 0x9F, 0x00],
    [0x00, 0x9E, 0x73],
    [0xF0, 0xE4, 0x42],
    [0x00, 0x72, 0xB2],
    [0xD5, 0x5E, 0x00],
    [0xCC, 0x79, 0xA7],
    [0x9C, 0x75, 0x5F],
    [0xBA, 0xB0, 0xAC],
    [0x76, 0xB7, 0xB2],
    [0xED, 0xC9, 0x48],
    [0xB0, 0x7A, 0xA1],
];

/// The residue-type colour: acidic, basic, polar, hydrophobic and so on.
pub fn residue_type_color(residue: &Residue) -> [u8; 3] {
    match residue.name.as_str() {
        "ASP" | "GLU" | "ASH" | "GLH" => [0xE6, 0x3B, 0x2E],
        "LYS" | "ARG" | "HIS" | "HSD" | "HSE" | "HSP" | "HID" | "HIE" | "HIP" | "LYN" | "ARN" => [0x3A, 0x6E, 0xE8],
        "SER" | "THR" | "ASN" | "GLN" | "CYS" | "TYR" | "CYX" | "CYM" => [0x3C, 0xB3, 0x71],
        "ALA" | "VAL" | "LEU" | "ILE" | "MET" | "PHE" | "TRP" | "PRO" | "GLY" | "MSE" => [0xE8, 0xE8, 0xE8],
        "A" | "C" | "G" | "U" | "T" | "DA" | "DC" | "DG" | "DT" | "DU" | "ADE" | "CYT" | "GUA" | "URA" | "THY" => {
            [0xF2, 0x9B, 0x38]
        }
        "HOH" | "WAT" | "SOL" | "TIP3" | "TIP4" | "TIP" | "SPC" | "H2O" | "DOD" | "T3P" | "TP3" => [0x9F, 0xD8, 0xF0],
        "NA" | "NA+" | "SOD" | "CL" | "CL-" | "CLA" | "K" | "K+" | "POT" | "MG" | "CA" | "CAL" | "ZN" => {
            [0xA0, 0x60, 0xD0]
        }
        _ => [0xE0, 0x4C, 0xC8],
    }
}

/// Jmol's "structure" colours (Mol*'s too): helices magenta to purple by class, strands and
/// bridges yellow, turns blue, bends and coil white.
pub fn secondary_structure_color(secondary: SecondaryStructure) -> [u8; 3] {
    match secondary {
        SecondaryStructure::AlphaHelix => [0xFF, 0x00, 0x80],
        SecondaryStructure::Helix310 => [0xA0, 0x00, 0x80],
        SecondaryStructure::PiHelix => [0x60, 0x00, 0x80],
        SecondaryStructure::Strand | SecondaryStructure::Bridge => [0xFF, 0xC8, 0x00],
        SecondaryStructure::Turn => [0x60, 0x80, 0xFF],
        SecondaryStructure::Bend | SecondaryStructure::Coil => [0xFF, 0xFF, 0xFF],
    }
}

/// Blue-white-red for t in 0..=1.
fn diverging(t: f32) -> [u8; 3] {
    let t = t.clamp(0.0, 1.0);
    let lerp = |a: f32, b: f32, s: f32| (a + (b - a) * s).round() as u8;
    let (blue, white, red) = ([0x21, 0x66, 0xAC], [0xF7, 0xF7, 0xF7], [0xB2, 0x18, 0x2B]);
    let (from, to, s) = if t < 0.5 { (blue, white, t * 2.0) } else { (white, red, t * 2.0 - 1.0) };
    [0, 1, 2].map(|i| lerp(from[i] as f32, to[i] as f32, s))
}

/// The selection tint: strong enough to find a selected residue in a blurred frame (it is a
/// colour, so every depth-of-field mode shows it), light enough to keep the scheme readable.
const HIGHLIGHT: [u8; 3] = [0xFF, 0x3C, 0xD2];
const HIGHLIGHT_WEIGHT: f32 = 0.6;

/// `rgba` tinted as a selected atom.
pub fn highlighted(rgba: [u8; 4]) -> [u8; 4] {
    let mix = |c: u8, h: u8| (c as f32 + (h as f32 - c as f32) * HIGHLIGHT_WEIGHT).round() as u8;
    [mix(rgba[0], HIGHLIGHT[0]), mix(rgba[1], HIGHLIGHT[1]), mix(rgba[2], HIGHLIGHT[2]), rgba[3]]
}

/// The colour of every atom under a scheme, with the per-structure context (B-factor range)
/// computed once.
pub struct Palette<'a> {
    structure: &'a Structure,
    scheme: ColorScheme,
    b_range: (f32, f32),
    /// Each residue's secondary structure, for [`ColorScheme::SecondaryStructure`] only.
    secondary: Cow<'a, [SecondaryStructure]>,
}

impl<'a> Palette<'a> {
    /// Colours for `structure` by `scheme`, its secondary structure the file's (DSSP's where
    /// it has none).
    pub fn new(structure: &'a Structure, scheme: ColorScheme) -> Self {
        let secondary = match scheme {
            ColorScheme::SecondaryStructure => secondary_structure(structure, SecondarySource::File).0,
            _ => Vec::new(),
        };
        Self { secondary: Cow::Owned(secondary), ..Self::with_secondary(structure, scheme, &[]) }
    }

    /// Colours for `structure` by `scheme`, with this secondary structure (by residue index: a
    /// trajectory frame's, `--ss-per-frame`).
    pub fn with_secondary(structure: &'a Structure, scheme: ColorScheme, secondary: &'a [SecondaryStructure]) -> Self {
        let b_range = if scheme == ColorScheme::BFactor {
            structure
                .atoms
                .iter()
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), a| (lo.min(a.b_factor), hi.max(a.b_factor)))
        } else {
            (0.0, 0.0)
        };
        Self { structure, scheme, b_range, secondary: Cow::Borrowed(secondary) }
    }

    fn chain_color(&self, atom: &Atom) -> [u8; 3] {
        CHAIN_COLORS[self.structure.residue_of(atom).chain as usize % CHAIN_COLORS.len()]
    }

    /// The colour of atom `atom_index`, sRGB with alpha.
    pub fn color(&self, atom_index: usize) -> [u8; 4] {
        let atom = &self.structure.atoms[atom_index];
        let rgb = match self.scheme {
            ColorScheme::Element => atom.element.cpk_color(),
            ColorScheme::Chain => self.chain_color(atom),
            ColorScheme::Auto if atom.element == Element::C || (atom.name.as_str() == "P" && !atom.hetero) => {
                self.chain_color(atom)
            }
            ColorScheme::Auto => atom.element.cpk_color(),
            ColorScheme::ResidueType => residue_type_color(self.structure.residue_of(atom)),
            ColorScheme::BFactor => {
                let (lo, hi) = self.b_range;
                diverging(if hi > lo { (atom.b_factor - lo) / (hi - lo) } else { 0.5 })
            }
            ColorScheme::SecondaryStructure if atom.hetero => atom.element.cpk_color(),
            ColorScheme::SecondaryStructure => {
                secondary_structure_color(self.secondary.get(atom.residue as usize).copied().unwrap_or_default())
            }
            ColorScheme::Uniform(rgb) => rgb,
        };
        [rgb[0], rgb[1], rgb[2], 255]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::{Element, ShortName, StructureBuilder};
    use glam::Vec3;

    fn two_chains() -> Structure {
        let mut b = StructureBuilder::default();
        for (chain, residue, b_factor) in [("A", "ASP", 10.0), ("B", "LYS", 30.0)] {
            b.begin_chain(chain);
            b.begin_residue(ShortName::new(residue), 1, None);
            b.push_atom(ShortName::new("N"), Element::N, Vec3::ZERO, b_factor, false);
        }
        b.finish(1)
    }

    #[test]
    fn schemes() {
        let s = two_chains();
        assert_eq!(Palette::new(&s, ColorScheme::Element).color(0), [0x30, 0x50, 0xF8, 255]);
        let chain = Palette::new(&s, ColorScheme::Chain);
        assert_ne!(chain.color(0), chain.color(1));
        let residue = Palette::new(&s, ColorScheme::ResidueType);
        assert_eq!(&residue.color(0)[..3], &[0xE6, 0x3B, 0x2E]);
        let b = Palette::new(&s, ColorScheme::BFactor);
        assert_eq!(&b.color(0)[..3], &[0x21, 0x66, 0xAC]);
        assert_eq!(&b.color(1)[..3], &[0xB2, 0x18, 0x2B]);
        assert_eq!(Palette::new(&s, ColorScheme::Uniform([1, 2, 3])).color(1), [1, 2, 3, 255]);
        let mut b = StructureBuilder::default();
        for chain in ["A", "B"] {
            b.begin_chain(chain);
            b.begin_residue(ShortName::new("DA"), 1, None);
            for (name, element, hetero) in [
                ("N1", Element::N, false),
                ("CA", Element::C, false),
                ("P", Element::P, false),
                ("P", Element::P, true),
            ] {
                b.push_atom(ShortName::new(name), element, Vec3::ZERO, 0.0, hetero);
            }
        }
        let nucleic = b.finish(1);
        let auto = Palette::new(&nucleic, ColorScheme::Auto);
        let (chain, element) =
            (Palette::new(&nucleic, ColorScheme::Chain), Palette::new(&nucleic, ColorScheme::Element));
        // Carbon and a polymer's phosphorus by chain, the rest (a ligand's phosphorus too) by element.
        for (i, by_chain) in [false, true, true, false].into_iter().cycle().take(8).enumerate() {
            assert_eq!(auto.color(i), if by_chain { chain.color(i) } else { element.color(i) }, "atom {i}");
        }
        assert_ne!(auto.color(1), auto.color(5), "chains apart");
        let mut helix = s.clone();
        helix.secondary = Some(vec![SecondaryStructure::AlphaHelix, SecondaryStructure::Strand]);
        let ss = Palette::new(&helix, ColorScheme::SecondaryStructure);
        assert_eq!(&ss.color(0)[..3], &[0xFF, 0x00, 0x80]);
        assert_eq!(&ss.color(1)[..3], &[0xFF, 0xC8, 0x00]);
        // Without records, DSSP: two lone atoms are coil.
        assert_eq!(&Palette::new(&s, ColorScheme::SecondaryStructure).color(0)[..3], &[0xFF, 0xFF, 0xFF]);
    }

    #[test]
    fn highlight_moves_every_colour_towards_the_tint() {
        assert_eq!(highlighted([0xFF, 0x3C, 0xD2, 255]), [0xFF, 0x3C, 0xD2, 255]);
        let grey = highlighted([0x90, 0x90, 0x90, 255]);
        assert!(grey[0] > 0x90 && grey[1] < 0x90 && grey[2] > 0x90);
    }
}
