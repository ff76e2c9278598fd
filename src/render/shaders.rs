//! The WGSL sources in shaders/, embedded in the binary and registered under fixed handles so
//! that pipelines can name them and `#import` finds the libraries.

use super::gpu_types::BOND_ORDER_BIT;
use super::gpu_types::Shading;
use super::gpu_types::lens_mask_counter_words;
use crate::occlusion::Occlusion;
use crate::optics::MAX_LENS_MASK_SAMPLES;
use crate::optics::MEAN_NORMAL_ROWS;
use crate::optics::SHARP_COC_INVERSE;
use crate::optics::lens_pattern::LENS_GRID;
use bevy::asset::{Assets, Handle, uuid_handle};
use bevy::prelude::*;
use bevy::shader::{Shader, ShaderDefVal};

/// Every shader: its handle, its path under shaders/ and its source. Import libraries first,
/// each after the libraries it imports.
pub const SHADERS: &[(Handle<Shader>, &str, &str)] = &[
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a01"), "sphere.wgsl", include_str!("../../shaders/sphere.wgsl")),
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a02"), "shading.wgsl", include_str!("../../shaders/shading.wgsl")),
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a03"), "atoms.wgsl", include_str!("../../shaders/atoms.wgsl")),
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a04"), "optics.wgsl", include_str!("../../shaders/optics.wgsl")),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a05"),
        "focal_plane.wgsl",
        include_str!("../../shaders/focal_plane.wgsl"),
    ),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a06"),
        "lens_mask_params.wgsl",
        include_str!("../../shaders/lens_mask_params.wgsl"),
    ),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a08"),
        "lens_mask_bindings.wgsl",
        include_str!("../../shaders/lens_mask_bindings.wgsl"),
    ),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a07"),
        "lens_average.wgsl",
        include_str!("../../shaders/lens_average.wgsl"),
    ),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a09"),
        "cylinder.wgsl",
        include_str!("../../shaders/cylinder.wgsl"),
    ),
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a0a"), "bonds.wgsl", include_str!("../../shaders/bonds.wgsl")),
    (IMPOSTOR_SHADER, "impostor.wgsl", include_str!("../../shaders/impostor.wgsl")),
    (COVERAGE_SHADER, "coverage.wgsl", include_str!("../../shaders/coverage.wgsl")),
    (ACCUMULATE_SHADER, "accumulate.wgsl", include_str!("../../shaders/accumulate.wgsl")),
    (LENS_MASK_SHADER, "lens_mask.wgsl", include_str!("../../shaders/lens_mask.wgsl")),
    (LENS_MASK_RESOLVE_SHADER, "lens_mask_resolve.wgsl", include_str!("../../shaders/lens_mask_resolve.wgsl")),
];

/// shaders/impostor.wgsl: sharp spheres.
pub const IMPOSTOR_SHADER: Handle<Shader> = uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a10");
/// shaders/coverage.wgsl: coverage cores and shells.
pub const COVERAGE_SHADER: Handle<Shader> = uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a11");
/// shaders/accumulate.wgsl: the reference's sum and resolve.
pub const ACCUMULATE_SHADER: Handle<Shader> = uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a12");
/// shaders/lens_mask.wgsl: the lens-mask list build.
pub const LENS_MASK_SHADER: Handle<Shader> = uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a13");
/// shaders/lens_mask_resolve.wgsl: the lens-mask resolve.
pub const LENS_MASK_RESOLVE_SHADER: Handle<Shader> = uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a14");

/// The coverage shell's specialisations (`ShellShading` in render/draw/pipeline.rs picks one):
/// one colour per atom; the lens average of a flat view's occlusion; of the lighting.
pub const SHELL_UNIFORM: &[&str] = &["SHELL"];
/// See [`SHELL_UNIFORM`].
pub const SHELL_FLAT_AVERAGED: &[&str] = &["SHELL", "LENS_AVERAGED_SHADING", "FLAT_SHADING"];
/// See [`SHELL_UNIFORM`].
pub const SHELL_LIT_AVERAGED: &[&str] = &["SHELL", "LENS_AVERAGED_SHADING"];

/// Added to a pipeline's shader defs where it draws bonds (molfocus::representation::bonds).
pub const BONDS: &str = "BONDS";

