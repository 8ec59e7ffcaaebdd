//! The page in a real browser: the page (built by assets/web/build.sh into the target
//! folder's web/) served on 127.0.0.1 and opened in headless Chromium on its software WebGPU
//! adapter (SwiftShader), driven over the DevTools protocol. Every slide's scene settles in
//! the page with no console error and no GPU error, and its figure is native `render`'s for
//! the same scene and seed: the same numbers, the same model (every panel's labels and
//! data), and the pixels native draws of that model (the page's `?offscreen` mode: the same
//! session, views, kernels and figure drawing, the figure drawn offscreen as `render` draws
//! it); the deck on its canvas opens at the slide its address names, keys step it, and
//! every slide draws its frames with no GPU error (`?frames=N`). A missing page or browser
//! fails the checks, unless WARPSCOPE_SKIP_WEB_TESTS=1 says to skip them: the run then ends
//! by saying so, as it says which slides a WARPSCOPE_WEB_SLIDES run left out.
//!
//! The checks are one test, run in turn in one browser (a second SwiftShader GPU process
//! beside the first gets no WebGPU adapter): the test takes one of the harness's threads,
//! and the GPU tests go on on the other meanwhile, where one test a check would hold both
//! threads, one waiting for the browser.

use crate::common;

use headless_chrome::{Browser, LaunchOptions, Tab};
use std::ffi::OsStr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// How long a slide may take to settle on SwiftShader (a CPU rasteriser).
const SETTLE_TIMEOUT: Duration = Duration::from_secs(600);

/// The variable that lets the browser tests pass on a machine without the page or Chromium,
/// on purpose.
const SKIP_WEB: &str = "WARPSCOPE_SKIP_WEB_TESTS";

/// The variable that checks some slides only (a quick look): WARPSCOPE_WEB_SLIDES=3,14.
const SLIDES: &str = "WARPSCOPE_WEB_SLIDES";

/// Chromium's flags: WebGPU on SwiftShader, and the compositor on SwiftShader's Vulkan
/// (`Vulkan`, `--use-vulkan=swiftshader`, and the GPU process not disabled: see `launch`).
/// Without the compositor's Vulkan, headless Chromium destroys a WebGPU device at its first
/// present to a canvas ("Device was destroyed"). Chromium keeps the last `--enable-features`
/// it is given: this one comes after the driver crate's own.
const CHROMIUM_FLAGS: [&str; 7] = [
    "--enable-unsafe-webgpu",
    "--enable-unsafe-swiftshader",
    "--use-webgpu-adapter=swiftshader",
    "--use-angle=swiftshader",
    "--enable-features=Vulkan",
    "--use-vulkan=swiftshader",
    "--ignore-gpu-blocklist",
];

/// Slides whose typed WGSL calls the built-in sin or cos: the browser's, which WebGPU lets
/// err by 2^-11, so their statistical verdicts are reported rather than required equal.
const TYPED_TRIG_SCENES: [&str; 1] = ["typed-integrand"];

/// Slides that measure the driver itself (its own log's error in ulps): their charts are
/// the browser's driver's, reported rather than required equal to native's.
const DRIVER_SCENES: [&str; 1] = ["stability"];

/// What the page says in its #status element, as JavaScript.
const SAID: &str = "document.getElementById('status')?.textContent ?? ''";

/// Every check of the page, in turn in one browser (each check a function below): all of
/// them run, and the test fails with those that failed.
#[test]
fn the_page_in_headless_chromium() {
    let checks: [(&str, fn()); 5] = [
        (
            "every_slide_settles_in_headless_chromium_with_the_native_numbers",
            every_slide_settles_in_headless_chromium_with_the_native_numbers,
        ),
        ("every_slide_draws_its_frames_on_the_canvas", every_slide_draws_its_frames_on_the_canvas),
        (
            "the_deck_opens_at_the_addressed_slide_and_keys_step_it",
            the_deck_opens_at_the_addressed_slide_and_keys_step_it,
        ),
        ("a_lost_device_is_said_on_the_page_with_a_reload", a_lost_device_is_said_on_the_page_with_a_reload),
        (
            "a_typed_snippet_with_an_error_is_said_on_the_page_as_natively",
            a_typed_snippet_with_an_error_is_said_on_the_page_as_natively,
        ),
    ];
    // The page and the browser are looked for once: without them no check runs.
    if let Err(missing) = page_and_browser() {
        if common::opted_out(SKIP_WEB) {
            common::not_run(&format!("{SKIP_WEB}=1; {missing}"), "open the page");
            return;
        }
        panic!("{missing}: or set {SKIP_WEB}=1 to skip the browser tests");
    }
    let mut failed = Vec::new();
    for (name, check) in checks {
        let started = Instant::now();
        let result = std::panic::catch_unwind(check);
        eprintln!(
            "{name}: {} in {:.0} s",
            if result.is_ok() { "passed" } else { "FAILED" },
            started.elapsed().as_secs_f64()
        );
        if result.is_err() {
            failed.push(name);
        }
    }
    assert!(failed.is_empty(), "the page's checks that failed (their messages above): {}", failed.join(", "));
}

