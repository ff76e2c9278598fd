//! Reading a view back to the CPU, for headless renders, tests and recordings: the final
//! colour (sRGB bytes) and the depth buffer (reverse-Z) of every camera that carries
//! [`CaptureView`], each frame, sent over a channel once the GPU has finished the frame; and
//! writing an image to a PNG file without ever leaving a truncated one. A mode that counts
//! something per frame fills the view's [`FrameReports`] in [`CaptureSystems::Collect`], after
//! the GPU has finished the frame; capture reads it without knowing the mode.

use super::draw::primitives::GpuPrimitives;
use super::draw::views::PrimitiveDrawLog;
use crate::scene::AtomRevision;
use bevy::core_pipeline::{Core3d, Core3dSystems};
use bevy::ecs::query::QueryItem;
use bevy::prelude::*;
use bevy::render::extract_component::{ExtractComponent, ExtractComponentPlugin};
use bevy::render::render_resource::*;
use bevy::render::renderer::{RenderContext, RenderDevice, ViewQuery};
use bevy::render::sync_component::SyncComponent;
use bevy::render::view::{ViewDepthTexture, ViewTarget};
use bevy::render::{Render, RenderApp, RenderSystems};
use std::path::Path;
use std::sync::mpsc::Sender;

/// Reading views back: their readback buffers, the copy after post-processing, and the frame
/// sent to the capturing camera's channel.
pub struct CapturePlugin;

impl Plugin for CapturePlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins(ExtractComponentPlugin::<CaptureView>::default());
        let Some(render_app) = app.get_sub_app_mut(RenderApp) else { return };
        render_app
            .init_resource::<CapturedFrameFinished>()
            .configure_sets(
                Render,
                (CaptureSystems::Map, CaptureSystems::Poll, CaptureSystems::Collect, CaptureSystems::Send)
                    .chain()
                    .in_set(RenderSystems::Cleanup),
            )
            .add_systems(
                Render,
                (
                    prepare_capture_buffers.in_set(RenderSystems::PrepareResources),
                    map_captures.in_set(CaptureSystems::Map),
                    wait_for_captured_frame.in_set(CaptureSystems::Poll),
                    (send_captures, wait_for_gpu.run_if(resource_exists::<WaitForGpuEachFrame>), clear_draw_log)
                        .chain()
                        .in_set(CaptureSystems::Send),
                ),
            )
            .add_systems(Core3d, capture_view_textures.after(Core3dSystems::PostProcess));
    }
}

/// Put on a camera to receive a [`FrameCapture`] of every frame it renders.
#[derive(Component, Clone)]
pub struct CaptureView(pub Sender<FrameCapture>);

/// The steps of reading a captured frame back, in order, at the end of the render frame.
#[derive(SystemSet, Debug, Clone, PartialEq, Eq, Hash)]
pub enum CaptureSystems {
    /// Readback buffers start mapping (a mode maps its own counters here too).
    Map,
    /// The CPU waits for the GPU to finish the frame.
    Poll,
    /// Modes put what they counted into the view's [`FrameReports`].
    Collect,
    /// Frames go to their channels.
    Send,
}

/// What modes counted in a captured view's frame, filled in [`CaptureSystems::Collect`]; made
/// anew with each frame's extraction.
#[derive(Component, Clone, Debug, Default)]
pub struct FrameReports {
    /// Lens-mask's counts.
    pub lens_mask: Option<LensMaskStats>,
}

/// What the last frame of a lens-mask view counted (`counters` in the shaders, after the
/// pool's node counter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LensMaskStats {
    /// Pixels that lost fragments to a full pool while samples were still open.
    pub degraded_pixels: u32,
    /// Fragments that found the pool spent (resolved as scalar coverage).
    pub lost_fragments: u32,
    /// Fragments in the pixels' lists, all together.
    pub fragments: u32,
    /// The longest list of a pixel.
    pub longest_list: u32,
}

impl SyncComponent for CaptureView {
    type Target = (CaptureView, FrameReports);
}

impl ExtractComponent for CaptureView {
    type QueryData = &'static CaptureView;
    type QueryFilter = ();
    type Out = (CaptureView, FrameReports);

    fn extract_component(capture: QueryItem<'_, '_, Self::QueryData>) -> Option<Self::Out> {
        Some((capture.clone(), FrameReports::default()))
    }
}

/// Whether the GPU finished this frame's work for the captures (the wait can fail when the
/// device is lost).
#[derive(Resource, Default)]
pub struct CapturedFrameFinished(bool);

