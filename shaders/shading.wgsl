// Colour decoding and the lighting model every mode shares, so that modes differ only in
// their blur, never in their shading.
#define_import_path molfocus::shading

// Keep in sync with `Shading` in src/render/gpu_types.rs.
const SHADING_LIT: u32 = 0u;
const SHADING_FLAT: u32 = 1u;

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

// Blinn-Phong with a head light (a key light just above and left of the eye, so that it
// moves with the camera) and a little ambient. `to_eye` points from the surface to the eye.
fn shade(albedo: vec3<f32>, normal: vec3<f32>, to_eye: vec3<f32>, mode: u32) -> vec3<f32> {
    if mode == SHADING_FLAT {
        return albedo;
    }
    let to_light = normalize(vec3<f32>(-0.3, 0.45, 1.0));
    let diffuse = max(dot(normal, to_light), 0.0);
    let half_vector = normalize(to_light + to_eye);
    let specular = pow(max(dot(normal, half_vector), 0.0), 48.0) * step(0.0, diffuse);
    let ambient = 0.18;
    return albedo * (ambient + 0.82 * diffuse) + vec3<f32>(0.3 * specular);
}