/// Where the tests leave what they saw, for a look: the figures, screenshots and reports
/// (web-shots in the target folder).
fn shots_dir() -> PathBuf {
    let shots = common::target_dir().join("web-shots");
    std::fs::create_dir_all(&shots).expect("a folder for what the tests saw");
    shots
}

/// The slides of a deck of `len` to check: those WARPSCOPE_WEB_SLIDES names (a quick look),
/// every slide otherwise. A subset is noted, with the slides it leaves out, for the end of
/// the run; a subset that names no slide of the deck fails.
fn chosen(len: usize) -> Vec<usize> {
    let Ok(list) = std::env::var(SLIDES) else { return (1..=len).collect() };
    let named: Vec<usize> = list.split(',').filter_map(|s| s.trim().parse().ok()).collect();
    let chosen: Vec<usize> = (1..=len).filter(|n| named.contains(n)).collect();
    assert!(!chosen.is_empty(), "{SLIDES}={list} names none of slides 1 to {len}");
    let left: Vec<String> = (1..=len).filter(|n| !chosen.contains(n)).map(|n| n.to_string()).collect();
    if !left.is_empty() {
        common::not_run(&format!("{SLIDES}={list} left out slides {}", left.join(", ")), "check every slide");
    }
    chosen
}

/// One browser at a time: a second SwiftShader GPU process beside the first gets no
/// WebGPU adapter.
static ONE_BROWSER: Mutex<()> = Mutex::new(());

/// Serves `dir` on 127.0.0.1 (a port of its own) until the test ends.
fn serve(dir: PathBuf) -> String {
    let server = tiny_http::Server::http("127.0.0.1:0").expect("a local port");
    let address = format!("http://{}", server.server_addr().to_ip().expect("an IP address"));
    std::thread::spawn(move || {
        for request in server.incoming_requests() {
            let name = request.url().split('?').next().unwrap_or("/").trim_start_matches('/');
            let path = dir.join(if name.is_empty() { "index.html" } else { name });
            let kind = match path.extension().and_then(OsStr::to_str) {
                Some("html") => "text/html; charset=utf-8",
                Some("js") => "text/javascript",
                Some("wasm") => "application/wasm",
                _ => "application/octet-stream",
            };
            let response = match std::fs::read(&path) {
                Ok(bytes) => tiny_http::Response::from_data(bytes)
                    .with_header(tiny_http::Header::from_bytes("Content-Type", kind).expect("a header")),
                Err(_) => tiny_http::Response::from_data(b"not found".to_vec()).with_status_code(404),
            };
            let _ = request.respond(response);
        }
    });
    address
}

/// The built page served, in a tab of headless Chromium whose console's errors are
/// watched. Fields drop in order: the tab, the browser, then the one-browser lock.
struct Page {
    address: String,
    tab: Arc<Tab>,
    console: Arc<Mutex<Vec<String>>>,
    _browser: Browser,
    _one: MutexGuard<'static, ()>,
}

/// The page in a browser; None where the page or Chromium is missing and
/// WARPSCOPE_SKIP_WEB_TESTS=1 (the test is then noted as not run); otherwise a missing one
/// fails the test.
fn open_page() -> Option<Page> {
    match page_and_browser() {
        Ok((page, chromium)) => {
            let one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
            let address = serve(page);
            let browser = launch(chromium);
            let tab = browser.new_tab().expect("a tab");
            let console = Arc::new(Mutex::new(Vec::new()));
            watch_console(&tab, &console);
            Some(Page { address, tab, console, _browser: browser, _one: one })
        }
        Err(missing) if common::opted_out(SKIP_WEB) => {
            common::not_run(&format!("{SKIP_WEB}=1; {missing}"), "open the page");
            None
        }
        Err(missing) => panic!("{missing}: or set {SKIP_WEB}=1 to skip the browser tests"),
    }
}

/// The built page's folder and Chromium's path, or what is missing.
fn page_and_browser() -> Result<(PathBuf, PathBuf), &'static str> {
    let page = common::target_dir().join("web");
    let chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists());
    match (page.join("index.html").exists(), chromium) {
        (false, _) => Err("the page is not built (assets/web/build.sh builds it)"),
        (_, None) => Err("no Chromium (Debian's chromium package)"),
        (true, Some(chromium)) => Ok((page, chromium)),
    }
}

/// Starts Chromium headless (WARPSCOPE_HEADED=1: in a window) with CHROMIUM_FLAGS, or with
/// WARPSCOPE_CHROMIUM_ARGS in their place.
fn launch(chromium: PathBuf) -> Browser {
    let flags = std::env::var("WARPSCOPE_CHROMIUM_ARGS").unwrap_or_else(|_| CHROMIUM_FLAGS.join(" "));
    let args: Vec<&OsStr> = flags.split_whitespace().map(OsStr::new).collect();
    Browser::new(LaunchOptions {
        headless: std::env::var_os("WARPSCOPE_HEADED").is_none(),
        sandbox: false,
        path: Some(chromium),
        window_size: Some((1280, 720)),
        // The driver crate passes --disable-gpu unless told: the compositor would then
        // present no WebGPU canvas.
        enable_gpu: true,
        args,
        idle_browser_timeout: Duration::from_secs(600),
        ..LaunchOptions::default()
    })
    .expect("Chromium starts")
}

