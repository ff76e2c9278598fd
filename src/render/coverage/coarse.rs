//! Coarse shells (docs/method.md "Coarse shells"): coverage's shells and cores whose circle of
//! confusion spans a few pixels are drawn at a fraction of the view's resolution, since a blur
//! of radius r carries no detail finer than r, and laid onto the view. The circle of confusion
//! grows with the distance from the focal plane on either side, so the back-to-front draw
//! order splits by depth into runs ([`ShellLayers`]): the farthest, drawn coarsest, then the
//! less far, each laid behind every core of the middle; the middle, drawn into the view as
//! before; then the near ones, each laid over everything, the nearest last. Each run's cores
//! are drawn with its shells (the GPU culls the others by the depth of their centres), so a
//! coarse layer is whole: its cores and shells sort among themselves at its resolution.

use crate::optics::Lens;
use crate::render::draw::draw_order::DrawOrderLayout;
use crate::render::draw::pipeline::{PrimitivePipeline, init_primitive_pipeline};
use crate::render::view::{MoleculeView, plain_texture, remove_with};
use bevy::asset::{embedded_asset, load_embedded_asset};
use bevy::core_pipeline::FullscreenShader;
use bevy::core_pipeline::core_3d::CORE_3D_DEPTH_FORMAT;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy::render::render_resource::binding_types::{sampler, texture_2d};
use bevy::render::render_resource::*;
use bevy::render::renderer::RenderDevice;
use bevy::render::texture::{CachedTexture, TextureCache};
use bevy::render::{GpuResourceAppExt, RenderApp, RenderStartup};
use std::ops::Range;

/// The coarse levels, finest first: a primitive blurred by at least `min_pixels` of the view's
/// pixels is drawn at 1/`scale` of its resolution, by the coarsest level it reaches. Bilinear
/// filtering of a blurred atom's profile, sampled every h pixels, errs by about (3/8)(h / c)²
/// for a blur of c pixels (the profile's curvature is about 3 / c²); from 6 of the level's
/// pixels of blur, within 0.01 of the coverage function (lit shells, whose highlight blurs by
/// the same c, within 0.03 of the reference: tests/all/depth_of_field.rs).
pub const COARSE_LEVELS: [CoarseLevel; 2] =
    [CoarseLevel { scale: 2, min_pixels: 12.0 }, CoarseLevel { scale: 4, min_pixels: 24.0 }];

/// One coarse level: its resolution's divisor and the least blur it draws, view pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoarseLevel {
    /// The divisor of the view's resolution.
    pub scale: u32,
    /// The least circle of confusion it draws, view pixels.
    pub min_pixels: f32,
}

/// A coarse run of fewer than this fraction of the primitives (1/N) is drawn with the finer
/// run beside it.
const MIN_RUN_FRACTION: usize = 16;

/// Runs of the split: the far levels (coarsest first), the middle, the near levels.
const RUNS: usize = 2 * COARSE_LEVELS.len() + 1;
/// The middle's run.
pub const MIDDLE: usize = COARSE_LEVELS.len();

/// The draw order's runs (instances of the shell draw, back to front) and the depths they split
/// at.
#[derive(Clone, Debug, PartialEq)]
pub struct ShellLayers {
    /// Back to front: the far levels, coarsest first, the middle ([`MIDDLE`]), the near levels,
    /// coarsest last.
    pub runs: [Range<u32>; RUNS],
    /// Run k holds the depths in `(bounds[k], bounds[k - 1]]` (the first up to infinity, the
    /// last down from minus infinity).
    bounds: [f32; RUNS - 1],
}

