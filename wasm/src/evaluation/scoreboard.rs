//! The one scorer of the side-by-side comparison (docs/baselines.md, "The comparison"): predictions of
//! any method — ours, the baselines, the Python peers — in one shared format, scored
//! against the reference with the paper's measures (§6.2) and the field's, into one
//! table (markdown) and one JSON document the evaluation view can load.
//!
//! **Input: JSON lines** ([`PredictionLine`]), one object per line:
//! `{"set": "real", "trial": "01_11_ex03-rad-004-grasp-su04.txt", "method": "handseg",
//!   "frames": 282, "cuts": [17, 76, 163, 231], "first_call_s": 0.004, "warm_s": 0.003,
//!   "peak_heap_bytes": 812345}`.
//! - `cuts` are boundary positions `p` in `(0, frames)`, strictly ascending: a cut `p`
//!   lies between the 1-based frames `p` and `p + 1` — `p` is the 1-based number of the
//!   last frame before the cut, which is also the 0-based index of the first frame after
//!   it (what ruptures and ClaSP return, without ruptures' final `n`).
//! - The method `reference` holds the annotation's cuts (rests and grasps' bounds,
//!   paper §6.2); every other line of the same `set` and `trial` is scored against it.
//! - `set` groups trials (default `""`); `first_call_s`, `warm_s`, `peak_heap_bytes` and
//!   `error` are optional. A line with `error` counts as a failed trial of its method.
//! - A line `{"meta": {…}}` carries free-form facts (machine, versions, data); the
//!   objects of all meta lines are merged into [`Scores::meta`].
//!
//! **Measures per trial** ([`TrialScore`]), on the partitions of `[0, frames)` by the cuts:
//! - paper §6.2 ([`crate::evaluation::measures`]): overlap union ratio per reference interval in both
//!   readings (best IoU, primary; the longest overlapping interval, literal), cut
//!   localisation per reference cut (the borders count as cuts), number of cuts;
//! - covering (Arbelaez et al. 2010, as TCPDBench/TSSB): `(1/n) Σ_{A∈ref} |A| · max_B IoU(A, B)`;
//! - F1 at a margin `M`, borders stripped (not TSSB's convention of adding index 0): each
//!   reference cut, in order, takes the closest unmatched predicted cut with
//!   `|t − p| ≤ M` (ties: the earlier); precision `TP/|P|` (1 when nothing was
//!   predicted), recall `TP/|T|` (1 for a reference without cuts), F1 their harmonic
//!   mean (0 when both are 0). `M` = 5 frames and `M` = 1 % of `frames` (a real number,
//!   not rounded);
//! - Hausdorff distance of the cut sets, `None` when either set is empty (counted).
//!
//! **Summaries** per set and method ([`MethodSummary`]): the paper's measures pooled as in
//! [`crate::evaluation::measures::summarise`] (mean ± population std over all reference intervals /
//! cuts / trials); the field's as mean ± std over trials plus the median; time as the
//! median and the largest first call (in a fresh process the largest includes the JIT
//! compilation of the numba peers; for the others it is mostly scheduling noise) and the
//! median warm call per trial; memory as the largest peak.
use crate::base::cuts::{cuts_to_intervals, OverlapReading};
use crate::base::interval::Interval;
use crate::evaluation::measures::{cut_localisation, overlap_union, overlap_union_ratio, MeanStd};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;

/// The format name written into [`Scores::format`]; a change of shape changes it.
pub const FORMAT: &str = "handseg-peer-scores/1";

/// The method name of reference lines.
pub const REFERENCE: &str = "reference";

/// Largest `frames` of a line (about 190 days at 60 Hz): sums of interval lengths stay
/// far from overflow (fuzzing found `frames` near `usize::MAX` overflowing).
pub const MAX_FRAMES: usize = 1_000_000_000;

/// Most cuts on one line: the measures compare every reference cut with every predicted
/// one, so this bounds the time of a line.
pub const MAX_CUTS: usize = 10_000;

