//! The 3D view is the window less the panel: the panel reports how much of the window's left it
//! covers, and the camera's projection is moved off centre (Bevy's sub-camera view of a wider
//! image) so that the view's centre is the free part's centre. Everything that projects
//! through the camera (picking, the overlays, labels, the focal plane) follows, since they all
//! use its projection; framing uses the free part's aspect.

use bevy::camera::SubCameraView;
use bevy::prelude::*;

/// How much of the window's left edge the panel covers.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewInset {
    /// Logical pixels (0: the view is the whole window).
    pub left: f32,
    /// Whether the panel has said so yet (a molecule is framed once it has).
    pub measured: bool,
}

/// The sub-camera view that centres the view on the part of a `size` window right of `inset`
/// (physical pixels): the window is the left `size` of an image `inset` wider, whose centre
/// is the free part's centre. `None` without an inset.
pub fn off_centre_view(size: UVec2, inset: u32) -> Option<SubCameraView> {
    let inset = inset.min(size.x.saturating_sub(1));
    (inset > 0 && size.y > 0).then(|| SubCameraView {
        full_size: UVec2::new(size.x + inset, size.y),
        offset: Vec2::ZERO,
        size,
    })
}

/// The aspect (width / height) of the part of the view a camera shows its subject in: the free
/// part beside the panel.
pub fn free_aspect(camera: &Camera, inset: ViewInset) -> Option<f32> {
    let size = camera.logical_viewport_size()?;
    let width = (size.x - inset.left).max(1.0);
    (size.y > 0.0).then(|| width / size.y)
}

/// Moves each camera's image off centre by the panel's inset, when either changes.
pub fn fit_cameras_to_view_area(inset: Res<ViewInset>, mut cameras: Query<&mut Camera, With<Projection>>) {
    for mut camera in &mut cameras {
        let Some(size) = camera.physical_viewport_size() else { continue };
        let scale = camera.target_scaling_factor().unwrap_or(1.0);
        let wanted = off_centre_view(size, (inset.left * scale).round() as u32);
        if camera.sub_camera_view != wanted {
            camera.sub_camera_view = wanted;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::camera::{CameraProjection, PerspectiveProjection};

    #[test]
    fn the_free_part_is_centred_and_keeps_the_vertical_field_of_view() {
        let (size, inset) = (UVec2::new(1280, 720), 280);
        let view = off_centre_view(size, inset).unwrap();
        let mut projection = PerspectiveProjection { fov: 40f32.to_radians(), ..default() };
        projection.update(size.x as f32, size.y as f32);
        let clip = projection.get_clip_from_view_for_sub(&view);
        // A point on the view axis lands at the free part's centre, pixel x = 280 + 1000 / 2.
        let p = clip * Vec4::new(0.0, 0.0, -50.0, 1.0);
        let x = (p.x / p.w + 1.0) * 0.5 * size.x as f32;
        assert!((x - 780.0).abs() < 1e-3, "{x}");
        // The vertical scale is the centred camera's: a point at the top of the field is at y = 0.
        let top = clip * Vec4::new(0.0, 50.0 * 20f32.to_radians().tan(), -50.0, 1.0);
        assert!((top.y / top.w - 1.0).abs() < 1e-5);
        assert_eq!(off_centre_view(size, 0), None);
    }
}
