//! Representations: how each atom and bond is drawn. Spheres are space-filling (van der Waals
//! radii); ball-and-stick draws atoms small and bonds as sticks; licorice draws both at one
//! radius, so that each bond and its atoms make a capsule; cartoon draws the residues' backbone
//! curve (`representation::cartoon`) and hides their atoms. One style for the whole structure,
//! then selections restyled in turn (`cartoon` and `licorice:resname ATP`). Plain Rust.

use crate::primitive::cylinder::DrawnBond;
use crate::selection::words::{NumberField, Word};
use crate::selection::{Expr, NumberValue, Selection, SelectionError};
use crate::structure::Structure;

/// How atoms (and the bonds between them) are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Style {
    /// Van der Waals spheres, no bonds.
    #[default]
    Spheres,
    /// Atoms at a quarter of their van der Waals radius, bonds as thin sticks.
    BallAndStick,
    /// Atoms and bonds at one radius.
    Licorice,
    /// The polymer's backbone through its CA (P) atoms, a tube with flat ribbons for helices
    /// and strands, the residues' atoms hidden
    /// unless a later rule styles them; atoms of residues with no backbone are hidden too.
    Cartoon,
    /// A molecular surface around the atoms ([`crate::surface`]): the atoms a `surface` base or
    /// one `surface:SEL` rule leaves styled so form one closed surface, their spheres hidden and
    /// the cartoon taken away from them.
    Surface,
    /// Not drawn at all, nor picked, nor shadowing others (`hidden:water`: MD files are mostly
    /// water, and a figure hides it).
    Hidden,
}

impl Style {
    /// Every style, in the panel's order.
    pub const ALL: [Style; 6] =
        [Style::Spheres, Style::BallAndStick, Style::Licorice, Style::Cartoon, Style::Surface, Style::Hidden];

    /// The name the command line and the panel use.
    pub fn name(self) -> &'static str {
        match self {
            Style::Spheres => "spheres",
            Style::BallAndStick => "ball-and-stick",
            Style::Licorice => "licorice",
            Style::Cartoon => "cartoon",
            Style::Surface => "surface",
            Style::Hidden => "hidden",
        }
    }

    /// Reads a style name.
    pub fn from_name(name: &str) -> Option<Style> {
        Style::ALL.into_iter().find(|s| s.name() == name.trim())
    }

    /// Whether the style draws bonds.
    pub fn draws_bonds(self) -> bool {
        matches!(self, Style::BallAndStick | Style::Licorice)
    }
}

/// The nucleotides' bases (with their sugar ring, which the backbone curve through P passes
/// by) in the opening look ([`Representation::opening`]), as Mol* and ChimeraX show them beside
/// the tube.
const OPENING_BASES: &str = "nucleic and not hydrogen and (not backbone or name C3' C4')";
/// The opening look's ligands: `ligand` less the residues the cartoon traces (`trace`). A
/// CA-only trace (or a polymer residue missing backbone atoms) is `ligand` by VMD's rule (no
/// N, C, O), yet drawn as cartoon; a HETATM ligand with an atom named CA is still a ligand. The
/// language has no word for the record type, so the traced residues are named by index, in
/// runs (`ligand and not residue 0 to 213`).
fn opening_ligands(structure: &Structure, trace: &super::cartoon::Trace) -> Selection {
    let ligand = Expr::Word(Word::Ligand);
    let ligands = Selection::from(ligand.clone()).evaluate(structure);
    let mut runs: Vec<NumberValue> = Vec::new();
    for &atom in trace.runs.iter().flat_map(|run| &run.atoms).filter(|&&atom| ligands.contains(atom as usize)) {
        let residue = f64::from(structure.atoms[atom as usize].residue);
        match runs.last_mut() {
            Some(run) if run.hi + 1.0 == residue => run.hi = residue,
            _ => runs.push(NumberValue { lo: residue, hi: residue, insertion_code: None }),
        }
    }
    if runs.is_empty() {
        return Selection::from(ligand);
    }
    let traced = Expr::Number(NumberField::ResidueIndex, runs);
    Selection::from(Expr::And(vec![ligand, Expr::Not(Box::new(traced))]))
}

