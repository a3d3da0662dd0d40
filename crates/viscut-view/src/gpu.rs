//! Drawing the 3-D view with wgpu.
//!
//! The view is drawn off-screen, into a colour texture and a depth buffer of its own,
//! in the paint callback's `prepare` step (so it works whether or not the host's render
//! pass has a depth attachment, as in the headless tests), then copied into egui's pass
//! by a full-screen triangle:
//!
//! 1. background: a full-screen triangle that turns each pixel into a view ray and looks
//!    the equirectangular map up (rotated, scaled), or a grey;
//! 2. objects: vertex positions in the object frame plus a per-object translation (so a
//!    dragged object moves at once), Gouraud-interpolated vertex colours;
//! 3. exposure and the ACES curve in the fragment shader; the off-screen texture is
//!    sRGB, the copy decodes it and encodes for the host's target format.

use std::sync::Arc;

use bytemuck::{Pod, Zeroable};
use eframe::egui_wgpu::{self, CallbackResources, CallbackTrait, ScreenDescriptor, wgpu};
use glam::{Mat4, Vec3};
use viscut_core::light::EnvMap;
use viscut_render::camera::Camera;

const SHADER: &str = r#"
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

struct ObjectU { translation: vec4<f32> };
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
    o.clip = g.view_proj * vec4<f32>(v.pos + obj.translation.xyz, 1.0);
    o.color = v.color;
    return o;
}

@fragment fn mesh_fs(i: VOut) -> @location(0) vec4<f32> {
    return vec4<f32>(tonemap(i.color), 1.0);
}
"#;

const BLIT: &str = r#"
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
"#;

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    cam_pos: [f32; 4],
    cam_fwd: [f32; 4],
    cam_right: [f32; 4],
    cam_up: [f32; 4],
    params: [f32; 4],
    params2: [f32; 4],
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    pos: [f32; 3],
    color: [f32; 3],
}

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

struct ObjectGpu {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    vertex_count: usize,
    uniform: wgpu::Buffer,
    bind: wgpu::BindGroup,
    colors_version: u64,
    geometry_version: u64,
}

struct Target {
    size: [u32; 2],
    _color: wgpu::Texture,
    color_view: wgpu::TextureView,
    _depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
    blit_bind: wgpu::BindGroup,
}

/// GPU state kept in egui's callback resources.
pub struct ViewGpu {
    bg_pipeline: wgpu::RenderPipeline,
    mesh_pipeline: wgpu::RenderPipeline,
    blit_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    globals_layout: wgpu::BindGroupLayout,
    globals_bind: wgpu::BindGroup,
    object_layout: wgpu::BindGroupLayout,
    blit_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    env_sampler: wgpu::Sampler,
    env_version: u64,
    objects: Vec<ObjectGpu>,
    target: Option<Target>,
}

/// A uniform-buffer binding.
fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A filterable 2-D float texture binding, read by the fragment shader.
fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler binding, used by the fragment shader.
fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

impl ViewGpu {
    /// Creates the pipelines for a host target format and puts them in the renderer's
    /// callback resources.
    pub fn install(rs: &egui_wgpu::RenderState) {
        let gpu = Self::new(&rs.device, rs.target_format);
        rs.renderer.write().callback_resources.insert(gpu);
    }

