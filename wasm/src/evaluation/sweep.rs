//! The parameter sweep of paper §6.1 / Fig. 3: the mean measures of §6.2 over annotated
//! trials on a grid of radius constant R × ignoreband B, with and without reprojection.
//! Pure and cell by cell ([`sweep_cell`]), so a worker can run it with progress; every
//! cell goes through [`evaluate::evaluate_trial`], the one orchestration.
//!
//! [`SweepJob`] computes the same cells faster and in steps (one trial × one radius per
//! step, for a worker's progress and cancel): the neighbour search and the contours depend
//! on R only, so for one R they are built once ([`pipeline::SegmentationJob`]) and only the
//! segment stage runs for every B × reprojection ([`pipeline::SegmentationJob::segments_with`]).
//! Tested equal to [`sweep`] cell by cell.
use crate::base::interval::Interval;
use crate::evaluation::evaluate;
use crate::evaluation::measures::{self, TrialScores};
use crate::io::graspdb14::{self, Annotation, Trial};
use crate::kinematics::hand_model::HandModel;
use crate::pipeline::{self, Params, PipelineError, SegmentationJob, Stage};
use serde::Serialize;
use std::collections::HashMap;

/// The grid: every radius × every ignoreband × every reprojection setting.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    /// Radius constants R in mm (r = R·√N).
    pub radii_mm: Vec<f64>,
    /// Ignorebands B in frames.
    pub ignorebands_frames: Vec<usize>,
    /// Reprojection off and/or on.
    pub reproject: Vec<bool>,
}

impl Default for SweepGrid {
    /// R 3.5…5.5 mm in steps of 0.25 (9 values) × B 2…6 frames (5) × reprojection off, on:
    /// 90 cells (the ranges of paper Fig. 3).
    fn default() -> SweepGrid {
        SweepGrid { radii_mm: (0..=8).map(|k| 3.5 + 0.25 * k as f64).collect(), ignorebands_frames: (2..=6).collect(), reproject: vec![false, true] }
    }
}

impl SweepGrid {
    /// The cells' parameters in order: reprojection, then radius, then ignoreband.
    pub fn cells(&self) -> Vec<(f64, usize, bool)> {
        let mut out = Vec::new();
        for &rp in &self.reproject {
            for &r in &self.radii_mm {
                for &b in &self.ignorebands_frames {
                    out.push((r, b, rp));
                }
            }
        }
        out
    }
}

/// One cell: its parameters and the means over the trials (paper §6.2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepCell {
    /// Radius constant R in mm.
    pub radius: f64,
    /// Ignoreband B in frames.
    pub ignoreband: usize,
    /// Reprojection on.
    pub reproject: bool,
    /// Mean overlap union ratio over all reference intervals.
    pub overlap_union: f64,
    /// Mean cut localisation in frames over all reference cuts.
    pub cut_localisation: f64,
    /// Mean number of cuts per trial.
    pub number_of_cuts: f64,
}

/// `base` with one cell's radius, ignoreband and reprojection.
pub fn cell_params(base: &Params, radius_mm: f64, ignoreband_frames: usize, reproject: bool) -> Params {
    Params { radius_const_mm: radius_mm, ignoreband_frames, reprojection: Some(reproject), ..base.clone() }
}

/// Evaluates one cell over the annotated trials.
pub fn sweep_cell(trials: &[(Trial, Annotation)], model: &HandModel, base: &Params, radius_mm: f64, ignoreband_frames: usize, reproject: bool) -> Result<SweepCell, PipelineError> {
    let params = cell_params(base, radius_mm, ignoreband_frames, reproject);
    let evals = trials.iter().map(|(t, a)| evaluate::evaluate_trial(t, a, model, &params)).collect::<Result<Vec<_>, _>>()?;
    let s = evaluate::summarise(&evals);
    Ok(SweepCell {
        radius: radius_mm,
        ignoreband: ignoreband_frames,
        reproject,
        overlap_union: s.overlap_union.mean,
        cut_localisation: s.cut_localisation.mean,
        number_of_cuts: s.number_of_cuts.mean,
    })
}

/// Evaluates every cell of `grid` (in [`SweepGrid::cells`] order).
pub fn sweep(trials: &[(Trial, Annotation)], model: &HandModel, base: &Params, grid: &SweepGrid) -> Result<Vec<SweepCell>, PipelineError> {
    grid.cells().into_iter().map(|(r, b, rp)| sweep_cell(trials, model, base, r, b, rp)).collect()
}

/// One annotated trial waiting in a [`SweepJob`]: its 15-D points and reference segments.
struct PendingTrial {
    points_mm: Vec<f64>,
    rate_hz: f64,
    reference: Vec<Interval>,
    /// The original trial and annotation, for methods without contours (evaluated cell by cell).
    trial: Trial,
    annotation: Annotation,
    /// Index of the next radius to run.
    next_radius: usize,
}

