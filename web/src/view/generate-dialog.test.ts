import { describe, expect, it } from 'vitest';
import { plannedTrials, readConfig } from './generate-dialog';

describe('generate dialog', () => {
  it('reads a valid configuration', () => {
    expect(readConfig('2', 'both', '7')).toEqual({ subjects: 2, setup: 'both', seed: 7 });
  });
  it('names what is wrong', () => {
    expect(readConfig('0', 'both', '1')).toMatch(/^people: 0 /);
    expect(readConfig('2.5', 'both', '1')).toMatch(/^people/);
    expect(readConfig('', 'both', '1')).toMatch(/\(empty\)/);
    expect(readConfig('3', 'sideways', '1')).toMatch(/^set-up/);
    expect(readConfig('3', 'controlled', '-1')).toMatch(/^seed/);
  });
  it('plans the paper protocol sizes (25×5 controlled, 15×5 uncontrolled per person)', () => {
    expect(plannedTrials({ subjects: 10, setup: 'both', seed: 1 })).toBe(2000);
    expect(plannedTrials({ subjects: 1, setup: 'controlled', seed: 1 })).toBe(125);
    expect(plannedTrials({ subjects: 3, setup: 'uncontrolled', seed: 1 })).toBe(225);
  });
});
