// The data of a clustering run (paper §5; docs/method.md): trials with their 15-D feature
// points and segments, one set's trials flat for the core's `ClusterPartJob`, the edges a
// part finds, the set's clusters and the paper's Table 3 measures and Fig. 7 matrix.
// Everything here is structured-cloneable (it crosses postMessage between the pool workers).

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

/** The edges one part found (flat, see `ClusterPartResult` in wasm/src/api/clustering.rs). */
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

/** The clustering of one set (`cluster_merge` in wasm/src/api/clustering.rs). */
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
