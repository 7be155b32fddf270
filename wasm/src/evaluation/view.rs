//! What the browser's SSSM view needs from one segmentation, pure Rust so it is tested
//! natively; the browser face (`api/segmentation.rs`) only binds it.
//!
//! A [`ViewJob`] is a [`SegmentationJob`] (paper §4, steppable). Its [`ViewResult`] answers
//! what the view asks: the summary with the paper §6.2 measures against the trial's
//! annotation, the RGBA image of a window ([`crate::segmentation::raster`], paper Fig. 2 colours or a
//! colour-blind-safe palette), the readout of one cell (stacked distance in mm, inside the
//! radius or not), and — when the SSSM is banded and so keeps no full lists — a step-wise
//! count of its populated fraction ([`ViewResult::count_step`], row chunk by row chunk with
//! [`crate::segmentation::sssm::Sssm::upper_populated_rows`]), so the segments can be shown before the
//! O(n²) count is done.
use crate::base::interval::Interval;
use crate::evaluation::measures::{self, MeanStd, TrialScores};
use crate::io::graspdb14::{self, Annotation, Trial};
use crate::kinematics::features::{clamp_frame, POINT_DIM};
use crate::kinematics::hand_model::HandModel;
use crate::pipeline::{self, Params, PipelineError, Search, Segmentation, SegmentationJob, Stage};
use crate::segmentation::neighbours::squared_distance;
use crate::segmentation::raster::{EMPTY_RGBA, FAR_GREY};
use serde::Serialize;

/// The stage a [`ViewJob`] is in (the pipeline's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ViewStage {
    /// Full-list neighbour search (rows).
    Neighbours,
    /// Row runs around the diagonal (rows).
    Contours,
    /// Candidates, merges, reprojection (one step).
    Segments,
    /// Finished.
    Done,
}

impl ViewStage {
    /// The kebab-case name (`neighbours`, `contours`, `segments`, `done`).
    pub fn name(self) -> &'static str {
        match self {
            ViewStage::Neighbours => "neighbours",
            ViewStage::Contours => "contours",
            ViewStage::Segments => "segments",
            ViewStage::Done => "done",
        }
    }
}

/// Progress of a [`ViewJob`]: `done` of `total` rows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ViewProgress {
    /// The stage the next step works on.
    pub stage: ViewStage,
    /// Units done in this stage.
    pub done: f64,
    /// Units in this stage.
    pub total: f64,
}

/// Counting state of the populated fraction: next row and strict-upper cells so far.
struct Count {
    next_row: usize,
    upper: usize,
}

enum State {
    Pipeline(SegmentationJob),
    Done(Box<Segmentation>),
    Taken,
}

/// One segmentation for the view, in steps (module docs).
pub struct ViewJob {
    state: State,
    points_mm: Vec<f64>,
    params: Params,
    reference: Option<Vec<Interval>>,
}

impl ViewJob {
    /// A job on `trial` with `params`; the measures are scored against `annotation` when
    /// given.
    pub fn new(trial: &Trial, annotation: Option<&Annotation>, params: &Params) -> Result<ViewJob, PipelineError> {
        let points_mm = pipeline::trial_points_mm(trial, &HandModel::graspdb14_default(), params.wrist)?;
        let job = SegmentationJob::from_points_at(&points_mm, trial.rate_hz, params)?;
        Ok(ViewJob { state: State::Pipeline(job), points_mm, params: params.clone(), reference: annotation.map(graspdb14::reference_segments) })
    }

    /// Where the job stands, without working.
    pub fn progress(&self) -> ViewProgress {
        match &self.state {
            State::Pipeline(job) => {
                let p = job.progress();
                let stage = match p.stage {
                    Stage::Neighbours => ViewStage::Neighbours,
                    Stage::Contours => ViewStage::Contours,
                    Stage::Segments => ViewStage::Segments,
                    Stage::Done => ViewStage::Done,
                };
                ViewProgress { stage, done: p.done as f64, total: p.total as f64 }
            }
            State::Done(..) | State::Taken => ViewProgress { stage: ViewStage::Done, done: 1.0, total: 1.0 },
        }
    }

