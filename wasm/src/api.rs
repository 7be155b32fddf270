//! The only file that uses `wasm-bindgen`: a thin face over the pure core for the
//! browser's compute worker. Arrays cross as flat, copied typed arrays; every function
//! documents the layout and units of what it returns. Errors are `JsError`s whose message
//! is the reader's own `file:line: message`.
use wasm_bindgen::prelude::*;

use crate::io::graspdb14::{self, Annotation, AngleUnits, Setup, Trial};
use crate::kinematics::hand_model::{self, HandModel, WristMode as CoreWristMode, FEATURE_JOINTS, JOINT_NAMES};
use crate::tools::bench::{bench_run, long_trial_angles};
use crate::glove::calibration::{fit_two_pose, Calibration, PoseTargets};
use crate::glove::live::LiveCapture;
use crate::glove::simulate::trial_records;
use crate::glove::{commands, layout, Protocol};
use crate::io::graspdb14::N_SENSORS;
use crate::tools::online_bench::bench_online;
use crate::pipeline::{Params, Search};
use crate::evaluation::view::{Palette, ViewJob, ViewResult};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Installs the panic hook so a Rust panic shows its message in the console.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version, for the about box and for checking that the worker loaded.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// Whether the wrist rotations are applied when computing joint positions (method.md §2).
#[wasm_bindgen]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WristMode {
    /// Wrist flexion and abduction applied (the default).
    Full = 0,
    /// Wrist rotations skipped: the hand's root stays fixed.
    FixedRoot = 1,
}

impl From<WristMode> for CoreWristMode {
    fn from(m: WristMode) -> CoreWristMode {
        match m {
            WristMode::Full => CoreWristMode::Full,
            WristMode::FixedRoot => CoreWristMode::FixedRoot,
        }
    }
}

/// Joint names in skeleton order (`root`, `th-tmc`, …, `lf-tip`), one per joint.
#[wasm_bindgen]
pub fn joint_names() -> Vec<String> {
    JOINT_NAMES.iter().map(|s| s.to_string()).collect()
}

/// Parent joint index per joint of the default GraspDB14 skeleton, −1 for the root;
/// one per joint. Draw a bone from every joint to its parent.
#[wasm_bindgen]
pub fn skeleton_parents() -> Vec<i32> {
    HandModel::graspdb14_default()
        .parents()
        .iter()
        .map(|p| p.map_or(-1, |i| i as i32))
        .collect()
}

/// The five feature joints (th-tip, if-dip, mf-dip, rf-dip, lf-dip; paper §4.1), as joint
/// indices.
#[wasm_bindgen]
pub fn feature_joints() -> Vec<u32> {
    FEATURE_JOINTS.iter().map(|&j| j as u32).collect()
}

/// One GraspDB14 trial held on the Rust side, with its reference annotation if one was
/// set. Free it with `free()` when done.
#[wasm_bindgen]
pub struct TrialHandle {
    trial: Trial,
    annotation: Option<Annotation>,
}

#[wasm_bindgen]
impl TrialHandle {
    /// Parses GraspDB14 trial text; `name` is the file name (it carries the metadata).
    /// Errors name the file, the 1-based line and the problem.
    pub fn parse(name: &str, text: &str) -> Result<TrialHandle, JsError> {
        let trial = graspdb14::parse_trial(name, text).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(TrialHandle { trial, annotation: None })
    }

    /// The file name as given to [`TrialHandle::parse`].
    pub fn name(&self) -> String {
        self.trial.name.clone()
    }

    /// Number of frames.
    pub fn n_frames(&self) -> u32 {
        self.trial.n_frames() as u32
    }

    /// Estimated sample rate (median timestamp step), Hz.
    pub fn rate_hz(&self) -> f64 {
        self.trial.rate_hz
    }

    /// Time of the last frame after the first, seconds.
    pub fn duration_s(&self) -> f64 {
        self.trial.time_s.last().copied().unwrap_or(0.0)
    }

    /// Number of dropped samples (timestamp gaps of about 1.5 nominal steps or more).
    pub fn dropped_samples(&self) -> u32 {
        self.trial.dropped_samples as u32
    }

    /// True when the file holds raw sensor counts instead of radians.
    pub fn raw_counts(&self) -> bool {
        matches!(self.trial.units, AngleUnits::RawCounts)
    }

    /// Set-up from the file name: `controlled` (ex03), `uncontrolled` (ex01),
    /// `single-action` (ex02), `calibration` or `unknown`.
    pub fn setup(&self) -> String {
        match self.trial.meta.setup {
            Setup::Controlled => "controlled",
            Setup::Uncontrolled => "uncontrolled",
            Setup::SingleAction => "single-action",
            Setup::Calibration => "calibration",
            Setup::Unknown => "unknown",
        }
        .to_string()
    }

    /// GraspDB14 object id (1…16), if the name has one.
    pub fn object_id(&self) -> Option<u32> {
        self.trial.meta.object_id
    }

    /// Object name for [`TrialHandle::object_id`].
    pub fn object_name(&self) -> Option<String> {
        self.trial.meta.object_name.clone()
    }

    /// Feix taxonomy grasp id (controlled transport only).
    pub fn grasp_id(&self) -> Option<u32> {
        self.trial.meta.grasp_id
    }

    /// Feix grasp name for [`TrialHandle::grasp_id`].
    pub fn grasp_name(&self) -> Option<String> {
        self.trial.meta.grasp_name.clone()
    }

    /// Subject number (`suNN`).
    pub fn subject(&self) -> Option<u32> {
        self.trial.meta.subject
    }

    /// Trial number.
    pub fn trial_number(&self) -> Option<u32> {
        self.trial.meta.trial
    }

    /// Timestamps: `n_frames` values, seconds since the first frame.
    pub fn time_s(&self) -> Vec<f64> {
        self.trial.time_s.clone()
    }

