//! Online segmentation (docs/method.md §9): frames arrive one at a time (a glove at 60 Hz, or
//! at the rate given to [`OnlineSegmenter::new_at`]); segments are reported as they close;
//! after the whole stream the segments **equal** those of
//! [`crate::pipeline::segment_points_at`] at that rate on the same frames (tested on the real trials for
//! every preset and for the other contour and merge options).
//!
//! How (banded, as the offline band search; same cell test, same sums, so bit-identical):
//! 1. **Cells.** Cell `(i, j)` of the SSSM depends on the frames `i + o`, `j + o` of the
//!    stacking offsets; it is *final* once frame `max(i, j) + o_max` has arrived (before
//!    that, the border clamp of the last frame would still change it). So with `n` frames
//!    in, column `c = n − 1 − o_max` has just become final (o_max = 6 by default).
//! 2. **Row runs.** Every row keeps scanning its run upwards, one final column per frame,
//!    until the run breaks (more than `max_gap` empty cells); its downward run is scanned
//!    once, when its row becomes final (reusing this frame's upward results).
//! 3. **Contours** ([`crate::segmentation::sssm::Contours`]) follow for a prefix of rows. The start
//!    contour (a forward running maximum of the downward runs) is final for every final
//!    row; the end contour needs the closed upward runs: as a running maximum up to the
//!    first row whose run is still open; as the `inner` backward minimum for row `i` once
//!    the smallest closed run end among the rows `≥ i` is at most what the open runs (at
//!    least their last neighbour) and the rows to come (at least their index) can still
//!    end at. The `outer` start
//!    contour is a backward minimum over all later rows: it is final only at the end, so
//!    with `monotone = outer` segments come at [`OnlineSegmenter::finish`] only.
//! 4. **Candidates** (paper §4.2) are row-local: row `i` of the end list needs `e_{i−1}, e_i`,
//!    row `i` of the start list `s_i, s_{i+1}`.
//! 5. **Cuts.** A frame C that no candidate interval crosses splits the candidate lists into
//!    two parts that the merges of paper §4.3 (within lists, across, once more, disjoint)
//!    treat independently — no step joins intervals that do not overlap
//!    ([`crate::segmentation::segment::merge_candidates`]). C is certain once the last end candidate
//!    before C ends before C and no start candidate at or after C can reach below C (the
//!    start contour is non-decreasing, so this is known once a final row at or after C has
//!    `s ≥ C`). At each certain cut the closed part [previous cut, C) is merged; its squares
//!    (reprojection) hold only final cells.
//! 6. **Neighbour merge** (`handseg` preset): left to right, each segment merges into the
//!    one before while their hull is populated enough ([`crate::segmentation::segment::merge_neighbours`]).
//!    Run as a fold it stays exact, but the last segment of the merged parts can still merge
//!    with the next one when that closes, so it is held back (not final) until then.
//!
//! 7. **Still merge** (docs/method.md §4 step 4, when the parameters ask for it): a second
//!    fold over the neighbour merge's output, left to right as offline
//!    ([`crate::segmentation::still::merge_still`]); each decision reads only the frames of
//!    the two segments, so it is exact once the later one has left the neighbour merge,
//!    and the fold's last segment is held back until the next one comes.
//!
//! 8. **Border candidates and refinement** (docs/method.md §4, when the parameters ask for
//!    them): the start-list candidate of a square at frame 0 is row-local like the others;
//!    the end-list one of a square at the last frame needs the stream's end and comes at
//!    [`OnlineSegmenter::finish`] (the rows whose runs reach the last frame are still open
//!    until then, so no cut is decided across it). A segment's refined borders
//!    ([`crate::segmentation::refine`]) depend on its neighbours, so a final segment is
//!    refined and reported once the next one is final (or at the end).
//!
//! **Final and pending segments.** [`OnlineSegmenter::final_segments`] never change once
//! reported. A cut is certain only when no candidate interval crosses it, and the candidates
//! of a chain of overlapping blocks (a grasp re-adjusted several times, an ex02 interaction)
//! can overlap for many seconds, so final segments can lag (measured on the real trials:
//! docs/benchmarks.md). [`OnlineSegmenter::pending_segments`] run the same merges on every candidate known
//! so far after the last cut (squares memoised, only when a candidate changed); they may
//! still change, and after [`OnlineSegmenter::finish`] everything is final and equals the
//! offline result.
//!
//! **Delay.** A pending segment ending at frame b (exclusive) appears once its two
//! candidates are final: about `o_max + w + 2` frames after b, where w is the width of the
//! SSSM band (the row runs) at the start of the transition after it — o_max frames for the
//! cells to become final, w rows until the run ends, one row for the candidate test
//! ([`OnlineSegmenter::delays_frames`] gives the delays of final segments; the tests and
//! docs/benchmarks.md measure both on the real trials). A rest or grasp is a block of mutually
//! similar frames whose runs stay open until it ends, so no segment appears before it is
//! over.
//!
//! **Cost per frame**: one stacked-distance test (|offsets| × 15 values) per row whose run is
//! still open — the rows of the current block — plus one downward run; contours, candidates
//! and cuts are amortised O(1) per frame; each closed part is merged once. So the cost
//! follows the length of the current rest or grasp, not the length of the stream. Memory:
//! the 15-D points and four indices per frame (≈ 150 bytes per frame).
use crate::base::interval::Interval;
use crate::kinematics::features::{clamp_frame, FeatureError, POINT_DIM};
use crate::pipeline::{Params, PipelineError, Resolved};
use crate::segmentation::neighbours::{search_radius_mm, squared_distance};
use crate::segmentation::{refine, segment, still};
use crate::segmentation::sssm::{Contours, Monotone, Sssm};
use std::collections::HashMap;

