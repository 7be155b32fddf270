/// <reference lib="webworker" />
// A clustering pool worker (paper §5): its own WASM core, answering the requests of
// cluster-protocol.ts one at a time. Cancel terminates it (the pool starts fresh ones).
import { CoreError, debugHook, fatalError, loadCore } from '../wasm/core';
import { heap, merge, prepare, runPart, sets, summary } from './cluster-exec';
import type { ClusterRequest, ClusterResponse } from './cluster-protocol';
import type { PartResult } from '../model/cluster';

declare const self: DedicatedWorkerGlobalScope;

const ready = loadCore();

function transferOf(r: PartResult): Transferable[] {
  return [r.edgePairs.buffer, r.edgeAreas.buffer, r.edgePaths.buffer];
}

self.onmessage = async (ev: MessageEvent<ClusterRequest>) => {
  const req = ev.data;
  try {
    await ready;
    debugHook();
    let result: unknown;
    let transfer: Transferable[] = [];
    switch (req.kind) {
      case 'prepare': {
        const out = prepare(req);
        result = out;
        transfer = out.flatMap((t) => [t.pointsMm.buffer, t.segments.buffer]);
        break;
      }
      case 'part': {
        // Progress is posted between steps without yielding: a message leaves a worker at
        // once, the pool sends one request at a time, and Cancel terminates the worker, so
        // a timer turn (clamped to 4 ms once nested) would only idle the core.
        const out = await runPart(req, (done, total) => {
          self.postMessage({ id: req.id, kind: 'progress', done, total } satisfies ClusterResponse);
        });
        result = out;
        transfer = transferOf(out);
        break;
      }
      case 'merge': result = merge(req); break;
      case 'summary': result = summary(req); break;
      case 'sets': result = sets(req); break;
      case 'heap': result = heap(req); break;
    }
    self.postMessage({ id: req.id, kind: 'result', result } as ClusterResponse, transfer);
  } catch (e) {
    const fatal = fatalError(e);
    if (fatal) {
      self.postMessage({ kind: 'fatal', message: fatal } satisfies ClusterResponse);
      return;
    }
    const error = e instanceof CoreError ? e.error : { file: 'clustering worker', line: null, message: e instanceof Error ? e.message : String(e) };
    self.postMessage({ id: req.id, kind: 'error', error } satisfies ClusterResponse);
  }
};