    /// Joint positions of every frame from the default GraspDB14 skeleton (method.md §2):
    /// frame-major `[frame][joint][xyz]`, `n_frames * joint_names().length * 3` values, mm, in the
    /// root (wrist) frame. These are the positions the segmentation's features use.
    pub fn joint_positions_mm(&self, mode: WristMode) -> Vec<f32> {
        let model = HandModel::graspdb14_default();
        hand_model::trial_joint_positions_mm(&model, &self.trial.angles_rad, mode.into())
            .into_iter()
            .map(|v| v as f32)
            .collect()
    }

    /// Parses and attaches a GraspDB14 `_annot.txt` (checked against this trial's frame
    /// count), replacing any earlier one, and returns its intervals. Errors name the file,
    /// line and problem.
    pub fn set_annotation(&mut self, name: &str, text: &str) -> Result<AnnotationIntervals, JsError> {
        let a = graspdb14::parse_annotation(name, text, Some(self.trial.n_frames()))
            .map_err(|e| JsError::new(&e.to_string()))?;
        let out = AnnotationIntervals::from(&a);
        self.annotation = Some(a);
        Ok(out)
    }
}

/// The intervals of a reference annotation, copied out of the core.
#[wasm_bindgen]
pub struct AnnotationIntervals {
    frames: Vec<u32>,
    labels: Vec<String>,
}

impl From<&Annotation> for AnnotationIntervals {
    fn from(a: &Annotation) -> AnnotationIntervals {
        AnnotationIntervals {
            frames: a.intervals.iter().flat_map(|iv| [iv.start_frame as u32, iv.end_frame as u32]).collect(),
            labels: a.intervals.iter().map(|iv| iv.label.clone()).collect(),
        }
    }
}

#[wasm_bindgen]
impl AnnotationIntervals {
    /// Flat half-open pairs `[start_frame, end_frame)`, 0-based, `2 * n` values in file order.
    pub fn frames(&self) -> Vec<u32> {
        self.frames.clone()
    }

    /// One label per interval of [`AnnotationIntervals::frames`] (`.rest`, `reach-…`, `.grasp`, …).
    pub fn labels(&self) -> Vec<String> {
        self.labels.clone()
    }
}

/// Parses a GraspDB14 `_annot.txt` (1-based inclusive in the file) for a trial of
/// `n_frames` frames. Errors name the file, line and problem (out of range, overlapping…).
#[wasm_bindgen]
pub fn parse_annotation(name: &str, text: &str, n_frames: u32) -> Result<AnnotationIntervals, JsError> {
    graspdb14::parse_annotation(name, text, Some(n_frames as usize))
        .map(|a| AnnotationIntervals::from(&a))
        .map_err(|e| JsError::new(&e.to_string()))
}

/// A plan of synthetic GraspDB14 trials (issue 4; `handseg generate` in the browser).
/// The worker generates it trial by trial, so the page can show progress and stop.
#[wasm_bindgen]
pub struct SynthPlan {
    plan: crate::synth::DatabasePlan,
}

#[wasm_bindgen]
impl SynthPlan {
    /// Plans `subjects` people (1…10) of set-up `setup` (`controlled`, `uncontrolled` or
    /// `both`) from `seed`; the same arguments give the same bytes as the command line.
    #[wasm_bindgen(constructor)]
    pub fn new(subjects: u32, setup: &str, seed: u64) -> Result<SynthPlan, JsError> {
        use crate::synth::{plan_database, SetupChoice, SynthConfig};
        let setup = match setup {
            "controlled" => SetupChoice::Controlled,
            "uncontrolled" => SetupChoice::Uncontrolled,
            "both" => SetupChoice::Both,
            other => return Err(JsError::new(&format!("unknown set-up '{other}' (controlled, uncontrolled or both)"))),
        };
        if !(1..=10).contains(&subjects) {
            return Err(JsError::new(&format!("{subjects} people: choose 1 to 10")));
        }
        Ok(SynthPlan { plan: plan_database(&SynthConfig { subjects, setup, seed }) })
    }

    /// Number of trials in the plan.
    pub fn len(&self) -> u32 {
        self.plan.len() as u32
    }

    /// Generates trial `index` of the plan: `[trial name, trial text, annotation name,
    /// annotation text]`, the two files exactly as `handseg generate` writes them.
    pub fn generate(&self, index: u32) -> Result<Vec<String>, JsError> {
        let t = crate::synth::generate_trial(&self.plan, index as usize)
            .ok_or_else(|| JsError::new(&format!("trial {index} is outside the plan of {}", self.plan.len())))?;
        Ok(vec![t.trial.name.clone(), t.trial_text.clone(), t.annotation_name(), t.annotation_text()])
    }
}

// ---------------------------------------------------------------------------------------
// Segmentation for the SSSM view (issue 3 point 5): a steppable job and its result.

/// Parses the segmentation parameters (JSON of `pipeline::Params`, every field optional,
/// e.g. `{"method":"paper","radius_const_mm":4.25,"offsets":[-6,-1,0,1,6]}`).
fn params_from_json(json: &str) -> Result<Params, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("parameters: {e}")))
}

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

// ---------------------------------------------------------------------------------------
// The benchmark under WASM (issue 3 point 6): the same `bench::bench_run` the native
// `handseg bench` times, with `performance.now()` as the clock and the heap counted by the
// allocator below, as the native binary counts it.

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn performance_now() -> f64;
}

/// The WASM allocator, counting live and peak heap bytes (single-threaded: plain cells).
struct CountingAlloc;

static HEAP_LIVE: AtomicUsize = AtomicUsize::new(0);
static HEAP_PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = HEAP_LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            HEAP_PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        HEAP_LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

/// Heap bytes of the WASM core: `[live, peak since the last reset]`.
#[wasm_bindgen]
pub fn heap_bytes() -> Vec<f64> {
    vec![HEAP_LIVE.load(Ordering::Relaxed) as f64, HEAP_PEAK.load(Ordering::Relaxed) as f64]
}

/// Resets the heap high-water mark of [`heap_bytes`] to the bytes live now.
#[wasm_bindgen]
pub fn heap_reset_peak() {
    HEAP_PEAK.store(HEAP_LIVE.load(Ordering::Relaxed), Ordering::Relaxed);
}

