// Pure logic of the trial library: which dropped file is a trial and which an annotation,
// pairing annotations with their trials, and the list's filter and sort.
import type { Interval, Setup, TrialSummary } from './trial';
import { SETUP_LABEL } from './trial';

/** A trial as the library lists it (the raw texts live in a separate store). */
export interface TrialEntry {
  /** The trial's file name, e.g. `01_11_ex03-rad-004-grasp-su04.txt`; unique key. */
  id: string;
  summary: TrialSummary;
  /** The paired reference annotation, or null. */
  annotation: { name: string; intervals: Interval[] } | null;
  /** When the trial was added, ms since the epoch. */
  addedAt: number;
}

/** Name endings of a GraspDB14 annotation sidecar (`_annot-.txt` is the original spelling). */
const ANNOT_SUFFIXES = ['_annot.txt', '_annot-.txt'];

/** The trial file name an annotation file belongs to, or null when `name` is no annotation. */
export function annotationTarget(name: string): string | null {
  const lower = name.toLowerCase();
  for (const s of ANNOT_SUFFIXES) {
    if (lower.endsWith(s) && name.length > s.length) return `${name.slice(0, name.length - s.length)}.txt`;
  }
  return null;
}

/** A file of a batch that could not be taken, and why. */
export interface Rejected<F> {
  file: F;
  reason: string;
}

/** How a batch of files will be added. */
export interface BatchPlan<F> {
  /** Trial files, in batch order. */
  trials: F[];
  /** Annotation files with the trial they belong to (in the batch or already stored). */
  annotations: { file: F; trialId: string }[];
  rejected: Rejected<F>[];
}

/**
 * Sorts a batch of dropped or picked files into trials and annotations. An annotation is
 * paired with the trial of the same stem in the batch or, failing that, in the library
 * (`libraryIds`). Non-`.txt` files, repeated names and orphan annotations are rejected
 * with a reason; the rest of the batch is unaffected.
 */
export function planBatch<F extends { name: string }>(files: readonly F[], libraryIds: ReadonlySet<string>): BatchPlan<F> {
  const plan: BatchPlan<F> = { trials: [], annotations: [], rejected: [] };
  const seen = new Set<string>();
  const batchTrials = new Set<string>();
  const annots: F[] = [];
  for (const f of files) {
    if (seen.has(f.name)) {
      plan.rejected.push({ file: f, reason: 'appears twice in this batch; the first copy was taken' });
      continue;
    }
    seen.add(f.name);
    if (!f.name.toLowerCase().endsWith('.txt')) {
      plan.rejected.push({ file: f, reason: 'not a GraspDB14 file (expected a .txt trial or _annot.txt annotation)' });
    } else if (annotationTarget(f.name) !== null) {
      annots.push(f);
    } else {
      plan.trials.push(f);
      batchTrials.add(f.name);
    }
  }
  for (const f of annots) {
    const trialId = annotationTarget(f.name) ?? '';
    if (batchTrials.has(trialId) || libraryIds.has(trialId)) plan.annotations.push({ file: f, trialId });
    else plan.rejected.push({ file: f, reason: `annotation without its trial: add ${trialId} (with it or before it)` });
  }
  return plan;
}

/** The list's sortable columns. */
export type SortKey = 'name' | 'setup' | 'subject' | 'object' | 'grasp' | 'frames' | 'duration' | 'annotated';

/** Filter and sort state of the list. */
export interface LibraryQuery {
  /** Free text; every whitespace-separated word must occur (case-insensitive). */
  text: string;
  setup: Setup | 'all';
  sort: SortKey;
  descending: boolean;
}

/** The default query: everything, by name. */
export const DEFAULT_QUERY: LibraryQuery = { text: '', setup: 'all', sort: 'name', descending: false };

/** The text a filter word is looked for in. */
export function searchText(e: TrialEntry): string {
  const m = e.summary.meta;
  return [
    e.id, SETUP_LABEL[m.setup],
    m.subject !== null ? `subject ${m.subject} su${String(m.subject).padStart(2, '0')}` : '',
    m.objectName ?? '', m.objectId !== null ? `object ${m.objectId}` : '',
    m.graspName ?? '', m.graspId !== null ? `grasp ${m.graspId}` : '',
    e.annotation ? 'annotated' : 'no-annotation',
    e.summary.sourceFormat ?? '',
  ].join(' ').toLowerCase();
}

function sortValue(e: TrialEntry, key: SortKey): string | number | null {
  const m = e.summary.meta;
  switch (key) {
    case 'name': return e.id.toLowerCase();
    case 'setup': return SETUP_LABEL[m.setup];
    case 'subject': return m.subject;
    case 'object': return m.objectId;
    case 'grasp': return m.graspId;
    case 'frames': return e.summary.nFrames;
    case 'duration': return e.summary.durationS;
    case 'annotated': return e.annotation ? 1 : 0;
  }
}

/**
 * The entries `q` selects, sorted by `q.sort` (missing values last in either direction,
 * ties by name). Returns a new array.
 */
export function queryLibrary(entries: readonly TrialEntry[], q: LibraryQuery): TrialEntry[] {
  const words = q.text.toLowerCase().split(/\s+/).filter(Boolean);
  const kept = entries.filter((e) => (q.setup === 'all' || e.summary.meta.setup === q.setup) &&
    (words.length === 0 || words.every((w) => searchText(e).includes(w))));
  const sign = q.descending ? -1 : 1;
  return kept.sort((a, b) => {
    const va = sortValue(a, q.sort), vb = sortValue(b, q.sort);
    if (va !== vb) {
      if (va === null) return 1;
      if (vb === null) return -1;
      return (va < vb ? -1 : 1) * sign;
    }
    return a.id < b.id ? -1 : a.id > b.id ? 1 : 0;
  });
}
