//! How still a stretch of frames is: the mean distance of its 15-D points from their centroid
//! (mm). The gap scale ([`crate::pipeline::gaps`]) and the short still parts
//! ([`crate::segmentation::segment`]) keep a segment only if it is about as still as the
//! segments found, so a slow stretch of a reach or a return (which moves more) is left out.
use crate::base::interval::Interval;
use crate::kinematics::features::POINT_DIM;

/// Mean distance (mm) of the 15-D points of frames `s` from their centroid; `points_mm` is
/// frame-major `n × 15`. Frames beyond the points count as absent (0 for none).
pub fn spread_mm(points_mm: &[f64], s: Interval) -> f64 {
    let n_frames = points_mm.len() / POINT_DIM;
    let (a, b) = (s.start_frame.min(n_frames), s.end_frame.min(n_frames));
    if b <= a {
        return 0.0;
    }
    let pts = &points_mm[a * POINT_DIM..b * POINT_DIM];
    let n = (b - a) as f64;
    let mut centre = [0.0; POINT_DIM];
    for p in pts.chunks_exact(POINT_DIM) {
        for (c, v) in centre.iter_mut().zip(p) {
            *c += v / n;
        }
    }
    pts.chunks_exact(POINT_DIM).map(|p| p.iter().zip(&centre).map(|(v, c)| (v - c) * (v - c)).sum::<f64>().sqrt()).sum::<f64>() / n
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spread_of_two_postures_is_half_their_distance() {
        // Two frames 6 mm apart along one axis, then a still frame: centroid in the middle.
        let mut pts = vec![0.0; 3 * POINT_DIM];
        pts[POINT_DIM] = 6.0;
        assert!((spread_mm(&pts, Interval::new(0, 2)) - 3.0).abs() < 1e-12);
        assert_eq!(spread_mm(&pts, Interval::new(2, 3)), 0.0);
        assert_eq!(spread_mm(&pts, Interval::new(2, 9)), 0.0, "clipped to the frames there are");
    }
}
