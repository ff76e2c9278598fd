// The focal-plane overlay: the plane in focus (view depth z_f of docs/method.md) drawn as a
// translucent sheet, so that what lies behind it is washed with its colour, and a line where
// it cuts the atoms' surfaces. The user sees where the focus is without reading CoC numbers.
#define_import_path molfocus::focal_plane

const FOCAL_PLANE_COLOR: vec3<f32> = vec3<f32>(0.05, 0.95, 0.85);
// Opacity of the sheet over what is behind it, and of the line.
const SHEET_OPACITY: f32 = 0.3;
const LINE_OPACITY: f32 = 0.9;

// `overlay` is ViewParams::focal_plane: (z_f, line half-width per unit depth; 0 when off).
// `depth` is the view depth of the shaded surface point.
fn with_focal_plane(color: vec3<f32>, depth: f32, overlay: vec2<f32>) -> vec3<f32> {
    if overlay.y <= 0.0 {
        return color;
    }
    // The line's half-width is a fixed number of pixels at this depth, measured along the
    // view axis; where the surface faces the eye the band is wider on screen, as a depth
    // band should be.
    let half_width = overlay.y * depth;
    let line = 1.0 - smoothstep(half_width, 2.0 * half_width, abs(depth - overlay.x));
    let sheet = select(0.0, SHEET_OPACITY, depth > overlay.x);
    return mix(color, FOCAL_PLANE_COLOR, max(sheet, LINE_OPACITY * line));
}
