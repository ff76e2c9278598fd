//! The surfaces' atlas on the GPU (group 1 of the primitive pipelines, after the buffers): two
//! 3D textures holding every surface's grid ([`crate::primitive::surface::Atlas`]), the signed
//! distances as 16-bit floats and the nearest atoms' colours as sRGB bytes, both interpolated by
//! one linear sampler (the hardware's trilinear filter is the surface's interpolant). A scene
//! without surfaces binds a single texel.

use crate::scene::SurfaceShape;
use bevy::render::render_resource::{
    AddressMode, Extent3d, FilterMode, Origin3d, Sampler, SamplerDescriptor, TexelCopyBufferLayout,
    TexelCopyTextureInfo, Texture, TextureAspect, TextureDescriptor, TextureDimension, TextureFormat, TextureUsages,
    TextureView, TextureViewDescriptor,
};
use bevy::render::renderer::{RenderDevice, RenderQueue};

/// The distance texture's format: filterable everywhere, unlike 32-bit floats.
pub const DISTANCE_FORMAT: TextureFormat = TextureFormat::R16Float;
/// The colour texture's format: filtered in linear light.
pub const COLOR_FORMAT: TextureFormat = TextureFormat::Rgba8UnormSrgb;

/// The atlas's textures and sampler.
pub struct SurfaceAtlas {
    dims: [u32; 3],
    distance: Texture,
    color: Texture,
    /// The distance texture's view.
    pub distance_view: TextureView,
    /// The colour texture's view.
    pub color_view: TextureView,
    /// The linear sampler both are read with.
    pub sampler: Sampler,
}

impl SurfaceAtlas {
    /// An atlas of `dims` texels (unwritten).
    pub fn new(device: &RenderDevice, dims: [u32; 3]) -> SurfaceAtlas {
        let dims = dims.map(|d| d.max(1));
        let texture = |label, format| {
            device.create_texture(&TextureDescriptor {
                label: Some(label),
                size: Extent3d { width: dims[0], height: dims[1], depth_or_array_layers: dims[2] },
                mip_level_count: 1,
                sample_count: 1,
                dimension: TextureDimension::D3,
                format,
                usage: TextureUsages::TEXTURE_BINDING | TextureUsages::COPY_DST,
                view_formats: &[],
            })
        };
        let distance = texture("surface_distance", DISTANCE_FORMAT);
        let color = texture("surface_colour", COLOR_FORMAT);
        let sampler = device.create_sampler(&SamplerDescriptor {
            label: Some("surface_sampler"),
            address_mode_u: AddressMode::ClampToEdge,
            address_mode_v: AddressMode::ClampToEdge,
            address_mode_w: AddressMode::ClampToEdge,
            mag_filter: FilterMode::Linear,
            min_filter: FilterMode::Linear,
            ..Default::default()
        });
        let view = |t: &Texture| t.create_view(&TextureViewDescriptor::default());
        SurfaceAtlas { dims, distance_view: view(&distance), color_view: view(&color), distance, color, sampler }
    }

    /// Whether it has the size `shape`'s atlas needs.
    pub fn fits(&self, shape: &SurfaceShape) -> bool {
        self.dims == shape.atlas.dims.map(|d| d.max(1))
    }

    /// Uploads the distances.
    pub fn write_distances(&self, queue: &RenderQueue, shape: &SurfaceShape) {
        write(queue, &self.distance, self.dims, bytemuck::cast_slice(&shape.distances), 2);
    }

    /// Uploads the colours.
    pub fn write_colors(&self, queue: &RenderQueue, shape: &SurfaceShape) {
        write(queue, &self.color, self.dims, bytemuck::cast_slice(&shape.colors), 4);
    }
}

/// `texture`'s `dims` texels of `texel` bytes (nothing if `data` is not that).
fn write(queue: &RenderQueue, texture: &Texture, dims: [u32; 3], data: &[u8], texel: u32) {
    let [w, h, d] = dims;
    if data.len() != (w * h * d * texel) as usize {
        return;
    }
    queue.write_texture(
        TexelCopyTextureInfo { texture, mip_level: 0, origin: Origin3d::ZERO, aspect: TextureAspect::All },
        data,
        TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * texel), rows_per_image: Some(h) },
        Extent3d { width: w, height: h, depth_or_array_layers: d },
    );
}
