//! The primitive pipeline every pass draws with: one instanced quad per atom (shaders/atoms.wgsl)
//! or per bond (shaders/bonds.wgsl) in the sharp (impostor.wgsl), coverage-core and
//! coverage-shell (coverage.wgsl) variants, whose shaders lie beside this file,
//! and the bind group layouts of the views' cameras (group 0), the atoms and bonds (group 1)
//! and the draw order (group 2). Bond instances are numbered by their primitive, after the atoms.

use super::draw_order::DrawOrderLayout;
use super::primitives::{GpuPrimitives, PrimitiveBindGroupLayout};
use crate::render::gpu_types::GpuViewParams;
use crate::render::shaders::{BondKinds, SHELL_FLAT_AVERAGED, SHELL_LIT_AVERAGED, SHELL_UNIFORM, shared_shader_defs};
use bevy::asset::load_embedded_asset;
use bevy::core_pipeline::core_3d::CORE_3D_DEPTH_FORMAT;
use bevy::prelude::*;
use bevy::render::render_resource::binding_types::uniform_buffer;
use bevy::render::render_resource::*;
use bevy::shader::ShaderDefVal;
use std::ops::Range;

/// The primitive pipelines: the shared layouts (views, atoms, draw order) and their variants.
#[derive(Resource)]
pub struct PrimitivePipeline {
    view_layout: BindGroupLayoutDescriptor,
    atoms_layout: BindGroupLayoutDescriptor,
    order_layout: BindGroupLayoutDescriptor,
    /// impostor.wgsl and coverage.wgsl, as [`AtomShader`] orders them.
    shaders: [Handle<Shader>; 2],
}

impl PrimitivePipeline {
    /// The view and atom layouts (groups 0 and 1), for other passes over the atoms.
    pub fn layouts(&self) -> (BindGroupLayoutDescriptor, BindGroupLayoutDescriptor) {
        (self.view_layout.clone(), self.atoms_layout.clone())
    }

    fn shader(&self, shader: AtomShader) -> Handle<Shader> {
        self.shaders[shader as usize].clone()
    }
}

/// Which of the atom shaders a pipeline runs.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum PrimitivePass {
    /// impostor.wgsl: opaque spheres.
    Sharp,
    /// coverage.wgsl `fs_core`: the fully covered cores, opaque.
    CoverageCore,
    /// coverage.wgsl with `SHELL`: the translucent shells, blended back to front; with
    /// `OUTLINES` where the view has halos (a halo's shell shows only where its primitive's
    /// does not), which costs the other views nothing.
    CoverageShell {
        /// How the shells colour their fragments.
        shading: ShellShading,
        /// Whether the order holds halos.
        outlined: bool,
    },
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

impl PrimitivePass {
    /// Every variant (the shader test validates each one's shaders).
    pub const ALL: [PrimitivePass; 8] = [
        PrimitivePass::Sharp,
        PrimitivePass::CoverageCore,
        PrimitivePass::CoverageShell { shading: ShellShading::Uniform, outlined: false },
        PrimitivePass::CoverageShell { shading: ShellShading::FlatAveraged, outlined: false },
        PrimitivePass::CoverageShell { shading: ShellShading::LitAveraged, outlined: false },
        PrimitivePass::CoverageShell { shading: ShellShading::Uniform, outlined: true },
        PrimitivePass::CoverageShell { shading: ShellShading::FlatAveraged, outlined: true },
        PrimitivePass::CoverageShell { shading: ShellShading::LitAveraged, outlined: true },
    ];
}

/// The primitive pipeline's two entry shaders, beside this file.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum AtomShader {
    /// impostor.wgsl: sharp spheres and cylinders.
    Impostor,
    /// coverage.wgsl: coverage cores and shells.
    Coverage,
}

#[cfg(test)]
impl AtomShader {
    /// Its WGSL file, beside this file (the shader test finds it by name).
    pub const fn file(self) -> &'static str {
        match self {
            AtomShader::Impostor => "impostor.wgsl",
            AtomShader::Coverage => "coverage.wgsl",
        }
    }
}

