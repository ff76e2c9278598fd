//! Labels and distances drawn over an image (plain Rust, no Bevy): what they say and where
//! they are anchored ([`LabelSpec`], [`DistanceSpec`]), where they go on the image
//! ([`layout`]), and how their text and lines are drawn ([`text`], [`overlay`]).

pub mod format;
pub mod layout;
pub mod overlay;
pub mod text;

use crate::selection::{Selection, SelectionError};
use crate::structure::Structure;
use format::LabelFormat;
use glam::{DVec3, Vec3};
use thiserror::Error;

/// Why a label or a distance cannot be made.
#[derive(Debug, Error)]
pub enum AnnotateError {
    /// A format names a field there is not.
    #[error(
        "unknown label field {{{field}}} in {format:?} (the fields: {{resname}} {{resid}} {{chain}} {{name}} {{index}} {{element}})"
    )]
    UnknownField {
        /// The word between the braces.
        field: String,
        /// The whole format.
        format: String,
    },
    /// A selection does not parse, or (for a distance) selects nothing.
    #[error(transparent)]
    Selection(#[from] SelectionError),
}

/// `SEL[:FORMAT]`: which atoms are labelled and with what.
#[derive(Clone, Debug)]
pub struct LabelSpec {
    /// The atoms whose residues (or, for a per-atom format, themselves) are labelled.
    pub selection: Selection,
    /// What each label says.
    pub format: LabelFormat,
}

impl LabelSpec {
    /// Reads `SEL[:FORMAT]`. The format is what follows the last colon where that holds a
    /// field in braces (braces never occur in a selection); otherwise the whole text is a
    /// selection where it reads as one (`A:42` is the residue shorthand, `resid 10:20` a
    /// range), and failing that the text after the last colon is a format of free text.
    pub fn parse(text: &str) -> Result<Self, AnnotateError> {
        let split = text.rsplit_once(':');
        if let Some((selection, format)) = split.filter(|(_, f)| f.contains('{')) {
            return Ok(Self { selection: selection.parse()?, format: LabelFormat::parse(format)? });
        }
        let whole = match text.parse::<Selection>() {
            Ok(selection) => return Ok(Self { selection, format: LabelFormat::default() }),
            Err(e) => e,
        };
        match split.map(|(selection, format)| (selection.parse::<Selection>(), format)) {
            Some((Ok(selection), format)) => Ok(Self { selection, format: LabelFormat::parse(format)? }),
            _ => Err(whole.into()),
        }
    }

    /// The labels of `structure`: one per selected residue, at its CA (the atom nearest the
    /// residue's centre where it has none), or one per selected atom for a per-atom format.
    /// A selection that names no atom gives none.
    pub fn labels(&self, structure: &Structure) -> Vec<Label> {
        let atoms = self.selection.evaluate(structure);
        match self.format.per_atom() {
            true => atoms.indices().map(|atom| Label { atom, text: self.format.text(structure, atom) }).collect(),
            false => residue_labels(structure, &atoms.residues(structure), &self.format),
        }
    }
}

/// One label per residue (structure indices), anchored as [`LabelSpec::labels`] anchors them.
pub fn residue_labels(structure: &Structure, residues: &[u32], format: &LabelFormat) -> Vec<Label> {
    let anchors = residues.iter().map(|&r| residue_anchor(structure, r));
    anchors.map(|atom| Label { atom, text: format.text(structure, atom) }).collect()
}

/// The atom a residue's label is anchored at: its CA, or its atom nearest its centre.
fn residue_anchor(structure: &Structure, residue: u32) -> u32 {
    let range = structure.residues[residue as usize].atoms.clone();
    let atoms = &structure.atoms[range.start as usize..range.end as usize];
    if let Some(ca) = atoms.iter().position(|a| a.name.as_str() == "CA") {
        return range.start + ca as u32;
    }
    let centre = atoms.iter().map(|a| a.position).sum::<Vec3>() / atoms.len().max(1) as f32;
    let nearest = (0..atoms.len()).min_by(|&i, &j| {
        atoms[i].position.distance_squared(centre).total_cmp(&atoms[j].position.distance_squared(centre))
    });
    range.start + nearest.unwrap_or(0) as u32
}

