//! The atom pipeline every pass draws with: one instanced quad per atom (shaders/atoms.wgsl)
//! or per bond (shaders/bonds.wgsl) in the sharp, coverage-core and coverage-shell variants,
//! and the bind group layouts of the views' cameras (group 0), the atoms and bonds (group 1)
//! and the draw order (group 2). Bond instances are numbered by their primitive, after the atoms.

use super::atoms::{AtomBindGroupLayout, GpuAtoms};
use super::draw_order::DrawOrderLayout;
use crate::render::gpu_types::GpuViewParams;
use crate::render::shaders::{
    BONDS, COVERAGE_SHADER, IMPOSTOR_SHADER, SHELL_FLAT_AVERAGED, SHELL_LIT_AVERAGED, SHELL_UNIFORM, shared_shader_defs,
};
use bevy::core_pipeline::core_3d::CORE_3D_DEPTH_FORMAT;
use bevy::prelude::*;
use bevy::render::render_resource::binding_types::uniform_buffer;
use bevy::render::render_resource::*;
use bevy::shader::ShaderDefVal;
use std::ops::Range;

/// The atom pipelines: the shared layouts (views, atoms, draw order) and their variants.
#[derive(Resource)]
pub struct ImpostorPipeline {
    view_layout: BindGroupLayoutDescriptor,
    atoms_layout: BindGroupLayoutDescriptor,
    order_layout: BindGroupLayoutDescriptor,
}

impl ImpostorPipeline {
    /// The view and atom layouts (groups 0 and 1), for other passes over the atoms.
    pub fn layouts(&self) -> (BindGroupLayoutDescriptor, BindGroupLayoutDescriptor) {
        (self.view_layout.clone(), self.atoms_layout.clone())
    }
}

/// Which of the atom shaders a pipeline runs.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum AtomPassVariant {
    /// shaders/impostor.wgsl: opaque spheres.
    Sharp,
    /// shaders/coverage.wgsl `fs_core`: the fully covered cores, opaque.
    CoverageCore,
    /// shaders/coverage.wgsl with `SHELL`: the translucent shells, blended back to front.
    CoverageShell(ShellShading),
}

/// How a coverage shell colours its fragments.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum ShellShading {
    /// Flat and unoccluded: every point of an atom has its colour.
    Uniform,
    /// Flat and occluded: the colour times the occlusion at the lens-averaged mean normal
    /// (`LENS_AVERAGED_SHADING` and `FLAT_SHADING`), without the lighting a flat view discards.
    FlatAveraged,
    /// Lit: the lens average of the lighting (`LENS_AVERAGED_SHADING`).
    LitAveraged,
}

impl AtomPassVariant {
    /// Every variant (the shader test validates each one's shaders).
    pub const ALL: [AtomPassVariant; 5] = [
        AtomPassVariant::Sharp,
        AtomPassVariant::CoverageCore,
        AtomPassVariant::CoverageShell(ShellShading::Uniform),
        AtomPassVariant::CoverageShell(ShellShading::FlatAveraged),
        AtomPassVariant::CoverageShell(ShellShading::LitAveraged),
    ];
}