/// Test hook for the out-of-memory handling (issue 9 point 4): reserves `chunk_mib` MiB
/// blocks, at most `max_chunks`, without touching them (so no RAM is used). When the linear
/// memory cannot grow any more the allocator fails and the instance aborts (`unreachable`),
/// exactly as a real out-of-memory would; when the cap comes first the blocks are freed and
/// the MiB reserved returned. `chunk_mib` is capped at 1024 (one allocation ≤ `isize::MAX`).
#[wasm_bindgen]
pub fn debug_exhaust_memory(chunk_mib: u32, max_chunks: u32) -> u32 {
    let chunk_mib = chunk_mib.clamp(1, 1024);
    let mut held: Vec<Vec<u8>> = Vec::new();
    for _ in 0..max_chunks {
        held.push(Vec::with_capacity(chunk_mib as usize * 1024 * 1024 - 1));
        std::hint::black_box(&held);
    }
    held.len() as u32 * chunk_mib
}

/// A long trial for the benchmark: the given GraspDB14 trial texts concatenated in turn to
/// `n_frames` frames (`bench::long_trial_angles`).
#[wasm_bindgen]
pub struct BenchTrial {
    angles_rad: Vec<f64>,
}

#[wasm_bindgen]
impl BenchTrial {
    /// Parses `texts` (one per name in `names`) and builds the `n_frames`-frame trial.
    pub fn build(names: Vec<String>, texts: Vec<String>, n_frames: u32) -> Result<BenchTrial, JsError> {
        let trials = names
            .iter()
            .zip(&texts)
            .map(|(n, t)| graspdb14::parse_trial(n, t).map_err(|e| JsError::new(&e.to_string())))
            .collect::<Result<Vec<_>, _>>()?;
        let sources: Vec<&[f64]> = trials.iter().map(|t| t.angles_rad.as_slice()).collect();
        Ok(BenchTrial { angles_rad: long_trial_angles(&sources, n_frames as usize) })
    }

    /// Runs the pipeline once with `search` (`band`, `kd-tree`, `brute-force`) and
    /// `params_json`; returns the JSON of `bench::BenchRow` plus `peak_bytes` (heap
    /// high-water mark during the run above what was live before, bytes).
    pub fn run(&self, search: &str, params_json: &str) -> Result<String, JsError> {
        let params = params_from_json(params_json)?;
        let search: Search = serde_json::from_value(serde_json::Value::String(search.into()))
            .map_err(|_| JsError::new(&format!("unknown search '{search}'")))?;
        let base = HEAP_LIVE.load(Ordering::Relaxed);
        HEAP_PEAK.store(base, Ordering::Relaxed);
        let mut now = performance_now;
        let row = bench_run(&self.angles_rad, &HandModel::graspdb14_default(), &params, search, &mut now)
            .map_err(|e| JsError::new(&e.to_string()))?;
        let peak = HEAP_PEAK.load(Ordering::Relaxed).saturating_sub(base);
        let mut v = serde_json::to_value(&row).map_err(|e| JsError::new(&e.to_string()))?;
        v["peak_bytes"] = serde_json::json!(peak);
        Ok(v.to_string())
    }

    /// The online benchmark (issue 8 point 6, `online_bench::bench_online`): this trial
    /// streamed frame by frame through forward kinematics, the point and the online update,
    /// each frame timed with `performance.now()`. Returns the JSON of
    /// `online_bench::OnlineBenchReport` plus `heap_live_bytes` (WASM heap in use at the end
    /// of every minute of stream, bytes, one per minute).
    pub fn run_online(&self, params_json: &str, frames_per_minute: u32) -> Result<String, JsError> {
        let params = params_from_json(params_json)?;
        let mut now = performance_now;
        let mut heap = Vec::new();
        let mut on_minute = |_: usize| heap.push(HEAP_LIVE.load(Ordering::Relaxed));
        let report = bench_online(&self.angles_rad, &HandModel::graspdb14_default(), &params, frames_per_minute as usize, &mut now, &mut on_minute)
            .map_err(|e| JsError::new(&e.to_string()))?;
        let mut v = serde_json::to_value(&report).map_err(|e| JsError::new(&e.to_string()))?;
        v["heap_live_bytes"] = serde_json::json!(heap);
        Ok(v.to_string())
    }
}

// ---------------------------------------------------------------------------------------
// Data gloves (issue 8): the live capture for the browser's live worker, the simulated
// glove and calibration helpers. Protocols and calibrations cross as JSON (serde of
// `glove::Protocol`, e.g. `{"kind":"cyber8","sensors":18,"status_byte":true}`, and
// `glove::calibration::Calibration`).

fn protocol_from_json(json: &str) -> Result<Protocol, JsError> {
    let p: Protocol = serde_json::from_str(json).map_err(|e| JsError::new(&format!("glove protocol: {e}")))?;
    p.check().map_err(|e| JsError::new(&e.to_string()))?;
    Ok(p)
}

/// The calibration in `json`, or the protocol's default when `json` is empty.
fn calibration_or_default(protocol: Protocol, json: &str) -> Result<Calibration, JsError> {
    if json.trim().is_empty() {
        return Ok(Calibration::default_for(protocol));
    }
    let cal = Calibration::from_json("calibration", json).map_err(|e| JsError::new(&e.to_string()))?;
    if cal.protocol != protocol {
        return Err(JsError::new(&format!("the calibration is for {:?}, not {protocol:?}", cal.protocol)));
    }
    cal.check().map_err(|e| JsError::new(&e.to_string()))?;
    Ok(cal)
}

