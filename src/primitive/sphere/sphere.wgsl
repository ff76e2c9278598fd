// Ray-cast sphere impostors: the quad that bounds a sphere's perspective silhouette, and the
// ray-sphere intersection. View space throughout: the eye at the origin, looking down -z.
#define_import_path molfocus::sphere

// A view-space vertex of the quad that bounds the exact perspective silhouette of a sphere of
// radius `radius` at `centre`. The quad lies in the plane through the centre perpendicular to
// the eye-centre axis; the tangent cone from the eye (half-angle asin(radius / L), L the
// distance to the centre) crosses that plane in a circle of radius radius * L / sqrt(L^2 - radius^2),
// and every ray that touches the sphere passes through that circle.
fn sphere_quad_vertex(centre: vec3<f32>, radius: f32, corner: vec2<f32>) -> vec3<f32> {
    let dist2 = dot(centre, centre);
    let axis = centre * inverseSqrt(dist2);
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(axis.y) > 0.9);
    let u = normalize(cross(helper, axis));
    let v = cross(axis, u);
    let half_size = radius * sqrt(dist2 / max(dist2 - radius * radius, 1e-12));
    return centre + (corner.x * u + corner.y * v) * half_size;
}

// Ray parameter where the ray enters the sphere, given its closest approach `approach`
// (from ray_closest_approach) with approach.y <= radius.
fn sphere_entry(approach: vec2<f32>, radius: f32) -> f32 {
    return approach.x - sqrt(max(radius * radius - approach.y * approach.y, 0.0));
}

// The view depth where the ray origin + s dir enters the sphere, for a ray whose point at
// s = 1 lies at view depth `focus_distance` (a lens sample's, towards its focal-plane point),
// or a huge depth when it misses.
fn ray_entry_depth(origin: vec3<f32>, dir: vec3<f32>, sphere: vec4<f32>, focus_distance: f32) -> f32 {
    let oc = sphere.xyz - origin;
    let dd = dot(dir, dir);
    let b = dot(dir, oc);
    let across = cross(oc, dir);
    let h = sphere.w * sphere.w * dd - dot(across, across);
    if h < 0.0 {
        return 3.0e38;
    }
    return (b - sqrt(h)) / dd * focus_distance;
}
