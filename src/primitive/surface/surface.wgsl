// Molecular surfaces as the zero level set of a signed distance grid's trilinear interpolant
// (src/primitive/surface/): reading a surface primitive's grid from the atlas, and the ray
// march that src/primitive/surface/hit.rs mirrors on the CPU. Grid coordinates: point (i, j, k)
// of a surface's grid lies at origin + spacing (i, j, k), world space.
#define_import_path molfocus::surface

#import molfocus::primitives::{view, primitives, surface_distance, surface_colour, surface_sampler}

// `TILE`, `WHOLE`, `NEAR` of src/primitive/surface/mod.rs; `STEP_SCALE`, `MIN_STEP`, `REFINE_STEPS` of
// its hit.rs.
const TILE: f32 = f32(#{SURFACE_TILE}u);
const WHOLE: u32 = #{SURFACE_WHOLE}u;
const NEAR: u32 = #{SURFACE_NEAR}u;
const STEP_SCALE: f32 = f32(#{SURFACE_STEP_PERMILLE}u) / 1000.0;
const MIN_STEP: f32 = f32(#{SURFACE_MIN_STEP_PERMILLE}u) / 1000.0;
const REFINE_STEPS: u32 = #{SURFACE_REFINE_STEPS}u;
// Steps a march takes at most: a tile's diagonal is 14 cells, and sphere tracing crosses it
// in a few unless the ray grazes the surface; coverage's rays cross a whole grid, far from the
// surface in long steps.
const MAX_STEPS: u32 = 160u;
const MISS: f32 = -1.0;

// `GpuSurfaceHeader`: the grid's first point and spacing, its offset in the atlas and its
// points per axis; whether it is shaded by its own ambient occlusion.
struct SurfaceGrid {
    origin: vec3<f32>,
    spacing: f32,
    offset: vec3<f32>,
    points: vec3<f32>,
    occluded: bool,
}

fn surface_grid(header: u32) -> SurfaceGrid {
    let first = primitives[header];
    let placed = bitcast<vec4<u32>>(primitives[header + 1u]);
    let offset = vec3<f32>(placed.xyz & vec3<u32>(0xffffu));
    return SurfaceGrid(first.xyz, first.w, offset, vec3<f32>(placed.xyz >> vec3<u32>(16u)), placed.w != 0u);
}

// A surface primitive (`GpuSurfaceRecord`): its grid and the box of grid coordinates it draws,
// a tile's cells or, for a whole record (near or far), the grid.
struct SurfacePiece {
    grid: SurfaceGrid,
    low: vec3<f32>,
    high: vec3<f32>,
    whole: bool,
    near: bool,
}

fn surface_piece(primitive: u32) -> SurfacePiece {
    let record = bitcast<vec4<u32>>(primitives[primitive]);
    let grid = surface_grid(record.w & ~(WHOLE | NEAR));
    let last = grid.points - 1.0;
    let near = (record.w & NEAR) != 0u;
    if (record.w & WHOLE) != 0u {
        return SurfacePiece(grid, vec3<f32>(0.0), last, true, near);
    }
    let low = vec3<f32>(record.xyz);
    return SurfacePiece(grid, low, min(low + TILE, last), false, false);
}

// The sphere around a piece's box, world.
fn piece_bound(piece: SurfacePiece) -> vec4<f32> {
    let centre = piece.grid.origin + piece.grid.spacing * 0.5 * (piece.low + piece.high);
    return vec4<f32>(centre, 0.5 * piece.grid.spacing * length(piece.high - piece.low));
}

// The atlas coordinate of grid point g, kept inside the grid (its neighbours in the atlas are
// other grids').
fn atlas_point(grid: SurfaceGrid, g: vec3<f32>) -> vec3<f32> {
    let inside = clamp(g, vec3<f32>(0.0), grid.points - 1.0);
    return (grid.offset + inside + 0.5) / vec3<f32>(textureDimensions(surface_distance));
}

// The signed distance at grid point g, Å (negative inside).
fn field_at(grid: SurfaceGrid, g: vec3<f32>) -> f32 {
    return textureSampleLevel(surface_distance, surface_sampler, atlas_point(grid, g), 0.0).r;
}

// The colour at grid point g: its nearest atoms', blended (linear).
fn colour_at(grid: SurfaceGrid, g: vec3<f32>) -> vec3<f32> {
    return textureSampleLevel(surface_colour, surface_sampler, atlas_point(grid, g), 0.0).rgb;
}

// The outward unit normal at grid point g (world): the field's gradient by central
// differences half a grid step apart.
fn normal_at(grid: SurfaceGrid, g: vec3<f32>) -> vec3<f32> {
    let h = vec2<f32>(0.5, 0.0);
    let gradient = vec3<f32>(
        field_at(grid, g + h.xyy) - field_at(grid, g - h.xyy),
        field_at(grid, g + h.yxy) - field_at(grid, g - h.yxy),
        field_at(grid, g + h.yyx) - field_at(grid, g - h.yyx),
    );
    let length2 = dot(gradient, gradient);
    return select(vec3<f32>(0.0, 0.0, 1.0), gradient * inverseSqrt(length2), length2 > 1.0e-12);
}

// The sky a surface point sees from its own field (the SDF ambient occlusion of Evans 2006,
// "Fast approximations for global illumination on dynamic scenes"): along the normal at
// heights h, the field falls short of h where other parts of the surface are near, and the
// shortfall darkens the point. As the occlusion (a, b) that `shade` takes, b = 0; none
// where the surface is not occluded.
fn surface_occlusion(grid: SurfaceGrid, g: vec3<f32>, normal: vec3<f32>) -> vec4<f32> {
    if !grid.occluded {
        return vec4<f32>(1.0, 0.0, 0.0, 0.0);
    }
    var shortfall = 0.0;
    for (var i = 1u; i <= 4u; i++) {
        let h = 0.6 * f32(i);
        shortfall += max(h - field_at(grid, g + normal * (h / grid.spacing)), 0.0) / h;
    }
    return vec4<f32>(clamp(1.0 - 0.45 * shortfall, 0.2, 1.0), 0.0, 0.0, 0.0);
}

// A ray in a grid's coordinates: point origin + dir t, t as the world ray's own parameter.
struct GridRay {
    origin: vec3<f32>,
    dir: vec3<f32>,
}

fn grid_ray(grid: SurfaceGrid, origin: vec3<f32>, dir: vec3<f32>) -> GridRay {
    return GridRay((origin - grid.origin) / grid.spacing, dir / grid.spacing);
}

fn ray_point(ray: GridRay, t: f32) -> vec3<f32> {
    return ray.origin + ray.dir * t;
}

// The span (near, far) of the ray inside the box [low, high] in front of its origin; near >
// far where it misses.
fn box_span(ray: GridRay, low: vec3<f32>, high: vec3<f32>) -> vec2<f32> {
    let inv = 1.0 / ray.dir;
    let a = (low - ray.origin) * inv;
    let b = (high - ray.origin) * inv;
    let near = max(max(min(a.x, b.x), min(a.y, b.y)), max(min(a.z, b.z), 0.0));
    let far = min(min(max(a.x, b.x), max(a.y, b.y)), max(a.z, b.z));
    return vec2<f32>(near, far);
}

// Between an outside point (t, f) and an inside one, where the field crosses zero: secant
// steps.
fn refine_crossing(grid: SurfaceGrid, ray: GridRay, outside: vec2<f32>, inside: vec2<f32>) -> f32 {
    var out = outside;
    var inn = inside;
    for (var i = 0u; i < REFINE_STEPS; i++) {
        let t = out.x + (inn.x - out.x) * out.y / (out.y - inn.y);
        let f = field_at(grid, ray_point(ray, t));
        if f < 0.0 {
            inn = vec2<f32>(t, f);
        } else {
            out = vec2<f32>(t, f);
        }
    }
    return out.x + (inn.x - out.x) * out.y / (out.y - inn.y);
}

// Where the ray, inside `span`, first crosses into the surface (MISS where it does not, or
// where it starts inside: the crossing is then a piece's nearer the eye). `speed` is the world
// length of a unit of t; the field's distances bound the steps (sphere tracing).
fn surface_march(grid: SurfaceGrid, ray: GridRay, span: vec2<f32>, speed: f32) -> f32 {
    if span.x >= span.y {
        return MISS;
    }
    var t = span.x;
    var f = field_at(grid, ray_point(ray, t));
    if f < 0.0 {
        return MISS;
    }
    for (var i = 0u; i < MAX_STEPS; i++) {
        let next = min(t + max(STEP_SCALE * f, MIN_STEP * grid.spacing) / speed, span.y);
        let g = field_at(grid, ray_point(ray, next));
        if g < 0.0 {
            return refine_crossing(grid, ray, vec2<f32>(t, f), vec2<f32>(next, g));
        }
        if next >= span.y {
            return MISS;
        }
        t = next;
        f = g;
    }
    return MISS;
}
