//! The core knows nothing of the browser: only the browser face, `src/api/`, may name the
//! binding crates (docs/architecture.md, "pure core, thin skin").
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("read src dir").flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn only_the_api_uses_the_browser_bindings() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    assert!(files.len() > 2, "found only {files:?}");
    let offenders: Vec<_> = files
        .iter()
        .filter(|p| !p.starts_with(src.join("api")))
        .filter(|p| {
            let text = std::fs::read_to_string(p).unwrap_or_default();
            ["wasm_bindgen", "js_sys", "web_sys"].iter().any(|w| text.contains(w))
        })
        .collect();
    assert!(offenders.is_empty(), "browser bindings used outside src/api/: {offenders:?}");
}