    fn new(device: &wgpu::Device, target: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viscut view"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let blit = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("viscut blit"),
            source: wgpu::ShaderSource::Wgsl(BLIT.into()),
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let globals_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT),
                texture_entry(1),
                sampler_entry(2),
            ],
        });
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("object"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX)],
        });
        let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blit"),
            entries: &[texture_entry(0), sampler_entry(1)],
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("blit"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let env_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("env"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let scene_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&globals_layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let bg_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("background"),
            bind_group_layouts: &[Some(&globals_layout)],
            immediate_size: 0,
        });
        let depth = |write: bool, cmp: wgpu::CompareFunction| wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(write),
            depth_compare: Some(cmp),
            stencil: Default::default(),
            bias: Default::default(),
        };
        let color = [Some(wgpu::ColorTargetState {
            format: COLOR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let bg_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("background"),
            layout: Some(&bg_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("bg_vs"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("bg_fs"),
                targets: &color,
                compilation_options: Default::default(),
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(depth(false, wgpu::CompareFunction::Always)),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        let mesh_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("objects"),
            layout: Some(&scene_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("mesh_vs"),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
                })],
                compilation_options: Default::default(),
            },
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("mesh_fs"),
                targets: &color,
                compilation_options: Default::default(),
            }),
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(depth(true, wgpu::CompareFunction::Less)),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        let blit_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("blit"),
            bind_group_layouts: &[Some(&blit_layout)],
            immediate_size: 0,
        });
        let blit_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("blit"),
            layout: Some(&blit_pl),
            vertex: wgpu::VertexState {
                module: &blit,
                entry_point: Some("vs"),
                buffers: &[],
                compilation_options: Default::default(),
            },
            fragment: Some(wgpu::FragmentState {
                module: &blit,
                entry_point: Some(if target.is_srgb() {
                    "fs_linear"
                } else {
                    "fs_encode"
                }),
                targets: &[Some(wgpu::ColorTargetState {
                    format: target,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
                compilation_options: Default::default(),
            }),
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        let placeholder = Self::env_texture(device, None, 2, 1);
        let globals_bind = Self::globals_bind(
            device,
            &globals_layout,
            &globals,
            &placeholder,
            &env_sampler,
        );
        Self {
            bg_pipeline,
            mesh_pipeline,
            blit_pipeline,
            globals,
            globals_layout,
            globals_bind,
            object_layout,
            blit_layout,
            sampler,
            env_sampler,
            env_version: 0,
            objects: Vec::new(),
            target: None,
        }
    }

    fn env_texture(
        device: &wgpu::Device,
        data: Option<(&wgpu::Queue, &EnvMap)>,
        w: u32,
        h: u32,
    ) -> wgpu::TextureView {
        let tex = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("environment"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba16Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        if let Some((queue, map)) = data {
            let texels: Vec<half::f16> = map
                .texels()
                .iter()
                .flat_map(|t| [t[0], t[1], t[2], 1.0].map(|c| half::f16::from_f32(c.min(65000.0))))
                .collect();
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &tex,
                    mip_level: 0,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&texels),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(8 * w),
                    rows_per_image: Some(h),
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
        }
        tex.create_view(&wgpu::TextureViewDescriptor::default())
    }

    fn globals_bind(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        buf: &wgpu::Buffer,
        env: &wgpu::TextureView,
        smp: &wgpu::Sampler,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(env),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(smp),
                },
            ],
        })
    }

    fn ensure_target(&mut self, device: &wgpu::Device, size: [u32; 2]) {
        if self.target.as_ref().is_some_and(|t| t.size == size) {
            return;
        }
        let make = |format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("view target"),
                size: wgpu::Extent3d {
                    width: size[0],
                    height: size[1],
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = make(
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = make(DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let blit_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("blit"),
            layout: &self.blit_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&color_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        self.target = Some(Target {
            size,
            _color: color,
            color_view,
            _depth: depth,
            depth_view,
            blit_bind,
        });
    }
}

/// One object to draw.
#[derive(Clone)]
pub struct DrawObject {
    /// Geometry (object frame).
    pub mesh: Arc<viscut_mesh::Mesh>,
    /// Colours (linear), same length as the vertices.
    pub colors: Arc<Vec<Vec3>>,
    /// Translation to draw it at.
    pub translation: Vec3,
}

/// What one frame of the view draws.
#[derive(Clone)]
pub struct ViewFrame {
    /// The camera.
    pub camera: Camera,
    /// Radius of the scene, for the depth range.
    pub scene_radius: f32,
    /// Objects.
    pub objects: Vec<DrawObject>,
    /// Version of the colours (re-uploaded when it changes).
    pub colors_version: u64,
    /// Version of the geometry.
    pub geometry_version: u64,
    /// The map and its version.
    pub env: Option<(Arc<EnvMap>, u64)>,
    /// Rotation (radians), intensity, background shown.
    pub env_params: (f32, f32, bool),
    /// Exposure (EV) and tone map (0 aces, 1 reinhard, 2 clamp).
    pub exposure: f32,
    /// Tone map.
    pub tonemap: u32,
    /// Size in pixels.
    pub size: [u32; 2],
}

impl CallbackTrait for ViewFrame {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _sd: &ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        res: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(gpu) = res.get_mut::<ViewGpu>() else {
            return Vec::new();
        };
        let size = [self.size[0].max(1), self.size[1].max(1)];
        gpu.ensure_target(device, size);
        if let Some((map, version)) = &self.env
            && *version != gpu.env_version
        {
            let view = ViewGpu::env_texture(
                device,
                Some((queue, map)),
                map.width() as u32,
                map.height() as u32,
            );
            gpu.globals_bind = ViewGpu::globals_bind(
                device,
                &gpu.globals_layout,
                &gpu.globals,
                &view,
                &gpu.env_sampler,
            );
            gpu.env_version = *version;
        }
        // Objects: geometry and colours when they changed, translations every frame.
        if gpu.objects.len() != self.objects.len() {
            gpu.objects.clear();
        }
        for (k, o) in self.objects.iter().enumerate() {
            let verts = || -> Vec<Vertex> {
                o.mesh
                    .positions
                    .iter()
                    .zip(o.colors.iter().chain(std::iter::repeat(&Vec3::ZERO)))
                    .map(|(p, c)| Vertex {
                        pos: p.to_array(),
                        color: c.to_array(),
                    })
                    .collect()
            };
            if k >= gpu.objects.len()
                || gpu.objects[k].geometry_version != self.geometry_version
                || gpu.objects[k].vertex_count != o.mesh.positions.len()
            {
                use wgpu::util::DeviceExt;
                let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("vertices"),
                    contents: bytemuck::cast_slice(&verts()),
                    usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                });
                let idx: Vec<u32> = o.mesh.triangles.iter().flatten().copied().collect();
                let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("indices"),
                    contents: bytemuck::cast_slice(&idx),
                    usage: wgpu::BufferUsages::INDEX,
                });
                let uniform = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("object"),
                    size: 16,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("object"),
                    layout: &gpu.object_layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: uniform.as_entire_binding(),
                    }],
                });
                let g = ObjectGpu {
                    vertices,
                    indices,
                    index_count: idx.len() as u32,
                    vertex_count: o.mesh.positions.len(),
                    uniform,
                    bind,
                    colors_version: self.colors_version,
                    geometry_version: self.geometry_version,
                };
                if k < gpu.objects.len() {
                    gpu.objects[k] = g;
                } else {
                    gpu.objects.push(g);
                }
            } else if gpu.objects[k].colors_version != self.colors_version {
                queue.write_buffer(&gpu.objects[k].vertices, 0, bytemuck::cast_slice(&verts()));
                gpu.objects[k].colors_version = self.colors_version;
            }
            queue.write_buffer(
                &gpu.objects[k].uniform,
                0,
                bytemuck::cast_slice(&[o.translation.x, o.translation.y, o.translation.z, 0.0]),
            );
        }
        let cam = &self.camera;
        let aspect = size[0] as f32 / size[1] as f32;
        let vp: Mat4 = cam.projection(aspect, self.scene_radius) * cam.view();
        let fwd = (cam.target - cam.position).normalize();
        let right = fwd.cross(cam.up).normalize();
        let up = right.cross(fwd);
        let (rot, intensity, bg) = self.env_params;
        let gl = Globals {
            view_proj: vp.to_cols_array_2d(),
            cam_pos: cam.position.extend(1.0).to_array(),
            cam_fwd: fwd.extend(0.0).to_array(),
            cam_right: right.extend(0.0).to_array(),
            cam_up: up.extend(0.0).to_array(),
            params: [(cam.fov_y * 0.5).tan(), aspect, self.exposure, rot],
            params2: [
                intensity,
                if bg { 1.0 } else { 0.0 },
                self.tonemap as f32,
                0.0,
            ],
        };
        queue.write_buffer(&gpu.globals, 0, bytemuck::bytes_of(&gl));
        let target = gpu.target.as_ref().expect("ensured above");
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("viscut view"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &target.color_view,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                    depth_slice: None,
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                ..Default::default()
            });
            pass.set_bind_group(0, &gpu.globals_bind, &[]);
            pass.set_pipeline(&gpu.bg_pipeline);
            pass.draw(0..3, 0..1);
            pass.set_pipeline(&gpu.mesh_pipeline);
            for o in &gpu.objects {
                pass.set_bind_group(1, &o.bind, &[]);
                pass.set_vertex_buffer(0, o.vertices.slice(..));
                pass.set_index_buffer(o.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..o.index_count, 0, 0..1);
            }
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        res: &CallbackResources,
    ) {
        let Some(gpu) = res.get::<ViewGpu>() else {
            return;
        };
        let Some(t) = &gpu.target else { return };
        pass.set_pipeline(&gpu.blit_pipeline);
        pass.set_bind_group(0, &t.blit_bind, &[]);
        pass.draw(0..3, 0..1);
    }
}

use eframe::egui;
