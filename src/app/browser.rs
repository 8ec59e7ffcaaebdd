//! What the app does in a page: each frame its status is published as JSON on
//! `window.warpscopeStatus` with the device's uncaptured errors, for the page's tests and
//! anyone who scripts it; exports arrive as downloads; a dropped file is read as the browser
//! reads files, asynchronously; the page's script may ask for the figure as PNG.

use super::WarpscopeApp;
use std::sync::Mutex;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// Validation errors the device raised outside any error scope (in a browser every GPU
/// call's error arrives so: [`crate::gpu::Gpu::checked`]).
static GPU_ERRORS: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Records an error the device raised outside any error scope.
pub fn record_gpu_error(error: String) {
    if let Ok(mut errors) = GPU_ERRORS.lock() {
        errors.push(error);
    }
}

/// The device's uncaptured errors so far.
pub fn gpu_errors() -> Vec<String> {
    GPU_ERRORS.lock().map(|e| e.clone()).unwrap_or_default()
}

/// Publishes the app's status, with the device's uncaptured errors, as
/// `window.warpscopeStatus` (a JSON string).
pub fn publish(app: &WarpscopeApp) {
    let mut status = app.page_status();
    status["gpu_errors"] = serde_json::json!(gpu_errors());
    if let Some(window) = web_sys::window() {
        let _ = js_sys::Reflect::set(&window, &"warpscopeStatus".into(), &status.to_string().into());
    }
}

/// A file dropped on the page, as read: its name and its bytes (or why they could not be).
type Dropped = (String, Result<Vec<u8>, String>);

/// The file dropped on the page, once the browser has read it.
static DROPPED: Mutex<Option<Dropped>> = Mutex::new(None);

/// Reads a file dropped on the page (a browser reads files asynchronously); the next
/// frames take it with [`take_dropped`].
pub fn read_dropped(file: egui::DroppedFileHandle) {
    wasm_bindgen_futures::spawn_local(async move {
        let name = file.path().display().to_string();
        let bytes = file.bytes_async().await;
        if let Ok(mut slot) = DROPPED.lock() {
            *slot = Some((name, bytes));
        }
    });
}

/// Offers `text` as if a file `name` holding it had been dropped on the page (a scene
/// carried in the address).
pub fn offer_dropped(name: &str, text: &str) {
    if let Ok(mut slot) = DROPPED.lock() {
        *slot = Some((name.to_string(), Ok(text.as_bytes().to_vec())));
    }
}

/// The dropped file the browser has finished reading, if any.
pub fn take_dropped() -> Option<Dropped> {
    DROPPED.lock().ok()?.take()
}

/// Says on the page, over the canvas (which a lost device no longer draws), that the GPU
/// device was lost, with a button that reloads the page without the `lose-device` drill.
pub fn device_lost(message: &str) {
    web_sys::console::error_1(&message.into());
    let shown = (|| -> Result<(), JsValue> {
        let window = web_sys::window().ok_or("no window")?;
        let document = window.document().ok_or("no document")?;
        let status = document.get_element_by_id("status").ok_or("the page has no #status")?;
        status.set_text_content(Some(message));
        status.set_attribute("class", "failed")?;
        let button = document.create_element("button")?;
        button.set_id("reload");
        button.set_text_content(Some("Reload"));
        let search = window.location().search()?;
        let again: Vec<&str> = search
            .trim_start_matches('?')
            .split('&')
            .filter(|p| !p.is_empty() && *p != "lose-device")
            .collect();
        let address = if again.is_empty() { "?".to_string() } else { format!("?{}", again.join("&")) };
        button.set_attribute("onclick", &format!("window.location.search = {address:?}"))?;
        let line_break: web_sys::Node = document.create_element("br")?.into();
        status.append_child(&line_break)?;
        status.append_child(&button)?;
        Ok(())
    })();
    if let Err(e) = shown {
        web_sys::console::error_1(&e);
    }
}

/// Offers `bytes` to the browser as a download named `name`.
pub fn download(name: &str, bytes: &[u8], mime: &str) {
    let made = (|| -> Result<(), JsValue> {
        let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
        let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
        let options = web_sys::BlobPropertyBag::new();
        options.set_type(mime);
        let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let link = document.create_element("a")?.dyn_into::<web_sys::HtmlAnchorElement>()?;
        link.set_href(&url);
        link.set_download(name);
        link.click();
        web_sys::Url::revoke_object_url(&url)
    })();
    if let Err(e) = made {
        web_sys::console::error_1(&e);
    }
}

/// Whether the page's script asked for the figure as PNG (`window.warpscopeRequest =
/// "png"`); the request is taken.
pub fn take_png_request() -> bool {
    let Some(window) = web_sys::window() else { return false };
    let key = JsValue::from_str("warpscopeRequest");
    let asked =
        js_sys::Reflect::get(&window, &key).ok().and_then(|v| v.as_string()).is_some_and(|v| v == "png");
    if asked {
        let _ = js_sys::Reflect::delete_property(&window, &key);
    }
    asked
}

/// Leaves a PNG of the figure for the page's script, as `window.warpscopePng` (bytes).
pub fn keep_png(bytes: &[u8]) {
    if let Some(window) = web_sys::window() {
        let _ = js_sys::Reflect::set(&window, &"warpscopePng".into(), &js_sys::Uint8Array::from(bytes));
    }
}

/// Leaves the figure's model (its panels, their data and labels, as JSON) for the page's
/// script, as `window.warpscopeFigure`: what a test compares with native's.
pub fn keep_figure(figure: &crate::figure::Figure) {
    let Ok(json) = serde_json::to_string(figure) else { return };
    if let Some(window) = web_sys::window() {
        let _ = js_sys::Reflect::set(&window, &"warpscopeFigure".into(), &json.into());
    }
}