/// One rendered frame of a view.
#[derive(Clone, Debug)]
pub struct FrameCapture {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Row-major sRGB bytes, 4 per pixel, top row first.
    pub rgba: Vec<u8>,
    /// Row-major reverse-Z depth (1 at the near plane, 0 at infinity), top row first.
    pub depth: Vec<f32>,
    /// Whether the atom passes drew into this frame with ready pipelines, and no pipeline
    /// (Bevy's post-processing included) was still waiting to compile: the frame shows
    /// everything it should.
    pub atoms_drawn: bool,
    /// The atom data the frame shows.
    pub atoms: AtomRevision,
    /// In the lens-mask mode, what the frame counted (overflows among them).
    pub lens_mask: Option<LensMaskStats>,
}

impl FrameCapture {
    /// The RGBA8 sRGB pixel at (x, y), from the top left.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y * self.width + x) as usize;
        [self.rgba[i], self.rgba[i + 1], self.rgba[i + 2], self.rgba[i + 3]]
    }

    /// The reverse-Z depth at (x, y) (`NEAR_PLANE_ANGSTROM` over the view depth; 0: nothing).
    pub fn depth_at(&self, x: u32, y: u32) -> f32 {
        self.depth[(y * self.width + x) as usize]
    }

    /// Each pixel's view depth, Å along the camera's forward axis from the eye (the infinite
    /// reverse-Z projection's depth is `NEAR_PLANE_ANGSTROM / z`), NaN where nothing is
    /// drawn; row-major, top row first.
    pub fn view_depths(&self) -> Vec<f32> {
        let near = crate::optics::NEAR_PLANE_ANGSTROM;
        self.depth.iter().map(|&d| if d > 0.0 { near / d } else { f32::NAN }).collect()
    }

    /// The frame as an image (for saving).
    pub fn to_image(&self) -> image::RgbaImage {
        image::RgbaImage::from_raw(self.width, self.height, self.rgba.clone()).expect("capture size matches its pixels")
    }

    /// The frame as an image, its pixels moved rather than copied (a movie's every frame).
    pub fn into_image(self) -> image::RgbaImage {
        image::RgbaImage::from_raw(self.width, self.height, self.rgba).expect("capture size matches its pixels")
    }
}

/// Render-world readback buffers of one capturing view.
#[derive(Component)]
pub struct CaptureBuffers {
    color: Buffer,
    depth: Buffer,
    size: UVec2,
    row_bytes: u32,
}

/// Present in the render world: wait for the GPU at the end of every frame, so that frame
/// times measured on the CPU include the GPU's work (benchmarks).
#[derive(Resource)]
pub struct WaitForGpuEachFrame;