/// Ball-and-stick atoms, times their van der Waals radius.
pub const BALL_AND_STICK_ATOM_SCALE: f32 = 0.25;
/// Ball-and-stick bonds' radius, Å.
pub const BALL_AND_STICK_BOND_RADIUS: f32 = 0.15;
/// Licorice atoms' and bonds' radius, Å.
pub const LICORICE_RADIUS: f32 = 0.25;

/// Why a style text or a size cannot be used; the command line adds the option's name.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StyleError {
    /// The name is no style.
    #[error(
        "{0:?}: the style must be spheres, ball-and-stick, licorice, cartoon, surface or hidden (STYLE or STYLE:SELECTION)"
    )]
    UnknownStyle(String),
    /// The selection after the colon does not read.
    #[error("{text:?}: {error}")]
    Selection {
        /// The whole style text.
        text: String,
        /// What is wrong with its selection.
        error: SelectionError,
    },
    /// A size out of its range.
    #[error("{name} {value} must be in (0, {high}]")]
    Size {
        /// Which size (`radius scale`, `atom scale`, `bond radius`).
        name: &'static str,
        /// The value given.
        value: String,
        /// The largest accepted.
        high: f32,
    },
    /// A size out of its closed range.
    #[error("{name} {value} must be in [{low}, {high}]")]
    Range {
        /// Which size (`probe`, `surface resolution`).
        name: &'static str,
        /// The value given.
        value: String,
        /// The smallest accepted.
        low: f32,
        /// The largest accepted.
        high: f32,
    },
}

/// The sizes the styles draw at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StyleSizes {
    /// Spheres: times the van der Waals radius.
    pub radius_scale: f32,
    /// Ball-and-stick atoms: times the van der Waals radius.
    pub atom_scale: f32,
    /// Every bond's radius, Å (None: each style's own, 0.15 ball-and-stick, 0.25 licorice).
    pub bond_radius: Option<f32>,
    /// Surfaces: the solvent probe's radius, Å (0: the van der Waals surface).
    pub probe: f32,
    /// Surfaces: the grid spacing, Å (None: by each surface's atom count,
    /// [`crate::surface::default_resolution`]).
    pub surface_resolution: Option<f32>,
}

/// The solvent probe's radius by default, Å (water's, as every viewer takes it).
pub const PROBE_RADIUS: f32 = 1.4;

impl Default for StyleSizes {
    fn default() -> Self {
        Self {
            radius_scale: 1.0,
            atom_scale: BALL_AND_STICK_ATOM_SCALE,
            bond_radius: None,
            probe: PROBE_RADIUS,
            surface_resolution: None,
        }
    }
}

impl StyleSizes {
    /// Checks the sizes; the error names the size.
    pub fn validate(&self) -> Result<(), StyleError> {
        let check = |name: &'static str, value: f32, high: f32| {
            (value.is_finite() && value > 0.0 && value <= high).then_some(()).ok_or(StyleError::Size {
                name,
                value: value.to_string(),
                high,
            })
        };
        check("radius scale", self.radius_scale, 100.0)?;
        check("atom scale", self.atom_scale, 100.0)?;
        self.bond_radius.map_or(Ok(()), |r| check("bond radius", r, 10.0))?;
        // The probe may be 0 (the van der Waals surface); the grid is 0.1 to 5 Å.
        if !(0.0..=10.0).contains(&self.probe) {
            return Err(StyleError::Range { name: "probe", value: self.probe.to_string(), low: 0.0, high: 10.0 });
        }
        match self.surface_resolution {
            Some(r) if !(0.1..=5.0).contains(&r) => {
                Err(StyleError::Range { name: "surface resolution", value: r.to_string(), low: 0.1, high: 5.0 })
            }
            _ => Ok(()),
        }
    }

    /// The radius an atom of van der Waals radius `vdw` is drawn at in `style`, Å; 0 for a
    /// hidden atom, which every pass culls.
    pub fn atom_radius(&self, style: Style, vdw: f32) -> f32 {
        match style {
            Style::Spheres => vdw * self.radius_scale,
            Style::BallAndStick => vdw * self.atom_scale,
            Style::Licorice => self.bond_radius(Style::Licorice).unwrap_or(LICORICE_RADIUS),
            Style::Cartoon | Style::Surface | Style::Hidden => 0.0,
        }
    }

    /// The radius of a bond drawn in `style`, Å; None where the style draws no bonds.
    pub fn bond_radius(&self, style: Style) -> Option<f32> {
        let own = match style {
            Style::Spheres | Style::Cartoon | Style::Surface | Style::Hidden => return None,
            Style::BallAndStick => BALL_AND_STICK_BOND_RADIUS,
            Style::Licorice => LICORICE_RADIUS,
        };
        Some(self.bond_radius.unwrap_or(own))
    }
}