/// What the TypeScript side needs to drive a glove of `protocol_json`, as JSON:
/// `{channels: [names in the device's order], measured_columns: [GraspDB14 columns],
/// start: [bytes], stop: [bytes], setup: [[bytes], …] (commands to send before start),
/// baud_rate, count_range: [lowest, highest]}`.
#[wasm_bindgen]
pub fn glove_protocol_info(protocol_json: &str) -> Result<String, JsError> {
    let p = protocol_from_json(protocol_json)?;
    let setup: Vec<&[u8]> = match p {
        Protocol::Cyber8 { status_byte, .. } => {
            let mut s = vec![commands::CYBERGLOVE_PERIOD_60HZ];
            if status_byte {
                s.push(commands::CYBERGLOVE_STATUS_ON);
            }
            s
        }
        Protocol::Cyber16 { .. } => vec![commands::CYBER16_60HZ],
        Protocol::OpenGloves { .. } => vec![],
    };
    Ok(serde_json::json!({
        "channels": layout::channel_names(&p),
        "measured_columns": p.measured_columns(),
        "start": p.start_command(),
        "stop": p.stop_command(),
        "setup": setup,
        "baud_rate": p.default_baud_rate(),
        "count_range": [p.count_range().0, p.count_range().1],
    })
    .to_string())
}

/// The default calibration of `protocol_json` (`Calibration::default_for`) as JSON, with
/// `glove` and `person` set.
#[wasm_bindgen]
pub fn default_calibration_json(protocol_json: &str, glove: &str, person: &str) -> Result<String, JsError> {
    let mut cal = Calibration::default_for(protocol_from_json(protocol_json)?);
    cal.glove = glove.to_string();
    cal.person = person.to_string();
    Ok(cal.to_json())
}

/// Checks a calibration JSON against `protocol_json` and returns it normalised; errors name
/// the problem.
#[wasm_bindgen]
pub fn check_calibration_json(protocol_json: &str, calibration_json: &str) -> Result<String, JsError> {
    Ok(calibration_or_default(protocol_from_json(protocol_json)?, calibration_json)?.to_json())
}

/// `calibration_json` with the lines of a two-point table CSV applied
/// (`Calibration::with_table_csv`: `sensor,raw_a,angle_a_rad,raw_b,angle_b_rad`); errors
/// name `table_name`, the line and the problem.
#[wasm_bindgen]
pub fn calibration_with_table(calibration_json: &str, table_name: &str, table_csv: &str) -> Result<String, JsError> {
    let cal = Calibration::from_json("calibration", calibration_json).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(cal.with_table_csv(table_name, table_csv).map_err(|e| JsError::new(&e.to_string()))?.to_json())
}

/// The two-pose fit (`calibration::fit_two_pose`, the database's pose targets): `flat_raw`,
/// `fist_raw` mean raw counts in GraspDB14 column order (23 values, NaN where not measured),
/// `prior_json` the calibration whose gains the offset-only columns keep. Returns JSON
/// `{calibration, report: {kinds, warnings}}`.
#[wasm_bindgen]
pub fn fit_two_pose_json(prior_json: &str, flat_raw: Vec<f64>, fist_raw: Vec<f64>) -> Result<String, JsError> {
    let prior = Calibration::from_json("calibration", prior_json).map_err(|e| JsError::new(&e.to_string()))?;
    let col = |v: &[f64]| -> Result<[f64; N_SENSORS], JsError> {
        <[f64; N_SENSORS]>::try_from(v).map_err(|_| JsError::new(&format!("a pose needs {N_SENSORS} raw means, not {}", v.len())))
    };
    let (cal, report) = fit_two_pose(&col(&flat_raw)?, &col(&fist_raw)?, &PoseTargets::graspdb14(), &prior, 3.0)
        .map_err(|e| JsError::new(&e.to_string()))?;
    let cal: serde_json::Value = serde_json::from_str(&cal.to_json()).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(serde_json::json!({ "calibration": cal, "report": report }).to_string())
}

/// The bytes a glove of `protocol_json` calibrated by `calibration_json` (empty: the
/// default) would send while the hand moves as the GraspDB14 trial `text` (the simulated
/// glove, `glove::simulate::trial_records`).
#[wasm_bindgen]
pub struct GloveBytes {
    bytes: Vec<u8>,
    ends: Vec<u32>,
    rate_hz: f64,
}

#[wasm_bindgen]
impl GloveBytes {
    /// Encodes trial `name` / `text`; errors name the file, line and problem.
    pub fn simulate(name: &str, text: &str, protocol_json: &str, calibration_json: &str) -> Result<GloveBytes, JsError> {
        let p = protocol_from_json(protocol_json)?;
        let cal = calibration_or_default(p, calibration_json)?;
        let trial = graspdb14::parse_trial(name, text).map_err(|e| JsError::new(&e.to_string()))?;
        let (bytes, ends) = trial_records(&trial, &p, &cal).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(GloveBytes { bytes, ends: ends.iter().map(|&e| e as u32).collect(), rate_hz: trial.rate_hz })
    }

    /// The whole byte stream.
    pub fn bytes(&self) -> Vec<u8> {
        self.bytes.clone()
    }

    /// End offset (exclusive) of every record in [`GloveBytes::bytes`], one per frame.
    pub fn record_ends(&self) -> Vec<u32> {
        self.ends.clone()
    }

    /// The trial's sample rate (Hz): send one record per 1/rate s.
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }
}

/// A live glove stream (`glove::live::LiveCapture`): byte chunks in, calibrated frames,
/// joint positions, the online segmentation and the recording out. Free it when done.
#[wasm_bindgen]
pub struct LiveSession {
    capture: LiveCapture,
}

#[wasm_bindgen]
impl LiveSession {
    /// A session for `protocol_json`, calibrated by `calibration_json` (empty: the
    /// protocol's default), segmented online with `params_json` (`pipeline::Params`).
    #[wasm_bindgen(constructor)]
    pub fn new(protocol_json: &str, calibration_json: &str, params_json: &str) -> Result<LiveSession, JsError> {
        let p = protocol_from_json(protocol_json)?;
        let cal = calibration_or_default(p, calibration_json)?;
        let params = params_from_json(params_json)?;
        let capture = LiveCapture::new(p, cal, HandModel::graspdb14_default(), &params).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(LiveSession { capture })
    }

    /// Takes the next chunk of bytes received at `host_time_ms`; returns the frames it
    /// completed.
    pub fn feed(&mut self, bytes: &[u8], host_time_ms: f64) -> Result<u32, JsError> {
        self.capture.feed(bytes, host_time_ms).map(|n| n as u32).map_err(|e| JsError::new(&e.to_string()))
    }

