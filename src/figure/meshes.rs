//! egui's triangles drawn by warpscope's own pipeline (shaders/kernels/meshes.wgsl), in the
//! window, in figures and in snapshots alike.
//!
//! egui-wgpu's fragment shader keeps a software texture filter (integer divisions) behind a
//! uniform flag. llvmpipe runs both sides of every branch under a lane mask, and divides one
//! lane at a time, so that unused filter cost more than half of a slide's frame. The
//! [`MeshPainter`] plugin tessellates each frame's shapes as egui would and hands the
//! meshes to a paint callback that draws them with the same filter, without the branch.
//! It mirrors egui's textures from the frames' texture deltas. A mesh on a texture it does
//! not mirror (another filter or wrap mode, a user texture) stays with egui-wgpu.

use crate::gpu::compose::create_shader_module;
use crate::gpu::{Gpu, GpuError};
use crate::shaders::resolve_imports;
use egui::epaint::{
    ClippedPrimitive, ClippedShape, ImageDelta, Mesh, Primitive, TextureId, Vertex, WHITE_UV,
};
use egui::{Rect, Shape, TextureOptions};
use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::sync::{Arc, Mutex};

/// A change to egui's textures, in the order the frames made them.
enum TextureUpdate {
    Set(TextureId, ImageDelta),
    Free(TextureId),
}

type Updates = Arc<Mutex<Vec<TextureUpdate>>>;

/// The egui plugin: replaces each frame's shapes by their meshes in paint callbacks.
pub struct MeshPainter {
    updates: Updates,
    /// Textures the resources mirror, filtered as meshes.wgsl filters.
    mirrored: HashSet<TextureId>,
    frame: u64,
    /// The last frame's shapes as egui painted them, when asked to keep them (tests read
    /// the texts a slide lays out).
    kept: Option<Vec<ClippedShape>>,
}

/// The GPU side, kept in egui-wgpu's callback resources.
pub struct MeshResources {
    /// Triangles on a texture, and triangles of one colour (on egui's white texel).
    textured: wgpu::RenderPipeline,
    flat: wgpu::RenderPipeline,
    screen: wgpu::Buffer,
    screen_group: wgpu::BindGroup,
    texture_layout: wgpu::BindGroupLayout,
    textures: HashMap<TextureId, (wgpu::Texture, wgpu::BindGroup)>,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    draws: Vec<Draw>,
    /// Mesh m of the frame is draws[first_draw[m]..first_draw[m + 1]].
    first_draw: Vec<usize>,
    /// The frame the buffers and draws hold.
    prepared: Option<u64>,
    updates: Updates,
    vertex_scratch: Vec<Vertex>,
    index_scratch: Vec<u32>,
}

struct Draw {
    /// None: flat (no texture read).
    texture: Option<TextureId>,
    /// x, y, width, height in pixels.
    scissor: [u32; 4],
    indices: Range<u32>,
    base_vertex: i32,
}

/// Flat triangles in a row that are drawn by the flat pipeline; fewer are drawn with the
/// textured triangles around them.
const SHORT_FLAT_RUN: usize = 64;

/// One frame's meshes with their clip rectangles (in points).
struct FrameMeshes {
    id: u64,
    meshes: Vec<(Rect, Mesh)>,
}

/// Draws `meshes` of a frame's meshes: a run between two shapes that egui-wgpu draws.
struct MeshesCallback {
    frame: Arc<FrameMeshes>,
    meshes: Range<usize>,
}

/// The plugin for `ctx` and the resources to insert into the renderer's callback resources
/// (the two share the texture updates); `target` is the format drawn into.
pub fn mesh_painter(
    gpu: &Gpu,
    target: wgpu::TextureFormat,
) -> Result<(MeshPainter, MeshResources), GpuError> {
    let updates: Updates = Arc::default();
    let resources = MeshResources::new(gpu, target, updates.clone())?;
    Ok((MeshPainter { updates, mirrored: HashSet::new(), frame: 0, kept: None }, resources))
}

