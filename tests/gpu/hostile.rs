//! Hostile but realistic input: each reproducer of a crash, hang, runaway allocation,
//! partial file or silent non-finite result gets a clear error (its input, its location,
//! the valid range) and a non-zero exit, or works. The fuzzer is in tests/fuzz.rs.

use std::path::PathBuf;
use warpscope::warp::Uniform;

fn temp(name: &str) -> PathBuf {
    crate::common::temp("hostile", name)
}
use crate::common::{text, warpscope};
use std::time::{Duration, Instant};

/// Exits with `code` (never a panic's 101) and says `needle`.
fn fails(code: i32, args: &[&str], needle: &str) -> String {
    let out = warpscope(args);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(code), "{args:?} should exit {code}:\n{all}");
    assert!(!all.contains("panicked"), "{args:?} panicked:\n{all}");
    assert!(all.contains(needle), "{args:?}: expected '{needle}' in:\n{all}");
    all
}

fn scene_file(name: &str, text: &str) -> String {
    let path = temp(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn a_dotted_parameter_after_a_plain_value_is_an_error() {
    let out = temp("a.npy").display().to_string();
    for args in [
        vec!["sample", "exponential", "-p", "lambda=1", "-p", "lambda.x=2", "--out", &out],
        vec!["sample", "product", "-p", "x=5", "-p", "x.a=1", "--out", &out],
        vec![
            "integrate",
            "--integrand",
            "linear",
            "--estimator",
            "importance",
            "--pdf",
            "linear",
            "-p",
            "a=1",
            "-p",
            "a.q=2",
        ],
    ] {
        fails(1, &args, "holds a value, not a distribution");
    }
}

#[test]
fn numbers_are_validated_in_f32_where_the_gpu_computes() {
    let out = temp("f.npy").display().to_string();
    let cases: &[(&[&str], &str)] = &[
        (&["exponential", "-p", "lambda=1e-45"], "'lambda' is 1e-45, below f32's normal range"),
        (&["uniform", "-p", "a=-1e308", "-p", "b=1e308"], "'a' is -1e308, beyond f32"),
        (&["uniform", "-p", "a=1e39", "-p", "b=2e39"], "'a' is 1e39, beyond f32"),
        (&["uniform", "-p", "a=1", "-p", "b=1.00000001"], "b - a = 0 in f32"),
        (&["linear", "-p", "b=1e200"], "'b' is 1e200, beyond f32"),
        (&["linear", "-p", "b=1e20"], "b^2 - a^2 = inf in f32"),
        (&["discrete", "-p", "first=1e39"], "exact in f32"),
        (&["product", "-p", "x=exponential", "-p", "x.lambda=1e-45"], "'x.lambda' is 1e-45"),
        (&["product", "-p", "y=uniform", "-p", "y.b=1e39"], "'y.b' is 1e39"),
    ];
    for (params, needle) in cases {
        let mut args = vec!["sample"];
        args.extend_from_slice(params);
        args.extend(["-n", "100", "--out", &out]);
        fails(1, &args, needle);
    }
    let integrate: &[(&[&str], &str)] = &[
        (
            &[
                "--integrand",
                "linear",
                "--estimator",
                "importance",
                "--pdf",
                "exponential",
                "-p",
                "lambda=1e-45",
            ],
            "below f32",
        ),
        (
            &[
                "--integrand",
                "linear",
                "--estimator",
                "importance",
                "--pdf",
                "linear",
                "--pdf-scale",
                "1e-45",
            ],
            "pdf scale",
        ),
        (
            &["--expr", "fn f(x: f32) -> f32 { return 1.0; }", "--range", "-1e30,1e30"],
            "too large for f32 sums",
        ),
    ];
    for (flags, needle) in integrate {
        let mut args = vec!["integrate"];
        args.extend_from_slice(flags);
        fails(1, &args, needle);
    }
}

#[test]
fn sample_counts_past_a_batch_or_an_export_are_handled() {
    fails(
        1,
        &["sample", "uniform", "-n", "4294967297", "--out", &temp("u.npy").display().to_string()],
        "at most 2^32",
    );
    let Some(gpu) = crate::common::gpu() else { return };
    // A total that is a multiple of 2^32 once made a batch of 0 samples (a panic), and
    // 2^32 + 1 a batch of 1 (a run that never ends): the first batch is a full one.
    let pipeline = warpscope::gpu::sampling::SamplePipeline::new(
        gpu,
        warpscope::gpu::sampling::SampleKernel::full(
            &warpscope::warp::Warp::Uniform(Uniform { a: 0.0, b: 1.0 }),
            warpscope::sampling::Sampler::Independent,
        ),
    )
    .unwrap();
    for total in [1u64 << 32, (1 << 32) + 1] {
        let mut first_batch = 0;
        let stopped = pipeline.generate_all(gpu, total, 1, |_, batch| {
            first_batch = batch.len();
            anyhow::bail!("stop after one batch")
        });
        assert!(stopped.is_err());
        assert_eq!(first_batch as u32, warpscope::gpu::sampling::max_batch(gpu), "N = {total}");
    }
}

#[test]
fn typed_snippets_with_huge_variables_are_refused_before_the_gpu() {
    let huge = "fn f(x: f32) -> f32 { var a: array<f32, 16777216>; a[0] = x; return a[0]; }";
    let all = fails(
        1,
        &["sample", "typed", "-p", &format!("f={huge}"), "-n", "100", "--out", "x.npy"],
        "at most 16384 bytes",
    );
    assert!(all.contains("line 1, column 23"), "{all}");
    let private = "var<private> big: array<vec4<f32>, 2048>;\nfn f(x: f32) -> f32 { big[0].x = x; return 1.0 + big[0].x * 0.0; }";
    fails(1, &["integrate", "--expr", private, "--range", "0,1"], "`big` takes 32768 bytes");
    let scene = scene_file(
        "huge.toml",
        &format!(
            "title = \"t\"\nn = 100\n[warp]\ndistribution = \"typed\"\nrange = [0.0, 1.0]\nf = \"{huge}\"\n"
        ),
    );
    fails(1, &["render", &scene, "--out", &temp("h.png").display().to_string()], "at most 16384 bytes");
    let inverse = "fn inv(u: f32) -> f32 { var a: array<f32, 1048576>; a[0] = u; return a[0]; }";
    let scene = scene_file(
        "huge-inverse.toml",
        &format!(
            "title = \"t\"\nn = 100\nviews = [\"inverse\"]\n[warp]\ndistribution = \"typed\"\nrange = [0.0, 1.0]\nf = \"fn f(x: f32) -> f32 {{ return 1.0; }}\"\ninverse = \"{inverse}\"\n"
        ),
    );
    fails(1, &["render", &scene, "--out", &temp("i.png").display().to_string()], "at most 16384 bytes");
    // Small arrays are fine.
    let small = "fn f(x: f32) -> f32 { var a: array<f32, 64>; a[3] = x; return 1.0 + a[3] * a[3]; }";
    assert!(warpscope::snippet::Snippet::new(warpscope::snippet::Role::Density, small).is_ok());
}

#[test]
fn reads_are_bounded_and_files_are_written_whole() {
    let start = Instant::now();
    fails(1, &["render", "/dev/zero", "--out", &temp("z.png").display().to_string()], "not a regular file");
    // A named pipe nobody writes to would block the read forever: it is refused unopened,
    // as a scene, a deck and a snippet's @FILE.
    let fifo = temp("scene.fifo");
    let c_path = std::ffi::CString::new(fifo.display().to_string()).unwrap();
    // SAFETY: a NUL-terminated path and a mode; mkfifo touches nothing else.
    assert_eq!(unsafe { libc::mkfifo(c_path.as_ptr(), 0o600) }, 0, "mkfifo");
    let fifo = fifo.display().to_string();
    fails(1, &["render", &fifo, "--out", &temp("f.png").display().to_string()], "not a regular file");
    fails(1, &["present", &fifo, "--frames", "2"], "not a regular file");
    let out = temp("fifo.npy").display().to_string();
    let snippet = format!("@{fifo}");
    fails(
        1,
        &["sample", "--expr", &snippet, "--range", "0,1", "-n", "10", "--out", &out],
        "not a regular file",
    );
    let large = temp("large.toml");
    std::fs::write(&large, " ".repeat(2 << 20)).unwrap();
    fails(1, &["render", &large.display().to_string(), "--out", "x.png"], "larger than 1048576 bytes");
    fails(1, &["render", &std::env::temp_dir().display().to_string(), "--out", "x.png"], "a directory");
    assert!(start.elapsed() < Duration::from_secs(30));
    let bad = temp("bad.toml");
    std::fs::write(&bad, b"title = \"ok\"\nn = 10\ncaption = \"\xff\xfe\"\n").unwrap();
    let all = fails(
        1,
        &["render", &bad.display().to_string(), "--out", "x.png"],
        "invalid byte at line 3, column 12",
    );
    assert_eq!(all.matches("not UTF-8").count(), 1, "said once: {all}");
    if crate::common::gpu().is_none() {
        return;
    }
    // Text beyond Latin-1 goes into UTF-8 chunks; the PNG is complete.
    let long_f = "fn f(x: f32) -> f32 { return exp(-x * x) + 0.0 * x + 0.0 * x * x + 0.0 * x * x * x; }";
    let scene = scene_file(
        "pi.toml",
        &format!(
            "title = \"Cosine π, 余弦\"\nn = 1000\n[warp]\ndistribution = \"typed\"\nf = \"{long_f}\"\n"
        ),
    );
    let png = temp("pi.png");
    let out = warpscope(&["render", &scene, "--out", &png.display().to_string()]);
    assert!(out.status.success(), "{}", text(&out));
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png).unwrap()));
    let reader = decoder.read_info().expect("a complete PNG");
    let itxt = &reader.info().utf8_text;
    assert!(itxt.iter().any(|c| c.get_text().unwrap_or_default() == "Cosine π, 余弦"), "{itxt:?}");
    // A write that fails leaves nothing behind: the destination is a folder.
    let folder = temp("folder.png");
    std::fs::create_dir_all(&folder).unwrap();
    fails(1, &["render", "exponential", "-n", "100", "--out", &folder.display().to_string()], "cannot write");
    let partial = folder.with_file_name(".folder.png.partial");
    assert!(!partial.exists(), "a partial file was left at {}", partial.display());
}

