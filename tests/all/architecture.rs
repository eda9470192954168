//! ARCHITECTURE.md stays true: every source file of the four crates (and
//! every folder of modules) is named there, as `name.rs` or `name/`.

use std::path::Path;

/// The module files and folders under `dir`: (path shown, name to find).
fn sources(dir: &Path, out: &mut Vec<(String, String)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let shown = path.display().to_string();
        if path.is_dir() {
            out.push((shown, format!("{name}/")));
            sources(&path, out);
        } else if name.ends_with(".rs") && !["lib.rs", "mod.rs", "main.rs", "tests.rs"].contains(&name.as_str()) {
            out.push((shown, name));
        }
    }
}

#[test]
fn architecture_names_every_module() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut missing = Vec::new();
    for krate in ["src", "dyn-symbolic/src", "dyn-macros/src", "dyn-runtime/src"] {
        let mut files = Vec::new();
        sources(&root.join(krate), &mut files);
        for (shown, f) in files {
            let stem = f.trim_end_matches('/').trim_end_matches(".rs");
            let named = text.contains(&format!("`{f}`"))
                || text.contains(&format!("{f}`"))
                || text.contains(&format!("`{stem}`"))
                || text.contains(&format!("`{stem}/"))
                || text.contains(&format!("/{f}"));
            if !named {
                missing.push(shown);
            }
        }
    }
    assert!(missing.is_empty(), "ARCHITECTURE.md does not name: {}", missing.join(", "));
}
