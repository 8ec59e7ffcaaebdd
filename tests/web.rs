//! The page in a real browser: target/web (built by assets/web/build.sh) served on
//! 127.0.0.1 and opened in headless Chromium on its software WebGPU adapter (SwiftShader),
//! driven over the DevTools protocol. Every slide's scene settles in the page with no
//! console error and no GPU error, draws its figure, and reports the numbers native
//! `render` computes for the same scene and seed; the deck opens at the slide its address
//! names and keys step it. In CI (CI=true) a missing page or browser fails the test;
//! elsewhere it is skipped, saying so.
//!
//! Headless Chromium on SwiftShader destroys a WebGPU device at its first present to a
//! canvas (a page of a few lines that clears a canvas and maps a buffer shows it: "Device
//! was destroyed", then every mapAsync fails), so the slides' numbers and pictures are
//! checked in the page's `?offscreen` mode: the same session, views, kernels and figure
//! drawing, run without a canvas, the figure drawn offscreen as `render` draws it.

use headless_chrome::{Browser, LaunchOptions, Tab};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long a slide may take to settle on SwiftShader (a CPU rasteriser).
const SETTLE_TIMEOUT: Duration = Duration::from_secs(600);

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Chromium's flags: WebGPU on SwiftShader's Vulkan, the compositor on it too.
const CHROMIUM_FLAGS: [&str; 5] = [
    "--enable-unsafe-webgpu",
    "--enable-unsafe-swiftshader",
    "--use-webgpu-adapter=swiftshader",
    "--use-angle=swiftshader",
    "--ignore-gpu-blocklist",
];

/// The built page and the browser, or None (skipped) outside CI.
fn page_and_browser() -> Option<(PathBuf, PathBuf)> {
    let page = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/web");
    let chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists());
    let missing = match (page.join("index.html").exists(), &chromium) {
        (false, _) => "target/web is not built (assets/web/build.sh builds it)",
        (_, None) => "no Chromium (Debian's chromium package)",
        _ => return Some((page, chromium.expect("found"))),
    };
    if in_ci() {
        panic!("CI=true and {missing}");
    }
    eprintln!("skipping the browser test: {missing}");
    None
}

/// Slides whose typed WGSL calls the built-in sin or cos: the browser's, which WebGPU lets
/// err by 2^-11, so their statistical verdicts are reported rather than required equal.
const TYPED_TRIG_SCENES: [&str; 1] = ["typed-integrand"];

/// One browser at a time: a second SwiftShader GPU process beside the first gets no
/// WebGPU adapter.
static ONE_BROWSER: Mutex<()> = Mutex::new(());

/// Slides the page's check leaves out, and why.
const NOT_IN_THE_PAGE: [(&str, &str); 1] = [(
    "curse",
    "its chart compiles 24 integration pipelines, minutes on SwiftShader, and runs Chromium out \
     of buffers mapped at creation (wgpu's WebGPU backend never destroys a dropped buffer)",
)];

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

fn launch(chromium: PathBuf) -> Browser {
    let flags = std::env::var("WARPSCOPE_CHROMIUM_ARGS").unwrap_or_else(|_| CHROMIUM_FLAGS.join(" "));
    let args: Vec<&OsStr> = flags.split_whitespace().map(OsStr::new).collect();
    Browser::new(LaunchOptions {
        headless: std::env::var_os("WARPSCOPE_HEADED").is_none(),
        sandbox: false,
        path: Some(chromium),
        window_size: Some((1280, 720)),
        args,
        idle_browser_timeout: Duration::from_secs(600),
        ..LaunchOptions::default()
    })
    .expect("Chromium starts")
}

/// The page's status (`window.warpscopeStatus`), once it has one.
fn status(tab: &Tab) -> Option<serde_json::Value> {
    let value = tab.evaluate("window.warpscopeStatus ?? null", false).ok()?.value?;
    serde_json::from_str(value.as_str()?).ok()
}