#[test]
fn device_limits_are_said_up_front() {
    if crate::common::gpu().is_none() {
        return;
    }
    fails(1, &["check", "-n", "16777217"], "check tests at most");
    fails(
        1,
        &["check", "--expr", "fn f(x: f32) -> f32 { return 1.0 + x; }", "--range", "0,1", "-n", "2^25"],
        "use -n 100 to",
    );
    fails(1, &["window", "exponential", "-n", "4194305"], "the window draws 1 to 4194304 samples");
    let all = warpscope(&["render", "sqrt-2d", "-n", "16777217", "--out", "x.png"]);
    assert_eq!(all.status.code(), Some(1));
    assert!(text(&all).contains("1 to 16777216"), "{}", text(&all));
}

#[test]
fn scene_errors_point_at_the_key() {
    let product = scene_file(
        "product.toml",
        "title = \"t\"\nn = 10\n[warp]\ndistribution = \"product\"\n[warp.x]\ndistribution = \"uniform\"\nb = 2\n[warp.y]\ndistribution = \"uniform\"\nb = -1\n",
    );
    fails(
        1,
        &["render", &product, "--out", "x.png"],
        "product.toml:10:1: product (y = uniform): parameter 'y.b'",
    );
    let n = scene_file("n.toml", "title = \"t\"\nseed = 1\nn = 0\n[warp]\ndistribution = \"uniform\"\n");
    fails(1, &["render", &n, "--out", "x.png"], "n.toml:3:1: n = 0");
    let method = scene_file(
        "method.toml",
        "title = \"t\"\n[integrate]\nintegrand = \"cos\"\n[[integrate.methods]]\nestimator = \"uniform\"\n[[integrate.methods]]\nestimator = \"importance\"\n",
    );
    fails(
        1,
        &["render", &method, "--out", "x.png"],
        "method.toml:6:1: method 2: the importance estimator needs a pdf",
    );
    for dim in ["0", "9"] {
        let typed = scene_file(
            &format!("dim{dim}.toml"),
            &format!(
                "title = \"t\"\n[integrate]\nintegrand = \"typed\"\nf = \"fn f(x: f32) -> f32 {{ return x; }}\"\nrange = [0.0, 1.0]\ndim = {dim}\n[[integrate.methods]]\nestimator = \"uniform\"\n"
            ),
        );
        fails(1, &["render", &typed, "--out", "x.png"], ":6:1: dim applies to integrand = \"product-cos\"");
    }
    // A key's name inside WGSL text is not the key: the error points at bins on line 6.
    let bins = scene_file(
        "bins.toml",
        "title = \"t\"\n[warp]\ndistribution = \"typed\"\nf = \"fn f(x: f32) -> f32 { let bins = 2.0; return x * bins; }\"\nrange = [0.0, 1.0]\nbins = 0\n",
    );
    fails(1, &["render", &bins, "--out", "x.png"], "bins.toml:6:1: typed: parameter 'bins'");
}