    /// Ends the stream: the online segmentation finishes (equal to the offline one).
    pub fn finish(&mut self) {
        self.capture.finish();
    }

    /// Frames received.
    pub fn n_frames(&self) -> u32 {
        self.capture.n_frames() as u32
    }

    /// Decoder counters `[good, bad, dropped, discarded_bytes]` (records, records, records,
    /// bytes).
    pub fn counters(&self) -> Vec<f64> {
        let c = self.capture.counters();
        vec![c.good as f64, c.bad as f64, c.dropped as f64, c.discarded_bytes as f64]
    }

    /// Joint positions of the last frame, `N_JOINTS × 3`, mm, wrist frame.
    pub fn joint_positions_mm(&self) -> Vec<f32> {
        self.capture.last_joint_positions_mm().iter().map(|&v| v as f32).collect()
    }

    /// Final segments (never change), flat `[start, end)` frame pairs, 0-based.
    pub fn final_segments(&self) -> Vec<u32> {
        self.capture.online().final_segments().iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }

    /// Pending segments after the final ones (may still change), flat `[start, end)` pairs.
    pub fn pending_segments(&self) -> Vec<u32> {
        self.capture.online().pending_segments().iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }

    /// Delay of every final segment reported while streaming: frames from its end until it
    /// was reported.
    pub fn delays_frames(&self) -> Vec<u32> {
        self.capture.online().delays_frames().iter().map(|&d| d as u32).collect()
    }

    /// Changes whenever the segments change.
    pub fn revision(&self) -> f64 {
        self.capture.online().revision() as f64
    }

    /// A picture of the SSSM so far (`OnlineSegmenter::mask`): `[size, size·size values]`
    /// row-major, 1 populated, 0 empty, 2 not final yet; `size` ≤ `max_size` and ≤ frames.
    pub fn sssm_mask(&self, max_size: u32) -> Vec<u8> {
        let (size, mask) = self.capture.online().mask(max_size.min(1024) as usize);
        let mut out = Vec::with_capacity(mask.len() + 4);
        out.extend_from_slice(&(size as u32).to_le_bytes());
        out.extend(mask);
        out
    }

    /// Mean raw counts of frames `[from, to)` in GraspDB14 column order (23 values, NaN
    /// where the device has no sensor): the calibration wizard's poses.
    pub fn raw_means(&self, from: u32, to: u32) -> Vec<f64> {
        let (from, to) = (from as usize, (to as usize).min(self.capture.n_frames()));
        let mut sum = [0.0; N_SENSORS];
        let protocol = self.capture.protocol();
        for i in from..to {
            let cols = layout::columns_of(&protocol, &self.capture.raw_frame(i));
            for (s, v) in sum.iter_mut().zip(cols) {
                *s += v;
            }
        }
        let k = to.saturating_sub(from).max(1) as f64;
        sum.iter().map(|s| if to > from { s / k } else { f64::NAN }).collect()
    }

    /// Everything received as GraspDB14 trial text named `name` (times `k / rate_hz`
    /// unless the device stamps records).
    pub fn trial_text(&self, name: &str, rate_hz: f64) -> Result<String, JsError> {
        self.capture.trial(name, rate_hz).map(|t| graspdb14::write_trial(&t)).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The raw sidecar CSV of everything received (`frame,device_time_s,status,<channels>`).
    pub fn raw_sidecar_csv(&self) -> String {
        self.capture.raw_sidecar_csv()
    }
}

// ---------------------------------------------------------------------------------------
// The analysis views (issue 5 points 3–5, issue 7 point 4): segments of any method, the
// paper §6.2 measures against any reference, and the parameter sweep in steps.

#[wasm_bindgen]
impl TrialHandle {
    /// Segments this trial at once with `params_json` (any `pipeline::Method`): the
    /// segments as flat half-open pairs `[start_frame, end_frame, …]`, 0-based, sorted
    /// (`2 × segments` values) — what `handseg evaluate` scores.
    pub fn segments_flat(&self, params_json: &str) -> Result<Vec<u32>, JsError> {
        let params = params_from_json(params_json)?;
        let model = HandModel::graspdb14_default();
        crate::pipeline::segment_trial(&self.trial, &model, &params)
            .map(|s| s.segments_flat())
            .map_err(|e| JsError::new(&format!("{}: {e}", self.trial.name)))
    }
}

/// Half-open intervals from flat `[start, end, …]` pairs, checked against `n_frames`.
fn intervals_from_flat(what: &str, flat: &[u32], n_frames: usize) -> Result<Vec<crate::base::interval::Interval>, JsError> {
    if flat.len() % 2 != 0 {
        return Err(JsError::new(&format!("{what}: {} values are not whole [start, end) pairs", flat.len())));
    }
    flat.chunks_exact(2)
        .map(|p| {
            let (s, e) = (p[0] as usize, p[1] as usize);
            if s < e && e <= n_frames {
                Ok(crate::base::interval::Interval::new(s, e))
            } else {
                Err(JsError::new(&format!("{what}: interval [{s}, {e}) is empty or outside the {n_frames} frames")))
            }
        })
        .collect()
}

/// The paper §6.2 measures (`metrics::score_trial`) of computed segments against a
/// reference annotation of a trial of `n_frames` frames, in both readings of the overlap
/// union ratio. `reference_frames`: flat half-open 0-based pairs, one per label in
/// `reference_labels` (only labels starting with `.` — rests, grasps — are segments, as
/// `graspdb14::reference_segments` takes them); `computed_frames`: flat segment pairs.
/// Returns JSON `{"best_iou": TrialScores, "literal": TrialScores}` (`overlap_union` per
/// reference interval, `cut_localisation_frames` per reference cut, `number_of_cuts`,
/// `reference_number_of_cuts`).
#[wasm_bindgen]
pub fn score_segments_json(reference_frames: Vec<u32>, reference_labels: Vec<String>, computed_frames: Vec<u32>, n_frames: u32) -> Result<String, JsError> {
    use crate::base::cuts::OverlapReading;
    use crate::evaluation::measures::score_trial;
    let n = n_frames as usize;
    let all = intervals_from_flat("reference", &reference_frames, n)?;
    if all.len() != reference_labels.len() {
        return Err(JsError::new(&format!("reference: {} intervals but {} labels", all.len(), reference_labels.len())));
    }
    let reference: Vec<_> = all.into_iter().zip(&reference_labels).filter(|(_, l)| l.starts_with('.')).map(|(iv, _)| iv).collect();
    let computed = intervals_from_flat("segments", &computed_frames, n)?;
    let v = serde_json::json!({
        "best_iou": score_trial(&reference, &computed, n, OverlapReading::BestIou),
        "literal": score_trial(&reference, &computed, n, OverlapReading::LargestSegment),
    });
    Ok(v.to_string())
}

/// The parameter sweep of paper §6.1 / Fig. 3 in steps (`sweep::SweepJob`): push the
/// annotated trials, step until done (one trial at one radius per step), read the cells.
#[wasm_bindgen]
pub struct SweepRun {
    job: crate::evaluation::sweep::SweepJob,
}

#[wasm_bindgen]
impl SweepRun {
    /// A sweep around `params_json` (method, offsets, wrist…) over radius constants
    /// `radii_mm` (R, mm) × ignorebands `ignorebands_frames` (B, frames) × reprojection
    /// `reproject` (0 = off, 1 = on, in that order of the cells).
    #[wasm_bindgen(constructor)]
    pub fn new(params_json: &str, radii_mm: Vec<f64>, ignorebands_frames: Vec<u32>, reproject: Vec<u8>) -> Result<SweepRun, JsError> {
        let base = params_from_json(params_json)?;
        let grid = crate::evaluation::sweep::SweepGrid {
            radii_mm,
            ignorebands_frames: ignorebands_frames.into_iter().map(|b| b as usize).collect(),
            reproject: reproject.into_iter().map(|r| r != 0).collect(),
        };
        crate::evaluation::sweep::SweepJob::new(&base, grid).map(|job| SweepRun { job }).map_err(|e| JsError::new(&format!("sweep: {e}")))
    }

