//! The molecule in the ECS: a loaded [`Molecule`] becomes chain, residue and atom entities
//! (`spawn_molecule`, listed in [`MoleculeEntities`]), which are styled (colour, radius) by `restyle_atoms`. Systems that
//! change atom components bump [`AtomRevision`]; the renderer re-extracts only then, so an
//! unchanged scene costs no per-atom work per frame.

pub mod annotations;
pub mod cartoon;
pub mod components;
pub mod occlusion;
pub mod palette;
pub mod ray_cast;
pub mod secondary;
pub mod surface;

pub use annotations::{PendingDistance, SceneAnnotations};
pub use cartoon::CartoonShape;
pub use components::*;
pub use occlusion::{AmbientOcclusion, AtomOcclusion};
pub use palette::{ColorScheme, Palette, highlighted};
pub use secondary::{FrameSecondary, SecondaryPerFrame};
pub use surface::SurfaceShape;

use crate::pbc::{PbcMode, Periodic, PeriodicFrames};
use crate::primitive::cylinder::DrawnBond;
use crate::representation::cartoon::Trace;
use crate::representation::style::{AtomStyles, Representation, Style};
use crate::secondary::{SecondarySource, secondary_structure};
use crate::structure::{Loaded, SecondaryStructure, Structure};
use crate::trajectory::{Trajectory, TrajectoryError};
use bevy::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The structure on screen and where it came from.
#[derive(Resource, Clone)]
pub struct Molecule {
    /// The structure, shared with the renderer and the workers.
    pub structure: Arc<Structure>,
    /// File name shown to the user.
    pub name: String,
    /// What the reader tolerated.
    pub warnings: Vec<String>,
    /// The file it was read from, if any (a multi-model file plays as a trajectory).
    pub path: Option<PathBuf>,
    /// How molecules crossing the periodic box are shown (`--pbc`): applied to the structure's
    /// own coordinates and to every trajectory frame opened over it.
    pub periodic: Option<Arc<Periodic>>,
    /// Whether its periodic-box note was taken ([`Molecule::take_pbc_note`]); shared by its
    /// clones, so that a molecule shown again (a script's next image) is not noted again.
    pub pbc_noted: Arc<AtomicBool>,
}

impl Molecule {
    /// The structure as read, named for the user; no file (see [`Molecule::with_path`]).
    pub fn new(name: impl Into<String>, loaded: Loaded) -> Self {
        Self { warnings: loaded.warnings, ..Self::of_structure(name, Arc::new(loaded.structure)) }
    }

    /// A structure built in memory (a script's columns), named for the user; no file.
    pub fn of_structure(name: impl Into<String>, structure: Arc<Structure>) -> Self {
        Self {
            structure,
            name: name.into(),
            warnings: Vec::new(),
            path: None,
            periodic: None,
            pbc_noted: Arc::default(),
        }
    }

    /// The same molecule, read from this file.
    pub fn with_path(self, path: impl Into<PathBuf>) -> Self {
        Self { path: Some(path.into()), ..self }
    }

    /// The same molecule with its atoms at `positions` (structure order, Å; as many as atoms).
    pub fn with_positions(self, positions: &[Vec3]) -> Self {
        let mut structure = (*self.structure).clone();
        for (atom, &p) in structure.atoms.iter_mut().zip(positions) {
            atom.position = p;
        }
        Self { structure: Arc::new(structure), ..self }
    }

    /// The same molecule with `mode` applied to its coordinates (in its own box) and to the
    /// frames of every trajectory opened over it ([`Molecule::open_trajectory`]). A structure
    /// without a box keeps its coordinates ([`Molecule::take_pbc_note`] says so); its trajectories'
    /// frames are made whole in the boxes they state.
    /// Asking again for the mode a molecule is shown in changes nothing.
    pub fn with_pbc(self, mode: &PbcMode) -> Result<Self, String> {
        if self.periodic.as_ref().map_or(&PbcMode::AsRead, |p| &p.mode) == mode {
            return Ok(self);
        }
        let Some(periodic) = Periodic::new(&self.structure, mode)? else {
            return Ok(Self { periodic: None, ..self });
        };
        let mut structure = (*self.structure).clone();
        if structure.cell.is_some() {
            let mut positions: Vec<Vec3> = structure.atoms.iter().map(|a| a.position).collect();
            periodic.apply(&mut positions, None)?;
            structure.atoms.iter_mut().zip(positions).for_each(|(atom, p)| atom.position = p);
        }
        Ok(Self { structure: Arc::new(structure), periodic: Some(Arc::new(periodic)), ..self })
    }

