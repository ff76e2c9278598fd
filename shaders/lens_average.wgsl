// The lens-averaged normal of docs/method.md "Lit shells": the mean surface normal of the part
// of an atom that a pixel's lens footprint sees, tabulated by src/optics/lens_average.rs and
// interpolated here in the arithmetic of `MeanNormalTable::lookup`. What depends on the atom
// alone (the table row and the column span) is worked out once per vertex.
#define_import_path molfocus::lens_average

const TABLE_SIZE: u32 = #{MEAN_NORMAL_TABLE_SIZE}u;

// For each cell of the table (row-major, rows and columns but the last): its four corners,
// the mean normal's component towards the viewer at this row and this column and the next,
// then at the next row, packed by pack2x16snorm (`MeanNormalTable::cells`), so that a
// bilinear lookup is one read. (The component along the offset is in closed form:
// optics.wgsl `disc_overlap_parts`.)
@group(2) @binding(1) var<storage, read> mean_normal_cells: array<vec2<u32>>;

// `atom_row` in lens_average.rs, for a footprint of radius v (over the atom radius): the row
// below, the weight of the row above, where the columns start and one over how far they reach.
fn lens_table_row(v: f32) -> vec4<f32> {
    let scale = f32(TABLE_SIZE - 1u);
    var t: f32;
    if v <= 1.0 {
        t = 0.5 * sqrt(max(v, 0.0)) * scale;
    } else {
        t = (1.0 - 0.5 / v) * scale;
    }
    let t0 = min(floor(t), scale - 1.0);
    let inner = abs(1.0 - v);
    return vec4<f32>(t0, t - t0, inner, 1.0 / ((1.0 + v) - inner));
}

// The mean normal's component towards the viewer at lateral distance u (over the atom
// radius) on the atom's `row`.
fn lens_mean_towards(u: f32, row: vec4<f32>) -> f32 {
    let scale = f32(TABLE_SIZE - 1u);
    let w = (1.0 - sqrt(1.0 - clamp((u - row.z) * row.w, 0.0, 1.0))) * scale;
    let w0 = min(floor(w), scale - 1.0);
    let cell = mean_normal_cells[u32(row.x) * (TABLE_SIZE - 1u) + u32(w0)];
    let fw = w - w0;
    let low = unpack2x16snorm(cell.x);
    let high = unpack2x16snorm(cell.y);
    return mix(mix(low.x, low.y, fw), mix(high.x, high.y, fw), row.y);
}