/// A style for the whole structure, then selections restyled in turn (a later rule wins).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Representation {
    /// The style of every atom no rule names.
    pub base: Style,
    /// Selections and their styles, applied in order.
    pub rules: Vec<(Style, Selection)>,
    /// The sizes.
    pub sizes: StyleSizes,
}

impl Representation {
    /// Reads `STYLE` (the base) or `STYLE:SELECTION` (a rule) into this representation.
    pub fn add(&mut self, text: &str) -> Result<(), StyleError> {
        let (name, selection) = match text.split_once(':') {
            Some((name, selection)) => (name, Some(selection)),
            None => (text, None),
        };
        let style = Style::from_name(name).ok_or_else(|| StyleError::UnknownStyle(text.to_string()))?;
        match selection {
            None => self.base = style,
            Some(selection) => {
                let selection =
                    selection.parse().map_err(|error| StyleError::Selection { text: text.to_string(), error })?;
                self.rules.push((style, selection));
            }
        }
        Ok(())
    }

    /// The representation as `--style` texts (the base, then each rule), as a camera path's
    /// keyframe holds it.
    pub fn texts(&self) -> Vec<String> {
        let rules = self.rules.iter().map(|(style, selection)| format!("{}:{selection}", style.name()));
        std::iter::once(self.base.name().to_string()).chain(rules).collect()
    }

    /// Whether any atom can be drawn with bonds.
    pub fn draws_bonds(&self) -> bool {
        self.base.draws_bonds() || self.rules.iter().any(|(s, _)| s.draws_bonds())
    }

    /// The look a structure opens in where no style is asked for, as Mol* and ChimeraX open
    /// one: a structure with a protein or nucleic chain (two joined residues or more) as
    /// cartoon, with its nucleotides' bases as licorice, its ligands (hetero residues other
    /// than water and ions) as ball-and-stick and its ions as spheres, the rest (water) hidden;
    /// one without as spheres.
    pub fn opening(structure: &Structure, sizes: StyleSizes) -> Representation {
        let trace = super::cartoon::Trace::new(structure, &[], |_| true);
        if !trace.runs.iter().any(|run| run.atoms.len() >= 2) {
            return Representation { sizes, ..Default::default() };
        }
        // Only the rules that select something here, as `--style` asks of its own.
        let read = |text: &str| text.parse::<Selection>().expect("the opening look's selections read");
        let rules = [
            (Style::Licorice, read(OPENING_BASES)),
            (Style::BallAndStick, opening_ligands(structure, &trace)),
            (Style::Spheres, read("ion")),
        ]
        .into_iter()
        .filter(|(_, selection)| selection.atoms(structure).is_ok())
        .collect();
        Representation { base: Style::Cartoon, rules, sizes }
    }

    /// Whether any residue can be drawn as cartoon.
    pub fn draws_cartoon(&self) -> bool {
        self.base == Style::Cartoon || self.rules.iter().any(|(s, _)| *s == Style::Cartoon)
    }

    /// Each atom's style and whether its residue's cartoon takes it, by structure index. A
    /// rule that selects nothing in this structure restyles nothing (the error says which, for
    /// the command line to report).
    pub fn atom_styles(&self, structure: &Structure) -> (AtomStyles, Vec<SelectionError>) {
        let n = structure.atoms.len();
        let mut styles = AtomStyles {
            styles: vec![self.base; n],
            cartoon: vec![self.base == Style::Cartoon; n],
            rule: vec![AtomStyles::BASE; n],
        };
        let mut problems = Vec::new();
        for (r, (style, selection)) in self.rules.iter().enumerate() {
            match selection.atoms(structure) {
                Ok(atoms) => {
                    for i in atoms.indices() {
                        styles.styles[i as usize] = *style;
                        styles.rule[i as usize] = r as u32;
                        // A cartoon rule adds the cartoon, hidden takes it away, and so does a
                        // surface, which wraps the atoms (a cartoon inside it is out of sight);
                        // the other styles show atoms beside it.
                        match style {
                            Style::Cartoon => styles.cartoon[i as usize] = true,
                            Style::Hidden | Style::Surface => styles.cartoon[i as usize] = false,
                            _ => {}
                        }
                    }
                }
                Err(e) => problems.push(e),
            }
        }
        (styles, problems)
    }

