//! A fuzzer of everything a user types: scene files (the built-in scenes mutated: numbers
//! at the f32/f64/u32/u64 edges, NaN and infinities, wrong types, unknown keys,
//! truncation, invalid UTF-8, deep nesting, huge arrays, hostile typed snippets), decks,
//! `-p` parameter lists, WGSL snippets and whole command lines, all run in this process.
//!
//! Invariants: no panic; no case beyond [`CASE_SECONDS`]; resident memory below
//! [`MAX_RESIDENT_BYTES`]; every error names its input (a scene error its file, a command
//! line error one of its arguments); exit 0 never writes a non-finite sample, and a warp
//! that validates samples finite values. CI runs [`CI_CASES`] cases of each kind from a
//! fixed seed; `cargo test --release -- --ignored fuzz` runs 10^5.

mod common;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::time::Instant;
use warpscope::cli::{Outcome, execute};
use warpscope::scene::{BUILTIN_SCENES, Scene};
use warpscope::warp::{Warp, warps};

const CI_CASES: u32 = 2000;
const LONG_CASES: u32 = 100_000;
const CASE_SECONDS: f64 = 20.0;
const MAX_RESIDENT_BYTES: u64 = 4 << 30;

/// Values at the edges of what each type holds, and of the wrong type.
const EDGES: &[&str] = &[
    "0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "2",
    "64",
    "1e-45",
    "1.4e-45",
    "1e-39",
    "1.2e-38",
    "3.4e38",
    "3.5e38",
    "1e39",
    "1e308",
    "-1e308",
    "1.8e308",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "4294967295",
    "4294967296",
    "16777216",
    "16777217",
    "9223372036854775807",
    "18446744073709551616",
    "1e10",
    "-1e30",
    "\"text\"",
    "\"\"",
    "true",
    "[]",
    "[1, 2]",
    "[0.0, 0.0]",
    "{}",
    "{ distribution = \"uniform\" }",
];

/// Counts at their edges, kept to work this process finishes in a moment: the valid
/// ones small (2^32 samples and more are tests/gpu/hostile.rs's, each once), the rest invalid.
const COUNT_EDGES: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "-1",
    "65",
    "1000",
    "2^16",
    "65537",
    "1e5",
    "0.5",
    "1e-45",
    "nan",
    "inf",
    "text",
    "2^64",
    "18446744073709551616",
    "1e30",
    "",
];

/// Flags whose value is a count of samples, replicates or a batch.
const COUNT_FLAGS: &[&str] = &["-n", "--samples", "--batch", "--replicates", "--dim"];

/// WGSL bodies a hostile user might type.
const SNIPPETS: &[&str] = &[
    "fn f(x: f32) -> f32 { return 1.0 + x * x; }",
    "fn f(x: f32) -> f32 { var a: array<f32, 16777216>; a[0] = x; return a[0]; }",
    "fn f(x: f32) -> f32 { var a: array<f32, 1048576>; a[0] = x; return 1.0; }",
    "var<private> p: array<vec4<f32>, 100000>;\nfn f(x: f32) -> f32 { return 1.0; }",
    "fn f(x: f32) -> f32 { var s = 0.0; loop { s += 1.0; } return s; }",
    "fn f(x: f32) -> f32 { var s = 0.0; for (var i = 0; i < 100000000; i++) { s += x; } return abs(s); }",
    "fn f(x: f32) -> f32 { return f(x); }",
    "fn g(x: f32) -> f32 { return f(x); }\nfn f(x: f32) -> f32 { return g(x); }",
    "@group(0) @binding(0) var<storage, read_write> b: array<f32>;\nfn f(x: f32) -> f32 { return 1.0; }",
    "@compute @workgroup_size(1) fn main() {}\nfn f(x: f32) -> f32 { return 1.0; }",
    "var<workgroup> w: array<f32, 64>;\nfn f(x: f32) -> f32 { return 1.0; }",
    "fn f(x: f32) -> f32 { return 1.0 / x; }",
    "fn f(x: f32) -> f32 { return -1.0; }",
    "fn f(x: f32) -> f32 { return sqrt(-x); }",
    "fn f(x: f32) -> f32 { return exp(1000.0 * x); }",
    "fn f(x: f32) -> f32 { return 0.0; }",
    "fn f(x: i32) -> f32 { return 1.0; }",
    "fn inv(u: f32) -> f32 { return u; }",
    "fn f(x: f32) -> f32 { return x",
    "fn f(x: f32) -> f32 { return 1.0; } // \u{0}\u{7f}\u{202e}",
    "@must_use fn f(x: f32) -> f32 { return 1.0 + x; }",
];