/// Waits until the page's status satisfies `done`; panics with the last status and the
/// page's console otherwise.
fn wait_for(
    tab: &Tab,
    console: &Mutex<Vec<String>>,
    what: &str,
    done: impl Fn(&serde_json::Value) -> bool,
) -> serde_json::Value {
    let start = Instant::now();
    let mut last = None;
    let failed = "document.getElementById('status')?.className === 'failed'";
    while start.elapsed() < SETTLE_TIMEOUT {
        // The page says when it could not start: no need to wait.
        if tab.evaluate(failed, false).ok().and_then(|v| v.value).is_some_and(|v| v == true) {
            break;
        }
        if let Some(s) = status(tab) {
            if done(&s) {
                return s;
            }
            last = Some(s);
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    let page = tab
        .evaluate("document.getElementById('status')?.textContent ?? ''", false)
        .ok()
        .and_then(|v| v.value);
    panic!(
        "{what}: failed, or not within {SETTLE_TIMEOUT:?}; last status {last:?}; page says {page:?}; console {:?}",
        console.lock().unwrap()
    );
}

/// Console messages of level error (and uncaught exceptions) the page has logged.
fn watch_console(tab: &Arc<Tab>) -> Arc<Mutex<Vec<String>>> {
    let errors = Arc::new(Mutex::new(Vec::new()));
    tab.enable_log().expect("the log domain");
    tab.enable_runtime().expect("the runtime domain");
    let sink = errors.clone();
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
    errors
}

/// The figure the page drew offscreen, as its PNG (`window.warpscopePng`).
fn page_png(tab: &Tab, console: &Mutex<Vec<String>>, n: usize) -> Vec<u8> {
    let fetch = "(() => { const b = window.warpscopePng; if (!b) return null; let s = ''; \
        for (let i = 0; i < b.length; i += 8192) s += String.fromCharCode.apply(null, b.subarray(i, i + 8192)); \
        return btoa(s); })()";
    let start = Instant::now();
    while start.elapsed() < SETTLE_TIMEOUT {
        if let Some(text) =
            tab.evaluate(fetch, false).ok().and_then(|v| v.value).and_then(|v| v.as_str().map(String::from))
        {
            use base64::Engine;
            return base64::engine::general_purpose::STANDARD.decode(text).expect("base64");
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    panic!(
        "slide {n}: no PNG from the page; status {:?}; console {:?}",
        status(tab),
        console.lock().unwrap()
    );
}

/// Distinct colours in a PNG screenshot.
fn colours(png_bytes: &[u8]) -> usize {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    let channels = info.color_type.samples();
    let set: std::collections::HashSet<&[u8]> = buf[..info.buffer_size()].chunks(channels).collect();
    set.len()
}

#[test]
fn every_slide_settles_in_headless_chromium_with_the_native_numbers() {
    let Some((page, chromium)) = page_and_browser() else { return };
    let _one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let address = serve(page);
    let browser = launch(chromium);
    let tab = browser.new_tab().expect("a tab");
    let console = watch_console(&tab);
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    let gpu = warpscope::gpu::Gpu::new().expect("a native adapter for the reference numbers");
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/web-shots");
    std::fs::create_dir_all(&shots).expect("a folder for the figures");
    // WARPSCOPE_WEB_SLIDES=3,14 checks those slides only (a quick look).
    let only: Option<Vec<usize>> = std::env::var("WARPSCOPE_WEB_SLIDES")
        .ok()
        .map(|v| v.split(',').filter_map(|s| s.trim().parse().ok()).collect());
    let mut failures = Vec::new();
    let mut reported = Vec::new();
    for (i, slide) in deck.slides.iter().enumerate() {
        let n = i + 1;
        if only.as_ref().is_some_and(|o| !o.contains(&n)) {
            continue;
        }
        if let Some((_, why)) = NOT_IN_THE_PAGE.iter().find(|(s, _)| *s == slide.scene) {
            eprintln!("slide {n} ({}): not checked in the page: {why}", slide.scene);
            continue;
        }
        let started = Instant::now();
        tab.navigate_to(&format!("{address}/?slide={n}&offscreen")).expect("navigates");
        tab.wait_until_navigated().expect("loads");
        let s = wait_for(&tab, &console, &format!("slide {n}"), |s| s["settled"] == true);
        let seconds = started.elapsed().as_secs_f64();
        assert_eq!(s["gpu_errors"], serde_json::json!([]), "slide {n}: {s}");
        assert!(
            console.lock().unwrap().is_empty(),
            "slide {n}: console errors {:?}",
            console.lock().unwrap()
        );
        // Kept for a look: target/web-shots/slide-NN.png.
        let png = page_png(&tab, &console, n);
        std::fs::write(shots.join(format!("slide-{n:02}.png")), &png).expect("the figure is written");
        assert!(colours(&png) > 16, "slide {n}: the figure is nearly blank");
        // The numbers of native render for the same scene and seed.
        let scene =
            warpscope::scene::Scene::load(&slide.scene).and_then(|s| s.realised(&gpu)).expect("the scene");
        let native = warpscope::session::Session::settled(&gpu, scene).expect("native settles");
        let native_figure = native.figure();
        let mut differ = Vec::new();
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
        if calls_builtin_trig {
            let toml = warpscope::scene::Scene::load(&slide.scene).expect("the scene").to_toml();
            assert!(toml.contains("return sin("), "{}: its typed WGSL no longer calls sin", slide.scene);
        }
        let mut verdicts = Vec::new();
        check(&mut verdicts, "warnings", &s["warnings"], serde_json::json!(native_figure.warnings));
        check(&mut verdicts, "footer", &s["footer"], native_figure.footer.as_str().into());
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
    // Kept for a look: target/web-shots/verdicts.txt.
    let verdicts = if reported.is_empty() { "none\n".to_string() } else { reported.join("\n") + "\n" };
    std::fs::write(shots.join("verdicts.txt"), &verdicts).expect("the report is written");
    eprintln!("statistical verdicts that differ from native:\n{verdicts}");
    assert!(failures.is_empty(), "the page and native render differ:\n{}", failures.join("\n"));
}

#[test]
#[ignore = "not yet seen passing: in headless Chromium the deck's device is destroyed at its first present \
            (see the module's comment); run it with --ignored after assets/web/build.sh"]
fn the_deck_opens_at_the_addressed_slide_and_keys_step_it() {
    let Some((page, chromium)) = page_and_browser() else { return };
    let _one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let address = serve(page);
    let browser = launch(chromium);
    let tab = browser.new_tab().expect("a tab");
    let console = watch_console(&tab);
    let deck = warpscope::app::deck::Deck::builtin().expect("the deck");
    tab.navigate_to(&format!("{address}/?slide=3")).expect("navigates");
    let s = wait_for(&tab, &console, "slide 3", |s| s["slide"] == 3);
    let title = s["title"].as_str().unwrap_or_default();
    assert!(
        title.starts_with(&deck.slides[2].title),
        "title {title:?}, the deck's {:?}",
        deck.slides[2].title
    );
    assert_eq!(s["slides"], deck.slides.len());
    // Keys go to the canvas once it has the focus, as a lecturer's click gives it.
    tab.find_element("canvas").expect("the canvas").click().expect("a click");
    tab.press_key("ArrowRight").expect("a key");
    let s = wait_for(&tab, &console, "the right arrow", |s| s["slide"] == 4);
    assert_eq!(s["scene"], deck.slides[3].scene.as_str());
    tab.press_key("ArrowLeft").expect("a key");
    wait_for(&tab, &console, "the left arrow", |s| s["slide"] == 3);
    // A bad address says what is valid, on the page.
    tab.navigate_to(&format!("{address}/?slide=99")).expect("navigates");
    let start = Instant::now();
    let said = loop {
        let text =
            tab.evaluate("document.getElementById('status').textContent", false).ok().and_then(|v| v.value);
        let text = text.and_then(|v| v.as_str().map(String::from)).unwrap_or_default();
        if text.contains("slides 1 to") || start.elapsed() > SETTLE_TIMEOUT {
            break text;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(said.contains(&format!("slides 1 to {}", deck.slides.len())), "{said}");
}

/// A lost device is said on the page, over the canvas a lost device no longer draws, with
/// a button that reloads the page; the tab goes on answering, and nothing panics. The
/// page's `?lose-device` drill destroys the device a second after the app starts, as a
/// driver reset or a browser reclaiming its GPU would (on SwiftShader the first present to
/// the canvas destroys it anyway: either way the page must say so).
#[test]
fn a_lost_device_is_said_on_the_page_with_a_reload() {
    let Some((page, chromium)) = page_and_browser() else { return };
    let _one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let address = serve(page);
    let browser = launch(chromium);
    let tab = browser.new_tab().expect("a tab");
    let console = watch_console(&tab);
    tab.navigate_to(&format!("{address}/?slide=5&lose-device")).expect("navigates");
    let text = |tab: &Tab, js: &str| -> String {
        tab.evaluate(js, false)
            .ok()
            .and_then(|v| v.value)
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default()
    };
    let start = Instant::now();
    let said = loop {
        let said = text(&tab, "document.getElementById('status')?.textContent ?? ''");
        if said.contains("GPU device was lost") || start.elapsed() > Duration::from_secs(120) {
            break said;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(
        said.contains("The GPU device was lost") && said.contains("reload the page"),
        "the page says {said:?}; status {:?}; console {:?}",
        status(&tab),
        console.lock().unwrap()
    );
    assert_eq!(text(&tab, "document.getElementById('status').className"), "failed");
    // The app goes on publishing its state, the loss in it, and has panicked nowhere.
    // (`wait_for` stops at a page that says it failed: this one has, on purpose.)
    let start = Instant::now();
    let s = loop {
        match status(&tab) {
            Some(s) if !s["device_lost"].is_null() => break s,
            last if start.elapsed() > Duration::from_secs(60) => panic!("no loss in the status: {last:?}"),
            _ => std::thread::sleep(Duration::from_millis(200)),
        }
    };
    assert!(s["status"].as_str().is_some_and(|t| t.starts_with("The GPU device was lost")), "{s}");
    let logged = console.lock().unwrap().clone();
    assert!(logged.iter().all(|m| !m.contains("panicked")), "{logged:?}");
    assert!(logged.iter().any(|m| m.contains("GPU device was lost")), "{logged:?}");
    // The button reloads the page at the same slide, without the drill.
    tab.find_element("#reload").expect("a reload button").click().expect("a click");
    let start = Instant::now();
    while text(&tab, "window.location.search") != "?slide=5" && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(200));
    }
    assert_eq!(text(&tab, "window.location.search"), "?slide=5");
}

/// A scene carried in the address (`?toml=`, URL-encoded) is parsed in the page and its
/// typed WGSL validated there by naga: a snippet with an error is said on the page in the
/// words native warpscope says it for the same file.
#[test]
fn a_typed_snippet_with_an_error_is_said_on_the_page_as_natively() {
    let Some((page, chromium)) = page_and_browser() else { return };
    let _one = ONE_BROWSER.lock().unwrap_or_else(|e| e.into_inner());
    let scene = "title = \"mine\"\nn = 1000\nviews = [\"histogram\"]\n[warp]\ndistribution = \"typed\"\n\
                 f = \"fn f(x: f32) -> f32 { return x +* 2.0; }\"\nrange = [0.0, 1.0]\n";
    let native = warpscope::scene::Scene::parse("linked.toml", scene).expect_err("a bad snippet").to_string();
    assert!(native.contains("line 1, column 33"), "{native}");
    let encoded: String = scene
        .bytes()
        .map(|b| if b.is_ascii_alphanumeric() { (b as char).to_string() } else { format!("%{b:02X}") })
        .collect();
    let address = serve(page);
    let browser = launch(chromium);
    let tab = browser.new_tab().expect("a tab");
    let console = watch_console(&tab);
    tab.navigate_to(&format!("{address}/?offscreen&toml={encoded}")).expect("navigates");
    let start = Instant::now();
    let said = loop {
        let said = tab
            .evaluate("document.getElementById('status')?.textContent ?? ''", false)
            .ok()
            .and_then(|v| v.value)
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        if said.starts_with("offscreen:") || start.elapsed() > Duration::from_secs(120) {
            break said;
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert_eq!(said, format!("offscreen: {native}"), "console {:?}", console.lock().unwrap());
}
