//! The segmentation quality measures of paper §6.2 (docs/method.md §5): overlap union ratio,
//! cut localisation and number of cuts, per trial and as mean ± std over a set.
//!
//! Decisions on what the paper leaves open:
//! - **Cuts** (paper §6.2, docs/method.md §4 step 6): the boundaries of the segments (rests and
//!   grasps) are concatenated, boundaries equal to the motion's first frame (position 0)
//!   or its end (position `n_frames`) are dropped, duplicates (two segments that touch)
//!   are kept once. A cut is a *boundary position* `p`: it lies between frames `p − 1`
//!   and `p` (0-based), so a segment `[a, b)` contributes the cuts `a` and `b`. A 5-phase
//!   reference (rest, reach, grasp, retract, rest) has 4 cuts.
//! - **Intervals compared** by the overlap union ratio are those "between two consecutive
//!   cuts" (paper §6.2), i.e. the partition of `[0, n_frames)` by the cuts, for the
//!   reference and the computed segmentation alike (transitions included).
//! - **Overlap union ratio**, per reference interval `I_r`: [`OverlapReading::BestIou`]
//!   (primary) takes the computed interval with the largest `|I_r ∩ I_c| / |I_r ∪ I_c|`;
//!   [`OverlapReading::LargestSegment`] is the paper's literal wording, the longest
//!   computed interval that overlaps `I_r` (ties: the earlier one). 0 when none overlaps.
//! - **Cut localisation**, per reference cut: the distance in frames to the closest
//!   computed cut, where the motion's borders (positions 0 and `n_frames`) always count
//!   as cuts, so the value is defined even when nothing was cut.
//! - **Summaries** pool the values: the overlap union mean ± std is over all reference
//!   intervals of all trials, cut localisation over all reference cuts, number of cuts
//!   over trials. Std is the population standard deviation (divide by the count).
use crate::base::cuts::{cuts_to_intervals, segments_to_cuts, OverlapReading};
use crate::base::interval::Interval;
use serde::{Deserialize, Serialize};

/// Overlap union ratio `|I_r ∩ I_c| / |I_r ∪ I_c|` (paper §6.2) of two intervals.
pub fn overlap_union_ratio(a: &Interval, b: &Interval) -> f64 {
    let inter = a.overlap(b);
    if inter == 0 {
        return 0.0;
    }
    let union = a.len() + b.len() - inter;
    inter as f64 / union as f64
}

/// Overlap union ratio of each reference interval against the computed intervals
/// (paper §6.2), in reference order; 0 for a reference interval nothing overlaps.
pub fn overlap_union(reference: &[Interval], computed: &[Interval], reading: OverlapReading) -> Vec<f64> {
    reference
        .iter()
        .map(|r| {
            let overlapping = computed.iter().filter(|c| c.overlap(r) > 0);
            match reading {
                OverlapReading::BestIou => overlapping.map(|c| overlap_union_ratio(r, c)).fold(0.0, f64::max),
                OverlapReading::LargestSegment => {
                    let mut best: Option<&Interval> = None;
                    for c in overlapping {
                        if best.is_none_or(|b| c.len() > b.len()) {
                            best = Some(c);
                        }
                    }
                    best.map_or(0.0, |c| overlap_union_ratio(r, c))
                }
            }
        })
        .collect()
}

/// Cut localisation (paper §6.2): for each reference cut the distance in frames to the
/// closest computed cut, the borders 0 and `n_frames` counting as cuts.
pub fn cut_localisation(reference_cuts: &[usize], computed_cuts: &[usize], n_frames: usize) -> Vec<f64> {
    reference_cuts
        .iter()
        .map(|&r| {
            computed_cuts
                .iter()
                .copied()
                .chain([0, n_frames])
                .map(|c| r.abs_diff(c))
                .min()
                .unwrap_or(0) as f64
        })
        .collect()
}

/// The measures of one trial (paper §6.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialScores {
    /// Overlap union ratio per reference interval (partition by the reference cuts).
    pub overlap_union: Vec<f64>,
    /// Cut localisation in frames per reference cut.
    pub cut_localisation_frames: Vec<f64>,
    /// Number of cuts of the computed segmentation.
    pub number_of_cuts: usize,
    /// Number of cuts of the reference (4 for a 5-phase annotation).
    pub reference_number_of_cuts: usize,
}

impl TrialScores {
    /// Mean overlap union ratio of the trial (0 for a reference without intervals).
    pub fn mean_overlap_union(&self) -> f64 {
        MeanStd::of(&self.overlap_union).mean
    }

    /// Mean cut localisation of the trial in frames (0 for a reference without cuts).
    pub fn mean_cut_localisation_frames(&self) -> f64 {
        MeanStd::of(&self.cut_localisation_frames).mean
    }
}

