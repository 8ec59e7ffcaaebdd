//! warpscope: see and measure Monte Carlo sampling. Canonical random numbers are warped
//! through inverse CDFs on the GPU, validated statistically, drawn and exported.

pub mod app;
pub mod bench;
pub mod check;
pub mod cli;
pub mod export;
pub mod figure;
pub mod gpu;
pub mod integrate;
#[cfg(test)]
mod layering;
#[cfg(test)]
mod layout;
pub mod numeric;
pub mod sampling;
pub mod scene;
pub mod session;
pub mod shaders;
pub mod snippet;
pub mod stability;
pub mod stats;
pub mod typed;
pub mod warp;
#[cfg(target_arch = "wasm32")]
pub mod web;

pub const VERSION: &str = env!("CARGO_PKG_VERSION");
