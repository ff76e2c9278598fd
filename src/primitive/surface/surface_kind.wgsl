// The surface kind (molecular surfaces): what every pass asks of a primitive
// (src/primitive/dispatch.rs lists the hooks; molfocus::kinds calls them), for surfaces. The
// sharp pass, the reference's samples and lens-mask draw the tiles, each fragment marching
// its ray through its tile (molfocus::surface); coverage draws each surface's whole record,
// whose fragments march the pixel's lens cone through the whole grid (docs/method.md
// "Surfaces").
#define_import_path molfocus::surface_kind

#import molfocus::primitives::{view, ImpostorVertex, ShadedFragment, LensQuadric, kind_entry, entry_primitive, is_halo, culled_vertex, quad_vertex, quad_corner, clip_depth, lens_disc_box, lens_quadric, sphere_sees}
#import molfocus::sphere::sphere_quad_vertex
#import molfocus::surface::{SurfaceGrid, GridRay, MISS, MAX_STEPS, STEP_SCALE, MIN_STEP, surface_piece, piece_bound, grid_ray, ray_point, box_span, surface_march, field_at, colour_at, normal_at, surface_occlusion}
#import molfocus::shading::shade
#import molfocus::optics::{coc_radius, PI}
#import molfocus::focal_plane::with_focal_plane

// This kind's id (`Kind::Surface`).
const KIND: u32 = #{KIND_SURFACE_ID}u;

fn view_rotation() -> mat3x3<f32> {
    let m = view.view_from_world;
    return mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
}

// A view-space ray (origin, direction) in world space.
fn world_ray(origin: vec3<f32>, dir: vec3<f32>) -> array<vec3<f32>, 2> {
    let back = transpose(view_rotation());
    return array<vec3<f32>, 2>(back * (origin - view.view_from_world[3].xyz), back * dir);
}

// A world sphere in view space.
fn view_bound(world: vec4<f32>) -> vec4<f32> {
    return vec4<f32>((view.view_from_world * vec4<f32>(world.xyz, 1.0)).xyz, world.w);
}

// Corner `vertex_index` of the quad around a piece's view-space bounding sphere grown to
// `bound`; a whole record around the eye covers the screen.
fn piece_vertex(primitive: u32, vertex_index: u32, sphere: vec4<f32>, bound: f32) -> ImpostorVertex {
    let entry = kind_entry(primitive, KIND);
    let centre = sphere.xyz;
    if dot(centre, centre) <= bound * bound * 1.0001 || centre.z > -bound {
        return screen_vertex(entry, vertex_index, sphere);
    }
    return quad_vertex(entry, primitive, sphere, sphere_quad_vertex(centre, bound, quad_corner(vertex_index)), 0.0);
}

// The whole screen, as the quad at view depth 1 (through the view's own projection, sheared
// for a lens sample), for a piece around the eye or reaching behind it.
fn screen_vertex(entry: u32, vertex_index: u32, sphere: vec4<f32>) -> ImpostorVertex {
    let corner = quad_corner(vertex_index);
    let p = view.clip_from_view;
    let at = vec3<f32>((corner.x + p[2][0]) / p[0][0], (corner.y + p[2][1]) / p[1][1], -1.0);
    var out = quad_vertex(entry, entry_primitive(entry), sphere, at, 0.0);
    out.clip_position = vec4<f32>(corner, 0.5, 1.0);
    return out;
}

// A tile's view-space bounding sphere; none (radius -1) for a whole record, which only coverage
// draws, and for a halo (a surface has no outline).
fn tile_bound(primitive: u32) -> vec4<f32> {
    if is_halo(primitive) {
        return vec4<f32>(0.0, 0.0, 0.0, -1.0);
    }
    let piece = surface_piece(primitive);
    return select(view_bound(piece_bound(piece)), vec4<f32>(0.0, 0.0, 0.0, -1.0), piece.whole);
}

// The tiles, in the sharp pass and the reference's samples.
fn sharp_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    let sphere = tile_bound(primitive);
    if sphere.w < 0.0 {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    return piece_vertex(primitive, vertex_index, sphere, sphere.w);
}