/// Cases to run: `cases`, or WARPSCOPE_FUZZ_CASES when set (a quick look).
fn cases(cases: u32) -> u32 {
    std::env::var("WARPSCOPE_FUZZ_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(cases)
}

fn runner(cases: u32, salt: u8) -> TestRunner {
    let config = Config { cases: self::cases(cases), failure_persistence: None, ..Config::default() };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[salt; 32]))
}

/// The most resident memory this process has held since it started (VmHWM, the peak
/// the kernel keeps), so a case that blew memory up and gave it back is still seen.
fn peak_resident_bytes() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok());
    kib.expect("/proc/self/status has VmHWM") * 1024
}

/// The case running now and when it must be done, watched by one thread for the whole
/// run: a case that hangs past its deadline ends the test process by its name, rather
/// than stalling CI until a timeout with no word of which case it was.
static RUNNING: std::sync::Mutex<Option<(String, Instant)>> = std::sync::Mutex::new(None);

fn watchdog() {
    static STARTED: std::sync::Once = std::sync::Once::new();
    STARTED.call_once(|| {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(100));
                let overdue = RUNNING.lock().ok().and_then(|r| {
                    r.as_ref()
                        .filter(|(_, start)| start.elapsed().as_secs_f64() > CASE_SECONDS)
                        .map(|r| r.0.clone())
                });
                if let Some(label) = overdue {
                    // Past the test harness's capture, which the exit would discard.
                    use std::io::Write;
                    let _ =
                        writeln!(std::io::stderr(), "\nFUZZ CASE HUNG: {label} ran past {CASE_SECONDS} s");
                    std::process::exit(101);
                }
            }
        });
    });
}

/// Runs `case` under the invariants every kind shares: no panic, bounded time (enforced
/// while it runs) and bounded peak memory.
fn bounded<T>(label: &str, case: impl FnOnce() -> T) -> T {
    watchdog();
    let start = Instant::now();
    *RUNNING.lock().unwrap() = Some((label.to_string(), start));
    let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(case));
    *RUNNING.lock().unwrap() = None;
    let out = out.unwrap_or_else(|_| panic!("{label}: panicked"));
    let seconds = start.elapsed().as_secs_f64();
    assert!(seconds < CASE_SECONDS, "{label}: took {seconds:.1} s");
    if seconds > 1.0 {
        eprintln!("slow case ({seconds:.1} s): {label}");
    }
    let peak = peak_resident_bytes();
    assert!(peak < MAX_RESIDENT_BYTES, "{label}: peak resident memory {} MiB", peak >> 20);
    out
}

