// Pure logic of the clustering page (paper §5): the trials a choice hands to the core's set
// selection (paper §6.3: one set per person; `choose_cluster_sets_json`, through a pool
// worker) and the sets it answers as the page lists them, the Fig. 7 matrix as the page
// draws it (colour by agreement), the trials of a cell, and the colour of each segment's
// cluster on the workbench.
// Tested in web/src/model/cluster-view.test.ts.
import type { ClassClusterMatrix, SetClustering } from './cluster';
import { queryLibrary, type TrialEntry } from './library';
import { colours, type Swatch } from './palette';
import type { Setup } from './trial';

/** What a trial's class is (paper §6.3: objects). */
export type ClassKey = 'object' | 'grasp';

/** Which trials to cluster and how to group them into sets. */
export interface TrialChoice {
  /** The library's text filter (the same matching as the library list). */
  text: string;
  setup: Setup | 'all';
  /** Only this person (null: all). */
  subject: number | null;
  /** Only this object (null: all). */
  object: number | null;
  /** Per person and object only the trials of the smallest grasp id (the paper's excerpt, `--excerpt`). */
  excerpt: boolean;
  /** One set per person (the paper's) or all chosen trials as one set. */
  grouping: 'person' | 'one';
  classKey: ClassKey;
}

export const DEFAULT_CHOICE: Readonly<TrialChoice> = Object.freeze({
  text: '', setup: 'controlled', subject: null, object: null, excerpt: false, grouping: 'person', classKey: 'object',
});

/** A set as chosen: trial ids (sorted by name, as the command line reads a directory) and classes. */
export interface ChosenSet {
  key: string;
  label: string;
  ids: string[];
  classes: number[];
}

/** The core's set choice (`cluster::sets::SetChoice`, serde form). */
export interface CoreSetChoice {
  setup: Setup | 'all';
  subject: number | null;
  object: number | null;
  excerpt: boolean;
  grouping: 'person' | 'one';
  class: ClassKey;
}

/** The core's chosen sets (`cluster::sets::ChosenSets`): members are indices into the names given. */
export interface CoreChosenSets {
  sets: { subject: number | null; members: number[]; classes: number[] }[];
  left: number;
}

/**
 * The trials `c`'s text filter passes (the library list's matching), as the core's set
 * selection takes them: ids (file names) sorted by name, as `handseg cluster` reads a
 * directory. Set-up, person, object, excerpt and grouping are the core's to apply.
 */
export function setCandidates(entries: readonly TrialEntry[], c: TrialChoice): string[] {
  return queryLibrary(entries, { text: c.text, setup: 'all', sort: 'name', descending: false }).map((e) => e.id)
    .sort((a, b) => (a < b ? -1 : a > b ? 1 : 0));
}

/** The core's form of `c` (everything but the text filter, which {@link setCandidates} applies). */
export function coreSetChoice(c: TrialChoice): CoreSetChoice {
  return { setup: c.setup, subject: c.subject, object: c.object, excerpt: c.excerpt, grouping: c.grouping, class: c.classKey };
}

/** The sets the core chose among `ids` (the names it was given), keyed and labelled as the page lists them. */
export function chosenSets(ids: readonly string[], chosen: CoreChosenSets): ChosenSet[] {
  return chosen.sets.map((s) => {
    const person = s.subject === null ? null : String(s.subject).padStart(2, '0');
    return {
      key: person === null ? 'all' : `su${person}`,
      label: person === null ? 'all trials' : `set ${person}`,
      ids: s.members.map((k) => ids[k] ?? ''),
      classes: s.classes,
    };
  });
}

/**
 * Agreement of a cell (Fig. 7's colouring): the share of the class in the cluster times the
 * share of the cluster in the class, n² / (class trials · cluster trials). 1: the cluster is
 * exactly the class; small: a class split over clusters, or a cluster mixing classes.
 */
export function agreement(n: number, classTrials: number, clusterTrials: number): number {
  return n > 0 && classTrials > 0 && clusterTrials > 0 ? (n * n) / (classTrials * clusterTrials) : 0;
}

/** One cell of the drawn matrix. */
export interface MatrixCell {
  /** Trials of the row's class in the column. */
  count: number;
  /** Trials of the row's class (Fig. 7's right-hand number). */
  classTrials: number;
  /** Agreement (0 for empty and unidentified cells). */
  agreement: number;
  /** Background and text colour in the current palette, or null for an empty cell. */
  colour: Swatch | null;
}