    /// Queues an annotated trial: GraspDB14 trial text and its reference annotation as
    /// flat half-open 0-based pairs `reference_frames`, one per label in
    /// `reference_labels` (as [`score_segments_json`] takes them). Errors name the file,
    /// line and problem.
    pub fn push_trial(&mut self, name: &str, text: &str, reference_frames: Vec<u32>, reference_labels: Vec<String>) -> Result<(), JsError> {
        let trial = graspdb14::parse_trial(name, text).map_err(|e| JsError::new(&e.to_string()))?;
        let intervals = intervals_from_flat(name, &reference_frames, trial.n_frames())?;
        if intervals.len() != reference_labels.len() {
            return Err(JsError::new(&format!("{name}: {} reference intervals but {} labels", intervals.len(), reference_labels.len())));
        }
        let annotation = Annotation {
            intervals: intervals
                .into_iter()
                .zip(reference_labels)
                .map(|(iv, label)| graspdb14::AnnotatedInterval { start_frame: iv.start_frame, end_frame: iv.end_frame, label })
                .collect(),
        };
        self.job.push_trial(trial, annotation).map_err(|e| JsError::new(&format!("{name}: {e}")))
    }

    /// Runs one trial at one radius; true when nothing is left queued.
    pub fn step(&mut self) -> Result<bool, JsError> {
        self.job.step().map_err(|e| JsError::new(&format!("sweep: {e}")))
    }

    /// `[units done, units queued]` (a unit: one trial at one radius).
    pub fn progress(&self) -> Vec<f64> {
        let (d, t) = self.job.progress();
        vec![d as f64, t as f64]
    }

    /// Trials finished.
    pub fn trials_done(&self) -> u32 {
        self.job.trials_done() as u32
    }

    /// JSON `[{"radius", "ignoreband", "reproject", "overlap_union", "cut_localisation",
    /// "number_of_cuts"}, …]`: means over the finished trials (as `handseg sweep --json`),
    /// cells ordered reprojection, then radius, then ignoreband.
    pub fn cells_json(&self) -> String {
        serde_json::to_string(&self.job.cells()).unwrap_or_else(|_| "[]".into())
    }
}

// ---------------------------------------------------------------------------------------
// Clustering (issue 6, paper §5, §6.3): a trial's clustering input, one part of a set's
// segment pairs (a pool of workers runs the parts), and the merge that forms the clusters
// and Table 3's measures. The decomposition is `cluster::Partition`; the merge sorts the
// edges, so the pool's result equals one job's and the command line's.

use crate::cluster::input::{prepare_trial, PreparedTrial, SegmentSource};
use crate::cluster::measures::{class_cluster_matrix, score_set, summarise, SetScores};
use crate::cluster::path::PathMatch;
use crate::cluster::{merge_parts, ClusterJob, ClusterParams, ClusterPart, Partition, SegmentEdge, SegmentedTrial};
use crate::base::interval::Interval;

/// Parses the clustering parameters (JSON of `cluster::ClusterParams`, every field optional).
fn cluster_params_from_json(json: &str) -> Result<ClusterParams, JsError> {
    serde_json::from_str(json).map_err(|e| JsError::new(&format!("clustering parameters: {e}")))
}

#[wasm_bindgen]
impl TrialHandle {
    /// The clustering input of this trial (paper §6.3): its 15-D feature points and its
    /// segments, computed by the pipeline with `params_json` (`source = "computed"`) or the
    /// attached annotation's `.` segments (`"reference"`).
    pub fn cluster_input(&self, params_json: &str, source: &str) -> Result<ClusterInput, JsError> {
        let params = params_from_json(params_json)?;
        let source = match source {
            "computed" => SegmentSource::Computed,
            "reference" => SegmentSource::Reference,
            other => return Err(JsError::new(&format!("unknown segment source '{other}' (computed or reference)"))),
        };
        prepare_trial(&self.trial, self.annotation.as_ref(), &HandModel::graspdb14_default(), &params, source)
            .map(|prepared| ClusterInput { prepared })
            .map_err(|e| JsError::new(&format!("{}: {e}", self.trial.name)))
    }
}

/// One trial's clustering input, copied out of the core.
#[wasm_bindgen]
pub struct ClusterInput {
    prepared: PreparedTrial,
}

#[wasm_bindgen]
impl ClusterInput {
    /// Feature points, frame-major `n_frames × 15`, mm (paper §4.1, before stacking).
    pub fn points_mm(&self) -> Vec<f64> {
        self.prepared.points_mm.clone()
    }