/// Marks a run end not known yet.
const OPEN: usize = usize::MAX;

/// Relative margin under the radius within which the triangle-inequality bound decides a
/// cell without computing it: far above the bound's accumulated rounding (≤ 10⁻¹¹ after
/// 10⁵ frames), so the decision is the exact test's.
const BOUND_MARGIN: f64 = 1e-6;

/// A row still scanning its run upwards.
#[derive(Clone, Copy, Debug)]
struct OpenRun {
    row: usize,
    /// Last neighbour column found.
    last: usize,
    /// An upper bound (mm) on the stacked distance from this row to the last tested column.
    bound_mm: f64,
}

/// The online segmentation of one stream (module docs).
pub struct OnlineSegmenter {
    resolved: Resolved,
    offsets: Vec<i32>,
    lead: usize,
    back: usize,
    radius_mm: f64,
    r2: f64,
    points: Vec<f64>,
    n: usize,
    finished: bool,
    /// Rows whose downward run is done and that scan upwards; the next final column.
    next_row: usize,
    raw_s: Vec<usize>,
    raw_e: Vec<usize>,
    /// Rows still scanning upwards, ascending.
    open: Vec<OpenRun>,
    hits: Vec<bool>,
    /// Rows below this have final run ends.
    runs_final: usize,
    /// Final monotone contours (prefixes).
    start: Vec<usize>,
    end: Vec<usize>,
    scratch: Vec<usize>,
    bounds: Vec<usize>,
    /// End candidates not yet merged: (row, e) with the interval [row, e]; rows below
    /// `end_flags` are decided.
    end_cands: Vec<(usize, usize)>,
    end_flags: usize,
    /// Rows of start candidates not yet merged (interval [s_row, row]); rows below
    /// `start_flags` are decided.
    start_cand_rows: Vec<usize>,
    start_flags: usize,
    /// The last cut: every segment before it is merged.
    committed: usize,
    /// Cuts up to here have been checked.
    decided: usize,
    /// Pointers of the cut search (module docs, step 5).
    end_ptr: usize,
    m_ptr: usize,
    start_ptr: usize,
    final_segments: Vec<Interval>,
    /// With the border refinement: the segments after the neighbour merge, before the
    /// refinement (a segment's refined borders need the next one: module docs, step 7);
    /// the first `refined` of them are in `final_segments`.
    raw_final: Vec<Interval>,
    refined: usize,
    tail: Option<Interval>,
    /// With the still merge: the last segment out of the neighbour merge, which the next
    /// one may still join (module docs, step 7).
    still_tail: Option<Interval>,
    /// The stream's rate, Hz (the still merge's speeds).
    rate_hz: f64,
    /// Segments after the final ones as the candidates known so far give them.
    pending: Vec<Interval>,
    pending_key: (usize, usize, usize),
    memo: HashMap<(Interval, u64), bool>,
    delays: Vec<usize>,
    revision: u64,
}

impl OnlineSegmenter {
    /// An empty stream at the nominal 60 Hz segmented with `params` (checked as the
    /// offline pipeline does; the search choice is ignored — every search gives the same
    /// segments). [`OnlineSegmenter::new_at`] for a stream at another rate.
    pub fn new(params: &Params) -> Result<OnlineSegmenter, PipelineError> {
        OnlineSegmenter::new_at(params, crate::pipeline::NOMINAL_RATE_HZ)
    }