/// The sweep in steps, sharing the contours of one R across B and reprojection (module docs).
pub struct SweepJob {
    base: Params,
    grid: SweepGrid,
    model: HandModel,
    /// Per cell (in [`SweepGrid::cells`] order), the scores of every finished trial, in order.
    scores: Vec<Vec<TrialScores>>,
    /// Per cell, the scores of the trial in progress.
    current: Vec<Option<TrialScores>>,
    pending: std::collections::VecDeque<PendingTrial>,
    /// Trial × radius units done and queued so far.
    units_done: usize,
    units_total: usize,
    trials_done: usize,
}

impl SweepJob {
    /// A sweep of `grid` around `base` (its method, offsets, wrist, search…).
    pub fn new(base: &Params, grid: SweepGrid) -> Result<SweepJob, PipelineError> {
        base.check()?;
        if grid.radii_mm.iter().any(|r| !(r.is_finite() && *r > 0.0)) {
            return Err(PipelineError::Params(format!("sweep radii {:?} must be positive numbers", grid.radii_mm)));
        }
        let n = grid.cells().len();
        Ok(SweepJob {
            base: base.clone(),
            grid,
            model: HandModel::graspdb14_default(),
            scores: vec![Vec::new(); n],
            current: vec![None; n],
            pending: Default::default(),
            units_done: 0,
            units_total: 0,
            trials_done: 0,
        })
    }

    /// Queues an annotated trial (its points are computed now; trials in raw counts are refused).
    pub fn push_trial(&mut self, trial: Trial, annotation: Annotation) -> Result<(), PipelineError> {
        let points_mm = pipeline::trial_points_mm(&trial, &self.model, self.base.wrist)?;
        let reference = graspdb14::reference_segments(&annotation);
        self.units_total += self.grid.radii_mm.len().max(1);
        self.pending.push_back(PendingTrial { points_mm, rate_hz: trial.rate_hz, reference, trial, annotation, next_radius: 0 });
        Ok(())
    }

    /// `[units done, units queued]`, a unit being one trial at one radius.
    pub fn progress(&self) -> (usize, usize) {
        (self.units_done, self.units_total)
    }

    /// Number of trials finished.
    pub fn trials_done(&self) -> usize {
        self.trials_done
    }

    /// Runs one trial at one radius (every B × reprojection cell of it); true when nothing
    /// is left queued.
    pub fn step(&mut self) -> Result<bool, PipelineError> {
        let Some(t) = self.pending.front_mut() else { return Ok(true) };
        if self.grid.radii_mm.is_empty() {
            self.pending.pop_front();
            self.units_done += 1;
            self.trials_done += 1;
            return Ok(self.pending.is_empty());
        }
        let r = self.grid.radii_mm[t.next_radius];
        let cells = self.grid.cells();
        let n_frames = t.points_mm.len() / crate::kinematics::features::POINT_DIM;
        let first = cells.iter().position(|c| c.0 == r);
        let shared = match first {
            Some(k) if self.base.method.uses_contours() => {
                let (_, b, rp) = cells[k];
                let mut job = SegmentationJob::from_points_at(&t.points_mm, t.rate_hz, &cell_params(&self.base, r, b, rp))?;
                while job.progress().stage != Stage::Segments && !job.is_done() {
                    job.step(usize::MAX);
                }
                Some(job)
            }
            _ => None,
        };
        let mut memo = HashMap::new();
        for (k, &(cr, b, rp)) in cells.iter().enumerate() {
            if cr != r {
                continue;
            }
            let params = cell_params(&self.base, r, b, rp);
            let segments = match shared.as_ref().and_then(|job| job.segments_with(&params, &mut memo)) {
                Some(s) => s,
                None => evaluate::evaluate_trial(&t.trial, &t.annotation, &self.model, &params)?.segments,
            };
            self.current[k] = Some(measures::score_trial(&t.reference, &segments, n_frames, self.base.overlap_reading));
        }
        t.next_radius += 1;
        self.units_done += 1;
        if t.next_radius >= self.grid.radii_mm.len() {
            for (k, c) in self.current.iter_mut().enumerate() {
                if let Some(s) = c.take() {
                    self.scores[k].push(s);
                }
            }
            self.pending.pop_front();
            self.trials_done += 1;
        }
        Ok(self.pending.is_empty())
    }