    /// The bonds drawn: those whose two atoms both draw bonds (`style_of` an atom index), at
    /// the thinner of their styles' radii.
    pub fn drawn_bonds(&self, bonds: &[[u32; 2]], style_of: impl Fn(usize) -> Style) -> Vec<DrawnBond> {
        bonds
            .iter()
            .filter_map(|&atoms| {
                let [a, b] = atoms.map(|i| self.sizes.bond_radius(style_of(i as usize)));
                Some(DrawnBond { atoms, radius: a?.min(b?) })
            })
            .collect()
    }
}

/// Each atom's style, and whether the cartoon runs through it (when it is its residue's trace
/// atom), by structure index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AtomStyles {
    /// Each atom's style.
    pub styles: Vec<Style>,
    /// Whether a cartoon rule (and no later `hidden`) took the atom.
    pub cartoon: Vec<bool>,
    /// The rule that styled each atom last ([`Self::BASE`]: none did).
    pub rule: Vec<u32>,
}

impl AtomStyles {
    /// The rule of an atom no rule styled.
    pub const BASE: u32 = u32::MAX;

    /// The surfaces: per `surface` base or rule, the atoms it leaves styled `surface`, in
    /// index order; none that is empty.
    pub fn surfaces(&self) -> Vec<Vec<u32>> {
        let mut groups: Vec<(u32, Vec<u32>)> = Vec::new();
        for (i, (&style, &rule)) in self.styles.iter().zip(&self.rule).enumerate() {
            if style != Style::Surface {
                continue;
            }
            match groups.iter_mut().find(|(r, _)| *r == rule) {
                Some((_, atoms)) => atoms.push(i as u32),
                None => groups.push((rule, vec![i as u32])),
            }
        }
        groups.sort_by_key(|(rule, _)| rule.wrapping_add(1));
        groups.into_iter().map(|(_, atoms)| atoms).collect()
    }