    /// An empty stream sampled at `rate_hz`: the parameters' frame lengths (frames at
    /// 60 Hz) in frames at the stream's rate ([`Params::at_rate`]), as the offline
    /// [`crate::pipeline::segment_points_at`] at that rate.
    pub fn new_at(params: &Params, rate_hz: f64) -> Result<OnlineSegmenter, PipelineError> {
        params.check()?;
        if params.gap_offsets.is_some() {
            return Err(PipelineError::Params("the gap scale (gap_offsets) is not available in the online segmentation".into()));
        }
        if params.smooth_frames > 1 {
            return Err(PipelineError::Params("smoothing the points (smooth_frames) is not available in the online segmentation".into()));
        }
        // The radius adapted to the trial and the short still parts need the whole trial: a
        // stream runs at R as given and without them.
        let params = &params.for_stream().at_rate(rate_hz);
        let omax = params.offsets().iter().copied().max().unwrap_or(0);
        let omin = params.offsets().iter().copied().min().unwrap_or(0);
        let radius_mm = search_radius_mm(params.radius_const_mm, POINT_DIM * params.offsets().len());
        Ok(OnlineSegmenter {
            resolved: params.resolved(),
            offsets: params.offsets().to_vec(),
            lead: omax.max(0) as usize,
            back: (-omin).max(0) as usize,
            radius_mm,
            r2: radius_mm * radius_mm,
            points: Vec::new(),
            n: 0,
            finished: false,
            next_row: 0,
            raw_s: Vec::new(),
            raw_e: Vec::new(),
            open: Vec::new(),
            hits: Vec::new(),
            runs_final: 0,
            start: Vec::new(),
            end: Vec::new(),
            scratch: Vec::new(),
            bounds: Vec::new(),
            end_cands: Vec::new(),
            end_flags: 0,
            start_cand_rows: Vec::new(),
            start_flags: 0,
            committed: 0,
            decided: 0,
            end_ptr: 0,
            m_ptr: 0,
            start_ptr: 0,
            final_segments: Vec::new(),
            raw_final: Vec::new(),
            refined: 0,
            tail: None,
            still_tail: None,
            rate_hz: if rate_hz.is_finite() && rate_hz > 0.0 { rate_hz } else { crate::pipeline::NOMINAL_RATE_HZ },
            pending: Vec::new(),
            pending_key: (0, 0, 0),
            memo: HashMap::new(),
            delays: Vec::new(),
            revision: 0,
        })
    }

    /// Appends one frame's 15-D point (mm, relative to the wrist; [`crate::pipeline::trial_points_mm`]).
    pub fn push_point(&mut self, point_mm: &[f64]) -> Result<(), PipelineError> {
        if self.finished {
            return Err(PipelineError::Params("the stream is finished; start a new online segmentation".into()));
        }
        if point_mm.len() != POINT_DIM {
            return Err(PipelineError::Features(FeatureError(format!("a frame point has {POINT_DIM} values, not {}", point_mm.len()))));
        }
        if let Some(bad) = point_mm.iter().find(|v| !v.is_finite()) {
            return Err(PipelineError::Features(FeatureError(format!("feature value {bad} is not finite"))));
        }
        self.points.extend_from_slice(point_mm);
        self.n += 1;
        if self.n > self.lead {
            self.advance_column(self.n - 1 - self.lead, false);
            self.update();
        }
        Ok(())
    }

    /// Ends the stream: the last frames' cells with the final border clamp, every contour,
    /// and the remaining segments. The segments then equal the offline segmentation.
    pub fn finish(&mut self) {
        if std::mem::replace(&mut self.finished, true) {
            return;
        }
        for c in self.next_row..self.n {
            self.advance_column(c, true);
        }
        for run in std::mem::take(&mut self.open) {
            self.raw_e[run.row] = run.last;
        }
        self.runs_final = self.n;
        let contours = Contours::from_runs(self.raw_s.clone(), self.raw_e.clone(), self.resolved.monotone);
        debug_assert!(contours.start.starts_with(&self.start) && contours.end.starts_with(&self.end));
        let p = self.resolved.segment;
        let (ec, sc) = segment::candidates_with(&contours.start, &contours.end, p.ignoreband_frames, p.ignoreband_span_rows, p.border_candidates);
        let keep = |v: Vec<Interval>, from: usize| -> Vec<Interval> { v.into_iter().filter(|iv| iv.start_frame >= from).collect() };
        let (ec, sc) = (keep(ec, self.committed), keep(sc, self.committed));
        self.start = contours.start;
        self.end = contours.end;
        self.merge_part(&ec, &sc);
        if let Some(t) = self.tail.take() {
            self.push_settled(t);
        }
        if let Some(t) = self.still_tail.take() {
            self.push_final(t);
        }
        self.refine_finals(true);
        self.committed = self.n;
        self.end_cands.clear();
        self.start_cand_rows.clear();
        self.pending.clear();
        self.revision += 1;
    }

