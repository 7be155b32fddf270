// Three-way merge of an annotation set edited in two tabs at once: this
// tab's edit (`mine`, made on `base`) re-applied on top of the version another tab stored
// meanwhile (`theirs`, also made on `base`). Each side's change is the frames whose label or
// whose "a segment starts here" differs from the base; the merge takes this tab's frames
// where it changed something and the other tab's elsewhere. It refuses (null) when both
// changed the same frame differently or the result would give one segment two labels — the
// caller then keeps this tab's version as a named copy, so nothing is lost.
import { isPartition } from './annotation-edit';
import type { Interval } from './trial';

/** Per frame: the label's index in `labels`, and whether a segment starts there (frame 0 always). */
function frames(ivs: readonly Interval[], n: number, labels: Map<string, number>): { label: Int32Array; start: Uint8Array } {
  const label = new Int32Array(n), start = new Uint8Array(n);
  for (const iv of ivs) {
    let l = labels.get(iv.label);
    if (l === undefined) { l = labels.size; labels.set(iv.label, l); }
    label.fill(l, iv.startFrame, iv.endFrame);
    start[iv.startFrame] = 1;
  }
  return { label, start };
}

/**
 * `mine`'s changes against `base` applied to `theirs`, or null when they overlap another
 * change of `theirs` (or the three are not partitions of the same frames). Frames are
 * half-open and 0-based, as everywhere in the editor.
 */
export function mergePartitions(base: readonly Interval[], mine: readonly Interval[], theirs: readonly Interval[]): Interval[] | null {
  const n = theirs[theirs.length - 1]?.endFrame ?? 0;
  if (n <= 0 || !isPartition(base, n) || !isPartition(mine, n) || !isPartition(theirs, n)) return null;
  const labels = new Map<string, number>();
  const b = frames(base, n, labels), m = frames(mine, n, labels), t = frames(theirs, n, labels);
  const names = [...labels.keys()];
  const out: Interval[] = [];
  let at = 0, current = -1;
  for (let f = 0; f < n; f++) {
    const mChanged = m.label[f] !== b.label[f] || m.start[f] !== b.start[f];
    const tChanged = t.label[f] !== b.label[f] || t.start[f] !== b.start[f];
    if (mChanged && tChanged && (m.label[f] !== t.label[f] || m.start[f] !== t.start[f])) return null;
    const src = mChanged ? m : t;
    const label = src.label[f] ?? 0;
    if (f === 0 || src.start[f]) {
      if (f > 0) out.push({ startFrame: at, endFrame: f, label: names[current] ?? '' });
      at = f;
      current = label;
    } else if (label !== current) {
      return null;
    }
  }
  out.push({ startFrame: at, endFrame: n, label: names[current] ?? '' });
  return isPartition(out, n) ? out : null;
}