/// One prediction (or reference) line of the shared format (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PredictionLine {
    /// Data set the trial belongs to (e.g. `real`, `synthetic`).
    #[serde(default)]
    pub set: String,
    /// Trial name (file name): joins a prediction with its reference.
    pub trial: String,
    /// Method (and configuration) name; `reference` for the annotation.
    pub method: String,
    /// Number of frames of the trial.
    pub frames: usize,
    /// Cut positions (module docs), strictly ascending in `(0, frames)`.
    #[serde(default)]
    pub cuts: Vec<usize>,
    /// Seconds of the method's first call on this trial in its process.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_call_s: Option<f64>,
    /// Seconds of a warm call (median of the repeats) on this trial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warm_s: Option<f64>,
    /// Peak heap bytes during one call.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_heap_bytes: Option<u64>,
    /// Why the method failed on this trial (then `cuts` is ignored).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// A prediction file that cannot be scored: the 1-based line and the problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScoreError {
    /// 1-based line number in the input (0: the input as a whole).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.message)
        } else {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for ScoreError {}

/// The measures of one method on one trial (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialScore {
    /// Trial name.
    pub trial: String,
    /// Frames.
    pub frames: usize,
    /// Predicted cuts.
    pub cuts: Vec<usize>,
    /// Overlap union ratio per reference interval, best-IoU reading.
    pub overlap_union: Vec<f64>,
    /// Overlap union ratio per reference interval, literal (longest interval) reading.
    pub overlap_union_literal: Vec<f64>,
    /// Cut localisation per reference cut, frames.
    pub cut_localisation_frames: Vec<f64>,
    /// Covering of the reference partition by the predicted one.
    pub covering: f64,
    /// F1 at a 5-frame margin.
    pub f1_5_frames: f64,
    /// F1 at a margin of 1 % of the frames.
    pub f1_1_percent: f64,
    /// Hausdorff distance of the cut sets, frames (`None` if either is empty).
    pub hausdorff_frames: Option<f64>,
    /// `|P| − |T|`.
    pub count_error: i64,
    /// First call, seconds.
    pub first_call_s: Option<f64>,
    /// Warm call, seconds.
    pub warm_s: Option<f64>,
    /// Peak heap, bytes.
    pub peak_heap_bytes: Option<u64>,
}

/// Mean, population std and median of per-trial values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Mean (0 for no values).
    pub mean: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Median (0 for no values).
    pub median: f64,
}

impl Spread {
    /// Mean, std and median of `values`.
    pub fn of(values: &[f64]) -> Spread {
        let MeanStd { mean, std } = MeanStd::of(values);
        Spread { mean, std, median: median(values) }
    }
}

/// Median (mean of the middle two for an even count; 0 for none).
pub fn median(values: &[f64]) -> f64 {
    let mut v: Vec<f64> = values.to_vec();
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => (v[n / 2 - 1] + v[n / 2]) / 2.0,
    }
}

/// One method's summary over one set (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    /// Method name.
    pub method: String,
    /// Trials scored.
    pub trials: usize,
    /// Trials the method failed on (an `error` line; not scored).
    pub failed: usize,
    /// Overlap union ratio (best IoU), pooled over reference intervals.
    pub overlap_union: MeanStd,
    /// Overlap union ratio (literal reading), pooled.
    pub overlap_union_literal: MeanStd,
    /// Cut localisation in frames, pooled over reference cuts.
    pub cut_localisation_frames: MeanStd,
    /// Number of cuts over trials.
    pub number_of_cuts: MeanStd,
    /// Covering over trials.
    pub covering: Spread,
    /// F1 at 5 frames over trials.
    pub f1_5_frames: Spread,
    /// F1 at 1 % of the length over trials.
    pub f1_1_percent: Spread,
    /// Hausdorff distance over the trials where it is defined.
    pub hausdorff_frames: Spread,
    /// Trials where the Hausdorff distance is undefined (no cut predicted or referenced).
    pub hausdorff_undefined: usize,
    /// Median first call per trial, seconds.
    pub first_call_median_s: Option<f64>,
    /// Largest first call, seconds (for numba peers the compilation; for the others
    /// mostly the machine's scheduling noise).
    pub first_call_max_s: Option<f64>,
    /// Median warm call per trial, seconds.
    pub warm_median_s: Option<f64>,
    /// Largest peak heap, bytes.
    pub peak_heap_max_bytes: Option<u64>,
    /// Every trial's measures, by trial name (emptied by [`Scores::without_per_trial`]).
    pub per_trial: Vec<TrialScore>,
}

