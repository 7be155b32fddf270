// What the end-to-end tests may ask the running workbench (`window.__handseg`): the playhead,
// the library size, the segmentation's state, the pixels of the 3D view and of the SSSM
// canvas, the annotation editor's state. Read-only apart from `seek`.
import type { SegParams } from '../../model/seg-params';
import type { SegScores } from '../../model/segmentation';
import type { OpenedTrial } from '../../model/trial';
import type { HandSample } from '../../view/hand3d';
import type { ComputeClient } from '../../worker/client';
import type { Annotations, AnnotationTestState } from './annotations';
import type { Playback } from './playback';
import type { Segmentation, SegStatus } from './segmentation';
import type { WorkbenchViews } from './views';

/** The segmentation state the end-to-end tests read. */
export interface SegState {
  /** `running`: segmenting; `counting`: segments shown, populated cells being counted. */
  status: SegStatus;
  /** Key of the result shown (null: none). */
  key: string | null;
  method: string | null;
  segments: { startFrame: number; endFrame: number }[];
  cuts: number[];
  populatedFraction: number | null;
  /** Progress messages received for the current request. */
  progressEvents: number;
  /** Segmentations finished since start (not counting cache hits). */
  computed: number;
  params: SegParams;
  /** Times the worker was replaced to cancel. */
  cancels: number;
  /** SSSM images drawn so far. */
  imagesDrawn: number;
  /** The measures shown, against the "Score against" set `scoreAgainst` (null: none). */
  scores: SegScores | null;
  scoreAgainst: string;
}

/** What the end-to-end tests may ask the running app (window.__handseg). */
export interface TestHooks {
  state(): { selectedId: string | null; frame: number; nFrames: number; playing: boolean; speed: number; trials: number; workerRestarts: number; ghost: number | null };
  seek(frame: number): void;
  /** Renders the 3D view and counts its pixels; null without WebGL. */
  sample(): HandSample | null;
  seg(): SegState;
  /** Counts the SSSM canvas' pixels by colour class (css px of the matrix area). */
  sssmPixels(): { blue: number; grey: number; other: number; total: number };
  /** The SSSM view: css px per cell and the cell at its top left. */
  sssmView(): { scale: number; left: number; top: number; width: number; height: number; n: number; hover: { i: number; j: number } | null };
  /** The annotation editor: sets of the open trial, the active one, selection, pending writes. */
  annotations(): AnnotationTestState;
}

/** The parts of the workbench the hooks read. */
export interface HookSource {
  selectedId(): string | null;
  opened(): OpenedTrial | null;
  /** Trials in the library. */
  trials(): number;
  /** Hands the playhead frame to the 3D view now (instead of at the next animation frame). */
  flushFrame(): void;
  readonly client: ComputeClient;
  readonly playback: Playback;
  readonly segmentation: Segmentation;
  readonly views: WorkbenchViews;
  readonly annotations: Annotations;
  /** The name of the set scored against. */
  scoreAgainst(): string;
}

/** The hooks over `w`. */
export function testHooks(w: HookSource): TestHooks {
  return {
    state: () => ({
      selectedId: w.selectedId(), frame: w.playback.frame, nFrames: w.opened()?.nFrames ?? 0, playing: w.playback.playing,
      speed: w.playback.speed, trials: w.trials(), workerRestarts: w.client.restarts, ghost: w.views.ghost,
    }),
    seg: () => {
      const s = w.segmentation, res = s.shown;
      return {
        status: s.status, key: res?.key ?? null, method: res?.method ?? null,
        segments: res?.segments ?? [], cuts: res?.cuts ?? [], populatedFraction: res?.populatedFraction ?? null,
        progressEvents: s.progressEvents, computed: s.computed, params: s.params, cancels: w.client.cancels,
        imagesDrawn: w.views.heatmap.imagesDrawn, scores: s.scores, scoreAgainst: w.scoreAgainst(),
      };
    },
    sssmPixels: () => countPixels(w.views.heatmap.canvas),
    sssmView: () => {
      const v = w.views.heatmap.currentView;
      return { scale: v.scale, left: v.left, top: v.top, width: v.width, height: v.height, n: v.n, hover: w.views.heatmap.hoverCell };
    },
    seek: (f) => w.playback.seek(f),
    annotations: () => w.annotations.testState(),
    sample: () => {
      w.flushFrame();
      return w.views.hand?.sample() ?? null;
    },
  };
}

/** The canvas' opaque pixels by colour class: blue (populated cells), grey (empty ones), other. */
function countPixels(c: HTMLCanvasElement): { blue: number; grey: number; other: number; total: number } {
  const ctx = c.getContext('2d');
  const out = { blue: 0, grey: 0, other: 0, total: 0 };
  if (!ctx || c.width === 0) return out;
  const px = ctx.getImageData(0, 0, c.width, c.height).data;
  for (let k = 0; k < px.length; k += 4) {
    const r = px[k] ?? 0, g = px[k + 1] ?? 0, b = px[k + 2] ?? 0, a = px[k + 3] ?? 0;
    if (a < 250) continue;
    out.total++;
    if (b > r + 40 && b > g + 30) out.blue++;
    else if (Math.abs(r - g) < 6 && Math.abs(g - b) < 6) out.grey++;
    else out.other++;
  }
  return out;
}