/// One label: its text, anchored at an atom.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The anchor, a structure atom index.
    pub atom: u32,
    /// What it says.
    pub text: String,
}

/// `SEL1 SEL2`: a distance between two selections' centres.
#[derive(Clone, Debug)]
pub struct DistanceSpec {
    /// The first end's atoms.
    pub a: Selection,
    /// The second end's.
    pub b: Selection,
}

impl DistanceSpec {
    /// Reads the two selections.
    pub fn parse(a: &str, b: &str) -> Result<Self, AnnotateError> {
        Ok(Self { a: a.parse()?, b: b.parse()? })
    }

    /// The distance between `structure`'s atoms these select; an end that selects nothing is
    /// an error that says what the structure has.
    pub fn resolve(&self, structure: &Structure) -> Result<Distance, AnnotateError> {
        let a = self.a.atoms(structure)?.indices().collect();
        let b = self.b.atoms(structure)?.indices().collect();
        Ok(Distance { a, b })
    }
}

/// A distance between the centres of two sets of atoms (one atom each: the atoms').
#[derive(Clone, Debug, PartialEq)]
pub struct Distance {
    /// The first end's atoms, structure indices (never empty).
    pub a: Vec<u32>,
    /// The second end's.
    pub b: Vec<u32>,
}

impl Distance {
    /// The centres of the two ends, `position` giving each atom's (by structure index), Å,
    /// summed in f64 so that the centre of many atoms is as exact as NumPy's.
    pub fn centres(&self, position: impl Fn(u32) -> Vec3) -> [DVec3; 2] {
        let centre = |set: &[u32]| set.iter().map(|&i| position(i).as_dvec3()).sum::<DVec3>() / set.len().max(1) as f64;
        [centre(&self.a), centre(&self.b)]
    }

    /// Its length, `position` giving each atom's, Å.
    pub fn length(&self, position: impl Fn(u32) -> Vec3) -> f64 {
        let [a, b] = self.centres(position);
        a.distance(b)
    }

    /// How a figure writes its length: one decimal, as PyMOL and the viewer's line show it.
    pub fn caption(length: f64) -> String {
        format!("{length:.1} Å")
    }
}

/// Labels and distances as asked for (`--label`, `--distance`), before a structure resolves
/// them.
#[derive(Clone, Debug, Default)]
pub struct AnnotationSpecs {
    /// Each `--label` text and what it says.
    pub labels: Vec<(String, LabelSpec)>,
    /// Each `--distance`.
    pub distances: Vec<DistanceSpec>,
    /// `--label-occluded`.
    pub show_occluded: bool,
}

impl AnnotationSpecs {
    /// The annotations on `structure`, and a warning for each label that names no atom there;
    /// a distance whose end selects nothing is an error (`--distance: ...`).
    pub fn resolve(&self, structure: &Structure) -> Result<(Annotations, Vec<String>), String> {
        let mut warnings = Vec::new();
        let mut labels = Vec::new();
        for (text, spec) in &self.labels {
            let found = spec.labels(structure);
            if found.is_empty() {
                warnings.push(format!("--label {text:?} names no atom: nothing labelled"));
            }
            labels.extend(found);
        }
        let distances = self.distances.iter().map(|d| d.resolve(structure)).collect::<Result<_, _>>();
        let distances = distances.map_err(|e| format!("--distance: {e}"))?;
        Ok((Annotations { labels, distances, show_occluded: self.show_occluded }, warnings))
    }
}

/// What is drawn over an image: labels and distances, resolved against one structure.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Annotations {
    /// Labels, anchored at atoms.
    pub labels: Vec<Label>,
    /// Distances, between atoms' centres.
    pub distances: Vec<Distance>,
    /// Show labels whose anchor the molecule hides (`--label-occluded`).
    pub show_occluded: bool,
}

impl Annotations {
    /// Whether there is nothing to draw.
    pub fn is_empty(&self) -> bool {
        self.labels.is_empty() && self.distances.is_empty()
    }
}

#[cfg(test)]
mod tests;
