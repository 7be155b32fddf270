//! The parameter sweep of paper §6.1 / Fig. 3: the mean measures of §6.2 over annotated
//! trials on a grid of radius constant R × ignoreband B, with and without reprojection.
//! Pure and cell by cell ([`sweep_cell`]), so a worker can run it with progress; every
//! cell goes through [`pipeline::evaluate_trial`], the one orchestration.
use crate::graspdb14::{Annotation, Trial};
use crate::hand_model::HandModel;
use crate::pipeline::{self, Params, PipelineError};
use serde::Serialize;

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
    let evals = trials.iter().map(|(t, a)| pipeline::evaluate_trial(t, a, model, &params)).collect::<Result<Vec<_>, _>>()?;
    let s = pipeline::summarise(&evals);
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
        let trial = crate::graspdb14::parse_trial(name, &t).unwrap();
        let annotation = crate::graspdb14::parse_annotation(name, &a, Some(trial.n_frames())).unwrap();
        let model = HandModel::graspdb14_default();
        let base = Params::default();
        let pairs = vec![(trial, annotation)];
        let grid = SweepGrid { radii_mm: vec![4.0, 5.0], ignorebands_frames: vec![3], reproject: vec![false, true] };
        let cells = sweep(&pairs, &model, &base, &grid).unwrap();
        assert_eq!(cells.len(), 4);
        let e = pipeline::evaluate_trial(&pairs[0].0, &pairs[0].1, &model, &cell_params(&base, 5.0, 3, true)).unwrap();
        let c = &cells[3];
        assert_eq!((c.radius, c.ignoreband, c.reproject), (5.0, 3, true));
        assert_eq!(c.overlap_union, e.scores.mean_overlap_union());
        assert_eq!(c.number_of_cuts, e.scores.number_of_cuts as f64);
        assert!(c.overlap_union > 0.3, "{c:?}");
    }
}