/// Sizes the shaders share with Rust, handed to every pipeline as shader defs (as Bevy hands
/// over `MAX_DIRECTIONAL_LIGHTS`), so that each is defined once.
pub fn shared_shader_defs() -> Vec<ShaderDefVal> {
    let mut defs = vec![
        ShaderDefVal::UInt("MEAN_NORMAL_ROWS".into(), MEAN_NORMAL_ROWS as u32),
        ShaderDefVal::UInt("LENS_MASK_MAX_SAMPLES".into(), MAX_LENS_MASK_SAMPLES),
        ShaderDefVal::UInt("LENS_MASK_MAX_WORDS".into(), MAX_LENS_MASK_SAMPLES / 32),
        ShaderDefVal::UInt("LENS_MASK_GRID".into(), LENS_GRID as u32),
        ShaderDefVal::UInt("SHARP_COC_INVERSE".into(), SHARP_COC_INVERSE),
        ShaderDefVal::UInt("SHADING_LIT".into(), Shading::Lit as u32),
        ShaderDefVal::UInt("SHADING_FLAT".into(), Shading::Flat as u32),
        ShaderDefVal::UInt("UNOCCLUDED".into(), Occlusion::NONE.pack_snorm8()),
        ShaderDefVal::UInt("BOND_ORDER_BIT".into(), BOND_ORDER_BIT),
    ];
    defs.extend(lens_mask_counter_words().map(|(name, word)| ShaderDefVal::UInt(name.into(), word)));
    defs
}

/// Puts every shader under its handle (at start-up).
pub fn register_shaders(app: &mut App) {
    let mut shaders = app.world_mut().resource_mut::<Assets<Shader>>();
    for (handle, path, source) in SHADERS {
        // UUID handles never fail to insert.
        let _ = shaders.insert(handle.id(), Shader::from_wgsl(*source, format!("shaders/{path}")));
    }
}

#[cfg(test)]
mod tests {
    use super::SHADERS;
    use naga_oil::compose::{ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue};

    /// Every WGSL file composes with its imports and passes naga's validation, without a GPU;
    /// and the uniform structs have the sizes of their Rust layouts (src/render/gpu_types.rs).
    #[test]
    fn every_shader_validates() {
        use bevy::render::render_resource::ShaderType;
        let layouts = [
            ("ViewParams", super::super::gpu_types::GpuViewParams::min_size().get()),
            ("MaskParams", super::super::gpu_types::GpuMaskParams::min_size().get()),
            ("ResolveParams", super::super::gpu_types::GpuResolveParams::min_size().get()),
        ];
        let mut compared = std::collections::HashSet::new();
        let capabilities = naga::valid::Capabilities::default() | naga::valid::Capabilities::EARLY_DEPTH_TEST;
        let mut composer = Composer::default().with_capabilities(capabilities);
        let (libraries, entries): (Vec<_>, Vec<_>) =
            SHADERS.iter().partition(|(_, _, source)| source.contains("#define_import_path"));
        for (_, path, source) in libraries {
            let added = composer.add_composable_module(ComposableModuleDescriptor {
                source,
                file_path: path,
                ..Default::default()
            });
            if let Err(e) = added {
                panic!("{path}: {}", e.emit_to_string(&composer));
            }
        }
        assert!(!entries.is_empty());
        // The variants the pipelines build, from the functions their `specialize` calls.
        let built: Vec<(bevy::asset::Handle<bevy::shader::Shader>, Vec<&str>)> = [
            crate::render::draw::pipeline::atom_shader_variants(),
            crate::render::lens_mask::pipeline::lens_mask_shader_variants(),
        ]
        .concat();
        for (handle, path, source) in entries {
            let variants = built.iter().filter(|(h, _)| h == handle).map(|(_, defs)| defs);
            for def in std::iter::once(None).chain(variants.map(Some)) {
                let shared = super::shared_shader_defs().into_iter().map(|d| match d {
                    bevy::shader::ShaderDefVal::UInt(name, value) => (name, ShaderDefValue::UInt(value)),
                    other => panic!("{other:?}: only u32 shader defs are shared"),
                });
                let shader_defs = def
                    .into_iter()
                    .flat_map(|d| d.iter())
                    .map(|d| (d.to_string(), ShaderDefValue::Bool(true)))
                    .chain(shared)
                    .collect();
                let descriptor = NagaModuleDescriptor { source, file_path: path, shader_defs, ..Default::default() };
                let module = match composer.make_naga_module(descriptor) {
                    Ok(module) => module,
                    Err(e) => panic!("{path} {def:?}: {}", e.emit_to_string(&composer)),
                };
                naga::valid::Validator::new(
                    naga::valid::ValidationFlags::all(),
                    naga::valid::Capabilities::default() | naga::valid::Capabilities::EARLY_DEPTH_TEST,
                )
                .validate(&module)
                .unwrap_or_else(|e| panic!("{path} {def:?}: {e:?}"));
                for (_, ty) in module.types.iter() {
                    let (Some(name), naga::TypeInner::Struct { span, .. }) = (&ty.name, &ty.inner) else { continue };
                    // Imported names come mangled by naga_oil, after the WGSL name.
                    for (wgsl, size) in layouts.iter().filter(|(wgsl, _)| name.starts_with(wgsl)) {
                        assert_eq!(*span as u64, *size, "{path}: {name} against its Rust layout");
                        compared.insert(*wgsl);
                    }
                }
            }
        }
        assert_eq!(compared.len(), layouts.len(), "every uniform struct was found: {compared:?}");
    }
}