    /// Side chains shown as sticks join the cartoon at its trace atoms (`trace`, the atoms the
    /// curve runs through): a cartoon-styled trace atom bonded to an atom that draws bonds
    /// takes that atom's style, so that the stick ends at the curve, as in Mol* and ChimeraX.
    pub fn join_side_chains(&mut self, bonds: &[[u32; 2]], trace: impl Fn(u32) -> bool) {
        for &[a, b] in bonds {
            for (from, to) in [(a, b), (b, a)] {
                let (f, t) = (from as usize, to as usize);
                if self.styles[f] == Style::Cartoon && self.styles[t].draws_bonds() && trace(from) {
                    self.styles[f] = self.styles[t];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn styles_size_atoms_and_bonds_as_the_viewers_do() {
        let sizes = StyleSizes::default();
        assert_eq!(sizes.atom_radius(Style::Spheres, 1.7), 1.7);
        assert_eq!(sizes.atom_radius(Style::BallAndStick, 1.7), 0.425);
        assert_eq!(sizes.atom_radius(Style::Licorice, 1.7), 0.25);
        assert_eq!(sizes.bond_radius(Style::Spheres), None);
        assert_eq!(sizes.bond_radius(Style::BallAndStick), Some(0.15));
        assert_eq!(sizes.bond_radius(Style::Licorice), Some(0.25));
        let thick = StyleSizes { bond_radius: Some(0.4), atom_scale: 0.3, ..sizes };
        assert_eq!((thick.bond_radius(Style::BallAndStick), thick.atom_radius(Style::Licorice, 1.7)), (Some(0.4), 0.4));
        assert_eq!(thick.atom_radius(Style::BallAndStick, 2.0), 0.6);
        assert!(
            StyleSizes { bond_radius: Some(0.0), ..sizes }.validate().unwrap_err().to_string().contains("bond radius")
        );
        assert!(
            StyleSizes { atom_scale: f32::NAN, ..sizes }.validate().unwrap_err().to_string().contains("atom scale")
        );
    }

    #[test]
    fn each_surface_style_is_its_own_surface_and_takes_the_cartoon_away() {
        let mut b = crate::structure::StructureBuilder::with_capacity(6);
        b.begin_chain_in_segment("A", "");
        for number in 1..=3 {
            b.begin_residue(crate::structure::ShortName::new("ALA"), number, None);
            for k in 0..2 {
                let p = glam::Vec3::new(number as f32 * 3.0 + k as f32 * 1.5, 0.0, 0.0);
                b.push_atom(crate::structure::ShortName::new("C"), crate::structure::Element::C, p, 0.0, false);
            }
        }
        let structure = b.finish(1);
        let mut representation = Representation::default();
        for text in ["cartoon", "surface:resid 1", "surface:resid 2 3", "licorice:resid 3"] {
            representation.add(text).unwrap();
        }
        let (styles, _) = representation.atom_styles(&structure);
        // Residue 3's atoms are licorice: the second surface keeps residue 2's.
        assert_eq!(styles.surfaces(), vec![vec![0, 1], vec![2, 3]]);
        assert_eq!(styles.cartoon, [false, false, false, false, false, false]);
        let base = Representation { base: Style::Surface, ..Default::default() };
        assert_eq!(base.atom_styles(&structure).0.surfaces(), vec![vec![0, 1, 2, 3, 4, 5]]);
    }

    #[test]
    fn rules_restyle_selections_and_bonds_follow_their_atoms() {
        let mut representation = Representation::default();
        representation.add("licorice:A:2").unwrap();
        representation.add("ball-and-stick:resname GLY").unwrap();
        assert!(
            representation
                .add("ribbon")
                .unwrap_err()
                .to_string()
                .contains("spheres, ball-and-stick, licorice, cartoon, surface or hidden")
        );
        assert!(representation.add("licorice:resname").is_err());
        let mut b = crate::structure::StructureBuilder::with_capacity(6);
        b.begin_chain_in_segment("A", "");
        for (number, name) in [(1, "ALA"), (2, "GLY"), (3, "SER")] {
            b.begin_residue(crate::structure::ShortName::new(name), number, None);
            for k in 0..2 {
                let p = glam::Vec3::new(number as f32 * 3.0 + k as f32 * 1.5, 0.0, 0.0);
                b.push_atom(crate::structure::ShortName::new("C"), crate::structure::Element::C, p, 0.0, false);
            }
        }
        let structure = b.finish(1);
        let (styles, problems) = representation.atom_styles(&structure);
        // The later rule wins on residue 2.
        assert_eq!(
            styles.styles,
            [Style::Spheres, Style::Spheres, Style::BallAndStick, Style::BallAndStick, Style::Spheres, Style::Spheres]
        );
        assert!(problems.is_empty());
        representation.add("licorice:5").unwrap();
        assert_eq!(representation.atom_styles(&structure).1.len(), 1, "residue 5 is not there");
        representation.add("licorice:3").unwrap();
        // The texts read back as the same representation.
        let mut again = Representation::default();
        for text in representation.texts() {
            again.add(&text).unwrap();
        }
        assert_eq!(again, representation);
        let (styles, _) = representation.atom_styles(&structure);
        let drawn = representation.drawn_bonds(&[[0, 1], [1, 2], [2, 3], [3, 4], [4, 5]], |i| styles.styles[i]);
        assert_eq!(
            drawn,
            [
                DrawnBond { atoms: [2, 3], radius: 0.15 },
                DrawnBond { atoms: [3, 4], radius: 0.15 },
                DrawnBond { atoms: [4, 5], radius: 0.25 },
            ]
        );
    }

    #[test]
    fn polymers_open_as_cartoon_with_ligands_and_ions_and_the_rest_as_spheres() {
        let mut b = crate::structure::StructureBuilder::with_capacity(8);
        b.begin_chain_in_segment("A", "");
        for number in 1..=2 {
            b.begin_residue(crate::structure::ShortName::new("GLY"), number, None);
            let p = glam::Vec3::new(number as f32 * 3.8, 0.0, 0.0);
            b.push_atom(crate::structure::ShortName::new("CA"), crate::structure::Element::C, p, 0.0, false);
        }
        let polymer = b.finish(1);
        let sizes = StyleSizes { radius_scale: 0.5, ..Default::default() };
        let opening = Representation::opening(&polymer, sizes);
        assert_eq!(opening.texts(), ["cartoon"], "no ligand, no ion");
        assert_eq!(opening.sizes, sizes);
        let mut b = crate::structure::StructureBuilder::with_capacity(8);
        b.begin_chain_in_segment("A", "");
        for (number, name, atom, element) in
            [(1, "GLY", "CA", crate::structure::Element::C), (2, "GLY", "CA", crate::structure::Element::C)]
                .into_iter()
                .chain([(3, "ATP", "PG", crate::structure::Element::P), (4, "CA", "CA", crate::structure::Element::CA)])
                .chain([(5, "LIG", "CA", crate::structure::Element::C)])
        {
            b.begin_residue(crate::structure::ShortName::new(name), number, None);
            let p = glam::Vec3::new(number as f32 * 3.8, 0.0, 0.0);
            b.push_atom(crate::structure::ShortName::new(atom), element, p, 0.0, number > 2);
        }
        let structure = b.finish(1);
        let opening = Representation::opening(&structure, sizes);
        // The CA-only trace (VMD's `ligand`) stays cartoon; a HETATM ligand with a carbon
        // named CA is a ligand all the same.
        let ligands = "ball-and-stick:ligand and not residue 0 to 1";
        assert_eq!(opening.texts(), ["cartoon", ligands, "spheres:ion"]);
        let (styles, _) = opening.atom_styles(&structure);
        assert_eq!(
            styles.styles,
            [Style::Cartoon, Style::Cartoon, Style::BallAndStick, Style::Spheres, Style::BallAndStick]
        );
        let mut b = crate::structure::StructureBuilder::with_capacity(1);
        b.begin_chain_in_segment("W", "");
        b.begin_residue(crate::structure::ShortName::new("HOH"), 1, None);
        b.push_atom(crate::structure::ShortName::new("O"), crate::structure::Element::O, glam::Vec3::ZERO, 0.0, true);
        assert_eq!(Representation::opening(&b.finish(1), sizes), Representation { sizes, ..Default::default() });
    }

    #[test]
    fn cartoon_rules_keep_the_cartoon_under_later_styles_and_hidden_takes_it() {
        let mut representation = Representation::default();
        for text in ["cartoon", "licorice:resid 2", "hidden:resid 3", "spheres:resid 4"] {
            representation.add(text).unwrap();
        }
        assert!(representation.draws_cartoon() && representation.draws_bonds());
        let mut b = crate::structure::StructureBuilder::with_capacity(8);
        b.begin_chain_in_segment("A", "");
        for number in 1..=4 {
            b.begin_residue(crate::structure::ShortName::new("ALA"), number, None);
            for (k, name) in ["CA", "CB"].into_iter().enumerate() {
                let p = glam::Vec3::new(number as f32 * 3.8, k as f32 * 1.5, 0.0);
                b.push_atom(crate::structure::ShortName::new(name), crate::structure::Element::C, p, 0.0, false);
            }
        }
        let structure = b.finish(1);
        let (mut styles, problems) = representation.atom_styles(&structure);
        assert!(problems.is_empty());
        use Style::*;
        assert_eq!(styles.styles, [Cartoon, Cartoon, Licorice, Licorice, Hidden, Hidden, Spheres, Spheres]);
        assert_eq!(styles.cartoon, [true, true, true, true, false, false, true, true]);
        // Residue 1 with its side chain as sticks: its CA joins them.
        styles.styles[1] = Licorice;
        styles.join_side_chains(&[[0, 1], [2, 3], [6, 7]], |a| a % 2 == 0);
        assert_eq!(&styles.styles[..2], [Licorice, Licorice]);
        assert_eq!(styles.styles[6], Spheres, "spheres draw no bonds to join");
        assert_eq!(StyleSizes::default().atom_radius(Cartoon, 1.7), 0.0);
    }
}
