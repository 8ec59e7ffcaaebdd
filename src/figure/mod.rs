//! Figures: the scene's views laid out with egui, drawn offscreen with egui-wgpu (the same
//! drawing path as the window) and written as PNG.

pub mod chart;
pub mod draw;
pub mod fonts;
pub mod lecture;
pub mod meshes;
pub mod model;
pub mod notation;
pub mod plot;
pub mod points;
pub mod render;
pub mod reports;
pub mod simplify;
pub mod textures;
pub mod views;

pub use model::{Figure, Panel};

/// What can stop a figure or a chart from being made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error(transparent)]
    Gpu(#[from] crate::gpu::GpuError),
    #[error(transparent)]
    Method(#[from] crate::integrate::method::MethodError),
    #[error(
        "--width {width} --height {height}: each side of a figure must be from 64 to {} pixels",
        render::MAX_SIDE
    )]
    Size { width: u32, height: u32 },
    #[error(
        "N = {n}: {adapter} binds at most {most} samples in one buffer, and a figure holds its samples in one (scenes allow up to {} where the adapter binds them)",
        crate::scene::MAX_SCENE_SAMPLES
    )]
    TooManySamples { n: u64, adapter: String, most: u64 },
    #[error("stopped before it was done: its scene was left")]
    Stopped,
    #[error("the estimator view needs a Monte Carlo method; {0} is a fixed rule")]
    FixedRule(String),
    #[error("cannot write {path}")]
    Create { path: String, source: std::io::Error },
    #[error("PNG metadata {key}")]
    Metadata { key: String, source: png::EncodingError },
    #[error("writing {path}")]
    Png { path: String, source: png::EncodingError },
    #[error("cannot write {path}")]
    Csv { path: String, source: csv::Error },
}
