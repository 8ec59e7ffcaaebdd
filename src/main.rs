//! The `warpscope` binary: the command line lives in the library (`warpscope::cli`).

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    warpscope::cli::main()
}

/// In a browser the binary is the page (web/index.html loads it): it starts the app.
#[cfg(target_arch = "wasm32")]
fn main() {
    wasm_bindgen_futures::spawn_local(async {
        if let Err(e) = warpscope::web::start().await {
            web_sys::console::error_1(&e);
        }
    });
}
