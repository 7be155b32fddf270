//! The radius adapted to the trial (docs/method.md §4, "The radius adapted to the trial").
//!
//! People hold a rest or a grasp with very different steadiness: over a sixth of a second,
//! the calmer quarter of a trial's frames moves its 15-D points by 1.5 mm in the real
//! annotated GraspDB14 trial and by 0–4 mm in the NinaPro trials, by 5–9 mm in a restless
//! real transport and in most generated trials. A fixed R suits one kind and splits (or merges) the other. With
//! a gain K > 0 ([`Params::radius_adapt_gain`]) the segmentation's R becomes
//! `K · spread` (mm), `spread` = [`still_spread_mm`], held within `radius_adapt_min · R` and
//! `radius_adapt_max · R` (0.9 and 1.75: 3.8–7.4 mm at R = 4.25), and r = R·√N as always
//! (docs/method.md §3). The gains, floors and ceilings compared with people left out are in
//! docs/method.md §8.
use super::params::Params;
use super::rate::{rate_factor, window_at};
use crate::kinematics::features::POINT_DIM;

/// The lag the spread is measured over, frames at 60 Hz (the `handseg` outer stacking
/// offset: one stacked vector's half-width).
pub const SPREAD_LAG_FRAMES: usize = 8;

/// The share of frames whose displacement the spread reads by default (the calm quarter's
/// upper end; [`Params::radius_adapt_quantile`]).
pub const SPREAD_QUANTILE: f64 = 0.25;

