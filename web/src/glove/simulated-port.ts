// The simulated glove as a serial port (docs/gloves.md): it holds the bytes a glove would
// send for a library trial (encoded by the core, `GloveBytes`) and, once it receives the
// protocol's start command (at once for protocols without one), sends them record by record
// when each record's time stamp in the trial falls due, in the chunks a timer tick gathers —
// so the live path is exactly the one a real port takes, and a recording replays at the rate
// it was recorded at, gaps included (a GraspDB14 trial steps mostly 15–16 ms with dropped
// samples between: its median step says 62.5–66.7 Hz, its time line 60 Hz). The stop command
// pauses it; the end of the trial ends the stream.
import type { SerialOptionsLike, SerialPortLike } from './serial';

/** What the simulated port sends. */
export interface SimulatedStream {
  /** The whole byte stream. */
  bytes: Uint8Array;
  /** End offset (exclusive) of every record in `bytes`. */
  recordEnds: Uint32Array;
  /** Records per second: the pace when `timesS` is absent. */
  rateHz: number;
  /** Time stamp of every record, seconds since the first (the trial's own clock); absent: `k / rateHz`. */
  timesS?: Float64Array;
  /** Bytes that start streaming (empty: streams at once). */
  start: Uint8Array;
  /** Bytes that stop streaming. */
  stop: Uint8Array;
}

/** True when `needle` occurs in `hay`. */
function contains(hay: Uint8Array, needle: Uint8Array): boolean {
  if (needle.length === 0) return false;
  outer: for (let i = 0; i + needle.length <= hay.length; i++) {
    for (let k = 0; k < needle.length; k++) if (hay[i + k] !== needle[k]) continue outer;
    return true;
  }
  return false;
}

export class SimulatedPort implements SerialPortLike {
  readable: ReadableStream<Uint8Array> | null = null;
  writable: WritableStream<Uint8Array> | null = null;
  private controller: ReadableStreamDefaultController<Uint8Array> | null = null;
  private timer: ReturnType<typeof setInterval> | null = null;
  private sent = 0;
  private streaming = false;
  private t0 = 0;
  private sentAtStart = 0;

  /** `speed`: 1 sends at the trial's rate, 2 twice as fast. */
  constructor(private readonly stream: SimulatedStream, private readonly speed = 1, private readonly now: () => number = () => performance.now()) {}

  /** Records sent so far. */
  get recordsSent(): number {
    return this.sent;
  }

  async open(_options: SerialOptionsLike): Promise<void> {
    this.readable = new ReadableStream<Uint8Array>({
      start: (c) => { this.controller = c; },
      cancel: () => this.halt(),
    });
    this.writable = new WritableStream<Uint8Array>({
      write: (chunk) => {
        if (contains(chunk, this.stream.stop)) this.pause();
        else if (contains(chunk, this.stream.start)) this.resume();
      },
    });
    if (this.stream.start.length === 0) this.resume();
  }

  async close(): Promise<void> {
    this.halt();
    try { this.controller?.close(); } catch { /* already closed */ }
    this.readable = null;
    this.writable = null;
  }

  private resume(): void {
    if (this.streaming) return;
    this.streaming = true;
    this.t0 = this.now();
    this.sentAtStart = this.sent;
    this.timer = setInterval(() => this.tick(), 15);
  }

  private pause(): void {
    this.streaming = false;
    if (this.timer !== null) clearInterval(this.timer);
    this.timer = null;
  }

  private halt(): void {
    this.pause();
    this.controller = null;
  }

  /** Records due `elapsedS` seconds (at `speed`) after the stream (re)started with record `from` next. */
  private dueAfter(from: number, elapsedS: number): number {
    const n = this.stream.recordEnds.length;
    const times = this.stream.timesS;
    if (!times || times.length !== n) return Math.min(n, from + Math.floor(elapsedS * this.stream.rateHz * this.speed));
    // Record k is due once times[k] − times[from] ≤ elapsed · speed; the first is due at once.
    const limit = (times[from] ?? 0) + elapsedS * this.speed;
    let lo = from, hi = n; // first record after the limit, by bisection (times never decrease)
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if ((times[mid] ?? Infinity) <= limit) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

  private tick(): void {
    const ends = this.stream.recordEnds;
    const due = this.dueAfter(this.sentAtStart, (this.now() - this.t0) / 1000);
    if (due > this.sent && this.controller) {
      const from = this.sent === 0 ? 0 : ends[this.sent - 1] ?? 0;
      const to = ends[due - 1] ?? from;
      this.controller.enqueue(this.stream.bytes.slice(from, to));
      this.sent = due;
    }
    if (this.sent >= ends.length) {
      this.pause();
      try { this.controller?.close(); } catch { /* closed */ }
      this.controller = null;
    }
  }
}