impl Page {
    /// Opens the page at `query`.
    fn open(&mut self, query: &str) {
        self.tab.navigate_to(&format!("{}/{query}", self.address)).expect("navigates");
        self.tab.wait_until_navigated().expect("loads");
    }

    /// What `js` evaluates to in the page, as text ("" if it is not text).
    fn text(&self, js: &str) -> String {
        self.tab
            .evaluate(js, false)
            .ok()
            .and_then(|v| v.value)
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default()
    }

    /// What the page says in its #status element.
    fn said(&self) -> String {
        self.text(SAID)
    }

    /// Polls what the page says until it satisfies `done` or `timeout` has passed.
    fn poll_said(&self, timeout: Duration, done: impl Fn(&str) -> bool) -> String {
        self.poll_text(SAID, timeout, done)
    }

    /// Polls `js` until its text satisfies `done` or `timeout` has passed; returns the last.
    fn poll_text(&self, js: &str, timeout: Duration, done: impl Fn(&str) -> bool) -> String {
        let start = Instant::now();
        loop {
            let text = self.text(js);
            if done(&text) || start.elapsed() > timeout {
                return text;
            }
            std::thread::sleep(Duration::from_millis(200));
        }
    }

    /// The page's status (`window.warpscopeStatus`), once it has one.
    fn status(&self) -> Option<serde_json::Value> {
        serde_json::from_str(&self.text("window.warpscopeStatus ?? null")).ok()
    }

    /// Console messages of level error (and uncaught exceptions) logged so far.
    fn errors(&self) -> Vec<String> {
        self.console.lock().unwrap().clone()
    }

    /// Waits until the page's status satisfies `done`; panics with the last status and the
    /// page's console otherwise, or as soon as the page says it failed.
    fn wait_for(&self, what: &str, done: impl Fn(&serde_json::Value) -> bool) -> serde_json::Value {
        let start = Instant::now();
        let mut last = None;
        let failed = "String(document.getElementById('status')?.className === 'failed')";
        while start.elapsed() < SETTLE_TIMEOUT {
            // The page says when it could not start: no need to wait.
            if self.text(failed) == "true" {
                break;
            }
            if let Some(s) = self.status() {
                if done(&s) {
                    return s;
                }
                last = Some(s);
            }
            std::thread::sleep(Duration::from_millis(200));
        }
        panic!(
            "{what}: failed, or not within {SETTLE_TIMEOUT:?}; last status {last:?}; page says {:?}; console {:?}",
            self.said(),
            self.errors()
        );
    }

    /// The figure the page drew offscreen, as its PNG (`window.warpscopePng`).
    fn offscreen_png(&self, n: usize) -> Vec<u8> {
        let fetch = "(() => { const b = window.warpscopePng; if (!b) return null; let s = ''; \
            for (let i = 0; i < b.length; i += 8192) s += String.fromCharCode.apply(null, b.subarray(i, i + 8192)); \
            return btoa(s); })()";
        let text = self.poll_text(fetch, SETTLE_TIMEOUT, |t| !t.is_empty());
        assert!(
            !text.is_empty(),
            "slide {n}: no PNG from the page; status {:?}; console {:?}",
            self.status(),
            self.errors()
        );
        use base64::Engine;
        base64::engine::general_purpose::STANDARD.decode(text).expect("base64")
    }

    /// What the tab shows, as PNG.
    fn screenshot(&self) -> Vec<u8> {
        use headless_chrome::protocol::cdp::Page::CaptureScreenshotFormatOption;
        self.tab
            .capture_screenshot(CaptureScreenshotFormatOption::Png, None, None, true)
            .expect("a screenshot")
    }
}

/// Collects into `sink` the console messages of level error (and uncaught exceptions) `tab`
/// logs; WARPSCOPE_WEB_CONSOLE=1 echoes every message.
fn watch_console(tab: &Arc<Tab>, sink: &Arc<Mutex<Vec<String>>>) {
    tab.enable_log().expect("the log domain");
    tab.enable_runtime().expect("the runtime domain");
    let sink = sink.clone();
    tab.add_event_listener(Arc::new(move |event: &headless_chrome::protocol::cdp::types::Event| {
        use headless_chrome::protocol::cdp::types::Event;
        if std::env::var_os("WARPSCOPE_WEB_CONSOLE").is_some() {
            match event {
                Event::LogEntryAdded(e) => {
                    eprintln!("LOG {:?} {}", e.params.entry.level, e.params.entry.text)
                }
                Event::RuntimeConsoleAPICalled(e) => eprintln!(
                    "CONSOLE {:?} {:?}",
                    e.params.Type,
                    e.params.args.iter().map(|a| a.value.clone()).collect::<Vec<_>>()
                ),
                _ => {}
            }
        }
        let message = match event {
            Event::LogEntryAdded(e) if format!("{:?}", e.params.entry.level) == "Error" => {
                Some(e.params.entry.text.clone())
            }
            Event::RuntimeExceptionThrown(e) => Some(e.params.exception_details.text.clone()),
            Event::RuntimeConsoleAPICalled(e) if format!("{:?}", e.params.Type) == "Error" => {
                Some(format!("{:?}", e.params.args.iter().map(|a| a.value.clone()).collect::<Vec<_>>()))
            }
            _ => None,
        };
        if let Some(m) = message {
            sink.lock().unwrap().push(m);
        }
    }))
    .expect("a listener");
}