impl ShellLayers {
    /// The runs of an order whose entries have view depths `depths` (farthest first), for a
    /// lens and a camera that shows `pixels_per_unit` pixels per Å at depth 1 Å
    /// ([`Lens::blurred_beyond`]).
    pub fn split(depths: &[f32], lens: &Lens, pixels_per_unit: f32) -> Self {
        let blurred = COARSE_LEVELS.map(|level| lens.blurred_beyond(pixels_per_unit, level.min_pixels));
        // Farthest first: the far bounds from the coarsest level in, then the near ones out.
        let mut bounds: [f32; RUNS - 1] =
            std::array::from_fn(|k| if k < MIDDLE { blurred[MIDDLE - 1 - k].1 } else { blurred[k - MIDDLE].0 });
        let edge = |bounds: &[f32; RUNS - 1], k: usize| match k {
            0 => 0,
            k if k == RUNS => depths.len(),
            k => depths.partition_point(|&d| d > bounds[k - 1]),
        };
        // A layer costs its passes whatever it holds: a run of few primitives joins the finer
        // run beside it (towards the middle), from the outside in.
        let few = depths.len() / MIN_RUN_FRACTION;
        for k in 0..MIDDLE {
            if edge(&bounds, k + 1) - edge(&bounds, k) < few {
                bounds[k] = if k == 0 { f32::INFINITY } else { bounds[k - 1] };
            }
        }
        for k in (MIDDLE + 1..RUNS).rev() {
            if edge(&bounds, k + 1) - edge(&bounds, k) < few {
                bounds[k - 1] = if k == RUNS - 1 { -f32::INFINITY } else { bounds[k] };
            }
        }
        Self { runs: std::array::from_fn(|k| edge(&bounds, k) as u32..edge(&bounds, k + 1) as u32), bounds }
    }

    /// Whether any primitive is drawn coarse.
    pub fn any_coarse(&self) -> bool {
        self.runs.iter().enumerate().any(|(k, run)| k != MIDDLE && !run.is_empty())
    }

    /// The level of run `k`, none for the middle.
    pub fn level(k: usize) -> Option<CoarseLevel> {
        match k {
            k if k < MIDDLE => Some(COARSE_LEVELS[MIDDLE - 1 - k]),
            k if k > MIDDLE => Some(COARSE_LEVELS[k - MIDDLE - 1]),
            _ => None,
        }
    }

    /// The depths of the primitives' centres whose cores each run draws: the run's own,
    /// widened by a hair, so that the GPU's depths (rounded otherwise than the sort's) leave no
    /// core out. A core drawn twice is hidden by its other self: a farther layer lies behind
    /// the nearer ones' cores, a nearer one over them.
    pub fn core_depths(&self) -> [Vec2; RUNS] {
        let bound = |k: usize, side: f32| match k {
            0 => f32::MAX,
            k if k == RUNS => -f32::MAX,
            k => {
                let z = self.bounds[k - 1].clamp(-f32::MAX, f32::MAX);
                if z.abs() == f32::MAX { z } else { z + side * (1.0e-4 * z.abs() + 1.0e-3) }
            }
        };
        std::array::from_fn(|k| Vec2::new(bound(k + 1, -1.0), bound(k, 1.0)))
    }
}

/// How a coarse layer is laid onto the view.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum CoarseStage {
    /// Behind every core: where the view's depth is still the far plane.
    Behind,
    /// Over everything.
    Over,
}

/// The composite's pipelines: its layouts (the atom passes' three, which stay bound around it
/// in the view's one pass, and its own layer's as group 3), the filter and coarse.wgsl.
#[derive(Resource)]
pub struct CoarsePipelines {
    atom_layouts: [BindGroupLayoutDescriptor; 3],
    layout: BindGroupLayoutDescriptor,
    sampler: Sampler,
    fullscreen: FullscreenShader,
    shader: Handle<Shader>,
}

impl SpecializedRenderPipeline for CoarsePipelines {
    /// The stage, and the view's colour format and sample count.
    type Key = (CoarseStage, TextureFormat, u32);

