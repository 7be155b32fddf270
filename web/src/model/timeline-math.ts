// Pure arithmetic of the timeline: frames ↔ pixels ↔ seconds, stepping, playback speed.
// Frames are 0-based inside; the UI shows them 1-based, as the GraspDB14 annotation files do.

/** Playback speeds the −/+ keys and the speed menu step through (1 = real time). */
export const SPEEDS: readonly number[] = [0.1, 0.25, 0.5, 0.75, 1, 1.5, 2, 4];

/** Clamps `frame` into `[0, nFrames − 1]` (0 for an empty trial) and rounds it. */
export function clampFrame(frame: number, nFrames: number): number {
  if (nFrames <= 0 || !Number.isFinite(frame)) return 0;
  return Math.min(nFrames - 1, Math.max(0, Math.round(frame)));
}

/** The frame under pixel `x` of a track `width` px wide showing all `nFrames` frames. */
export function frameAtX(x: number, width: number, nFrames: number): number {
  if (width <= 0) return 0;
  return clampFrame(Math.floor((x / width) * nFrames), nFrames);
}

/** The pixel of the centre of `frame` on a track `width` px wide. */
export function xOfFrame(frame: number, width: number, nFrames: number): number {
  return nFrames <= 0 ? 0 : ((frame + 0.5) / nFrames) * width;
}

/** The pixel of the left edge of `frame` (frame `nFrames` gives `width`). */
export function xOfFrameEdge(frame: number, width: number, nFrames: number): number {
  return nFrames <= 0 ? 0 : (frame / nFrames) * width;
}

/**
 * The last frame whose timestamp is at most `t` seconds (`timeS` ascending, seconds since
 * the first frame); 0 before the first.
 */
export function frameAtTime(timeS: ArrayLike<number>, t: number): number {
  let lo = 0, hi = timeS.length - 1;
  if (hi < 0 || !(t >= (timeS[0] ?? 0))) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if ((timeS[mid] ?? Infinity) <= t) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/**
 * The pixel of time `t` (seconds since the first frame) on a track `width` px wide: the
 * centre of the frame shown at `t`, moved on in proportion towards the next frame's centre,
 * so the ruler and the playhead agree even where samples were dropped.
 */
export function xOfTime(timeS: ArrayLike<number>, t: number, width: number): number {
  const n = timeS.length;
  if (n === 0) return 0;
  const f = frameAtTime(timeS, t);
  const t0 = timeS[f] ?? 0, t1 = timeS[f + 1];
  const frac = t1 !== undefined && t1 > t0 ? Math.min(1, Math.max(0, (t - t0) / (t1 - t0))) : 0;
  return xOfFrame(f + frac, width, n);
}

/** The next speed of {@link SPEEDS} in direction `dir` (−1 slower, +1 faster, 0 = 1×). */
export function nextSpeed(speed: number, dir: -1 | 0 | 1): number {
  if (dir === 0) return 1;
  if (dir > 0) return SPEEDS.find((s) => s > speed + 1e-9) ?? SPEEDS[SPEEDS.length - 1] ?? 1;
  return [...SPEEDS].reverse().find((s) => s < speed - 1e-9) ?? SPEEDS[0] ?? 1;
}

/** `1.5×`, `0.25×`. */
export function formatSpeed(speed: number): string {
  return `${Number(speed.toFixed(2))}×`;
}

/** Seconds with two decimals: `2.05 s`. */
export function formatSeconds(t: number): string {
  return `${t.toFixed(2)} s`;
}

/** The slider's spoken value, e.g. `frame 123, 2.05 s, grasp` (frame shown 1-based). */
export function playheadValueText(frame: number, timeS: number, label: string | null): string {
  return `frame ${frame + 1}, ${formatSeconds(timeS)}${label ? `, ${label}` : ''}`;
}

/**
 * Tick positions for a time ruler: multiples of a 1–2–5 step (seconds) so that ticks are
 * at least `minPx` apart on a track `width` px wide spanning `durationS`.
 */
export function timeTicks(durationS: number, width: number, minPx = 60): number[] {
  if (!(durationS > 0) || width <= 0) return [0];
  const minStep = (durationS * minPx) / width;
  const pow = 10 ** Math.floor(Math.log10(minStep));
  const step = [1, 2, 5, 10].map((m) => m * pow).find((s) => s >= minStep) ?? 10 * pow;
  const ticks: number[] = [];
  for (let i = 0; i * step <= durationS + 1e-9; i++) ticks.push(Number((i * step).toFixed(6)));
  return ticks;
}
