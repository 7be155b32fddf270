import { describe, expect, it } from 'vitest';
import { ExpiringText, STATUS_MS } from './expiring';

/** A manual clock: timers run when `advance` passes them. */
function clock() {
  let now = 0, next = 1;
  const timers = new Map<number, { at: number; fn: () => void }>();
  return {
    setTimer: (fn: () => void, ms: number) => { timers.set(next, { at: now + ms, fn }); return next++; },
    clearTimer: (id: number) => { timers.delete(id); },
    advance(ms: number) {
      now += ms;
      for (const [id, t] of [...timers]) if (t.at <= now) { timers.delete(id); t.fn(); }
    },
  };
}

describe('status messages expire', () => {
  it('a finished message goes back to the idle text; progress stays until replaced', () => {
    const c = clock(), shown: string[] = [];
    const s = new ExpiringText({ ...c, show: (t) => shown.push(t) }, 'starting…');
    s.idle('core 0.1.0');
    expect(s.text).toBe('core 0.1.0');
    s.say('reading 3 of 9…', 0);
    c.advance(60_000);
    expect(s.text).toBe('reading 3 of 9…');
    s.say('added 9 trials');
    c.advance(STATUS_MS - 1);
    expect(s.text).toBe('added 9 trials');
    // A newer idle text waits for the message to expire.
    s.idle('core 0.2.0');
    expect(s.text).toBe('added 9 trials');
    c.advance(1);
    expect(s.text).toBe('core 0.2.0');
    // A newer message restarts the time.
    s.say('a', 1000);
    c.advance(900);
    s.say('b', 1000);
    c.advance(900);
    expect(s.text).toBe('b');
    c.advance(100);
    expect(s.text).toBe('core 0.2.0');
    expect(shown.at(-1)).toBe('core 0.2.0');
  });
});
