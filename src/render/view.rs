//! What a camera shares with every pass: that it draws the molecule, and how; and the count of
//! frames drawn, which both worlds read.

use super::gpu_types::Shading;
use bevy::prelude::*;
use std::sync::Arc;
use std::sync::atomic::AtomicU64;

/// Frames in which the impostor pass drew atoms into some view, shared by both worlds (the app
/// waits on it before a screenshot).
#[derive(Resource, Clone, Default)]
pub struct DrawnFrames(pub Arc<AtomicU64>);

/// Put on a camera to draw the molecule in it.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct MoleculeView {
    /// Flat or lit.
    pub shading: Shading,
    /// Marks where the focal plane cuts the atoms (shaders/focal_plane.wgsl).
    pub show_focal_plane: bool,
}