// A surface point as every pass shades it: its colour, its normal turned into view space, its
// own occlusion, lit from the view direction `dir`.
fn shade_point(grid: SurfaceGrid, g: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    let normal = normal_at(grid, g);
    let occlusion = surface_occlusion(grid, g, normal);
    return shade(colour_at(grid, g), view_rotation() * normal, -normalize(dir), view.shading, occlusion);
}

fn sharp_fragment(in: ImpostorVertex) -> ShadedFragment {
    let piece = surface_piece(entry_primitive(in.entry));
    let dir = normalize(in.view_position.xyz);
    let world = world_ray(vec3<f32>(0.0), dir);
    let ray = grid_ray(piece.grid, world[0], world[1]);
    let t = surface_march(piece.grid, ray, box_span(ray, piece.low, piece.high), 1.0);
    if t == MISS {
        discard;
    }
    let hit = dir * t;
    let colour = with_focal_plane(shade_point(piece.grid, ray_point(ray, t), dir), -hit.z, view.focal_plane);
    return ShadedFragment(vec4<f32>(colour, 1.0), clip_depth(hit));
}

// Coverage draws a surface as one translucent layer per pixel (docs/method.md "Surfaces"): a
// surface's own occlusion edges need the lens rays' hits themselves (a bump in front of the
// surface behind it is blurred both ways), which no core and shell of the whole surface give.
// So a surface's two whole records' fragments trace `COVERAGE_RAYS` rays of the lens through
// the pixel's focal-plane point q (a Fibonacci disc, as the reference's samples lie), each
// marching the grid as the reference's do. The near record takes the rays that meet the surface
// before q's depth, the far one those that meet it after: its opacity is its share of the rays
// the near one left (so that "over" composites the two as the rays' mean), its colour their
// mean, its depth their mean depth. What lies at the focal plane (a ligand in focus in its
// pocket) lies between the two: the near layer blurs over it, the far one is behind it. Neither
// has a core. The disc turns by one of nine angles in a 3×3 pattern of pixels, so that the
// command line's 3×3 supersampling averages nine times the rays (32 rays so turned: SSIM
// against the reference 0.965 at one sample a pixel; 24: 0.944). A pixel traces as many rays as
// the area of the widest blur its pinhole ray passes near the surface with, in pixels (one where
// the surface is in focus, none where no lens ray can meet it), up to `COVERAGE_RAYS`.
const COVERAGE_RAYS: u32 = #{SURFACE_COVERAGE_RAYS}u;
// `GOLDEN_ANGLE` of src/optics/lens_pattern.rs.
const GOLDEN_ANGLE: f32 = 2.39996323;

// The whole record: around the grid, grown by how far its lens rays stray (as lens-mask's
// quads are).
fn whole_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    if is_halo(primitive) {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    let piece = surface_piece(primitive);
    if !piece.whole {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    let sphere = view_bound(piece_bound(piece));
    return piece_vertex(primitive, vertex_index, sphere, sphere.w + stray(sphere));
}

// How far from a pixel's pinhole ray its lens rays pass over a view sphere's depths (lens-mask's
// `stray`).
fn stray(sphere: vec4<f32>) -> f32 {
    return coc_radius(-sphere.z, view.focus_distance, view.aperture_radius) + view.aperture_radius * sphere.w / view.focus_distance;
}

fn core_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return culled_vertex(kind_entry(primitive, KIND));
}

fn core_fragment(in: ImpostorVertex) -> ShadedFragment {
    discard;
}

fn shell_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return whole_vertex(primitive, vertex_index);
}

