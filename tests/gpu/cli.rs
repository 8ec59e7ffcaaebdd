//! The command line as a user runs it: exports load back, bad input gets a clear message
//! and a non-zero exit, never a panic.

use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    crate::common::temp("cli", name)
}
use crate::common::{text, warpscope};
use std::process::Command;

/// Fails with exit code 1 (not a panic's 101) and a message containing `needle`.
fn fails_with(args: &[&str], needle: &str) {
    let out = warpscope(args);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(1), "{args:?} should fail cleanly:\n{all}");
    assert!(!all.contains("panicked"), "{args:?} panicked:\n{all}");
    assert!(all.contains(needle), "{args:?}: expected '{needle}' in:\n{all}");
}

#[test]
fn bad_distributions_and_parameters_are_explained() {
    fails_with(&["sample", "gamma", "--out", "x.npy"], "valid distributions: uniform, exponential");
    fails_with(&["sample", "exponential", "-p", "lambda=0", "--out", "x.npy"], "must be > 0");
    fails_with(&["sample", "exponential", "-p", "lambda=nan", "--out", "x.npy"], "finite");
    fails_with(&["sample", "exponential", "-p", "rate=2", "--out", "x.npy"], "its parameters: lambda");
    fails_with(&["sample", "linear", "-p", "a=4", "-p", "b=2", "--out", "x.npy"], "needs a < b");
    fails_with(&["sample", "discrete", "-p", "weights=1,-2,3", "--out", "x.npy"], "entry 1 is -2");
    fails_with(&["sample", "discrete", "-p", "weights=0,0", "--out", "x.npy"], "all zero");
    fails_with(&["sample", "uniform", "--out", "x.txt"], "name it .npy or .csv");
    fails_with(&["sample", "uniform", "--sampler", "grid", "-n", "1e10", "--out", "x.npy"], "32-bit");
    let out = warpscope(&["sample", "uniform", "-n", "lots", "--out", "x.npy"]);
    assert_eq!(out.status.code(), Some(2), "clap rejects the count: {}", text(&out));
}

