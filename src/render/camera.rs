//! The one camera setup every molfocus view uses, windowed or headless: the look-at camera of
//! `optics`, exact colours (no tonemapping, no dithering, no MSAA: the impostors' silhouettes
//! come from the ray cast, and renders must compare pixel for pixel with other renderers), and
//! colour and depth textures that can be copied out.

use super::gpu_types::Shading;
use super::view::MoleculeView;
use crate::optics::{LookAt, NEAR_PLANE_ANGSTROM};
use bevy::camera::CameraMainTextureUsages;
use bevy::core_pipeline::tonemapping::{DebandDither, Tonemapping};
use bevy::prelude::*;
use bevy::render::render_resource::TextureUsages;

/// A molecule camera looking as `look` does: the components every molfocus view has.
pub fn molecule_camera(look: &LookAt, shading: Shading, background: [u8; 3]) -> impl Bundle {
    (
        Camera3d {
            // Copied out by captures, sampled by Bevy's depth of field.
            depth_texture_usages: (TextureUsages::RENDER_ATTACHMENT
                | TextureUsages::COPY_SRC
                | TextureUsages::TEXTURE_BINDING)
                .into(),
            ..default()
        },
        Camera { clear_color: ClearColorConfig::Custom(background_color(background)), ..default() },
        projection(look),
        look_transform(look),
        Msaa::Off,
        Tonemapping::None,
        DebandDither::Disabled,
        CameraMainTextureUsages(
            TextureUsages::RENDER_ATTACHMENT | TextureUsages::TEXTURE_BINDING | TextureUsages::COPY_SRC,
        ),
        MoleculeView { shading, ..default() },
    )
}

/// An sRGB colour.
pub fn background_color(rgb: [u8; 3]) -> Color {
    Color::srgb_u8(rgb[0], rgb[1], rgb[2])
}

/// The perspective projection of `look` (field of view, our near plane).
pub fn projection(look: &LookAt) -> Projection {
    Projection::Perspective(PerspectiveProjection {
        fov: look.fov_y_degrees.to_radians(),
        near: NEAR_PLANE_ANGSTROM,
        ..default()
    })
}

/// The camera transform of `look`.
pub fn look_transform(look: &LookAt) -> Transform {
    Transform::from_translation(look.eye).looking_at(look.target, look.up)
}

/// The colour a render-world view clears to (its background), linear.
pub fn extracted_background(camera: &bevy::render::camera::ExtractedCamera) -> LinearRgba {
    match camera.clear_color {
        ClearColorConfig::Custom(color) => color.to_linear(),
        _ => LinearRgba::BLACK,
    }
}