/// A primitive pipeline's shaders with their entry points, and every shader def both take.
pub struct AtomShaders {
    /// The vertex shader and its entry point.
    pub vertex: (AtomShader, &'static str),
    /// The fragment shader and its entry point.
    pub fragment: (AtomShader, &'static str),
    /// The variant's shader defs and the shared ones.
    pub defs: Vec<ShaderDefVal>,
}

/// The shaders a variant draws with, with or without bonds: what `specialize` builds from, and
/// what the shader test validates.
pub fn atom_shaders(variant: PrimitivePass, bonds: BondKinds) -> AtomShaders {
    use AtomShader::{Coverage, Impostor};
    let (vertex, fragment, mut defs) = match (variant, bonds.any()) {
        (PrimitivePass::Sharp, false) => ((Impostor, "vs_main"), (Impostor, "fs_main"), vec![]),
        (PrimitivePass::Sharp, true) => ((Impostor, "vs_bond"), (Impostor, "fs_bond"), vec![]),
        (PrimitivePass::CoverageCore, false) => ((Coverage, "vs_main"), (Coverage, "fs_core"), vec![]),
        // A bond's core quad is its sharp quad.
        (PrimitivePass::CoverageCore, true) => ((Impostor, "vs_bond"), (Coverage, "fs_bond_core"), vec![]),
        (PrimitivePass::CoverageShell { shading, outlined }, _) => {
            let defs = match shading {
                ShellShading::Uniform => SHELL_UNIFORM,
                ShellShading::FlatAveraged => SHELL_FLAT_AVERAGED,
                ShellShading::LitAveraged => SHELL_LIT_AVERAGED,
            };
            let mut defs = defs.to_vec();
            if outlined {
                defs.push("OUTLINES");
            }
            ((Coverage, "vs_shell"), (Coverage, "fs_shell"), defs)
        }
    };
    defs.extend(bonds.defs());
    let mut defs: Vec<ShaderDefVal> = defs.into_iter().map(Into::into).collect();
    defs.extend(shared_shader_defs());
    AtomShaders { vertex, fragment, defs }
}

/// Every primitive pipeline's shaders with their defs, for the shader test.
#[cfg(test)]
pub fn atom_shader_checks() -> crate::render::shaders::ShaderChecks {
    let variants = PrimitivePass::ALL
        .into_iter()
        .flat_map(|variant| BondKinds::ALL.map(|bonds| atom_shaders(variant, bonds)))
        .flat_map(|s| [(s.vertex.0.file(), s.defs.clone()), (s.fragment.0.file(), s.defs)])
        .collect();
    let layouts = vec![("ViewParams", GpuViewParams::min_size().get())];
    crate::render::shaders::ShaderChecks { variants, layouts }
}

/// What a primitive pipeline is specialised for.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct PrimitivePipelineKey {
    /// The target's colour format.
    pub format: TextureFormat,
    /// The target's MSAA sample count.
    pub samples: u32,
    /// Which atom shader and pass.
    pub variant: PrimitivePass,
    /// Bonds: the sharp and core variants draw the bonds (one instance each, after the atoms'
    /// draw), the shell draws the shells of atoms and bonds in one sorted draw.
    pub bonds: BondKinds,
}

impl SpecializedRenderPipeline for PrimitivePipeline {
    type Key = PrimitivePipelineKey;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let shell = matches!(key.variant, PrimitivePass::CoverageShell { .. });
        let AtomShaders {
            vertex: (vertex_shader, vertex_entry),
            fragment: (shader, fragment_entry),
            defs: shader_defs,
        } = atom_shaders(key.variant, key.bonds);
        let mut layout = vec![self.view_layout.clone(), self.atoms_layout.clone()];
        if shell {
            layout.push(self.order_layout.clone());
        }
        RenderPipelineDescriptor {
            label: Some(
                format!("atom_pipeline_{:?}{}", key.variant, if key.bonds.any() { "_bonds" } else { "" }).into(),
            ),
            layout,
            vertex: VertexState {
                shader: self.shader(vertex_shader),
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
                shader: self.shader(shader),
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
        pipelines: &mut SpecializedRenderPipelines<PrimitivePipeline>,
        cache: &PipelineCache,
        pipeline: &PrimitivePipeline,
        key: PrimitivePipelineKey,
    ) -> Self {
        let atoms = pipelines.specialize(cache, pipeline, PrimitivePipelineKey { bonds: BondKinds::None, ..key });
        let bonds = key.bonds.any().then(|| pipelines.specialize(cache, pipeline, key));
        Self { atoms, bonds }
    }

    /// The draws, each pipeline with its instances (the atoms, then the bonds' primitives, and
    /// where the view is `outlined` their halos, numbered after them), once every pipeline is
    /// compiled.
    pub fn draws<'a>(
        &self,
        cache: &'a PipelineCache,
        atoms: &GpuPrimitives,
        outlined: bool,
    ) -> Option<[Option<(&'a RenderPipeline, Range<u32>)>; 4]> {
        let spheres = cache.get_render_pipeline(self.atoms)?;
        let bonds = match self.bonds {
            Some(id) => Some(cache.get_render_pipeline(id)?),
            None => None,
        };
        let (count, all) = (atoms.sphere_count, atoms.primitive_count());
        let halos = outlined.then_some(all);
        Some([
            Some((spheres, 0..count)),
            bonds.map(|p| (p, count..all)),
            halos.map(|first| (spheres, first..first + count)),
            halos.zip(bonds).map(|(first, p)| (p, first + count..first + all)),
        ])
    }
}

/// Creates the shared atom layouts (at start-up).
pub fn init_primitive_pipeline(mut commands: Commands, asset_server: Res<AssetServer>) {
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
    commands.insert_resource(PrimitiveBindGroupLayout(atoms_layout.clone()));
    commands.insert_resource(DrawOrderLayout(order_layout.clone()));
    let shaders = [
        load_embedded_asset!(asset_server.as_ref(), "impostor.wgsl"),
        load_embedded_asset!(asset_server.as_ref(), "coverage.wgsl"),
    ];
    commands.insert_resource(PrimitivePipeline { view_layout, atoms_layout, order_layout, shaders });
}