    /// Frames received.
    pub fn n_frames(&self) -> usize {
        self.n
    }

    /// True after [`OnlineSegmenter::finish`].
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// The per-frame points received (frame-major `n_frames × 15`, mm).
    pub fn points_mm(&self) -> &[f64] {
        &self.points
    }

    /// Segments that will not change (sorted, disjoint, half-open).
    pub fn final_segments(&self) -> &[Interval] {
        &self.final_segments
    }

    /// Segments after the final ones, as the candidates known so far give them: they
    /// appear soon after a segment ends (module docs, "Delay") but may still change — the
    /// last final-looking one can grow by the neighbour merge, and candidates still to come
    /// can move or join the others. Empty after the end.
    pub fn pending_segments(&self) -> &[Interval] {
        &self.pending
    }

    /// Every segment reported so far: the final ones, then the pending ones.
    pub fn segments(&self) -> Vec<Interval> {
        self.final_segments.iter().chain(&self.pending).copied().collect()
    }

    /// [`OnlineSegmenter::segments`] as flat half-open pairs `[start_frame, end_frame, …]`
    /// (0-based), what the live view draws; the first `2 × final_segments().len()` values
    /// are final.
    pub fn segments_flat(&self) -> Vec<u32> {
        self.segments().iter().flat_map(|s| [s.start_frame as u32, s.end_frame as u32]).collect()
    }

    /// Frames before this are segmented for good (except the open segment).
    pub fn committed_frames(&self) -> usize {
        self.committed
    }

    /// Rows whose contours are final: `(start, end)`, 0-based inclusive frame indices, as
    /// [`crate::pipeline::Segmentation::contours_flat`] (lengths may differ by a few rows).
    pub fn final_contours(&self) -> (&[usize], &[usize]) {
        (&self.start, &self.end)
    }

    /// Grows by one whenever the reported segments change (poll it from the UI).
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Per segment reported while streaming (before merges of the neighbour rule), the
    /// frames that had arrived after its end when it was reported.
    pub fn delays_frames(&self) -> &[usize] {
        &self.delays
    }

    /// Whether cell `(i, j)` of the SSSM is populated (stacked distance within the radius,
    /// paper §4.2, the offline band's test); `None` while it is not final (module docs,
    /// step 1) or off the matrix.
    pub fn cell_populated(&self, i: usize, j: usize) -> Option<bool> {
        let last = i.max(j);
        let is_final = last < self.n && (self.finished || last + self.lead < self.n);
        is_final.then(|| self.stacked_d2(i, j) <= self.r2)
    }

    /// A `size × size` picture of the SSSM of every frame so far (row-major, row = frame i
    /// down, column = frame j across; pixel (p, q) shows cell (⌊p·n/size⌋, ⌊q·n/size⌋)):
    /// 1 populated, 0 empty, 2 not final yet. `size` is capped at the frame count.
    pub fn mask(&self, size: usize) -> (usize, Vec<u8>) {
        let size = size.min(self.n);
        let mut out = vec![0u8; size * size];
        for p in 0..size {
            let i = p * self.n / size;
            for q in p..size {
                let j = q * self.n / size;
                let v = match self.cell_populated(i, j) {
                    Some(true) => 1,
                    Some(false) => 0,
                    None => 2,
                };
                out[p * size + q] = v;
                out[q * size + p] = v;
            }
        }
        (size, out)
    }

    /// Squared stacked distance of a final cell (the offline band's sum, in order).
    fn stacked_d2(&self, i: usize, j: usize) -> f64 {
        let mut sum = 0.0;
        for &o in &self.offsets {
            let a = clamp_frame(i as i64 + i64::from(o), self.n);
            let b = clamp_frame(j as i64 + i64::from(o), self.n);
            sum += squared_distance(&self.points[a * POINT_DIM..(a + 1) * POINT_DIM], &self.points[b * POINT_DIM..(b + 1) * POINT_DIM]);
        }
        sum
    }

