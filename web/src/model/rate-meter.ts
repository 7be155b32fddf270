// The Live page's measured rate: frames received per second over a sliding window of
// (receive time, frames so far) samples (docs/gloves.md §4). The window's first and last
// samples bound it, so a sample rate is measured over whole seconds of the stream, not over
// the last few snapshots (whose arrival times jitter by a timer tick).

/** Frames per second over the last `windowMs` of the stream. */
export class RateMeter {
  private samples: { t: number; n: number }[] = [];
  private last = 0;

  /** `windowMs`: span the rate is measured over; `minSpanMs`: a shorter span reports nothing yet. */
  constructor(private readonly windowMs = 2000, private readonly minSpanMs = 500) {}

  /** Adds a sample (ms, frames received so far) and returns the rate (Hz; 0 until `minSpanMs` of samples). */
  add(tMs: number, frames: number): number {
    const s = this.samples;
    const prev = s[s.length - 1];
    // A new stream (fewer frames than before) or time running backwards starts afresh.
    if (prev && (frames < prev.n || tMs < prev.t)) s.length = 0;
    s.push({ t: tMs, n: frames });
    // Keep the newest sample at least `windowMs` old as the window's start.
    while (s.length > 2 && tMs - (s[1]?.t ?? tMs) >= this.windowMs) s.shift();
    const first = s[0];
    if (first && tMs - first.t >= this.minSpanMs) this.last = ((frames - first.n) * 1000) / (tMs - first.t);
    return this.last;
  }

  /** The last rate measured (Hz), 0 before any. */
  get hz(): number {
    return this.last;
  }

  /** Forgets the stream (a new session). */
  reset(): void {
    this.samples = [];
    this.last = 0;
  }
}
