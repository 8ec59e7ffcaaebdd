//! Every test that needs the GPU or the binary, in one test binary sharing one adapter
//! (`common::gpu`), one module per subject, as wgpu's own tests are laid out. The fuzzer
//! (`tests/fuzz.rs`, which bounds the process's memory) and the window smoke test
//! (`tests/window.rs`, under Xvfb) run as binaries of their own.

#[path = "../common/mod.rs"]
mod common;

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
