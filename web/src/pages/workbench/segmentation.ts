// Segmenting the open trial in the compute worker (paper §4, docs/method.md), with progress
// in the panel, and the results kept on the main thread: the last RESULT_CACHE finished
// segmentations (summary, segments, contours) by key, so going back to earlier parameters
// shows them at once; the worker keeps the SSSMs the images are drawn from. A banded SSSM's
// populated fraction is counted afterwards (O(n²), in steps) while its segments are shown.
// The measures are scored in the worker against the set chosen under "Score against"
// (pages/score-against.ts), so they equal Compare's and Evaluate's for that set.
import {
  COUNT_PLAN, coreParamsJson, defaultParams, overallProgress, segmentationKey, STAGE_LABEL, stagePlan, type SegParams, type SegStage,
} from '../../model/seg-params';
import type { Palette } from '../../model/palette';
import type { TrialMeasures } from '../../model/analysis';
import type { SegResult, SegScores } from '../../model/segmentation';
import type { ImageRequest } from '../../model/sssm-view-math';
import type { Interval, OpenedTrial } from '../../model/trial';
import type { HeatmapView } from '../../view/heatmap';
import type { SegPanel } from '../../view/seg-panel';
import type { TimelineView } from '../../view/timeline';
import { ComputeError, type ComputeClient } from '../../worker/client';

/** The populated fraction of a banded SSSM is counted (O(n²), in steps) up to this length. */
export const COUNT_MAX_FRAMES = 12000;
/** Finished segmentations kept on the main thread (summary, contours), most recent last. */
const RESULT_CACHE = 32;

/** The paper §6.2 measures of one trial (as the worker scores them) as the panel shows them. */
export function segScores(m: TrialMeasures): SegScores {
  return {
    overlapUnion: m.overlapUnion, overlapUnionMean: m.mean.overlapUnion, overlapUnionStd: m.std.overlapUnion,
    cutLocalisationFrames: m.cutLocalisationFrames, cutLocalisationMean: m.mean.cutLocalisationFrames, cutLocalisationStd: m.std.cutLocalisationFrames,
    numberOfCuts: m.numberOfCuts, referenceNumberOfCuts: m.referenceNumberOfCuts,
  };
}

/** The set scored against: its name and intervals (null intervals: the open trial has no such set). */
export interface ScoreReference {
  name: string;
  intervals: Interval[] | null;
}

/** `running`: segmenting; `counting`: segments shown, populated cells being counted. */
export type SegStatus = 'idle' | 'running' | 'counting' | 'done' | 'error' | 'cancelled';

/** What the segmentation draws into and reads from. */
export interface SegmentationDeps {
  client: ComputeClient;
  panel: SegPanel;
  heatmap: HeatmapView;
  timeline: TimelineView;
  /** Shows the computed cuts in the annotation lane (snapping targets). */
  setCuts(cuts: number[]): void;
  /** The open trial, or null. */
  opened(): OpenedTrial | null;
}

export class Segmentation {
  /** The parameters of the panel (the open trial is segmented with them). */
  params: SegParams = defaultParams();
  /** The segmentation shown (its SSSM lives in the worker under its key). */
  shown: SegResult | null = null;
  status: SegStatus = 'idle';
  /** Progress messages received for the current request. */
  progressEvents = 0;
  /** Segmentations finished since start (not counting cache hits). */
  computed = 0;
  private readonly results = new Map<string, SegResult>();
  /** The parameters of the last finished segmentation per trial key (Cancel goes back to them). */
  private readonly lastDone = new Map<string, SegParams>();
  /** Sequence number of the current request: answers to older ones are dropped. */
  private seq = 0;
  /** Results whose populated-cell count was cancelled: not counted again by themselves. */
  private readonly noCount = new Set<string>();
  /** The set the measures score against. */
  private reference: ScoreReference = { name: 'reference', intervals: null };
  /** The measures shown, against {@link Segmentation.reference} (null: none). */
  scores: SegScores | null = null;
  private scoreSeq = 0;
  private readonly scoreCache = new Map<string, SegScores>();

  constructor(private readonly deps: SegmentationDeps) {}

