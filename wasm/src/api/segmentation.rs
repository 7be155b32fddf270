//! Segmentation for the SSSM view (web/src/wasm/core.ts `CoreSegmentJob`,
//! `CoreSegmentation`; paper §4): a steppable job on a trial and its result — summary,
//! contours, the SSSM image, cell readouts — through `evaluation::view`, plus the method
//! presets and defaults the parameter panel reads ([`method_presets_json`]).
use super::params_from_json;
use super::trial::TrialHandle;
use crate::evaluation::view::{Palette, ViewJob, ViewResult};
use wasm_bindgen::prelude::*;

#[wasm_bindgen]
impl TrialHandle {
    /// A segmentation job on this trial (paper §4) with `params_json` (see
    /// `pipeline::Params`), scored against the attached annotation when there is one.
    /// Step it with [`SegmentJob::step`].
    pub fn segment_job(&self, params_json: &str) -> Result<SegmentJob, JsError> {
        let params = params_from_json(params_json)?;
        ViewJob::new(&self.trial, self.annotation.as_ref(), &params)
            .map(|job| SegmentJob { job })
            .map_err(|e| JsError::new(&format!("{}: {e}", self.trial.name)))
    }
}

/// A segmentation in progress; each [`SegmentJob::step`] does a bounded amount of work so
/// the worker can post progress between steps.
#[wasm_bindgen]
pub struct SegmentJob {
    job: ViewJob,
}

#[wasm_bindgen]
impl SegmentJob {
    /// Works on at most `max_rows` rows of the current stage; true when the job is done.
    pub fn step(&mut self, max_rows: u32) -> bool {
        self.job.step(max_rows as usize);
        self.job.is_done()
    }

    /// The current stage: `neighbours`, `contours`, `segments` or `done`.
    pub fn stage(&self) -> String {
        self.job.progress().stage.name().to_string()
    }

    /// Rows done in the current stage.
    pub fn done(&self) -> f64 {
        self.job.progress().done
    }

    /// Rows in the current stage.
    pub fn total(&self) -> f64 {
        self.job.progress().total
    }

    /// Finishes the job (running what is left) and returns its result; the job is consumed.
    pub fn finish(self) -> SegmentationResult {
        SegmentationResult { result: self.job.finish() }
    }
}

/// A finished segmentation: summary, contours, images and cell readouts for the view.
#[wasm_bindgen]
pub struct SegmentationResult {
    result: ViewResult,
}

#[wasm_bindgen]
impl SegmentationResult {
    /// Number of frames.
    pub fn n_frames(&self) -> u32 {
        self.result.n_frames() as u32
    }

    /// JSON of `view::ViewSummary`: `n_frames`, `method`, `search`, `dim`,
    /// `radius_const_mm`, `radius_mm`, `segments` (`[[start, end), …]`, 0-based),
    /// `cuts`, `populated_fraction` (or null), `scores` (paper §6.2, or null).
    pub fn summary_json(&self) -> String {
        serde_json::to_string(&self.result.summary()).unwrap_or_else(|_| "null".into())
    }

    /// Contours, flat `[s_0, e_0, s_1, e_1, …]`: `2 × n_frames` 0-based inclusive column
    /// indices per row (lower contour `s`, upper contour `e`, paper Fig. 2 b).
    pub fn contours(&self) -> Vec<u32> {
        self.result.seg.contours_flat()
    }

    /// RGBA8 image of the SSSM window rows `[row0, row1)` × columns `[col0, col1)` at
    /// `width × height` pixels, row-major `height × width × 4` bytes (top row `row0`);
    /// `palette` is `paper` (Fig. 2: grey by distance, empty blue) or `safe`.
    #[allow(clippy::too_many_arguments)]
    pub fn image(&self, row0: u32, row1: u32, col0: u32, col1: u32, width: u32, height: u32, palette: &str) -> Result<Vec<u8>, JsError> {
        let palette = Palette::parse(palette).ok_or_else(|| JsError::new(&format!("unknown palette '{palette}'")))?;
        // At most 4096² pixels: a canvas never needs more, and it bounds the allocation.
        let (w, h) = (width.min(4096) as usize, height.min(4096) as usize);
        Ok(self.result.image(row0 as usize, row1 as usize, col0 as usize, col1 as usize, w, h, palette))
    }

    /// Counts the populated cells of at most `max_rows` more rows of a banded SSSM (O(n)
    /// per row); true once the populated fraction is known (at once for full lists).
    pub fn count_step(&mut self, max_rows: u32) -> bool {
        self.result.count_step(max_rows as usize)
    }

    /// Progress of the count: `[cells counted, cells in all]` (strict upper triangle).
    pub fn count_progress(&self) -> Vec<f64> {
        let (done, total) = self.result.count_progress();
        vec![done, total]
    }

    /// The populated fraction when known (full lists, or counted), else undefined.
    pub fn populated_fraction(&self) -> Option<f64> {
        self.result.populated_fraction
    }

    /// Cell `(i, j)` (0-based): `[distance_mm, in_radius (1 or 0)]`, empty outside the matrix.
    pub fn cell(&self, i: u32, j: u32) -> Vec<f64> {
        self.result
            .cell(i as usize, j as usize)
            .map_or_else(Vec::new, |c| vec![c.distance_mm, if c.in_radius { 1.0 } else { 0.0 }])
    }
}

/// The method presets and parameter defaults as one JSON document
/// (`pipeline::presets::method_presets`, format `handseg-method-presets/1`): per method
/// (`paper`, `paper-nr`, `handseg`, `voegele`, `speed`) its time-stacking offsets,
/// reprojection on/off, radius constant R (mm), ignoreband B (frames), reprojection and
/// neighbour-merge thresholds, the resolved contour and segment choices and the full
/// parameters; plus the defaults `{}` parses to. The shape is documented in
/// wasm/src/pipeline/presets.rs.
#[wasm_bindgen]
pub fn method_presets_json() -> String {
    crate::pipeline::presets::method_presets_json()
}
