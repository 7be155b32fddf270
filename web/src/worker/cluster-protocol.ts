// Messages of the clustering pool (paper §5): each pool worker loads its own WASM core and
// answers `prepare` (segment trials, give their feature points), `part` (one part of
// a set's segment pairs, `cluster::Partition`), `merge` (the set's clusters and Table 3
// measures from all its parts' edges), `summary` (the mean/total column) and `sets` (which
// trials form which sets, paper §6.3). Every request carries an id and is answered by one
// `result` or `error`, `part` also posts `progress`.
import type {
  ClusterSummary, ClusterTrialFile, FlatSet, MergeRequest, PartResult, PreparedTrial, SegmentSource, SetClustering, SetScores,
} from '../model/cluster';
import type { CoreChosenSets, CoreSetChoice } from '../model/cluster-view';
import type { ReaderError } from '../model/trial';

/** Every request kind of a pool worker with its payload and result. */
export interface ClusterApi {
  prepare: { req: { trials: ClusterTrialFile[]; segParamsJson: string; source: SegmentSource }; res: PreparedTrial[] };
  part: { req: { set: FlatSet; offsets: number[]; paramsJson: string; part: number; parts: number }; res: PartResult };
  merge: { req: MergeRequest; res: SetClustering };
  summary: { req: { scores: SetScores[] }; res: ClusterSummary };
  /** The sets of `choice` among the trials `names` (file names, sorted by name): the core's selection (`choose_cluster_sets_json`). */
  sets: { req: { names: string[]; choice: CoreSetChoice }; res: CoreChosenSets };
  /** Heap of this worker's core: live and peak bytes since the last reset (`reset` resets it). */
  heap: { req: { reset: boolean }; res: { live: number; peak: number; memoryBytes: number } };
}

export type ClusterKind = keyof ClusterApi;

export type ClusterRequest = { [K in ClusterKind]: { id: number; kind: K } & ClusterApi[K]['req'] }[ClusterKind];

export type ClusterResponse =
  | { id: number; kind: 'result'; result: ClusterApi[ClusterKind]['res'] }
  | { id: number; kind: 'error'; error: ReaderError }
  | { id: number; kind: 'progress'; done: number; total: number }
  /** The WASM instance trapped or ran out of memory: the worker must be replaced. */
  | { kind: 'fatal'; message: string };
