//! The shader files, embedded at build time from `shaders/lib/` (functions that kernels
//! import), `shaders/warps/` (a file per warp, imported like a library) and
//! `shaders/kernels/` (entry points), and the `#import name` resolver that
//! inlines a kernel's libraries. The list is read from the folders (`shaders/build.rs`).

use thiserror::Error;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderKind {
    /// Functions, types and constants other files import.
    Library,
    /// A compute or render entry point.
    Kernel,
}

#[derive(Clone, Copy, Debug)]
pub struct ShaderFile {
    /// The import name: the file name without `.wgsl`.
    pub name: &'static str,
    pub kind: ShaderKind,
    /// The folder of shaders/ it is in: `lib`, `warps` or `kernels`.
    pub folder: &'static str,
    pub text: &'static str,
}

/// Every shader file, libraries first, each folder in name order.
pub const FILES: &[ShaderFile] = include!(concat!(env!("OUT_DIR"), "/shader_files.rs"));

/// Kernels that call functions generated per scene (`canonical_point`, `warp`,
/// `point_value`, `user_fn`, `form`), so they validate only once those are appended.
pub const NEEDS_GENERATED: &[&str] = &["sample", "sweep", "integrate", "evaluate", "stability"];

/// Global names that code generated per scene defines next to the library.
pub const GENERATED_NAMES: &[&str] = &[
    "canonical_point",
    "warp",
    "point_value",
    "f_typed",
    "user_fn",
    "form",
    "ws_guard",
    "ws_guard_tripped",
    "Stored",
    "stored",
    "prepare_sampler",
];

#[derive(Clone, Debug, Error, PartialEq)]
#[error("no shader file is named `{0}`")]
pub struct UnknownShader(pub String);

pub fn text(name: &str) -> Result<&'static str, UnknownShader> {
    FILES.iter().find(|f| f.name == name).map(|f| f.text).ok_or_else(|| UnknownShader(name.into()))
}

/// Inlines `#import` lines depth-first, each file once.
pub fn resolve_imports(entry: &str) -> Result<String, UnknownShader> {
    resolve_imports_with(entry, &[])
}

/// `entry` with its imports inlined, then each of `more` (a scene's warps) with theirs,
/// each file once.
pub fn resolve_imports_with(entry: &str, more: &[&str]) -> Result<String, UnknownShader> {
    fn visit(name: &str, seen: &mut Vec<String>, out: &mut String) -> Result<(), UnknownShader> {
        if seen.iter().any(|s| s == name) {
            return Ok(());
        }
        seen.push(name.into());
        for line in text(name)?.lines() {
            match line.trim().strip_prefix("#import ") {
                Some(import) => visit(import.trim(), seen, out)?,
                None => {
                    out.push_str(line);
                    out.push('\n');
                }
            }
        }
        Ok(())
    }
    let (mut out, mut seen) = (String::new(), Vec::new());
    for name in std::iter::once(&entry).chain(more) {
        visit(name, &mut seen, &mut out)?;
    }
    Ok(out)
}

