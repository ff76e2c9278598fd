//! The cartoon's cross-sections: round (coil, turns, nucleic acids) and the ribbons' elliptic
//! ones.

use super::*;

/// A cross-section of the curve: half its width and half its thickness, Å (equal: round).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Half the width, Å.
    pub half_width: f32,
    /// Half the thickness, Å.
    pub half_thickness: f32,
}

impl Section {
    pub(super) const COIL: Section = Section { half_width: COIL_RADIUS, half_thickness: COIL_RADIUS };
    pub(super) const RIBBON: Section = Section { half_width: RIBBON_HALF_WIDTH, half_thickness: RIBBON_HALF_THICKNESS };
    pub(super) const ARROW: Section = Section { half_width: ARROW_HALF_WIDTH, half_thickness: RIBBON_HALF_THICKNESS };

    /// Half-width `half_width`, as thin for its width as `self`.
    pub(super) fn scaled_to(self, half_width: f32) -> Section {
        Section { half_width, half_thickness: half_width * self.half_thickness / self.half_width }
    }

    pub(super) fn is_round(self) -> bool {
        self.half_width == self.half_thickness
    }
}