/// The scores of one set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetScores {
    /// Set name.
    pub set: String,
    /// Trials with a reference.
    pub trials: usize,
    /// Reference cuts per trial, by trial name.
    pub reference: BTreeMap<String, Vec<usize>>,
    /// One summary per method, in first-appearance order of the input.
    pub methods: Vec<MethodSummary>,
}

/// The whole scoring: what `handseg score` saves as JSON (shape [`FORMAT`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scores {
    /// [`FORMAT`].
    pub format: String,
    /// Merged meta objects of the input.
    pub meta: serde_json::Map<String, serde_json::Value>,
    /// One entry per set, in first-appearance order.
    pub sets: Vec<SetScores>,
}

impl Scores {
    /// The same scores with every `per_trial` list emptied (a small file for tables).
    pub fn without_per_trial(mut self) -> Scores {
        for m in self.sets.iter_mut().flat_map(|s| s.methods.iter_mut()) {
            m.per_trial.clear();
        }
        self
    }
}

/// Covering of the reference partition by the predicted one (module docs).
pub fn covering(reference: &[Interval], predicted: &[Interval], n_frames: usize) -> f64 {
    if n_frames == 0 {
        return 1.0;
    }
    let sum: f64 = reference
        .iter()
        .map(|a| a.len() as f64 * predicted.iter().map(|b| overlap_union_ratio(a, b)).fold(0.0, f64::max))
        .sum();
    sum / n_frames as f64
}

/// F1 of predicted against reference cuts at `margin` frames (module docs).
pub fn f1_at(reference: &[usize], predicted: &[usize], margin: f64) -> f64 {
    let mut used = vec![false; predicted.len()];
    let mut tp = 0usize;
    for &t in reference {
        let best = predicted
            .iter()
            .enumerate()
            .filter(|&(k, &p)| !used[k] && (t.abs_diff(p) as f64) <= margin)
            .min_by_key(|&(k, &p)| (t.abs_diff(p), k));
        if let Some((k, _)) = best {
            used[k] = true;
            tp += 1;
        }
    }
    let precision = if predicted.is_empty() { 1.0 } else { tp as f64 / predicted.len() as f64 };
    let recall = if reference.is_empty() { 1.0 } else { tp as f64 / reference.len() as f64 };
    if precision + recall == 0.0 {
        0.0
    } else {
        2.0 * precision * recall / (precision + recall)
    }
}

/// Hausdorff distance of two cut sets in frames; `None` if either is empty.
pub fn hausdorff(a: &[usize], b: &[usize]) -> Option<f64> {
    let directed = |x: &[usize], y: &[usize]| x.iter().map(|&p| y.iter().map(|&q| p.abs_diff(q)).min().unwrap_or(0)).max().unwrap_or(0);
    if a.is_empty() || b.is_empty() {
        return None;
    }
    Some(directed(a, b).max(directed(b, a)) as f64)
}

/// Scores one predicted cut list against the reference cuts of an `n_frames` trial.
pub fn score_cuts(trial: &str, reference: &[usize], predicted: &PredictionLine) -> TrialScore {
    let n = predicted.frames;
    let cuts = &predicted.cuts;
    let ref_iv = cuts_to_intervals(reference, n);
    let pred_iv = cuts_to_intervals(cuts, n);
    TrialScore {
        trial: trial.to_string(),
        frames: n,
        cuts: cuts.clone(),
        overlap_union: overlap_union(&ref_iv, &pred_iv, OverlapReading::BestIou),
        overlap_union_literal: overlap_union(&ref_iv, &pred_iv, OverlapReading::LargestSegment),
        cut_localisation_frames: cut_localisation(reference, cuts, n),
        covering: covering(&ref_iv, &pred_iv, n),
        f1_5_frames: f1_at(reference, cuts, 5.0),
        f1_1_percent: f1_at(reference, cuts, 0.01 * n as f64),
        hausdorff_frames: hausdorff(reference, cuts),
        count_error: cuts.len() as i64 - reference.len() as i64,
        first_call_s: predicted.first_call_s,
        warm_s: predicted.warm_s,
        peak_heap_bytes: predicted.peak_heap_bytes,
    }
}

