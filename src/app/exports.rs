//! The window's exports: the scene file, the figure as PNG and the samples as .npy,
//! under a name that overwrites nothing.

use super::WarpscopeApp;
use crate::scene::Scene;

impl WarpscopeApp {
    /// Writes the scene the panel describes, typed snippets included.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn save_scene(&mut self, path: &str) {
        let Some(session) = &self.session else { return };
        self.status = match self.controls.scene(session.scene()) {
            Ok(scene) => match std::fs::write(path, scene.to_toml()) {
                Ok(()) => format!("wrote {path}"),
                Err(e) => format!("saving {path} failed: {e}"),
            },
            Err(e) => format!("not saved: {e}"),
        };
    }

    /// Where an export goes: the panel's file name (its extension replaced), else
    /// `warpscope-SCENE-seedS.EXT` in the export directory; a file already there is never
    /// overwritten: the name gains -2, -3, ...
    pub(super) fn export_path(&self, scene: &Scene, ext: &str) -> std::path::PathBuf {
        let named = self.controls.export_name.trim();
        let base = if named.is_empty() {
            let dir = self.options.export_dir.clone().unwrap_or_default();
            dir.join(format!("warpscope-{}-seed{}.{ext}", scene.name, scene.seed))
        } else {
            std::path::PathBuf::from(named).with_extension(ext)
        };
        free_path(&base)
    }

    #[cfg(not(target_arch = "wasm32"))]
    pub(super) fn export(&mut self, png: bool) {
        let Some(session) = &self.session else { return };
        let scene = session.scene();
        let result = if png {
            let path = self.export_path(scene, "png");
            crate::session::render_scene(&self.gpu, scene, 1600, 900).map_err(anyhow::Error::from).and_then(
                |fig| {
                    let meta = crate::figure::render::scene_metadata(scene, &self.gpu.describe());
                    crate::figure::render::write_png(&path, fig.width, fig.height, &fig.rgba, &meta)?;
                    Ok(path)
                },
            )
        } else {
            // Every sample drawn so far, read from the GPU buffer once, on request.
            let path = self.export_path(scene, "npy");
            let count = session.count();
            session.buffer().read(&self.gpu, 0, count).map_err(anyhow::Error::from).and_then(|samples| {
                let mut w =
                    crate::export::SampleWriter::create(&path, count as u64, scene.warp.dims() as usize)?;
                w.write(&samples)?;
                w.finish()?;
                Ok(path)
            })
        };
        self.status = match result {
            Ok(path) => format!("wrote {}", path.display()),
            Err(e) => format!("export failed: {e:#}"),
        };
    }
}

/// `path`, or the first of path-2, path-3, ... that does not exist.
pub fn free_path(path: &std::path::Path) -> std::path::PathBuf {
    if !path.exists() {
        return path.to_path_buf();
    }
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = path.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    (2..)
        .map(|k| path.with_file_name(format!("{stem}-{k}{ext}")))
        .find(|p| !p.exists())
        .expect("some name is free")
}

/// A page's export on its way: the bytes of a file to download, ready once the GPU's work
/// behind them has been read back.
#[cfg(target_arch = "wasm32")]
pub(super) struct PendingDownload {
    pub(super) name: String,
    pub(super) mime: &'static str,
    /// For the page's script (`window.warpscopePng`) rather than a download.
    pub(super) to_page: bool,
    pub(super) bytes: std::pin::Pin<Box<dyn Future<Output = Result<Vec<u8>, String>> + Send>>,
}

#[cfg(target_arch = "wasm32")]
impl WarpscopeApp {
    /// The scene the panel describes, as a download named after the panel's file name.
    pub(super) fn save_scene(&mut self, path: &str) {
        let Some(session) = &self.session else { return };
        self.status = match self.controls.scene(session.scene()) {
            Ok(scene) => {
                let name = download_name(path, "toml");
                super::browser::download(&name, scene.to_toml().as_bytes(), "application/toml");
                format!("downloaded {name}")
            }
            Err(e) => format!("not saved: {e}"),
        };
    }

    /// The figure shown (PNG, drawn offscreen as `render` draws it) or the samples drawn so
    /// far (.npy), as a download once the GPU's work is read back.
    pub(super) fn export(&mut self, png: bool) {
        self.start_export(png, false);
    }

    /// Starts an export; `to_page` keeps a PNG for the page's script instead.
    pub(super) fn start_export(&mut self, png: bool, to_page: bool) {
        let Some(session) = &self.session else { return };
        let scene = session.scene().clone();
        let gpu = self.gpu.clone();
        let buffer = crate::gpu::sampling::SampleBuffer {
            buffer: session.buffer().buffer.clone(),
            capacity: session.buffer().capacity,
            layout: session.buffer().layout,
        };
        let ext = if png { "png" } else { "npy" };
        let name = self.export_path(&scene, ext).file_name().map(|n| n.to_string_lossy().into_owned());
        let name = name.unwrap_or_else(|| format!("warpscope.{ext}"));
        let (figure, count, named) = (session.figure().clone(), session.count(), name.clone());
        let bytes: std::pin::Pin<Box<dyn Future<Output = Result<Vec<u8>, String>> + Send>> = if png {
            Box::pin(async move {
                use crate::figure::render::{MeshPipeline, encode_png, render_figure_async, scene_metadata};
                let (width, height) = (1600, 900);
                let pixels =
                    render_figure_async(&gpu, &figure, Some(&buffer), width, height, MeshPipeline::Own)
                        .await
                        .map_err(|e| e.to_string())?;
                let meta = scene_metadata(&scene, &gpu.describe());
                let mut out = Vec::new();
                encode_png(&mut out, &named, width, height, &pixels.rgba, &meta)
                    .map_err(|e| e.to_string())?;
                Ok(out)
            })
        } else {
            Box::pin(async move {
                let bytes = crate::gpu::readback::read_buffer_range_async(
                    &gpu,
                    &buffer.buffer,
                    0,
                    count as u64 * buffer.layout.bytes(),
                )
                .await
                .map_err(|e| e.to_string())?;
                let samples = buffer.layout.expand(&bytes);
                crate::export::npy_bytes(&named, &samples, scene.warp.dims() as usize)
                    .map_err(|e| e.to_string())
            })
        };
        let mime = if png { "image/png" } else { "application/octet-stream" };
        self.download = Some(PendingDownload { name, mime, to_page, bytes });
        self.status = "exporting...".into();
    }

    /// Hands a finished export to the page.
    pub(super) fn take_in_download(&mut self) {
        let Some(pending) = self.download.as_mut() else { return };
        let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
        let std::task::Poll::Ready(result) = pending.bytes.as_mut().poll(&mut cx) else { return };
        let pending = self.download.take().expect("polled");
        self.status = match result {
            Ok(bytes) if pending.to_page => {
                super::browser::keep_png(&bytes);
                String::new()
            }
            Ok(bytes) => {
                super::browser::download(&pending.name, &bytes, pending.mime);
                format!("downloaded {}", pending.name)
            }
            Err(e) => format!("export failed: {e}"),
        };
    }
}

/// The file name a download takes from the panel's path (its extension replaced).
#[cfg(target_arch = "wasm32")]
fn download_name(path: &str, ext: &str) -> String {
    let name = std::path::Path::new(path).with_extension(ext);
    name.file_name().map_or_else(|| format!("warpscope.{ext}"), |n| n.to_string_lossy().into_owned())
}
