//! The point-cloud view, drawn straight from the sample buffer inside egui through a paint
//! callback (window and figures alike): a compute pass splats samples into a count per
//! pixel, and one pass over the view's pixels draws the counts (shaders/kernels/splat.wgsl). While
//! a view stands still only new samples are splatted, so a frame's cost does not grow with N.

use crate::gpu::compose::create_shader_module;
use crate::gpu::sampling::{SampleBuffer, SampleLayout};
use crate::gpu::{Gpu, GpuError};
use crate::shaders::resolve_imports;
use egui_wgpu::CallbackTrait;

/// How a point view projects and colours its samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointStyle {
    /// Data space (x, y, z) to the view's clip space, column-major.
    pub clip_from_data: [[f32; 4]; 4],
    /// Premultiplied colour of one point.
    pub color: [f32; 4],
    /// 1: plot (x, y); 3: project (x, y, z).
    pub dims: u32,
}

/// Laid out as `SplatUniforms` in shaders/kernels/splat.wgsl (checked by src/layout.rs).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct SplatUniforms {
    pub(crate) clip_from_data: [[f32; 4]; 4],
    pub(crate) color: [f32; 4],
    pub(crate) size: [u32; 2],
    pub(crate) first: u32,
    pub(crate) count: u32,
    pub(crate) row: u32,
    pub(crate) dims: u32,
    pub(crate) footprint: u32,
    pub(crate) stride: u32,
}
const _: () = assert!(std::mem::size_of::<SplatUniforms>() == 112);

/// A dense view's counts per pixel, valid for one view transform and size.
struct Density {
    buffer: wgpu::Buffer,
    uniforms: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    /// What the counts were splatted for: size in pixels, transform, dims, footprint.
    key: ([u32; 2], [[f32; 4]; 4], u32, u32),
    /// Samples splatted so far.
    splatted: u32,
}

struct Slot {
    samples: wgpu::Buffer,
    layout: SampleLayout,
    density: Option<Density>,
}

/// GPU state of the point views, kept in egui-wgpu's callback resources.
pub struct PointCloudResources {
    splat_layout: wgpu::BindGroupLayout,
    splat_pipeline: wgpu::ComputePipeline,
    density_pipeline: wgpu::RenderPipeline,
    slots: Vec<Slot>,
}

impl PointCloudResources {
    pub fn new(gpu: &Gpu, target: wgpu::TextureFormat) -> Result<Self, GpuError> {
        let splat_module = create_shader_module(gpu, "splat", &resolve_imports("splat")?)?;
        let entry =
            |binding, visibility, ty| wgpu::BindGroupLayoutEntry { binding, visibility, ty, count: None };
        let storage = |read_only| wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let both = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
        let splat_layout = gpu.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("splat"),
            entries: &[
                entry(
                    0,
                    both,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                entry(1, wgpu::ShaderStages::COMPUTE, storage(true)),
                entry(2, both, storage(false)),
            ],
        });
        let splat_pipeline_layout = gpu.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("splat"),
            bind_group_layouts: &[Some(&splat_layout)],
            immediate_size: 0,
        });
        let splat_pipeline = gpu.checked(|| {
            gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("splat"),
                layout: Some(&splat_pipeline_layout),
                module: &splat_module,
                entry_point: Some("splat_main"),
                compilation_options: Default::default(),
                cache: None,
            })
        })?;
        let density_pipeline = gpu.checked(|| {
            gpu.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("density"),
                layout: Some(&splat_pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &splat_module,
                    entry_point: Some("vs_density"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &splat_module,
                    entry_point: Some("fs_density"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target,
                        blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                multiview_mask: None,
                cache: None,
            })
        })?;
        Ok(Self { splat_layout, splat_pipeline, density_pipeline, slots: Vec::new() })
    }

    /// Forgets every view (their buffers are released with them).
    pub fn clear_views(&mut self) {
        self.slots.clear();
    }

    /// Adds a view of `samples`; returns its slot for callbacks.
    pub fn add_cloud(&mut self, samples: &SampleBuffer) -> usize {
        self.slots.push(Slot { samples: samples.buffer.clone(), layout: samples.layout, density: None });
        self.slots.len() - 1
    }

    /// A view's counts per pixel (row-major, y down), read back: what the next frame
    /// draws. None before the view was splatted.
    pub fn read_density(&self, gpu: &Gpu, slot: usize) -> Option<Result<Vec<u32>, GpuError>> {
        let d = self.slots.get(slot)?.density.as_ref()?;
        let size = d.key.0[0] as u64 * d.key.0[1] as u64 * 4;
        Some(
            crate::gpu::readback::read_buffer(gpu, &d.buffer, size)
                .map(|bytes| bytemuck::cast_slice(&bytes).to_vec()),
        )
    }

    /// Brings a view's counts up to `count` samples for this style and size (pixels):
    /// only new samples are splatted unless the view changed (or the cloud grew dense
    /// enough for smaller dots, [`footprint`]).
    #[allow(clippy::too_many_arguments)]
    pub fn splat(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        slot: usize,
        count: u32,
        style: &PointStyle,
        size: [u32; 2],
    ) {
        let Some(s) = self.slots.get_mut(slot) else { return };
        assert!(style.dims != 3 || s.layout == SampleLayout::Full, "a 3D view of samples stored without z");
        let pixels = size[0] as u64 * size[1] as u64;
        let footprint = footprint(count, pixels);
        let key = (size, style.clip_from_data, style.dims, footprint);
        if pixels == 0 {
            return;
        }
        let stale = s.density.as_ref().is_none_or(|d| d.key != key || count < d.splatted);
        match s.density.as_mut() {
            _ if !stale => {}
            // Same size: the same buffers and bind group, counted from zero again.
            Some(d) if d.key.0 == size => {
                encoder.clear_buffer(&d.buffer, 0, None);
                d.key = key;
                d.splatted = 0;
            }
            _ => {
                // New buffers start zeroed.
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("point density"),
                    size: pixels * 4,
                    usage: wgpu::BufferUsages::STORAGE
                        | wgpu::BufferUsages::COPY_DST
                        | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("splat uniforms"),
                    size: std::mem::size_of::<SplatUniforms>() as u64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("splat"),
                    layout: &self.splat_layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: uniforms.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 1, resource: s.samples.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 2, resource: buffer.as_entire_binding() },
                    ],
                });
                s.density = Some(Density { buffer, uniforms, bind_group, key, splatted: 0 });
            }
        }
        let d = s.density.as_mut().expect("made above");
        let new = count - d.splatted;
        let (gx, gy, row) = crate::gpu::dispatch_2d(new, 64);
        let splat = SplatUniforms {
            clip_from_data: style.clip_from_data,
            color: style.color,
            size,
            first: d.splatted,
            count: new,
            row,
            dims: style.dims,
            footprint,
            stride: s.layout.floats(),
        };
        queue.write_buffer(&d.uniforms, 0, bytemuck::bytes_of(&splat));
        if new > 0 {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.splat_pipeline);
            pass.set_bind_group(0, &d.bind_group, &[]);
            pass.dispatch_workgroups(gx, gy, 1);
        }
        d.splatted = count;
    }
}

