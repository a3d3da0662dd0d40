@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var smp: sampler;
struct BOut { @builtin(position) pos: vec4<f32>, @location(0) uv: vec2<f32> };
@vertex fn vs(@builtin(vertex_index) i: u32) -> BOut {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    var o: BOut;
    o.pos = vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
    o.uv = vec2<f32>(p.x, 1.0 - p.y);
    return o;
}
fn encode(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}
@fragment fn fs_linear(i: BOut) -> @location(0) vec4<f32> {
    return vec4<f32>(textureSampleLevel(src, smp, i.uv, 0.0).rgb, 1.0);
}
@fragment fn fs_encode(i: BOut) -> @location(0) vec4<f32> {
    return vec4<f32>(encode(textureSampleLevel(src, smp, i.uv, 0.0).rgb), 1.0);
}