/// Readback buffers for every capturing view, made anew only when its size changes (a 1080p
/// recording would otherwise allocate 16 MB a frame); each frame's capture maps and unmaps
/// them before the next one is drawn.
pub fn prepare_capture_buffers(
    mut commands: Commands,
    views: Query<(Entity, &ViewTarget, Option<&CaptureBuffers>), With<CaptureView>>,
    stale: Query<Entity, (With<CaptureBuffers>, Without<CaptureView>)>,
    device: Res<RenderDevice>,
    mut warned: Local<bool>,
) {
    // Views are retained across frames; one that stopped capturing keeps no buffers.
    for entity in &stale {
        commands.entity(entity).remove::<CaptureBuffers>();
    }
    for (entity, target, existing) in &views {
        if target.main_texture_format().block_copy_size(None) != Some(4) {
            if !*warned {
                warn!("capture needs a 4-byte colour format, not {:?}", target.main_texture_format());
                *warned = true;
            }
            continue;
        }
        let texture = target.main_texture();
        let size = UVec2::new(texture.width(), texture.height());
        if existing.is_some_and(|buffers| buffers.size == size) {
            continue;
        }
        let row_bytes = RenderDevice::align_copy_bytes_per_row(4 * size.x as usize) as u32;
        let buffer = |label| {
            device.create_buffer(&BufferDescriptor {
                label: Some(label),
                size: row_bytes as u64 * size.y as u64,
                usage: BufferUsages::COPY_DST | BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        };
        commands.entity(entity).insert(CaptureBuffers {
            color: buffer("capture_color"),
            depth: buffer("capture_depth"),
            size,
            row_bytes,
        });
    }
}

/// Copies the finished colour and depth of the view (after post-processing).
pub fn capture_view_textures(
    view: ViewQuery<(&ViewTarget, &ViewDepthTexture, &CaptureBuffers), With<CaptureView>>,
    mut ctx: RenderContext,
) {
    let (target, depth, buffers) = view.into_inner();
    let extent = Extent3d { width: buffers.size.x, height: buffers.size.y, depth_or_array_layers: 1 };
    let layout = TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(buffers.row_bytes), rows_per_image: None };
    let encoder = ctx.command_encoder();
    encoder.copy_texture_to_buffer(
        target.main_texture().as_image_copy(),
        TexelCopyBufferInfo { buffer: &buffers.color, layout },
        extent,
    );
    encoder.copy_texture_to_buffer(
        TexelCopyTextureInfo {
            texture: &depth.texture,
            mip_level: 0,
            origin: Origin3d::ZERO,
            aspect: TextureAspect::DepthOnly,
        },
        TexelCopyBufferInfo { buffer: &buffers.depth, layout },
        extent,
    );
}

/// Starts mapping every capturing view's readback buffers.
pub fn map_captures(views: Query<&CaptureBuffers, With<CaptureView>>) {
    for buffers in &views {
        buffers.color.slice(..).map_async(MapMode::Read, |_| {});
        buffers.depth.slice(..).map_async(MapMode::Read, |_| {});
    }
}

/// Waits for the GPU to finish the frame, where a view captures it.
pub fn wait_for_captured_frame(
    views: Query<(), With<CaptureView>>,
    device: Res<RenderDevice>,
    mut finished: ResMut<CapturedFrameFinished>,
) {
    finished.0 = false;
    if views.is_empty() {
        return;
    }
    match device.poll(PollType::wait_indefinitely()) {
        Ok(_) => finished.0 = true,
        Err(e) => error!("waiting for the GPU to finish a captured frame failed: {e}"),
    }
}

/// Sends each read-back frame, with what the modes reported, to its view's capture channel.
pub fn send_captures(
    mut views: Query<(Entity, &CaptureView, &CaptureBuffers, &mut FrameReports)>,
    finished: Res<CapturedFrameFinished>,
    draw_log: Res<PrimitiveDrawLog>,
    atoms: Option<Res<GpuPrimitives>>,
    pipeline_cache: Res<PipelineCache>,
) {
    if !finished.0 {
        return;
    }
    let pipelines_ready = pipeline_cache.waiting_pipelines().next().is_none();
    let drawn = draw_log.0.lock().unwrap_or_else(|e| e.into_inner());
    for (entity, capture, buffers, mut reports) in &mut views {
        let (w, h) = (buffers.size.x as usize, buffers.size.y as usize);
        let unpad = |buffer: &Buffer| {
            let data = buffer.slice(..).get_mapped_range();
            let mut out = Vec::with_capacity(4 * w * h);
            for row in data.chunks(buffers.row_bytes as usize).take(h) {
                out.extend_from_slice(&row[..4 * w]);
            }
            drop(data);
            buffer.unmap();
            out
        };
        let rgba = unpad(&buffers.color);
        let depth = bytemuck::pod_collect_to_vec::<u8, f32>(&unpad(&buffers.depth));
        // The receiver may be gone (a renderer being dropped); nothing is lost then.
        let _ = capture.0.send(FrameCapture {
            width: w as u32,
            height: h as u32,
            rgba,
            depth,
            atoms_drawn: pipelines_ready && drawn.contains(&entity),
            atoms: atoms.as_ref().map(|a| a.revision).unwrap_or_default(),
            lens_mask: reports.lens_mask.take(),
        });
    }
}

/// Empties the draw log for the next frame.
pub fn clear_draw_log(draw_log: Res<PrimitiveDrawLog>) {
    draw_log.0.lock().unwrap_or_else(|e| e.into_inner()).clear();
}

/// Blocks until the GPU has finished the frame (benchmarks).
pub fn wait_for_gpu(device: Res<RenderDevice>) {
    if let Err(e) = device.poll(PollType::wait_indefinitely()) {
        error!("waiting for the GPU failed: {e}");
    }
}

/// Writes the image as PNG next to the destination and renames, so that a failed write never
/// leaves a truncated file under the final name.
pub fn save_png(image: &image::RgbaImage, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    save_atomically(path, "image", |partial| image.save_with_format(partial, image::ImageFormat::Png))
}

/// Writes a float image (`height` rows of `width` values, top row first; the view depth) as
/// NumPy's `.npy`, as [`save_png`] writes its PNG.
pub fn save_npy(values: &[f32], width: u32, height: u32, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let bytes = crate::pixels::npy::npy_f32(height as usize, width as usize, values);
    save_atomically(path, "depth", |partial| std::fs::write(partial, &bytes))
}

/// `write` to a file beside `path`, renamed to `path` once whole; an error names the file and
/// `what` it held.
fn save_atomically<E: std::fmt::Display>(
    path: &Path,
    what: &str,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = std::path::PathBuf::from(partial);
    let described = |e: &dyn std::fmt::Display| format!("{}: cannot write the {what}: {e}", path.display());
    write(&partial).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        described(&e)
    })?;
    std::fs::rename(&partial, path).map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        described(&e)
    })?;
    Ok(())
}