    /// Column/row `c` has become final (module docs, steps 1–2). `at_end`: the stream is
    /// over, so a run also stops at the last frame.
    ///
    /// Open rows use the triangle inequality on the stacked vectors: with δ the distance
    /// from column c − 1 to c, `d(i, c) ≤ d(i, c − 1) + δ`, so a row whose bound stays below
    /// the radius (by [`BOUND_MARGIN`]) is a neighbour without computing the cell; the cell
    /// is computed, and the bound reset to it, only when the bound reaches the radius. A
    /// still hand (δ = 0, the glove's dead band) costs one addition per open row.
    fn advance_column(&mut self, c: usize, at_end: bool) {
        let gap = self.resolved.max_gap;
        let safe_mm = self.radius_mm * (1.0 - BOUND_MARGIN);
        let step_mm = if c == 0 { 0.0 } else { self.stacked_d2(c - 1, c).sqrt() };
        let mut hits = std::mem::take(&mut self.hits);
        hits.clear();
        for k in 0..self.open.len() {
            let run = &mut self.open[k];
            let bound = run.bound_mm + step_mm;
            let hit = if bound <= safe_mm {
                run.bound_mm = bound;
                true
            } else {
                let row = run.row;
                let d2 = self.stacked_d2(row, c);
                self.open[k].bound_mm = d2.sqrt();
                d2 <= self.r2
            };
            hits.push(hit);
        }
        // Downward run of row c, reusing the open rows' results for column c (symmetry).
        let s = if c == 0 {
            0
        } else {
            let (mut last, mut j, mut k) = (c, c, self.open.len());
            loop {
                j -= 1;
                while k > 0 && self.open[k - 1].row > j {
                    k -= 1;
                }
                let hit = if k > 0 && self.open[k - 1].row == j { hits[k - 1] } else { self.stacked_d2(c, j) <= self.r2 };
                if hit {
                    last = j;
                }
                if !(j > 0 && last - (j - 1) <= gap + 1) {
                    break last;
                }
            }
        };
        let mut w = 0;
        for k in 0..self.open.len() {
            let mut run = self.open[k];
            if hits[k] {
                run.last = c;
            }
            let keep = c + 1 - run.last <= gap + 1 && !(at_end && c + 1 >= self.n);
            if keep {
                self.open[w] = run;
                w += 1;
            } else {
                self.raw_e[run.row] = run.last;
            }
        }
        self.open.truncate(w);
        self.hits = hits;
        self.raw_s.push(s);
        self.raw_e.push(OPEN);
        self.open.push(OpenRun { row: c, last: c, bound_mm: 0.0 });
        self.next_row = c + 1;
    }

    /// Contours, candidates and cuts after a new final row (module docs, steps 3–5).
    fn update(&mut self) {
        let mode = self.resolved.monotone;
        // Start contour: a forward running maximum of the downward runs, which are known
        // for every final row (not for `outer`, a backward minimum).
        if mode != Monotone::Outer {
            for i in self.start.len()..self.next_row {
                let prev = if i == 0 { 0 } else { self.start[i - 1] };
                self.start.push(self.raw_s[i].max(prev).min(i));
            }
        }
        while self.runs_final < self.next_row && self.raw_e[self.runs_final] != OPEN {
            self.runs_final += 1;
        }
        let r = self.runs_final;
        // End contour: needs closed upward runs.
        match mode {
            Monotone::RunningMax | Monotone::Outer => {
                for i in self.end.len()..r {
                    let prev = if i == 0 { 0 } else { self.end[i - 1] };
                    self.end.push(self.raw_e[i].max(prev).max(i));
                }
            }
            Monotone::Inner => self.extend_inner_end(),
        }
        // Candidates (paper §4.2).
        let b = self.resolved.segment.ignoreband_frames as i64;
        let k = self.resolved.segment.ignoreband_span_rows.max(1);
        // The end-list border candidate needs the last frame: it comes at the end
        // (`finish`); the start-list one is row-local (segment::candidates_with). A start-list
        // jump needs the row `k` further on; the last rows wait for `finish`.
        let border = self.resolved.segment.border_candidates;
        for i in self.end_flags..self.end.len() {
            if self.end[i] as i64 - segment::end_jump_base(&self.end, i, k) > b {
                self.end_cands.push((i, self.end[i]));
            }
        }
        self.end_flags = self.end.len();
        while self.start_flags + k < self.start.len() {
            let i = self.start_flags;
            if segment::start_jump_base(&self.start, i, k) - self.start[i] as i64 > b || (border && segment::is_start_border_row(&self.start, i, b)) {
                self.start_cand_rows.push(i);
            }
            self.start_flags += 1;
        }
        self.find_cut();
        self.update_pending();
    }

