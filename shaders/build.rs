//! Embeds every shader: `shaders/lib/*.wgsl` (functions kernels import) and
//! `shaders/kernels/*.wgsl` (entry points), listed from the folders, so adding a file is
//! all it takes.

use std::{env, fs, path::Path};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut entries = Vec::new();
    for (folder, kind) in [("lib", "Library"), ("kernels", "Kernel")] {
        let dir = root.join(folder);
        println!("cargo:rerun-if-changed={}", dir.display());
        let mut files: Vec<_> = fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("readable directory entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "wgsl"))
            .collect();
        files.sort();
        for path in files {
            println!("cargo:rerun-if-changed={}", path.display());
            let name = path.file_stem().expect("a file name").to_string_lossy().into_owned();
            entries.push(format!(
                "    ShaderFile {{ name: {name:?}, kind: ShaderKind::{kind}, text: include_str!({:?}) }},\n",
                path.display().to_string()
            ));
        }
    }
    let out = Path::new(&env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("shader_files.rs");
    fs::write(out, format!("&[\n{}]", entries.concat())).expect("OUT_DIR is writable");
}