    /// What to tell the user about the periodic box, where there is something to tell: that
    /// the file's coordinates cut molecules at the box and no `--pbc` mode makes them whole (how
    /// many, and the option that does), or that `--pbc` was asked of a file that states no box.
    /// Worked out and told once per molecule: later calls (on it or its clones) return `None`.
    pub fn take_pbc_note(&self) -> Option<String> {
        if self.pbc_noted.swap(true, Ordering::Relaxed) {
            return None;
        }
        if let Some(periodic) = &self.periodic {
            return self.structure.cell.is_none().then(|| {
                format!(
                    "{}: the file states no periodic box (a GRO box line, CRYST1, _cell), so --pbc {} leaves its coordinates as they are; trajectory frames are made whole in the boxes they state",
                    self.name, periodic.mode
                )
            });
        }
        let broken = crate::pbc::broken_molecules(&self.structure);
        (broken.molecules > 0).then(|| {
            format!(
                "{}: {} molecule(s) cross the periodic box and are drawn in pieces ({} bonds cut, {} of them in molecules of more than one residue); --pbc whole draws them whole",
                self.name, broken.molecules, broken.cut_bonds, broken.polymer_cut_bonds
            )
        })
    }

    /// Opens a trajectory of this molecule, its frames shown as [`Molecule::with_pbc`] asked.
    pub fn open_trajectory(&self, path: &Path) -> Result<Trajectory, TrajectoryError> {
        let trajectory = crate::trajectory::open(path, self.structure.atoms.len())?;
        Ok(match &self.periodic {
            Some(periodic) => PeriodicFrames::wrap(trajectory, periodic.clone()),
            None => trajectory,
        })
    }

    /// The same molecule with DSSP's secondary structure in place of the file's where
    /// `source` asks for it (the words helix, sheet and coil and `--color ss` read it).
    pub fn with_secondary(self, source: SecondarySource) -> Self {
        if source != SecondarySource::Dssp {
            return self;
        }
        let mut structure = (*self.structure).clone();
        structure.secondary = Some(crate::secondary::dssp::assign(&structure));
        Self { structure: Arc::new(structure), ..self }
    }
}

/// How the viewer shows every molecule it opens across its periodic box (`--pbc`; the panel
/// changes it, and the molecule on screen is opened again in the new mode).
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct PbcChoice(pub PbcMode);

/// Why the last requested file is not on screen; shown in the window instead of crashing.
#[derive(Resource, Default, Clone)]
pub struct LoadProblem(pub Option<String>);

/// How the atoms are coloured.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct Coloring(pub ColorScheme);

/// How the atoms and bonds are drawn: styles, selections restyled, sizes.
#[derive(Resource, Clone, Debug, Default, PartialEq, Deref, DerefMut)]
pub struct MoleculeStyle(pub Representation);

/// Whether each new molecule takes its opening look ([`Representation::opening`]: cartoon with
/// ligands and ions for polymers, spheres otherwise), as the viewer does where no `--style` was
/// given; off, the style stays what it was.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpeningLook(pub bool);

/// The bonds the styles draw, for the renderer (and picking): a molecule-level list, not
/// entities, 12 bytes a bond.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct DrawnBonds(pub Vec<DrawnBond>);

/// Something worked out once per structure (its perceived bonds, its secondary structure),
/// when a style first needs it.
struct PerStructure<T>(Option<(Arc<Structure>, T)>);

impl<T> Default for PerStructure<T> {
    fn default() -> Self {
        Self(None)
    }
}

