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
    &["export"],
    &["app"],
    &["cli"],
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
        .filter_map(|l| l.trim().strip_prefix("pub mod ").or_else(|| l.trim().strip_prefix("mod ")))
        .map(|m| m.trim_end_matches(';').to_string())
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
        for (n, line) in text.lines().enumerate() {
            let mut rest = line;
            while let Some(at) = rest.find("crate::") {
                rest = &rest[at + "crate::".len()..];
                let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                let target = if name.is_empty() {
                    // `crate::{a, b}`: every module named in the braces.
                    rest.strip_prefix('{').and_then(|r| r.split('}').next()).unwrap_or_default().to_string()
                } else {
                    name
                };
                for target in target.split(',').map(|t| t.trim().split("::").next().unwrap_or_default()) {
                    if target == owner || !modules.iter().any(|m| m == target) {
                        continue;
                    }
                    if layer_of(target).is_some_and(|to| to >= from) {
                        upward.push(format!("{}:{}: {owner} uses {target}", relative.display(), n + 1));
                    }
                }
            }
        }
    }
    assert!(upward.is_empty(), "uses that run up or sideways:\n{}", upward.join("\n"));
    assert!(untyped.is_empty(), "anyhow outside cli/ and app/: {untyped:?}");
}
