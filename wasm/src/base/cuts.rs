//! Cuts: how segmentations are compared (paper §6.2). A segmentation is read as the
//! boundary positions of its segments, and the frames between two consecutive cuts as the
//! intervals the overlap union ratio compares (the measures themselves are
//! `evaluation::measures`, docs/method.md).
//!
//! A cut is a *boundary position* `p`: it lies between frames `p − 1` and `p` (0-based), so
//! a segment `[a, b)` contributes the cuts `a` and `b`; positions 0 and `n_frames` (the
//! motion's borders) are never cuts, and two segments that touch give one cut. A 5-phase
//! reference (rest, reach, grasp, retract, rest) has 4 cuts.
use crate::base::interval::Interval;
use serde::{Deserialize, Serialize};

/// Which computed interval the overlap union ratio compares a reference interval with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OverlapReading {
    /// The overlapping computed interval with the best ratio (primary reading).
    #[default]
    BestIou,
    /// The longest overlapping computed interval ("we use the largest computed segment",
    /// paper §6.2, read literally).
    LargestSegment,
}

/// Converts segments into cuts (paper §6.2; docs/method.md §4 step 6): sorted, distinct
/// boundary positions strictly inside `(0, n_frames)`.
pub fn segments_to_cuts(segments: &[Interval], n_frames: usize) -> Vec<usize> {
    let mut cuts: Vec<usize> = segments
        .iter()
        .flat_map(|s| [s.start_frame, s.end_frame])
        .filter(|&p| p > 0 && p < n_frames)
        .collect();
    cuts.sort_unstable();
    cuts.dedup();
    cuts
}

/// The intervals between consecutive cuts: the partition of `[0, n_frames)` by `cuts`
/// (which must be sorted and inside `(0, n_frames)`, as [`segments_to_cuts`] returns).
pub fn cuts_to_intervals(cuts: &[usize], n_frames: usize) -> Vec<Interval> {
    let mut bounds = Vec::with_capacity(cuts.len() + 2);
    bounds.push(0);
    bounds.extend(cuts.iter().copied().filter(|&c| c > 0 && c < n_frames));
    bounds.push(n_frames);
    bounds.dedup();
    bounds.windows(2).map(|w| Interval::new(w[0], w[1])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(a: usize, b: usize) -> Interval {
        Interval::new(a, b)
    }

    #[test]
    fn cuts_of_the_annotated_reference() {
        // The real annotation 1–24 rest, 82–164 grasp, 234–282 rest (1-based inclusive).
        let cuts = segments_to_cuts(&[iv(0, 24), iv(81, 164), iv(233, 282)], 282);
        assert_eq!(cuts, vec![24, 81, 164, 233]);
        assert_eq!(
            cuts_to_intervals(&cuts, 282),
            vec![iv(0, 24), iv(24, 81), iv(81, 164), iv(164, 233), iv(233, 282)]
        );
        // Touching segments give one cut; borders are dropped.
        assert_eq!(segments_to_cuts(&[iv(0, 10), iv(10, 20)], 20), vec![10]);
        assert_eq!(cuts_to_intervals(&[], 7), vec![iv(0, 7)]);
    }
}
