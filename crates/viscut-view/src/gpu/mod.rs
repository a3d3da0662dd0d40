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
//! 3. exposure and the tone map (ACES, Reinhard or clamp: [`Tonemap`], passed to the
//!    shader as a code in one place, [`ViewFrame`]'s globals) in the fragment shader;
//!    the off-screen texture is sRGB, the copy decodes it and encodes for the host's
//!    target format.
//!
//! The shaders are in `view.wgsl` (background and objects) and `blit.wgsl` (the copy);
//! `pipeline` creates the pipelines, `frame` uploads and draws one frame.
//!
//! [`Tonemap`]: viscut_render::image_io::Tonemap

mod frame;
mod pipeline;

use bytemuck::{Pod, Zeroable};
use eframe::egui_wgpu::{self, wgpu};
use viscut_core::light::EnvMap;

pub use self::frame::{DrawObject, EnvDraw, VersionedMap, ViewFrame};
use self::pipeline::{sampler_entry, texture_entry, uniform_entry};

/// The background and objects' shader.
const SHADER: &str = include_str!("view.wgsl");

/// The copy into egui's pass.
const BLIT: &str = include_str!("blit.wgsl");

/// The globals uniform (`Globals` in `view.wgsl`).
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

/// One vertex: position (object frame) and linear colour.
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
struct Vertex {
    pos: [f32; 3],
    color: [f32; 3],
}

const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// One object's buffers on the GPU and the versions they hold.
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

/// The off-screen target and the bind group the copy reads it through.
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

impl ViewGpu {
    /// Creates the pipelines for a host target format and puts them in the renderer's
    /// callback resources.
    pub fn install(rs: &egui_wgpu::RenderState) {
        let gpu = Self::new(&rs.device, rs.target_format);
        rs.renderer.write().callback_resources.insert(gpu);
    }

    /// The pipelines, buffers and layouts for a host `target` format.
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
        let bg_pipeline = pipeline::background(device, &module, &globals_layout);
        let mesh_pipeline = pipeline::objects(device, &module, &globals_layout, &object_layout);
        let blit_pipeline = pipeline::blit(device, &blit, &blit_layout, target);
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

    /// The environment texture (RGBA16F), `w` × `h`, with `data`'s texels if given.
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

    /// The globals bind group: uniform, environment texture and its sampler.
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

    /// (Re)creates the off-screen target when the view's size changed.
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
