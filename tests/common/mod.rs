//! Shared test helpers: the GPU adapter, which must exist in CI.

use warpscope::gpu::Gpu;

/// The test GPU. Without an adapter the test is skipped with a message, except in CI
/// (`CI=true`), where a missing adapter fails the run.
pub fn gpu() -> Option<Gpu> {
    match Gpu::new() {
        Ok(gpu) => Some(gpu),
        Err(e) if std::env::var("CI").is_ok_and(|v| v == "true" || v == "1") => {
            panic!("CI=true and no GPU adapter: {e}")
        }
        Err(e) => {
            eprintln!("skipping GPU test: {e}");
            None
        }
    }
}

/// Distance in units of f32 epsilon at the larger magnitude (at least 1), so values near
/// zero are compared absolutely.
#[allow(dead_code)]
pub fn unit_ulps(a: f32, b: f32) -> f32 {
    if a == b {
        return 0.0;
    }
    (a - b).abs() / (f32::EPSILON * a.abs().max(b.abs()).max(1.0))
}