impl<T> PerStructure<T> {
    fn of(&mut self, structure: &Arc<Structure>, make: impl FnOnce(&Structure) -> T) -> &T {
        if !self.0.as_ref().is_some_and(|(s, _)| Arc::ptr_eq(s, structure)) {
            self.0 = Some((structure.clone(), make(structure)));
        }
        &self.0.as_ref().expect("set above").1
    }
}

/// The structure's bonds (as pairs) and its secondary structure, each worked out once, when a
/// style (or a colouring) first needs it.
#[derive(Resource, Default)]
struct Perceived {
    bonds: PerStructure<Vec<[u32; 2]>>,
    secondary: PerStructure<Vec<SecondaryStructure>>,
}

impl PerStructure<Vec<[u32; 2]>> {
    fn bonds(&mut self, structure: &Arc<Structure>) -> &[[u32; 2]] {
        self.of(structure, |structure| {
            let bonds = crate::representation::bonds::perceive(structure);
            if let Some(warning) = bonds.warning() {
                warn!("{warning}");
            }
            bonds.pairs
        })
    }
}

impl PerStructure<Vec<SecondaryStructure>> {
    /// The file's secondary structure, DSSP's where it has none (or where `--ss dssp` put
    /// DSSP's in the structure).
    fn secondary(&mut self, structure: &Arc<Structure>) -> &[SecondaryStructure] {
        self.of(structure, |structure| secondary_structure(structure, SecondarySource::File).0)
    }
}

/// Where what the scene derives from the atoms at length (their ambient occlusion, the
/// surfaces) is worked out: in the frame that needs it (headless, deterministic), or on a
/// worker thread (the window), shown when done.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WorkTiming {
    /// In the frame that needs it.
    #[default]
    Immediate,
    /// On a worker thread, shown when done.
    Background,
}

/// Atoms (structure indices) drawn with the selection tint.
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq)]
pub struct Highlight(pub Vec<u32>);

/// Counters that move whenever atom components (or the drawn bonds) change, so consumers
/// (extraction to the GPU) can skip all per-atom work while nothing does. `geometry` covers
/// positions and radii.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct AtomRevision {
    /// Positions and radii.
    pub geometry: u64,
    /// Colours.
    pub colors: u64,
    /// Ambient occlusion.
    pub occlusion: u64,
    /// The drawn bonds ([`DrawnBonds`]).
    pub bonds: u64,
    /// The cartoon ([`CartoonShape`]): its nodes, segments and colours.
    pub cartoon: u64,
    /// The surfaces' grids ([`SurfaceShape`]).
    pub surface: u64,
    /// The surfaces' colours.
    pub surface_colors: u64,
}

/// A sphere around every atom as it is now (centre, radius in Å, radii included), for the
/// lens readout; follows trajectory frames.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct AtomBounds(pub Option<(Vec3, f32)>);

/// The entities of the molecule on screen, each list in structure-index order: atom `i` of the
/// structure (and of the GPU buffers) is `atoms[i]`, residue `r`'s atoms are
/// `atoms[residues[r].atoms]` of the structure.
#[derive(Resource, Default)]
pub struct MoleculeEntities {
    /// Atom entities, by structure index.
    pub atoms: Vec<Entity>,
    /// Residue entities, by structure index.
    pub residues: Vec<Entity>,
    /// Chain entities, by structure index.
    pub chains: Vec<Entity>,
}

/// Where the atoms are now, by structure index: the molecule's atom entities' positions.
#[derive(bevy::ecs::system::SystemParam)]
pub struct AtomPositions<'w, 's> {
    entities: Res<'w, MoleculeEntities>,
    atoms: Query<'w, 's, &'static AtomPosition>,
}

impl AtomPositions<'_, '_> {
    /// Atom `atom`'s position, Å, if the molecule on screen has it.
    pub fn get(&self, atom: u32) -> Option<Vec3> {
        Some(self.atoms.get(*self.entities.atoms.get(atom as usize)?).ok()?.0)
    }
}

/// The steps of turning a molecule into entities.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum SceneSystems {
    /// A new molecule's entities are spawned.
    Spawn,
    /// Colours, radii and highlight are applied.
    Style,
}

/// The molecule as entities: spawning, styling, bounds and occlusion.
pub struct ScenePlugin;

