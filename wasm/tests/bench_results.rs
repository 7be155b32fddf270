//! The committed results of the peer harness (`bench/results/`, docs/baselines.md) are what the one
//! scorer makes of the committed predictions: rescoring `predictions.jsonl` gives
//! `table.md` exactly and the same summaries as `scores.json`. Rerun the scorer alone with
//! `handseg score bench/results/predictions.jsonl --json bench/results/scores.json
//! --markdown bench/results/table.md` after a change to the scorer.
use handseg::evaluation::scoreboard::{markdown, score_jsonl, Scores};
use std::path::PathBuf;

#[test]
fn committed_table_is_the_scorers_output() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../bench/results");
    let Ok(text) = std::fs::read_to_string(dir.join("predictions.jsonl")) else {
        println!("skipped: bench/results/predictions.jsonl not found (run npm run bench:peers)");
        return;
    };
    let scores = score_jsonl(&text).unwrap();
    let table = std::fs::read_to_string(dir.join("table.md")).unwrap();
    assert_eq!(markdown(&scores), table, "bench/results/table.md is stale: rescore the predictions");
    let saved: Scores = serde_json::from_str(&std::fs::read_to_string(dir.join("scores.json")).unwrap()).unwrap();
    assert_eq!(saved.format, scores.format);
    assert_eq!(saved.sets.len(), scores.sets.len());
    for (a, b) in saved.sets.iter().zip(&scores.sets) {
        assert_eq!((&a.set, a.trials, a.methods.len()), (&b.set, b.trials, b.methods.len()));
        for (m, n) in a.methods.iter().zip(&b.methods) {
            assert_eq!((&m.method, m.trials), (&n.method, n.trials));
            assert!((m.covering.mean - n.covering.mean).abs() < 1e-9, "{}", m.method);
            assert!((m.overlap_union.mean - n.overlap_union.mean).abs() < 1e-9, "{}", m.method);
        }
    }
    // Every set has the reference's trials scored for each of our methods.
    for s in &scores.sets {
        for m in ["paper", "paper-nr", "handseg", "voegele", "speed"] {
            let row = s.methods.iter().find(|r| r.method == m).unwrap_or_else(|| panic!("{m} missing in {}", s.set));
            assert_eq!(row.trials, s.trials, "{m} in {}", s.set);
        }
    }
}
