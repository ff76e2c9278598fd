//! The cartoon: a smooth backbone curve through each polymer chain's trace atoms (CA; P for
//! nucleic acids). Coil, turns and nucleic acids are a round tube of ray-cast spheres joined by
//! cylinders; helices and strands are flat ribbons of ray-cast elliptic capsules
//! ([`crate::primitive::ribbon::RibbonSection`], the ribbon kind), each strand ending in an arrow head. Every
//! depth-of-field pass draws both exactly as it draws atoms and bonds. Plain Rust.
//!
//! Two stages: [`Trace`] (per structure and style: which atoms the curve runs through, in runs
//! without a gap, each residue's piece of secondary structure and the atoms that orient its
//! ribbon), then [`Cartoon::build`] (per frame: the curve through the trace atoms' current
//! positions).
//!
//! Three rooms: `section` (the cross-sections, round and elliptic), `trace` (which atoms the
//! curve runs through) and `curve` (the spline through them, cut into nodes and segments).

mod curve;
mod section;
mod trace;

pub use curve::*;
pub use section::*;
pub use trace::*;

/// Curve segments a residue of tube: the curve is cut into this many segments between two
/// trace atoms.
pub const SEGMENTS_PER_RESIDUE: u32 = 6;
/// A ribbon twists (a helix's faces the helix's outside, a strand's turns with its sheet), and
/// each of its straight segments keeps one orientation, so that its edge steps by its
/// half-width times the twist at every joint; a span with a ribbon is cut this many times finer,
/// which makes each step as much smaller.
pub const RIBBON_REFINEMENT: u32 = 2;
/// Radius of coil, turns and nucleic-acid backbones, Å.
pub const COIL_RADIUS: f32 = 0.25;
/// Half the width of helices' and strands' ribbons, Å (ChimeraX's are 2 Å wide).
pub const RIBBON_HALF_WIDTH: f32 = 1.0;
/// Half the thickness of the ribbons, Å (ChimeraX's are 0.4 Å thick).
pub const RIBBON_HALF_THICKNESS: f32 = 0.2;
/// Half the width of an arrow head's base (the last residue of a strand), Å: it tapers to the
/// next residue's section.
pub const ARROW_HALF_WIDTH: f32 = 1.8;

#[cfg(test)]
mod tests;
