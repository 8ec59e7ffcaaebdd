//! A scene's figure drawn headless: its session run until it settles, then drawn offscreen
//! with the window's drawing code.

use super::Session;
use crate::figure::meshes::TrianglesDrawn;
use crate::figure::render::{FigurePixels, MeshPipeline, check_size, render_figure_with};
use crate::figure::{Figure, FigureError};
use crate::gpu::Gpu;
use crate::scene::Scene;
use crate::stats::suite::Report;

pub struct RenderedFigure {
    pub width: u32,
    pub height: u32,
    /// RGBA8, row-major, top row first.
    pub rgba: Vec<u8>,
    /// Of egui's triangles, those meshes.wgsl drew (see [`MeshPipeline`]).
    pub own_triangles: TrianglesDrawn,
    pub report: Report,
    pub figure: Figure,
}

/// Samples `scene` on the GPU until it settles and draws its figure at `width` x `height`.
pub fn render_scene(
    gpu: &Gpu,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<RenderedFigure, FigureError> {
    render_scene_with(gpu, scene, width, height, MeshPipeline::Own)
}

/// [`render_scene`], egui's triangles drawn by `meshes`.
pub fn render_scene_with(
    gpu: &Gpu,
    scene: &Scene,
    width: u32,
    height: u32,
    meshes: MeshPipeline,
) -> Result<RenderedFigure, FigureError> {
    // Refused before the scene is settled, not after.
    check_size(width, height)?;
    let session = Session::settled(gpu, scene.clone())?;
    render_session(gpu, &session, width, height, meshes)
}

/// A settled session's figure drawn at `width` x `height`, egui's triangles by `meshes`.
pub fn render_session(
    gpu: &Gpu,
    session: &Session,
    width: u32,
    height: u32,
    meshes: MeshPipeline,
) -> Result<RenderedFigure, FigureError> {
    let figure = session.figure().clone();
    let FigurePixels { rgba, own_triangles } =
        render_figure_with(gpu, &figure, Some(session.buffer()), width, height, meshes)?;
    Ok(RenderedFigure { width, height, rgba, own_triangles, report: session.report().clone(), figure })
}
