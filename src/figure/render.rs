//! Offscreen drawing of a figure: laid out by egui and painted by egui-wgpu into a texture,
//! read back and encoded as PNG with metadata (a scene's figure: src/session/render.rs).

use super::FigureError;
use super::draw::figure_ui;
use super::meshes::TrianglesDrawn;
use super::model::{Figure, Panel};
use super::plot::PlotStyle;
use super::points::PointCloudResources;
use crate::gpu::Gpu;
use crate::gpu::readback::PendingMap;
use crate::gpu::sampling::SampleBuffer;
use crate::scene::Scene;

/// Colour format of figures: egui writes gamma-encoded colours into a non-sRGB target.
pub const FIGURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What draws egui's triangles. Figures and the window use their own pipeline
/// (src/figure/meshes.rs); egui-wgpu's, the same pixels at a higher cost on llvmpipe, is
/// the reference the tests hold it to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshPipeline {
    Own,
    EguiWgpu,
}

/// A figure's pixels.
pub struct FigurePixels {
    /// RGBA8, row-major, top row first.
    pub rgba: Vec<u8>,
    /// Of egui's triangles, those meshes.wgsl drew.
    pub own_triangles: TrianglesDrawn,
}

/// Largest figure side in pixels.
pub const MAX_SIDE: u32 = 8192;

/// Refuses a figure of a side under 64 or past [`MAX_SIDE`] pixels.
pub fn check_size(width: u32, height: u32) -> Result<(), FigureError> {
    if !(64..=MAX_SIDE).contains(&width) || !(64..=MAX_SIDE).contains(&height) {
        return Err(FigureError::Size { width, height });
    }
    Ok(())
}

/// The style's background as a render pass clear colour (gamma-encoded, as egui blends).
pub fn clear_color(style: &PlotStyle) -> wgpu::Color {
    let [r, g, b, a] = style.background.to_normalized_gamma_f32().map(f64::from);
    wgpu::Color { r, g, b, a }
}

