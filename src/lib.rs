//! warpscope: see and measure Monte Carlo sampling. Canonical random numbers are warped
//! through inverse CDFs on the GPU, validated statistically, drawn and exported.

pub mod app;
pub mod bench;
pub mod chart;
pub mod check;
pub mod cli;
pub mod export;
pub mod figure;
pub mod gpu;
pub mod integrate;
pub mod sampling;
pub mod scene;
pub mod stability;
pub mod stats;
pub mod typed;
pub mod warp;

pub const VERSION: &str = env!("CARGO_PKG_VERSION");
