// Shared by every Conica canvas shader (prepended to each file before compiling).
//
// Coordinates: document positions arrive as f32 pairs (hi, lo) with hi + lo ≈ the f64 value;
// `to_px` forms (hi − c_hi) + (lo − c_lo) before scaling so deep zoom keeps sub-pixel precision.
// Pixels: physical, origin at the viewport's top-left, y down; fragment positions come from
// @builtin(position) (pixel centres), so every shader sees exactly the same pixel coordinates.
//
// Colours: straight-alpha sRGB in, premultiplied out (blend One, OneMinusSrcAlpha). On an sRGB
// target the colour is decoded to linear first.

struct Camera {
    centre_hi: vec2<f32>,
    centre_lo: vec2<f32>,
    viewport_size: vec2<f32>,
    viewport_origin: vec2<f32>,
    scale: f32,
    pixels_per_point: f32,
    srgb_target: u32,
    pad0: u32,
};

@group(0) @binding(0) var<uniform> camera: Camera;

fn to_px(hi: vec2<f32>, lo: vec2<f32>) -> vec2<f32> {
    let d = (hi - camera.centre_hi) + (lo - camera.centre_lo);
    return vec2<f32>(
        0.5 * camera.viewport_size.x + d.x * camera.scale,
        0.5 * camera.viewport_size.y - d.y * camera.scale,
    );
}

fn px_to_clip(p: vec2<f32>) -> vec4<f32> {
    let n = p / camera.viewport_size * 2.0 - vec2<f32>(1.0, 1.0);
    return vec4<f32>(n.x, -n.y, 0.0, 1.0);
}

// A clip position no triangle reaches (the primitive is dropped).
fn outside_clip() -> vec4<f32> {
    return vec4<f32>(2.0, 2.0, 2.0, 1.0);
}

fn frag_px(frag_coord: vec4<f32>) -> vec2<f32> {
    return frag_coord.xy - camera.viewport_origin;
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

// Straight-alpha sRGB colour times coverage, premultiplied for the target.
fn premultiplied(colour: vec4<f32>, coverage: f32) -> vec4<f32> {
    let a = clamp(colour.a * coverage, 0.0, 1.0);
    var rgb = colour.rgb;
    if camera.srgb_target != 0u {
        rgb = srgb_to_linear(rgb);
    }
    return vec4<f32>(rgb * a, a);
}

// Coverage of a pixel (box filter, exact for an edge parallel to a pixel axis) at signed
// distance s (px, negative inside).
fn coverage(s: f32) -> f32 {
    return clamp(0.5 - s, 0.0, 1.0);
}
