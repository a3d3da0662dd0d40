//! One frame of the 3-D view ([`ViewFrame`]), as egui's paint callback: `prepare`
//! uploads what changed (the map, each object's geometry or colours, translations and
//! the globals every frame) and draws into the off-screen target; `paint` copies it
//! into egui's pass.

use std::sync::Arc;

use eframe::egui;
use eframe::egui_wgpu::{CallbackResources, CallbackTrait, ScreenDescriptor, wgpu};
use glam::{Mat4, Vec3};
use viscut_core::light::EnvMap;
use viscut_render::camera::Camera;
use viscut_render::image_io::Tonemap;

use super::{Globals, ObjectGpu, Vertex, ViewGpu};

/// One object to draw.
#[derive(Clone)]
pub struct DrawObject {
    /// Geometry (object frame).
    pub mesh: Arc<viscut_mesh::Mesh>,
    /// Colours (linear), same length as the vertices.
    pub colors: Arc<Vec<Vec3>>,
    /// Translation to draw it at.
    pub translation: Vec3,
    /// Rotation to draw it at (before the translation).
    pub rotation: glam::Quat,
}

/// An environment map with its version: the GPU re-uploads the texture when the
/// version changes.
#[derive(Clone)]
pub struct VersionedMap {
    /// The map.
    pub map: Arc<EnvMap>,
    /// Its version (1 for the scene's own map, then one more per map loaded).
    pub version: u64,
}

/// How the environment is drawn behind the objects.
#[derive(Clone, Copy, Debug)]
pub struct EnvDraw {
    /// Rotation about the vertical, radians.
    pub rotation: f32,
    /// Intensity scale.
    pub intensity: f32,
    /// Whether the map is shown (else a grey).
    pub background: bool,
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
    pub env: Option<VersionedMap>,
    /// Rotation, intensity, background shown.
    pub env_params: EnvDraw,
    /// Exposure (EV).
    pub exposure: f32,
    /// Tone map.
    pub tonemap: Tonemap,
    /// Size in pixels.
    pub size: [u32; 2],
}

/// The tone map's code in the uniform (`params2.z`, read by `tonemap` in `view.wgsl`):
/// 0 ACES, 1 Reinhard, 2 clamp. The one place the enum becomes a number.
fn tonemap_code(t: Tonemap) -> f32 {
    match t {
        Tonemap::Aces => 0.0,
        Tonemap::Reinhard => 1.0,
        Tonemap::Clamp => 2.0,
    }
}

/// The vertex data of an object: positions with its colours (black where missing).
fn vertices(o: &DrawObject) -> Vec<Vertex> {
    o.mesh
        .positions
        .iter()
        .zip(o.colors.iter().chain(std::iter::repeat(&Vec3::ZERO)))
        .map(|(p, c)| Vertex {
            pos: p.to_array(),
            color: c.to_array(),
        })
        .collect()
}

impl ViewFrame {
    /// A new map: its texture and the globals bind group that reads it.
    fn upload_env(&self, device: &wgpu::Device, queue: &wgpu::Queue, gpu: &mut ViewGpu) {
        if let Some(VersionedMap { map, version }) = &self.env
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
    }

    /// Objects: geometry and colours when they changed, translations every frame.
    fn upload_objects(&self, device: &wgpu::Device, queue: &wgpu::Queue, gpu: &mut ViewGpu) {
        if gpu.objects.len() != self.objects.len() {
            gpu.objects.clear();
        }
        for (k, o) in self.objects.iter().enumerate() {
            if k >= gpu.objects.len()
                || gpu.objects[k].geometry_version != self.geometry_version
                || gpu.objects[k].vertex_count != o.mesh.positions.len()
            {
                let g = self.object_buffers(device, gpu, o);
                if k < gpu.objects.len() {
                    gpu.objects[k] = g;
                } else {
                    gpu.objects.push(g);
                }
            } else if gpu.objects[k].colors_version != self.colors_version {
                queue.write_buffer(
                    &gpu.objects[k].vertices,
                    0,
                    bytemuck::cast_slice(&vertices(o)),
                );
                gpu.objects[k].colors_version = self.colors_version;
            }
            queue.write_buffer(
                &gpu.objects[k].uniform,
                0,
                bytemuck::cast_slice(&object_uniform(o)),
            );
        }
    }

    /// New buffers and bind group for object `o`.
    fn object_buffers(&self, device: &wgpu::Device, gpu: &ViewGpu, o: &DrawObject) -> ObjectGpu {
        use wgpu::util::DeviceExt;
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("vertices"),
            contents: bytemuck::cast_slice(&vertices(o)),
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
            size: 32,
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
        ObjectGpu {
            vertices,
            indices,
            index_count: idx.len() as u32,
            vertex_count: o.mesh.positions.len(),
            uniform,
            bind,
            colors_version: self.colors_version,
            geometry_version: self.geometry_version,
        }
    }

    /// The globals uniform for a target of `size` pixels.
    fn globals(&self, size: [u32; 2]) -> Globals {
        let cam = &self.camera;
        let aspect = size[0] as f32 / size[1] as f32;
        let vp: Mat4 = cam.projection(aspect, self.scene_radius) * cam.view();
        let fwd = (cam.target - cam.position).normalize();
        let right = fwd.cross(cam.up).normalize();
        let up = right.cross(fwd);
        let EnvDraw {
            rotation: rot,
            intensity,
            background: bg,
        } = self.env_params;
        Globals {
            view_proj: vp.to_cols_array_2d(),
            cam_pos: cam.position.extend(1.0).to_array(),
            cam_fwd: fwd.extend(0.0).to_array(),
            cam_right: right.extend(0.0).to_array(),
            cam_up: up.extend(0.0).to_array(),
            params: [(cam.fov_y * 0.5).tan(), aspect, self.exposure, rot],
            params2: [
                intensity,
                if bg { 1.0 } else { 0.0 },
                tonemap_code(self.tonemap),
                0.0,
            ],
        }
    }
}

/// Draws the background and the objects into the off-screen target.
fn draw(gpu: &ViewGpu, encoder: &mut wgpu::CommandEncoder) {
    let target = gpu.target.as_ref().expect("ensured above");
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
        self.upload_env(device, queue, gpu);
        self.upload_objects(device, queue, gpu);
        let gl = self.globals(size);
        queue.write_buffer(&gpu.globals, 0, bytemuck::bytes_of(&gl));
        draw(gpu, encoder);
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

/// Object `o`'s uniform (`ObjectU` in `view.wgsl`): its translation, then its rotation.
fn object_uniform(o: &DrawObject) -> [f32; 8] {
    let (t, q) = (o.translation, o.rotation);
    [t.x, t.y, t.z, 0.0, q.x, q.y, q.z, q.w]
}