/// A scene file's text mutated once or a few times.
#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the k-th number in the text with an edge value.
    Number(usize, &'static str),
    /// Replace the value of the k-th `key = value` line.
    Value(usize, &'static str),
    /// Add an unknown key at the top or in a section.
    UnknownKey(usize),
    /// Cut the text at a fraction of its length.
    Truncate(f64),
    /// Nest arrays this deep.
    Nest(usize),
    /// A discrete warp with this many weights.
    Wide(usize),
    /// The first typed f (or a new typed warp) becomes a hostile snippet.
    Snippet(usize),
    /// Insert a byte that is not UTF-8.
    BadByte(f64),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let edge = proptest::sample::select(EDGES);
    prop_oneof![
        4 => (0..40usize, edge.clone()).prop_map(|(k, e)| Mutation::Number(k, e)),
        4 => (0..30usize, edge).prop_map(|(k, e)| Mutation::Value(k, e)),
        1 => (0..8usize).prop_map(Mutation::UnknownKey),
        1 => (0.0..1.0f64).prop_map(Mutation::Truncate),
        1 => prop_oneof![Just(1usize), Just(64), Just(100_000)].prop_map(Mutation::Nest),
        1 => prop_oneof![Just(0usize), Just(65536), Just(65537), Just(1_000_000)].prop_map(Mutation::Wide),
        1 => (0..SNIPPETS.len()).prop_map(Mutation::Snippet),
        1 => (0.0..1.0f64).prop_map(Mutation::BadByte),
    ]
}

/// Where a mutation sits and what it wrote: an error about it must say the line (as
/// `file:line:column`) or one of these words verbatim.
#[derive(Clone, Debug, Default)]
struct Locus {
    /// 1-based line of the text the mutation changed.
    line: usize,
    /// The line of the key whose value holds it, where that is another (a multi-line
    /// string such as a typed f).
    key_line: Option<usize>,
    /// A cut file: what is missing may be missed anywhere, so any `file:line:column` names it.
    anywhere: bool,
    /// The key it changed, the value it wrote.
    words: Vec<String>,
}

/// The 1-based line of byte `at` in `text`.
fn line_of(text: &[u8], at: usize) -> usize {
    1 + text[..at.min(text.len())].iter().filter(|b| **b == b'\n').count()
}

/// The key of a `key = value` line.
fn key_of(line: &str) -> String {
    line.split('=').next().unwrap_or_default().trim().to_string()
}

/// The last line at or above 1-based `line` that starts with `key =`: the key whose value
/// holds that line, and its line.
fn key_above(lines: &[&str], line: usize) -> Option<(usize, String)> {
    (1..=line.min(lines.len())).rev().find_map(|l| {
        let (key, _) = lines[l - 1].split_once('=')?;
        let key = key.trim();
        let bare = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c));
        bare.then(|| (l, key.to_string()))
    })
}

