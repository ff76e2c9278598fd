//! The shared WGSL libraries in shaders/, embedded in the binary and registered under fixed
//! handles so that `#import` finds them, with the kinds' libraries and `molfocus::kinds`
//! ([`crate::primitive`]); the constants every primitive pipeline hands its shaders; and the
//! test that composes and validates every shader of every room.

use super::gpu_types::JOINT_ALPHA;
use super::gpu_types::Shading;
use crate::occlusion::Occlusion;
use crate::optics::MEAN_NORMAL_ROWS;
use crate::optics::SHARP_COC_INVERSE;
use crate::primitive::ribbon::RibbonSection;
use crate::primitive::{ShaderDef, dispatch, kind_ids};
use bevy::asset::{Assets, Handle, uuid_handle};
use bevy::prelude::*;
use bevy::shader::{Shader, ShaderDefVal};

/// The shared WGSL libraries in shaders/ (optics, shading, what every primitive builds on),
/// each after the libraries it imports. A room's own shaders lie in its folder, embedded by its
/// plugin; a kind's in its folder of src/primitive/.
const LIBRARIES: &[(Handle<Shader>, &str, &str)] = &[
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a02"), "shading.wgsl", include_str!("../../shaders/shading.wgsl")),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a03"),
        "primitives.wgsl",
        include_str!("../../shaders/primitives.wgsl"),
    ),
    (uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a04"), "optics.wgsl", include_str!("../../shaders/optics.wgsl")),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a05"),
        "focal_plane.wgsl",
        include_str!("../../shaders/focal_plane.wgsl"),
    ),
    (
        uuid_handle!("5d7a2d7e-7a8f-4a57-9d0a-1b1c8b0c4a07"),
        "lens_average.wgsl",
        include_str!("../../shaders/lens_average.wgsl"),
    ),
];

/// The coverage shell's specialisations (`ShellShading` in render/draw/pipeline.rs picks one):
/// one colour per atom; the lens average of a flat view's occlusion; of the lighting.
pub const SHELL_UNIFORM: &[&str] = &["SHELL"];
/// See [`SHELL_UNIFORM`].
pub const SHELL_FLAT_AVERAGED: &[&str] = &["SHELL", "LENS_AVERAGED_SHADING", "FLAT_SHADING"];
/// See [`SHELL_UNIFORM`].
pub const SHELL_LIT_AVERAGED: &[&str] = &["SHELL", "LENS_AVERAGED_SHADING"];

/// Sizes the shared shaders share with Rust, handed to every primitive pipeline as shader defs (as
/// Bevy hands over `MAX_DIRECTIONAL_LIGHTS`), so that each is defined once. A room adds its own.
pub fn shared_shader_defs() -> Vec<ShaderDefVal> {
    let mut defs = vec![
        ShaderDefVal::UInt("MEAN_NORMAL_ROWS".into(), MEAN_NORMAL_ROWS as u32),
        ShaderDefVal::UInt("SHARP_COC_INVERSE".into(), SHARP_COC_INVERSE),
        ShaderDefVal::UInt("SHADING_LIT".into(), Shading::Lit as u32),
        ShaderDefVal::UInt("SHADING_FLAT".into(), Shading::Flat as u32),
        ShaderDefVal::UInt("UNOCCLUDED".into(), Occlusion::NONE.pack_snorm8()),
        ShaderDefVal::UInt("JOINT_ALPHA".into(), JOINT_ALPHA as u32),
        ShaderDefVal::UInt("RIBBON_THINNESS_STEPS".into(), RibbonSection::THINNESS_STEPS),
        ShaderDefVal::UInt("RIBBON_JOINS_PREVIOUS".into(), RibbonSection::JOINS_PREVIOUS),
        ShaderDefVal::UInt("RIBBON_JOINS_NEXT".into(), RibbonSection::JOINS_NEXT),
        ShaderDefVal::UInt("RIBBON_FLAT_START".into(), RibbonSection::FLAT_START),
    ];
    defs.extend(kind_ids().into_iter().map(Into::into));
    defs
}

impl From<ShaderDef> for ShaderDefVal {
    fn from(def: ShaderDef) -> ShaderDefVal {
        match def {
            ShaderDef::Flag(name) => ShaderDefVal::Bool(name, true),
            ShaderDef::UInt(name, value) => ShaderDefVal::UInt(name, value),
        }
    }
}

/// The handle of the asset UUID a plain room's library is registered under.
fn uuid_shader(uuid: u128) -> Handle<Shader> {
    Handle::Uuid(bevy::asset::uuid::Uuid::from_u128(uuid), std::marker::PhantomData)
}

/// Puts every shared library, every kind's and `molfocus::kinds` under its handle (at
/// start-up), for `#import` to find.
pub fn register_shaders(app: &mut App) {
    let mut shaders = app.world_mut().resource_mut::<Assets<Shader>>();
    // UUID handles never fail to insert.
    for (handle, path, source) in LIBRARIES {
        let _ = shaders.insert(handle.id(), Shader::from_wgsl(*source, format!("shaders/{path}")));
    }
    for (uuid, path, source) in dispatch::kind_libraries() {
        let _ = shaders.insert(uuid_shader(*uuid).id(), Shader::from_wgsl(*source, format!("src/primitive/{path}")));
    }
    let _ = shaders.insert(uuid_shader(dispatch::UUID).id(), Shader::from_wgsl(dispatch::source(), dispatch::FILE));
}