impl egui::Plugin for MeshPainter {
    fn debug_name(&self) -> &'static str {
        "warpscope meshes"
    }

    fn output_hook(&mut self, ctx: &egui::Context, output: &mut egui::FullOutput) {
        {
            let mut updates = self.updates.lock().expect("not poisoned");
            for (id, deltas) in &output.textures_delta.set {
                for delta in deltas {
                    // Another filter or wrap mode, or a user's texture: egui-wgpu draws it.
                    if delta.options != TextureOptions::LINEAR || !matches!(id, TextureId::Managed(_)) {
                        if self.mirrored.remove(id) {
                            updates.push(TextureUpdate::Free(*id));
                        }
                        continue;
                    }
                    if delta.pos.is_none() {
                        self.mirrored.insert(*id);
                    }
                    if self.mirrored.contains(id) {
                        updates.push(TextureUpdate::Set(*id, delta.clone()));
                    }
                }
            }
            for id in &output.textures_delta.free {
                if self.mirrored.remove(id) {
                    updates.push(TextureUpdate::Free(*id));
                }
            }
        }
        self.frame += 1;
        let shapes = std::mem::take(&mut output.shapes);
        if let Some(kept) = &mut self.kept {
            kept.clone_from(&shapes);
        }
        let primitives = ctx.tessellate(shapes, output.pixels_per_point);
        output.shapes = self.callbacks(primitives);
    }
}

impl MeshPainter {
    /// Keeps each frame's shapes from now on ([`Self::kept_shapes`]).
    pub fn keep_shapes(&mut self) {
        self.kept.get_or_insert_with(Vec::new);
    }

    /// The last frame's shapes before they became meshes, if asked to keep them.
    pub fn kept_shapes(&self) -> &[ClippedShape] {
        self.kept.as_deref().unwrap_or_default()
    }

    /// The shapes that draw `primitives`: runs of meshes on mirrored textures become one
    /// callback each; the rest (other meshes, other callbacks) are passed on in order.
    fn callbacks(&self, primitives: Vec<ClippedPrimitive>) -> Vec<ClippedShape> {
        enum Item {
            Ours(Range<usize>),
            Theirs(ClippedShape),
        }
        let shape = |clip_rect, shape| ClippedShape {
            clip_rect,
            shape,
            transform_after_tessellation: egui::emath::TSTransform::IDENTITY,
        };
        let mut meshes = Vec::new();
        let mut items = Vec::new();
        for ClippedPrimitive { clip_rect, primitive } in primitives {
            match primitive {
                Primitive::Mesh(mesh) if self.mirrored.contains(&mesh.texture_id) => {
                    meshes.push((clip_rect, mesh));
                    match items.last_mut() {
                        Some(Item::Ours(run)) => run.end = meshes.len(),
                        _ => items.push(Item::Ours(meshes.len() - 1..meshes.len())),
                    }
                }
                Primitive::Mesh(mesh) => items.push(Item::Theirs(shape(clip_rect, Shape::mesh(mesh)))),
                Primitive::Callback(callback) => {
                    items.push(Item::Theirs(shape(clip_rect, Shape::Callback(callback))))
                }
            }
        }
        let frame = Arc::new(FrameMeshes { id: self.frame, meshes });
        items
            .into_iter()
            .map(|item| match item {
                Item::Theirs(s) => s,
                // The whole screen as the viewport: the vertices are in screen points.
                Item::Ours(meshes) => shape(
                    Rect::EVERYTHING,
                    Shape::Callback(egui_wgpu::Callback::new_paint_callback(
                        Rect::EVERYTHING,
                        MeshesCallback { frame: frame.clone(), meshes },
                    )),
                ),
            })
            .collect()
    }
}