    /// The `inner` end contour `e_i = min_{k ≥ i} e_k` (raw run ends) is final for row `i`
    /// once the smallest closed run end among rows `≥ i` is at most every bound on the
    /// others: an open run ends at or after its last neighbour, a row not yet final at or
    /// after `next_row`.
    fn extend_inner_end(&mut self) {
        let f = self.end.len();
        let top = self.next_row;
        if f >= top {
            return;
        }
        self.scratch.clear();
        self.scratch.extend(self.raw_e[f..top].iter().map(|&e| if e == OPEN { usize::MAX } else { e }));
        self.bounds.clear();
        self.bounds.resize(top - f, usize::MAX);
        for run in self.open.iter().rev() {
            if run.row < f {
                break;
            }
            self.bounds[run.row - f] = run.last;
        }
        let (mut closed, mut open) = (usize::MAX, top);
        for k in (0..top - f).rev() {
            closed = closed.min(self.scratch[k]);
            open = open.min(self.bounds[k]);
            // Reuse scratch for the verdict: the contour value, or MAX when not final.
            self.scratch[k] = if closed <= open { closed } else { usize::MAX };
        }
        for k in 0..top - f {
            let e = self.scratch[k];
            if e == usize::MAX {
                break;
            }
            self.end.push(e.max(f + k));
        }
    }

    /// Checks the cuts that have become decidable and merges up to the last certain one
    /// (module docs, step 5).
    fn find_cut(&mut self) {
        let Some(&s_last) = self.start.last() else { return };
        let limit = self.end.len().min(s_last);
        let mut best = None;
        for c in self.decided + 1..=limit {
            // (a) The last end candidate before c ends before c.
            while self.end_ptr < self.end_cands.len() && self.end_cands[self.end_ptr].0 < c {
                self.end_ptr += 1;
            }
            let a = self.end_ptr == 0 || self.end_cands[self.end_ptr - 1].1 < c;
            // (b) No start candidate in [c, m) where m is the first row ≥ c with s ≥ c.
            self.m_ptr = self.m_ptr.max(c);
            while self.start[self.m_ptr] < c {
                self.m_ptr += 1;
            }
            while self.start_ptr < self.start_cand_rows.len() && self.start_cand_rows[self.start_ptr] < c {
                self.start_ptr += 1;
            }
            let b = self.start_ptr == self.start_cand_rows.len() || self.start_cand_rows[self.start_ptr] >= self.m_ptr;
            if a && b {
                best = Some(c);
            }
        }
        self.decided = self.decided.max(limit);
        let Some(cut) = best else { return };
        if cut <= self.committed {
            return;
        }
        let ne = self.end_cands.partition_point(|&(row, _)| row < cut);
        let ns = self.start_cand_rows.partition_point(|&row| row < cut);
        let ends: Vec<Interval> = self.end_cands[..ne].iter().map(|&(row, e)| Interval::inclusive(row, e)).collect();
        let mut starts: Vec<Interval> = self.start_cand_rows[..ns].iter().map(|&row| Interval::inclusive(self.start[row], row)).collect();
        starts.sort();
        self.end_cands.drain(..ne);
        self.start_cand_rows.drain(..ns);
        self.end_ptr -= ne.min(self.end_ptr);
        self.start_ptr -= ns.min(self.start_ptr);
        let before = (self.final_segments.len(), self.raw_final.len(), self.tail, self.still_tail);
        let reported = self.merge_part(&ends, &starts);
        self.delays.extend(reported.iter().map(|s| self.n.saturating_sub(s.end_frame)));
        self.committed = cut;
        if (self.final_segments.len(), self.raw_final.len(), self.tail, self.still_tail) != before {
            self.revision += 1;
        }
    }

