//! The page's entry: the same app as the window (its session, views, kernels and deck),
//! run by eframe's web runner on the browser's WebGPU, or a scene settled offscreen
//! (`?offscreen`). The address picks what opens ([`crate::app::page::options_from_query`]);
//! what the app does in a page (its status, downloads, dropped files) is in
//! `crate::app::browser`.

use crate::app::{WarpscopeApp, browser};
use std::sync::Arc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// The id of the canvas web/index.html gives the app.
const CANVAS_ID: &str = "warpscope";

/// Starts the app on the page's canvas: the deck, a slide or a scene, as the address asks.
/// A bad address or a failed start is shown on the page (and returned), never a blank
/// canvas.
pub async fn start() -> Result<(), JsValue> {
    // wgpu's and eframe's warnings go to the browser's console, and so does a panic (the
    // web runner installs its own handler over this one).
    let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&format!("warpscope panicked: {info}").into())
    }));
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let canvas = document
        .get_element_by_id(CANVAS_ID)
        .ok_or_else(|| format!("the page has no canvas #{CANVAS_ID}"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()?;
    let query = window.location().search().unwrap_or_default();
    let options = match crate::app::page::options_from_query(&query) {
        Ok(options) => options,
        Err(e) => return Err(fail(&document, &e)),
    };
    // `?toml=SCENE`: a scene file carried in the address (URL-encoded), opened as a dropped
    // file is: parsed, its typed WGSL validated by naga, in the page.
    let linked = match query_value(&query, "toml") {
        Some(v) => Some(
            js_sys::decode_uri_component(&v.replace('+', " "))
                .map(String::from)
                .map_err(|_| fail(&document, "?toml=: not URL-encoded text"))?,
        ),
        None => None,
    };
    // `?lose-device`: the device destroyed a second after the app starts, as a driver or a
    // browser may take it, so that what the page does then can be seen and tested.
    let lose_device = query_flag(&query, "lose-device");
    if query_flag(&query, "offscreen") {
        let scene = match &linked {
            Some(text) => crate::scene::Scene::parse(LINKED_SCENE, text),
            None => crate::scene::Scene::load(
                &options
                    .deck
                    .as_ref()
                    .map_or(options.scene.clone(), |d| d.slides[options.first_slide].scene.clone()),
            ),
        };
        return offscreen(scene, lose_device).await.map_err(|e| fail(&document, &format!("offscreen: {e}")));
    }
    if let Some(text) = &linked {
        browser::offer_dropped(LINKED_SCENE, text);
    }
    let started = eframe::WebRunner::new()
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| {
                if let Some(rs) = &cc.wgpu_render_state {
                    rs.device.on_uncaptured_error(Arc::new(|e| browser::record_gpu_error(e.to_string())));
                    if lose_device {
                        destroy_in_a_second(rs.device.clone());
                    }
                }
                let app = WarpscopeApp::new(cc, options)
                    .map_err(|e| -> Box<dyn std::error::Error + Send + Sync> { format!("{e:#}").into() })?;
                Ok(Box::new(app))
            }),
        )
        .await;
    started.map_err(|e| fail(&document, &format!("warpscope could not start: {e:?}")))
}

/// The name a scene carried in the address is known by in its errors.
const LINKED_SCENE: &str = "linked.toml";

/// The value of `key` in the address's query, as written (still URL-encoded).
fn query_value<'a>(query: &'a str, key: &str) -> Option<&'a str> {
    query.trim_start_matches('?').split('&').find_map(|p| p.strip_prefix(key)?.strip_prefix('='))
}

/// Whether the address's query holds `key` alone, as `?offscreen` does.
fn query_flag(query: &str, key: &str) -> bool {
    query.trim_start_matches('?').split('&').any(|p| p == key)
}

/// Shows `message` in the page's #status element and returns it as the error.
fn fail(document: &web_sys::Document, message: &str) -> JsValue {
    if let Some(status) = document.get_element_by_id("status") {
        status.set_text_content(Some(message));
        let _ = status.set_attribute("class", "failed");
    }
    JsValue::from_str(message)
}