/// Scores computed segments against reference segments (both rests/grasps only, the
/// transitions being the gaps) of one trial with `n_frames` frames (paper §6.2).
pub fn score_trial(reference: &[Interval], computed: &[Interval], n_frames: usize, reading: OverlapReading) -> TrialScores {
    let reference_cuts = segments_to_cuts(reference, n_frames);
    let computed_cuts = segments_to_cuts(computed, n_frames);
    let reference_intervals = cuts_to_intervals(&reference_cuts, n_frames);
    let computed_intervals = cuts_to_intervals(&computed_cuts, n_frames);
    TrialScores {
        overlap_union: overlap_union(&reference_intervals, &computed_intervals, reading),
        cut_localisation_frames: cut_localisation(&reference_cuts, &computed_cuts, n_frames),
        number_of_cuts: computed_cuts.len(),
        reference_number_of_cuts: reference_cuts.len(),
    }
}

/// Mean and population standard deviation of a list of values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeanStd {
    /// Arithmetic mean (0 for no values).
    pub mean: f64,
    /// Population standard deviation (0 for no values).
    pub std: f64,
}

impl MeanStd {
    /// Mean and population std of `values`; both 0 when `values` is empty.
    pub fn of(values: &[f64]) -> MeanStd {
        if values.is_empty() {
            return MeanStd { mean: 0.0, std: 0.0 };
        }
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
        MeanStd { mean, std: var.sqrt() }
    }
}

/// Mean ± std of each measure over a set of trials (values pooled, see module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Overlap union ratio over all reference intervals.
    pub overlap_union: MeanStd,
    /// Cut localisation (frames) over all reference cuts.
    pub cut_localisation: MeanStd,
    /// Number of cuts over trials.
    pub number_of_cuts: MeanStd,
}

/// Pools the measures of several trials into mean ± std (paper Table 2).
pub fn summarise(trials: &[TrialScores]) -> Summary {
    let ou: Vec<f64> = trials.iter().flat_map(|t| t.overlap_union.iter().copied()).collect();
    let cl: Vec<f64> = trials.iter().flat_map(|t| t.cut_localisation_frames.iter().copied()).collect();
    let nc: Vec<f64> = trials.iter().map(|t| t.number_of_cuts as f64).collect();
    Summary { overlap_union: MeanStd::of(&ou), cut_localisation: MeanStd::of(&cl), number_of_cuts: MeanStd::of(&nc) }
}

/// One trial's measures in both readings of the overlap union ratio (what the browser's
/// `score_segments_json` returns per trial).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BothReadings {
    /// [`OverlapReading::BestIou`] (primary).
    pub best_iou: TrialScores,
    /// [`OverlapReading::LargestSegment`] (the paper's literal wording).
    pub literal: TrialScores,
}

/// One method's line of paper Table 2 over a set of trials: every measure pooled as
/// [`summarise`] pools them (mean ± population std over all reference intervals, all
/// reference cuts, all trials), the overlap union in both readings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table2Row {
    /// Number of trials pooled.
    pub trials: usize,
    /// Overlap union ratio (best IoU) over all reference intervals.
    pub overlap_union: MeanStd,
    /// Overlap union ratio (literal reading) over all reference intervals.
    pub overlap_union_literal: MeanStd,
    /// Cut localisation (frames) over all reference cuts.
    pub cut_localisation: MeanStd,
    /// Number of cuts over trials.
    pub number_of_cuts: MeanStd,
}

