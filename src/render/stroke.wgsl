// Strokes: one instance per polyline segment, a quad around it; the fragment shader computes
// the signed distance to the stroke near this segment (its neighbours included) analytically.
//
// Ownership: a pixel near a joint lies in the quads of both segments. Each quad draws only the
// pixels whose nearest segment (of previous, this, next) is its own, ties going to the lower
// index, so every pixel is blended once — no double blending of translucent strokes at joints.
// Coverage is computed from the union of the neighbouring pieces, so it does not depend on which
// quad drew the pixel.

struct StrokeStyle {
    colour: vec4<f32>,
    dash_a: vec4<f32>,
    dash_b: vec4<f32>,
    half_width: f32,
    dash_offset: f32,
    miter_limit: f32,
    flags: u32,
};

@group(1) @binding(0) var<uniform> styles: array<StrokeStyle, 256>;

const SEPARATOR: u32 = 256u;
const GHOST: u32 = 512u;
const AA: f32 = 1.0;
const HAS_PREV: u32 = 1u;
const HAS_NEXT: u32 = 2u;
const BIG: f32 = 1e30;

struct VsIn {
    @location(0) prev: vec4<f32>,
    @location(1) prev_dist: f32,
    @location(2) prev_meta: u32,
    @location(3) p0: vec4<f32>,
    @location(4) p0_dist: f32,
    @location(5) p0_meta: u32,
    @location(6) p1: vec4<f32>,
    @location(7) p1_dist: f32,
    @location(8) p1_meta: u32,
    @location(9) next: vec4<f32>,
    @location(10) next_dist: f32,
    @location(11) next_meta: u32,
};

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    // a.xy, b.xy: the segment's ends (px)
    @location(0) @interpolate(flat) ab: vec4<f32>,
    // previous and next vertex (px)
    @location(1) @interpolate(flat) pn: vec4<f32>,
    // half width (px), length along the polyline at a (px), alpha scale, unused
    @location(2) @interpolate(flat) info: vec4<f32>,
    // style slot, HAS_PREV | HAS_NEXT
    @location(3) @interpolate(flat) bits: vec2<u32>,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, v: VsIn) -> VsOut {
    var out: VsOut;
    out.pos = outside_clip();
    out.ab = vec4<f32>(0.0);
    out.pn = vec4<f32>(0.0);
    out.info = vec4<f32>(0.0);
    out.bits = vec2<u32>(0u, 0u);
    if ((v.p0_meta | v.p1_meta) & (SEPARATOR | GHOST)) != 0u || !(camera.scale > 0.0) {
        return out;
    }
    let slot = v.p0_meta & 255u;
    let st = styles[slot];
    let w_px = 2.0 * st.half_width * camera.pixels_per_point;
    let hw = max(0.5 * w_px, 0.5);
    let alpha_scale = clamp(w_px, 0.0, 1.0);
    let a = to_px(v.p0.xy, v.p0.zw);
    let b = to_px(v.p1.xy, v.p1.zw);
    let has_prev = (v.prev_meta & SEPARATOR) == 0u;
    let has_next = (v.next_meta & SEPARATOR) == 0u;
    let prev = select(a, to_px(v.prev.xy, v.prev.zw), has_prev);
    let next = select(b, to_px(v.next.xy, v.next.zw), has_next);
    let d = b - a;
    let len = length(d);
    var u = vec2<f32>(1.0, 0.0);
    if len > 1e-6 {
        u = d / len;
    }
    let nrm = vec2<f32>(-u.y, u.x);
    let join = st.flags & 3u;
    let ext0 = hw + AA;
    var ext1 = hw + AA;
    if join == 1u && has_next {
        ext1 = hw * max(st.miter_limit, 1.0) + AA;
    }
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let c = corners[vi % 6u];
    let along = mix(-ext0, len + ext1, c.x);
    let p = a + u * along + nrm * (c.y * (hw + AA));
    out.pos = px_to_clip(p);
    out.ab = vec4<f32>(a, b);
    out.pn = vec4<f32>(prev, next);
    out.info = vec4<f32>(hw, v.p0_dist * camera.scale, alpha_scale, 0.0);
    var flags = 0u;
    if has_prev { flags = flags | HAS_PREV; }
    if has_next { flags = flags | HAS_NEXT; }
    out.bits = vec2<u32>(slot, flags);
    return out;
}

// Unsigned distance from x to the segment [a, b]; exactly |x − a| or |x − b| beyond the ends,
// so two segments sharing an end compute bitwise the same value there (exact ownership ties).
fn seg_dist(x: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let ab = b - a;
    let l2 = dot(ab, ab);
    let t = dot(x - a, ab);
    if t <= 0.0 || l2 <= 0.0 {
        return length(x - a);
    }
    if t >= l2 {
        return length(x - b);
    }
    return length(x - (a + (t / l2) * ab));
}

fn dir(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let d = b - a;
    let l = length(d);
    if l > 1e-6 {
        return d / l;
    }
    return vec2<f32>(1.0, 0.0);
}

// End kinds of a segment piece.
const END_JOINT: u32 = 0u;  // hard cut (a neighbour or a join wedge continues)
const END_ROUND: u32 = 1u;  // round join or round cap
const END_BUTT: u32 = 2u;   // anti-aliased flat end at the point
const END_SQUARE: u32 = 3u; // anti-aliased flat end half a width beyond

