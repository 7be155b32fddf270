//! `data/demo` is what the generator makes today: `handseg generate --out data/demo --demo`
//! (seed 1; docs/synthetic.md) gives the same bytes, trial and annotation files alike, so
//! the demo figures in the docs and the e2e tests are measured on the current generator.
use handseg::synth::{demo_plan, generate_trial};
use std::path::PathBuf;

#[test]
fn data_demo_equals_the_generators_demo() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data/demo");
    if !dir.is_dir() {
        println!("skipped: data/demo not found");
        return;
    }
    let plan = demo_plan(1);
    let mut expected = Vec::new();
    for k in 0..plan.len() {
        let t = generate_trial(&plan, k).expect("every demo trial is generated");
        let annot = t.annotation_text();
        for (name, text) in [(t.trial.name.clone(), t.trial_text.clone()), (t.annotation_name(), annot)] {
            let path = dir.join(&name);
            let on_disk = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(on_disk == text, "{name} differs from the generator's: regenerate with `handseg generate --out data/demo --demo`");
            expected.push(name);
        }
    }
    let mut present: Vec<String> = std::fs::read_dir(&dir)
        .expect("data/demo is readable")
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n.ends_with(".txt"))
        .collect();
    present.sort();
    expected.sort();
    assert_eq!(present, expected, "data/demo holds exactly the demo's trials and annotations");
}