/// `?offscreen`: the scene (a slide's, with `?slide=N`; the address's, with `?toml=`) run by
/// the same session as the window, a step an event-loop turn until it settles, and its
/// figure drawn offscreen as `render` draws it, with no canvas presented. The status and
/// the PNG are published as the window's are (`window.warpscopeStatus`,
/// `window.warpscopePng`), and the figure's model as JSON (`window.warpscopeFigure`). It is how the page's numbers are compared with native
/// `render`'s for the same scene and seed, and its figure drawn at `render`'s size whatever
/// the browser's window.
async fn offscreen(
    scene: Result<crate::scene::Scene, crate::scene::SceneError>,
    lose_device: bool,
) -> Result<(), String> {
    use crate::session::{Ladders, Pace, Session};
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::BROWSER_WEBGPU,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = instance.request_adapter(&Default::default()).await.map_err(|e| e.to_string())?;
    let gpu = crate::gpu::Gpu::from_adapter(adapter).await.map_err(|e| e.to_string())?;
    gpu.device.on_uncaptured_error(Arc::new(|e| browser::record_gpu_error(e.to_string())));
    // A lost device computes nothing more, and a browser refuses it new buffers: what fails
    // after a loss is said as the loss, and nothing more is drawn.
    let lost = crate::gpu::LostDevice::watch(&gpu.device);
    // Offscreen, the drill destroys the device once the session's first step has been
    // submitted: while its work is in flight, however fast the machine.
    let mut drill = lose_device;
    let said = |e: String| lost.why().map_or(e, |why| crate::app::device_lost_message(&why));
    let scene = scene.map_err(|e| e.to_string())?;
    let scene = scene.realised_async(&gpu).await.map_err(|e| said(e.to_string()))?;
    // The preparation a task of the event loop (woken as its reads arrive), the
    // integrations unpaced, as `render` runs them.
    let mut session =
        Session::new_with(&gpu, scene, &Ladders::default(), true, false).map_err(|e| said(e.to_string()))?;
    let mut steps = 0u64;
    let publish = |session: &Session, steps: u64| {
        let mut status = crate::app::page::session_status(Some(session));
        status["steps"] = serde_json::json!(steps);
        status["gpu_errors"] = serde_json::json!(browser::gpu_errors());
        if let Some(window) = web_sys::window() {
            let _ = js_sys::Reflect::set(&window, &"warpscopeStatus".into(), &status.to_string().into());
        }
    };
    // The status is published every 50 ms, and at the end: a step is often far quicker.
    let mut published: Option<web_time::Instant> = None;
    let (mut idle, mut maps) = (0u32, crate::gpu::readback::maps_done());
    loop {
        if !session.step(&gpu, Pace::UNPACED).map_err(|e| said(e.to_string()))? {
            break;
        }
        if std::mem::take(&mut drill) {
            gpu.device.destroy();
        }
        if lost.why().is_some() {
            break;
        }
        steps += 1;
        if published.is_none_or(|t| t.elapsed().as_secs_f64() >= 0.05) {
            publish(&session, steps);
            published = Some(web_time::Instant::now());
        }
        // The next turn at once while reads arrive (their callbacks run during the turns,
        // so the count is compared across them); once the steps wait on the GPU, after a
        // timeout (a page that spins takes a core from the GPU process's rasteriser).
        let now = crate::gpu::readback::maps_done();
        idle = if now == maps { idle + 1 } else { 0 };
        maps = now;
        if idle > 4 { sleep_ms(1).await } else { next_turn().await }
    }
    if lost.why().is_some() {
        return Err(said(String::new()));
    }
    let figure = session.figure().clone();
    let (width, height) = (1600, 900);
    let meshes = crate::figure::render::MeshPipeline::Own;
    let pixels = crate::figure::render::render_figure_async(
        &gpu,
        &figure,
        Some(session.buffer()),
        width,
        height,
        meshes,
    )
    .await
    .map_err(|e| said(e.to_string()))?;
    let meta = crate::figure::render::scene_metadata(session.scene(), &gpu.describe());
    let mut png = Vec::new();
    crate::figure::render::encode_png(&mut png, "figure", width, height, &pixels.rgba, &meta)
        .map_err(|e| e.to_string())?;
    browser::keep_png(&png);
    browser::keep_figure(&figure);
    publish(&session, steps);
    Ok(())
}

/// The `?lose-device` drill: destroys `device` a second from now.
fn destroy_in_a_second(device: wgpu::Device) {
    wasm_bindgen_futures::spawn_local(async move {
        sleep_ms(1000).await;
        device.destroy();
    });
}

/// A future ready at the event loop's next turn, when the GPU's reads that have arrived
/// have run their callbacks: a message posted to a channel of its own, which runs as the
/// next task. A zero-delay timeout would do the same but for the 4 ms a browser waits once
/// timeouts nest: 5000 steps of a slide's integrations were 20 s of waiting.
async fn next_turn() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let Ok(channel) = web_sys::MessageChannel::new() else {
            let _ = resolve.call0(&JsValue::NULL);
            return;
        };
        channel.port1().set_onmessage(Some(&resolve));
        let _ = channel.port2().post_message(&JsValue::NULL);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// A future ready after `ms` milliseconds (a timeout).
async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(window) = web_sys::window() {
            let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}