/// A PNG's size, channels and pixels.
fn decode(png_bytes: &[u8]) -> ((u32, u32), usize, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    buf.truncate(info.buffer_size());
    ((info.width, info.height), info.color_type.samples(), buf)
}

/// Distinct colours in a PNG screenshot.
fn colours(png_bytes: &[u8]) -> usize {
    let (_, channels, pixels) = decode(png_bytes);
    let set: std::collections::HashSet<&[u8]> = pixels.chunks(channels).collect();
    set.len()
}

/// Where two figure models (serde's JSON of `Figure`) differ: every string and flag
/// equal, every number within `RELATIVE` of the larger (or `ABSOLUTE`), every list as
/// long; at most a few differences a path are said.
fn model_differences(
    path: &str,
    page: &serde_json::Value,
    native: &serde_json::Value,
    out: &mut Vec<String>,
) {
    use serde_json::Value;
    /// Two f32 backends may round a sum otherwise in its last bits: relative to the
    /// number, and absolutely, for an error chart's |error| at f32's floor (an estimate of
    /// order 1 rounds by a few f32 epsilons, 1.2e-7 each: an |error| of 1e-8 read 5e-8 on
    /// the other GPU, 7.8e-8 apart at most over the deck). An integration's estimates are
    /// held tighter by the integrations' own check.
    const RELATIVE: f64 = 1e-4;
    const ABSOLUTE: f64 = 5e-7;
    if out.len() > 40 {
        return;
    }
    match (page, native) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap_or(f64::NAN), b.as_f64().unwrap_or(f64::NAN));
            if (a - b).abs() > RELATIVE * a.abs().max(b.abs()) + ABSOLUTE {
                out.push(format!("{path}: page {a}, native {b}"));
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                model_differences(&format!("{path}[{k}]"), x, y, out);
            }
        }
        (Value::Object(a), Value::Object(b)) if a.keys().eq(b.keys()) => {
            for (key, x) in a {
                model_differences(&format!("{path}.{key}"), x, &b[key], out);
            }
        }
        (a, b) if a == b => {}
        (Value::Array(a), Value::Array(b)) => {
            out.push(format!("{path}: {} items in the page, {} natively", a.len(), b.len()))
        }
        (a, b) => {
            let short = |v: &Value| v.to_string().chars().take(160).collect::<String>();
            out.push(format!("{path}: page {}, native {}", short(a), short(b)));
        }
    }
}

/// Pixels of two RGBA images of one size that differ by more than `TOLERANCE` in a
/// channel, and the largest difference.
fn pixel_differences(page: &[u8], native: &[u8]) -> (usize, u8) {
    /// SwiftShader and llvmpipe may blend an antialiased edge a few levels apart.
    const TOLERANCE: u8 = 24;
    let mut differing = 0;
    let mut worst = 0;
    for (p, q) in page.chunks(4).zip(native.chunks(4)) {
        let d = p.iter().zip(q).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
        worst = worst.max(d);
        differing += usize::from(d > TOLERANCE);
    }
    (differing, worst)
}

/// The pixels of a figure that may differ past the tolerance between the page's drawing
/// of its model and native's of the same model (the same triangles through two
/// rasterisers): at most 380 over the deck, one column where a bar's edge meets the frame
/// (the segments slide); twice that, less than a curve, a panel or a line of text.
const MOST_DIFFERING: usize = 760;