fn summarise(method: &str, failed: usize, trials: Vec<TrialScore>) -> MethodSummary {
    let pool = |f: &dyn Fn(&TrialScore) -> Vec<f64>| -> Vec<f64> { trials.iter().flat_map(f).collect() };
    let each = |f: &dyn Fn(&TrialScore) -> Option<f64>| -> Vec<f64> { trials.iter().filter_map(f).collect() };
    let hd = each(&|t| t.hausdorff_frames);
    let max = |v: Vec<f64>| v.into_iter().reduce(f64::max);
    MethodSummary {
        method: method.to_string(),
        trials: trials.len(),
        failed,
        overlap_union: MeanStd::of(&pool(&|t| t.overlap_union.clone())),
        overlap_union_literal: MeanStd::of(&pool(&|t| t.overlap_union_literal.clone())),
        cut_localisation_frames: MeanStd::of(&pool(&|t| t.cut_localisation_frames.clone())),
        number_of_cuts: MeanStd::of(&each(&|t| Some(t.cuts.len() as f64))),
        covering: Spread::of(&each(&|t| Some(t.covering))),
        f1_5_frames: Spread::of(&each(&|t| Some(t.f1_5_frames))),
        f1_1_percent: Spread::of(&each(&|t| Some(t.f1_1_percent))),
        hausdorff_undefined: trials.len() - hd.len(),
        hausdorff_frames: Spread::of(&hd),
        first_call_median_s: {
            let f = each(&|t| t.first_call_s);
            (!f.is_empty()).then(|| median(&f))
        },
        first_call_max_s: max(each(&|t| t.first_call_s)),
        warm_median_s: {
            let w = each(&|t| t.warm_s);
            (!w.is_empty()).then(|| median(&w))
        },
        peak_heap_max_bytes: trials.iter().filter_map(|t| t.peak_heap_bytes).max(),
        per_trial: trials,
    }
}

fn check_cuts(line: &PredictionLine, at: usize) -> Result<(), ScoreError> {
    let fail = |message: String| ScoreError { line: at, message };
    if line.cuts.len() > MAX_CUTS {
        return Err(fail(format!("{} / {}: {} cuts; the limit is {MAX_CUTS}", line.method, line.trial, line.cuts.len())));
    }
    if let Some(w) = line.cuts.windows(2).find(|w| w[0] >= w[1]) {
        return Err(fail(format!("{} / {}: cuts are not strictly ascending ({} then {})", line.method, line.trial, w[0], w[1])));
    }
    if let Some(&c) = line.cuts.iter().find(|&&c| c == 0 || c >= line.frames) {
        return Err(fail(format!("{} / {}: cut {c} is not inside (0, {})", line.method, line.trial, line.frames)));
    }
    Ok(())
}

