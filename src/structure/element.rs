//! Chemical elements: symbols, van der Waals radii, CPK colours, and the inference of an
//! element from an atom name when a file has no element column.

/// A chemical element by atomic number; `Element::UNKNOWN` (0) stands for dummy atoms and
/// names we cannot resolve (virtual sites such as TIP4P's `MW`, lone pairs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Element(u8);

const SYMBOLS: [&str; 119] = [
    "X", "H", "He", "Li", "Be", "B", "C", "N", "O", "F", "Ne", "Na", "Mg", "Al", "Si", "P", "S", "Cl", "Ar", "K", "Ca",
    "Sc", "Ti", "V", "Cr", "Mn", "Fe", "Co", "Ni", "Cu", "Zn", "Ga", "Ge", "As", "Se", "Br", "Kr", "Rb", "Sr", "Y",
    "Zr", "Nb", "Mo", "Tc", "Ru", "Rh", "Pd", "Ag", "Cd", "In", "Sn", "Sb", "Te", "I", "Xe", "Cs", "Ba", "La", "Ce",
    "Pr", "Nd", "Pm", "Sm", "Eu", "Gd", "Tb", "Dy", "Ho", "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W", "Re", "Os", "Ir",
    "Pt", "Au", "Hg", "Tl", "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac", "Th", "Pa", "U", "Np", "Pu", "Am", "Cm",
    "Bk", "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf", "Db", "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn", "Nh", "Fl", "Mc",
    "Lv", "Ts", "Og",
];

/// Cordero et al. (2008), Table 2, by atomic number (index 0: unknown), Å.
const COVALENT_RADII: [f32; 97] = [
    0.0, 0.31, 0.28, 1.28, 0.96, 0.84, 0.76, 0.71, 0.66, 0.57, 0.58, 1.66, 1.41, 1.21, 1.11, 1.07, 1.05, 1.02, 1.06,
    2.03, 1.76, 1.70, 1.60, 1.53, 1.39, 1.39, 1.32, 1.26, 1.24, 1.32, 1.22, 1.22, 1.20, 1.19, 1.20, 1.20, 1.16, 2.20,
    1.95, 1.90, 1.75, 1.64, 1.54, 1.47, 1.46, 1.42, 1.39, 1.45, 1.44, 1.42, 1.39, 1.39, 1.38, 1.39, 1.40, 2.44, 2.15,
    2.07, 2.04, 2.03, 2.01, 1.99, 1.98, 1.98, 1.96, 1.94, 1.92, 1.92, 1.89, 1.90, 1.87, 1.87, 1.75, 1.70, 1.62, 1.51,
    1.44, 1.41, 1.36, 1.36, 1.32, 1.45, 1.46, 1.48, 1.40, 1.50, 1.50, 2.60, 2.21, 2.15, 2.06, 2.00, 1.96, 1.90, 1.87,
    1.80, 1.69,
];

/// IUPAC standard atomic weights (conventional values, 2021), by atomic number (index 0:
/// unknown), Da; the mass number of the longest-lived isotope for elements without one.
const ATOMIC_WEIGHTS: [f32; 97] = [
    0.0, 1.008, 4.0026, 6.94, 9.0122, 10.81, 12.011, 14.007, 15.999, 18.998, 20.180, 22.990, 24.305, 26.982, 28.085,
    30.974, 32.06, 35.45, 39.948, 39.098, 40.078, 44.956, 47.867, 50.942, 51.996, 54.938, 55.845, 58.933, 58.693,
    63.546, 65.38, 69.723, 72.630, 74.922, 78.971, 79.904, 83.798, 85.468, 87.62, 88.906, 91.224, 92.906, 95.95, 98.0,
    101.07, 102.91, 106.42, 107.87, 112.41, 114.82, 118.71, 121.76, 127.60, 126.90, 131.29, 132.91, 137.33, 138.91,
    140.12, 140.91, 144.24, 145.0, 150.36, 151.96, 157.25, 158.93, 162.50, 164.93, 167.26, 168.93, 173.05, 174.97,
    178.49, 180.95, 183.84, 186.21, 190.23, 192.22, 195.08, 196.97, 200.59, 204.38, 207.2, 208.98, 209.0, 210.0, 222.0,
    223.0, 226.0, 227.0, 232.04, 231.04, 238.03, 237.0, 244.0, 243.0, 247.0,
];

