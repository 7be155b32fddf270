// Messages and data of the clustering pool (issue 6): each pool worker loads its own WASM
// core and answers `prepare` (segment trials, give their feature points), `part` (one part of
// a set's segment pairs, `cluster::Partition`), `merge` (the set's clusters and Table 3
// measures from all its parts' edges) and `summary` (the mean/total column). Every request
// carries an id and is answered by one `result` or `error`, `part` also posts `progress`.
import type { ReaderError } from '../model/trial';

/** Where the segments come from: the pipeline (panel parameters) or the reference annotation. */
export type SegmentSource = 'computed' | 'reference';

/** A trial file to prepare. */
export interface ClusterTrialFile {
  name: string;
  text: string;
  annotation: { name: string; text: string } | null;
}

/** A prepared trial: its 15-D feature points and segments. */
export interface PreparedTrial {
  name: string;
  /** Frame-major `nFrames × 15` feature points, mm (paper §4.1, before stacking). */
  pointsMm: Float64Array;
  /** Segments, flat half-open pairs `[start, end)`, 0-based, sorted; `2 × n`. */
  segments: Uint32Array;
}

/** One set's trials flat, as `ClusterPartJob` takes them. */
export interface FlatSet {
  /** `frames[t] × 15` values (mm) per trial, in turn. */
  pointsMm: Float64Array;
  /** Frames per trial. */
  frames: Uint32Array;
  /** `segmentCounts[t]` half-open pairs per trial, in turn. */
  segments: Uint32Array;
  /** Segments per trial. */
  segmentCounts: Uint32Array;
}

/** The edges one part found (flat, see api.rs `ClusterPartResult`). */
export interface PartResult {
  /** `[a, b]` segment index pairs, `2 × nEdges`. */
  edgePairs: Uint32Array;
  /** Area coverage per edge, `nEdges`. */
  edgeAreas: Float64Array;
  /** `[cost, firstRow, firstCol, lastRow, lastCol, nodes]` per edge (NaN: none), `6 × nEdges`. */
  edgePaths: Float64Array;
  pairsCompared: number;
  neighbourEntries: number;
}

/** Table 3's measures of one set (`cluster::measures::SetScores`). */
export interface SetScores {
  clusters: number; classes: number; purity: number; trials: number; found: number; correct: number;
  incorrect: number; unidentified: number; precision: number; recall: number; f1: number; ari: number; nmi: number;
}

/** Table 3's mean/total column (`cluster::measures::Summary`): means, and totals of the counts. */
export type ClusterSummary = SetScores;

/** Fig. 7's classes × clusters matrix (`cluster::measures::ClassClusterMatrix`). */
export interface ClassClusterMatrix {
  /** Class ids of the rows, ascending. */
  classes: number[];
  /** Trials per class. */
  class_trials: number[];
  /** Trial-cluster ids of the columns (clusters of ≥ 2 trials by majority class, then the singletons). */
  clusters: number[];
  /** Majority class per column. */
  majority: number[];
  /** Trials per column. */
  cluster_trials: number[];
  /** Row-major `classes.length × clusters.length` trial counts. */
  counts: number[];
}

/** The clustering of one set (api.rs `cluster_merge`). */
export interface SetClustering {
  /** Segment-cluster id per segment, trials in set order. */
  segment_cluster: number[];
  /** `nTrials + 1` offsets into `segment_cluster`. */
  trial_segment_start: number[];
  n_segment_clusters: number;
  /** Collapsed id sequence per trial. */
  sequences: number[][];
  /** Trial-cluster id per trial. */
  trial_cluster: number[];
  n_trial_clusters: number;
  n_edges: number;
  pairs_compared: number;
  neighbour_entries: number;
  scores: SetScores;
  matrix: ClassClusterMatrix;
}

/** Merge request: the set's segments, all its parts' results, the classes. */
export interface MergeRequest {
  segments: Uint32Array;
  segmentCounts: Uint32Array;
  paramsJson: string;
  parts: PartResult[];
  classes: Uint32Array;
}

/** Every request kind of a pool worker with its payload and result. */
export interface ClusterApi {
  prepare: { req: { trials: ClusterTrialFile[]; segParamsJson: string; source: SegmentSource }; res: PreparedTrial[] };
  part: { req: { set: FlatSet; offsets: number[]; paramsJson: string; part: number; parts: number }; res: PartResult };
  merge: { req: MergeRequest; res: SetClustering };
  summary: { req: { scores: SetScores[] }; res: ClusterSummary };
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