#[test]
fn malformed_scene_files_report_file_line_column() {
    let path = temp("broken.toml");
    std::fs::write(
        &path,
        "title = \"t\"\nn = 100\n[warp]\ndistribution = \"exponential\"\nlambda = \"fast\"\n",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    fails_with(&["render", p, "--out", "x.png"], &format!("{p}:5:1:"));
    std::fs::write(&path, "title = \"t\"\nn = 100\nwarp = [\n").unwrap();
    fails_with(&["render", p, "--out", "x.png"], &format!("{p}:"));
    std::fs::write(&path, "title = \"t\"\nviews = [\"pie\"]\n[warp]\ndistribution = \"uniform\"\n").unwrap();
    fails_with(&["render", p, "--out", "x.png"], &format!("{p}:2:"));
    fails_with(&["render", "no-such-scene", "--out", "x.png"], "built-in scenes: exponential");
    fails_with(&["render", "/nonexistent/scene.toml", "--out", "x.png"], "cannot read scene");
}

#[test]
fn unwritable_outputs_are_reported() {
    if crate::common::gpu().is_none() {
        return;
    }
    fails_with(
        &["sample", "uniform", "-n", "10", "--out", "/nonexistent/dir/x.npy"],
        "cannot write /nonexistent/dir/x.npy",
    );
    fails_with(
        &["render", "exponential", "--out", "/nonexistent/dir/x.png"],
        "cannot write /nonexistent/dir/x.png",
    );
    fails_with(&["render", "exponential", "--out", "x.png", "--width", "10"], "from 64 to 8192");
}

#[test]
fn npy_export_loads_back_with_the_right_shape_and_values() {
    if crate::common::gpu().is_none() {
        return;
    }
    let path = temp("exp.npy");
    let out = warpscope(&[
        "sample",
        "exponential",
        "--param",
        "lambda=2",
        "--n",
        "1000",
        "--seed",
        "7",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let bytes = std::fs::read(&path).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).expect("a valid .npy");
    assert_eq!(npy.shape(), &[1000]);
    let values: Vec<f32> = npy.into_vec().expect("float32");
    for (i, x) in values.iter().enumerate() {
        let u = warpscope::sampling::rng::rng_xi(i as u64, 0, 7);
        let want = -(1.0 - u as f64).ln() / 2.0;
        assert!((*x as f64 - want).abs() <= 1e-6 * want.max(1.0), "sample {i}: {x} vs {want}");
    }

    let path = temp("dirs.npy");
    let out = warpscope(&[
        "sample",
        "--scene",
        "assets/scenes/cosine-hemisphere.toml",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let bytes = std::fs::read(&path).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    assert_eq!(npy.shape(), &[20000, 3]);
    let values: Vec<f32> = npy.into_vec().unwrap();
    for w in values.chunks(3) {
        let norm = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
        assert!((norm - 1.0).abs() < 1e-5 && w[2] >= 0.0, "{w:?}");
    }
}

#[test]
fn csv_export_has_a_header_and_n_rows() {
    if crate::common::gpu().is_none() {
        return;
    }
    let path = temp("lin.csv");
    let out = warpscope(&[
        "sample",
        "linear",
        "--param",
        "a=2",
        "--param",
        "b=4",
        "--n",
        "5000",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let csv = std::fs::read_to_string(&path).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("x"));
    let values: Vec<f64> = lines.map(|l| l.parse().expect("a number per row")).collect();
    assert_eq!(values.len(), 5000);
    assert!(values.iter().all(|x| (2.0..=4.0).contains(x)));
}

#[test]
fn list_names_every_distribution_sampler_and_scene() {
    let out = warpscope(&["list"]);
    assert!(out.status.success());
    let all = text(&out);
    for (name, _, _) in warpscope::warp::distribution_specs() {
        assert!(all.contains(name), "{name} missing");
    }
    for s in warpscope::sampling::Sampler::ALL {
        assert!(all.contains(s.name()), "{} missing", s.name());
    }
    for (name, _) in warpscope::scene::BUILTIN_SCENES {
        assert!(all.contains(name), "{name} missing");
    }
}

#[test]
fn check_passes_and_prints_a_row_per_warp() {
    if crate::common::gpu().is_none() {
        return;
    }
    // The whole suite runs once, in statistics.rs, which checks each row's text too; here
    // the command runs the cases of the distributions it is given.
    let out = warpscope(&["check", "-n", "200000", "exponential", "linear", "discrete"]);
    let all = text(&out);
    assert!(out.status.success(), "{all}");
    let cases = warpscope::check::default_cases();
    let picked = |c: &&warpscope::check::Case| ["exponential", "linear", "discrete"].contains(&c.warp.name());
    for case in cases.iter().filter(picked) {
        let row = all
            .lines()
            .find(|l| l.starts_with(&case.label))
            .unwrap_or_else(|| panic!("{}: {all}", case.label));
        let verdict = if case.must_fail { "REJECTED as it must" } else { " PASS" };
        assert!(row.contains(verdict), "{row}");
    }
    assert_eq!(
        all.lines().filter(|l| l.contains(" PASS") || l.contains("REJECTED")).count(),
        cases.iter().filter(picked).count()
    );
    assert!(
        all.contains(&format!("all {} warps behave as required", cases.iter().filter(picked).count())),
        "{all}"
    );
    let out = warpscope(&["check", "gamma"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out).contains("check has no case for 'gamma': it checks uniform, exponential"),
        "{}",
        text(&out)
    );
}

#[test]
fn render_writes_a_png_and_the_default_command_renders_the_default_scene() {
    if crate::common::gpu().is_none() {
        return;
    }
    let path = temp("exponential.png");
    let out = warpscope(&[
        "render",
        "assets/scenes/exponential.toml",
        "--out",
        path.to_str().unwrap(),
        "--width",
        "800",
        "--height",
        "450",
    ]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(std::fs::read(&path).unwrap().starts_with(b"\x89PNG"));

    // The bare command, where there is no display, renders the default scene: the lecture's
    // exponential warp with its own parameters, the same picture `render exponential`
    // draws at the same size, pixel for pixel.
    let dir = temp("default");
    std::fs::create_dir_all(&dir).unwrap();
    let mut bare = Command::new(env!("CARGO_BIN_EXE_warpscope"));
    bare.current_dir(&dir)
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    let out = crate::common::run_within(bare, crate::common::DEADLINE);
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("warpscope-default.png"));
    let default = dir.join("warpscope-default.png");
    let (meta, pixels) = png_text_and_pixels(&default);
    let scene = warpscope::scene::Scene::builtin(warpscope::scene::DEFAULT_SCENE).unwrap();
    assert_eq!(warpscope::scene::DEFAULT_SCENE, "exponential");
    for (key, value) in [
        ("warpscope:scene", "exponential".to_string()),
        ("warpscope:warp", scene.warp.describe()),
        ("warpscope:n", scene.n.to_string()),
        ("warpscope:seed", scene.seed.to_string()),
        ("warpscope:sampler", scene.sampler.name().to_string()),
        ("Title", scene.title.clone()),
    ] {
        assert_eq!(meta.get(key), Some(&value), "{key} in {}: {meta:?}", default.display());
    }
    assert!(scene.warp.describe().contains("lambda"), "{}", scene.warp.describe());
    let named = temp("named-exponential.png");
    let out = warpscope(&["render", "exponential", "--out", named.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let (_, rendered) = png_text_and_pixels(&named);
    assert_eq!(rendered.0, pixels.0, "the default figure is not 1600 x 900 as render's default");
    assert!(rendered.1 == pixels.1, "the default figure is not `render exponential`'s");
}

/// A PNG's text chunks by keyword, and its size and pixels.
type PngFile = (std::collections::HashMap<String, String>, ((u32, u32), Vec<u8>));

/// A PNG's text chunks (tEXt and iTXt) by keyword, and its size and RGBA pixels.
fn png_text_and_pixels(path: &std::path::Path) -> PngFile {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file)).read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let frame = reader.next_frame(&mut buf).expect("a frame");
    buf.truncate(frame.buffer_size());
    let info = reader.info();
    let mut text: std::collections::HashMap<String, String> =
        info.uncompressed_latin1_text.iter().map(|t| (t.keyword.clone(), t.text.clone())).collect();
    for t in &info.utf8_text {
        text.insert(t.keyword.clone(), t.get_text().unwrap_or_default());
    }
    (text, ((frame.width, frame.height), buf))
}

const GAUSSIAN: &str = "fn f(x: f32) -> f32 { return exp(-x * x); }";
const TWO_X: &str = "fn f(x: f32) -> f32 { return 2.0 * x; }";

#[test]
fn typed_functions_from_the_command_line() {
    // Errors in the snippet come before any GPU work: line, column, the offending text.
    fails_with(
        &["sample", "--expr", "fn f(x: f32) -> f32 { return x +; }", "--range", "0,1", "--out", "x.npy"],
        "line 1, column",
    );
    fails_with(&["sample", "--expr", GAUSSIAN, "--out", "x.npy"], "--range");
    let usage = warpscope(&["sample", "--expr", GAUSSIAN, "--range", "3", "--out", "x.npy"]);
    assert_eq!(usage.status.code(), Some(2), "a usage error: {}", text(&usage));
    assert!(text(&usage).contains("write the range as A,B"));
    fails_with(
        &["integrate", "--expr", "fn g(x: f32) -> f32 { return x; }", "--range", "0,1"],
        "it must define `fn f(x: f32) -> f32`",
    );
    if crate::common::gpu().is_none() {
        return;
    }
    fails_with(&["sample", "--expr", GAUSSIAN, "--range", "1,-1", "--out", "x.npy"], "empty");
    fails_with(
        &["sample", "--expr", "fn f(x: f32) -> f32 { return x; }", "--range", "-1,1", "--out", "x.npy"],
        "negative",
    );

    let out = temp("gaussian.npy");
    let run = warpscope(&[
        "sample",
        "--expr",
        GAUSSIAN,
        "--range",
        "-3,3",
        "-n",
        "100000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", text(&run));
    let bytes = std::fs::read(&out).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    assert_eq!(npy.shape(), &[100000]);
    let xs: Vec<f32> = npy.into_vec().unwrap();
    let mean = xs.iter().map(|&x| x as f64).sum::<f64>() / xs.len() as f64;
    let var = xs.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / xs.len() as f64;
    // exp(-x^2) is a normal with variance 1/2; cut at +-3 (4.2 sigma) it loses almost nothing.
    assert!(mean.abs() < 0.01 && (var - 0.5).abs() < 0.01, "mean {mean}, variance {var}");

    let inverse = "fn inv(u: f32) -> f32 { return 2.0 * sqrt(3.0 * u + 1.0); }";
    let right = warpscope(&["check", "--expr", TWO_X, "--range", "2,4", "--inverse", inverse]);
    assert!(right.status.success(), "{}", text(&right));
    assert!(text(&right).contains("inverse: correct"));
    let figure = temp("inverse.png");
    let wrong = warpscope(&[
        "check",
        "--expr",
        TWO_X,
        "--range",
        "2,4",
        "--inverse",
        "fn inv(u: f32) -> f32 { return sqrt(u); }",
        "--figure",
        figure.to_str().unwrap(),
    ]);
    assert_eq!(wrong.status.code(), Some(1), "{}", text(&wrong));
    assert!(text(&wrong).contains("not normalised"), "{}", text(&wrong));
    assert!(std::fs::metadata(&figure).unwrap().len() > 10_000);

    let json = warpscope(&[
        "integrate",
        "--expr",
        "fn f(x: f32) -> f32 { return sin(x) * sin(x); }",
        "--range",
        "0,pi",
        "--estimator",
        "importance",
        "--pdf",
        "linear",
        "--samples",
        "1e6",
        "--json",
    ]);
    assert!(json.status.success(), "{}", text(&json));
    let r: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let (estimate, se) = (r["estimate"].as_f64().unwrap(), r["standard_error"].as_f64().unwrap());
    let half_pi = std::f64::consts::FRAC_PI_2;
    assert!((estimate - half_pi).abs() < 4.0 * se, "{estimate} +- {se}");
    assert!(
        r["method"].as_str().unwrap().contains("linear(a=0, b=3.14159"),
        "the pdf takes the integrand's range"
    );
}

/// `bench --tables samplers --json` measures that table only: every sampler on every
/// workload, the independent sampler's ratio 1, every rate positive and finite.
#[test]
fn bench_measures_the_samplers_table_alone() {
    if crate::common::gpu().is_none() {
        return;
    }
    let out = warpscope(&["bench", "--tables", "samplers", "--seconds", "0.01", "--json"]);
    assert!(out.status.success(), "{}", text(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("bench prints JSON");
    for other in ["warps", "integration", "time_to_accuracy"] {
        assert_eq!(json[other].as_array().map(Vec::len), Some(0), "{other} was measured");
    }
    let rows = json["samplers"].as_array().expect("samplers rows");
    let samplers = warpscope::sampling::Sampler::ALL;
    let workloads = warpscope::bench::SAMPLER_WARPS.len() + 1;
    assert_eq!(rows.len(), workloads * samplers.len());
    for (row, sampler) in rows.iter().zip(samplers.iter().cycle()) {
        assert_eq!(row["sampler"], sampler.name(), "{row}");
        let rate = row["samples_per_s"].as_f64().unwrap();
        assert!(rate.is_finite() && rate > 0.0, "{row}");
        if sampler.is_independent() {
            assert_eq!(row["ratio_to_independent"].as_f64(), Some(1.0), "{row}");
        }
    }
}