// Signed distance (px) to the stroke piece of segment [a, b] with half width hw.
fn piece(x: vec2<f32>, a: vec2<f32>, b: vec2<f32>, hw: f32, k0: u32, k1: u32) -> f32 {
    let ab = b - a;
    let len = length(ab);
    let u = dir(a, b);
    let r = x - a;
    let l = dot(r, u);
    var radial = abs(u.x * r.y - u.y * r.x);
    var s_end = -BIG;
    if l < 0.0 {
        if k0 == END_ROUND {
            radial = length(r);
        } else if k0 == END_JOINT {
            return BIG;
        }
    }
    if l > len {
        if k1 == END_ROUND {
            radial = length(x - b);
        } else if k1 == END_JOINT {
            return BIG;
        }
    }
    if k0 == END_BUTT { s_end = max(s_end, -l); }
    if k0 == END_SQUARE { s_end = max(s_end, -l - hw); }
    if k1 == END_BUTT { s_end = max(s_end, l - len); }
    if k1 == END_SQUARE { s_end = max(s_end, l - len - hw); }
    return max(radial - hw, s_end);
}

// Signed distance to the miter or bevel wedge that fills the outer side of the joint at q
// between incoming direction u1 and outgoing direction u2 (BIG outside the wedge's cone).
fn wedge(x: vec2<f32>, q: vec2<f32>, u1: vec2<f32>, u2: vec2<f32>, hw: f32, limit: f32) -> f32 {
    let cr = u1.x * u2.y - u1.y * u2.x;
    let r = x - q;
    if dot(r, u1) < 0.0 || dot(r, u2) > 0.0 {
        return BIG;
    }
    let sgn = select(1.0, -1.0, cr > 0.0);
    let o1 = sgn * vec2<f32>(-u1.y, u1.x);
    let o2 = sgn * vec2<f32>(-u2.y, u2.x);
    let cos_half = sqrt(max(0.5 * (1.0 + dot(u1, u2)), 0.0));
    if cos_half * limit >= 1.0 {
        return max(dot(r, o1), dot(r, o2)) - hw;
    }
    let m = dir(u2, u1);
    return dot(r, m) - hw * cos_half;
}

fn dash_entry(st: StrokeStyle, k: u32) -> f32 {
    if k < 4u {
        return st.dash_a[k];
    }
    return st.dash_b[k - 4u];
}

// Signed distance along the stroke to the nearest "on" dash (negative inside a dash).
fn dash_dist(st: StrokeStyle, along: f32) -> f32 {
    let count = (st.flags >> 4u) & 15u;
    let ppp = camera.pixels_per_point;
    var period = 0.0;
    for (var k = 0u; k < count; k = k + 1u) {
        period = period + dash_entry(st, k) * ppp;
    }
    if count == 0u || !(period > 0.0) {
        return -BIG;
    }
    let t = along + st.dash_offset * ppp;
    let q = t - floor(t / period) * period;
    var start = 0.0;
    var result = BIG;
    for (var k = 0u; k < count; k = k + 1u) {
        let e = dash_entry(st, k) * ppp;
        if q >= start && q < start + e {
            let inner = min(q - start, start + e - q);
            if (k & 1u) == 0u {
                result = -inner;
            } else {
                result = inner;
            }
        }
        start = start + e;
    }
    if result == BIG {
        // q at the very end of the period (rounding): the start of the first dash.
        result = min(period - q, q);
    }
    return result;
}

@fragment
fn fs_main(in: VsOut, @builtin(position) frag_coord: vec4<f32>) -> @location(0) vec4<f32> {
    let x = frag_px(frag_coord);
    let a = in.ab.xy;
    let b = in.ab.zw;
    let prev = in.pn.xy;
    let next = in.pn.zw;
    let has_prev = (in.bits.y & HAS_PREV) != 0u;
    let has_next = (in.bits.y & HAS_NEXT) != 0u;
    let hw = in.info.x;

    // Ownership (see the top of the file).
    let d_self = seg_dist(x, a, b);
    if has_prev && seg_dist(x, prev, a) <= d_self {
        discard;
    }
    if has_next && seg_dist(x, b, next) < d_self {
        discard;
    }

    let st = styles[in.bits.x];
    let join = st.flags & 3u;
    let cap = (st.flags >> 2u) & 3u;
    var cap_kind = END_ROUND;
    if cap == 0u { cap_kind = END_BUTT; }
    if cap == 2u { cap_kind = END_SQUARE; }
    let joint_kind = select(END_ROUND, END_JOINT, join == 1u);
    let k0 = select(cap_kind, joint_kind, has_prev);
    let k1 = select(cap_kind, joint_kind, has_next);

    var s = piece(x, a, b, hw, k0, k1);
    let u = dir(a, b);
    let seg_ok = length(b - a) > 1e-3;
    if has_prev {
        // The previous segment: its far end is treated as round (unknown beyond).
        s = min(s, piece(x, prev, a, hw, END_ROUND, joint_kind));
        if join == 1u {
            if seg_ok && length(a - prev) > 1e-3 {
                s = min(s, wedge(x, a, dir(prev, a), u, hw, st.miter_limit));
            } else {
                s = min(s, length(x - a) - hw);
            }
        }
    }
    if has_next {
        s = min(s, piece(x, b, next, hw, joint_kind, END_ROUND));
        if join == 1u {
            if seg_ok && length(next - b) > 1e-3 {
                s = min(s, wedge(x, b, u, dir(b, next), hw, st.miter_limit));
            } else {
                s = min(s, length(x - b) - hw);
            }
        }
    }

    let count = (st.flags >> 4u) & 15u;
    if count > 0u {
        let along = in.info.y + dot(x - a, u);
        s = max(s, dash_dist(st, along));
    }

    let cov = coverage(s) * in.info.z;
    if cov <= 0.0 {
        discard;
    }
    return premultiplied(st.colour, cov);
}
