//! Shared test helpers: the GPU adapter, which must exist in CI.

use warpscope::gpu::Gpu;

/// The variable that lets GPU tests pass without an adapter, for a machine that has none
/// on purpose: the tests that needed one are counted and said at the end of the run.
#[allow(dead_code)]
pub const SKIP_GPU: &str = "WARPSCOPE_SKIP_GPU_TESTS";

/// The test GPU, opened once per test binary and shared by its tests (error scopes are
/// per thread in wgpu, so tests running side by side do not see each other's errors).
/// Without an adapter the test fails, unless `WARPSCOPE_SKIP_GPU_TESTS=1` says to skip it:
/// then it returns None, and the run ends by saying how many tests did not run.
#[allow(dead_code)]
pub fn gpu() -> Option<&'static Gpu> {
    static GPU: std::sync::OnceLock<Result<Gpu, String>> = std::sync::OnceLock::new();
    match GPU.get_or_init(|| Gpu::new().map_err(|e| e.to_string())) {
        Ok(gpu) => Some(gpu),
        Err(e) if std::env::var(SKIP_GPU).is_ok_and(|v| v == "1") => {
            skipped(e);
            None
        }
        Err(e) => panic!("{e}; or set {SKIP_GPU}=1 to skip the tests that need one"),
    }
}

/// Notes a test that did not run for want of an adapter (by its thread's name, which the
/// test harness sets to the test's); the process's exit says how many there were.
#[allow(dead_code)]
fn skipped(reason: &str) {
    not_run(&format!("{SKIP_GPU}=1; no adapter: {reason}"), "need a GPU");
}

/// Notes that the calling test did not run its work, for `why` (the opt-out variable and
/// the missing thing), or left part of it out: at the process's exit, past the harness's
/// capture and after its summary, one line a reason says how many tests and which.
#[allow(dead_code)]
pub fn not_run(why: &str, what: &str) {
    type Notes = Vec<(String, String, Vec<String>)>;
    static NOTES: std::sync::Mutex<Notes> = std::sync::Mutex::new(Vec::new());
    static REPORT: std::sync::Once = std::sync::Once::new();
    extern "C" fn report() {
        use std::io::Write;
        let notes = NOTES.lock().map(|n| n.clone()).unwrap_or_default();
        for (why, what, names) in notes {
            let _ = writeln!(
                std::io::stderr(),
                "\n*** {} tests that {what} did not run in full ({why}): {} ***\n",
                names.len(),
                names.join(", ")
            );
        }
    }
    // SAFETY: `report` is a plain function that only reads a static and writes stderr.
    REPORT.call_once(|| unsafe {
        libc::atexit(report);
    });
    let name = std::thread::current().name().unwrap_or("?").to_string();
    let mut notes = NOTES.lock().unwrap_or_else(|e| e.into_inner());
    match notes.iter_mut().find(|(w, _, _)| w == why) {
        Some((_, _, names)) if !names.contains(&name) => names.push(name),
        Some(_) => {}
        None => notes.push((why.to_string(), what.to_string(), vec![name])),
    }
}

/// Whether the opt-out variable `name` is set to 1: the tests it names may then not run,
/// saying so at the end of the run; otherwise a test that cannot run fails.
#[allow(dead_code)]
pub fn opted_out(name: &str) -> bool {
    std::env::var(name).is_ok_and(|v| v == "1")
}

/// The cargo target folder the tests were built in (`CARGO_TARGET_DIR` where it is moved).
#[allow(dead_code)]
pub fn target_dir() -> std::path::PathBuf {
    let tmp = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent().unwrap_or(tmp).to_path_buf()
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
    warpscope_within(args, DEADLINE)
}

/// How long one run of the binary may take in a test: past it the run is killed and the
/// test fails by its arguments, so a command that hangs (a read that blocks, a loop with no
/// bound) fails the suite instead of stalling it. The slowest run in the suite takes a few
/// seconds.
#[allow(dead_code)]
pub const DEADLINE: std::time::Duration = std::time::Duration::from_secs(120);

/// Runs the binary with `args`, killed and failed past `deadline`.
#[allow(dead_code)]
pub fn warpscope_within(args: &[&str], deadline: std::time::Duration) -> std::process::Output {
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_warpscope"));
    command.args(args).env("XDG_RUNTIME_DIR", std::env::temp_dir());
    run_within(command, deadline)
}

/// Runs `command` to its end with its stdin closed and both outputs collected; past
/// `deadline` its process group (a wrapper such as xvfb-run and what it started) is killed
/// and the test fails by the command line.
#[allow(dead_code)]
pub fn run_within(mut command: std::process::Command, deadline: std::time::Duration) -> std::process::Output {
    use std::io::Read;
    use std::os::unix::process::CommandExt;
    use std::process::Stdio;
    let shown = format!("{:?}", command);
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0)
        .spawn()
        .unwrap_or_else(|e| panic!("{shown} does not start: {e}"));
    // Both pipes are drained as the child writes, so a full pipe never stops it.
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let _ = pipe.read_to_end(&mut bytes);
            bytes
        })
    };
    let stdout = drain(Box::new(child.stdout.take().unwrap()));
    let stderr = drain(Box::new(child.stderr.take().unwrap()));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("the command's status") {
            break status;
        }
        if start.elapsed() > deadline {
            // SAFETY: kill(2) on the child's own process group, which `process_group(0)` made.
            unsafe { libc::kill(-(child.id() as i32), libc::SIGKILL) };
            let _ = child.wait();
            panic!("{shown} ran past {} s and was killed", deadline.as_secs());
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    // What the command left running (a server xvfb-run started) holds the pipes open: the
    // group goes with it, so the reads end.
    // SAFETY: kill(2) on the child's own process group, which `process_group(0)` made.
    unsafe { libc::kill(-(child.id() as i32), libc::SIGKILL) };
    std::process::Output { status, stdout: stdout.join().unwrap(), stderr: stderr.join().unwrap() }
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

/// Writes a failing statistical test's table to `test-dumps/NAME.csv` in the target folder (as Nori's
/// and Mitsuba's chi-square tests do) and returns the path for the failure message.
#[allow(dead_code)]
pub fn dump_table(name: &str, header: &str, rows: impl IntoIterator<Item = String>) -> String {
    let dir = target_dir().join("test-dumps");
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