  /**
   * Segments the open trial with the current parameters in the worker (progress in the
   * panel), unless the result is cached; a result cached here is shown at once while the
   * worker makes sure it holds the SSSM for the images.
   */
  async segmentOpen(): Promise<void> {
    const { client, panel, timeline } = this.deps;
    const o = this.deps.opened();
    if (!o) return;
    const params = this.params;
    const key = segmentationKey(o.trialKey, params);
    const seq = ++this.seq;
    const known = this.results.get(key);
    if (known) this.show(known);
    else if (this.shown && this.shown.nFrames === o.nFrames && this.shown.key.startsWith(`${o.trialKey}|`)) {
      timeline.setSegments({ segments: this.shown.segments, method: this.shown.method, stale: true });
    } else this.show(null, 'computing…');
    this.progressEvents = 0;
    const plan = stagePlan(params.search);
    this.status = 'running';
    if (!known) panel.setStatus({ kind: 'running', fraction: 0, label: 'starting' });
    try {
      const res = await client.request('segment', { key, paramsJson: coreParamsJson(params) },
        (done, total, stage) => {
          if (seq !== this.seq) return;
          this.progressEvents++;
          const st = (stage ?? 'contours') as SegStage;
          panel.setStatus({ kind: 'running', fraction: overallProgress(plan, st, done, total), label: STAGE_LABEL[st] ?? st });
        });
      if (seq !== this.seq) return;
      if (res.elapsedMs > 0 && !known) this.computed++;
      // A count made earlier (the worker's summary may predate it).
      if (res.populatedFraction === null && known?.populatedFraction != null) res.populatedFraction = known.populatedFraction;
      this.remember(res);
      this.lastDone.set(o.trialKey, params);
      this.show(res);
      if (res.populatedFraction === null && o.nFrames <= COUNT_MAX_FRAMES && !this.noCount.has(key)) await this.countPopulated(res, seq);
      else {
        this.status = 'done';
        panel.setStatus({ kind: 'done' });
      }
    } catch (e) {
      if (seq !== this.seq) return;
      if (e instanceof ComputeError && (e.cancelled || e.crashed)) return; // handled where the worker was replaced
      const message = e instanceof ComputeError ? e.error.message : e instanceof Error ? e.message : String(e);
      this.status = 'error';
      panel.setStatus({ kind: 'error', message });
      this.show(null, `not segmented: ${message}`);
    }
  }

  /**
   * Cancel: the worker cannot be interrupted inside a WASM call, so it is replaced (the
   * caller re-sends the open trial). Answers the parameters of the last finished
   * segmentation of the open trial, which the panel goes back to (undefined: none).
   */
  cancel(): SegParams | undefined {
    // A cancelled count is not started again by the recompute that follows.
    if (this.status === 'counting' && this.shown) this.noCount.add(this.shown.key);
    this.seq++;
    this.deps.client.cancel();
    this.status = 'cancelled';
    this.deps.panel.setStatus({ kind: 'cancelled' });
    const o = this.deps.opened();
    return o ? this.lastDone.get(o.trialKey) : undefined;
  }

  /** No trial is open: drops the request running and clears the views. */
  clear(): void {
    this.seq++;
    this.show(null, 'no trial');
    this.deps.panel.setStatus({ kind: 'idle', message: 'open a trial to segment it' });
    this.status = 'idle';
  }

  /** Scores the shown segmentation against `ref` from now on (the "Score against" set of the open trial). */
  setReference(ref: ScoreReference): void {
    if (ref.name === this.reference.name && JSON.stringify(ref.intervals) === JSON.stringify(this.reference.intervals)) return;
    this.reference = ref;
    void this.showScores(this.shown);
  }