    /// Works on at most `max_rows` rows of the current stage; returns the progress after.
    pub fn step(&mut self, max_rows: usize) -> ViewProgress {
        self.state = match std::mem::replace(&mut self.state, State::Taken) {
            State::Pipeline(mut job) => {
                if !job.is_done() {
                    job.step(max_rows.max(1));
                }
                if job.is_done() {
                    State::Done(Box::new(job.finish()))
                } else {
                    State::Pipeline(job)
                }
            }
            done => done,
        };
        self.progress()
    }

    /// True when the result is ready.
    pub fn is_done(&self) -> bool {
        matches!(self.state, State::Done(..))
    }

    /// Runs the remaining steps and returns the result.
    pub fn finish(mut self) -> ViewResult {
        while !self.is_done() {
            self.step(usize::MAX);
        }
        let seg = match std::mem::replace(&mut self.state, State::Taken) {
            State::Done(seg) => seg,
            // The loop above ends only on `Done`.
            _ => unreachable!("a finished view job holds its segmentation"),
        };
        ViewResult {
            populated_fraction: seg.populated_fraction(),
            seg: *seg,
            count: Count { next_row: 0, upper: 0 },
            points_mm: self.points_mm,
            params: self.params,
            reference: self.reference,
        }
    }
}

/// Colours of the SSSM image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Palette {
    /// Paper Fig. 2: populated cells white → dark grey by distance, empty cells blue.
    Paper,
    /// Colour-blind safe and greyscale safe: populated cells stay light (white → mid grey),
    /// empty cells very dark blue, so they differ in lightness, not only in hue.
    Safe,
}

impl Palette {
    /// `paper` or `safe`.
    pub fn parse(name: &str) -> Option<Palette> {
        match name {
            "paper" => Some(Palette::Paper),
            "safe" => Some(Palette::Safe),
            _ => None,
        }
    }
}

/// Empty cells in the [`Palette::Safe`] image, RGBA.
pub const SAFE_EMPTY_RGBA: [u8; 4] = [10, 30, 70, 255];
/// Grey of a populated cell at the radius in the [`Palette::Safe`] image (0 mm is 255).
pub const SAFE_FAR_GREY: u8 = 120;

/// The safe palette's grey for the paper palette's grey `g` (`FAR_GREY..=255` → `SAFE_FAR_GREY..=255`).
fn safe_grey(g: u8) -> u8 {
    let t = (g.saturating_sub(FAR_GREY)) as f64 / (255 - FAR_GREY) as f64;
    (SAFE_FAR_GREY as f64 + t * (255 - SAFE_FAR_GREY) as f64).round() as u8
}

/// The view's reading of one SSSM cell.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// Stacked feature distance `‖F_i − F_j‖` in mm (computed for any cell).
    pub distance_mm: f64,
    /// True when `j ∈ S_i` (the cell is populated).
    pub in_radius: bool,
}

/// The paper §6.2 measures of the result against the trial's reference annotation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewScores {
    /// Per-interval and per-cut values.
    pub trial: TrialScores,
    /// Overlap union ratio over the reference intervals, mean ± std.
    pub overlap_union: MeanStd,
    /// Cut localisation over the reference cuts, frames, mean ± std.
    pub cut_localisation_frames: MeanStd,
}

/// What the view shows about a finished segmentation (JSON for the browser).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewSummary {
    /// Number of frames.
    pub n_frames: usize,
    /// Method preset name (`paper`, `paper-nr`, `handseg`).
    pub method: &'static str,
    /// How the SSSM was built.
    pub search: Search,
    /// Stacked dimension N.
    pub dim: usize,
    /// R in mm, as the segmentation used it (adapted to the trial where the method adapts
    /// it: docs/method.md §4).
    pub radius_const_mm: f64,
    /// r = R·√N in mm.
    pub radius_mm: f64,
    /// Segments, half-open 0-based `[start, end)`, sorted.
    pub segments: Vec<[usize; 2]>,
    /// Cuts (boundary positions, paper §6.2).
    pub cuts: Vec<usize>,
    /// Populated fraction of the whole SSSM, when known.
    pub populated_fraction: Option<f64>,
    /// The measures when the trial has a reference annotation with segments.
    pub scores: Option<ViewScores>,
}

