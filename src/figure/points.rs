//! The point-cloud view: a wgpu pipeline drawing every sample straight from the sample
//! buffer as a small quad, inside egui through a paint callback (window and figures alike).

use crate::gpu::compose::{create_shader_module, resolve_imports};
use crate::gpu::{Gpu, GpuError};
use egui_wgpu::CallbackTrait;

/// Kept in sync with `PointUniforms` in shaders/points.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct PointUniforms {
    pub clip_from_data: [[f32; 4]; 4],
    pub color: [f32; 4],
    pub half_size: [f32; 2],
    pub dims: u32,
    pub _pad: u32,
}
const _: () = assert!(std::mem::size_of::<PointUniforms>() == 96);

struct Slot {
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
}

/// GPU state of the point views, kept in egui-wgpu's callback resources.
pub struct PointCloudResources {
    pipeline: wgpu::RenderPipeline,
    pixel_pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    slots: Vec<Slot>,
}

impl PointCloudResources {
    pub fn new(gpu: &Gpu, target: wgpu::TextureFormat) -> Result<Self, GpuError> {
        let source = resolve_imports("points")?;
        let module = create_shader_module(gpu, "points", &source)?;
        let layout = gpu.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("points"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("points"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let make = |entry: &str, topology: wgpu::PrimitiveTopology| {
            gpu.checked(|| {
                gpu.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("points"),
                    layout: Some(&pipeline_layout),
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some(entry),
                        compilation_options: Default::default(),
                        buffers: &[],
                    },
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some("fs_main"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: target,
                            blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                            write_mask: wgpu::ColorWrites::ALL,
                        })],
                    }),
                    primitive: wgpu::PrimitiveState { topology, ..Default::default() },
                    depth_stencil: None,
                    multisample: Default::default(),
                    multiview_mask: None,
                    cache: None,
                })
            })
        };
        let pipeline = make("vs_main", wgpu::PrimitiveTopology::TriangleList)?;
        let pixel_pipeline = make("vs_pixel", wgpu::PrimitiveTopology::PointList)?;
        Ok(Self { pipeline, pixel_pipeline, layout, slots: Vec::new() })
    }

    /// Forgets every view (their buffers are released with them).
    pub fn clear_views(&mut self) {
        self.slots.clear();
    }

    /// Adds a view of `samples` (a buffer of vec4 samples); returns its slot for callbacks.
    pub fn add_view(&mut self, gpu: &Gpu, samples: &wgpu::Buffer) -> usize {
        let uniforms = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("point uniforms"),
            size: std::mem::size_of::<PointUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("points"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: samples.as_entire_binding() },
            ],
        });
        self.slots.push(Slot { uniforms, bind_group });
        self.slots.len() - 1
    }
}

/// Above this many samples, points are drawn one pixel each: denser clouds need no quads.
pub const PIXEL_POINTS_ABOVE: u32 = 200_000;

/// One frame's draw of a point view.
pub struct PointCloudCallback {
    pub slot: usize,
    pub count: u32,
    pub uniforms: PointUniforms,
}

impl CallbackTrait for PointCloudCallback {
    fn prepare(
        &self,
        _device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(points) = resources.get::<PointCloudResources>()
            && let Some(slot) = points.slots.get(self.slot)
        {
            queue.write_buffer(&slot.uniforms, 0, bytemuck::bytes_of(&self.uniforms));
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(points) = resources.get::<PointCloudResources>() else {
            return;
        };
        let Some(slot) = points.slots.get(self.slot) else {
            return;
        };
        pass.set_bind_group(0, &slot.bind_group, &[]);
        if self.count > PIXEL_POINTS_ABOVE {
            pass.set_pipeline(&points.pixel_pipeline);
            pass.draw(0..self.count, 0..1);
        } else {
            pass.set_pipeline(&points.pipeline);
            pass.draw(0..6, 0..self.count);
        }
    }
}