impl Element {
    /// An element the reader could not tell.
    pub const UNKNOWN: Element = Element(0);
    /// Hydrogen.
    pub const H: Element = Element(1);
    /// Carbon.
    pub const C: Element = Element(6);
    /// Nitrogen.
    pub const N: Element = Element(7);
    /// Oxygen.
    pub const O: Element = Element(8);
    /// Sodium.
    pub const NA: Element = Element(11);
    /// Phosphorus.
    pub const P: Element = Element(15);
    /// Sulfur.
    pub const S: Element = Element(16);
    /// Chlorine.
    pub const CL: Element = Element(17);
    /// Calcium.
    pub const CA: Element = Element(20);

    /// The atomic number (0: unknown).
    pub const fn atomic_number(self) -> u8 {
        self.0
    }

    /// The element symbol, as written in PDB files (`C`, `Cl`).
    pub fn symbol(self) -> &'static str {
        SYMBOLS[self.0 as usize]
    }

    /// Parses an element symbol in any case ("CL", "cl", "Cl"); `None` if it names no element.
    pub fn from_symbol(symbol: &str) -> Option<Element> {
        let symbol = symbol.trim();
        if symbol.is_empty() || symbol.len() > 2 {
            return None;
        }
        SYMBOLS.iter().skip(1).position(|s| s.eq_ignore_ascii_case(symbol)).map(|i| Element(i as u8 + 1))
    }

    /// Bondi (1964) van der Waals radius in Å, with the values ChimeraX and VMD use for the
    /// common elements; 2.0 Å for elements Bondi does not list, 1.0 Å for unknown atoms.
    pub fn vdw_radius_angstrom(self) -> f32 {
        match self.symbol() {
            "X" => 1.0,
            "H" => 1.20,
            "He" => 1.40,
            "Li" => 1.82,
            "C" => 1.70,
            "N" => 1.55,
            "O" => 1.52,
            "F" => 1.47,
            "Ne" => 1.54,
            "Na" => 2.27,
            "Mg" => 1.73,
            "Si" => 2.10,
            "P" => 1.80,
            "S" => 1.80,
            "Cl" => 1.75,
            "Ar" => 1.88,
            "K" => 2.75,
            "Ni" => 1.63,
            "Cu" => 1.40,
            "Zn" => 1.39,
            "Ga" => 1.87,
            "As" => 1.85,
            "Se" => 1.90,
            "Br" => 1.85,
            "Kr" => 2.02,
            "Pd" => 1.63,
            "Ag" => 1.72,
            "Cd" => 1.58,
            "In" => 1.93,
            "Sn" => 2.17,
            "Te" => 2.06,
            "I" => 1.98,
            "Xe" => 2.16,
            "Pt" => 1.72,
            "Au" => 1.66,
            "Hg" => 1.55,
            "Tl" => 1.96,
            "Pb" => 2.02,
            "U" => 1.86,
            _ => 2.0,
        }
    }

    /// Cordero et al. (2008) covalent radius in Å (carbon sp3, manganese, iron and cobalt low
    /// spin), for bond perception; 0 for unknown atoms and for elements past curium, which
    /// the paper does not list, so that they bond only through the file's own records.
    pub fn covalent_radius_angstrom(self) -> f32 {
        COVALENT_RADII.get(self.0 as usize).copied().unwrap_or(0.0)
    }

    /// The standard atomic weight in Da (selections' `mass`); 0 for unknown atoms and for
    /// elements past curium.
    pub fn mass(self) -> f32 {
        ATOMIC_WEIGHTS.get(self.0 as usize).copied().unwrap_or(0.0)
    }

    /// Jmol's CPK colour as sRGB bytes; deep pink for elements without one (as PyMOL and Jmol
    /// flag unknowns).
    pub fn cpk_color(self) -> [u8; 3] {
        let hex: u32 = match self.symbol() {
            "H" => 0xFFFFFF,
            "He" => 0xD9FFFF,
            "Li" => 0xCC80FF,
            "Be" => 0xC2FF00,
            "B" => 0xFFB5B5,
            "C" => 0x909090,
            "N" => 0x3050F8,
            "O" => 0xFF0D0D,
            "F" => 0x90E050,
            "Ne" => 0xB3E3F5,
            "Na" => 0xAB5CF2,
            "Mg" => 0x8AFF00,
            "Al" => 0xBFA6A6,
            "Si" => 0xF0C8A0,
            "P" => 0xFF8000,
            "S" => 0xFFFF30,
            "Cl" => 0x1FF01F,
            "Ar" => 0x80D1E3,
            "K" => 0x8F40D4,
            "Ca" => 0x3DFF00,
            "Ti" => 0xBFC2C7,
            "Cr" => 0x8A99C7,
            "Mn" => 0x9C7AC7,
            "Fe" => 0xE06633,
            "Co" => 0xF090A0,
            "Ni" => 0x50D050,
            "Cu" => 0xC88033,
            "Zn" => 0x7D80B0,
            "Se" => 0xFFA100,
            "Br" => 0xA62929,
            "Kr" => 0x5CB8D1,
            "Rb" => 0x702EB0,
            "Sr" => 0x00FF00,
            "Mo" => 0x54B5B5,
            "Ag" => 0xC0C0C0,
            "Cd" => 0xFFD98F,
            "I" => 0x940094,
            "Xe" => 0x429EB0,
            "Cs" => 0x57178F,
            "Ba" => 0x00C900,
            "Pt" => 0xD0D0E0,
            "Au" => 0xFFD123,
            "Hg" => 0xB8B8D0,
            "Pb" => 0x575961,
            "U" => 0x008FFF,
            _ => 0xFF1493,
        };
        [(hex >> 16) as u8, (hex >> 8) as u8, hex as u8]
    }
}

