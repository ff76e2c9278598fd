// Colour decoding and the lighting model every mode shares, so that modes differ only in
// their blur, never in their shading.
#define_import_path molfocus::shading

// `Shading` of src/render/gpu_types.rs.
const SHADING_LIT: u32 = #{SHADING_LIT}u;
const SHADING_FLAT: u32 = #{SHADING_FLAT}u;

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let low = c / 12.92;
    let high = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(high, low, c <= vec3<f32>(0.04045));
}

// An atom colour packed as sRGB bytes r, g, b, a (r in the low byte), as linear RGB + alpha.
fn unpack_srgb8(packed: u32) -> vec4<f32> {
    let c = unpack4x8unorm(packed);
    return vec4<f32>(srgb_to_linear(c.rgb), c.a);
}

// The head light: a key light just above and left of the eye, so that it moves with the camera.
fn to_light() -> vec3<f32> {
    return normalize(vec3<f32>(-0.3, 0.45, 1.0));
}

const AMBIENT: f32 = 0.18;
const DIFFUSE: f32 = 0.82;
const SPECULAR: f32 = 0.3;
const SHININESS: f32 = 48.0;

// An occlusion whose a exceeds 1 marks an unlit primitive (an outline's halo): `shade` and
// `shade_averaged` give its colour as it is.
const UNLIT_OCCLUSION: vec4<f32> = vec4<f32>(2.0, 0.0, 0.0, 0.0);

fn is_unlit(occlusion: vec4<f32>) -> bool {
    return occlusion.x > 1.0;
}

// The visible fraction of the sky at the surface point of normal `normal` of an atom whose
// occlusion is `occlusion` (a, b): a + b·n, linear in n (docs/method.md "Ambient occlusion"),
// so that at a mean normal it is the mean occlusion.
fn sky_visibility(occlusion: vec4<f32>, normal: vec3<f32>) -> f32 {
    return clamp(occlusion.x + dot(occlusion.yzw, normal), 0.0, 1.0);
}

// Blinn-Phong with the head light and a little ambient, both dimmed by the ambient occlusion
// (the highlight is not: it comes from the one light). `to_eye` points from the surface to
// the eye. Flat shading is the colour times the occlusion.
fn shade(albedo: vec3<f32>, normal: vec3<f32>, to_eye: vec3<f32>, mode: u32, occlusion: vec4<f32>) -> vec3<f32> {
    let sky = sky_visibility(occlusion, normal);
    if mode == SHADING_FLAT || is_unlit(occlusion) {
        return albedo * sky;
    }
    let diffuse = max(dot(normal, to_light()), 0.0);
    let specular = pow(max(dot(normal, half_vector_to(to_eye)), 0.0), SHININESS);
    return albedo * (AMBIENT + DIFFUSE * diffuse) * sky + vec3<f32>(SPECULAR * specular);
}

// `shade` averaged over a patch of the sphere whose normals have the mean `mean_normal`
// (docs/method.md "Lit shells"; |mean_normal| < 1 the more they spread), seen along the half
// vector `half_vector` of the light and the eye. Diffuse light is linear in the normal, so its
// average is the light dotted with the mean (clamped at the terminator). The highlight
// averaged over spread normals is a wider, dimmer lobe about the mean direction: Toksvig's
// (2005) filtered exponent s' = s m / (m + s (1 - m)) for m = |mean_normal|, the lobe scaled by
// (1 + s') / (1 + s) so that its energy stays, and evaluated with Schlick's (1994) rational
// form x / (s' - s' x + x) of x^s', as good here as `pow` by measurement (docs/method.md).
// With q = m + s (1 - m) and y = x m the scaled lobe is one fraction,
// y (q + s m) / (s m (m - y) + q y) / (1 + s): one division a fragment, not three.
// The occlusion is linear in the normal: at the mean normal it is its exact mean.
fn shade_averaged(albedo: vec3<f32>, mean_normal: vec3<f32>, half_vector: vec3<f32>, mode: u32, occlusion: vec4<f32>) -> vec3<f32> {
    let sky = sky_visibility(occlusion, mean_normal);
    if mode == SHADING_FLAT || is_unlit(occlusion) {
        return albedo * sky;
    }
    let diffuse = max(dot(mean_normal, to_light()), 0.0);
    let m = max(length(mean_normal), 1.0e-6);
    let q = m + SHININESS * (1.0 - m);
    let sm = SHININESS * m;
    // y: the mean normal along the half vector (x = y / m).
    let y = max(dot(mean_normal, half_vector), 0.0);
    let specular = y * (q + sm) / (sm * (m - y) + q * y) * (1.0 / (1.0 + SHININESS));
    return albedo * (AMBIENT + DIFFUSE * diffuse) * sky + vec3<f32>(SPECULAR * specular);
}

// The half vector of the head light and the direction to the eye.
fn half_vector_to(to_eye: vec3<f32>) -> vec3<f32> {
    return normalize(to_light() + to_eye);
}