fn every_slide_settles_in_headless_chromium_with_the_native_numbers() {
    let Some(mut page) = open_page() else { return };
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    let Some(gpu) = common::gpu() else { return };
    let shots = shots_dir();
    let mut failures = Vec::new();
    let mut reported = Vec::new();
    let mut most_differing = 0;
    for n in chosen(deck.slides.len()) {
        let slide = &deck.slides[n - 1];
        let started = Instant::now();
        page.open(&format!("?slide={n}&offscreen"));
        let s = page.wait_for(&format!("slide {n}"), |s| s["settled"] == true);
        let seconds = started.elapsed().as_secs_f64();
        assert_eq!(s["gpu_errors"], serde_json::json!([]), "slide {n}: {s}");
        assert!(page.errors().is_empty(), "slide {n}: console errors {:?}", page.errors());
        // Kept for a look: web-shots/slide-NN.png in the target folder.
        let png = page.offscreen_png(n);
        std::fs::write(shots.join(format!("slide-{n:02}.png")), &png).expect("the figure is written");
        assert!(colours(&png) > 16, "slide {n}: the figure is nearly blank");
        // The numbers of native render for the same scene and seed.
        let scene =
            warpscope::scene::Scene::load(&slide.scene).and_then(|s| s.realised(gpu)).expect("the scene");
        let native = warpscope::session::Session::settled(gpu, scene).expect("native settles");
        let native_figure = native.figure();
        let mut differ = Vec::new();
        // The figure the page drew: its model (every panel's labels and data) is native's,
        // within rounding; and its pixels are what native draws of that model at the size
        // (a browser's drawing or readback bug shows there, apart from the data: rounding
        // noise moves a point on a log axis by pixels).
        let model = page.text("window.warpscopeFigure ?? ''");
        let model: serde_json::Value = serde_json::from_str(&model)
            .unwrap_or_else(|e| panic!("slide {n}: the page's figure model is not JSON ({e}): {model:.200}"));
        let page_figure: warpscope::figure::Figure = serde_json::from_value(model.clone())
            .unwrap_or_else(|e| panic!("slide {n}: the page's figure model does not read back: {e}"));
        let ((width, height), channels, page_pixels) = decode(&png);
        assert_eq!(channels, 4, "slide {n}: the page's figure is not RGBA");
        let meshes = warpscope::figure::render::MeshPipeline::Own;
        let drawn = warpscope::figure::render::render_figure_with(
            gpu,
            &page_figure,
            Some(native.buffer()),
            width,
            height,
            meshes,
        )
        .expect("native draws the page's figure");
        let (differing, worst) = pixel_differences(&page_pixels, &drawn.rgba);
        most_differing = most_differing.max(differing);
        if differing > MOST_DIFFERING {
            let path = shots.join(format!("slide-{n:02}-native.png"));
            warpscope::figure::render::write_png(&path, width, height, &drawn.rgba, &[]).expect("written");
            differ.push(format!(
                "the figure: {differing} of {} pixels differ from native's drawing of the page's model by more than the tolerance (up to {worst}; {})",
                width * height,
                path.display()
            ));
        }
        let native_model = serde_json::to_value(native_figure).expect("the figure as JSON");
        // Its footer and warnings are the verdicts, compared below.
        let mut models = Vec::new();
        for part in ["title", "caption", "panels"] {
            model_differences(part, &model[part], &native_model[part], &mut models);
        }
        let check =
            |differ: &mut Vec<String>, what: &str, page: &serde_json::Value, native: serde_json::Value| {
                if *page != native {
                    differ.push(format!("{what}: page {page}, native {native}"));
                }
            };
        check(&mut differ, "scene", &s["scene"], slide.scene.as_str().into());
        check(&mut differ, "title", &s["title"], native_figure.title.as_str().into());
        check(&mut differ, "samples", &s["samples"], native.count().into());
        // The statistical verdicts (the warnings, the footer's chi-square p) are equal too:
        // warpscope's kernels compute their sines and cosines themselves (trig.wgsl). A
        // typed function that calls WGSL's sin or cos gets the browser's, which WebGPU lets
        // err by 2^-11 absolute (SwiftShader's do): those slides' verdicts are reported.
        let calls_builtin_trig = TYPED_TRIG_SCENES.contains(&slide.scene.as_str());
        let measures_the_driver = DRIVER_SCENES.contains(&slide.scene.as_str());
        if calls_builtin_trig {
            let toml = warpscope::scene::Scene::load(&slide.scene).expect("the scene").to_toml();
            assert!(toml.contains("return sin("), "{}: its typed WGSL no longer calls sin", slide.scene);
        }
        let mut verdicts = Vec::new();
        check(&mut verdicts, "warnings", &s["warnings"], serde_json::json!(native_figure.warnings));
        check(&mut verdicts, "footer", &s["footer"], native_figure.footer.as_str().into());
        // A typed sin's samples may land in another bin or weigh otherwise, and a driver's
        // own errors are its own: those panels' data are verdicts too.
        if calls_builtin_trig || measures_the_driver {
            let why = if calls_builtin_trig { "typed WGSL calling sin" } else { "the driver's own errors" };
            if !models.is_empty() {
                reported.push(format!("slide {n} ({}, {why}):\n  {}", slide.scene, models.join("\n  ")));
            }
        } else {
            differ.extend(models);
        }
        if calls_builtin_trig && !verdicts.is_empty() {
            reported.push(format!(
                "slide {n} ({}, typed WGSL calling sin):\n  {}",
                slide.scene,
                verdicts.join("\n  ")
            ));
        } else {
            differ.extend(verdicts);
        }
        let page_integrations = s["integrations"].as_array().cloned().unwrap_or_default();
        check(
            &mut differ,
            "integrations",
            &page_integrations.len().into(),
            native.integrations().len().into(),
        );
        for (web, li) in page_integrations.iter().zip(native.integrations()) {
            let label = &li.trace.trace.label;
            let last = li.trace.trace.points.last().expect("a point");
            check(&mut differ, &format!("{label}: samples"), &web["samples"], last.samples.into());
            let estimate = web["estimate"].as_f64().unwrap_or(f64::NAN);
            let half = web["half_width"].as_f64().unwrap_or(f64::NAN);
            // Two f32 backends may round the kernels' sums differently: within 1e-3 of the
            // interval's half-width, and 1e-5 relative.
            let tolerance = 1e-3 * last.half_width.abs() + 1e-5 * last.estimate.abs();
            let close = |a: f64, b: f64, within: f64| (a - b).abs() <= within;
            if !close(estimate, last.estimate, tolerance) {
                differ.push(format!("{label}: estimate {estimate}, native {}", last.estimate));
            }
            // A zero-variance estimator's half-width is rounding noise: 1e-7 of the estimate.
            if !close(half, last.half_width, 1e-3 * last.half_width.abs() + 1e-7 * last.estimate.abs()) {
                differ.push(format!("{label}: half-width {half}, native {}", last.half_width));
            }
        }
        if !differ.is_empty() {
            failures.push(format!("slide {n} ({}):\n  {}", slide.scene, differ.join("\n  ")));
        }
        eprintln!("slide {n} ({}): settled in the page in {seconds:.1} s", slide.scene);
    }
    // Kept for a look: web-shots/verdicts.txt in the target folder.
    let verdicts = if reported.is_empty() { "none\n".to_string() } else { reported.join("\n") + "\n" };
    std::fs::write(shots.join("verdicts.txt"), &verdicts).expect("the report is written");
    eprintln!("statistical verdicts that differ from native:\n{verdicts}");
    eprintln!("most pixels of a figure off by more than the tolerance: {most_differing}");
    assert!(failures.is_empty(), "the page and native render differ:\n{}", failures.join("\n"));
}

