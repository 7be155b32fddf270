//! Frame intervals: the one type segments, annotations and measures share.
//!
//! Inside the crate an interval is half-open and 0-based, `[start_frame, end_frame)`; the
//! 1-based inclusive form of GraspDB14 annotation files appears only at the file edge
//! ([`Interval::to_one_based_inclusive`]).
use serde::{Deserialize, Serialize};

/// A half-open, 0-based frame interval `[start_frame, end_frame)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Interval {
    /// First frame of the interval (0-based).
    pub start_frame: usize,
    /// One past the last frame of the interval (0-based, exclusive).
    pub end_frame: usize,
}

impl Interval {
    /// The interval `[start_frame, end_frame)`.
    pub fn new(start_frame: usize, end_frame: usize) -> Interval {
        Interval { start_frame, end_frame }
    }

    /// The interval holding the frames `first..=last` (both 0-based, inclusive).
    pub fn inclusive(first: usize, last: usize) -> Interval {
        Interval { start_frame: first, end_frame: last + 1 }
    }

    /// Number of frames in the interval (0 when empty).
    pub fn len(&self) -> usize {
        self.end_frame.saturating_sub(self.start_frame)
    }

    /// True when the interval holds no frame.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Last frame of the interval (0-based, inclusive). Meaningless for an empty interval.
    pub fn last_frame(&self) -> usize {
        self.end_frame.saturating_sub(1)
    }

    /// Number of frames both intervals hold, `|self ∩ other|`.
    pub fn overlap(&self, other: &Interval) -> usize {
        self.intersection(other).len()
    }

    /// The frames both intervals hold, `self ∩ other` (empty, at the later start, when they
    /// are disjoint).
    pub fn intersection(&self, other: &Interval) -> Interval {
        let start_frame = self.start_frame.max(other.start_frame);
        Interval { start_frame, end_frame: self.end_frame.min(other.end_frame).max(start_frame) }
    }

    /// The smallest interval holding both, `[min start, max end)`.
    pub fn hull(&self, other: &Interval) -> Interval {
        Interval {
            start_frame: self.start_frame.min(other.start_frame),
            end_frame: self.end_frame.max(other.end_frame),
        }
    }

    /// `(first, last)` as 1-based inclusive frame numbers, as in GraspDB14 annotation files.
    pub fn to_one_based_inclusive(&self) -> (usize, usize) {
        (self.start_frame + 1, self.end_frame)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlap_hull_and_file_edge() {
        let a = Interval::new(0, 24);
        let b = Interval::inclusive(20, 30);
        assert_eq!(b, Interval::new(20, 31));
        assert_eq!(a.overlap(&b), 4);
        assert_eq!(b.overlap(&a), 4);
        assert_eq!(a.intersection(&b), Interval::new(20, 24));
        assert!(a.intersection(&Interval::new(30, 40)).is_empty());
        assert_eq!(a.overlap(&Interval::new(24, 30)), 0);
        assert_eq!(a.hull(&b), Interval::new(0, 31));
        assert_eq!(a.to_one_based_inclusive(), (1, 24));
        assert_eq!(b.len(), 11);
        assert!(Interval::new(5, 5).is_empty());
        assert_eq!(b.last_frame(), 30);
    }
}