/// `text` mutated by `m`, and where.
fn apply(text: &str, m: &Mutation) -> (Vec<u8>, Locus) {
    let lines: Vec<&str> = text.lines().collect();
    match m {
        Mutation::Number(k, edge) => {
            let mut spans = Vec::new();
            let b = text.as_bytes();
            let mut i = 0;
            while i < b.len() {
                if b[i].is_ascii_digit()
                    && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'))
                {
                    let start = i;
                    while i < b.len()
                        && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e' || b[i] == b'-')
                    {
                        i += 1;
                    }
                    spans.push((start, i));
                }
                i += 1;
            }
            match spans.get(k % spans.len().max(1)) {
                Some(&(s, e)) => {
                    let line = line_of(b, s);
                    let (key_line, key) = key_above(&lines, line).unzip();
                    let words = vec![key.unwrap_or_default(), edge.to_string()];
                    let locus =
                        Locus { line, key_line: key_line.filter(|l| *l != line), anywhere: false, words };
                    (format!("{}{edge}{}", &text[..s], &text[e..]).into_bytes(), locus)
                }
                None => (text.as_bytes().to_vec(), Locus::default()),
            }
        }
        Mutation::Value(k, edge) => {
            let keyed: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].contains(" = ")).collect();
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            let mut locus = Locus::default();
            if let Some(&i) = keyed.get(k % keyed.len().max(1)) {
                let key = lines[i].split(" = ").next().unwrap_or_default();
                out[i] = format!("{key} = {edge}");
                locus = Locus {
                    line: i + 1,
                    key_line: None,
                    anywhere: false,
                    words: vec![key.trim().to_string(), edge.to_string()],
                };
            }
            (out.join("\n").into_bytes(), locus)
        }
        Mutation::UnknownKey(k) => {
            let mut lines: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            let at = k % (lines.len() + 1);
            lines.insert(at, "frobnicate = 1".into());
            (
                lines.join("\n").into_bytes(),
                Locus { line: at + 1, key_line: None, anywhere: false, words: vec!["frobnicate".into()] },
            )
        }
        Mutation::Truncate(f) => {
            let mut cut = (text.len() as f64 * f) as usize;
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            let line = line_of(text.as_bytes(), cut);
            let key = key_of(lines.get(line - 1).copied().unwrap_or_default());
            (
                text.as_bytes()[..cut].to_vec(),
                Locus { line, key_line: None, anywhere: true, words: vec![key] },
            )
        }
        Mutation::Nest(depth) => {
            let text = format!("{text}\n");
            let line = line_of(text.as_bytes(), text.len());
            let text = format!("{text}nested = {}1{}\n", "[".repeat(*depth), "]".repeat(*depth));
            (text.into_bytes(), Locus { line, key_line: None, anywhere: false, words: vec!["nested".into()] })
        }
        Mutation::Wide(count) => {
            let weights = vec!["1"; *count].join(",");
            let text = format!(
                "title = \"wide\"\nn = 100\n[warp]\ndistribution = \"discrete\"\nweights = [{weights}]\n"
            );
            // A million weights pass the size limit: the file as a whole is at fault.
            (
                text.into_bytes(),
                Locus {
                    line: 5,
                    key_line: None,
                    anywhere: false,
                    words: vec!["weights".into(), "larger than".into()],
                },
            )
        }
        Mutation::Snippet(k) => {
            let snippet = SNIPPETS[*k].replace('\\', "\\\\").replace('"', "\\\"").replace('\n', "\\n");
            let text = format!(
                "title = \"typed\"\nn = 1000\n[warp]\ndistribution = \"typed\"\nrange = [0.0, 1.0]\nf = \"{snippet}\"\n"
            );
            (text.into_bytes(), Locus { line: 6, key_line: None, anywhere: false, words: Vec::new() })
        }
        Mutation::BadByte(f) => {
            let mut bytes = text.as_bytes().to_vec();
            let at = ((bytes.len() as f64 * f) as usize).min(bytes.len());
            bytes.insert(at, 0xff);
            let line = line_of(&bytes, at);
            (bytes, Locus { line, key_line: None, anywhere: false, words: Vec::new() })
        }
    }
}

/// Whether `message` names `word` as a word: not inside a longer name or number. A word of
/// one or two characters (`a`, `n`, `1`, `[]`) is named only where the message quotes it
/// (`'a'`, `"a"`, `` `a` ``) or gives it as a key (`a =`): "a" as an article, or a 1 in
/// another number's place, is not the value the mutation wrote.
fn names_word(message: &str, word: &str) -> bool {
    let word = word.trim_matches('"');
    if word.is_empty() {
        return false;
    }
    let part = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.');
    let short = word.chars().count() <= 2;
    let quote = |c: Option<char>| c.is_some_and(|c| matches!(c, '\'' | '"' | '`'));
    message.match_indices(word).any(|(i, _)| {
        let (before, after) = (&message[..i], &message[i + word.len()..]);
        let (left, right) = (before.chars().next_back(), after.chars().next());
        if part(left) || part(right) {
            return false;
        }
        !short || (quote(left) && quote(right)) || after.starts_with(" =") || after.starts_with('=')
    })
}

/// Whether a scene error names one of the places its mutations touched: a line, as
/// `path:line:` or `at line L,` (a line either side too: a cut or a bad byte is
/// reported where the parser stopped, and a later mutation may join or split lines), a key
/// or value the mutation wrote, or for a cut file any place in it.
fn names_a_locus(message: &str, path: &str, loci: &[Locus]) -> bool {
    let located = message
        .strip_prefix(path)
        .and_then(|m| m.strip_prefix(':'))
        .is_some_and(|m| m.split(':').take(2).all(|n| n.parse::<usize>().is_ok()));
    loci.iter().any(|l| {
        (l.anywhere && located)
            || [l.line.saturating_sub(1), l.line, l.line + 1].iter().chain(&l.key_line).any(|line| {
                message.contains(&format!("{path}:{line}:")) || message.contains(&format!("at line {line},"))
            })
            || l.words.iter().any(|w| names_word(message, w))
    })
}