impl std::fmt::Display for Element {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}

/// Residues whose atom names always start with their element's one-letter symbol: in them
/// `CA` is an alpha carbon (not calcium), `HG` a gamma hydrogen (not mercury), `NE` an
/// epsilon nitrogen (not neon), `CD` a delta carbon (not cadmium).
fn is_polymer_or_solvent(residue_name: &str) -> bool {
    const NAMES: &[&str] = &[
        // amino acids, with the protonation and cap variants MD force fields write
        "ALA", "ARG", "ASN", "ASP", "CYS", "GLN", "GLU", "GLY", "HIS", "ILE", "LEU", "LYS", "MET", "PHE", "PRO", "SER",
        "THR", "TRP", "TYR", "VAL", "HSD", "HSE", "HSP", "HID", "HIE", "HIP", "HISA", "HISB", "HISH", "CYX", "CYM",
        "ASH", "GLH", "LYN", "ARN", "MSE", "SEC", "PYL", "ACE", "NME", "NMA", "NH2", "NALA", "CALA",
        // nucleotides
        "A", "C", "G", "U", "T", "DA", "DC", "DG", "DT", "DU", "ADE", "CYT", "GUA", "URA", "THY", "RA", "RC", "RG",
        "RU", "DA5", "DA3", "DC5", "DC3", "DG5", "DG3", "DT5", "DT3", // water models
        "HOH", "WAT", "SOL", "TIP", "TIP3", "TIP4", "TIP5", "TP3", "T3P", "T4P", "SPC", "SPCE", "H2O", "DOD",
    ];
    NAMES.contains(&residue_name.trim())
}

/// Ion residue names that MD force fields write instead of element symbols.
fn md_ion(name: &str) -> Option<Element> {
    let symbol = match name {
        "SOD" | "NA+" | "NA" => "Na",
        "POT" | "K+" | "K" => "K",
        "CLA" | "CL-" | "CL" => "Cl",
        "CAL" | "CA2+" => "Ca",
        "MG" | "MG2+" => "Mg",
        "ZN" | "ZN2+" => "Zn",
        "CES" | "CS+" => "Cs",
        "LIT" | "LI+" => "Li",
        "RUB" => "Rb",
        "BAR" => "Ba",
        _ => return None,
    };
    Element::from_symbol(symbol)
}

