//! The sharp pass's shader (`sharp.wgsl`): every primitive as its kind ray-casts it through the
//! pinhole, no depth of field. The coverage room draws it for views without depth of field
//! (and for Bevy's blur of the sharp image), the reference once per lens sample.

use bevy::asset::embedded_asset;
use bevy::prelude::*;

/// Where the primitive pipeline finds the sharp pass's shader.
pub const SHADER: &str = "embedded://molfocus/render/sharp/sharp.wgsl";

/// Embeds the sharp pass's shader.
pub struct SharpPlugin;

impl Plugin for SharpPlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "sharp.wgsl");
    }
}