/// Every name declared at the top level of a library or of a kernel composed per scene
/// ([`NEEDS_GENERATED`], where a user's snippet may be composed in), plus
/// [`GENERATED_NAMES`]: the names a snippet may not reuse. Read from the text (declarations
/// start a line), since kernels do not parse without their generated functions.
pub fn global_names() -> Vec<String> {
    let mut names: Vec<String> = GENERATED_NAMES.iter().map(|n| n.to_string()).collect();
    let composed =
        FILES.iter().filter(|f| f.kind == ShaderKind::Library || NEEDS_GENERATED.contains(&f.name));
    for file in composed {
        for line in file.text.lines() {
            let mut words = line.split_whitespace().skip_while(|w| w.starts_with('@'));
            let keyword = words.next().unwrap_or_default();
            let declares = ["fn", "const", "struct", "alias", "override"].contains(&keyword)
                || keyword == "var"
                || keyword.starts_with("var<");
            if !declares || line.starts_with(char::is_whitespace) {
                continue;
            }
            // `var<storage, read> name`: the address space may hold a space.
            let rest = if keyword.starts_with("var<") && !keyword.ends_with('>') {
                words.skip_while(|w| !w.ends_with('>')).nth(1)
            } else {
                words.next()
            };
            let name: String =
                rest.unwrap_or_default().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if !name.is_empty() {
                names.push(name);
            }
        }
    }
    names.sort();
    names.dedup();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_in_the_folders_is_embedded_once() {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");
        let mut on_disk = Vec::new();
        for (folder, kind) in
            [("lib", ShaderKind::Library), ("warps", ShaderKind::Library), ("kernels", ShaderKind::Kernel)]
        {
            for entry in std::fs::read_dir(format!("{root}/{folder}")).expect("the folder exists") {
                let path = entry.expect("readable").path();
                if path.extension().is_some_and(|e| e == "wgsl") {
                    on_disk.push((path.file_stem().unwrap().to_string_lossy().into_owned(), kind));
                }
            }
        }
        on_disk.sort_by(|a, b| a.0.cmp(&b.0));
        let mut embedded: Vec<(String, ShaderKind)> =
            FILES.iter().map(|f| (f.name.to_string(), f.kind)).collect();
        embedded.sort_by(|a, b| a.0.cmp(&b.0));
        assert_eq!(on_disk, embedded);
        for name in NEEDS_GENERATED {
            assert_eq!(
                FILES.iter().find(|f| f.name == *name).map(|f| f.kind),
                Some(ShaderKind::Kernel),
                "{name}"
            );
        }
    }

    #[test]
    fn kernels_import_libraries_only() {
        for file in FILES {
            for line in file.text.lines() {
                if let Some(import) = line.trim().strip_prefix("#import ") {
                    let imported = FILES.iter().find(|f| f.name == import.trim());
                    assert_eq!(
                        imported.map(|f| f.kind),
                        Some(ShaderKind::Library),
                        "{} imports {import}",
                        file.name
                    );
                }
            }
        }
    }

    /// The warps read their parameters from a private copy (`warp_params`, see
    /// shaders/lib/warps.wgsl) that each kernel importing them fills first.
    #[test]
    fn kernels_that_import_warps_copy_their_parameters() {
        for file in FILES.iter().filter(|f| f.kind == ShaderKind::Kernel) {
            if file.text.lines().any(|l| l.trim() == "#import warps") {
                let main = file.text.split("fn main(").nth(1).unwrap_or_default();
                let body = main.split_once('{').map(|(_, b)| b).unwrap_or_default();
                let first = body.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with("//"));
                assert_eq!(
                    first,
                    Some("warp_params = params.warp;"),
                    "{}: main starts with {first:?}",
                    file.name
                );
            }
        }
    }

    #[test]
    fn global_names_include_bindings_functions_and_structs() {
        let names = global_names();
        for expected in ["pcg4d", "SamplerConfig", "canonical_point", "main"] {
            assert!(names.iter().any(|n| n == expected), "{expected} missing from {names:?}");
        }
    }

    /// WGSL's built-in sin and cos are promised only to 2^-11 absolute (SwiftShader errs by
    /// 1e-4): every shader calls trig.wgsl's instead.
    #[test]
    fn no_shader_calls_the_built_in_sine_or_cosine() {
        let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
        for file in FILES {
            for (n, line) in file.text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or_default();
                for name in ["sin", "cos", "tan"] {
                    let called = code.match_indices(name).any(|(at, _)| {
                        let before = code[..at].chars().next_back();
                        code[at + name.len()..].trim_start().starts_with('(') && !before.is_some_and(word)
                    });
                    assert!(
                        !called,
                        "shaders/{}/{}.wgsl:{}: {name}(...): use trig.wgsl",
                        file.folder,
                        file.name,
                        n + 1
                    );
                }
            }
        }
    }
}
