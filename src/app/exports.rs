//! The window's exports: the scene file, the figure as PNG and the samples as .npy,
//! under a name that overwrites nothing.

use super::WarpscopeApp;
use crate::scene::Scene;

impl WarpscopeApp {
    /// Writes the scene the panel describes, typed snippets included.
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