/// The deck on its canvas, as a lecturer opens it: at the slide the address names, stepped
/// by the arrow keys, drawn (a screenshot of the canvas is not blank), with no GPU error and
/// its device kept; a slide out of range is said on the page with the slides there are.
fn the_deck_opens_at_the_addressed_slide_and_keys_step_it() {
    let Some(mut page) = open_page() else { return };
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    page.open("?slide=3");
    let s = page.wait_for("slide 3", |s| s["slide"] == 3);
    let title = s["title"].as_str().unwrap_or_default();
    assert!(
        title.starts_with(&deck.slides[2].title),
        "title {title:?}, the deck's {:?}",
        deck.slides[2].title
    );
    assert_eq!(s["slides"], deck.slides.len());
    // Keys go to the canvas once it has the focus, as a lecturer's click gives it.
    page.tab.find_element("canvas").expect("the canvas").click().expect("a click");
    page.tab.press_key("ArrowRight").expect("a key");
    let s = page.wait_for("the right arrow", |s| s["slide"] == 4);
    assert_eq!(s["scene"], deck.slides[3].scene.as_str());
    page.tab.press_key("ArrowLeft").expect("a key");
    page.wait_for("the left arrow", |s| s["slide"] == 3);
    let s = page.wait_for("slide 3 settled", |s| s["settled"] == true);
    assert_eq!(
        (&s["device_lost"], &s["gpu_errors"]),
        (&serde_json::Value::Null, &serde_json::json!([])),
        "{s}"
    );
    assert!(page.errors().is_empty(), "console errors {:?}", page.errors());
    // What the canvas shows: a slide, not a blank page.
    let shot = page.screenshot();
    std::fs::write(shots_dir().join("canvas-slide-03.png"), &shot).expect("the screenshot is written");
    assert!(
        colours(&shot) > 16,
        "the canvas is nearly blank (web-shots/canvas-slide-03.png in the target folder)"
    );
    // A bad address says what is valid, on the page.
    page.open("?slide=99");
    let expected = format!("slides 1 to {}", deck.slides.len());
    let said = page.poll_said(SETTLE_TIMEOUT, |t| t.contains("slides 1 to"));
    assert!(said.contains(&expected), "{said}");
}