    /// Segments, flat half-open pairs `[start_frame, end_frame)`, 0-based, sorted; `2 × n`.
    pub fn segments(&self) -> Vec<u32> {
        self.prepared.segments.iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }
}

/// Splits a set's flat clustering input: `frames[t]` frames of points per trial in
/// `points_mm` (`15` values each), `segment_counts[t]` half-open pairs per trial in `segments`.
fn split_set(points_mm: &[f64], frames: &[u32], segments: &[u32], segment_counts: &[u32]) -> Result<Vec<PreparedTrial>, JsError> {
    use crate::kinematics::features::POINT_DIM;
    if frames.len() != segment_counts.len() {
        return Err(JsError::new(&format!("{} frame counts for {} segment counts", frames.len(), segment_counts.len())));
    }
    let total_frames: usize = frames.iter().map(|&f| f as usize).sum();
    let total_segments: usize = segment_counts.iter().map(|&c| c as usize).sum();
    if total_frames * POINT_DIM != points_mm.len() || 2 * total_segments != segments.len() {
        return Err(JsError::new("the flat clustering input does not match its counts"));
    }
    let (mut p, mut s) = (0, 0);
    Ok(frames
        .iter()
        .zip(segment_counts)
        .map(|(&f, &c)| {
            let pts = points_mm[p..p + f as usize * POINT_DIM].to_vec();
            let segs = segments[2 * s..2 * (s + c as usize)].chunks_exact(2).map(|w| Interval::new(w[0] as usize, w[1] as usize)).collect();
            p += f as usize * POINT_DIM;
            s += c as usize;
            PreparedTrial { points_mm: pts, segments: segs }
        })
        .collect())
}

/// One part of a set's clustering (paper §5.1; `cluster::Partition`): the segment pairs
/// of part `part` of `parts`, evaluated in steps.
#[wasm_bindgen]
pub struct ClusterPartJob {
    job: ClusterJob,
}

#[wasm_bindgen]
impl ClusterPartJob {
    /// The set's trials flat (see the worker): `points_mm` holds `frames[t] × 15` values
    /// (mm) per trial in turn, `segments` holds `segment_counts[t]` half-open pairs per
    /// trial; `offsets` is the stacking, `params_json` the `cluster::ClusterParams`.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(points_mm: &[f64], frames: &[u32], segments: &[u32], segment_counts: &[u32], offsets: &[i32], params_json: &str, part: u32, parts: u32) -> Result<ClusterPartJob, JsError> {
        let params = cluster_params_from_json(params_json)?;
        let trials = split_set(points_mm, frames, segments, segment_counts)?;
        let views: Vec<SegmentedTrial> = trials.iter().map(PreparedTrial::view).collect();
        ClusterJob::new_part(&views, offsets, &params, Partition { index: part as usize, count: parts as usize })
            .map(|job| ClusterPartJob { job })
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// Evaluates at least `max_pairs` more segment pairs (whole segments); true when done.
    pub fn step(&mut self, max_pairs: u32) -> Result<bool, JsError> {
        self.job.step(max_pairs as usize).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(self.job.is_done())
    }

    /// Segment pairs evaluated so far.
    pub fn done(&self) -> f64 {
        self.job.progress().pairs_done as f64
    }

    /// Segment pairs of this part.
    pub fn total(&self) -> f64 {
        self.job.progress().total_pairs as f64
    }

    /// Finishes the part; the job is consumed.
    pub fn finish(self) -> Result<ClusterPartResult, JsError> {
        self.job.finish_part().map(|part| ClusterPartResult { part }).map_err(|e| JsError::new(&e.to_string()))
    }
}

/// What one part found, as flat arrays to send to the merging worker.
#[wasm_bindgen]
pub struct ClusterPartResult {
    part: ClusterPart,
}

/// Values per edge in [`ClusterPartResult::edge_paths`].
const PATH_VALUES: usize = 6;

#[wasm_bindgen]
impl ClusterPartResult {
    /// Edges as segment index pairs `[a, b]` (indices into the set's segments, trials in
    /// turn), sorted; `2 × n_edges`.
    pub fn edge_pairs(&self) -> Vec<u32> {
        self.part.edges.iter().flat_map(|e| [e.a, e.b]).collect()
    }

    /// Segment area coverage per edge (a fraction); `n_edges`.
    pub fn edge_areas(&self) -> Vec<f64> {
        self.part.edges.iter().map(|e| e.area).collect()
    }

    /// Warping path per edge: `[cost, first_row, first_col, last_row, last_col, nodes]`
    /// (cost in mm·frames, local 0-based frames), all NaN for the area criterion;
    /// `6 × n_edges`.
    pub fn edge_paths(&self) -> Vec<f64> {
        self.part
            .edges
            .iter()
            .flat_map(|e| match e.path {
                Some(m) => [m.cost, m.first.0 as f64, m.first.1 as f64, m.last.0 as f64, m.last.1 as f64, m.nodes as f64],
                None => [f64::NAN; PATH_VALUES],
            })
            .collect()
    }

    /// Segment pairs evaluated.
    pub fn pairs_compared(&self) -> f64 {
        self.part.pairs_compared as f64
    }