/// Pools trials' measures, in the order given, into one line of paper Table 2.
pub fn table2_row(trials: &[BothReadings]) -> Table2Row {
    let best: Vec<TrialScores> = trials.iter().map(|t| t.best_iou.clone()).collect();
    let s = summarise(&best);
    let literal: Vec<f64> = trials.iter().flat_map(|t| t.literal.overlap_union.iter().copied()).collect();
    Table2Row {
        trials: trials.len(),
        overlap_union: s.overlap_union,
        overlap_union_literal: MeanStd::of(&literal),
        cut_localisation: s.cut_localisation,
        number_of_cuts: s.number_of_cuts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(a: usize, b: usize) -> Interval {
        Interval::new(a, b)
    }

    /// The real annotation 1–24 rest, 82–164 grasp, 234–282 rest (1-based inclusive).
    fn reference() -> Vec<Interval> {
        vec![iv(0, 24), iv(81, 164), iv(233, 282)]
    }

    #[test]
    fn perfect_segmentation_scores_one_and_zero() {
        let s = score_trial(&reference(), &reference(), 282, OverlapReading::BestIou);
        assert_eq!(s.overlap_union, vec![1.0; 5]);
        assert_eq!(s.cut_localisation_frames, vec![0.0; 4]);
        assert_eq!(s.number_of_cuts, 4);
        assert_eq!(s.reference_number_of_cuts, 4);
    }

    #[test]
    fn shifted_and_over_segmented_values() {
        // Computed: rest [0,20), grasp [90,130) and [135,160), rest [240,282).
        let computed = vec![iv(0, 20), iv(90, 130), iv(135, 160), iv(240, 282)];
        let s = score_trial(&reference(), &computed, 282, OverlapReading::BestIou);
        // Computed cuts 20, 90, 130, 135, 160, 240.
        assert_eq!(s.number_of_cuts, 6);
        assert_eq!(s.cut_localisation_frames, vec![4.0, 9.0, 4.0, 7.0]);
        // Partition: [0,20) [20,90) [90,130) [130,135) [135,160) [160,240) [240,282).
        // Reference [0,24): best [0,20) → 20/24. [24,81): [20,90) → 57/70.
        // [81,164): [90,130) → 40/83. [164,233): [160,240) → 69/80. [233,282): 42/49.
        let want = [20.0 / 24.0, 57.0 / 70.0, 40.0 / 83.0, 69.0 / 80.0, 42.0 / 49.0];
        for (got, want) in s.overlap_union.iter().zip(want) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
        // Literal reading: for [81,164) the largest overlapping is [160,240) (80 frames)
        // → overlap 4, union 159.
        let lit = score_trial(&reference(), &computed, 282, OverlapReading::LargestSegment);
        assert!((lit.overlap_union[2] - 4.0 / 159.0).abs() < 1e-12);
        // For [0,24) the longest overlapping one is [20,90): overlap 4, union 90.
        assert!((lit.overlap_union[0] - 4.0 / 90.0).abs() < 1e-12);
    }

    #[test]
    fn nothing_found_uses_the_borders() {
        let s = score_trial(&reference(), &[], 282, OverlapReading::BestIou);
        assert_eq!(s.number_of_cuts, 0);
        assert_eq!(s.cut_localisation_frames, vec![24.0, 81.0, 118.0, 49.0]);
        // One computed interval [0,282) against each reference interval.
        assert!((s.overlap_union[0] - 24.0 / 282.0).abs() < 1e-12);
    }

    #[test]
    fn summary_pools_values() {
        let a = TrialScores { overlap_union: vec![1.0, 0.5], cut_localisation_frames: vec![0.0, 2.0], number_of_cuts: 4, reference_number_of_cuts: 4 };
        let b = TrialScores { overlap_union: vec![0.0, 0.5], cut_localisation_frames: vec![4.0, 2.0], number_of_cuts: 6, reference_number_of_cuts: 4 };
        let s = summarise(&[a.clone(), b]);
        assert_eq!(s.overlap_union, MeanStd { mean: 0.5, std: (0.125f64).sqrt() });
        assert_eq!(s.cut_localisation, MeanStd { mean: 2.0, std: 2.0f64.sqrt() });
        assert_eq!(s.number_of_cuts, MeanStd { mean: 5.0, std: 1.0 });
        assert_eq!(a.mean_overlap_union(), 0.75);
        assert_eq!(MeanStd::of(&[]), MeanStd { mean: 0.0, std: 0.0 });
    }

    #[test]
    fn table2_pools_both_readings() {
        let t = |ou: Vec<f64>, cl: Vec<f64>, n: usize| TrialScores { overlap_union: ou, cut_localisation_frames: cl, number_of_cuts: n, reference_number_of_cuts: 4 };
        let a = BothReadings { best_iou: t(vec![1.0, 0.5], vec![0.0, 2.0], 4), literal: t(vec![0.5, 0.5], vec![0.0, 2.0], 4) };
        let b = BothReadings { best_iou: t(vec![0.0, 0.5], vec![4.0, 2.0], 6), literal: t(vec![0.0, 0.0], vec![4.0, 2.0], 6) };
        let row = table2_row(&[a.clone(), b.clone()]);
        assert_eq!(row.trials, 2);
        assert_eq!(row.overlap_union, summarise(&[a.best_iou.clone(), b.best_iou.clone()]).overlap_union);
        assert_eq!(row.overlap_union_literal, MeanStd::of(&[0.5, 0.5, 0.0, 0.0]));
        assert_eq!(row.overlap_union_literal, MeanStd { mean: 0.25, std: 0.25 });
        assert_eq!(row.cut_localisation, MeanStd { mean: 2.0, std: 2.0f64.sqrt() });
        assert_eq!(row.number_of_cuts, MeanStd { mean: 5.0, std: 1.0 });
        // Serde: the shape the browser's score_segments_json returns.
        let json = serde_json::json!([{"best_iou": a.best_iou, "literal": a.literal}]).to_string();
        let back: Vec<BothReadings> = serde_json::from_str(&json).unwrap();
        assert_eq!(table2_row(&back).trials, 1);
        assert_eq!(table2_row(&[]), Table2Row { trials: 0, overlap_union: MeanStd::of(&[]), overlap_union_literal: MeanStd::of(&[]), cut_localisation: MeanStd::of(&[]), number_of_cuts: MeanStd::of(&[]) });
    }
}