/// What the shader test validates of a room: every shader stage its pipelines build (the WGSL
/// file's name, unique in the crate, with every def `specialize` hands it), and its uniform
/// structs (their WGSL names with the sizes of their Rust layouts).
#[cfg(test)]
pub struct ShaderChecks {
    /// File names with full shader defs.
    pub variants: Vec<(&'static str, Vec<ShaderDefVal>)>,
    /// WGSL struct names with Rust sizes.
    pub layouts: Vec<(&'static str, u64)>,
}

#[cfg(test)]
mod tests {
    use super::ShaderChecks;
    use naga_oil::compose::{ComposableModuleDescriptor, Composer, NagaModuleDescriptor, ShaderDefValue};
    use std::collections::{BTreeMap, HashSet};
    use std::path::{Path, PathBuf};

    /// Every .wgsl file under `dir`, by name.
    fn wgsl_files(dir: &Path, found: &mut BTreeMap<String, PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                wgsl_files(&path, found);
            } else if path.extension().is_some_and(|e| e == "wgsl") {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                assert!(found.insert(name.clone(), path.clone()).is_none(), "two shaders named {name}");
            }
        }
    }

    /// Every WGSL file in shaders/ and src/ composes with its imports and passes naga's
    /// validation, without a GPU, in every variant the pipelines build (each room's checks,
    /// from the functions their `specialize` calls); every file that is not a library is built
    /// by some pipeline; and the uniform structs have the sizes of their Rust layouts.
    #[test]
    fn every_shader_validates() {
        let rooms: Vec<ShaderChecks> = vec![
            crate::render::draw::pipeline::atom_shader_checks(),
            crate::render::lens_mask::pipeline::lens_mask_shader_checks(),
            crate::render::reference::reference_shader_checks(),
            crate::render::coverage::coarse::coarse_shader_checks(),
        ];
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files = BTreeMap::new();
        wgsl_files(&root.join("shaders"), &mut files);
        wgsl_files(&root.join("src"), &mut files);
        let mut sources: BTreeMap<String, String> =
            files.iter().map(|(name, path)| (name.clone(), std::fs::read_to_string(path).unwrap())).collect();
        sources.insert(crate::primitive::dispatch::FILE.into(), crate::primitive::dispatch::source());
        let capabilities = naga::valid::Capabilities::default() | naga::valid::Capabilities::EARLY_DEPTH_TEST;
        let mut composer = Composer::default().with_capabilities(capabilities);
        // Libraries in an order where each follows what it imports: add what can be added
        // until nothing more can.
        let mut libraries: Vec<&String> =
            sources.keys().filter(|n| sources[*n].contains("#define_import_path")).collect();
        while !libraries.is_empty() {
            let before = libraries.len();
            let mut errors = Vec::new();
            libraries.retain(|name| {
                let descriptor =
                    ComposableModuleDescriptor { source: &sources[*name], file_path: name, ..Default::default() };
                let error = composer.add_composable_module(descriptor).err();
                errors.extend(error.as_ref().map(|e| e.emit_to_string(&composer)));
                error.is_some()
            });
            assert!(libraries.len() < before, "libraries that never compose: {libraries:?}: {errors:?}");
        }
        let entries: HashSet<&String> =
            sources.keys().filter(|n| !sources[*n].contains("#define_import_path")).collect();
        let built: HashSet<&str> = rooms.iter().flat_map(|r| r.variants.iter().map(|(file, _)| *file)).collect();
        for entry in &entries {
            assert!(built.contains(entry.as_str()), "{entry}: no pipeline builds it");
        }
        let layouts: Vec<(&str, u64)> = rooms.iter().flat_map(|r| r.layouts.iter().copied()).collect();
        let mut compared = HashSet::new();
        for (file, defs) in rooms.iter().flat_map(|r| r.variants.iter()) {
            let source = sources.get(*file).unwrap_or_else(|| panic!("{file}: no such shader"));
            let shader_defs = defs
                .iter()
                .map(|d| match d {
                    bevy::shader::ShaderDefVal::Bool(name, value) => (name.clone(), ShaderDefValue::Bool(*value)),
                    bevy::shader::ShaderDefVal::UInt(name, value) => (name.clone(), ShaderDefValue::UInt(*value)),
                    bevy::shader::ShaderDefVal::Int(name, value) => (name.clone(), ShaderDefValue::Int(*value)),
                })
                .collect();
            let descriptor = NagaModuleDescriptor { source, file_path: file, shader_defs, ..Default::default() };
            let module = match composer.make_naga_module(descriptor) {
                Ok(module) => module,
                Err(e) => panic!("{file} {defs:?}: {}", e.emit_to_string(&composer)),
            };
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities)
                .validate(&module)
                .unwrap_or_else(|e| panic!("{file} {defs:?}: {e:?}"));
            for (_, ty) in module.types.iter() {
                let (Some(name), naga::TypeInner::Struct { span, .. }) = (&ty.name, &ty.inner) else { continue };
                // Imported names come mangled by naga_oil, after the WGSL name.
                for (wgsl, size) in layouts.iter().filter(|(wgsl, _)| name.starts_with(wgsl)) {
                    assert_eq!(*span as u64, *size, "{file}: {name} against its Rust layout");
                    compared.insert(*wgsl);
                }
            }
        }
        assert_eq!(compared.len(), layouts.len(), "every uniform struct was found: {compared:?}");
    }
}
