// Filled polygons: triangles from the CPU's ear clipping, one flat colour each.

struct VsIn {
    @location(0) pos: vec4<f32>,
    @location(1) colour: u32,
};

struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) @interpolate(flat) colour: u32,
};

@vertex
fn vs_main(v: VsIn) -> VsOut {
    var out: VsOut;
    out.colour = v.colour;
    if camera.scale > 0.0 {
        out.pos = px_to_clip(to_px(v.pos.xy, v.pos.zw));
    } else {
        out.pos = outside_clip();
    }
    return out;
}

@fragment
fn fs_main(in: VsOut) -> @location(0) vec4<f32> {
    return premultiplied(unpack4x8unorm(in.colour), 1.0);
}
