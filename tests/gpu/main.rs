//! Every test that needs the GPU, the binary, the page in a browser or a window, in one
//! test binary sharing one adapter (`common::gpu`), one module per subject, as wgpu's own
//! tests are laid out; one binary to link, and the browser's and the windows' waits
//! overlap the GPU tests. The fuzzer (`tests/fuzz.rs`, which bounds the process's memory)
//! runs as a binary of its own.

#[path = "../common/mod.rs"]
mod common;

mod browser;
mod captions;
mod charts;
mod cli;
mod error_models;
mod figures;
mod gpu_mirror;
mod handout;
mod hostile;
mod integration;
mod lecture;
mod panel;
mod samplers;
mod session;
mod shaders;
mod snapshots;
mod special_functions;
mod statistics;
mod typed;
mod window;
