//! The crate is a stack of layers, one folder each (the map is the crate doc, src/lib.rs):
//! a module may use its own layer and the layers below it, never one above or beside it.
//! This test reads every file under `src/<layer>/`, takes each `crate::<layer>` path in its
//! code (`use crate::…` lines, grouped `use crate::{…}` imports and paths in expressions;
//! comments are skipped, so docs may mention the layers that call a module) and fails
//! naming the file, the line and the offending import.
use std::path::{Path, PathBuf};

/// The layers, lowest first, with their rank: a layer may use the layers of lower rank.
/// Layers of equal rank are independent of each other.
const LAYERS: [(&str, u32); 12] = [
    ("base", 0),
    ("io", 1),
    ("kinematics", 2),
    ("segmentation", 3),
    ("baselines", 4),
    ("pipeline", 5),
    ("evaluation", 6),
    ("cluster", 7),
    ("synth", 7),
    ("glove", 8),
    ("tools", 9),
    ("api", 10),
];

fn rank(layer: &str) -> Option<u32> {
    LAYERS.iter().find(|(l, _)| *l == layer).map(|&(_, r)| r)
}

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

/// The code of a line: everything before a `//` comment.
fn code(line: &str) -> &str {
    line.find("//").map_or(line, |i| &line[..i])
}

/// The layers a piece of code names as `crate::<layer>`, including those of a grouped
/// `crate::{a::…, b::{…}}` import (its top-level names only).
fn named_layers(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().next_back();
        rest = &rest[i + "crate::".len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue; // e.g. `handseg_crate::` or `$crate::`
        }
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0usize;
            let mut name = String::new();
            let mut at_start = true;
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => at_start = true,
                    c if depth == 0 && at_start && (c.is_alphanumeric() || c == '_') => name.push(c),
                    _ if depth == 0 && at_start && !name.is_empty() => {
                        out.push(std::mem::take(&mut name));
                        at_start = false;
                    }
                    _ => {}
                }
            }
            if !name.is_empty() {
                out.push(name);
            }
        } else {
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            out.push(name);
        }
    }
    out
}

/// Offending imports of the layer files under `src`: `file:line: message`.
fn offences(src: &Path) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut out = Vec::new();
    for file in files {
        let rel = file.strip_prefix(src).unwrap_or(&file);
        let Some(first) = rel.components().next().and_then(|c| c.as_os_str().to_str()) else { continue };
        if rel.components().count() == 1 || first == "bin" {
            continue; // lib.rs (the map) and the command line stand on top of every layer
        }
        let Some(own) = rank(first) else {
            out.push(format!("{}: folder src/{first}/ is not a layer of tests/layers.rs", rel.display()));
            continue;
        };
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        // Grouped imports may span lines: join each `use crate::{` … `};` into one.
        let mut pending: Option<(usize, String)> = None;
        for (k, line) in text.lines().enumerate() {
            let c = code(line);
            let (at, joined) = match pending.take() {
                Some((at, mut acc)) => {
                    acc.push_str(c);
                    (at, acc)
                }
                None => (k + 1, c.to_string()),
            };
            if joined.contains("crate::{") && !joined.contains(';') {
                pending = Some((at, joined));
                continue;
            }
            for layer in named_layers(&joined) {
                match rank(&layer) {
                    Some(r) if layer == first || r < own => {}
                    Some(_) => out.push(format!(
                        "{}:{at}: the {first} layer uses crate::{layer}, a layer above or beside it: {}",
                        rel.display(),
                        joined.trim()
                    )),
                    None => out.push(format!("{}:{at}: crate::{layer} is not a layer: {}", rel.display(), joined.trim())),
                }
            }
        }
    }
    out
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let bad = offences(&src);
    assert!(bad.is_empty(), "layering broken:\n{}", bad.join("\n"));
}

#[test]
fn lib_rs_declares_exactly_the_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let lib = std::fs::read_to_string(src.join("lib.rs")).expect("lib.rs");
    let mut declared: Vec<&str> = lib.lines().filter_map(|l| l.trim().strip_prefix("pub mod ")).map(|m| m.trim_end_matches(';')).collect();
    declared.sort_unstable();
    let mut layers: Vec<&str> = LAYERS.iter().map(|&(l, _)| l).collect();
    layers.sort_unstable();
    assert_eq!(declared, layers, "src/lib.rs and tests/layers.rs disagree on the layers");
}

#[test]
fn the_checker_finds_upward_imports() {
    assert_eq!(named_layers("use crate::pipeline::Params;"), ["pipeline"]);
    assert_eq!(named_layers("use crate::{io::graspdb14::{Trial, X}, kinematics::features};"), ["io", "kinematics"]);
    assert_eq!(named_layers("let x = crate::evaluation::measures::f(crate::base::interval::I);"), ["evaluation", "base"]);
    assert_eq!(named_layers("handseg_crate::x $crate::y"), Vec::<String>::new());
    assert_eq!(code("let a = 1; // crate::api"), "let a = 1; ");
    // A scratch crate with one upward import.
    let dir = std::env::temp_dir().join(format!("handseg-layers-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("segmentation")).unwrap();
    std::fs::create_dir_all(dir.join("evaluation")).unwrap();
    std::fs::create_dir_all(dir.join("misc")).unwrap();
    std::fs::write(dir.join("segmentation/a.rs"), "use crate::base::interval::Interval;\nuse crate::{\n    io::x,\n    evaluation::measures,\n};\n").unwrap();
    std::fs::write(dir.join("evaluation/b.rs"), "use crate::segmentation::a; // fine\nfn f() { crate::cluster::g() }\n").unwrap();
    std::fs::write(dir.join("misc/c.rs"), "").unwrap();
    let mut found = offences(&dir);
    found.sort();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(found.len(), 3, "{found:#?}");
    assert!(found[0].starts_with("evaluation/b.rs:2: the evaluation layer uses crate::cluster"), "{found:#?}");
    assert!(found[1].starts_with("misc/c.rs: folder src/misc/ is not a layer"), "{found:#?}");
    assert!(found[2].starts_with("segmentation/a.rs:2: the segmentation layer uses crate::evaluation"), "{found:#?}");
}