    fn specialize(&self, (stage, format, samples): Self::Key) -> RenderPipelineDescriptor {
        RenderPipelineDescriptor {
            label: Some(format!("coarse_shells_{stage:?}").into()),
            layout: self.atom_layouts.iter().chain([&self.layout]).cloned().collect(),
            vertex: self.fullscreen.to_vertex_state(),
            // The fullscreen triangle lies on the far plane (reverse-Z depth 0).
            depth_stencil: Some(DepthStencilState {
                format: CORE_3D_DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(match stage {
                    CoarseStage::Behind => CompareFunction::GreaterEqual,
                    CoarseStage::Over => CompareFunction::Always,
                }),
                stencil: default(),
                bias: default(),
            }),
            multisample: MultisampleState { count: samples, ..default() },
            fragment: Some(FragmentState {
                shader: self.shader.clone(),
                entry_point: Some("fs_composite".into()),
                targets: vec![Some(ColorTargetState {
                    format,
                    blend: Some(BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: ColorWrites::ALL,
                })],
                ..default()
            }),
            ..default()
        }
    }
}

/// coarse.wgsl for the shader test.
#[cfg(test)]
pub fn coarse_shader_checks() -> crate::render::shaders::ShaderChecks {
    crate::render::shaders::ShaderChecks { variants: vec![("coarse.wgsl", vec![])], layouts: vec![] }
}

fn init_coarse_pipelines(
    mut commands: Commands,
    atoms: Res<PrimitivePipeline>,
    order: Res<DrawOrderLayout>,
    fullscreen: Res<FullscreenShader>,
    asset_server: Res<AssetServer>,
    device: Res<RenderDevice>,
) {
    let layout = BindGroupLayoutDescriptor::new(
        "coarse_shells_layout",
        &BindGroupLayoutEntries::sequential(
            ShaderStages::FRAGMENT,
            (texture_2d(TextureSampleType::Float { filterable: true }), sampler(SamplerBindingType::Filtering)),
        ),
    );
    let sampler = device.create_sampler(&SamplerDescriptor {
        label: Some("coarse_shells_sampler"),
        mag_filter: FilterMode::Linear,
        min_filter: FilterMode::Linear,
        ..default()
    });
    let shader = load_embedded_asset!(asset_server.as_ref(), "coarse.wgsl");
    let (view_layout, atoms_layout) = atoms.layouts();
    let atom_layouts = [view_layout, atoms_layout, order.0.clone()];
    commands.insert_resource(CoarsePipelines { atom_layouts, layout, sampler, fullscreen: fullscreen.clone(), shader });
}

/// A coverage view's coarse layers this frame: the runs, each coarse run's layer (colour and
/// depth at its level's resolution, and the bind group the composite reads it by), the
/// composite's pipelines, and the view's camera for each run (a slot of the shared view
/// uniforms: the view's own with the run's [`ShellLayers::core_depths`]).
#[derive(Component)]
pub struct CoarseShells {
    /// The runs of the draw order.
    pub layers: ShellLayers,
    /// Per run, its layer (none for the middle and for empty runs).
    pub targets: [Option<CoarseTarget>; RUNS],
    /// Laying a far layer behind the middle's cores.
    pub behind: CachedRenderPipelineId,
    /// Laying a near layer over everything.
    pub over: CachedRenderPipelineId,
    /// The cameras' slots, per run.
    pub offsets: [u32; RUNS],
}

/// One coarse layer.
pub struct CoarseTarget {
    /// Its colour, premultiplied.
    pub color: CachedTexture,
    /// Its depth, for its cores.
    pub depth: CachedTexture,
    /// The colour and its filter, for the composite.
    pub bind_group: BindGroup,
}

/// What making a view's [`CoarseShells`] takes.
#[derive(SystemParam)]
pub struct CoarseMaking<'w> {
    pipelines: Res<'w, CoarsePipelines>,
    specialized: ResMut<'w, SpecializedRenderPipelines<CoarsePipelines>>,
    textures: ResMut<'w, TextureCache>,
    device: Res<'w, RenderDevice>,
}

impl CoarseMaking<'_> {
    /// The coarse layers of a view of `size` pixels (its viewport) in `format` with `samples`,
    /// for the runs `layers` with cameras `offsets`.
    pub fn make(
        &mut self,
        layers: ShellLayers,
        offsets: [u32; RUNS],
        size: UVec2,
        (format, samples): (TextureFormat, u32),
        cache: &PipelineCache,
    ) -> CoarseShells {
        let targets = std::array::from_fn(|k| {
            let level = ShellLayers::level(k).filter(|_| !layers.runs[k].is_empty())?;
            Some(self.target((size / level.scale).max(UVec2::ONE), format, cache))
        });
        let mut specialize = |stage| self.specialized.specialize(cache, &self.pipelines, (stage, format, samples));
        let (behind, over) = (specialize(CoarseStage::Behind), specialize(CoarseStage::Over));
        CoarseShells { layers, targets, behind, over, offsets }
    }

    fn target(&mut self, size: UVec2, format: TextureFormat, cache: &PipelineCache) -> CoarseTarget {
        let (textures, device) = (&mut self.textures, &self.device);
        let mut texture = |label, format, usage| textures.get(device, plain_texture(label, size, format, usage));
        let color = texture("coarse_shells", format, TextureUsages::RENDER_ATTACHMENT | TextureUsages::TEXTURE_BINDING);
        let depth = texture("coarse_shells_depth", CORE_3D_DEPTH_FORMAT, TextureUsages::RENDER_ATTACHMENT);
        let bind_group = device.create_bind_group(
            "coarse_shells_bind_group",
            &cache.get_bind_group_layout(&self.pipelines.layout),
            &BindGroupEntries::sequential((&color.default_view, &self.pipelines.sampler)),
        );
        CoarseTarget { color, depth, bind_group }
    }
}