/// A finished segmentation with what the view needs to answer questions about it.
pub struct ViewResult {
    /// The segmentation.
    pub seg: Segmentation,
    /// Populated fraction of the whole SSSM, when known (full lists, or counted).
    pub populated_fraction: Option<f64>,
    count: Count,
    points_mm: Vec<f64>,
    params: Params,
    reference: Option<Vec<Interval>>,
}

impl ViewResult {
    /// Number of frames.
    pub fn n_frames(&self) -> usize {
        self.seg.n_frames()
    }

    /// The summary with the measures (paper §6.2) against the reference, if any.
    pub fn summary(&self) -> ViewSummary {
        let n = self.n_frames();
        let scores = self.reference.as_ref().filter(|r| !r.is_empty()).map(|reference| {
            let trial = measures::score_trial(reference, self.seg.segments(), n, self.params.overlap_reading);
            ViewScores {
                overlap_union: MeanStd::of(&trial.overlap_union),
                cut_localisation_frames: MeanStd::of(&trial.cut_localisation_frames),
                trial,
            }
        });
        ViewSummary {
            n_frames: n,
            method: self.params.method.name(),
            search: self.params.search,
            dim: self.seg.dim,
            radius_const_mm: self.seg.radius_const_mm,
            radius_mm: self.seg.radius_mm,
            segments: self.seg.segments().iter().map(|s| [s.start_frame, s.end_frame]).collect(),
            cuts: self.seg.cuts(),
            populated_fraction: self.populated_fraction,
            scores,
        }
    }

    /// Counts the populated cells of at most `max_rows` more rows (strict upper triangle,
    /// doubled, plus the diagonal); true once the populated fraction is known.
    pub fn count_step(&mut self, max_rows: usize) -> bool {
        if self.populated_fraction.is_some() {
            return true;
        }
        let n = self.n_frames();
        let to = self.count.next_row.saturating_add(max_rows.max(1)).min(n);
        self.count.upper += self.seg.sssm.upper_populated_rows(self.count.next_row, to);
        self.count.next_row = to;
        if to >= n {
            self.populated_fraction = Some(if n == 0 { 0.0 } else { (2 * self.count.upper + n) as f64 / (n * n) as f64 });
        }
        self.populated_fraction.is_some()
    }

    /// The count's progress: cells of the strict upper triangle counted and in all.
    pub fn count_progress(&self) -> (f64, f64) {
        let n = self.n_frames() as f64;
        let rows = self.count.next_row as f64;
        // Σ_{i<rows} (n − 1 − i) = rows·(n − 1) − rows·(rows − 1)/2.
        let cells = |r: f64| r * (n - 1.0) - r * (r - 1.0) / 2.0;
        if self.populated_fraction.is_some() {
            return (cells(n), cells(n));
        }
        (cells(rows), cells(n))
    }

    /// Cell `(i, j)`: its stacked distance (mm) and whether it is populated; `None` outside
    /// the matrix.
    pub fn cell(&self, i: usize, j: usize) -> Option<Cell> {
        let n = self.n_frames();
        if i >= n || j >= n {
            return None;
        }
        let distance_mm = stacked_distance_mm(&self.points_mm, POINT_DIM, &self.seg.offsets, i, j);
        Some(Cell { distance_mm, in_radius: self.seg.sssm.is_neighbour(i, j) })
    }

    /// RGBA8 image of the window `[row0, row1) × [col0, col1)` at `width × height` pixels
    /// ([`crate::segmentation::raster::render_rgba`], row-major `height × width × 4`), in `palette`.
    pub fn image(&self, row0: usize, row1: usize, col0: usize, col1: usize, width: usize, height: usize, palette: Palette) -> Vec<u8> {
        let mut img = self.seg.sssm_rgba(row0, row1, col0, col1, width, height);
        if palette == Palette::Safe {
            for px in img.chunks_exact_mut(4) {
                if px == EMPTY_RGBA {
                    px.copy_from_slice(&SAFE_EMPTY_RGBA);
                } else if px[3] != 0 {
                    let g = safe_grey(px[0]);
                    px[..3].fill(g);
                }
            }
        }
        img
    }
}