// The pinhole ray's march through a grid (the sharp pass's), noting how wide the blur that
// meets the surface along it is: the largest circle of confusion, in pixels, at a point where
// the field is below it (the lens cone there reaches the surface). (t of the hit or MISS, the
// pixels.) `per_depth`: a pixel's width per unit of view depth.
fn blur_reach(grid: SurfaceGrid, ray: GridRay, span: vec2<f32>, dir: vec3<f32>, per_depth: f32) -> vec2<f32> {
    var reach = 0.0;
    if span.x >= span.y {
        return vec2<f32>(MISS, reach);
    }
    var t = span.x;
    var f = field_at(grid, ray_point(ray, t));
    for (var i = 0u; i < MAX_STEPS; i++) {
        let depth = -dir.z * t;
        let c = coc_radius(depth, view.focus_distance, view.aperture_radius);
        if f < c {
            reach = max(reach, c / (per_depth * depth));
        }
        if f < 0.0 {
            return vec2<f32>(t, reach);
        }
        let next = t + max(STEP_SCALE * f, MIN_STEP * grid.spacing);
        if next >= span.y {
            break;
        }
        t = next;
        f = field_at(grid, ray_point(ray, t));
    }
    return vec2<f32>(MISS, reach);
}

fn shell_fragment(in: ImpostorVertex) -> ShadedFragment {
    // A pixel's width per unit depth, from the quad's own point (before anything branches).
    let per_depth = length(dpdx(in.view_position.xyz)) / -in.view_position.z;
    let piece = surface_piece(entry_primitive(in.entry));
    let pinhole = normalize(in.view_position.xyz);
    let eye = world_ray(vec3<f32>(0.0), pinhole);
    let pinhole_ray = grid_ray(piece.grid, eye[0], eye[1]);
    let scout = blur_reach(piece.grid, pinhole_ray, box_span(pinhole_ray, piece.low, piece.high), pinhole, per_depth);
    // As many rays as the blur's area in pixels asks for: one where the surface is in focus
    // here, none where no lens ray can meet it.
    if scout.x == MISS && scout.y <= 0.0 {
        discard;
    }
    let rays = clamp(u32(ceil(scout.y * scout.y)), 1u, COVERAGE_RAYS);
    // The pixel's focal-plane point; each lens ray runs from its lens point through it (s = 1).
    let q = pinhole * (view.focus_distance / -pinhole.z);
    var colour = vec3<f32>(0.0);
    var depth = 0.0;
    var hits = 0u;
    var near_hits = 0u;
    let cell = vec2<u32>(in.clip_position.xy) % vec2<u32>(3u);
    let turn = 2.0 * PI * f32(cell.x + 3u * cell.y) / 9.0;
    for (var k = 0u; k < rays; k++) {
        let angle = f32(k) * GOLDEN_ANGLE + turn;
        let lens = vec2<f32>(cos(angle), sin(angle)) * sqrt((f32(k) + 0.5) / f32(rays)) * f32(rays > 1u);
        let origin = vec3<f32>(lens * view.aperture_radius, 0.0);
        let dir = q - origin;
        let world = world_ray(origin, dir);
        let ray = grid_ray(piece.grid, world[0], world[1]);
        var span = box_span(ray, piece.low, piece.high);
        if piece.near {
            span.y = min(span.y, 1.0);
        }
        let s = surface_march(piece.grid, ray, span, length(dir));
        if s != MISS && (piece.near || s > 1.0) {
            colour += shade_point(piece.grid, ray_point(ray, s), dir);
            depth += -(origin.z + dir.z * s);
            hits += 1u;
        }
        near_hits += select(0u, 1u, s != MISS && s <= 1.0);
    }
    if hits == 0u {
        discard;
    }
    let left = select(rays - near_hits, rays, piece.near);
    let alpha = f32(hits) / f32(left);
    let mean_depth = depth / f32(hits);
    let overlaid = with_focal_plane(colour / f32(hits), mean_depth, view.focal_plane);
    return ShadedFragment(vec4<f32>(overlaid * alpha, alpha), clip_depth(pinhole * (mean_depth / -pinhole.z)));
}