/// The trial's still spread in mm: the `quantile` (linear between order statistics) over
/// frames i of ‖p_{i+k} − p_i‖, the distance between the 15-D points (frame-major `n × 15`,
/// mm) k = [`SPREAD_LAG_FRAMES`] frames at 60 Hz apart, scaled to `rate_hz`. `None` for a
/// trial of at most k frames.
pub fn still_spread_mm(points_mm: &[f64], rate_hz: f64, quantile: f64) -> Option<f64> {
    let n = points_mm.len() / POINT_DIM;
    let lag = window_at(SPREAD_LAG_FRAMES, rate_factor(rate_hz));
    if n <= lag {
        return None;
    }
    let mut d: Vec<f64> = (0..n - lag)
        .map(|i| {
            let (a, b) = (&points_mm[i * POINT_DIM..(i + 1) * POINT_DIM], &points_mm[(i + lag) * POINT_DIM..(i + lag + 1) * POINT_DIM]);
            a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
        })
        .collect();
    d.sort_by(f64::total_cmp);
    let pos = quantile.clamp(0.0, 1.0) * (d.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(d.len() - 1);
    Some(d[lo] + (pos - lo as f64) * (d[hi] - d[lo]))
}

/// The R a segmentation of these points uses (module docs): `params.radius_const_mm` when
/// adapting is off or the trial too short to measure, else the gain times the spread, between
/// the floor and the ceiling.
pub fn adapted_radius_const_mm(params: &Params, points_mm: &[f64], rate_hz: f64) -> f64 {
    let r = params.radius_const_mm;
    let gain = params.radius_adapt_gain();
    if gain <= 0.0 {
        return r;
    }
    match still_spread_mm(points_mm, rate_hz, params.radius_adapt_quantile) {
        Some(spread) => (gain * spread).clamp(params.radius_adapt_min * r, params.radius_adapt_max * r),
        None => r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::Method;

    /// Points moving along x by `step_mm[i]` from frame i to i + 1.
    fn walk(step_mm: &[f64]) -> Vec<f64> {
        let mut x = 0.0;
        let mut out = vec![0.0; POINT_DIM];
        for s in step_mm {
            x += s;
            let mut p = vec![0.0; POINT_DIM];
            p[0] = x;
            out.extend(p);
        }
        out
    }

    #[test]
    fn spread_is_the_quantile_of_lagged_distances_by_brute_force() {
        let steps: Vec<f64> = (0..200).map(|i| ((i * 37 % 11) as f64) * 0.3).collect();
        let pts = walk(&steps);
        let n = pts.len() / POINT_DIM;
        let quantile = |lag: usize, q: f64| {
            let mut d: Vec<f64> = (0..n - lag).map(|i| (pts[(i + lag) * POINT_DIM] - pts[i * POINT_DIM]).abs()).collect();
            d.sort_by(f64::total_cmp);
            let pos = q * (d.len() - 1) as f64;
            d[pos as usize] + pos.fract() * (d[pos as usize + 1] - d[pos as usize])
        };
        for q in [SPREAD_QUANTILE, 0.1, 0.5] {
            assert!((still_spread_mm(&pts, 60.0, q).unwrap() - quantile(8, q)).abs() < 1e-9, "{q}");
            // At 120 Hz the lag is 16 frames.
            assert!((still_spread_mm(&pts, 120.0, q).unwrap() - quantile(16, q)).abs() < 1e-9, "{q}");
        }
        assert_eq!(still_spread_mm(&pts[..8 * POINT_DIM], 60.0, SPREAD_QUANTILE), None);
    }

    #[test]
    fn the_radius_stays_between_floor_and_ceiling() {
        // 1 mm per frame: the spread is 8 mm.
        let pts = walk(&[1.0; 100]);
        assert!((still_spread_mm(&pts, 60.0, SPREAD_QUANTILE).unwrap() - 8.0).abs() < 1e-9);
        let p = |gain: f64| Params { radius_const_mm: 4.0, radius_adapt_gain: Some(gain), radius_adapt_min: 0.8, radius_adapt_max: 1.5, ..Params::default() };
        assert_eq!(adapted_radius_const_mm(&p(0.0), &pts, 60.0), 4.0);
        assert!((adapted_radius_const_mm(&p(0.6), &pts, 60.0) - 4.8).abs() < 1e-9);
        assert_eq!(adapted_radius_const_mm(&p(1.0), &pts, 60.0), 6.0);
        assert_eq!(adapted_radius_const_mm(&p(0.3), &pts, 60.0), 3.2);
        // A still hand: the floor.
        assert_eq!(adapted_radius_const_mm(&p(1.0), &walk(&[0.0; 100]), 60.0), 3.2);
        // Too short to measure: R as given.
        assert_eq!(adapted_radius_const_mm(&p(1.0), &walk(&[1.0; 5]), 60.0), 4.0);
        // The preset: handseg adapts (0.8 × 8 mm, within 0.9–1.75 × 4 mm), the paper's
        // methods do not.
        let preset = |m: Method| Params { radius_const_mm: 4.0, ..Params::for_method(m) };
        assert!((adapted_radius_const_mm(&preset(Method::Handseg), &pts, 60.0) - 6.4).abs() < 1e-9);
        let calm = walk(&[0.1; 100]);
        assert!((adapted_radius_const_mm(&preset(Method::Handseg), &calm, 60.0) - 3.6).abs() < 1e-9);
        assert_eq!(adapted_radius_const_mm(&preset(Method::Paper), &pts, 60.0), 4.0);
        assert_eq!(adapted_radius_const_mm(&preset(Method::Handseg).with_fixed_radius(), &pts, 60.0), 4.0);
    }

    #[test]
    fn bad_adaptation_parameters_are_refused() {
        let ok = Params::default();
        assert!(ok.check().is_ok());
        for bad in [
            Params { radius_adapt_gain: Some(-0.5), ..ok.clone() },
            Params { radius_adapt_gain: Some(f64::NAN), ..ok.clone() },
            Params { radius_adapt_min: 2.0, radius_adapt_max: 1.5, ..ok.clone() },
            Params { radius_adapt_min: 0.0, ..ok.clone() },
            Params { radius_adapt_max: f64::INFINITY, ..ok.clone() },
            Params { radius_adapt_quantile: 0.0, ..ok.clone() },
            Params { radius_adapt_quantile: 1.0, ..ok.clone() },
            Params { radius_adapt_quantile: f64::NAN, ..ok.clone() },
        ] {
            let e = bad.check().unwrap_err().to_string();
            assert!(e.contains("radius"), "{e}");
        }
        // Off, the gain is 0 whatever the preset.
        assert_eq!(ok.with_fixed_radius().radius_adapt_gain(), 0.0);
        assert_eq!(ok.radius_adapt_gain(), 0.8);
    }
}