/// A scene that parses is one the GPU can compute: its warp samples finite values.
fn check_valid_scene(label: &str, scene: &Scene) {
    assert!(scene.n >= 1 && scene.n <= warpscope::scene::MAX_SCENE_SAMPLES, "{label}: n = {}", scene.n);
    let warp = &scene.warp;
    let table = warp.table().unwrap_or_default();
    for k in 0..=64u32 {
        let u = (k as f32 / 64.0).min(warpscope::sampling::rng::ONE_MINUS_EPSILON).max(2f32.powi(-24));
        let s = warps::sample(warp, &table, [u, 0.5, 0.25]);
        assert!(s[..warp.dims() as usize].iter().all(|x| x.is_finite()), "{label}: sample {s:?} at xi = {u}");
    }
}

/// Every tenth valid scene also samples on the GPU: what it draws is finite there too.
fn check_on_gpu(label: &str, gpu: &warpscope::gpu::Gpu, scene: &Scene) {
    let pipeline = warpscope::gpu::sampling::SamplePipeline::new(
        gpu,
        warpscope::gpu::sampling::SampleKernel::full(&scene.warp, scene.sampler),
    )
    .unwrap_or_else(|e| panic!("{label}: a valid scene's pipeline fails: {e}"));
    let n = scene.n.min(4096) as u32;
    let batch = warpscope::gpu::sampling::Batch { first: 0, count: n, total: n as u64, seed: scene.seed };
    let samples = pipeline.generate(gpu, batch).unwrap_or_else(|e| panic!("{label}: sampling fails: {e}"));
    let dims = scene.warp.dims() as usize;
    assert!(
        samples.iter().all(|s| s[..dims].iter().all(|x| x.is_finite())),
        "{label}: a non-finite GPU sample"
    );
}