impl MeshResources {
    fn new(gpu: &Gpu, target: wgpu::TextureFormat, updates: Updates) -> Result<Self, GpuError> {
        let module = create_shader_module(gpu, "meshes", &resolve_imports("meshes")?)?;
        let device = &gpu.device;
        // A layout of one binding.
        let layout = |label, visibility, ty| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries: &[wgpu::BindGroupLayoutEntry { binding: 0, visibility, ty, count: None }],
            })
        };
        let screen_layout = layout(
            "meshes screen",
            wgpu::ShaderStages::VERTEX,
            wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
        );
        let texture_layout = layout(
            "meshes texture",
            wgpu::ShaderStages::FRAGMENT,
            wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
        );
        let textured_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("meshes"),
            bind_group_layouts: &[Some(&screen_layout), Some(&texture_layout)],
            immediate_size: 0,
        });
        let flat_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("meshes flat"),
            bind_group_layouts: &[Some(&screen_layout)],
            immediate_size: 0,
        });
        let pipeline = |layout: &wgpu::PipelineLayout, fragment: &str| {
            let entry =
                if target.is_srgb() { format!("{fragment}_srgb_target") } else { fragment.to_string() };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(fragment),
                layout: Some(layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_mesh"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32],
                    })],
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(&entry),
                    compilation_options: Default::default(),
                    // egui's blending: premultiplied colour, coverage added to alpha.
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target,
                        blend: Some(wgpu::BlendState {
                            color: wgpu::BlendComponent {
                                src_factor: wgpu::BlendFactor::One,
                                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                                operation: wgpu::BlendOperation::Add,
                            },
                            alpha: wgpu::BlendComponent {
                                src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                                dst_factor: wgpu::BlendFactor::One,
                                operation: wgpu::BlendOperation::Add,
                            },
                        }),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                multiview_mask: None,
                cache: None,
            })
        };
        let (textured, flat) =
            gpu.checked(|| (pipeline(&textured_layout, "fs_mesh"), pipeline(&flat_layout, "fs_flat")))?;
        let screen = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("meshes screen"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let screen_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("meshes screen"),
            layout: &screen_layout,
            entries: &[wgpu::BindGroupEntry { binding: 0, resource: screen.as_entire_binding() }],
        });
        Ok(Self {
            textured,
            flat,
            screen,
            screen_group,
            texture_layout,
            textures: HashMap::new(),
            vertices: mesh_buffer(device, wgpu::BufferUsages::VERTEX, 1 << 16),
            indices: mesh_buffer(device, wgpu::BufferUsages::INDEX, 1 << 16),
            draws: Vec::new(),
            first_draw: Vec::new(),
            prepared: None,
            updates,
            vertex_scratch: Vec::new(),
            index_scratch: Vec::new(),
        })
    }

    fn update_textures(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) {
        let updates = std::mem::take(&mut *self.updates.lock().expect("not poisoned"));
        for update in updates {
            let (id, delta) = match update {
                TextureUpdate::Set(id, delta) => (id, delta),
                // No draw of this frame uses it (the plugin stopped mirroring it), and the
                // commands already recorded keep the texture alive.
                TextureUpdate::Free(id) => {
                    self.textures.remove(&id);
                    continue;
                }
            };
            let egui::ImageData::Color(image) = &delta.image;
            let size = wgpu::Extent3d {
                width: image.width() as u32,
                height: image.height() as u32,
                depth_or_array_layers: 1,
            };
            let origin = match delta.pos {
                Some([x, y]) => wgpu::Origin3d { x: x as u32, y: y as u32, z: 0 },
                None => {
                    let texture = device.create_texture(&wgpu::TextureDescriptor {
                        label: Some("egui texture"),
                        size,
                        mip_level_count: 1,
                        sample_count: 1,
                        dimension: wgpu::TextureDimension::D2,
                        format: wgpu::TextureFormat::Rgba8Unorm,
                        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                        view_formats: &[],
                    });
                    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some("egui texture"),
                        layout: &self.texture_layout,
                        entries: &[wgpu::BindGroupEntry {
                            binding: 0,
                            resource: wgpu::BindingResource::TextureView(
                                &texture.create_view(&Default::default()),
                            ),
                        }],
                    });
                    self.textures.insert(id, (texture, group));
                    wgpu::Origin3d::ZERO
                }
            };
            let Some((texture, _)) = self.textures.get(&id) else { continue };
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture,
                    mip_level: 0,
                    origin,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&image.pixels),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * size.width),
                    rows_per_image: Some(size.height),
                },
                size,
            );
        }
    }

    /// Triangles in the frame last prepared.
    pub fn triangles_drawn(&self) -> usize {
        self.index_scratch.len() / 3
    }

    /// Uploads a frame's meshes, one vertex and one index buffer for all its callbacks.
    fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        frame: &FrameMeshes,
    ) {
        self.update_textures(device, queue);
        let ppp = screen.pixels_per_point;
        let [w, h] = screen.size_in_pixels;
        let size: [f32; 4] = [w as f32 / ppp, h as f32 / ppp, 0.0, 0.0];
        queue.write_buffer(&self.screen, 0, bytemuck::cast_slice(&size));
        self.draws.clear();
        self.first_draw.clear();
        self.vertex_scratch.clear();
        self.index_scratch.clear();
        for (clip, mesh) in &frame.meshes {
            self.first_draw.push(self.draws.len());
            let scissor = scissor(clip, ppp, screen.size_in_pixels);
            let base_vertex = self.vertex_scratch.len() as i32;
            let mut flat_run = 0;
            // Only the font atlas has a white texel at WHITE_UV (epaint keeps it so).
            let atlas = mesh.texture_id == TextureId::default();
            let flat = |i: &u32| atlas && mesh.vertices.get(*i as usize).is_some_and(|v| v.uv == WHITE_UV);
            // Runs of flat and of textured triangles, in the mesh's order. A short flat run
            // is drawn with the textured ones around it (the same pixels): text and small
            // discs interleave with lines, and a draw costs more than a few triangles.
            let new_mesh = self.draws.len();
            for triangle in mesh.indices.chunks_exact(3) {
                let texture = (!triangle.iter().all(flat)).then_some(mesh.texture_id);
                let at = self.index_scratch.len() as u32;
                let this_mesh = &mut self.draws[new_mesh..];
                match this_mesh {
                    [.., d] if d.texture == texture || (texture.is_none() && d.texture.is_some()) => {
                        // A flat triangle after textured ones joins them for now; it splits
                        // off below if its run grows long.
                        d.indices.end = at + 3;
                    }
                    [.., d] if d.texture.is_none() && d.indices.len() < 3 * SHORT_FLAT_RUN => {
                        d.texture = texture;
                        d.indices.end = at + 3;
                    }
                    _ => self.draws.push(Draw { texture, scissor, indices: at..at + 3, base_vertex }),
                }
                self.index_scratch.extend_from_slice(triangle);
                if texture.is_none() {
                    flat_run += 1;
                } else {
                    flat_run = 0;
                }
                // A long flat run inside a textured draw becomes a flat draw of its own.
                if flat_run == SHORT_FLAT_RUN
                    && let [.., d] = &mut self.draws[new_mesh..]
                    && d.texture.is_some()
                {
                    // The draw holds a textured triangle before the run: the split leaves it one.
                    let split = at + 3 - 3 * SHORT_FLAT_RUN as u32;
                    debug_assert!(split > d.indices.start);
                    d.indices.end = split;
                    self.draws.push(Draw { texture: None, scissor, indices: split..at + 3, base_vertex });
                }
            }
            self.vertex_scratch.extend_from_slice(&mesh.vertices);
        }
        self.first_draw.push(self.draws.len());
        let vertex_bytes: &[u8] = bytemuck::cast_slice(&self.vertex_scratch);
        let index_bytes: &[u8] = bytemuck::cast_slice(&self.index_scratch);
        if vertex_bytes.len() as u64 > self.vertices.size() {
            self.vertices = mesh_buffer(device, wgpu::BufferUsages::VERTEX, vertex_bytes.len() as u64);
        }
        if index_bytes.len() as u64 > self.indices.size() {
            self.indices = mesh_buffer(device, wgpu::BufferUsages::INDEX, index_bytes.len() as u64);
        }
        // write_buffer wants a multiple of 4 bytes: a vertex is 20, an index 4.
        if !vertex_bytes.is_empty() {
            queue.write_buffer(&self.vertices, 0, vertex_bytes);
            queue.write_buffer(&self.indices, 0, index_bytes);
        }
        self.prepared = Some(frame.id);
    }
}

