struct Globals {
    view_proj: mat4x4<f32>,
    cam_pos: vec4<f32>,
    cam_fwd: vec4<f32>,
    cam_right: vec4<f32>,
    cam_up: vec4<f32>,
    // x: tan(fov/2), y: aspect, z: exposure (EV), w: env rotation
    params: vec4<f32>,
    // x: env intensity, y: background on, z: tone map (0 aces, 1 reinhard, 2 clamp)
    params2: vec4<f32>,
};
@group(0) @binding(0) var<uniform> g: Globals;
@group(0) @binding(1) var env_tex: texture_2d<f32>;
@group(0) @binding(2) var env_smp: sampler;

// world = R p + t, R the unit quaternion `rotation` (x, y, z, w).
struct ObjectU { translation: vec4<f32>, rotation: vec4<f32> };

fn rotate(q: vec4<f32>, p: vec3<f32>) -> vec3<f32> {
    let t = 2.0 * cross(q.xyz, p);
    return p + q.w * t + cross(q.xyz, t);
}
@group(1) @binding(0) var<uniform> obj: ObjectU;

fn tonemap(c: vec3<f32>) -> vec3<f32> {
    let x = max(c * exp2(g.params.z), vec3<f32>(0.0));
    if (g.params2.z < 0.5) {
        return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
    } else if (g.params2.z < 1.5) {
        return x / (1.0 + x);
    }
    return min(x, vec3<f32>(1.0));
}

struct BgOut { @builtin(position) pos: vec4<f32>, @location(0) ndc: vec2<f32> };

@vertex fn bg_vs(@builtin(vertex_index) i: u32) -> BgOut {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    var o: BgOut;
    o.pos = vec4<f32>(p, 1.0, 1.0);
    o.ndc = p;
    return o;
}

@fragment fn bg_fs(i: BgOut) -> @location(0) vec4<f32> {
    if (g.params2.y < 0.5) {
        return vec4<f32>(tonemap(vec3<f32>(0.18)), 1.0);
    }
    let t = g.params.x;
    let d = normalize(g.cam_fwd.xyz + g.cam_right.xyz * (i.ndc.x * t * g.params.y) + g.cam_up.xyz * (i.ndc.y * t));
    let pi = 3.14159265;
    let phi = atan2(d.x, -d.z) - g.params.w;
    let u = fract(phi / (2.0 * pi));
    let v = acos(clamp(d.y, -1.0, 1.0)) / pi;
    let c = textureSampleLevel(env_tex, env_smp, vec2<f32>(u, v), 0.0).rgb * g.params2.x;
    return vec4<f32>(tonemap(c), 1.0);
}

struct VIn { @location(0) pos: vec3<f32>, @location(1) color: vec3<f32> };
struct VOut { @builtin(position) clip: vec4<f32>, @location(0) color: vec3<f32> };

@vertex fn mesh_vs(v: VIn) -> VOut {
    var o: VOut;
    o.clip = g.view_proj * vec4<f32>(rotate(obj.rotation, v.pos) + obj.translation.xyz, 1.0);
    o.color = v.color;
    return o;
}

@fragment fn mesh_fs(i: VOut) -> @location(0) vec4<f32> {
    return vec4<f32>(tonemap(i.color), 1.0);
}
