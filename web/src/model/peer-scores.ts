// The peer comparison table (docs/benchmarks.md): reads the scorer's JSON (`handseg score
// --json`, shape `scoreboard::Scores`, format `handseg-peer-scores/1`; the peer harness
// writes `bench/results/scores.json`) into rows the evaluation view lists beside its own
// Table 2. Checks the shape and says what is wrong; never trusts the file.
import type { MeanStd } from './analysis';

/** The format name `scoreboard::FORMAT` writes. */
export const PEER_FORMAT = 'handseg-peer-scores/1';

/** One method of one set, as the scorer summarised it. */
export interface PeerRow {
  set: string;
  method: string;
  trials: number;
  failed: number;
  overlapUnion: MeanStd;
  overlapUnionLiteral: MeanStd;
  cutLocalisation: MeanStd;
  numberOfCuts: MeanStd;
  /** Mean covering over trials. */
  covering: number | null;
  /** Mean F1 at 5 frames. */
  f1At5: number | null;
  /** Mean F1 at 1 % of the length. */
  f1At1Percent: number | null;
  /** Mean Hausdorff distance, frames (over the trials where it is defined). */
  hausdorffFrames: number | null;
  /** Median warm time per trial, seconds. */
  warmMedianS: number | null;
}

/** The rows of a scores file and what it says about where it was measured. */
export interface PeerTable {
  rows: PeerRow[];
  /** `meta` entries with text or number values (e.g. date, `machine.cpu`; one level of objects flattened), sorted by key. */
  meta: [string, string][];
}

function isObject(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function num(v: unknown, where: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) throw new Error(`${where}: expected a number`);
  return v;
}

function meanStdAt(o: Record<string, unknown>, key: string, where: string): MeanStd {
  const v = o[key];
  if (!isObject(v)) throw new Error(`${where}.${key}: expected {"mean", "std"}`);
  return { mean: num(v.mean, `${where}.${key}.mean`), std: num(v.std, `${where}.${key}.std`) };
}

/** The `mean` of an optional spread object; null when absent or not a number. */
function spreadMean(v: unknown): number | null {
  return isObject(v) && typeof v.mean === 'number' && Number.isFinite(v.mean) ? v.mean : null;
}

/**
 * Parses the scorer's JSON text. Throws an Error naming the first problem
 * (`sets[1].methods[0].overlap_union.mean: expected a number`).
 */
export function parsePeerScores(text: string): PeerTable {
  let doc: unknown;
  try {
    doc = JSON.parse(text);
  } catch (e) {
    throw new Error(`not JSON: ${e instanceof Error ? e.message : String(e)}`);
  }
  if (!isObject(doc)) throw new Error('expected a JSON object with "format" and "sets"');
  if (doc.format !== PEER_FORMAT) throw new Error(`format ${JSON.stringify(doc.format ?? null)}: expected "${PEER_FORMAT}" (handseg score --json)`);
  if (!Array.isArray(doc.sets)) throw new Error('sets: expected a list');
  const rows: PeerRow[] = [];
  doc.sets.forEach((s: unknown, i: number) => {
    const ws = `sets[${i}]`;
    if (!isObject(s)) throw new Error(`${ws}: expected an object`);
    if (typeof s.set !== 'string') throw new Error(`${ws}.set: expected a name`);
    if (!Array.isArray(s.methods)) throw new Error(`${ws}.methods: expected a list`);
    s.methods.forEach((m: unknown, j: number) => {
      const w = `${ws}.methods[${j}]`;
      if (!isObject(m)) throw new Error(`${w}: expected an object`);
      if (typeof m.method !== 'string') throw new Error(`${w}.method: expected a name`);
      rows.push({
        set: s.set as string,
        method: m.method,
        trials: num(m.trials, `${w}.trials`),
        failed: typeof m.failed === 'number' ? m.failed : 0,
        overlapUnion: meanStdAt(m, 'overlap_union', w),
        overlapUnionLiteral: meanStdAt(m, 'overlap_union_literal', w),
        cutLocalisation: meanStdAt(m, 'cut_localisation_frames', w),
        numberOfCuts: meanStdAt(m, 'number_of_cuts', w),
        covering: spreadMean(m.covering),
        f1At5: spreadMean(m.f1_5_frames),
        f1At1Percent: spreadMean(m.f1_1_percent),
        hausdorffFrames: spreadMean(m.hausdorff_frames),
        warmMedianS: typeof m.warm_median_s === 'number' && Number.isFinite(m.warm_median_s) ? m.warm_median_s : null,
      });
    });
  });
  const meta: [string, string][] = [];
  const scalar = (v: unknown) => typeof v === 'string' || typeof v === 'number';
  if (isObject(doc.meta)) {
    for (const [k, v] of Object.entries(doc.meta)) {
      if (scalar(v)) meta.push([k, String(v)]);
      else if (isObject(v)) for (const [k2, v2] of Object.entries(v)) if (scalar(v2)) meta.push([`${k}.${k2}`, String(v2)]);
    }
  }
  meta.sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0));
  return { rows, meta };
}
