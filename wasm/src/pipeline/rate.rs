//! Lengths in time (docs/method.md §4, "Lengths in time"): every length a method takes in
//! frames — the stacking offsets (paper §4.1), the ignoreband and the span its contour jumps
//! are taken over (paper §4.2; a window), the gap
//! tolerance, the minimum segment length, the border refinement's window, the least agreed part,
//! the still merge's window and the baselines' windows — is given as
//! **frames at 60 Hz** (GraspDB14's rate, where the paper chose them) and turned here into
//! frames at the trial's rate, so a glove at 30, 100 or 120 Hz gets the same method in
//! seconds. The radius stays in mm (docs/method.md §3), fractions stay fractions.
//!
//! The rule, with `s = rate / 60`:
//! - a length `k` becomes `round(k·s)` (half away from zero); an area in cells (the Vögele
//!   baseline's least mass) `round(k·s²)`; a window that must hold a frame at least 1;
//! - an offset `o ≠ 0` becomes `sign(o)·max(1, round(|o|·s))`, then, side by side in order
//!   of magnitude, at least one frame beyond the previous one on its side, so distinct
//!   offsets stay distinct (−8, −1, 0, 1, 8 at 30 Hz: −4, −1, 0, 1, 4; at 120 Hz: −16, −2,
//!   0, 2, 16);
//! - a rate within [`SAME_RATE_TOLERANCE`] of 60 Hz counts as 60 Hz: nothing changes (the
//!   real GraspDB14 files read 59.8–60.2 Hz), and so does a rate that is not a positive
//!   number.
use super::params::Params;

/// The rate the frame lengths of [`Params`] are given at (GraspDB14's nominal rate).
pub const LENGTH_RATE_HZ: f64 = 60.0;

/// Relative distance from [`LENGTH_RATE_HZ`] within which a trial is taken to be at it.
pub const SAME_RATE_TOLERANCE: f64 = 0.02;

/// The factor `s = rate / 60` lengths are scaled by (module docs); 1 near 60 Hz.
pub fn rate_factor(rate_hz: f64) -> f64 {
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return 1.0;
    }
    let s = rate_hz / LENGTH_RATE_HZ;
    if (s - 1.0).abs() <= SAME_RATE_TOLERANCE {
        1.0
    } else {
        s
    }
}

/// A length of `frames` at 60 Hz in frames at factor `s`.
pub fn frames_at(frames: usize, s: f64) -> usize {
    if s == 1.0 {
        return frames;
    }
    (frames as f64 * s).round() as usize
}

/// As [`frames_at`], but a non-zero length stays at least one frame.
pub fn window_at(frames: usize, s: f64) -> usize {
    if frames == 0 {
        0
    } else {
        frames_at(frames, s).max(1)
    }
}

/// An area of `cells` at 60 Hz (cells of the SSSM) at factor `s`.
pub fn cells_at(cells: usize, s: f64) -> usize {
    if s == 1.0 {
        return cells;
    }
    (cells as f64 * s * s).round() as usize
}

/// Stacking offsets at factor `s` (module docs): signs and order kept, non-zero offsets at
/// least one frame, distinct offsets distinct.
pub fn offsets_at(offsets: &[i32], s: f64) -> Vec<i32> {
    if s == 1.0 {
        return offsets.to_vec();
    }
    let mut out = offsets.to_vec();
    for sign in [1i32, -1] {
        let mut side: Vec<usize> = (0..offsets.len()).filter(|&k| offsets[k].signum() == sign).collect();
        side.sort_by_key(|&k| offsets[k].unsigned_abs());
        // (original magnitude, scaled magnitude) of the previous offset on this side
        let mut prev: Option<(u32, i64)> = None;
        for k in side {
            let m = offsets[k].unsigned_abs();
            let mut scaled = ((f64::from(m) * s).round() as i64).max(1);
            if let Some((pm, ps)) = prev {
                scaled = if m > pm { scaled.max(ps + 1) } else { ps };
            }
            prev = Some((m, scaled));
            out[k] = sign * scaled.min(i64::from(i32::MAX)) as i32;
        }
    }
    out
}