    /// The merges of paper §4.3 on candidate lists, folded after `tail` into the neighbour
    /// merge: `(the lists' segments, the folded list)`. Squares are memoised in `memo`
    /// (their cells are final, so answers never change).
    fn merged(&self, tail: Option<Interval>, ends: &[Interval], starts: &[Interval], memo: &mut HashMap<(Interval, u64), bool>) -> (Vec<Interval>, Vec<Interval>) {
        let p = self.resolved.segment;
        let mut populated = |iv: Interval, t: f64| *memo.entry((iv, t.to_bits())).or_insert_with(|| self.square_at_least(iv, t));
        let part = {
            let mut accept = |iv: Interval| !p.reprojection || populated(iv, p.reprojection_threshold);
            segment::merge_candidates(ends, starts, p.overlap_rule, p.keep_agreed_frames, &mut accept).2
        };
        let mut list: Vec<Interval> = tail.into_iter().chain(part.iter().copied()).collect();
        if let Some(threshold) = p.merge_neighbours_density {
            list = segment::merge_neighbours(list, &mut populated, threshold);
        }
        (part, list)
    }

    /// Merges the candidates of one closed part and folds its segments into the final ones
    /// (the last stays the tail while the neighbour merge may still grow it); returns the
    /// part's segments before the neighbour merge.
    fn merge_part(&mut self, ends: &[Interval], starts: &[Interval]) -> Vec<Interval> {
        let mut memo = std::mem::take(&mut self.memo);
        let tail = self.tail.take();
        let (part, mut list) = self.merged(tail, ends, starts, &mut memo);
        memo.clear();
        self.memo = memo;
        if self.resolved.segment.merge_neighbours_density.is_some() {
            self.tail = list.pop();
        }
        for s in list {
            self.push_settled(s);
        }
        part
    }

    /// A segment out of the neighbour merge: folded into the still merge (module docs,
    /// step 7), or final when that is off.
    fn push_settled(&mut self, s: Interval) {
        let Some(sm) = self.resolved.segment.still_merge else {
            self.push_final(s);
            return;
        };
        match self.still_tail.take() {
            Some(t) if still::still_across(&self.points, self.rate_hz, t, s, &sm) => self.still_tail = Some(t.hull(&s)),
            Some(t) => {
                self.push_final(t);
                self.still_tail = Some(s);
            }
            None => self.still_tail = Some(s),
        }
    }

    /// The pending segments: the merges run on every candidate known so far after the last
    /// cut (module docs, "Pending segments"), when the candidates changed.
    fn update_pending(&mut self) {
        let key = (self.committed, self.end_cands.len(), self.start_cand_rows.len());
        if key == self.pending_key {
            return;
        }
        self.pending_key = key;
        let ends: Vec<Interval> = self.end_cands.iter().map(|&(row, e)| Interval::inclusive(row, e)).collect();
        let mut starts: Vec<Interval> = self.start_cand_rows.iter().map(|&row| Interval::inclusive(self.start[row], row)).collect();
        starts.sort();
        let mut memo = std::mem::take(&mut self.memo);
        let (_, mut list) = self.merged(self.tail, &ends, &starts, &mut memo);
        self.memo = memo;
        let p = self.resolved.segment;
        if let Some(sm) = &p.still_merge {
            let all: Vec<Interval> = self.still_tail.into_iter().chain(list).collect();
            list = still::merge_still(all, &self.points, self.rate_hz, sm);
        }
        if p.refine_frames > 0 {
            // The finals not refined yet, then the pending ones, refined as offline.
            let mut all: Vec<Interval> = self.raw_final[self.refined..].to_vec();
            all.extend(list);
            let lo = if self.refined == 0 { 0 } else { self.raw_final[self.refined - 1].end_frame };
            list = self.refined_run(&all, lo);
        }
        let min = p.min_segment_frames;
        list.retain(|s| s.len() >= min);
        if list != self.pending {
            self.pending = list;
            self.revision += 1;
        }
    }

    fn push_final(&mut self, s: Interval) {
        if self.resolved.segment.refine_frames > 0 {
            self.raw_final.push(s);
            self.refine_finals(false);
        } else if s.len() >= self.resolved.segment.min_segment_frames {
            self.final_segments.push(s);
        }
    }

    /// Refines the borders of the final segments whose next segment is known (every one
    /// when `all`, at the end of the stream) and reports them (module docs, step 7).
    fn refine_finals(&mut self, all: bool) {
        let p = self.resolved.segment;
        if p.refine_frames == 0 {
            return;
        }
        while self.refined + 1 < self.raw_final.len() || (all && self.refined < self.raw_final.len()) {
            let k = self.refined;
            let from = k.saturating_sub(1);
            let to = (k + 2).min(self.raw_final.len());
            let lo = if from == 0 { 0 } else { self.raw_final[from - 1].end_frame };
            let run = self.refined_run(&self.raw_final[from..to], lo);
            let s = run[k - from];
            self.refined += 1;
            if s.len() >= p.min_segment_frames {
                self.final_segments.push(s);
            }
        }
    }

