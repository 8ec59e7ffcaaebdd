//! Embeds every shader: `shaders/lib/*.wgsl` (functions kernels import),
//! `shaders/warps/*.wgsl` (a file per warp, imported as a library) and
//! `shaders/kernels/*.wgsl` (entry points), listed from the folders, so adding a file is
//! all it takes.

use std::{env, fs, path::Path};

fn main() {
    // The checkout being built, as cargo says when it runs the script: `env!` would be the
    // checkout the script was compiled in, which a target folder shared between checkouts
    // keeps (and would embed that one's shaders).
    let manifest = env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let root = Path::new(&manifest).join("shaders");
    println!("cargo:rerun-if-changed={}", root.display());
    // A shader anywhere else would be silently left out: refuse it.
    for entry in fs::read_dir(&root).unwrap_or_else(|e| panic!("{}: {e}", root.display())) {
        let path = entry.expect("readable directory entry").path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        if path.extension().is_some_and(|e| e == "wgsl")
            || (path.is_dir() && !["lib", "warps", "kernels"].contains(&name.as_str()))
        {
            panic!(
                "{}: shaders go in shaders/lib/ (imported), shaders/warps/ (a warp each) or shaders/kernels/ (entry points)",
                path.display()
            );
        }
    }
    let mut names: Vec<String> = Vec::new();
    let mut entries = Vec::new();
    for (folder, kind) in [("lib", "Library"), ("warps", "Library"), ("kernels", "Kernel")] {
        let dir = root.join(folder);
        println!("cargo:rerun-if-changed={}", dir.display());
        let mut files: Vec<_> = fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("readable directory entry").path())
            .collect();
        if let Some(stray) = files.iter().find(|p| p.is_dir() || p.extension().is_none_or(|e| e != "wgsl")) {
            panic!("{}: only .wgsl files belong in shaders/{folder}/", stray.display());
        }
        files.sort();
        for path in files {
            println!("cargo:rerun-if-changed={}", path.display());
            let name = path.file_stem().expect("a file name").to_string_lossy().into_owned();
            if names.contains(&name) {
                panic!(
                    "{}: `{name}` is both a library and a kernel; import names must be unique",
                    path.display()
                );
            }
            names.push(name.clone());
            entries.push(format!(
                "    ShaderFile {{ name: {name:?}, kind: ShaderKind::{kind}, folder: {folder:?}, text: include_str!({:?}) }},\n",
                path.display().to_string()
            ));
        }
    }
    let out = Path::new(&env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("shader_files.rs");
    fs::write(out, format!("&[\n{}]", entries.concat())).expect("OUT_DIR is writable");
}
