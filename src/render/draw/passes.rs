//! What the passes that draw straight into the view share (the sharp pass, coverage's): a pass
//! into the view's colour and depth, and the primitive pipelines' draws with their bind groups.

use super::QUAD_VERTICES;
use super::primitives::GpuPrimitives;
use bevy::camera::Viewport;
use bevy::render::render_phase::TrackedRenderPass;
use bevy::render::render_resource::*;
use bevy::render::renderer::RenderContext;
use bevy::render::view::{ViewDepthTexture, ViewTarget};

/// One draw of the primitive pipelines: (pipeline, instances, bind group 2).
pub type AtomDrawCall<'a> = Option<(&'a RenderPipeline, std::ops::Range<u32>, Option<&'a BindGroup>)>;

/// What every atom draw binds: the views' cameras with this view's offset (group 0) and the
/// atoms (group 1).
pub type Bound<'a> = (&'a BindGroup, u32, &'a GpuPrimitives);

/// A pass into the view's colour and depth.
pub fn view_pass<'a>(
    ctx: &'a mut RenderContext,
    target: &ViewTarget,
    depth: &ViewDepthTexture,
    label: &'static str,
) -> TrackedRenderPass<'a> {
    begin_pass(ctx, label, target.get_color_attachment(), depth.get_attachment(StoreOp::Store))
}

/// A pass into `color` and `depth`.
pub fn begin_pass<'a>(
    ctx: &'a mut RenderContext,
    label: &'static str,
    color: RenderPassColorAttachment,
    depth: RenderPassDepthStencilAttachment,
) -> TrackedRenderPass<'a> {
    ctx.begin_tracked_render_pass(RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(color)],
        depth_stencil_attachment: Some(depth),
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// Binds a view's camera (group 0) and the primitives (group 1), then makes each draw (its
/// pipeline, its instances, its group 2), within `viewport` where one is given.
pub fn draw_atoms<'a>(
    pass: &mut TrackedRenderPass<'a>,
    viewport: Option<&Viewport>,
    bound: Bound<'a>,
    draws: &[AtomDrawCall<'a>],
) {
    let (view_bind_group, offset, atoms) = bound;
    if let Some(viewport) = viewport {
        pass.set_camera_viewport(viewport);
    }
    pass.set_bind_group(0, view_bind_group, &[offset]);
    pass.set_bind_group(1, &atoms.bind_group, &[]);
    for (pipeline, instances, order) in draws.iter().flatten() {
        pass.set_render_pipeline(pipeline);
        if let Some(order) = order {
            pass.set_bind_group(2, order, &[]);
        }
        pass.draw(0..QUAD_VERTICES, instances.clone());
    }
}
