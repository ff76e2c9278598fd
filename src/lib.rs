//! molfocus: a molecular viewer whose signature is object-based depth of field.
//!
//! Data flows one way: a file becomes a [`structure::Structure`] (plain Rust), the structure
//! becomes atom entities ([`scene`]), the renderer extracts them to the GPU and draws them
//! with its own impostor pass ([`render`]). The window app ([`app`]) and the headless
//! renderer ([`headless`]) compose the same plugins.

pub mod annotate;
pub mod app;
pub mod cli;
pub mod compression;
pub mod focus;
pub mod headless;
pub mod interact;
pub mod movie;
pub mod occlusion;
pub mod optics;
pub mod pbc;
pub mod pixels;
pub mod playback;
pub mod primitive;
pub mod render;
pub mod representation;
pub mod scene;
pub mod secondary;
pub mod selection;
pub mod spatial;
pub mod structure;
pub mod surface;
pub mod trajectory;
pub mod ui;

use bevy::app::{PluginGroup, PluginGroupBuilder};

/// What every molfocus app has, windowed or not: the molecule in the ECS, its renderer,
/// trajectory playback and movies played on their own clock (so the window's preview and the
/// offline recorder show a movie through the same systems).
pub struct MolfocusPlugins;

impl PluginGroup for MolfocusPlugins {
    fn build(self) -> PluginGroupBuilder {
        PluginGroupBuilder::start::<Self>()
            .add(scene::ScenePlugin)
            .add(render::MoleculeRenderPlugin)
            .add(playback::PlaybackPlugin)
            .add(movie::play::MoviePlayPlugin)
    }
}
