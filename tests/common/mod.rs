//! Shared test helpers: the GPU adapter, which must exist in CI.

use warpscope::gpu::Gpu;

/// The test GPU, opened once per test binary and shared by its tests (error scopes are
/// per thread in wgpu, so tests running side by side do not see each other's errors).
/// Without an adapter the test is skipped with a loud message, except in CI (`CI=true`),
/// where a missing adapter fails the run.
pub fn gpu() -> Option<&'static Gpu> {
    static GPU: std::sync::OnceLock<Result<Gpu, String>> = std::sync::OnceLock::new();
    match GPU.get_or_init(|| Gpu::new().map_err(|e| e.to_string())) {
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

/// Writes a failing statistical test's table to `target/test-dumps/NAME.csv` (as Nori's
/// and Mitsuba's chi-square tests do) and returns the path for the failure message.
#[allow(dead_code)]
pub fn dump_table(name: &str, header: &str, rows: impl IntoIterator<Item = String>) -> String {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-dumps");
    let path =
        dir.join(format!("{}.csv", name.replace(|c: char| !c.is_ascii_alphanumeric() && c != '-', "_")));
    let text: String = std::iter::once(header.to_string()).chain(rows).map(|r| r + "\n").collect();
    match std::fs::create_dir_all(&dir).and_then(|_| std::fs::write(&path, text)) {
        Ok(()) => format!("table in {}", path.display()),
        Err(e) => format!("(could not write {}: {e})", path.display()),
    }
}

/// The chi-square cells of a suite report, dumped when `failed`: the path, or nothing.
#[allow(dead_code)]
pub fn dump_cells(name: &str, report: &warpscope::stats::suite::Report, failed: bool) -> String {
    if !failed {
        return String::new();
    }
    let rows = report.cells.iter().enumerate().map(|(k, (o, e))| format!("{k},{o},{e}"));
    dump_table(name, "cell,observed,expected", rows)
}
