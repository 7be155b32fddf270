// Typed facade over the generated WASM glue (`./pkg`), used only inside the compute
// worker and in Node tests. It turns the binding's flat arrays and `file:line: message`
// errors into the app's types; it computes nothing itself.
import init, {
  AnnotationIntervals, SynthPlan, TrialHandle, WristMode as PkgWristMode, feature_joints, initSync, joint_names,
  parse_annotation, skeleton_parents, version,
} from './pkg/handseg.js';
import type { Interval, ReaderError, Setup, TrialSummary } from '../model/trial';
import type { Skeleton, SynthPlanConfig, WristMode } from '../worker/protocol';

/** Loads the WASM module in a browser (fetches the bundled `.wasm`). */
export async function loadCore(): Promise<void> {
  await init();
}

/** Loads the WASM module from its bytes (Node tests). */
export function loadCoreSync(wasmBytes: BufferSource): void {
  initSync({ module: wasmBytes });
}

/** The crate version. */
export function coreVersion(): string {
  return version();
}

/** The skeleton the core computes positions for. */
export function coreSkeleton(): Skeleton {
  return { jointNames: joint_names(), parents: skeleton_parents(), featureJoints: feature_joints() };
}

/** A core error carrying the reader's message split into file, line and problem. */
export class CoreError extends Error {
  constructor(readonly error: ReaderError) {
    super(error.line === null ? `${error.file}: ${error.message}` : `${error.file}:${error.line}: ${error.message}`);
    this.name = 'CoreError';
  }
}

/** Splits `file:line: message` (the reader's Display) into a {@link ReaderError}. */
export function readerError(file: string, e: unknown): ReaderError {
  const text = e instanceof Error ? e.message : String(e);
  if (text.startsWith(`${file}:`)) {
    const rest = text.slice(file.length + 1);
    const m = /^(\d+):\s?([\s\S]*)$/.exec(rest);
    if (m) return { file, line: Number(m[1]), message: m[2] ?? '' };
    return { file, line: null, message: rest.trimStart() };
  }
  return { file, line: null, message: text };
}

const SETUPS: ReadonlySet<string> = new Set<Setup>(['controlled', 'uncontrolled', 'single-action', 'calibration', 'unknown']);

/** One parsed trial on the WASM side. Call {@link CoreTrial.free} when done. */
export class CoreTrial {
  private constructor(private readonly handle: TrialHandle) {}

  /** Parses trial text; throws a {@link CoreError} naming file, line and problem. */
  static parse(name: string, text: string): CoreTrial {
    try {
      return new CoreTrial(TrialHandle.parse(name, text));
    } catch (e) {
      throw new CoreError(readerError(name, e));
    }
  }

  get nFrames(): number {
    return this.handle.n_frames();
  }

  /** The summary the library lists. */
  summary(): TrialSummary {
    const h = this.handle;
    const setup = h.setup();
    return {
      meta: {
        setup: SETUPS.has(setup) ? (setup as Setup) : 'unknown',
        objectId: h.object_id() ?? null,
        objectName: h.object_name() ?? null,
        graspId: h.grasp_id() ?? null,
        graspName: h.grasp_name() ?? null,
        subject: h.subject() ?? null,
        trial: h.trial_number() ?? null,
      },
      nFrames: h.n_frames(),
      durationS: h.duration_s(),
      rateHz: h.rate_hz(),
      droppedSamples: h.dropped_samples(),
      rawCounts: h.raw_counts(),
    };
  }

  /** Seconds since the first frame, one per frame. */
  timeS(): Float64Array {
    return this.handle.time_s();
  }

  /** Joint positions, frame-major `[frame][joint][xyz]`, `nFrames * nJoints * 3`, mm, wrist frame. */
  jointPositionsMm(wrist: WristMode): Float32Array {
    return this.handle.joint_positions_mm(wrist === 'full' ? PkgWristMode.Full : PkgWristMode.FixedRoot);
  }

  /** Parses and attaches an annotation; throws a {@link CoreError}. Returns its intervals. */
  setAnnotation(name: string, text: string): Interval[] {
    return annotationCall(name, () => this.handle.set_annotation(name, text));
  }

  /** Releases the WASM-side trial. */
  free(): void {
    this.handle.free();
  }
}

/** Copies the binding's flat annotation arrays into intervals and frees them. */
function annotationCall(name: string, call: () => AnnotationIntervals): Interval[] {
  let a: AnnotationIntervals;
  try {
    a = call();
  } catch (e) {
    throw new CoreError(readerError(name, e));
  }
  try {
    const frames = a.frames();
    return a.labels().map((label, i) => ({ startFrame: frames[2 * i] ?? 0, endFrame: frames[2 * i + 1] ?? 0, label }));
  } finally {
    a.free();
  }
}

/**
 * Parses a GraspDB14 `_annot.txt` for a trial of `nFrames` frames: half-open 0-based
 * intervals in file order. Throws a {@link CoreError} naming file, line and problem.
 */
export function parseAnnotation(name: string, text: string, nFrames: number): Interval[] {
  return annotationCall(name, () => parse_annotation(name, text, nFrames));
}

/** A planned synthetic database (issue 4); generates its trials one at a time. */
export class CoreSynthPlan {
  private readonly plan: SynthPlan;

  constructor(readonly config: SynthPlanConfig) {
    try {
      this.plan = new SynthPlan(config.subjects, config.setup, BigInt(config.seed));
    } catch (e) {
      throw new CoreError({ file: 'generator', line: null, message: e instanceof Error ? e.message : String(e) });
    }
  }

  /** Number of trials in the plan. */
  get total(): number {
    return this.plan.len();
  }

  /** Trial `index` and its annotation, as GraspDB14 files. */
  files(index: number): { name: string; text: string }[] {
    const [name = '', text = '', annotName = '', annotText = ''] = this.plan.generate(index);
    return [{ name, text }, { name: annotName, text: annotText }];
  }

  free(): void {
    this.plan.free();
  }
}