/// Parses and scores JSON-lines text (module docs). Blank lines are skipped. Errors name
/// the line: bad JSON, cuts out of order or range, a prediction without a reference, a
/// frame count that differs from the reference's, a method listed twice for a trial.
pub fn score_jsonl(text: &str) -> Result<Scores, ScoreError> {
    let mut meta = serde_json::Map::new();
    // (set, trial) → (reference cuts, frames); predictions in input order.
    let mut references: BTreeMap<(String, String), (Vec<usize>, usize)> = BTreeMap::new();
    let mut predictions: Vec<(usize, PredictionLine)> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let at = k + 1;
        let raw = raw.trim();
        if raw.is_empty() {
            continue;
        }
        let value: serde_json::Value = serde_json::from_str(raw).map_err(|e| ScoreError { line: at, message: format!("not JSON: {e}") })?;
        if let Some(m) = value.get("meta") {
            let obj = m.as_object().ok_or(ScoreError { line: at, message: "meta is not an object".into() })?;
            meta.extend(obj.clone());
            continue;
        }
        let line: PredictionLine =
            serde_json::from_value(value).map_err(|e| ScoreError { line: at, message: format!("not a prediction line: {e}") })?;
        if line.frames > MAX_FRAMES {
            return Err(ScoreError { line: at, message: format!("{} / {}: {} frames; the limit is {MAX_FRAMES}", line.method, line.trial, line.frames) });
        }
        if line.error.is_none() || line.method == REFERENCE {
            check_cuts(&line, at)?;
        }
        if line.method == REFERENCE {
            let key = (line.set.clone(), line.trial.clone());
            if references.insert(key, (line.cuts.clone(), line.frames)).is_some() {
                return Err(ScoreError { line: at, message: format!("a second reference for {} / {}", line.set, line.trial) });
            }
        } else {
            predictions.push((at, line));
        }
    }
    let mut sets: Vec<SetScores> = Vec::new();
    let mut grouped: Vec<(String, Vec<(String, Vec<TrialScore>, usize)>)> = Vec::new();
    let mut seen: std::collections::BTreeSet<(String, String, String)> = std::collections::BTreeSet::new();
    for (at, line) in predictions {
        let fail = |message: String| ScoreError { line: at, message };
        let Some((reference, frames)) = references.get(&(line.set.clone(), line.trial.clone())) else {
            return Err(fail(format!("no reference line for trial {} in set '{}'", line.trial, line.set)));
        };
        if *frames != line.frames {
            return Err(fail(format!("{} / {}: {} frames, the reference has {frames}", line.method, line.trial, line.frames)));
        }
        if !seen.insert((line.set.clone(), line.method.clone(), line.trial.clone())) {
            return Err(fail(format!("{} / {} appears twice", line.method, line.trial)));
        }
        let si = grouped.iter().position(|(s, _)| *s == line.set).unwrap_or_else(|| {
            grouped.push((line.set.clone(), Vec::new()));
            grouped.len() - 1
        });
        let set = &mut grouped[si].1;
        let mi = set.iter().position(|(m, _, _)| *m == line.method).unwrap_or_else(|| {
            set.push((line.method.clone(), Vec::new(), 0));
            set.len() - 1
        });
        let entry = &mut set[mi];
        if line.error.is_some() {
            entry.2 += 1;
        } else {
            entry.1.push(score_cuts(&line.trial, reference, &line));
        }
    }
    for (set, methods) in grouped {
        let reference: BTreeMap<String, Vec<usize>> =
            references.iter().filter(|((s, _), _)| *s == set).map(|((_, t), (c, _))| (t.clone(), c.clone())).collect();
        let methods = methods
            .into_iter()
            .map(|(m, mut trials, failed)| {
                trials.sort_by(|a, b| a.trial.cmp(&b.trial));
                summarise(&m, failed, trials)
            })
            .collect();
        sets.push(SetScores { set, trials: reference.len(), reference, methods });
    }
    Ok(Scores { format: FORMAT.to_string(), meta, sets })
}

fn fmt_time(s: Option<f64>) -> String {
    match s {
        None => "–".into(),
        Some(s) if s >= 1.0 => format!("{s:.1} s"),
        Some(s) if s >= 1e-3 => format!("{:.1} ms", s * 1e3),
        Some(s) => format!("{:.0} µs", s * 1e6),
    }
}

fn fmt_bytes(b: Option<u64>) -> String {
    match b {
        None => "–".into(),
        Some(b) if b >= 10_000_000 => format!("{:.0} MB", b as f64 / 1e6),
        Some(b) => format!("{:.1} MB", b as f64 / 1e6),
    }
}