/** The matrix as drawn: columns are the clusters of ≥ 2 trials, then one "unidentified" column. */
export interface MatrixView {
  classes: number[];
  /** Per column: the trial-cluster ids it holds (one, or every singleton for the last). */
  columns: { clusters: number[]; majority: number | null; trials: number; alone: boolean }[];
  /** Row-major `classes × columns`. */
  cells: MatrixCell[];
}

/** The drawn matrix of a set (see {@link MatrixView}). */
export function matrixView(m: ClassClusterMatrix): MatrixView {
  const nc = m.clusters.length;
  const grouped: number[] = [];
  const alone: number[] = [];
  m.clusters.forEach((_, k) => ((m.cluster_trials[k] ?? 0) >= 2 ? grouped : alone).push(k));
  const columns: MatrixView['columns'] = grouped.map((k) => ({
    clusters: [m.clusters[k] ?? 0], majority: m.majority[k] ?? null, trials: m.cluster_trials[k] ?? 0, alone: false,
  }));
  if (alone.length) columns.push({ clusters: alone.map((k) => m.clusters[k] ?? 0), majority: null, trials: alone.length, alone: true });
  const cells: MatrixCell[] = [];
  m.classes.forEach((_, r) => {
    const classTrials = m.class_trials[r] ?? 0;
    for (const k of grouped) {
      const count = m.counts[r * nc + k] ?? 0;
      const a = agreement(count, classTrials, m.cluster_trials[k] ?? 0);
      cells.push({ count, classTrials, agreement: a, colour: count > 0 ? colours().agreement(a) : null });
    }
    if (alone.length) {
      const count = alone.reduce((n, k) => n + (m.counts[r * nc + k] ?? 0), 0);
      cells.push({ count, classTrials, agreement: 0, colour: count > 0 ? colours().alone : null });
    }
  });
  return { classes: m.classes, columns, cells };
}

/** Indices (in set order) of the trials of class `cls` in any of the trial clusters `clusters`. */
export function cellTrials(r: SetClustering, classes: readonly number[], cls: number, clusters: readonly number[]): number[] {
  const want = new Set(clusters);
  const out: number[] = [];
  r.trial_cluster.forEach((k, t) => {
    if (classes[t] === cls && want.has(k)) out.push(t);
  });
  return out;
}

/** The colour of segment cluster `id` holding `size` segments (current palette). */
export function segmentClusterColour(id: number, size: number): string {
  const c = colours();
  if (size < 2) return c.loneSegment;
  return c.clusters[id % c.clusters.length] ?? c.loneSegment;
}

/** A trial's clustered segments with their cluster and its size (colour: `segmentClusterColour`). */
export interface ColouredSegments {
  /** Half-open 0-based. */
  segments: { startFrame: number; endFrame: number; cluster: number; size: number }[];
}

/** Per trial name, its segments with their cluster (every set of a run). */
export function segmentColouring(sets: readonly { names: readonly string[]; segments: readonly Uint32Array[]; result: SetClustering }[]): Map<string, ColouredSegments> {
  const out = new Map<string, ColouredSegments>();
  for (const s of sets) {
    const size = new Map<number, number>();
    for (const k of s.result.segment_cluster) size.set(k, (size.get(k) ?? 0) + 1);
    s.names.forEach((name, t) => {
      const flat = s.segments[t] ?? new Uint32Array();
      const base = s.result.trial_segment_start[t] ?? 0;
      const segments = [];
      for (let k = 0; 2 * k + 1 < flat.length; k++) {
        const cluster = s.result.segment_cluster[base + k] ?? -1;
        segments.push({ startFrame: flat[2 * k] ?? 0, endFrame: flat[2 * k + 1] ?? 0, cluster, size: size.get(cluster) ?? 0 });
      }
      out.set(name, { segments });
    });
  }
  return out;
}

/**
 * The clustered segment that a shown segment is (the clustering may have used other
 * segmentation parameters than the workbench shows): the one with the largest overlap
 * union ratio, if it is at least one half; else null.
 */
export function matchSegment<T extends { startFrame: number; endFrame: number }>(clustered: readonly T[], seg: { startFrame: number; endFrame: number }): T | null {
  let best: T | null = null, bestIou = 0.5;
  for (const c of clustered) {
    const inter = Math.min(c.endFrame, seg.endFrame) - Math.max(c.startFrame, seg.startFrame);
    if (inter <= 0) continue;
    const iou = inter / (Math.max(c.endFrame, seg.endFrame) - Math.min(c.startFrame, seg.startFrame));
    if (iou >= bestIou) {
      best = c;
      bestIou = iou;
    }
  }
  return best;
}