/// A buffer for `bytes` and room to grow (a power of two).
fn mesh_buffer(device: &wgpu::Device, usage: wgpu::BufferUsages, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("meshes"),
        size: bytes.next_power_of_two(),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// A clip rectangle in pixels, rounded and clamped to the target as egui-wgpu does.
fn scissor(clip: &Rect, ppp: f32, [w, h]: [u32; 2]) -> [u32; 4] {
    let x0 = ((clip.min.x * ppp).round() as u32).min(w);
    let y0 = ((clip.min.y * ppp).round() as u32).min(h);
    let x1 = ((clip.max.x * ppp).round() as u32).clamp(x0, w);
    let y1 = ((clip.max.y * ppp).round() as u32).clamp(y0, h);
    [x0, y0, x1 - x0, y1 - y0]
}

impl egui_wgpu::CallbackTrait for MeshesCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(r) = resources.get_mut::<MeshResources>()
            && r.prepared != Some(self.frame.id)
        {
            r.prepare(device, queue, screen, &self.frame);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(r) = resources.get::<MeshResources>().filter(|r| r.prepared == Some(self.frame.id)) else {
            return;
        };
        let (Some(&first), Some(&end)) =
            (r.first_draw.get(self.meshes.start), r.first_draw.get(self.meshes.end))
        else {
            return;
        };
        pass.set_vertex_buffer(0, r.vertices.slice(..));
        pass.set_index_buffer(r.indices.slice(..), wgpu::IndexFormat::Uint32);
        let mut flat = None;
        for draw in &r.draws[first..end] {
            let [x, y, w, h] = draw.scissor;
            if w == 0 || h == 0 {
                continue;
            }
            if flat != Some(draw.texture.is_none()) {
                flat = Some(draw.texture.is_none());
                pass.set_pipeline(if draw.texture.is_none() { &r.flat } else { &r.textured });
                pass.set_bind_group(0, &r.screen_group, &[]);
            }
            if let Some(id) = draw.texture {
                let Some((_, group)) = r.textures.get(&id) else { continue };
                pass.set_bind_group(1, group, &[]);
            }
            pass.set_scissor_rect(x, y, w, h);
            pass.draw_indexed(draw.indices.clone(), draw.base_vertex, 0..1);
        }
    }
}
