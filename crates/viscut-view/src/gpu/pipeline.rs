//! The view's render pipelines and their bind-group layout entries (GPU set-up).
//!
//! - background: a full-screen triangle (`bg_vs`/`bg_fs` in `view.wgsl`), depth
//!   ignored;
//! - objects: indexed triangles (`mesh_vs`/`mesh_fs`), depth tested and written;
//! - blit: the off-screen target copied into egui's pass (`blit.wgsl`), encoding to
//!   sRGB where the host's target format does not.

use eframe::egui_wgpu::wgpu;

use super::{COLOR_FORMAT, DEPTH_FORMAT, Vertex};

/// A uniform-buffer binding.
pub(super) fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
) -> wgpu::BindGroupLayoutEntry {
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
pub(super) fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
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
pub(super) fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// How a pipeline uses the depth buffer.
#[derive(Clone, Copy)]
enum DepthUse {
    /// Always passes, writes nothing (the background).
    Ignore,
    /// Nearer fragments win and are written (the objects).
    TestAndWrite,
}

/// The depth state for a use of the depth buffer.
fn depth_state(u: DepthUse) -> wgpu::DepthStencilState {
    let (write, cmp) = match u {
        DepthUse::Ignore => (false, wgpu::CompareFunction::Always),
        DepthUse::TestAndWrite => (true, wgpu::CompareFunction::Less),
    };
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(write),
        depth_compare: Some(cmp),
        stencil: Default::default(),
        bias: Default::default(),
    }
}

/// The off-screen colour target, written without blending.
const COLOR_TARGET: [Option<wgpu::ColorTargetState>; 1] = [Some(wgpu::ColorTargetState {
    format: COLOR_FORMAT,
    blend: None,
    write_mask: wgpu::ColorWrites::ALL,
})];

/// The background pipeline (bind group 0: the globals).
pub(super) fn background(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    globals_layout: &wgpu::BindGroupLayout,
) -> wgpu::RenderPipeline {
    let bg_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("background"),
        bind_group_layouts: &[Some(globals_layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("background"),
        layout: Some(&bg_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("bg_vs"),
            buffers: &[],
            compilation_options: Default::default(),
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("bg_fs"),
            targets: &COLOR_TARGET,
            compilation_options: Default::default(),
        }),
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: Some(depth_state(DepthUse::Ignore)),
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}

/// The objects' pipeline (bind groups 0: the globals, 1: the object).
pub(super) fn objects(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    globals_layout: &wgpu::BindGroupLayout,
    object_layout: &wgpu::BindGroupLayout,
) -> wgpu::RenderPipeline {
    let scene_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("scene"),
        bind_group_layouts: &[Some(globals_layout), Some(object_layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("objects"),
        layout: Some(&scene_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("mesh_vs"),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<Vertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
            })],
            compilation_options: Default::default(),
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("mesh_fs"),
            targets: &COLOR_TARGET,
            compilation_options: Default::default(),
        }),
        primitive: wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(depth_state(DepthUse::TestAndWrite)),
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}

/// The blit pipeline into the host's `target` format.
pub(super) fn blit(
    device: &wgpu::Device,
    blit: &wgpu::ShaderModule,
    blit_layout: &wgpu::BindGroupLayout,
    target: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let blit_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("blit"),
        bind_group_layouts: &[Some(blit_layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("blit"),
        layout: Some(&blit_pl),
        vertex: wgpu::VertexState {
            module: blit,
            entry_point: Some("vs"),
            buffers: &[],
            compilation_options: Default::default(),
        },
        fragment: Some(wgpu::FragmentState {
            module: blit,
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
    })
}