#[test]
fn flags_a_scene_overrides_are_refused() {
    let all = fails(
        2,
        &[
            "integrate",
            "--scene",
            "quarter-circle",
            "--samples",
            "1000",
            "--estimator",
            "midpoint",
            "--sampler",
            "sobol",
            "--pdf-scale",
            "5",
            "--dim",
            "3",
        ],
        "cannot be used with",
    );
    assert!(all.contains("--samples"), "{all}");
}

#[test]
fn usage_errors_exit_2_and_say_what_is_valid() {
    let all = fails(
        2,
        &["sample", "exponential", "--seed", "-1", "--out", "x.npy"],
        "invalid value '-1' for '--seed",
    );
    assert!(!all.contains("-- -1"), "{all}");
    fails(2, &["frobnicate"], "valid commands: sample, window, present, render, integrate, check");
    let looping = "fn f(x: f32) -> f32 { var s = 0.0; loop { s += 1.0; } return s; }";
    let all = fails(
        1,
        &["sample", "typed", "-p", &format!("f={looping}"), "-n", "100", "--out", "x.npy"],
        "did not finish",
    );
    assert_eq!(all.matches("did not finish").count(), 1, "said once: {all}");
    // An attribute is WGSL, not @FILE.
    let all =
        warpscope(&["integrate", "--expr", "@must_use fn f(x: f32) -> f32 { return x; }", "--range", "0,1"]);
    assert!(!text(&all).contains("reading must_use"), "{}", text(&all));
}