/// The composite's pipelines and the cleanup of [`CoarseShells`].
pub struct CoarsePlugin;

impl Plugin for CoarsePlugin {
    fn build(&self, app: &mut App) {
        embedded_asset!(app, "coarse.wgsl");
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app.world_mut().add_observer(remove_with::<MoleculeView, CoarseShells>);
        render_app
            .init_gpu_resource::<SpecializedRenderPipelines<CoarsePipelines>>()
            .add_systems(RenderStartup, init_coarse_pipelines.after(init_primitive_pipeline));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_order_splits_where_the_blur_passes_each_level() {
        let lens = Lens { focus_distance: 120.0, aperture_radius: 40.0 };
        let p = crate::optics::lens::pixels_per_unit(40.0, 360.0);
        // Depths every 0.01 Å from 145 to 100 (a molecule about the focus), farthest first.
        let depths: Vec<f32> = (0..4500).map(|k| 145.0 - 0.01 * k as f32).collect();
        let layers = ShellLayers::split(&depths, &lens, p);
        let pixels = |d: f32| lens.coc_pixels(d, p);
        // Runs tile the order, back to front, none empty here.
        assert_eq!(layers.runs[0].start, 0);
        assert_eq!(layers.runs[RUNS - 1].end, depths.len() as u32);
        assert!(layers.runs.windows(2).all(|w| w[0].end == w[1].start));
        assert!(layers.runs.iter().all(|r| !r.is_empty()) && layers.any_coarse());
        // Each coarse run's entries are blurred past its level's bound and short of the next's.
        for (k, run) in layers.runs.iter().enumerate() {
            let level = ShellLayers::level(k);
            let next = COARSE_LEVELS.iter().find(|l| l.min_pixels > level.map_or(0.0, |l| l.min_pixels));
            for i in run.clone() {
                let px = pixels(depths[i as usize]);
                assert!(level.is_none_or(|l| px >= l.min_pixels - 1e-3), "run {k}: {px} px");
                assert!(next.is_none_or(|l| px < l.min_pixels + 1e-3), "run {k}: {px} px");
            }
        }
        // Every entry's core is drawn by its own run's camera, and only within a hair of a bound
        // by the neighbouring run's too.
        let cores = layers.core_depths();
        for (i, &d) in depths.iter().enumerate() {
            let drawn: Vec<usize> = (0..RUNS).filter(|&k| (cores[k].x..=cores[k].y).contains(&d)).collect();
            let own = layers.runs.iter().position(|r| r.contains(&(i as u32))).unwrap();
            assert!(drawn.contains(&own), "{d}: {drawn:?}, own {own}");
            assert!(drawn.len() == 1 || (drawn.len() == 2 && drawn[1] == drawn[0] + 1), "{d}: {drawn:?}");
        }
        // A run of few primitives joins the finer one beside it: here the coarsest far one.
        let (_, far_8px) = lens.blurred_beyond(p, COARSE_LEVELS[1].min_pixels);
        let mostly_near: Vec<f32> = depths.iter().copied().filter(|&d| d < far_8px + 1.0).collect();
        let merged = ShellLayers::split(&mostly_near, &lens, p);
        assert!(merged.runs[0].is_empty() && !merged.runs[1].is_empty(), "{:?}", merged.runs);
        let cores = merged.core_depths();
        assert!(mostly_near.iter().all(|&d| (cores[1].x..=cores[1].y).contains(&d) || d <= cores[2].y));
        // A pinhole blurs nothing: everything is the middle, whose cores are all.
        let sharp = ShellLayers::split(&depths, &Lens { aperture_radius: 0.0, ..lens }, p);
        assert!(!sharp.any_coarse() && sharp.runs[MIDDLE] == (0..depths.len() as u32));
        let middle = sharp.core_depths()[MIDDLE];
        assert!(middle.x <= 0.0 && middle.y == f32::MAX, "{middle}");
    }
}
