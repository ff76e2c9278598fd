//! The primitive pipeline the sharp and coverage passes draw with: one instanced quad per
//! primitive (shaders/primitives.wgsl, each kind's hooks in src/primitive/) in the sharp
//! (render/sharp/sharp.wgsl), coverage-core and coverage-shell (render/coverage/coverage.wgsl)
//! variants, for the kinds a [`KindSet`] names, and the bind group layouts of the views' cameras
//! (group 0), the primitives (group 1) and the draw order (group 2). Instances are numbered by
//! their primitive; the opaque passes draw each kind with a pipeline of its own.

use super::draw_order::DrawOrderLayout;
use super::primitives::{GpuPrimitives, PrimitiveBindGroupLayout};
use crate::primitive::{Kind, KindSet};
use crate::render::gpu_types::GpuViewParams;
use crate::render::shaders::{SHELL_FLAT_AVERAGED, SHELL_LIT_AVERAGED, SHELL_UNIFORM, shared_shader_defs};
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
    /// sharp.wgsl and coverage.wgsl, as [`AtomShader`] orders them.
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

/// Which of the primitive shaders a pipeline runs.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum PrimitivePass {
    /// sharp.wgsl: opaque primitives.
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

/// The primitive pipeline's two entry shaders, in the sharp and coverage rooms.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum AtomShader {
    /// render/sharp/sharp.wgsl: sharp primitives.
    Sharp,
    /// coverage.wgsl: coverage cores and shells.
    Coverage,
}

#[cfg(test)]
impl AtomShader {
    /// Its WGSL file (the shader test finds it by name).
    pub const fn file(self) -> &'static str {
        match self {
            AtomShader::Sharp => "sharp.wgsl",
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

/// The shaders a variant draws with, for `kinds`: what `specialize` builds from, and what the
/// shader test validates.
pub fn atom_shaders(variant: PrimitivePass, kinds: KindSet) -> AtomShaders {
    use AtomShader::{Coverage, Sharp};
    let (vertex, fragment, defs) = match variant {
        PrimitivePass::Sharp => ((Sharp, "vs_main"), (Sharp, "fs_main"), vec![]),
        PrimitivePass::CoverageCore => ((Coverage, "vs_core"), (Coverage, "fs_core"), vec![]),
        PrimitivePass::CoverageShell { shading, outlined } => {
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
    let mut defs: Vec<ShaderDefVal> = defs.into_iter().map(Into::into).collect();
    defs.extend(kinds.defs().into_iter().map(Into::into));
    defs.extend(shared_shader_defs());
    AtomShaders { vertex, fragment, defs }
}

/// Every primitive pipeline's shaders with their defs, for the shader test.
#[cfg(test)]
pub fn atom_shader_checks() -> crate::render::shaders::ShaderChecks {
    let variants = PrimitivePass::ALL
        .into_iter()
        .flat_map(|variant| KindSet::all_sets().map(move |kinds| atom_shaders(variant, kinds)))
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
    /// The kinds it draws: the sharp and core variants one (a draw of each kind's range), the
    /// shell every kind the scene has, in one sorted draw.
    pub kinds: KindSet,
}

impl SpecializedRenderPipeline for PrimitivePipeline {
    type Key = PrimitivePipelineKey;

    fn specialize(&self, key: Self::Key) -> RenderPipelineDescriptor {
        let shell = matches!(key.variant, PrimitivePass::CoverageShell { .. });
        let AtomShaders {
            vertex: (vertex_shader, vertex_entry),
            fragment: (shader, fragment_entry),
            defs: shader_defs,
        } = atom_shaders(key.variant, key.kinds);
        let mut layout = vec![self.view_layout.clone(), self.atoms_layout.clone()];
        if shell {
            layout.push(self.order_layout.clone());
        }
        RenderPipelineDescriptor {
            label: Some(format!("primitive_pipeline_{:?}_{:?}", key.variant, key.kinds).into()),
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

/// An opaque pass's pipelines: one for each kind the scene has, each drawing that kind's range
/// (and its halos').
#[derive(Clone, Copy, Debug)]
pub struct OpaquePipelines([Option<CachedRenderPipelineId>; Kind::COUNT]);

/// An opaque pass's draws: a pipeline with its instances, a kind's primitives and then their
/// halos.
pub type OpaqueDraws<'a> = [Option<(&'a RenderPipeline, Range<u32>)>; 2 * Kind::COUNT];

impl OpaquePipelines {
    /// Specialises `key`'s variant for each of `key.kinds`.
    pub fn specialize(
        pipelines: &mut SpecializedRenderPipelines<PrimitivePipeline>,
        cache: &PipelineCache,
        pipeline: &PrimitivePipeline,
        key: PrimitivePipelineKey,
    ) -> Self {
        Self(Kind::ALL.map(|kind| {
            key.kinds.contains(kind).then(|| {
                pipelines.specialize(cache, pipeline, PrimitivePipelineKey { kinds: KindSet::only(kind), ..key })
            })
        }))
    }

    /// The draws, each pipeline with its instances (each kind's primitives, and where the view
    /// is `outlined` their halos, numbered after all of them), once every pipeline is compiled.
    pub fn draws<'a>(
        &self,
        cache: &'a PipelineCache,
        atoms: &GpuPrimitives,
        outlined: bool,
    ) -> Option<OpaqueDraws<'a>> {
        let mut draws: OpaqueDraws<'a> = std::array::from_fn(|_| None);
        let halos = outlined.then_some(atoms.primitive_count());
        for kind in Kind::ALL {
            let Some(id) = self.0[kind as usize] else { continue };
            let pipeline = cache.get_render_pipeline(id)?;
            let range = atoms.layout.range(kind);
            draws[kind as usize] = Some((pipeline, range.clone()));
            draws[Kind::COUNT + kind as usize] = halos.map(|first| (pipeline, first + range.start..first + range.end));
        }
        Some(draws)
    }
}

/// Creates the shared atom layouts (at start-up).
pub fn init_primitive_pipeline(mut commands: Commands, asset_server: Res<AssetServer>) {
    let view_layout = BindGroupLayoutDescriptor::new(
        "atom_view_layout",
        &BindGroupLayoutEntries::single(ShaderStages::VERTEX_FRAGMENT, uniform_buffer::<GpuViewParams>(true)),
    );
    let storage = || binding_types::storage_buffer_read_only_sized(false, None);
    // The primitives, the spheres' colours with occlusion, and the surfaces' atlas: distances,
    // colours and their sampler (shaders/primitives.wgsl).
    let atlas = || binding_types::texture_3d(TextureSampleType::Float { filterable: true });
    let atoms_layout = BindGroupLayoutDescriptor::new(
        "atom_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::VERTEX_FRAGMENT,
            (storage(), storage(), atlas(), atlas(), binding_types::sampler(SamplerBindingType::Filtering)),
        ),
    );
    // The draw order and the lens-averaged normal's fit (lit shells), both read per vertex.
    let order_layout = BindGroupLayoutDescriptor::new(
        "atom_order_layout",
        &BindGroupLayoutEntries::sequential(ShaderStages::VERTEX_FRAGMENT, (storage(), storage())),
    );
    commands.insert_resource(PrimitiveBindGroupLayout(atoms_layout.clone()));
    commands.insert_resource(DrawOrderLayout(order_layout.clone()));
    let shaders = [crate::render::sharp::SHADER, crate::render::coverage::SHADER].map(|path| asset_server.load(path));
    commands.insert_resource(PrimitivePipeline { view_layout, atoms_layout, order_layout, shaders });
}