impl Params {
    /// These parameters at a trial's rate (module docs): every frame length, given as
    /// frames at 60 Hz, in frames at `rate_hz`, the presets' lengths written out. At 60 Hz
    /// (within [`SAME_RATE_TOLERANCE`]) the parameters as they are.
    pub fn at_rate(&self, rate_hz: f64) -> Params {
        let s = rate_factor(rate_hz);
        if s == 1.0 {
            return self.clone();
        }
        let resolved = self.resolved();
        let seg = resolved.segment;
        let voegele = self.voegele.resolved();
        let mut p = self.clone();
        p.offsets = Some(offsets_at(self.offsets(), s));
        p.gap_offsets = self.gap_offsets.as_ref().map(|o| offsets_at(o, s));
        p.ignoreband_frames = frames_at(self.ignoreband_frames, s);
        p.ignoreband_span_frames = window_at(self.ignoreband_span_frames, s);
        p.max_gap = Some(frames_at(resolved.max_gap, s));
        p.min_segment_frames = Some(frames_at(seg.min_segment_frames, s));
        p.refine_frames = Some(frames_at(seg.refine_frames, s));
        p.keep_agreed_frames = Some(frames_at(seg.keep_agreed_frames, s));
        p.short_agreed_frames = Some(frames_at(seg.short_agreed_frames, s));
        let preset = self.method.preset();
        p.smooth_frames = window_at(self.smooth_frames, s);
        p.still_merge_window_frames = Some(window_at(self.still_merge_window_frames.unwrap_or(preset.still_merge_window_frames), s));
        p.voegele.band_frames = Some(frames_at(voegele.band_frames, s));
        p.voegele.stall_frames = Some(window_at(voegele.stall_frames, s));
        p.voegele.min_mass = Some(cells_at(voegele.min_mass, s));
        p.voegele.primitive_min_frames = frames_at(voegele.primitive_min_frames, s);
        p.voegele.primitive_min_gap_frames = frames_at(voegele.primitive_min_gap_frames, s);
        p.speed.smooth_frames = window_at(self.speed.smooth_frames, s);
        p.speed.min_still_frames = frames_at(self.speed.min_still_frames, s);
        p.speed.min_moving_frames = frames_at(self.speed.min_moving_frames, s);
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::Method;

    #[test]
    fn nominal_rates_change_nothing() {
        for rate in [59.8, 60.0, 60.2, 59.0, 61.0, 0.0, -5.0, f64::NAN] {
            assert_eq!(rate_factor(rate), 1.0, "{rate}");
            for m in Method::ALL {
                let p = Params::for_method(m);
                assert_eq!(p.at_rate(rate), p, "{m:?} {rate}");
            }
        }
    }

    #[test]
    fn offsets_scale_and_stay_distinct() {
        let hs = [-8, -1, 0, 1, 8];
        assert_eq!(offsets_at(&hs, 0.5), [-4, -1, 0, 1, 4]);
        assert_eq!(offsets_at(&hs, 2.0), [-16, -2, 0, 2, 16]);
        assert_eq!(offsets_at(&hs, 100.0 / 60.0), [-13, -2, 0, 2, 13]);
        assert_eq!(offsets_at(&[-6, -1, 0, 1, 6], 0.5), [-3, -1, 0, 1, 3]);
        // −2 and −1 would both round to −1 at 30 Hz: −2 moves one frame further out.
        assert_eq!(offsets_at(&[-3, -2, -1, 0, 1, 2, 3], 0.5), [-3, -2, -1, 0, 1, 2, 3]);
        assert_eq!(offsets_at(&[2, 1, 0], 0.25), [2, 1, 0]);
        // Order as given; equal offsets stay equal.
        assert_eq!(offsets_at(&[6, -6, 0, 6], 0.5), [3, -3, 0, 3]);
    }

    #[test]
    fn every_length_scales() {
        let p = Params::default().at_rate(30.0);
        assert_eq!(p.offsets(), [-4, -1, 0, 1, 4]);
        assert_eq!((p.ignoreband_frames, p.ignoreband_span_frames), (2, 1));
        let p = Params::default().at_rate(120.0);
        assert_eq!(p.offsets(), [-16, -2, 0, 2, 16]);
        assert_eq!((p.ignoreband_frames, p.ignoreband_span_frames), (8, 2));
        assert_eq!(Params::default().at_rate(100.0).resolved().segment.ignoreband_span_rows, 2);
        assert_eq!((p.speed.smooth_frames, p.speed.min_still_frames, p.speed.min_moving_frames), (18, 16, 8));
        let v = p.voegele.resolved();
        assert_eq!((v.band_frames, v.stall_frames, v.min_mass), (30, 20, 512));
        let q = Params { min_segment_frames: Some(10), max_gap: Some(1), ..Params::for_method(Method::Paper) }.at_rate(100.0);
        assert_eq!((q.resolved().segment.min_segment_frames, q.resolved().max_gap), (17, 2));
        // What is not a length stays.
        assert_eq!((q.radius_const_mm, q.reprojection_threshold, q.method), (4.25, 0.95, Method::Paper));
    }
}