// Lens-mask's build: a tile's quad grown by how far its lens rays stray (as a sphere's, for
// its bounding sphere), depth at its front.
fn build_vertex(primitive: u32, vertex_index: u32, jitter_per_depth: f32) -> ImpostorVertex {
    let sphere = tile_bound(primitive);
    if sphere.w < 0.0 {
        return culled_vertex(kind_entry(primitive, KIND));
    }
    var out = piece_vertex(primitive, vertex_index, sphere, sphere.w + stray(sphere) + jitter_per_depth * -sphere.z);
    out.clip_position.z = min(clip_depth(vec3<f32>(0.0, 0.0, sphere.z + sphere.w)), 1.0) * out.clip_position.w;
    return out;
}

// Surfaces are not lens-mask's occluders (`occludes: false`).
fn occluder_vertex(primitive: u32, vertex_index: u32) -> ImpostorVertex {
    return culled_vertex(kind_entry(primitive, KIND));
}

// The lens points that may see the tile: its bounding sphere's.
fn lens_box(in: ImpostorVertex, q: vec3<f32>, stray: f32) -> vec4<f32> {
    return lens_disc_box(q, in.sphere, stray);
}

// Whether a sample's ray may meet the tile: whether it enters its bounding sphere; the
// resolve's march says where it meets the surface, if it does.
struct LensTest {
    quadric: LensQuadric,
}

fn lens_test(in: ImpostorVertex, q: vec3<f32>) -> LensTest {
    return LensTest(lens_quadric(q, in.sphere));
}

fn lens_sees(in: ImpostorVertex, test: LensTest, q_k: vec3<f32>, lens_point: vec2<f32>, jittered: bool) -> bool {
    return sphere_sees(test.quadric, in.sphere, q_k, lens_point, jittered);
}

// A fragment that found the pool spent: shaded where the pinhole ray meets the tile's surface,
// or at its centre.
fn lost_colour(in: ImpostorVertex) -> vec3<f32> {
    let piece = surface_piece(entry_primitive(in.entry));
    let dir = normalize(in.view_position.xyz);
    let world = world_ray(vec3<f32>(0.0), dir);
    let ray = grid_ray(piece.grid, world[0], world[1]);
    let t = surface_march(piece.grid, ray, box_span(ray, piece.low, piece.high), 1.0);
    let g = select(ray_point(ray, t), 0.5 * (piece.low + piece.high), t == MISS);
    return shade_point(piece.grid, g, dir);
}

// Lens-mask's resolve: the tile's bounding sphere orders its walk; a sample's ray marches the
// tile as the sharp pass's does.
fn ray_bound(primitive: u32) -> vec4<f32> {
    return view_bound(piece_bound(surface_piece(primitive)));
}

struct Shape {
    bound: vec4<f32>,
}

fn ray_shape(primitive: u32, bound: vec4<f32>) -> Shape {
    return Shape(bound);
}

// The view depth where the ray origin + s dir (at depth z_f at s = 1) enters the surface in
// the tile, or a huge depth where it does not.
fn sample_depth(primitive: u32, shape: Shape, origin: vec3<f32>, dir: vec3<f32>) -> f32 {
    let piece = surface_piece(primitive);
    let world = world_ray(origin, dir);
    let ray = grid_ray(piece.grid, world[0], world[1]);
    let s = surface_march(piece.grid, ray, box_span(ray, piece.low, piece.high), length(dir));
    if s == MISS {
        return 3.0e38;
    }
    return -(origin.z + dir.z * s);
}

fn shape_bias(primitive: u32, shape: Shape) -> f32 {
    return 0.0;
}

struct Look {
    grid: SurfaceGrid,
}

fn sample_look(primitive: u32) -> Look {
    return Look(surface_piece(primitive).grid);
}

// A sample's colour where its ray enters the surface at view depth `depth`.
fn sample_colour(primitive: u32, look: Look, origin: vec3<f32>, dir: vec3<f32>, depth: f32) -> vec3<f32> {
    let s = (depth + origin.z) / -dir.z;
    let world = world_ray(origin, dir);
    let ray = grid_ray(look.grid, world[0], world[1]);
    return shade_point(look.grid, ray_point(ray, s), dir);
}