    /// The cells over the trials finished so far (means pooled as [`evaluate::summarise`]).
    pub fn cells(&self) -> Vec<SweepCell> {
        self.grid
            .cells()
            .into_iter()
            .zip(&self.scores)
            .map(|((radius, ignoreband, reproject), scores)| {
                let s = measures::summarise(scores);
                SweepCell {
                    radius,
                    ignoreband,
                    reproject,
                    overlap_union: s.overlap_union.mean,
                    cut_localisation: s.cut_localisation.mean,
                    number_of_cuts: s.number_of_cuts.mean,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_grid_is_90_cells_in_order() {
        let g = SweepGrid::default();
        assert_eq!(g.radii_mm, vec![3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0, 5.25, 5.5]);
        let cells = g.cells();
        assert_eq!(cells.len(), 90);
        assert_eq!((cells[0], cells[1], cells[89]), ((3.5, 2, false), (3.5, 3, false), (5.5, 6, true)));
    }

    #[test]
    fn a_cell_equals_evaluate_trial_with_its_parameters() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/demo");
        let name = "01_11_ex03-rad-121-grasp-su01";
        let (Ok(t), Ok(a)) = (std::fs::read_to_string(dir.join(format!("{name}.txt"))), std::fs::read_to_string(dir.join(format!("{name}_annot.txt")))) else {
            println!("skipped: demo trial {name} not found");
            return;
        };
        let trial = crate::io::graspdb14::parse_trial(name, &t).unwrap();
        let annotation = crate::io::graspdb14::parse_annotation(name, &a, Some(trial.n_frames())).unwrap();
        let model = HandModel::graspdb14_default();
        let base = Params::default();
        let pairs = vec![(trial, annotation)];
        let grid = SweepGrid { radii_mm: vec![4.0, 5.0], ignorebands_frames: vec![3], reproject: vec![false, true] };
        let cells = sweep(&pairs, &model, &base, &grid).unwrap();
        assert_eq!(cells.len(), 4);
        let e = evaluate::evaluate_trial(&pairs[0].0, &pairs[0].1, &model, &cell_params(&base, 5.0, 3, true)).unwrap();
        let c = &cells[3];
        assert_eq!((c.radius, c.ignoreband, c.reproject), (5.0, 3, true));
        assert_eq!(c.overlap_union, e.scores.mean_overlap_union());
        assert_eq!(c.number_of_cuts, e.scores.number_of_cuts as f64);
        assert!(c.overlap_union > 0.3, "{c:?}");
    }

    /// The demo trials with their annotations (data/demo), the first `max`; None when absent.
    fn demo_pairs(max: usize) -> Option<Vec<(Trial, Annotation)>> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/demo");
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .ok()?
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".txt") && !n.ends_with("_annot.txt"))
            .collect();
        names.sort();
        let mut out = Vec::new();
        for n in names.into_iter().take(max) {
            let stem = n.trim_end_matches(".txt");
            let t = std::fs::read_to_string(dir.join(&n)).ok()?;
            let a = std::fs::read_to_string(dir.join(format!("{stem}_annot.txt"))).ok()?;
            let trial = crate::io::graspdb14::parse_trial(&n, &t).ok()?;
            let annotation = crate::io::graspdb14::parse_annotation(&n, &a, Some(trial.n_frames())).ok()?;
            out.push((trial, annotation));
        }
        Some(out)
    }

    fn run_job(pairs: &[(Trial, Annotation)], base: &Params, grid: &SweepGrid) -> Vec<SweepCell> {
        let mut job = SweepJob::new(base, grid.clone()).unwrap();
        for (t, a) in pairs {
            job.push_trial(t.clone(), a.clone()).unwrap();
        }
        let mut steps = 0;
        let mut last = 0;
        while !job.step().unwrap() {
            steps += 1;
            let (done, total) = job.progress();
            assert!(done > last && done < total, "{done}/{total}");
            last = done;
        }
        assert_eq!(steps + 1, pairs.len() * grid.radii_mm.len());
        assert_eq!(job.progress(), (steps + 1, steps + 1));
        assert_eq!(job.trials_done(), pairs.len());
        job.cells()
    }

    #[test]
    fn the_stepped_job_equals_the_cell_by_cell_sweep() {
        let Some(pairs) = demo_pairs(3) else {
            println!("skipped: data/demo not found");
            return;
        };
        // The whole default grid with the default method (contours shared per R)…
        let grid = SweepGrid::default();
        let base = Params::default();
        assert_eq!(run_job(&pairs, &base, &grid), sweep(&pairs, &HandModel::graspdb14_default(), &base, &grid).unwrap());
        // …the paper's preset, and the baselines without contours (evaluated cell by cell).
        let small = SweepGrid { radii_mm: vec![3.75, 4.25, 5.5], ignorebands_frames: vec![2, 4, 6], reproject: vec![true, false] };
        for method in [pipeline::Method::Paper, pipeline::Method::Voegele] {
            let base = Params::for_method(method);
            let want = sweep(&pairs, &HandModel::graspdb14_default(), &base, &small).unwrap();
            let got = run_job(&pairs, &base, &small);
            assert_eq!(got, want, "{method:?}");
            // The cells differ across the grid (the sweep measures something).
            assert!(got.iter().any(|c| c.overlap_union != got[0].overlap_union), "{method:?}");
        }
        // No trials: every cell is zero; bad radii are refused.
        let empty = SweepJob::new(&base, grid.clone()).unwrap();
        assert!(empty.cells().iter().all(|c| c.overlap_union == 0.0 && c.number_of_cuts == 0.0));
        assert!(SweepJob::new(&base, SweepGrid { radii_mm: vec![f64::NAN], ..grid }).is_err());
    }
}
