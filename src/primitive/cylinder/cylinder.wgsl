// Ray-cast cylinder impostors (bonds): the quad that bounds a cylinder's perspective
// silhouette, and the ray-cylinder intersection. View space throughout: the eye at the
// origin, looking down -z.
#define_import_path molfocus::cylinder

// A view-space vertex of the quad that bounds the perspective silhouette of every point within
// `radius` of the segment a-b (the cylinder with its ends, round or hidden). The quad lies in
// the plane through the midpoint m perpendicular to n = m / |m|. A point p of the segment
// projects (centrally, from the eye) into that plane at p (n·m) / (n·p), and a point within
// `radius` of p projects within radius (n·m) / (n·p - radius) of it, stretched by up to
// 1 / cos² of the angle between n and the ray to p where the plane is oblique to that ray:
// so the rectangle around the projected segment, widened by that at the nearer end, holds the
// silhouette. The caller culls segments with an end within `radius` of the eye plane.
fn cylinder_quad_vertex(a: vec3<f32>, b: vec3<f32>, radius: f32, corner: vec2<f32>) -> vec3<f32> {
    let m = 0.5 * (a + b);
    let n = normalize(m);
    let depth_m = dot(n, m);
    let depth_a = dot(n, a);
    let depth_b = dot(n, b);
    let pa = a * (depth_m / depth_a);
    let pb = b * (depth_m / depth_b);
    let cos_min = min(depth_a / length(a), depth_b / length(b));
    let half_width = radius * depth_m / ((min(depth_a, depth_b) - radius) * cos_min * cos_min);
    let along = pb - pa;
    let half_length = 0.5 * length(along);
    // Seen end-on the segment projects to a point: any direction in the plane will do.
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(n.y) > 0.9);
    let u = select(normalize(cross(helper, n)), along / (2.0 * half_length), half_length > 1.0e-6 * half_width);
    let v = cross(n, u);
    return 0.5 * (pa + pb) + u * (corner.x * (half_length + half_width)) + v * (corner.y * half_width);
}

// Closest approach of the ray t·dir (|dir| = 1) to the axis line a + s·axis (|axis| = 1), the
// two lines' common perpendicular: minimising |t dir - a - s axis|² gives, with e = dir·axis,
// t = (dir·a - e axis·a) / (1 - e²) and s = (e dir·a - axis·a) / (1 - e²). Returns
// (t, s, the distance between the lines, 1 - e²). The distance is taken from the difference
// of the two points, which keeps precision for thin bonds far from the eye.
fn ray_axis_approach(dir: vec3<f32>, a: vec3<f32>, axis: vec3<f32>) -> vec4<f32> {
    let e = dot(dir, axis);
    let sin2 = max(1.0 - e * e, 1.0e-12);
    let da = dot(dir, a);
    let ua = dot(axis, a);
    let t = (da - e * ua) / sin2;
    let s = (e * da - ua) / sin2;
    return vec4<f32>(t, s, length(dir * t - (a + axis * s)), sin2);
}

// How far before its closest approach to the axis the ray enters the infinite cylinder of
// radius `radius` (approach from ray_axis_approach, approach.z <= radius): across the axis
// the ray moves sin(angle) per unit of t, so sqrt(r² - distance²) / sin.
fn cylinder_entry_offset(approach: vec4<f32>, radius: f32) -> f32 {
    return sqrt(max(radius * radius - approach.z * approach.z, 0.0) / approach.w);
}

// Where the ray origin + t dir (|dir| = 1) enters the cylinder of `radius` around the axis
// a + s axis, 0 <= s <= length, in front of its origin: t, or -1 where it misses (the flat
// ends are not surfaces: the atoms' spheres hold them). What the sharp bond pass decides for
// its pinhole rays, for any ray: lens-mask's lens samples.
fn cylinder_entry(origin: vec3<f32>, dir: vec3<f32>, a: vec3<f32>, axis: vec3<f32>, length: f32, radius: f32) -> f32 {
    let approach = ray_axis_approach(dir, a - origin, axis);
    if approach.z > radius {
        return -1.0;
    }
    let t = approach.x - cylinder_entry_offset(approach, radius);
    let s = dot(origin + dir * t - a, axis);
    return select(-1.0, t, s >= 0.0 && s <= length && t > 0.0);
}