/// Stacked distance `‖F_i − F_j‖` (mm) of frames `i` and `j` from per-frame points
/// (frame-major `n × dim`, mm) and stacking `offsets`, indices clamped as
/// [`crate::kinematics::features::stack`] does. `i`, `j` must be frame indices.
pub fn stacked_distance_mm(points_mm: &[f64], dim: usize, offsets: &[i32], i: usize, j: usize) -> f64 {
    let n = if dim == 0 { 0 } else { points_mm.len() / dim };
    let at = |t: usize| &points_mm[t * dim..(t + 1) * dim];
    offsets
        .iter()
        .map(|&o| squared_distance(at(clamp_frame(i as i64 + o as i64, n)), at(clamp_frame(j as i64 + o as i64, n))))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::features::stack;
    use crate::io::graspdb14::{parse_annotation, parse_trial, write_trial, AngleUnits, TrialMeta, N_SENSORS};
    use crate::pipeline::{Method, Search};

    /// A trial that rests, bends the fingers, holds, opens and rests again (radians).
    fn rest_bend_rest() -> Trial {
        let mut angles = Vec::new();
        let mut frame = |bend: f64| angles.extend((0..N_SENSORS).map(|k| if k % 3 == 0 { -bend } else { 0.0 }));
        for _ in 0..40 {
            frame(0.0);
        }
        for k in 0..30 {
            frame(k as f64 / 30.0 * 0.9);
        }
        for _ in 0..50 {
            frame(0.9);
        }
        for k in 0..30 {
            frame(0.9 - k as f64 / 30.0 * 0.9);
        }
        for _ in 0..40 {
            frame(0.0);
        }
        let n = angles.len() / N_SENSORS;
        let t = Trial {
            name: "03_ex01-rad-001-grasp-su02.txt".into(),
            meta: TrialMeta::default(),
            units: AngleUnits::Radians,
            angles_rad: angles,
            switch: vec![1; n],
            time_s: (0..n).map(|i| i as f64 / 60.0).collect(),
            rate_hz: 60.0,
            dropped_samples: 0,
        };
        // Through the file format, as the browser gets it.
        parse_trial(&t.name, &write_trial(&t)).unwrap()
    }

    #[test]
    fn stacked_distance_matches_the_stacked_features() {
        let pts: Vec<f64> = (0..12 * 2).map(|v| ((v * 37) % 11) as f64).collect();
        let offsets = [-3, 0, 2];
        let f = stack(&pts, 2, &offsets).unwrap();
        for (i, j) in [(0, 0), (0, 11), (5, 7), (11, 1)] {
            let d = squared_distance(&f[i * 6..i * 6 + 6], &f[j * 6..j * 6 + 6]).sqrt();
            assert!((stacked_distance_mm(&pts, 2, &offsets, i, j) - d).abs() < 1e-12, "({i}, {j})");
        }
    }

    #[test]
    fn job_counts_the_populated_fraction_of_the_band_as_the_lists_give_it() {
        let trial = rest_bend_rest();
        let n = trial.n_frames();
        let mut lists = ViewJob::new(&trial, None, &Params { search: Search::BruteForce, ..Params::default() }).unwrap().finish();
        let want = lists.populated_fraction.unwrap();
        assert!(want > 0.1 && want < 0.9, "{want}");
        assert!(lists.count_step(1), "full lists need no count");
        let mut job = ViewJob::new(&trial, None, &Params::default()).unwrap();
        let mut stages = Vec::new();
        let mut last = -1.0;
        while !job.is_done() {
            let p = job.step(17);
            if stages.last() != Some(&p.stage) {
                stages.push(p.stage);
                last = -1.0;
            }
            assert!(p.done >= last && p.done <= p.total, "{p:?}");
            last = p.done;
        }
        assert_eq!(stages, vec![ViewStage::Contours, ViewStage::Segments, ViewStage::Done]);
        let mut band = job.finish();
        assert_eq!(band.populated_fraction, None);
        assert_eq!(band.summary().segments, lists.summary().segments);
        // Counted in chunks that straddle the band's 64-row blocks; progress in cells.
        let (_, total) = band.count_progress();
        assert_eq!(total, (n * (n - 1) / 2) as f64);
        let mut last = -1.0;
        while !band.count_step(23) {
            let (done, t) = band.count_progress();
            assert!(done > last && done < t, "{done} of {t}");
            last = done;
        }
        assert_eq!(band.count_progress(), (total, total));
        assert_eq!(band.populated_fraction, Some(want));
    }

    #[test]
    fn summary_cells_and_images() {
        let trial = rest_bend_rest();
        let n = trial.n_frames();
        let annot = parse_annotation("x_annot.txt", "1 40 .rest\n41 70 reach\n71 120 .grasp\n121 150 retract\n151 190 .rest\n", Some(n)).unwrap();
        let r = ViewJob::new(&trial, Some(&annot), &Params::for_method(Method::Paper)).unwrap().finish();
        let s = r.summary();
        assert_eq!((s.n_frames, s.method, s.dim), (190, "paper", 75));
        assert!((s.radius_mm - 4.25 * 75f64.sqrt()).abs() < 1e-12);
        assert_eq!(s.segments.len(), 3, "{:?}", s.segments);
        assert_eq!(s.cuts.len(), 4);
        let sc = s.scores.as_ref().unwrap();
        assert_eq!(sc.trial.reference_number_of_cuts, 4);
        assert!(sc.overlap_union.mean > 0.7, "{sc:?}");
        // The same measures as the metrics module gives for these segments.
        let seg: Vec<Interval> = s.segments.iter().map(|&[a, b]| Interval::new(a, b)).collect();
        let direct = measures::score_trial(&graspdb14::reference_segments(&annot), &seg, n, Default::default());
        assert_eq!(sc.trial, direct);
        // Cells: the diagonal is populated at distance 0, rest against grasp is not.
        assert_eq!(r.cell(5, 5), Some(Cell { distance_mm: 0.0, in_radius: true }));
        let far = r.cell(5, 95).unwrap();
        assert!(!far.in_radius && far.distance_mm > s.radius_mm, "{far:?}");
        let near = r.cell(5, 20).unwrap();
        assert!(near.in_radius && near.distance_mm <= s.radius_mm);
        assert_eq!(r.cell(n, 0), None);
        // Images: paper colours, the safe palette keeps empty dark and populated light.
        let paper = r.image(0, n, 0, n, 19, 19, Palette::Paper);
        let safe = r.image(0, n, 0, n, 19, 19, Palette::Safe);
        assert_eq!(paper.len(), 19 * 19 * 4);
        let mut kinds = [0usize; 2];
        for (p, q) in paper.chunks_exact(4).zip(safe.chunks_exact(4)) {
            if p == EMPTY_RGBA {
                assert_eq!(q, SAFE_EMPTY_RGBA);
                kinds[0] += 1;
            } else {
                assert!(p[0] == p[1] && p[1] == p[2] && p[0] >= FAR_GREY);
                assert!(q[0] == q[1] && q[1] == q[2] && q[0] >= SAFE_FAR_GREY && q[0] >= p[0]);
                kinds[1] += 1;
            }
        }
        assert!(kinds[0] > 0 && kinds[1] > 0, "{kinds:?}");
        assert_eq!(safe_grey(255), 255);
        assert_eq!(safe_grey(FAR_GREY), SAFE_FAR_GREY);
        // A window: rows 100..110, columns 0..10 (grasp against the first rest) is all empty.
        assert!(r.image(100, 110, 0, 10, 10, 10, Palette::Paper).chunks_exact(4).all(|p| p == EMPTY_RGBA));
        assert_eq!(Palette::parse("safe"), Some(Palette::Safe));
        assert_eq!(Palette::parse("x"), None);
    }

    #[test]
    fn errors_are_the_pipelines() {
        let trial = rest_bend_rest();
        let e = ViewJob::new(&trial, None, &Params { radius_const_mm: 0.0, ..Params::default() }).err().unwrap();
        assert!(e.to_string().contains("radius"), "{e}");
    }
}
