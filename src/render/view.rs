//! What a camera shares with every pass: that it draws the molecule, and how; the count of
//! frames drawn, which both worlds read; how a room's per-view state leaves a view; and the
//! shape of the rooms' own view-sized textures.

use super::gpu_types::Shading;
use crate::optics::Outline;
use bevy::prelude::*;
use bevy::render::extract_component::ExtractComponent;
use bevy::render::render_resource::{Extent3d, TextureDescriptor, TextureDimension, TextureFormat, TextureUsages};
use std::sync::Arc;
use std::sync::atomic::AtomicU64;

/// Frames in which the impostor pass drew atoms into some view, shared by both worlds (the app
/// waits on it before a screenshot).
#[derive(Resource, Clone, Default)]
pub struct DrawnFrames(pub Arc<AtomicU64>);

/// Put on a camera to draw the molecule in it.
#[derive(Component, Clone, Copy, Debug, Default, ExtractComponent)]
pub struct MoleculeView {
    /// Flat or lit.
    pub shading: Shading,
    /// Marks where the focal plane cuts the atoms (shaders/focal_plane.wgsl).
    pub show_focal_plane: bool,
    /// Outlines, drawn as every primitive's halo ([`crate::optics::outline`]).
    pub outline: Option<Outline>,
}

/// Takes a room's per-view render state `S` off a view when the view loses `C` (the camera's
/// component taken off in the main world, or the view despawned), so that each room declares
/// its own cleanup where it declares its state, as Bevy's lights do with observers.
/// Register it in the render world: `render_app.world_mut().add_observer(remove_with::<C, S>)`.
pub fn remove_with<C: Component, S: Bundle>(removed: On<Remove, C>, mut commands: Commands) {
    if let Ok(mut view) = commands.get_entity(removed.entity) {
        view.try_remove::<S>();
    }
}

/// A view-sized (or layer-sized) 2D texture of one sample and one mip level, as the modes'
/// own targets are.
pub fn plain_texture(
    label: &'static str,
    size: UVec2,
    format: TextureFormat,
    usage: TextureUsages,
) -> TextureDescriptor<'static> {
    TextureDescriptor {
        label: Some(label),
        size: Extent3d { width: size.x, height: size.y, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    }
}