impl Plugin for ScenePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<Coloring>()
            .init_resource::<MoleculeStyle>()
            .init_resource::<OpeningLook>()
            .init_resource::<DrawnBonds>()
            .init_resource::<Perceived>()
            .init_resource::<CartoonShape>()
            .init_resource::<SurfaceShape>()
            .init_resource::<surface::SurfaceWork>()
            .init_resource::<SecondaryPerFrame>()
            .init_resource::<FrameSecondary>()
            .init_resource::<AtomRevision>()
            .init_resource::<MoleculeEntities>()
            .init_resource::<SceneAnnotations>()
            .init_resource::<PendingDistance>()
            .init_resource::<LoadProblem>()
            .init_resource::<Highlight>()
            .init_resource::<AtomBounds>()
            .init_resource::<AmbientOcclusion>()
            .init_resource::<WorkTiming>()
            .init_resource::<occlusion::OcclusionState>()
            .configure_sets(PostUpdate, (SceneSystems::Spawn, SceneSystems::Style).chain())
            .add_systems(
                PostUpdate,
                (
                    (take_opening_look, spawn_molecule)
                        .chain()
                        .run_if(resource_exists_and_changed::<Molecule>)
                        .in_set(SceneSystems::Spawn),
                    secondary::assign_frame_secondary.after(SceneSystems::Spawn).before(SceneSystems::Style),
                    restyle_atoms.run_if(style_inputs_changed).in_set(SceneSystems::Style),
                    measure_atom_bounds.after(SceneSystems::Style),
                    cartoon::build_cartoon.after(SceneSystems::Style),
                    surface::build_surfaces.after(SceneSystems::Style),
                    occlusion::update_ambient_occlusion.after(cartoon::build_cartoon),
                ),
            );
    }
}

/// Replaces the entities of the previous molecule with those of the current one. Colours and
/// radii are left to `restyle_atoms`, which runs right after.
fn spawn_molecule(world: &mut World) {
    let previous = std::mem::take(&mut *world.resource_mut::<MoleculeEntities>());
    for entity in previous.atoms.into_iter().chain(previous.residues).chain(previous.chains) {
        world.despawn(entity);
    }
    let structure = world.resource::<Molecule>().structure.clone();
    let chains: Vec<Entity> = (0..structure.chains.len() as u32).map(|i| world.spawn(ChainIndex(i)).id()).collect();
    let residues: Vec<Entity> = world
        .spawn_batch(
            structure
                .residues
                .iter()
                .enumerate()
                .map(|(i, r)| (ResidueIndex(i as u32), InChain(chains[r.chain as usize]))),
        )
        .collect();
    let atoms: Vec<Entity> = world
        .spawn_batch(structure.atoms.iter().enumerate().map(|(i, a)| {
            (
                AtomIndex(i as u32),
                AtomElement(a.element),
                AtomPosition(a.position),
                AtomRadius(0.0),
                AtomColor([0; 4]),
                AtomOcclusion::default(),
                InResidue(residues[a.residue as usize]),
            )
        }))
        .collect();
    *world.resource_mut::<MoleculeEntities>() = MoleculeEntities { atoms, residues, chains };
    let mut revision = world.resource_mut::<AtomRevision>();
    revision.geometry += 1;
    revision.colors += 1;
}

fn take_opening_look(molecule: Res<Molecule>, opening: Res<OpeningLook>, mut style: ResMut<MoleculeStyle>) {
    if opening.0 {
        let look = Representation::opening(&molecule.structure, style.sizes);
        style.set_if_neq(MoleculeStyle(look));
    }
}

fn style_inputs_changed(
    molecule: Option<Res<Molecule>>,
    coloring: Res<Coloring>,
    style: Res<MoleculeStyle>,
    highlight: Res<Highlight>,
    frame_secondary: Res<FrameSecondary>,
) -> bool {
    molecule.is_some_and(|m| m.is_changed())
        || coloring.is_changed()
        || style.is_changed()
        || highlight.is_changed()
        || frame_secondary.is_changed()
}