    /// Cross-trial neighbour pairs of frames found.
    pub fn neighbour_entries(&self) -> f64 {
        self.part.neighbour_entries as f64
    }
}

/// Merges the parts of one set (`cluster::merge_parts`) and scores it (paper Table 3).
/// `segments`/`segment_counts` are the set's segments as given to the parts; the edge
/// arrays are the parts' [`ClusterPartResult`] arrays concatenated (any order);
/// `pairs_compared`, `neighbour_entries` their sums; `classes` one class id per trial.
/// Returns JSON: `segment_cluster`, `trial_segment_start`, `n_segment_clusters`,
/// `sequences`, `trial_cluster`, `n_trial_clusters`, `n_edges`, `pairs_compared`,
/// `neighbour_entries`, `scores` (`measures::SetScores`) and `matrix`
/// (`measures::ClassClusterMatrix`, Fig. 7).
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn cluster_merge(
    segments: &[u32],
    segment_counts: &[u32],
    params_json: &str,
    edge_pairs: &[u32],
    edge_areas: &[f64],
    edge_paths: &[f64],
    pairs_compared: f64,
    neighbour_entries: f64,
    classes: &[u32],
) -> Result<String, JsError> {
    let params = cluster_params_from_json(params_json)?;
    let n_edges = edge_areas.len();
    if edge_pairs.len() != 2 * n_edges || edge_paths.len() != PATH_VALUES * n_edges {
        return Err(JsError::new("the edge arrays do not match"));
    }
    if classes.len() != segment_counts.len() {
        return Err(JsError::new(&format!("{} classes for {} trials", classes.len(), segment_counts.len())));
    }
    let mut trial_segments: Vec<Vec<Interval>> = Vec::new();
    let mut s = 0;
    for &c in segment_counts {
        let end = s + 2 * c as usize;
        let flat = segments.get(s..end).ok_or_else(|| JsError::new("fewer segments than counted"))?;
        trial_segments.push(flat.chunks_exact(2).map(|w| Interval::new(w[0] as usize, w[1] as usize)).collect());
        s = end;
    }
    let edges = (0..n_edges)
        .map(|k| {
            let p = &edge_paths[PATH_VALUES * k..PATH_VALUES * (k + 1)];
            let path = (!p[0].is_nan()).then(|| PathMatch {
                cost: p[0],
                first: (p[1] as usize, p[2] as usize),
                last: (p[3] as usize, p[4] as usize),
                nodes: p[5] as usize,
            });
            SegmentEdge { a: edge_pairs[2 * k], b: edge_pairs[2 * k + 1], area: edge_areas[k], path }
        })
        .collect();
    let part = ClusterPart { edges, pairs_compared: pairs_compared as usize, neighbour_entries: neighbour_entries as usize };
    let views: Vec<&[Interval]> = trial_segments.iter().map(Vec::as_slice).collect();
    let r = merge_parts(&views, &params, vec![part]).map_err(|e| JsError::new(&e.to_string()))?;
    let scores = score_set(&r.trial_cluster, classes).map_err(|e| JsError::new(&e.to_string()))?;
    let matrix = class_cluster_matrix(&r.trial_cluster, classes).map_err(|e| JsError::new(&e.to_string()))?;
    let out = serde_json::json!({
        "segment_cluster": r.segment_cluster,
        "trial_segment_start": r.trial_segment_start,
        "n_segment_clusters": r.n_segment_clusters,
        "sequences": r.sequences,
        "trial_cluster": r.trial_cluster,
        "n_trial_clusters": r.n_trial_clusters,
        "n_edges": r.edges.len(),
        "pairs_compared": r.pairs_compared,
        "neighbour_entries": r.neighbour_entries,
        "scores": scores,
        "matrix": matrix,
    });
    Ok(out.to_string())
}

/// Table 3's mean/total column (`measures::summarise`) of the sets' scores, given as a
/// JSON array of `SetScores` (the `scores` of [`cluster_merge`]); returns the JSON of
/// `measures::Summary`.
#[wasm_bindgen]
pub fn cluster_summary(scores_json: &str) -> Result<String, JsError> {
    let sets: Vec<SetScores> = serde_json::from_str(scores_json).map_err(|e| JsError::new(&format!("set scores: {e}")))?;
    serde_json::to_string(&summarise(&sets)).map_err(|e| JsError::new(&e.to_string()))
}

// ---------------------------------------------------------------------------------------
// Annotation sets: import and export of `_annot.txt`, JSON, CSV and `.eaf` (issue 5
// point 2). Both directions cross as `handseg-annotations/1` JSON (frames 1-based
// inclusive, `annotation_io::write_json`), so the browser reads one shape for every format.

fn annotation_format(name: &str, format: &str) -> Result<crate::io::annotation_io::Format, JsError> {
    use crate::io::annotation_io::Format;
    let f = if format.is_empty() { Format::from_file_name(name) } else { Format::parse(format) };
    f.ok_or_else(|| JsError::new(&format!("{name}: unknown annotation format '{format}' (graspdb14, json, csv or eaf; or name the file .txt, .json, .csv, .eaf)")))
}

/// Reads the annotation file `name` in `format` (`graspdb14`, `json`, `csv`, `eaf`, or
/// empty: guessed from the name) and returns it as `handseg-annotations/1` JSON.
/// `default_rate_hz` applies where the file carries no rate; `n_frames` (0 = unknown) checks
/// a GraspDB14 file's intervals against its trial's length. Errors are `file:line: message`.
#[wasm_bindgen]
pub fn import_annotations(name: &str, text: &str, format: &str, default_rate_hz: f64, n_frames: u32) -> Result<String, JsError> {
    use crate::io::annotation_io::{import, write_json, Format};
    let format = annotation_format(name, format)?;
    if format == Format::GraspDb14 && n_frames > 0 {
        graspdb14::parse_annotation(name, text, Some(n_frames as usize)).map_err(|e| JsError::new(&e.to_string()))?;
    }
    let trials = import(name, text, format, default_rate_hz).map_err(|e| JsError::new(&e.to_string()))?;
    Ok(write_json(&trials))
}

/// Writes the annotation sets given as `handseg-annotations/1` JSON in `format`
/// (`graspdb14`: one trial with one set; `eaf`: one trial; `json`, `csv`: any number).
#[wasm_bindgen]
pub fn export_annotations(json: &str, format: &str) -> Result<String, JsError> {
    use crate::io::annotation_io::{export, read_json};
    let format = annotation_format("export", format)?;
    let trials = read_json("export", json).map_err(|e| JsError::new(&e.to_string()))?;
    export(&trials, format).map_err(|e| JsError::new(&e))
}