/// An atom pipeline's shaders with their entry points, and the shader defs both take (besides
/// the shared ones).
pub struct AtomShaders {
    /// The vertex shader and its entry point.
    pub vertex: (Handle<Shader>, &'static str),
    /// The fragment shader and its entry point.
    pub fragment: (Handle<Shader>, &'static str),
    /// The variant's shader defs.
    pub defs: Vec<&'static str>,
}

/// The shaders a variant draws with, with or without bonds: what `specialize` builds from, and
/// what the shader test validates.
pub fn atom_shaders(variant: AtomPassVariant, bonds: bool) -> AtomShaders {
    let (vertex, fragment, mut defs) = match (variant, bonds) {
        (AtomPassVariant::Sharp, false) => ((IMPOSTOR_SHADER, "vs_main"), (IMPOSTOR_SHADER, "fs_main"), vec![]),
        (AtomPassVariant::Sharp, true) => ((IMPOSTOR_SHADER, "vs_bond"), (IMPOSTOR_SHADER, "fs_bond"), vec![]),
        (AtomPassVariant::CoverageCore, false) => ((COVERAGE_SHADER, "vs_main"), (COVERAGE_SHADER, "fs_core"), vec![]),
        // A bond's core quad is its sharp quad.
        (AtomPassVariant::CoverageCore, true) => {
            ((IMPOSTOR_SHADER, "vs_bond"), (COVERAGE_SHADER, "fs_bond_core"), vec![])
        }
        (AtomPassVariant::CoverageShell(shading), _) => {
            let defs = match shading {
                ShellShading::Uniform => SHELL_UNIFORM,
                ShellShading::FlatAveraged => SHELL_FLAT_AVERAGED,
                ShellShading::LitAveraged => SHELL_LIT_AVERAGED,
            };
            ((COVERAGE_SHADER, "vs_shell"), (COVERAGE_SHADER, "fs_shell"), defs.to_vec())
        }
    };
    if bonds {
        defs.push(BONDS);
    }
    AtomShaders { vertex, fragment, defs }
}

/// Every atom pipeline's shaders with their defs, for the shader test.
#[cfg(test)]
pub fn atom_shader_variants() -> Vec<(Handle<Shader>, Vec<&'static str>)> {
    AtomPassVariant::ALL
        .into_iter()
        .flat_map(|variant| [false, true].map(|bonds| atom_shaders(variant, bonds)))
        .flat_map(|s| [(s.vertex.0, s.defs.clone()), (s.fragment.0, s.defs)])
        .collect()
}

/// What an atom pipeline is specialised for.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct ImpostorPipelineKey {
    /// The target's colour format.
    pub format: TextureFormat,
    /// The target's MSAA sample count.
    pub samples: u32,
    /// Which atom shader and pass.
    pub variant: AtomPassVariant,
    /// Bonds: the sharp and core variants draw the bonds (one instance each, after the atoms'
    /// draw), the shell draws the shells of atoms and bonds in one sorted draw.
    pub bonds: bool,
}

impl SpecializedRenderPipeline for ImpostorPipeline {
    type Key = ImpostorPipelineKey;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let shell = matches!(key.variant, AtomPassVariant::CoverageShell(_));
        let AtomShaders { vertex: (vertex_shader, vertex_entry), fragment: (shader, fragment_entry), defs } =
            atom_shaders(key.variant, key.bonds);
        let mut shader_defs: Vec<ShaderDefVal> = defs.into_iter().map(Into::into).collect();
        shader_defs.extend(shared_shader_defs());
        let mut layout = vec![self.view_layout.clone(), self.atoms_layout.clone()];
        if shell {
            layout.push(self.order_layout.clone());
        }
        RenderPipelineDescriptor {
            label: Some(format!("atom_pipeline_{:?}{}", key.variant, if key.bonds { "_bonds" } else { "" }).into()),
            layout,
            vertex: VertexState {
                shader: vertex_shader,
                shader_defs: shader_defs.clone(),
                entry_point: Some(vertex_entry.into()),
                ..default()
            },
            primitive: PrimitiveState { topology: PrimitiveTopology::TriangleStrip, ..default() },
            depth_stencil: Some(DepthStencilState {
                format: CORE_3D_DEPTH_FORMAT,
                // Shells are translucent: tested against the opaque depth, never written.
                depth_write_enabled: Some(!shell),
                // Reverse-Z: nearer is greater.
                depth_compare: Some(CompareFunction::GreaterEqual),
                stencil: default(),
                bias: default(),
            }),
            multisample: MultisampleState { count: key.samples, ..default() },
            fragment: Some(FragmentState {
                shader,
                shader_defs,
                entry_point: Some(fragment_entry.into()),
                targets: vec![Some(ColorTargetState {
                    format: key.format,
                    // Shells output premultiplied colour: "over" is (1, 1 - src alpha).
                    blend: shell.then_some(BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: ColorWrites::ALL,
                })],
            }),
            ..default()
        }
    }
}

/// An opaque pass's pipelines: the atoms', and the bonds' where bonds are drawn (the same
/// variant, a draw of its own after the atoms').
#[derive(Clone, Copy, Debug)]
pub struct OpaquePipelines {
    atoms: CachedRenderPipelineId,
    bonds: Option<CachedRenderPipelineId>,
}

impl OpaquePipelines {
    /// Specialises `key`'s variant for the atoms and, where `key.bonds`, for the bonds.
    pub fn specialize(
        pipelines: &mut SpecializedRenderPipelines<ImpostorPipeline>,
        cache: &PipelineCache,
        pipeline: &ImpostorPipeline,
        key: ImpostorPipelineKey,
    ) -> Self {
        let atoms = pipelines.specialize(cache, pipeline, ImpostorPipelineKey { bonds: false, ..key });
        let bonds = key.bonds.then(|| pipelines.specialize(cache, pipeline, key));
        Self { atoms, bonds }
    }

    /// The draws, each pipeline with its instances (the atoms, then the bonds' primitives),
    /// once every pipeline is compiled.
    pub fn draws<'a>(
        &self,
        cache: &'a PipelineCache,
        atoms: &GpuAtoms,
    ) -> Option<[Option<(&'a RenderPipeline, Range<u32>)>; 2]> {
        let bonds = match self.bonds {
            Some(id) => Some((cache.get_render_pipeline(id)?, atoms.count..atoms.primitive_count())),
            None => None,
        };
        Some([Some((cache.get_render_pipeline(self.atoms)?, 0..atoms.count)), bonds])
    }
}

/// Creates the shared atom layouts (at start-up).
pub fn init_impostor_pipeline(mut commands: Commands) {
    let view_layout = BindGroupLayoutDescriptor::new(
        "atom_view_layout",
        &BindGroupLayoutEntries::single(ShaderStages::VERTEX_FRAGMENT, uniform_buffer::<GpuViewParams>(true)),
    );
    let storage = || binding_types::storage_buffer_read_only_sized(false, None);
    // The primitives (spheres, then bonds), and colours with occlusion (shaders/atoms.wgsl).
    let atoms_layout = BindGroupLayoutDescriptor::new(
        "atom_layout",
        &BindGroupLayoutEntries::sequential(ShaderStages::VERTEX_FRAGMENT, (storage(), storage())),
    );
    // The draw order and the lens-averaged normal's fit (lit shells), both read per vertex.
    let order_layout = BindGroupLayoutDescriptor::new(
        "atom_order_layout",
        &BindGroupLayoutEntries::sequential(ShaderStages::VERTEX_FRAGMENT, (storage(), storage())),
    );
    commands.insert_resource(AtomBindGroupLayout(atoms_layout.clone()));
    commands.insert_resource(DrawOrderLayout(order_layout.clone()));
    commands.insert_resource(ImpostorPipeline { view_layout, atoms_layout, order_layout });
}
