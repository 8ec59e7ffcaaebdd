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
            eprintln!("\n*** SKIPPED: no GPU adapter ({e}); with CI=true this fails ***\n");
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

/// Runs the warpscope binary with `args` (tests of the command line as a user runs it).
#[allow(dead_code)]
pub fn warpscope(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_warpscope"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("the binary runs")
}

/// A path in this test process's own temporary folder (`tag` keeps test binaries apart).
#[allow(dead_code)]
pub fn temp(tag: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("warpscope-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// What a run printed, stdout then stderr.
#[allow(dead_code)]
pub fn text(out: &std::process::Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr))
}
