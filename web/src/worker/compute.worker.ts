/// <reference lib="webworker" />
// The compute worker: owns the one WASM instance; the main thread never imports pkg.
// It answers each request with one `result` or `error`; a WASM trap (Rust panic) makes
// the instance unusable, so it then posts `fatal` and the client replaces the worker.
import { CoreError, CoreSynthPlan, CoreTrial, coreSkeleton, coreVersion, loadCore, parseAnnotation } from '../wasm/core';
import type { Api, Kind, Request, Response } from './protocol';

declare const self: DedicatedWorkerGlobalScope;

const ready = loadCore();
/** The trial the main thread is viewing (kept for later requests on it). */
let open: CoreTrial | null = null;
/** The synthetic database being generated (kept between its chunks). */
let synth: CoreSynthPlan | null = null;

type Handlers = { [K in Kind]: (req: Extract<Request, { kind: K }>) => { result: Api[K]['res']; transfer: Transferable[] } };

const handlers: Handlers = {
  hello: () => ({ result: { version: coreVersion(), skeleton: coreSkeleton() }, transfer: [] }),
  summarizeTrial: ({ name, text }) => {
    const t = CoreTrial.parse(name, text);
    try {
      return { result: t.summary(), transfer: [] };
    } finally {
      t.free();
    }
  },
  parseAnnotation: ({ name, text, nFrames }) => ({ result: parseAnnotation(name, text, nFrames), transfer: [] }),
  openTrial: ({ name, text, annotation, wrist }) => {
    const t = CoreTrial.parse(name, text);
    try {
      const intervals = annotation ? t.setAnnotation(annotation.name, annotation.text) : [];
      const timeS = t.timeS();
      const positionsMm = t.jointPositionsMm(wrist);
      open?.free();
      open = t;
      const nJoints = t.nFrames > 0 ? positionsMm.length / (3 * t.nFrames) : 0;
      return {
        result: { name, nFrames: t.nFrames, nJoints, timeS, positionsMm, intervals },
        transfer: [timeS.buffer, positionsMm.buffer],
      };
    } catch (e) {
      t.free();
      throw e;
    }
  },
  generateTrials: ({ plan, start, count }) => {
    const same = synth && JSON.stringify(synth.config) === JSON.stringify(plan);
    if (!same) {
      synth?.free();
      synth = new CoreSynthPlan(plan);
    }
    const s = synth as CoreSynthPlan;
    const files = [];
    for (let k = start; k < Math.min(start + count, s.total); k++) files.push(...s.files(k));
    return { result: { total: s.total, files }, transfer: [] };
  },
  setWristMode: ({ wrist }) => {
    if (!open) throw new CoreError({ file: 'compute worker', line: null, message: 'no trial is open' });
    const positionsMm = open.jointPositionsMm(wrist);
    return { result: { positionsMm }, transfer: [positionsMm.buffer] };
  },
};

self.onmessage = async (ev: MessageEvent<Request>) => {
  const req = ev.data;
  try {
    await ready;
    const handler = handlers[req.kind] as (r: Request) => { result: Api[Kind]['res']; transfer: Transferable[] };
    const { result, transfer } = handler(req);
    self.postMessage({ id: req.id, kind: 'result', result } satisfies Response, transfer);
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      self.postMessage({ kind: 'fatal', message: `the WASM core stopped: ${e.message}` } satisfies Response);
      return;
    }
    const error = e instanceof CoreError ? e.error : { file: 'compute worker', line: null, message: e instanceof Error ? e.message : String(e) };
    self.postMessage({ id: req.id, kind: 'error', error } satisfies Response);
  }
};
