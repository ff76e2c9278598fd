//! The WGSL sources in shaders/, embedded in the binary and registered under fixed handles so
//! that pipelines can name them and `#import` finds the libraries.

use bevy::asset::{Assets, Handle, uuid_handle};
use bevy::prelude::*;
use bevy::shader::Shader;

/// Every shader: its handle, its path under shaders/ and its source. Import libraries first.
pub const SHADERS: &[(Handle<Shader>, &str, &str)] = &[
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a01"), "sphere.wgsl", include_str!("../../shaders/sphere.wgsl")),
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a02"), "shading.wgsl", include_str!("../../shaders/shading.wgsl")),
    (IMPOSTOR_SHADER, "impostor.wgsl", include_str!("../../shaders/impostor.wgsl")),
];

pub const IMPOSTOR_SHADER: Handle<Shader> = uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a10");

pub fn register_shaders(app: &mut App) {
    let mut shaders = app.world_mut().resource_mut::<Assets<Shader>>();
    for (handle, path, source) in SHADERS {
        // UUID handles never fail to insert.
        let _ = shaders.insert(handle.id(), Shader::from_wgsl(*source, format!("shaders/{path}")));
    }
}
