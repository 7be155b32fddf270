// What a finished segmentation of the open trial is on the main thread (its SSSM stays in
// the compute worker under the result's key): segments, cuts, contours, the paper §6.2
// measures against the reference, and SSSM images of a window; and the segments the online
// segmentation of a live stream reports.

/** The paper §6.2 measures of a segmentation against the reference annotation. */
export interface SegScores {
  /** Overlap union ratio per reference interval (best IoU). */
  overlapUnion: number[];
  overlapUnionMean: number;
  overlapUnionStd: number;
  /** Distance of each reference cut to the closest computed cut, frames. */
  cutLocalisationFrames: number[];
  cutLocalisationMean: number;
  cutLocalisationStd: number;
  numberOfCuts: number;
  referenceNumberOfCuts: number;
}

/** A finished segmentation as the main thread keeps it (the worker keeps the SSSM). */
export interface SegResult {
  /** Cache key (trial key and parameters). */
  key: string;
  nFrames: number;
  method: string;
  search: string;
  /** Stacked dimension N. */
  dim: number;
  radiusConstMm: number;
  /** r = R·√N, mm. */
  radiusMm: number;
  /** Segments, half-open 0-based. */
  segments: { startFrame: number; endFrame: number }[];
  /** Cut positions (a cut at p lies between frames p − 1 and p). */
  cuts: number[];
  /** Populated fraction of the whole SSSM; null until counted (band: `countPopulated`). */
  populatedFraction: number | null;
  /** Measures against the reference; null without a reference annotation. */
  scores: SegScores | null;
  /** Contours, flat `[s_0, e_0, s_1, e_1, …]`, 0-based inclusive columns per row. */
  contours: Uint32Array;
  /** Wall time of the job in the worker, ms. */
  elapsedMs: number;
}

/** The SSSM image of a window: RGBA8 row-major `height × width × 4`. */
export interface SssmImage {
  key: string;
  row0: number;
  row1: number;
  col0: number;
  col1: number;
  width: number;
  height: number;
  rgba: Uint8ClampedArray;
}

/** A segment of the online segmentation: half-open 0-based `[startFrame, endFrame)`. */
export interface LiveSegment {
  startFrame: number;
  endFrame: number;
  /** Final segments never change; pending ones may still. */
  final: boolean;
}
