// A message that goes stale: shown for a while, then back to the idle text (the header's
// status line, docs/workbench.md). The clock is passed in so the rule can be tested.

/** What an expiring message needs: a way to show text and a timer. */
export interface ExpiringDeps {
  show(text: string): void;
  setTimer(fn: () => void, ms: number): number;
  clearTimer(id: number): void;
}

/** How long a finished message ("added 3 trials") stays, ms. */
export const STATUS_MS = 8000;

export class ExpiringText {
  private idleText: string;
  private timer = 0;
  private current: string;

  constructor(private readonly deps: ExpiringDeps, idle: string) {
    this.idleText = idle;
    this.current = idle;
    deps.show(idle);
  }

  /** The text shown now. */
  get text(): string {
    return this.current;
  }

  /** The text shown when no message is (e.g. the core's version); shown now unless a message is. */
  idle(text: string): void {
    this.idleText = text;
    if (!this.timer) this.put(text);
  }

  /** Shows `text` for `ms` (0: until the next message, for progress), then the idle text. */
  say(text: string, ms = STATUS_MS): void {
    if (this.timer) this.deps.clearTimer(this.timer);
    this.timer = 0;
    this.put(text);
    if (ms > 0) this.timer = this.deps.setTimer(() => { this.timer = 0; this.put(this.idleText); }, ms);
  }

  private put(text: string): void {
    this.current = text;
    this.deps.show(text);
  }
}