  /** Scores `res` against the reference set in the worker and shows the measures in the panel. */
  private async showScores(res: SegResult | null): Promise<void> {
    const seq = ++this.scoreSeq;
    const { name, intervals } = this.reference;
    const panel = this.deps.panel;
    if (!res || !intervals || intervals.length === 0) {
      this.scores = null;
      panel.setScores(null, name, res?.method ?? '', res !== null);
      return;
    }
    const key = `${res.key}|${JSON.stringify(intervals)}`;
    let scores = this.scoreCache.get(key) ?? null;
    if (!scores) {
      try {
        scores = segScores(await this.deps.client.request('scoreAgainst', { reference: intervals, segments: res.segments, nFrames: res.nFrames }));
      } catch {
        scores = null; // the worker was replaced meanwhile; the next result scores again
      }
      if (scores) {
        this.scoreCache.set(key, scores);
        while (this.scoreCache.size > RESULT_CACHE) this.scoreCache.delete(this.scoreCache.keys().next().value as string);
      }
    }
    if (seq !== this.scoreSeq || this.shown !== res) return;
    this.scores = scores;
    panel.setScores(scores, name, res.method, true);
  }

  /** The image of a window of the SSSM shown; recomputed when the worker no longer holds it. */
  async image(req: ImageRequest, palette: Palette) {
    const res = this.shown;
    if (!res) return null;
    try {
      return await this.deps.client.request('sssmImage', { key: res.key, row0: req.row0, row1: req.row1, col0: req.col0, col1: req.col1, width: req.width, height: req.height, palette });
    } catch (e) {
      // The worker no longer holds it (replaced, or its cache moved on): compute it again.
      if (e instanceof ComputeError && /^not cached/.test(e.error.message) && this.status !== 'running' && this.shown === res) void this.segmentOpen();
      return null;
    }
  }

  /** Cell (i, j) of the SSSM shown: stacked distance and whether it is populated. */
  async cell(i: number, j: number) {
    const res = this.shown;
    if (!res) return null;
    return this.deps.client.request('sssmCell', { key: res.key, i, j }).catch(() => null);
  }

  private remember(res: SegResult): void {
    this.results.delete(res.key);
    this.results.set(res.key, res);
    while (this.results.size > RESULT_CACHE) this.results.delete(this.results.keys().next().value as string);
  }

  /**
   * Counts the populated cells of a banded result in the worker (O(n²), progress in the
   * panel) while its segments are already shown.
   */
  private async countPopulated(res: SegResult, seq: number): Promise<void> {
    const { client, panel } = this.deps;
    this.status = 'counting';
    panel.setStatus({ kind: 'running', fraction: 0, label: STAGE_LABEL.populated });
    panel.setResult(res, 'counting…');
    try {
      const { populatedFraction } = await client.request('countPopulated', { key: res.key }, (done, total) => {
        if (seq !== this.seq) return;
        this.progressEvents++;
        panel.setStatus({ kind: 'running', fraction: overallProgress(COUNT_PLAN, 'populated', done, total), label: STAGE_LABEL.populated });
      });
      if (seq !== this.seq) return;
      res.populatedFraction = populatedFraction;
      this.remember(res);
      if (this.shown === res) panel.setResult(res);
      this.status = 'done';
      panel.setStatus({ kind: 'done' });
    } catch (e) {
      if (seq !== this.seq || (e instanceof ComputeError && (e.cancelled || e.crashed))) return;
      this.status = 'done';
      panel.setStatus({ kind: 'error', message: `populated fraction not counted: ${e instanceof ComputeError ? e.error.message : String(e)}` });
    }
  }

  /** Shows a segmentation in the heatmap, the timeline and the panel (null: `message` instead). */
  private show(res: SegResult | null, message = ''): void {
    const { panel, heatmap, timeline } = this.deps;
    this.shown = res;
    const note = res && res.populatedFraction === null
      ? (res.nFrames > COUNT_MAX_FRAMES ? `not counted (over ${COUNT_MAX_FRAMES.toLocaleString('en-US')} frames)` : this.noCount.has(res.key) ? 'not counted (cancelled)' : 'counting…')
      : '';
    panel.setResult(res, note);
    void this.showScores(res);
    this.deps.setCuts(res?.cuts ?? []);
    if (!res) {
      heatmap.setData(null, message || null);
      timeline.setSegments(null, message);
      return;
    }
    heatmap.setData({ key: res.key, nFrames: res.nFrames, contours: res.contours, segments: res.segments, radiusMm: res.radiusMm, method: res.method });
    timeline.setSegments({ segments: res.segments, method: res.method, stale: false });
  }
}