    /// `segs` (consecutive segments, the one before them ending at `lo`) with refined
    /// borders as [`refine::refine_borders`] gives them within the whole list; the last
    /// one's end is bounded by the frames received.
    fn refined_run(&self, segs: &[Interval], lo: usize) -> Vec<Interval> {
        let p = self.resolved.segment;
        let mut out: Vec<Interval> = (0..segs.len())
            .map(|k| {
                let lo = if k == 0 { lo } else { segs[k - 1].end_frame };
                let hi = segs.get(k + 1).map_or(self.n, |s| s.start_frame);
                refine::refine_one(&self.points, segs[k], lo, hi, p.refine_frames, p.refine_radius_mm)
            })
            .collect();
        refine::cut_overlaps(&mut out);
        out
    }

    /// The offline reprojection test ([`Sssm::square_at_least`]), answered from bounds
    /// when they settle it: with ρ_i the distance of row i's stacked vector to the mean of
    /// the interval's, cell (i, j) is populated when `ρ_i + ρ_j` is below the radius (by
    /// [`BOUND_MARGIN`]) and empty when `|ρ_i − ρ_j|` is above it, so the populated count
    /// lies between the two tallies (O(L log L) instead of O(L²) for an L-frame square: a
    /// long rest of a still hand costs no more than a short one). Otherwise it runs the
    /// offline test on a window of the points that holds every slot of the square (the
    /// window's border clamps are the stream's).
    fn square_at_least(&self, iv: Interval, threshold: f64) -> bool {
        let (a, b) = (iv.start_frame.min(self.n), iv.end_frame.min(self.n));
        let len = b.saturating_sub(a);
        if len == 0 {
            return true;
        }
        let cells = (len * len) as f64;
        let rho = self.distances_to_mean(a, b);
        let safe = self.radius_mm * (1.0 - BOUND_MARGIN);
        let far = self.radius_mm * (1.0 + BOUND_MARGIN);
        // Ordered pairs (i, j) with ρ_i + ρ_j ≤ safe, and with ρ_j − ρ_i > far.
        let (mut full, mut empty) = (0usize, 0usize);
        let (mut hi, mut lo) = (len, 0);
        for &x in &rho {
            while hi > 0 && x + rho[hi - 1] > safe {
                hi -= 1;
            }
            full += hi;
            while lo < len && rho[lo] - x <= far {
                lo += 1;
            }
            empty += 2 * (len - lo);
        }
        if full as f64 / cells >= threshold {
            return true;
        }
        if ((len * len - empty) as f64) / cells < threshold {
            return false;
        }
        let w0 = a.saturating_sub(self.back);
        let w1 = (b + self.lead).min(self.n);
        let window = self.points[w0 * POINT_DIM..w1 * POINT_DIM].to_vec();
        let sssm = Sssm::banded(window, POINT_DIM, &self.offsets, self.radius_mm);
        sssm.square_at_least(Interval::new(a - w0, b - w0), threshold)
    }

    /// Distances (mm, ascending) of the stacked vectors of rows `[a, b)` to their mean.
    fn distances_to_mean(&self, a: usize, b: usize) -> Vec<f64> {
        let k = self.offsets.len();
        let slot = |i: usize, o: i32| clamp_frame(i as i64 + i64::from(o), self.n) * POINT_DIM;
        let mut mean = vec![0.0; k * POINT_DIM];
        for i in a..b {
            for (m, &o) in mean.chunks_exact_mut(POINT_DIM).zip(&self.offsets) {
                for (x, &p) in m.iter_mut().zip(&self.points[slot(i, o)..slot(i, o) + POINT_DIM]) {
                    *x += p;
                }
            }
        }
        let inv = 1.0 / (b - a) as f64;
        mean.iter_mut().for_each(|x| *x *= inv);
        let mut rho: Vec<f64> = (a..b)
            .map(|i| {
                let d2: f64 = mean
                    .chunks_exact(POINT_DIM)
                    .zip(&self.offsets)
                    .map(|(m, &o)| squared_distance(m, &self.points[slot(i, o)..slot(i, o) + POINT_DIM]))
                    .sum();
                d2.sqrt()
            })
            .collect();
        rho.sort_by(f64::total_cmp);
        rho
    }
}

#[cfg(test)]
mod tests;