/// Draws a figure offscreen at `width` x `height` pixels and returns its RGBA8 pixels.
/// Point views draw from `points`.
pub fn render_figure(
    gpu: &Gpu,
    figure: &Figure,
    points: Option<&SampleBuffer>,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, FigureError> {
    Ok(render_figure_with(gpu, figure, points, width, height, MeshPipeline::Own)?.rgba)
}

/// [`render_figure`], egui's triangles drawn by `meshes`.
pub fn render_figure_with(
    gpu: &Gpu,
    figure: &Figure,
    points: Option<&SampleBuffer>,
    width: u32,
    height: u32,
    meshes: MeshPipeline,
) -> Result<FigurePixels, FigureError> {
    gpu.block_on(render_figure_async(gpu, figure, points, width, height, meshes))
}

/// A slide drawn as projected: [`render_figure`] in the hall's type ([`PlotStyle::slide`]).
pub fn render_slide(
    gpu: &Gpu,
    figure: &Figure,
    points: Option<&SampleBuffer>,
    width: u32,
    height: u32,
) -> Result<Vec<u8>, FigureError> {
    let style = PlotStyle { interactive: false, ..PlotStyle::slide(false) };
    let drawn = render_styled_async(gpu, figure, points, width, height, MeshPipeline::Own, &style);
    Ok(gpu.block_on(drawn)?.rgba)
}

/// [`render_figure_with`] as a future, ready once the pixels have been read back (a page
/// exports the figure it shows so).
pub async fn render_figure_async(
    gpu: &Gpu,
    figure: &Figure,
    points: Option<&SampleBuffer>,
    width: u32,
    height: u32,
    meshes: MeshPipeline,
) -> Result<FigurePixels, FigureError> {
    let style = PlotStyle { interactive: false, ..PlotStyle::light() };
    render_styled_async(gpu, figure, points, width, height, meshes, &style).await
}

async fn render_styled_async(
    gpu: &Gpu,
    figure: &Figure,
    points: Option<&SampleBuffer>,
    width: u32,
    height: u32,
    meshes: MeshPipeline,
    style: &PlotStyle,
) -> Result<FigurePixels, FigureError> {
    check_size(width, height)?;
    let mut renderer =
        egui_wgpu::Renderer::new(&gpu.device, FIGURE_FORMAT, egui_wgpu::RendererOptions::PREDICTABLE);
    // The point pipeline is built only when the figure has a point view.
    let point_views = figure.panels.iter().filter(|p| matches!(p, Panel::Points(_))).count();
    let mut slots = Vec::new();
    if let Some(buffer) = points.filter(|_| point_views > 0) {
        let mut points = PointCloudResources::new(gpu, FIGURE_FORMAT)?;
        slots = (0..point_views).map(|_| points.add_cloud(buffer)).collect();
        renderer.callback_resources.insert(points);
    }

    let ctx = egui::Context::default();
    super::fonts::install(&ctx);
    if meshes == MeshPipeline::Own {
        let (painter, resources) = super::meshes::mesh_painter(gpu, FIGURE_FORMAT)?;
        renderer.callback_resources.insert(resources);
        ctx.add_plugin(painter);
    }

    let pixels_per_point = (width as f32 / 1280.0).clamp(0.5, 4.0);
    let mut input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(width as f32 / pixels_per_point, height as f32 / pixels_per_point),
        )),
        max_texture_side: Some(gpu.limits.max_texture_dimension_2d as usize),
        time: Some(0.0),
        ..Default::default()
    };
    input.viewports.entry(egui::ViewportId::ROOT).or_default().native_pixels_per_point =
        Some(pixels_per_point);
    // Two passes: the first loads fonts and measures, the second is drawn.
    let mut textures = egui::TexturesDelta::default();
    let mut output = None;
    for _ in 0..2 {
        let out = ctx.run_ui(input.clone(), |ui| {
            let rect = ui.max_rect();
            figure_ui(ui, rect, figure, style, &slots);
        });
        textures.append(out.textures_delta.clone());
        output = Some(out);
    }
    let output = output.expect("two passes ran");
    let jobs = ctx.tessellate(output.shapes, output.pixels_per_point);
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: [width, height],
        pixels_per_point: output.pixels_per_point,
    };

    let row_bytes = width * 4;
    let padded = row_bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let staging = gpu.checked(|| -> Result<wgpu::Buffer, FigureError> {
        for (id, deltas) in &textures.set {
            for delta in deltas {
                renderer.update_texture(&gpu.device, &gpu.queue, *id, delta);
            }
        }
        let target = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("figure"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FIGURE_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = target.create_view(&Default::default());
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let extra = renderer.update_buffers(&gpu.device, &gpu.queue, &mut encoder, &jobs, &screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("figure"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear_color(style)),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            renderer.render(&mut pass.forget_lifetime(), &jobs, &screen);
        }
        let staging =
            crate::gpu::readback::staging_buffer(gpu, "figure readback", padded as u64 * height as u64);
        encoder.copy_texture_to_buffer(
            target.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
        gpu.queue.submit(extra.into_iter().chain([encoder.finish()]));
        Ok(staging)
    })??;
    let bytes = PendingMap::once(staging).read().await?;
    let mut rgba = Vec::with_capacity((row_bytes * height) as usize);
    for row in bytes.chunks(padded as usize).take(height as usize) {
        rgba.extend_from_slice(&row[..row_bytes as usize]);
    }
    for id in &textures.free {
        renderer.free_texture(id);
    }
    let own_triangles = renderer
        .callback_resources
        .get::<super::meshes::MeshResources>()
        .map_or_else(TrianglesDrawn::default, |r| r.triangles_drawn());
    Ok(FigurePixels { rgba, own_triangles })
}

/// The PNG text chunks of a scene's figure: scene, warp, N, seed, sampler, version, adapter.
pub fn scene_metadata(scene: &Scene, adapter: &str) -> Vec<(String, String)> {
    vec![
        ("Software".into(), format!("warpscope {}", crate::VERSION)),
        ("Title".into(), scene.title.clone()),
        ("warpscope:scene".into(), scene.name.clone()),
        ("warpscope:warp".into(), scene.warp.describe()),
        ("warpscope:n".into(), scene.n.to_string()),
        ("warpscope:seed".into(), scene.seed.to_string()),
        ("warpscope:sampler".into(), scene.sampler.name().to_string()),
        ("warpscope:adapter".into(), adapter.to_string()),
    ]
}

/// Writes RGBA8 pixels as PNG with the given text chunks: Latin-1 text as tEXt, any other
/// as UTF-8 iTXt. The PNG is written beside `path` and renamed onto it once complete, so a
/// failed write never leaves a partial file.
pub fn write_png(
    path: &std::path::Path,
    width: u32,
    height: u32,
    rgba: &[u8],
    text: &[(String, String)],
) -> Result<(), FigureError> {
    let partial = partial_path(path);
    let shown = path.display().to_string();
    let written = (|| -> Result<(), FigureError> {
        let cannot = |source| FigureError::Create { path: shown.clone(), source };
        let file = std::fs::File::create(&partial).map_err(cannot)?;
        encode_png(std::io::BufWriter::new(file), &shown, width, height, rgba, text)?;
        std::fs::rename(&partial, path).map_err(cannot)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    written
}

/// Encodes RGBA8 pixels as PNG into `out` (named `shown` in errors), with text chunks as
/// [`write_png`] writes them.
pub fn encode_png(
    out: impl std::io::Write,
    shown: &str,
    width: u32,
    height: u32,
    rgba: &[u8],
    text: &[(String, String)],
) -> Result<(), FigureError> {
    let png = |source| FigureError::Png { path: shown.to_string(), source };
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Balanced);
    for (key, value) in text {
        if value.chars().all(|c| (' '..='~').contains(&c) || ('\u{a0}'..='\u{ff}').contains(&c)) {
            encoder.add_text_chunk(key.clone(), value.clone())
        } else {
            encoder.add_itxt_chunk(key.clone(), value.clone())
        }
        .map_err(|source| FigureError::Metadata { key: key.clone(), source })?;
    }
    let mut writer = encoder.write_header().map_err(png)?;
    writer.write_image_data(rgba).map_err(png)?;
    writer.finish().map_err(png)
}

/// Where a file is written before it is complete: a hidden name in the same folder.
pub fn partial_path(path: &std::path::Path) -> std::path::PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}
