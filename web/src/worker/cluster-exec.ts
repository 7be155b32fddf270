// What a clustering pool worker computes (paper §5), over the WASM facade: the same
// functions run in the browser's pool workers (cluster.worker.ts), in-process in the unit
// tests and in the Node benchmark's worker threads. The core must be loaded first.
import { CoreClusterPart, CoreTrial, chooseClusterSets, clusterMerge, clusterSummary, coreHeap } from '../wasm/core';
import type { ClusterApi } from './cluster-protocol';
import type { PartResult, PreparedTrial } from '../model/cluster';

export { loadCoreSync } from '../wasm/core';

/** Segments each trial and returns its feature points and segments. */
export function prepare({ trials, segParamsJson, source }: ClusterApi['prepare']['req']): PreparedTrial[] {
  return trials.map((f) => {
    const t = CoreTrial.parse(f.name, f.text);
    try {
      if (f.annotation) t.setAnnotation(f.annotation.name, f.annotation.text);
      return { name: f.name, ...t.clusterInput(segParamsJson, source) };
    } finally {
      t.free();
    }
  });
}

/**
 * Runs one part in steps of about `chunkMs`; between steps calls `between(done, total)`,
 * which may yield (the worker posts progress there) and throw to stop.
 */
export async function runPart(req: ClusterApi['part']['req'], between: (done: number, total: number) => void | Promise<void>, chunkMs = 40): Promise<PartResult> {
  const job = new CoreClusterPart(req.set, req.offsets, req.paramsJson, req.part, req.parts);
  let pairs = 64;
  try {
    for (;;) {
      const t0 = performance.now();
      const done = job.step(pairs);
      const dt = performance.now() - t0;
      if (dt < chunkMs / 2) pairs = Math.min(pairs * 2, 1 << 24);
      else if (dt > chunkMs * 2) pairs = Math.max(1, Math.floor(pairs / 2));
      if (done) break;
      const p = job.progress();
      await between(p.done, p.total);
    }
  } catch (e) {
    job.free();
    throw e;
  }
  return job.finish();
}

/** The set's clusters and measures from its parts. */
export function merge(req: ClusterApi['merge']['req']): ClusterApi['merge']['res'] {
  return clusterMerge(req);
}

/** The mean/total column. */
export function summary(req: ClusterApi['summary']['req']): ClusterApi['summary']['res'] {
  return clusterSummary(req.scores);
}

/** The sets of a choice (paper §6.3). */
export function sets(req: ClusterApi['sets']['req']): ClusterApi['sets']['res'] {
  return chooseClusterSets(req.names, req.choice);
}

/** The core's heap figures. */
export function heap(req: ClusterApi['heap']['req']): ClusterApi['heap']['res'] {
  return coreHeap(req.reset);
}

/** An executor on this thread (unit tests; the core loaded with `loadCoreSync`). */
export function localExecutor(): { call<K extends keyof ClusterApi>(kind: K, req: ClusterApi[K]['req'], onProgress?: (done: number, total: number) => void): Promise<ClusterApi[K]['res']> } {
  return {
    async call(kind, req, onProgress) {
      type Any = ClusterApi[keyof ClusterApi];
      const r = req as Any['req'];
      switch (kind) {
        case 'prepare': return prepare(r as ClusterApi['prepare']['req']) as Any['res'];
        case 'part': return await runPart(r as ClusterApi['part']['req'], (d, t) => onProgress?.(d, t)) as Any['res'];
        case 'merge': return merge(r as ClusterApi['merge']['req']) as Any['res'];
        case 'summary': return summary(r as ClusterApi['summary']['req']) as Any['res'];
        case 'sets': return sets(r as ClusterApi['sets']['req']) as Any['res'];
        default: return heap(r as ClusterApi['heap']['req']) as Any['res'];
      }
    },
  } as ReturnType<typeof localExecutor>;
}
