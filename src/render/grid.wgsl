// The background grid: one triangle covering the viewport; each pixel's distance to the nearest
// minor line, major line and axis is computed from per-frame phases (no vertex data).

struct Grid {
    minor_colour: vec4<f32>,
    major_colour: vec4<f32>,
    axis_colour: vec4<f32>,
    minor_phase: vec2<f32>,
    major_phase: vec2<f32>,
    axis_px: vec2<f32>,
    spacing_px: vec2<f32>,
    widths: vec2<f32>,
    minor_alpha: f32,
    enabled: u32,
};

@group(0) @binding(1) var<uniform> grid: Grid;

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> @builtin(position) vec4<f32> {
    if grid.enabled == 0u || !(camera.scale > 0.0) {
        return outside_clip();
    }
    var corners = array<vec2<f32>, 3>(vec2<f32>(-1.0, -1.0), vec2<f32>(3.0, -1.0), vec2<f32>(-1.0, 3.0));
    return vec4<f32>(corners[vi % 3u], 0.0, 1.0);
}

// Coverage of a line of width w (px) at distance d (px); widths below a pixel fade.
fn line_cov(d: f32, w: f32) -> f32 {
    let we = max(w, 1.0);
    return clamp(0.5 * we - d + 0.5, 0.0, 1.0) * clamp(w, 0.0, 1.0);
}

// Distance (px) to the nearest line of a family with the given phase and spacing.
fn family_dist(x: vec2<f32>, phase: vec2<f32>, spacing: f32) -> f32 {
    let c = 0.5 * camera.viewport_size;
    let u = vec2<f32>(phase.x + (x.x - c.x) / spacing, phase.y - (x.y - c.y) / spacing);
    let f = abs(fract(u + vec2<f32>(0.5)) - vec2<f32>(0.5)) * spacing;
    return min(f.x, f.y);
}

fn over(top: vec4<f32>, below: vec4<f32>) -> vec4<f32> {
    return top + below * (1.0 - top.a);
}

@fragment
fn fs_main(@builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<f32> {
    let x = frag_px(frag_coord);
    let minor = premultiplied(grid.minor_colour,
        line_cov(family_dist(x, grid.minor_phase, grid.spacing_px.x), grid.widths.x) * grid.minor_alpha);
    let major = premultiplied(grid.major_colour,
        line_cov(family_dist(x, grid.major_phase, grid.spacing_px.y), grid.widths.x));
    let axis_d = min(abs(x.x - grid.axis_px.x), abs(x.y - grid.axis_px.y));
    let axis = premultiplied(grid.axis_colour, line_cov(axis_d, grid.widths.y));
    let out = over(axis, over(major, minor));
    if out.a <= 0.0 {
        discard;
    }
    return out;
}