/// Infers an element from an atom name and its residue name, for files without an element
/// column (CHARMM, NAMD and GROMACS write none; GRO files never have one).
///
/// Polymer and solvent residues use the first letter of the name after leading digits
/// (`1HB` is hydrogen). Elsewhere ion names (`SOD`, `NA+`) and names equal to their residue
/// name (`ZN` in `ZN`) are read as two-letter elements, as are halogens (`CL1`, `BR2`); the
/// rest fall back to the first letter.
pub fn infer_element(atom_name: &str, residue_name: &str) -> Element {
    let name = atom_name.trim().to_ascii_uppercase();
    let residue = residue_name.trim().to_ascii_uppercase();
    let letters: String =
        name.trim_start_matches(|c: char| c.is_ascii_digit()).chars().take_while(|c| c.is_ascii_alphabetic()).collect();
    let first_letter = || letters.get(..1).and_then(Element::from_symbol).unwrap_or(Element::UNKNOWN);
    if letters.is_empty() {
        return Element::UNKNOWN;
    }
    if is_polymer_or_solvent(&residue) {
        return match letters.as_bytes()[0] {
            b'H' | b'C' | b'N' | b'O' | b'S' | b'P' => first_letter(),
            _ => Element::UNKNOWN,
        };
    }
    if let Some(ion) = md_ion(&name).or_else(|| md_ion(&residue).filter(|_| name == residue)) {
        return ion;
    }
    if let Some(two) = letters.get(..2) {
        let is_halogen = matches!(two, "CL" | "BR");
        if (is_halogen || letters == residue)
            && let Some(element) = Element::from_symbol(two)
        {
            return element;
        }
    }
    first_letter()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_round_trip() {
        for z in 1..=118u8 {
            let e = Element(z);
            assert_eq!(Element::from_symbol(e.symbol()), Some(e));
            assert_eq!(Element::from_symbol(&e.symbol().to_uppercase()), Some(e));
        }
        assert_eq!(Element::from_symbol("Xx"), None);
        assert_eq!(Element::from_symbol(""), None);
        assert_eq!(Element::from_symbol("X"), None);
    }

    #[test]
    fn cordero_radii() {
        let r = |s| Element::from_symbol(s).unwrap().covalent_radius_angstrom();
        assert_eq!((r("H"), r("C"), r("N"), r("O"), r("S")), (0.31, 0.76, 0.71, 0.66, 1.05));
        assert_eq!((r("Fe"), r("Zn"), r("I"), r("U"), r("Cm")), (1.32, 1.22, 1.39, 1.96, 1.69));
        assert_eq!(Element::UNKNOWN.covalent_radius_angstrom(), 0.0);
        assert_eq!(Element::from_symbol("Og").unwrap().covalent_radius_angstrom(), 0.0);
    }

    #[test]
    fn bondi_radii() {
        let r = |s| Element::from_symbol(s).unwrap().vdw_radius_angstrom();
        assert_eq!((r("C"), r("N"), r("O"), r("S"), r("H"), r("P")), (1.70, 1.55, 1.52, 1.80, 1.20, 1.80));
        assert_eq!(r("Fe"), 2.0);
    }

    #[test]
    fn protein_names_are_not_metals() {
        assert_eq!(infer_element("CA", "ALA"), Element::C);
        assert_eq!(infer_element("HG1", "THR"), Element::H);
        assert_eq!(infer_element("NE", "ARG"), Element::N);
        assert_eq!(infer_element("CD", "HSD"), Element::C);
        assert_eq!(infer_element("1HB", "LYS"), Element::H);
        assert_eq!(infer_element("HT1", "MET"), Element::H);
        assert_eq!(infer_element("OW", "SOL"), Element::O);
        assert_eq!(infer_element("MW", "SOL"), Element::UNKNOWN);
    }

    #[test]
    fn ions_and_ligands() {
        assert_eq!(infer_element("NA", "NA+"), Element::NA);
        assert_eq!(infer_element("SOD", "SOD"), Element::NA);
        assert_eq!(infer_element("CLA", "CLA"), Element::CL);
        assert_eq!(infer_element("CA", "CA"), Element::CA);
        assert_eq!(infer_element("ZN", "ZN").symbol(), "Zn");
        assert_eq!(infer_element("CL1", "LIG"), Element::CL);
        assert_eq!(infer_element("C12", "LIG"), Element::C);
        assert_eq!(infer_element("", "LIG"), Element::UNKNOWN);
    }
}