fn fuzz_scenes(cases: u32) {
    let gpu = common::gpu().expect("the scene fuzzer samples valid scenes on the GPU");
    let strategy = (0..BUILTIN_SCENES.len(), proptest::collection::vec(mutation(), 1..3));
    let dir = std::env::temp_dir().join(format!("warpscope-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let outcomes = std::cell::Cell::new([0usize; 2]);
    runner(cases, 1)
        .run(&strategy, |(base, mutations)| {
            let (name, text) = BUILTIN_SCENES[base];
            let mut bytes = text.as_bytes().to_vec();
            let mut loci: Vec<Locus> = Vec::new();
            for m in &mutations {
                let (mutated, locus) = apply(&String::from_utf8_lossy(&bytes), m);
                bytes = mutated;
                // A line inserted moves the earlier mutations below it down.
                if let Mutation::UnknownKey(_) = m {
                    for l in loci.iter_mut() {
                        l.line += usize::from(l.line >= locus.line);
                        l.key_line = l.key_line.map(|k| k + usize::from(k >= locus.line));
                    }
                }
                loci.push(locus);
            }
            let path = dir.join(format!("{name}.toml"));
            std::fs::write(&path, &bytes).unwrap();
            let label = format!("scene {name} {mutations:?}");
            let loaded =
                bounded(&label, || Scene::load(&path.display().to_string()).and_then(|s| s.realised(gpu)));
            match loaded {
                Ok(scene) => {
                    outcomes.set([outcomes.get()[0] + 1, outcomes.get()[1]]);
                    check_valid_scene(&label, &scene);
                    if outcomes.get()[0] % 10 == 0 {
                        bounded(&label, || check_on_gpu(&label, gpu, &scene));
                    }
                }
                Err(e) => {
                    outcomes.set([outcomes.get()[0], outcomes.get()[1] + 1]);
                    let message = e.to_string();
                    let file = path.display().to_string();
                    assert!(message.contains(&file), "{label}: '{message}' names no file");
                    assert!(
                        names_a_locus(&message, &file, &loci),
                        "{label}: '{message}' names neither the line nor the key nor the value mutated ({loci:?})"
                    );
                }
            }
            Ok(())
        })
        .unwrap();
    let outcomes = outcomes.get();
    eprintln!("scenes: {} valid, {} refused", outcomes[0], outcomes[1]);
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "the mutations reach both outcomes: {outcomes:?}");
}

fn param_list() -> impl Strategy<Value = (String, Vec<String>)> {
    let names = [
        "a",
        "b",
        "lambda",
        "normalized",
        "weights",
        "first",
        "function",
        "bins",
        "x",
        "y",
        "x.a",
        "x.b",
        "y.lambda",
        "x.lambda",
        "lambda.x",
        "range",
        "q",
        "",
    ];
    let distribution = proptest::sample::select(vec![
        "uniform",
        "exponential",
        "linear",
        "cosine",
        "discrete",
        "tabulated",
        "product",
        "sphere",
        "disk-polar",
        "gamma",
    ]);
    let pair = (proptest::sample::select(names.to_vec()), proptest::sample::select(EDGES), any::<bool>())
        .prop_map(|(n, v, eq)| if eq { format!("{n}={}", v.trim_matches('"')) } else { n.to_string() });
    (distribution.prop_map(String::from), proptest::collection::vec(pair, 0..4))
}

fn fuzz_params(cases: u32) {
    let valid = std::cell::Cell::new(0);
    runner(cases, 2)
        .run(&param_list(), |(distribution, pairs)| {
            let label = format!("-p {distribution} {pairs:?}");
            match bounded(&label, || Warp::from_cli(&distribution, &pairs)) {
                Ok(warp) => {
                    valid.set(valid.get() + 1);
                    let scene = Scene::builtin("exponential").map(|mut s| {
                        s.warp = warp;
                        s
                    });
                    check_valid_scene(&label, &scene.unwrap());
                }
                Err(e) => {
                    let message = e.to_string();
                    // The parameter at fault, quoted, or its value (every message names the
                    // distribution, so that alone names nothing).
                    let named = message.contains(&format!("'{distribution}'"))
                        || pairs.iter().any(|p| {
                            let (key, value) = p.split_once('=').unwrap_or((p, ""));
                            message.contains(&format!("'{key}'"))
                                || message.contains(&format!("'{p}'"))
                                || (value.len() > 1 && names_word(&message, value))
                        });
                    assert!(named, "{label}: '{message}' quotes neither the distribution nor a parameter");
                }
            }
            Ok(())
        })
        .unwrap();
    assert!(valid.get() > 0);
}

fn fuzz_snippets(cases: u32) {
    use warpscope::snippet::{Role, Snippet};
    let strategy = (0..SNIPPETS.len(), 0..3usize, 0.0..1.0f64);
    runner(cases, 3)
        .run(&strategy, |(k, role, cut)| {
            let role = [Role::Density, Role::Integrand, Role::Inverse][role];
            let full = SNIPPETS[k];
            let mut at = if cut < 0.8 { full.len() } else { (full.len() as f64 * cut) as usize };
            while !full.is_char_boundary(at) {
                at -= 1;
            }
            let text = &full[..at];
            let label = format!("snippet {role:?} {text:?}");
            if let Err(e) = bounded(&label, || Snippet::new(role, text)) {
                // Every error is placed in the snippet: its line and column, said in the
                // message, within the text (none of these is empty or over the size limit,
                // the two errors about the whole text).
                let message = e.to_string();
                let at = e.location.as_ref().unwrap_or_else(|| panic!("{label}: '{message}' says no place"));
                let lines: Vec<&str> = text.split('\n').collect();
                assert!(
                    at.line >= 1
                        && at.line <= lines.len() as u32
                        && at.column >= 1
                        && at.column as usize <= lines[at.line as usize - 1].len() + 1,
                    "{label}: '{message}' at line {}, column {}, past the text",
                    at.line,
                    at.column
                );
                assert!(
                    message.contains(&format!("at line {}, column {}", at.line, at.column)),
                    "{label}: '{message}' does not say the line and column"
                );
            }
            Ok(())
        })
        .unwrap();
}

/// A command line of a command that runs in this process (not the window), with small
/// counts so valid ones finish quickly, one argument then replaced by an edge value.
fn command_line() -> impl Strategy<Value = (Vec<String>, Vec<(String, String)>)> {
    let bases: Vec<Vec<&str>> = vec![
        vec!["sample", "exponential", "-p", "lambda=2", "-n", "1000", "--seed", "3"],
        vec!["sample", "uniform", "-p", "a=-1", "-p", "b=1", "-n", "512", "--sampler", "sobol"],
        vec!["sample", "product", "-p", "x=linear", "-p", "y.lambda=2", "-p", "y=exponential", "-n", "256"],
        vec!["sample", "discrete", "-p", "weights=1,2,3", "-n", "300", "--sampler", "stratified"],
        vec!["sample", "--scene", "sqrt-2d", "-n", "200"],
        vec!["sample", "--expr", "fn f(x: f32) -> f32 { return 1.0 + x; }", "--range", "0,2", "-n", "100"],
        vec!["integrate", "--integrand", "quarter-circle", "-n", "4096", "--sampler", "halton"],
        vec![
            "integrate",
            "--integrand",
            "linear",
            "--estimator",
            "importance",
            "--pdf",
            "linear",
            "-n",
            "2048",
        ],
        vec![
            "integrate",
            "--integrand",
            "product-cos",
            "--dim",
            "3",
            "--estimator",
            "midpoint",
            "-n",
            "1000",
        ],
        vec!["integrate", "--expr", "fn f(x: f32) -> f32 { return x * x; }", "--range", "0,1", "-n", "1024"],
        vec![
            "integrate",
            "--integrand",
            "hemisphere-sun",
            "--estimator",
            "importance",
            "--pdf",
            "cosine-hemisphere",
            "-n",
            "4096",
        ],
        vec!["list"],
        vec!["render", "exponential", "-n", "100", "--width", "64", "--height", "64"],
    ];
    let edge = proptest::sample::select(EDGES);
    let extra = proptest::sample::select(vec![
        "--seed",
        "-n",
        "--samples",
        "--sampler",
        "--dim",
        "--pdf-scale",
        "--replicates",
        "--batch",
        "--range",
        "-p",
        "--bogus",
    ]);
    (
        proptest::sample::select(bases),
        0..12usize,
        edge,
        proptest::option::of((extra, proptest::sample::select(EDGES))),
    )
        .prop_map(|(base, k, edge, extra)| {
            let mut args: Vec<String> = base.iter().map(|s| s.to_string()).collect();
            // Values only (a flag's argument, or the first positional), so most cases get
            // past clap to the code that checks what the values mean.
            let values: Vec<usize> = (1..args.len())
                .filter(|&i| !args[i].starts_with('-') && (i == 1 || args[i - 1].starts_with('-')))
                .collect();
            let value = |flag: &str, edge: &str| {
                if COUNT_FLAGS.contains(&flag) { COUNT_EDGES[k % COUNT_EDGES.len()] } else { edge }
                    .trim_matches('"')
                    .to_string()
            };
            let mut mutated = Vec::new();
            if let Some(&i) = values.get(k % values.len().max(1)) {
                let flag = if args[i - 1].starts_with('-') { args[i - 1].clone() } else { String::new() };
                args[i] = value(&flag, edge);
                mutated.push((flag, args[i].clone()));
            }
            if let Some((flag, edge)) = extra {
                args.push(flag.into());
                args.push(value(flag, edge));
                mutated.push((flag.to_string(), args[args.len() - 1].clone()));
            }
            (args, mutated)
        })
}

/// Whether a command line's error names an argument a mutation wrote: its flag (or the
/// flag's long name: `-n` is `--samples`), or the value quoted or, if longer than one
/// character, as a word.
fn names_an_argument(message: &str, mutated: &[(String, String)]) -> bool {
    mutated.iter().any(|(flag, value)| {
        let quoted = ["'", "\"", "`"].iter().any(|q| message.contains(&format!("{q}{value}{q}")));
        let long = if flag == "-n" { "--samples" } else { flag.as_str() };
        (!flag.is_empty() && (message.contains(flag.as_str()) || message.contains(long)))
            || quoted
            || (value.chars().count() > 1 && names_word(message, value))
    })
}

fn fuzz_command_lines(cases: u32) {
    let out = std::env::temp_dir().join(format!("warpscope-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let codes = std::cell::Cell::new([0usize; 3]);
    runner(cases, 4)
        .run(&command_line(), |(args, mutated)| {
            let mut full = vec!["warpscope".to_string()];
            full.extend(args.iter().cloned());
            let file = match args[0].as_str() {
                "sample" => Some(out.join("s.npy")),
                "render" => Some(out.join("r.png")),
                _ => None,
            };
            if let Some(f) = &file {
                let _ = std::fs::remove_file(f);
                full.push("--out".into());
                full.push(f.display().to_string());
            }
            if args[0] == "integrate" {
                full.push("--json".into());
            }
            let label = format!("{args:?}");
            let outcome = bounded(&label, || execute(&full));
            let mut c = codes.get();
            c[outcome.code().clamp(0, 2) as usize] += 1;
            codes.set(c);
            match &outcome {
                Outcome::Done(_) if outcome.code() == 0 && args[0] == "sample" => {
                    let f = file.as_ref().expect("sample writes a file");
                    let bytes =
                        std::fs::read(f).unwrap_or_else(|e| panic!("{label}: exit 0 and no file: {e}"));
                    let npy = npyz::NpyFile::new(&bytes[..]).expect("a complete .npy");
                    let values: Vec<f32> = npy.into_vec().unwrap();
                    assert!(values.iter().all(|v| v.is_finite()), "{label}: exit 0 with a non-finite sample");
                }
                Outcome::Failed(message) => {
                    assert!(
                        names_an_argument(message, &mutated),
                        "{label}: '{message}' names none of the arguments mutated ({mutated:?})"
                    );
                }
                _ => {}
            }
            Ok(())
        })
        .unwrap();
    let codes = codes.get();
    eprintln!("command lines: {} exit 0, {} exit 1, {} exit 2", codes[0], codes[1], codes[2]);
}

#[test]
fn fuzz_scene_files() {
    if common::gpu().is_none() {
        return;
    }
    fuzz_scenes(CI_CASES);
}

#[test]
fn fuzz_parameter_lists() {
    fuzz_params(CI_CASES);
}

#[test]
fn fuzz_typed_snippets() {
    fuzz_snippets(CI_CASES);
}

#[test]
fn fuzz_command_lines_in_process() {
    if common::gpu().is_none() {
        return;
    }
    fuzz_command_lines(CI_CASES);
}

#[test]
#[ignore = "10^5 cases of each kind: cargo test --release -- --ignored fuzz"]
fn fuzz_long() {
    fuzz_params(LONG_CASES);
    fuzz_snippets(LONG_CASES);
    fuzz_scenes(LONG_CASES);
    fuzz_command_lines(LONG_CASES);
}

#[test]
fn the_mutations_do_what_they_say() {
    let text = "title = \"t\"\nn = 100\n[warp]\ndistribution = \"uniform\"\nb = 2.5\n";
    let (bytes, locus) = apply(text, &Mutation::Number(1, "nan"));
    assert_eq!(bytes, text.replace("2.5", "nan").into_bytes());
    assert_eq!(
        (locus.line, locus.key_line, locus.words),
        (5, None, vec!["b".to_string(), "nan".to_string()])
    );
    assert!(String::from_utf8(apply(text, &Mutation::BadByte(0.5)).0).is_err());
    assert_eq!(apply(text, &Mutation::Truncate(0.0)).0, Vec::<u8>::new());
    // A word is named whole: "b" is not named by "abs" or "b2", "1" not by "10".
    assert!(names_word("b = nan: not finite", "b") && !names_word("abs(b2)", "b"));
    assert!(!names_word("at most 10", "1") && names_word("'1' is", "1"));
}
