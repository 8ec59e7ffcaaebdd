//! Figures: the scene's views laid out with egui, drawn offscreen with egui-wgpu (the same
//! drawing path as the window) and written as PNG.

pub mod chart;
pub mod lecture;
pub mod model;
pub mod plot;
pub mod points;
pub mod render;
pub mod reports;
pub mod view;

pub use model::{Figure, Panel};
pub use render::{RenderedFigure, render_scene};
