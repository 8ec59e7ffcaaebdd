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
    /// Textures the resources warps, filtered as meshes.wgsl filters.
    mirrored: HashSet<TextureId>,
    frame: u64,
    /// The last frame's shapes as egui painted them, when asked to keep them (tests read
    /// the texts a slide lays out).
    kept: Option<Vec<ClippedShape>>,
}

/// The GPU side, kept in egui-wgpu's callback resources.
pub struct MeshResources {
    /// Triangles on a texture; of one colour (on egui's white texel), blended; of one
    /// opaque colour, written without blending.
    textured: wgpu::RenderPipeline,
    flat: wgpu::RenderPipeline,
    opaque: wgpu::RenderPipeline,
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

/// What a triangle's pixels need, from the cheapest pipeline to the most general: each
/// pipeline draws the triangles of the kinds before it to the same bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Shading {
    /// One colour on egui's white texel, alpha 1 at every corner: blending would keep the
    /// source exactly, so it is written as it is (and llvmpipe drops what a tile held
    /// before when a triangle covers all of it).
    Opaque,
    /// One colour on the white texel, blended.
    Flat,
    /// Read from the mesh's texture and blended.
    Textured,
}

/// A frame's triangles by the pipeline that drew them ([`Shading`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TrianglesDrawn {
    pub opaque: usize,
    pub flat: usize,
    pub textured: usize,
}

impl TrianglesDrawn {
    pub fn total(&self) -> usize {
        self.opaque + self.flat + self.textured
    }
}

struct Draw {
    shading: Shading,
    texture: TextureId,
    /// x, y, width, height in pixels.
    scissor: [u32; 4],
    indices: Range<u32>,
    base_vertex: i32,
    /// Its triangles and their area in pixels.
    triangles: usize,
    area: f32,
}

/// A run of triangles that a cheaper pipeline could draw gets a draw of its own once it
/// holds this many triangles or pixels; a shorter one is drawn by the pipeline around it
/// (text and small discs interleave with lines, and a draw costs more than a few triangles).
const RUN_TRIANGLES: usize = 64;
const RUN_PIXELS: f32 = 4096.0;

fn worth_a_draw(triangles: usize, area: f32) -> bool {
    triangles >= RUN_TRIANGLES || area >= RUN_PIXELS
}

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
        let pipeline = |layout: &wgpu::PipelineLayout, fragment: &str, blend| {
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
                    targets: &[Some(wgpu::ColorTargetState {
                        format: target,
                        blend,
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
        let (textured, flat, opaque) = gpu.checked(|| {
            (
                pipeline(&textured_layout, "fs_mesh", Some(EGUI_BLEND)),
                pipeline(&flat_layout, "fs_flat", Some(EGUI_BLEND)),
                pipeline(&flat_layout, "fs_flat", None),
            )
        })?;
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
            opaque,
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

    /// The last frame's triangles, by the pipeline that drew them.
    pub fn triangles_drawn(&self) -> TrianglesDrawn {
        let count = |s| self.draws.iter().filter(|d| d.shading == s).map(|d| d.triangles).sum();
        TrianglesDrawn {
            opaque: count(Shading::Opaque),
            flat: count(Shading::Flat),
            textured: count(Shading::Textured),
        }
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
            // Draws in the mesh's order, each of the most general shading among its
            // triangles. `cheaper` is where the draw's last triangles that a cheaper pipeline
            // could draw begin (after its last one of its own shading), their shading and
            // their count and area.
            let new_mesh = self.draws.len();
            let mut cheaper: Option<(u32, Shading, usize, f32)> = None;
            for triangle in mesh.indices.chunks_exact(3) {
                let (shade, area) = shading(mesh, triangle, ppp);
                let at = self.index_scratch.len() as u32;
                self.index_scratch.extend_from_slice(triangle);
                let new_draw = |shading| Draw {
                    shading,
                    texture: mesh.texture_id,
                    scissor,
                    indices: at..at,
                    base_vertex,
                    triangles: 0,
                    area: 0.0,
                };
                let d = match self.draws[new_mesh..].last_mut() {
                    None => {
                        self.draws.push(new_draw(shade));
                        self.draws.last_mut().expect("pushed")
                    }
                    Some(d) if shade > d.shading && worth_a_draw(d.triangles, d.area) => {
                        self.draws.push(new_draw(shade));
                        self.draws.last_mut().expect("pushed")
                    }
                    Some(d) => d,
                };
                d.shading = d.shading.max(shade);
                d.indices.end = at + 3;
                d.triangles += 1;
                d.area += area;
                if shade == d.shading {
                    cheaper = None;
                    continue;
                }
                let (start, run_shading, triangles, run_area) = cheaper.get_or_insert((at, shade, 0, 0.0));
                *run_shading = (*run_shading).max(shade);
                *triangles += 1;
                *run_area += area;
                // A run grown worth a draw splits off, drawn by the cheaper pipeline.
                if worth_a_draw(*triangles, *run_area) {
                    let run = Draw {
                        shading: *run_shading,
                        indices: *start..at + 3,
                        triangles: *triangles,
                        area: *run_area,
                        ..new_draw(*run_shading)
                    };
                    d.indices.end = *start;
                    d.triangles -= run.triangles;
                    d.area -= run.area;
                    self.draws.push(run);
                    cheaper = None;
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

/// egui's blending: premultiplied colour, coverage added to alpha.
const EGUI_BLEND: wgpu::BlendState = wgpu::BlendState {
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
};

/// The pipeline `triangle` of `mesh` needs, and its area in pixels.
fn shading(mesh: &Mesh, triangle: &[u32], ppp: f32) -> (Shading, f32) {
    let corner = |k: usize| mesh.vertices.get(triangle[k] as usize);
    let (Some(a), Some(b), Some(c)) = (corner(0), corner(1), corner(2)) else {
        return (Shading::Textured, 0.0);
    };
    let (u, v) = (b.pos - a.pos, c.pos - a.pos);
    let area = 0.5 * (u.x * v.y - u.y * v.x).abs() * ppp * ppp;
    // Only the font atlas has a white texel at WHITE_UV (epaint keeps it so).
    let corners = [a, b, c];
    let white = mesh.texture_id == TextureId::default() && corners.iter().all(|v| v.uv == WHITE_UV);
    let shading = match white {
        false => Shading::Textured,
        true if corners.iter().all(|v| v.color.a() == 255) => Shading::Opaque,
        true => Shading::Flat,
    };
    (shading, area)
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
        let mut pipeline = None;
        for draw in &r.draws[first..end] {
            let [x, y, w, h] = draw.scissor;
            if w == 0 || h == 0 {
                continue;
            }
            if pipeline != Some(draw.shading) {
                pipeline = Some(draw.shading);
                pass.set_pipeline(match draw.shading {
                    Shading::Opaque => &r.opaque,
                    Shading::Flat => &r.flat,
                    Shading::Textured => &r.textured,
                });
                pass.set_bind_group(0, &r.screen_group, &[]);
            }
            if draw.shading == Shading::Textured {
                let Some((_, group)) = r.textures.get(&draw.texture) else { continue };
                pass.set_bind_group(1, group, &[]);
            }
            pass.set_scissor_rect(x, y, w, h);
            pass.draw_indexed(draw.indices.clone(), draw.base_vertex, 0..1);
        }
    }
}