/// Every slide drawn on the deck's canvas, timed as `present --frames 30` times it, the
/// deck stepped through in one page (`?frames=30`): each slide reports its frames with no
/// GPU error, no console error and its device kept; a screenshot of the canvas taken as
/// each slide's turn comes shows it (not blank). The frames per second are reported
/// (frames.txt in the target folder's web-shots), not required: SwiftShader is a CPU
/// rasteriser. `every_slide_draws_its_frames_in_a_page_of_its_own` (ignored: the soak run)
/// opens a page a slide.
fn every_slide_draws_its_frames_on_the_canvas() {
    let Some(mut page) = open_page() else { return };
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    let shots = shots_dir();
    let started = Instant::now();
    page.open("?frames=30");
    let mut shot_of = std::collections::BTreeMap::new();
    let s = loop {
        let Some(s) = page.status() else {
            assert!(started.elapsed() < SETTLE_TIMEOUT, "no status: page says {:?}", page.said());
            std::thread::sleep(Duration::from_millis(100));
            continue;
        };
        assert_eq!(
            (&s["device_lost"], &s["gpu_errors"]),
            (&serde_json::Value::Null, &serde_json::json!([])),
            "slide {}: {s}",
            s["slide"]
        );
        if s["timed"] == true {
            break s;
        }
        // A screenshot of each slide as it draws (the first seen on screen while the status
        // names it: SwiftShader may move on between the two).
        if let Some(n) = s["slide"].as_u64().filter(|n| !shot_of.contains_key(n)) {
            let shot = page.screenshot();
            std::fs::write(shots.join(format!("canvas-slide-{n:02}.png")), &shot).expect("written");
            assert!(colours(&shot) > 16, "slide {n}: the canvas is nearly blank");
            shot_of.insert(n, ());
        }
        assert!(started.elapsed() < SETTLE_TIMEOUT, "the deck's frames: not within {SETTLE_TIMEOUT:?}: {s}");
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(page.errors().is_empty(), "console errors {:?}", page.errors());
    let reports = s["frame_reports"].as_array().cloned().unwrap_or_default();
    assert_eq!(reports.len(), deck.slides.len(), "a report a slide: {s}");
    let mut lines = Vec::new();
    let mut rates = Vec::new();
    for (k, report) in reports.iter().enumerate() {
        assert_eq!(report["slide"], k + 1, "{report}");
        let rate = report["frames_per_second"].as_f64().unwrap_or(f64::NAN);
        assert!(rate.is_finite() && rate > 0.0, "slide {}: {report}", k + 1);
        rates.push(rate);
        lines.push(report["text"].as_str().unwrap_or_default().to_string());
    }
    // Most slides were seen on screen; a fast one may come and go between two looks.
    assert!(shot_of.len() * 2 > deck.slides.len(), "{} slides seen on screen", shot_of.len());
    write_frames_report(&lines, &rates, started);
}

/// What a frames test measured: a line a slide, the mean and the slowest rate.
fn write_frames_report(lines: &[String], rates: &[f64], started: Instant) {
    let mean = rates.iter().sum::<f64>() / rates.len().max(1) as f64;
    let slowest = rates.iter().copied().fold(f64::INFINITY, f64::min);
    let summary = format!(
        "{}\n{} slides timed: mean {mean:.1} frames/s, slowest {slowest:.1}; {:.0} s in all\n",
        lines.join("\n"),
        rates.len(),
        started.elapsed().as_secs_f64()
    );
    std::fs::write(shots_dir().join("frames.txt"), &summary).expect("the report is written");
    eprintln!("{summary}");
}

/// The soak run's version of the frames test: every slide on the deck's canvas in a page of
/// its own (`?slide=N&frames=30`), as a lecturer opening a slide's link sees it, each with
/// its frames, no GPU or console error, its scene's samples and a clean status, and a
/// screenshot that is not blank.
#[test]
#[ignore = "the soak run (README, Tests): a page a slide, about 3 minutes"]
fn every_slide_draws_its_frames_in_a_page_of_its_own() {
    let Some(mut page) = open_page() else { return };
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    let shots = shots_dir();
    let started = Instant::now();
    let (mut lines, mut rates) = (Vec::new(), Vec::new());
    for n in chosen(deck.slides.len()) {
        page.open(&format!("?slide={n}&frames=30"));
        let s = page.wait_for(&format!("slide {n}'s frames"), |s| {
            s["timed"] == true || s["gpu_errors"] != serde_json::json!([])
        });
        assert_eq!(
            (&s["device_lost"], &s["gpu_errors"]),
            (&serde_json::Value::Null, &serde_json::json!([])),
            "slide {n}: {s}"
        );
        assert!(page.errors().is_empty(), "slide {n}: console errors {:?}", page.errors());
        // The slide's scene ran: it has samples, and nothing went wrong on the way.
        assert!(s["samples"].as_u64().is_some_and(|k| k > 0) && s["status"] == "", "slide {n}: {s}");
        let report = &s["frame_reports"][0];
        assert_eq!(report["slide"], n, "slide {n}: {s}");
        let rate = report["frames_per_second"].as_f64().unwrap_or(f64::NAN);
        assert!(rate.is_finite() && rate > 0.0, "slide {n}: {report}");
        rates.push(rate);
        lines.push(report["text"].as_str().unwrap_or_default().to_string());
        let shot = page.screenshot();
        std::fs::write(shots.join(format!("page-slide-{n:02}.png")), &shot)
            .expect("the screenshot is written");
        assert!(colours(&shot) > 16, "slide {n}: the canvas is nearly blank");
    }
    write_frames_report(&lines, &rates, started);
}

/// The soak run's lecture: the deck on its canvas stepped through three times with the right
/// arrow, as a lecturer rehearsing and then giving it would, every slide settling each time
/// with no GPU or console error and the device kept; the page's JavaScript heap after the
/// third pass within 1.5 times its size after the first (a leak a slide grows it each pass).
#[test]
#[ignore = "the soak run (README, Tests): 102 slides settled in one page, about 10 minutes"]
fn the_deck_steps_through_three_times_in_one_page() {
    let Some(mut page) = open_page() else { return };
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    let len = deck.slides.len();
    page.open("?slide=1");
    page.wait_for("slide 1", |s| s["slide"] == 1 && s["settled"] == true);
    page.tab.find_element("canvas").expect("the canvas").click().expect("a click");
    let heap = || {
        page.text("String(performance.memory ? performance.memory.usedJSHeapSize : 0)")
            .parse::<f64>()
            .unwrap_or(0.0)
    };
    let mut heaps = Vec::new();
    for pass in 1..=3 {
        for n in 1..=len {
            if (pass, n) != (1, 1) {
                page.tab.press_key(if n == 1 { "Home" } else { "ArrowRight" }).expect("a key");
            }
            let s = page
                .wait_for(&format!("pass {pass}, slide {n}"), |s| s["slide"] == n && s["settled"] == true);
            assert_eq!(
                (&s["device_lost"], &s["gpu_errors"]),
                (&serde_json::Value::Null, &serde_json::json!([])),
                "pass {pass}, slide {n}: {s}"
            );
            assert!(page.errors().is_empty(), "pass {pass}, slide {n}: console errors {:?}", page.errors());
        }
        heaps.push(heap());
        eprintln!("pass {pass}: JavaScript heap {:.1} MB", heaps[pass - 1] / 1e6);
    }
    assert!(
        heaps[2] <= 1.5 * heaps[0].max(1.0),
        "the heap grew from {} to {} bytes over three passes",
        heaps[0],
        heaps[2]
    );
}

/// A lost device is said on the page, over the canvas a lost device no longer draws, with
/// a button that reloads the page; the tab goes on answering, and nothing panics. The
/// page's `?lose-device` drill destroys the device a second after the app starts, as a
/// driver reset or a browser reclaiming its GPU would (offscreen, once the session's first
/// step is in flight); offscreen, what fails after the loss is said as the loss, and no
/// figure is drawn.
fn a_lost_device_is_said_on_the_page_with_a_reload() {
    let Some(mut page) = open_page() else { return };
    page.open("?slide=5&lose-device");
    let said = page.poll_said(Duration::from_secs(120), |t| t.contains("GPU device was lost"));
    assert!(
        said.contains("The GPU device was lost") && said.contains("reload the page"),
        "the page says {said:?}; status {:?}; console {:?}",
        page.status(),
        page.errors()
    );
    assert_eq!(page.text("document.getElementById('status').className"), "failed");
    // The app goes on publishing its state, the loss in it, and has panicked nowhere.
    // (`wait_for` stops at a page that says it failed: this one has, on purpose.)
    let start = Instant::now();
    let s = loop {
        match page.status() {
            Some(s) if !s["device_lost"].is_null() => break s,
            last if start.elapsed() > Duration::from_secs(60) => panic!("no loss in the status: {last:?}"),
            _ => std::thread::sleep(Duration::from_millis(200)),
        }
    };
    assert!(s["status"].as_str().is_some_and(|t| t.starts_with("The GPU device was lost")), "{s}");
    let logged = page.errors();
    assert!(logged.iter().all(|m| !m.contains("panicked")), "{logged:?}");
    assert!(logged.iter().any(|m| m.contains("GPU device was lost")), "{logged:?}");
    // The button reloads the page at the same slide, without the drill.
    page.tab.find_element("#reload").expect("a reload button").click().expect("a click");
    let search = page.poll_text("window.location.search", Duration::from_secs(60), |t| t == "?slide=5");
    assert_eq!(search, "?slide=5");
    // Offscreen, where the drill destroys the device once the session's first step is in
    // flight (however fast the machine settles the slide).
    page.open("?slide=5&offscreen&lose-device");
    let said = page.poll_said(SETTLE_TIMEOUT, |t| t.starts_with("offscreen:"));
    assert!(
        said.starts_with("offscreen: The GPU device was lost"),
        "the page says {said:?}; {:?}",
        page.status()
    );
    assert_eq!(page.text("String(window.warpscopePng === undefined)"), "true", "a figure was drawn");
}

/// A scene carried in the address (`?toml=`, URL-encoded) is parsed in the page and its
/// typed WGSL validated there by naga: a snippet with an error is said on the page in the
/// words native warpscope says it for the same file, offscreen and in the explorer.
fn a_typed_snippet_with_an_error_is_said_on_the_page_as_natively() {
    let Some(mut page) = open_page() else { return };
    let scene = "title = \"mine\"\nn = 1000\nviews = [\"histogram\"]\n[warp]\ndistribution = \"typed\"\n\
                 f = \"fn f(x: f32) -> f32 { return x +* 2.0; }\"\nrange = [0.0, 1.0]\n";
    let native = warpscope::scene::Scene::parse("linked.toml", scene).expect_err("a bad snippet").to_string();
    assert!(native.contains("line 1, column 33"), "{native}");
    let encoded: String = scene
        .bytes()
        .map(|b| if b.is_ascii_alphanumeric() { (b as char).to_string() } else { format!("%{b:02X}") })
        .collect();
    page.open(&format!("?offscreen&toml={encoded}"));
    let said = page.poll_said(Duration::from_secs(120), |t| t.starts_with("offscreen:"));
    assert_eq!(said, format!("offscreen: {native}"), "console {:?}", page.errors());
    // The explorer on its canvas opens the address's scene as a dropped file: its status
    // line says the same.
    page.open(&format!("?toml={encoded}"));
    let s = page.wait_for("the explorer's status", |s| !s["status"].as_str().unwrap_or_default().is_empty());
    assert_eq!(s["status"], format!("cannot open linked.toml: {native}").as_str(), "{s}");
}