/// Snippets that only a workgroup could run (a barrier, even under a branch), overflowing
/// integer constants, and ranges f32 cannot hold are refused with the reason and where.
#[test]
fn snippets_and_ranges_the_gpu_cannot_honour_are_refused() {
    let out = temp("snippet.npy").display().to_string();
    for (body, needle) in [
        ("if x > 0.5 { workgroupBarrier(); } return x;", "uses a barrier"),
        ("storageBarrier(); return x;", "uses a barrier"),
        ("let a = 2147483647i + 1i; return x + f32(a);", "`2147483647i + 1i` overflows"),
    ] {
        let f = format!("fn f(x: f32) -> f32 {{ {body} }}");
        let all = fails(1, &["sample", "--expr", &f, "--range", "0,1", "-n", "100", "--out", &out], needle);
        assert!(all.contains("line 1, column"), "{all}");
    }
    let x = "fn f(x: f32) -> f32 { return x; }";
    for (range, needle) in [("0,1e-40", "below f32's normal range"), ("-1e39,0", "beyond f32")] {
        fails(1, &["integrate", "--expr", x, "--range", range], needle);
        fails(1, &["check", "--expr", x, "--range", range], needle);
    }
}

/// A density with jumps is tabulated in halves of halves around them: `check` finds it
/// normalised, says where f jumps rather than blaming f, and its samples pass.
#[test]
fn a_density_with_jumps_passes_check_and_the_jumps_are_named() {
    if crate::common::gpu().is_none() {
        return;
    }
    let f = "fn f(x: f32) -> f32 { return x + select(0.0, 1.0, x > 0.3) + select(0.0, 1.0, x > 0.999); }";
    let out = warpscope(&["check", "--expr", f, "--range", "0,1", "-n", "200000"]);
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    assert!(!all.contains("not normalised"), "{all}");
    let jumps: Vec<f64> = all
        .lines()
        .filter(|l| l.starts_with("f jumps"))
        .filter_map(|l| l.split("x = ").nth(1)?.split(':').next()?.parse().ok())
        .collect();
    assert_eq!(jumps.len(), 2, "{all}");
    assert!((jumps[0] - 0.3).abs() < 1e-5 && (jumps[1] - 0.999).abs() < 1e-5, "{jumps:?}");
    // c = 1/2 + 0.7 + 0.001, the steps at the f32 nearest 0.3 and 0.999.
    assert!(all.contains("c = int_a^b f(x) dx = 1.20099"), "{all}");
}

/// Work without a sensible bound is refused or says how long it will take before it
/// starts: a batch of one sample, and 2^40 midpoint nodes (with --json, on stderr).
#[test]
fn long_integrations_are_bounded_or_announced() {
    let all = fails(
        1,
        &["integrate", "--integrand", "quarter-circle", "--samples", "2^32", "--batch", "1"],
        "--batch 1: 4294967296 samples would take 4294967296 dispatches",
    );
    assert!(all.contains("--batch 65536 or more"), "{all}");
    if crate::common::gpu().is_none() {
        return;
    }
    // A run that never says how long fails within 20 s rather than after its hours of work.
    let line = first_stderr_line(
        &[
            "integrate",
            "--integrand",
            "quarter-circle",
            "--estimator",
            "midpoint",
            "--samples",
            "2^40",
            "--json",
        ],
        20,
    );
    assert!(line.starts_with("1099511627776 samples at about") && line.contains("about"), "{line}");
}