/// The scores as markdown: one table per set, one row per method (module docs).
pub fn markdown(scores: &Scores) -> String {
    let mut out = String::new();
    for set in &scores.sets {
        out.push_str(&format!("**{}** ({} trials)\n\n", if set.set.is_empty() { "all" } else { &set.set }, set.trials));
        out.push_str("| method | cuts | overlap union (best IoU) | overlap union (literal) | cut loc. (frames) | covering | F1 @5 | F1 @1 % | Hausdorff (frames) | first call (median / max) | warm | peak heap |\n");
        out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
        for m in &set.methods {
            let ms = |v: &MeanStd, d: usize| format!("{:.d$} ± {:.d$}", v.mean, v.std);
            let failed = if m.failed > 0 { format!(" ({} failed)", m.failed) } else { String::new() };
            let hd = if m.trials == m.hausdorff_undefined {
                "n/a".to_string()
            } else if m.hausdorff_undefined > 0 {
                format!("{:.1} ({} n/a)", m.hausdorff_frames.mean, m.hausdorff_undefined)
            } else {
                format!("{:.1}", m.hausdorff_frames.mean)
            };
            out.push_str(&format!(
                "| {}{} | {} | {} | {} | {} | {:.3} | {:.3} | {:.3} | {} | {} / {} | {} | {} |\n",
                m.method,
                failed,
                ms(&m.number_of_cuts, 2),
                ms(&m.overlap_union, 3),
                ms(&m.overlap_union_literal, 3),
                ms(&m.cut_localisation_frames, 1),
                m.covering.mean,
                m.f1_5_frames.mean,
                m.f1_1_percent.mean,
                hd,
                fmt_time(m.first_call_median_s),
                fmt_time(m.first_call_max_s),
                fmt_time(m.warm_median_s),
                fmt_bytes(m.peak_heap_max_bytes),
            ));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_measures_on_hand_worked_cases() {
        // Reference 0..100 cut at 20, 50, 80; prediction at 22, 50, 90, 95.
        let r = [20, 50, 80];
        let p = [22, 50, 90, 95];
        // Margin 5: 20↔22, 50↔50; 80 has nothing within 5. P = 2/4, R = 2/3.
        assert!((f1_at(&r, &p, 5.0) - 2.0 * 0.5 * (2.0 / 3.0) / (0.5 + 2.0 / 3.0)).abs() < 1e-12);
        assert_eq!(f1_at(&r, &p, 10.0), 2.0 * 0.75 * 1.0 / 1.75);
        assert_eq!(f1_at(&r, &[], 5.0), 0.0);
        assert_eq!(f1_at(&[], &[], 5.0), 1.0);
        // Greedy, closest first per reference cut: 10 takes 11, 12 gets 14 within 2.
        assert_eq!(f1_at(&[10, 12], &[11, 14], 2.0), 1.0);
        // Hausdorff: predicted 95 is 15 from 80; reference 80 is 10 from 90.
        assert_eq!(hausdorff(&r, &p), Some(15.0));
        assert_eq!(hausdorff(&r, &[]), None);
        // Covering: reference [0,20) [20,50) [50,80) [80,100) against [0,22) [22,50) [50,90) [90,95) [95,100).
        let ri = cuts_to_intervals(&r, 100);
        let pi = cuts_to_intervals(&p, 100);
        // [80, 100) meets [50, 90) at 10/50 and [90, 95), [95, 100) at 5/20 each.
        let want = (20.0 * (20.0 / 22.0) + 30.0 * (28.0 / 30.0) + 30.0 * (30.0 / 40.0) + 20.0 * 0.25) / 100.0;
        assert!((covering(&ri, &pi, 100) - want).abs() < 1e-12);
        assert_eq!(covering(&ri, &ri, 100), 1.0);
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
    }

    const FIXTURE: &str = r#"
{"meta": {"machine": "test"}}
{"set": "s", "trial": "a", "method": "reference", "frames": 100, "cuts": [20, 50, 80]}
{"set": "s", "trial": "b", "method": "reference", "frames": 60, "cuts": [10, 40]}
{"set": "s", "trial": "a", "method": "m1", "frames": 100, "cuts": [22, 50, 90, 95], "first_call_s": 2.0, "warm_s": 0.1, "peak_heap_bytes": 1000}
{"set": "s", "trial": "b", "method": "m1", "frames": 60, "cuts": [], "first_call_s": 0.5, "warm_s": 0.3, "peak_heap_bytes": 3000}
{"set": "s", "trial": "a", "method": "m2", "frames": 100, "cuts": [20, 50, 80]}
{"set": "s", "trial": "b", "method": "m2", "frames": 60, "error": "did not converge"}
"#;

    #[test]
    fn scores_a_fixture() {
        let s = score_jsonl(FIXTURE).unwrap();
        assert_eq!(s.format, FORMAT);
        assert_eq!(s.meta["machine"], "test");
        assert_eq!(s.sets.len(), 1);
        let set = &s.sets[0];
        assert_eq!(set.trials, 2);
        assert_eq!(set.reference["b"], vec![10, 40]);
        let m1 = &set.methods[0];
        assert_eq!((m1.method.as_str(), m1.trials, m1.failed), ("m1", 2, 0));
        // Cuts 4 and 0: mean 2, std 2.
        assert_eq!((m1.number_of_cuts.mean, m1.number_of_cuts.std), (2.0, 2.0));
        // Cut localisation pooled over 5 reference cuts: a: 2, 0, 10; b (borders only): 10, 20.
        assert_eq!(m1.cut_localisation_frames.mean, 42.0 / 5.0);
        assert_eq!(m1.hausdorff_undefined, 1);
        assert_eq!(m1.hausdorff_frames.mean, 15.0);
        assert_eq!((m1.first_call_max_s, m1.warm_median_s, m1.peak_heap_max_bytes), (Some(2.0), Some(0.2), Some(3000)));
        // Trial b, nothing predicted: the one interval [0, 60) covers [10, 40) at 0.5.
        let b = &m1.per_trial[1];
        assert_eq!(b.trial, "b");
        assert_eq!(b.covering, (10.0 * (10.0 / 60.0) + 30.0 * 0.5 + 20.0 * (20.0 / 60.0)) / 60.0);
        assert_eq!((b.f1_5_frames, b.count_error), (0.0, -2));
        let m2 = &set.methods[1];
        assert_eq!((m2.trials, m2.failed, m2.overlap_union.mean, m2.f1_5_frames.median), (1, 1, 1.0, 1.0));
        let md = markdown(&s);
        assert!(md.contains("| m2 (1 failed) | 3.00 ± 0.00 | 1.000 ± 0.000 |"), "{md}");
        assert!(md.contains("| 15.0 (1 n/a) | 1.2 s / 2.0 s | 200.0 ms | 0.0 MB |"), "{md}");
        assert!(s.clone().without_per_trial().sets[0].methods.iter().all(|m| m.per_trial.is_empty()));
        // The JSON reads back (floats to the last digit or so).
        let json = serde_json::to_string(&s).unwrap();
        let back: Scores = serde_json::from_str(&json).unwrap();
        assert_eq!(back.sets[0].methods[0].per_trial[0].cuts, vec![22, 50, 90, 95]);
        assert!((back.sets[0].methods[0].covering.mean - m1.covering.mean).abs() < 1e-12);
    }

    #[test]
    fn bad_input_names_the_line() {
        let e = score_jsonl("{\"trial\": \"a\", \"method\": \"x\", \"frames\": 10, \"cuts\": [3]}").unwrap_err();
        assert_eq!((e.line, e.message.contains("no reference")), (1, true), "{e}");
        let e = score_jsonl("\n{\"trial\": \"a\", \"method\": \"reference\", \"frames\": 10, \"cuts\": [5, 3]}").unwrap_err();
        assert!(e.line == 2 && e.message.contains("strictly ascending"), "{e}");
        let e = score_jsonl("{\"trial\": \"a\", \"method\": \"reference\", \"frames\": 10, \"cuts\": [10]}").unwrap_err();
        assert!(e.message.contains("not inside (0, 10)"), "{e}");
        let e = score_jsonl("{\"trial\": \"a\", \"method\": \"reference\", \"frames\": 10}\n{\"trial\": \"a\", \"method\": \"m\", \"frames\": 11}").unwrap_err();
        assert!(e.line == 2 && e.message.contains("11 frames, the reference has 10"), "{e}");
        let e = score_jsonl("nope").unwrap_err();
        assert!(e.to_string().starts_with("line 1: not JSON"), "{e}");
        let twice = "{\"trial\": \"a\", \"method\": \"reference\", \"frames\": 10}\n{\"trial\": \"a\", \"method\": \"m\", \"frames\": 10}\n{\"trial\": \"a\", \"method\": \"m\", \"frames\": 10}";
        assert!(score_jsonl(twice).unwrap_err().message.contains("appears twice"));
    }
}