/// The largest dot, in pixels across: legible from the back of a hall at 1920 x 1080.
pub const LARGEST_DOT: u32 = 6;

/// The share of a view that a cloud's dots may cover, were none to overlap.
const DOT_COVERAGE: f64 = 0.6;

/// The side of the square around each of `count` samples in a view of `pixels` pixels
/// that its round dot fills ([`in_dot`]): [`LARGEST_DOT`] while the dots leave most of the
/// view empty, smaller only where they would cover it, one pixel for a dense cloud.
pub fn footprint(count: u32, pixels: u64) -> u32 {
    let side = (DOT_COVERAGE * pixels as f64 / count.max(1) as f64).sqrt().floor();
    side.clamp(1.0, LARGEST_DOT as f64) as u32
}

/// Mirror of the splat kernel's `in_dot`: whether pixel (dx, dy) of a dot's square of side
/// `footprint` is inside the dot, the disc through the middles of the square's sides.
pub fn in_dot(dx: u32, dy: u32, footprint: u32) -> bool {
    let c = 0.5 * (footprint as f32 - 1.0);
    let (x, y) = (dx as f32 - c, dy as f32 - c);
    let r = 0.5 * footprint as f32;
    x * x + y * y <= r * r
}

/// The pixels one dot of side `footprint` covers (inside the view).
pub fn dot_pixels(footprint: u32) -> u32 {
    (0..footprint)
        .flat_map(|dy| (0..footprint).map(move |dx| (dx, dy)))
        .filter(|&(x, y)| in_dot(x, y, footprint))
        .count() as u32
}

/// One frame's draw of a point view.
pub struct PointCloudCallback {
    pub slot: usize,
    pub count: u32,
    pub style: PointStyle,
    /// The view, in points (as the callback's rect).
    pub rect: egui::Rect,
}

impl CallbackTrait for PointCloudCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(points) = resources.get_mut::<PointCloudResources>() else { return Vec::new() };
        // The viewport egui-wgpu will set for this callback.
        let v = egui::epaint::ViewportInPixels::from_points(
            &self.rect,
            screen.pixels_per_point,
            screen.size_in_pixels,
        );
        let size = [v.width_px.max(0) as u32, v.height_px.max(0) as u32];
        points.splat(device, queue, encoder, self.slot, self.count, &self.style, size);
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
        if let Some(d) = &slot.density {
            pass.set_pipeline(&points.density_pipeline);
            pass.set_bind_group(0, &d.bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}