/// What a 20000-case fuzz run found: each message names what was typed, where it was typed.
#[test]
fn messages_name_the_value_and_the_line_typed() {
    // A range too wide for any node to see f: the end as typed, not 10000000000.
    fails(1, &["sample", "tabulated", "-p", "b=1e10", "--out", "x.npy"], "[a, b] = [-3, 1e10]");
    // An inverse on a warp that is not typed says which warp it is on.
    let inverse = scene_file(
        "inverse.toml",
        "[warp]\ndistribution = \"exponential\"\ninverse = \"fn inv(u: f32) -> f32 { return u; }\"\n",
    );
    fails(1, &["render", &inverse, "--out", "x.png"], "inverse.toml:3:1: inverse = ");
    fails(1, &["render", &inverse, "--out", "x.png"], "this one is distribution = \"exponential\"");
    // A method's unknown pdf is placed on its pdf's line, not the method's header.
    let method = scene_file(
        "method.toml",
        "[integrate]\nintegrand = \"quarter-circle\"\n\n[[integrate.methods]]\nestimator = \"importance\"\npdf = { distribution = \"lineer\" }\n",
    );
    fails(1, &["integrate", "--scene", &method], "method.toml:6:");
    fails(1, &["integrate", "--scene", &method], "unknown distribution 'lineer'");
}

/// The first line `warpscope ARGS` writes on stderr, waited for `seconds`; the run is then
/// killed (work that never says how long fails here, not after its hours).
fn first_stderr_line(args: &[&str], seconds: u64) -> String {
    use std::io::BufRead;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_warpscope"))
        .args(args)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let stderr = child.stderr.take().unwrap();
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = send.send(std::io::BufReader::new(stderr).lines().next());
    });
    let line = receive.recv_timeout(Duration::from_secs(seconds));
    let _ = child.kill();
    let _ = child.wait();
    line.unwrap_or_else(|_| panic!("{args:?}: no line on stderr within {seconds} s"))
        .expect("a line on stderr")
        .unwrap()
}

/// What the last 2,500 hostile cases found: a timing budget too small to time anything is
/// refused; a file past 1 GB is written only with --force; and long work says how long it
/// will take once its first part has run, sample and render alike.
#[test]
fn tiny_budgets_huge_files_and_long_work_are_refused_or_announced() {
    fails(1, &["bench", "--seconds", "1e-300"], "--seconds must be from 0.01 to 600");
    fails(
        1,
        &["bench", "--accuracy-seconds", "1e-9"],
        "--accuracy-seconds must be 0 (no table) or from 0.01",
    );
    let big = temp("big.npy");
    let all = fails(
        1,
        &["sample", "uniform", "--sampler", "sobol", "-n", "1e9", "--out", big.to_str().unwrap()],
        "add --force",
    );
    assert!(all.contains("would be 4.0 GB (past 1 GB)"), "{all}");
    assert!(!big.exists());
    fails(1, &["sample", "sphere", "-n", "4e7", "--out", "x.csv"], "would be about 1.2 GB");
    if crate::common::gpu().is_none() {
        return;
    }
    // 2^32 directions of the sphere, 51 GB: announced after its first batch, then stopped.
    // (In a folder of its own, removed with the part written before the run was stopped.)
    let folder = temp("huge");
    std::fs::create_dir_all(&folder).unwrap();
    let huge = folder.join("huge.npy");
    let line = first_stderr_line(
        &["sample", "sphere", "-n", "2^32", "--force", "--out", huge.to_str().unwrap()],
        60,
    );
    let _ = std::fs::remove_dir_all(&folder);
    assert!(line.starts_with("writing 4294967296 samples (51.5 GB) to") && line.contains("about"), "{line}");
    // A scene whose integration asks for 2^40 samples says so before its hours of rendering.
    let scene = scene_file(
        "long.toml",
        "title = \"long\"\nn = 1000\n[warp]\ndistribution = \"uniform\"\n[integrate]\nintegrand = \"quarter-circle\"\nsamples = 1099511627776\nseeds = 1\n[[integrate.methods]]\nestimator = \"uniform\"\n",
    );
    let line = first_stderr_line(&["render", &scene, "--out", temp("long.png").to_str().unwrap()], 60);
    assert!(
        line.starts_with("rendering long: ") && line.contains("1099511628776 samples done, about"),
        "{line}"
    );
}
