// Markers: one instance per marker, a screen-aligned quad; the fragment shader evaluates the
// shape's signed distance in the marker's rotated frame and composes outline over fill.

struct VsIn {
    @location(0) pos: vec4<f32>,
    @location(1) size: f32,
    @location(2) angle: f32,
    @location(3) outline_width: f32,
    @location(4) shape: u32,
    @location(5) fill: u32,
    @location(6) outline: u32,
};

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    // centre (px), half size r (px), outline width (px)
    @location(0) @interpolate(flat) geom: vec4<f32>,
    // cos, sin of the angle
    @location(1) @interpolate(flat) rot: vec2<f32>,
    // shape, fill, outline
    @location(2) @interpolate(flat) ids: vec3<u32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, v: VsIn) -> VsOut {
    var out: VsOut;
    out.pos = outside_clip();
    out.geom = vec4<f32>(0.0);
    out.rot = vec2<f32>(1.0, 0.0);
    out.ids = vec3<u32>(0u, 0u, 0u);
    if !(camera.scale > 0.0) {
        return out;
    }
    let ppp = camera.pixels_per_point;
    let centre = to_px(v.pos.xy, v.pos.zw);
    let r = 0.5 * v.size * ppp;
    let ow = v.outline_width * ppp;
    let ext = 2.0 * r + ow + 2.0;
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    out.pos = px_to_clip(centre + corners[vi % 6u] * ext);
    out.geom = vec4<f32>(centre, r, ow);
    out.rot = vec2<f32>(cos(v.angle), sin(v.angle));
    out.ids = vec3<u32>(v.shape, v.fill, v.outline);
    return out;
}

fn shape_sdf(shape: u32, q: vec2<f32>, r: f32) -> f32 {
    let aq = abs(q);
    switch shape {
        case 0u: {
            return length(q) - r;
        }
        case 1u: {
            return max(aq.x, aq.y) - r;
        }
        case 2u: {
            return (aq.x + aq.y - r) * 0.70710678;
        }
        case 3u: {
            let th = max(0.25 * r, 0.5);
            return min(max(aq.x - r, aq.y - th), max(aq.x - th, aq.y - r));
        }
        default: {
            // Arrowhead: tip at the origin pointing to +x, base at x = −2r, half width 0.8 r.
            let n = vec2<f32>(0.37139068, 0.92847669);
            return max(-q.x - 2.0 * r, max(dot(q, n), dot(q, vec2<f32>(n.x, -n.y))));
        }
    }
}

@fragment
fn fs_main(in: VsOut, @builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<f32> {
    let x = frag_px(frag_coord);
    let d = x - in.geom.xy;
    // Screen y points down: a counter-clockwise angle θ has direction (cos θ, −sin θ).
    let ex = vec2<f32>(in.rot.x, -in.rot.y);
    let ey = vec2<f32>(in.rot.y, in.rot.x);
    let q = vec2<f32>(dot(d, ex), dot(d, ey));
    let r = in.geom.z;
    let ow = in.geom.w;
    let s = shape_sdf(in.ids.x, q, r);
    let fill = premultiplied(unpack4x8unorm(in.ids.y), coverage(s));
    var outline = vec4<f32>(0.0);
    if ow > 0.0 {
        let w = max(ow, 1.0);
        outline = premultiplied(unpack4x8unorm(in.ids.z), coverage(abs(s) - 0.5 * w) * min(ow, 1.0));
    }
    let out = outline + fill * (1.0 - outline.a);
    if out.a <= 0.0 {
        discard;
    }
    return out;
}
