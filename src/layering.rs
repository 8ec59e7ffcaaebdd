//! The modules' layers, lowest first. A module may use the modules of lower layers only:
//! no `crate::` path runs sideways or back up, so the modules form no cycle. The test
//! reads every `crate::NAME` in every source file, and finds anyhow in cli/ and app/ only
//! (the library's errors are typed).

/// Layers, lowest first; the modules of one layer do not use each other.
pub const LAYERS: &[&[&str]] = &[
    &["sampling", "numeric", "shaders"],
    &["snippet"],
    &["warp"],
    &["stats"],
    &["gpu"],
    &["typed", "stability"],
    &["integrate"],
    &["scene", "check"],
    &["figure", "bench"],
    &["session"],
    &["export"],
    &["app"],
    &["cli", "web"],
    &["layout"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

#[test]
fn no_module_uses_a_module_above_it_or_beside_it() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let root = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let modules: Vec<String> = root
        .lines()
        .map(str::trim)
        .filter_map(|l| {
            // `mod x;`, `pub mod x;`, `pub(crate) mod x;`, ...
            let rest = l.strip_prefix("pub").map_or(l, |r| r.trim_start_matches(|c| c != ' ').trim_start());
            rest.strip_prefix("mod ").map(|m| m.trim_end_matches(';').trim().to_string())
        })
        .filter(|m| m != "layering")
        .collect();
    let unplaced: Vec<&String> = modules.iter().filter(|m| layer_of(m).is_none()).collect();
    assert!(unplaced.is_empty(), "modules in no layer: {unplaced:?}");

    let mut files = Vec::new();
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    let mut upward = Vec::new();
    let mut untyped = Vec::new();
    for path in files {
        let relative = path.strip_prefix(&src).unwrap();
        let owner = relative.iter().next().unwrap().to_string_lossy().trim_end_matches(".rs").to_string();
        let Some(from) = layer_of(&owner) else { continue };
        let text = std::fs::read_to_string(&path).unwrap();
        // The library's errors are typed; anyhow's context is for the command line and window.
        if !["cli", "app", "layering"].contains(&owner.as_str()) && text.contains("anyhow") {
            untyped.push(relative.display().to_string());
        }
        if text.contains("super::super") {
            upward.push(format!(
                "{}: super::super:: hides which module it uses; name it by crate::",
                relative.display()
            ));
        }
        let mut rest = text.as_str();
        while let Some(at) = rest.find("crate::") {
            let line = text[..text.len() - rest.len() + at].matches('\n').count() + 1;
            rest = &rest[at + "crate::".len()..];
            for target in used_modules(rest) {
                if target == owner || !modules.contains(&target) {
                    continue;
                }
                if layer_of(&target).is_some_and(|to| to >= from) {
                    upward.push(format!("{}:{line}: {owner} uses {target}", relative.display()));
                }
            }
        }
    }
    assert!(upward.is_empty(), "uses that run up or sideways:\n{}", upward.join("\n"));
    assert!(untyped.is_empty(), "anyhow outside cli/ and app/: {untyped:?}");
}

/// The top-level modules a path that follows `crate::` names: one, or for `{a, b::{c, d}}`
/// (over any number of lines) each first segment of the group.
fn used_modules(after: &str) -> Vec<String> {
    let ident = |s: &str| s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect::<String>();
    let Some(group) = after.strip_prefix('{') else { return vec![ident(after)] };
    let mut depth = 0;
    let mut items = vec![String::new()];
    for c in group.chars() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => items.push(String::new()),
            _ => {}
        }
        if depth == 0 && c != ',' && c != '}' {
            items.last_mut().expect("one item at least").push(c);
        }
    }
    items.iter().map(|i| ident(i.trim())).filter(|i| !i.is_empty() && i != "self").collect()
}

#[test]
fn groups_over_lines_and_nested_groups_are_read() {
    assert_eq!(used_modules("gpu::Gpu;"), ["gpu"]);
    assert_eq!(
        used_modules("{\n    figure::Figure,\n    gpu::{Gpu, GpuError},\n    scene,\n};"),
        ["figure", "gpu", "scene"]
    );
}

/// Every shader library has its CPU twin under the same name (`shaders/lib/X.wgsl` beside
/// `src/LAYER/X.rs`, a warp's `shaders/warps/X.wgsl` beside `src/warp/kinds/X.rs`); the
/// tables generated on the CPU name the file that writes them.
#[test]
fn every_shader_library_has_a_twin_of_its_name() {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let generated = [("halton_digits", "sampling/halton.rs"), ("sobol_matrices", "sampling/sobol.rs")];
    for file in crate::shaders::FILES.iter().filter(|f| f.kind == crate::shaders::ShaderKind::Library) {
        let twin = match generated.iter().find(|(name, _)| *name == file.name) {
            Some((_, writer)) => vec![src.join(writer)],
            // A warp's shader and its file in the warp layer's registry.
            None if file.folder == "warps" => vec![src.join("warp/kinds").join(format!("{}.rs", file.name))],
            None => LAYERS
                .iter()
                .flat_map(|layer| layer.iter())
                .map(|module| src.join(module).join(format!("{}.rs", file.name)))
                .filter(|path| path.exists())
                .collect(),
        };
        assert!(
            twin.len() == 1 && twin[0].exists(),
            "shaders/{}/{}.wgsl has no CPU twin src/LAYER/{}.rs: {twin:?}",
            file.folder,
            file.name,
            file.name
        );
    }
}