fn restyle_atoms(
    molecule: Option<Res<Molecule>>,
    coloring: Res<Coloring>,
    style: Res<MoleculeStyle>,
    highlight: Res<Highlight>,
    mut revision: ResMut<AtomRevision>,
    mut perceived: ResMut<Perceived>,
    mut drawn: ResMut<DrawnBonds>,
    mut cartoon: ResMut<CartoonShape>,
    mut surfaces: ResMut<SurfaceShape>,
    frame_secondary: Res<FrameSecondary>,
    mut atoms: Query<(&AtomIndex, &AtomElement, &mut AtomColor, &mut AtomRadius)>,
) {
    let Some(molecule) = molecule else { return };
    let structure = &molecule.structure;
    let reshaped = molecule.is_changed() || style.is_changed();
    let Perceived { bonds: perceived_bonds, secondary: perceived_secondary } = &mut *perceived;
    // This frame's secondary structure (`--ss-per-frame`), or the structure's, where the
    // cartoon or the colours need one.
    let needs_secondary = style.draws_cartoon() || coloring.0 == ColorScheme::SecondaryStructure;
    let secondary: &[SecondaryStructure] = match &frame_secondary.0 {
        Some(frame) if frame.len() == structure.residues.len() => frame,
        _ if needs_secondary => perceived_secondary.secondary(structure),
        _ => &[],
    };
    // A rule that selects nothing here restyles nothing (the command line reports it).
    let mut styles = AtomStyles::default();
    if !style.rules.is_empty() || style.draws_cartoon() || style.base == Style::Surface {
        styles = style.atom_styles(structure).0;
    }
    if reshaped {
        surfaces.set_groups(styles.surfaces());
    }
    if reshaped || frame_secondary.is_changed() {
        let trace = if style.draws_cartoon() {
            Trace::new(structure, secondary, |a| styles.cartoon[a as usize])
        } else {
            Trace::default()
        };
        cartoon.set_trace(trace);
    }
    if style.draws_bonds() && style.draws_cartoon() {
        let mut on_trace = vec![false; structure.atoms.len()];
        cartoon.trace.atoms().for_each(|a| on_trace[a as usize] = true);
        styles.join_side_chains(perceived_bonds.bonds(structure), |a| on_trace[a as usize]);
    }
    let style_of = |i: usize| styles.styles.get(i).copied().unwrap_or(style.base);
    let palette = Palette::with_secondary(structure, coloring.0, secondary);
    let mut highlighted_atom = vec![false; structure.atoms.len()];
    for &a in &highlight.0 {
        if let Some(flag) = highlighted_atom.get_mut(a as usize) {
            *flag = true;
        }
    }
    atoms.par_iter_mut().for_each(|(index, element, mut color, mut radius)| {
        let i = index.0 as usize;
        let base = palette.color(i);
        color.0 = if highlighted_atom[i] { highlighted(base) } else { base };
        radius.0 = style.sizes.atom_radius(style_of(i), element.0.vdw_radius_angstrom());
    });
    // A new colouring or selection moves no sphere: the draw orders stay.
    if reshaped {
        revision.geometry += 1;
        let bonds = if style.draws_bonds() {
            style.drawn_bonds(perceived_bonds.bonds(structure), style_of)
        } else {
            Vec::new()
        };
        if drawn.0 != bonds {
            drawn.0 = bonds;
            revision.bonds += 1;
        }
    }
    revision.colors += 1;
}

fn measure_atom_bounds(
    revision: Res<AtomRevision>,
    atoms: Query<(&AtomPosition, &AtomRadius)>,
    mut bounds: ResMut<AtomBounds>,
    mut measured: Local<Option<u64>>,
) {
    if *measured == Some(revision.geometry) {
        return;
    }
    *measured = Some(revision.geometry);
    let boxed = atoms.iter().fold(None, |acc: Option<(Vec3, Vec3, f32)>, (p, r)| {
        let (lo, hi, big) = acc.unwrap_or((p.0, p.0, 0.0));
        Some((lo.min(p.0), hi.max(p.0), big.max(r.0)))
    });
    // The box's circumsphere: one pass, and never smaller than the true bound.
    bounds.0 = boxed.map(|(lo, hi, big)| ((lo + hi) * 0.5, (hi - lo).length() * 0.5 + big));
}
