// The five phases of a grasp (rest, reaching, grasp, retraction, rest) and their colours.
import { colours, swatchOf, type Swatch } from './palette';
import type { Interval } from './trial';

/** Phase classes an annotation label maps to. */
export type Phase = 'rest' | 'reaching' | 'grasp' | 'retraction' | 'other';

/** The colour of `phase` in the current palette, with the text colour that reads on it. */
export function phaseColour(phase: Phase): Swatch {
  return swatchOf(colours().phases[phase]);
}

/**
 * The phase of a GraspDB14 label: `.rest`, `reach-…`, `.grasp`, `retract-…`; labels
 * starting with `.` are segments, the others transitions (docs/formats.md).
 */
export function phaseOf(label: string): Phase {
  const l = label.toLowerCase().replace(/^\./, '');
  if (l.startsWith('rest')) return 'rest';
  if (l.startsWith('reach')) return 'reaching';
  if (l.startsWith('grasp') || l.startsWith('hold')) return 'grasp';
  if (l.startsWith('retract') || l.startsWith('release')) return 'retraction';
  return 'other';
}

/** The interval containing `frame`, or null (intervals half-open, any order). */
export function intervalAt(intervals: readonly Interval[], frame: number): Interval | null {
  for (const iv of intervals) if (frame >= iv.startFrame && frame < iv.endFrame) return iv;
  return null;
}

/** A label without the segment dot, for display: `.grasp` → `grasp`. */
export function displayLabel(label: string): string {
  return label.replace(/^\./, '');
}

/**
 * The label each number key 1–5 sets on a trial (paper §6.2's five phases): for each key,
 * the label of that phase the trial's own annotations use most (`labels`, e.g. the
 * GraspDB14 reference's `reach-overopen-closing`), else the default of `defaults`.
 */
export function keyLabels(labels: readonly string[], defaults: readonly string[]): string[] {
  const counts = new Map<string, number>();
  for (const l of labels) counts.set(l, (counts.get(l) ?? 0) + 1);
  return defaults.map((d) => {
    const phase = phaseOf(d);
    let best = d, n = 0;
    if (phase !== 'other') for (const [l, c] of counts) if (phaseOf(l) === phase && c > n) { best = l; n = c; }
    return best;
  });
}
