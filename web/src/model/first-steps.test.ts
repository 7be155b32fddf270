import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { PAGE_HINTS, tourSteps } from './first-steps';

describe('first steps', () => {
  it('reads the tour from docs/workbench.md', () => {
    const steps = tourSteps(readFileSync(new URL('../../../docs/workbench.md', import.meta.url), 'utf8'));
    expect(steps.length).toBeGreaterThanOrEqual(6);
    expect(steps[0]?.title).toBe('Open a trial.');
    for (const s of steps) {
      expect(s.title).not.toBe('');
      expect(s.text).not.toMatch(/\*\*|`/);
    }
  });

  it('parses numbered items with continuation lines and stops at the next section', () => {
    const md = '# x\n## A tour\n\nintro\n\n1. **One.** a `b`\n   c\n2. plain *d*\n## Next\n3. **No.** no\n';
    expect(tourSteps(md)).toEqual([{ title: 'One.', text: 'a b c' }, { title: '', text: 'plain d' }]);
    expect(tourSteps('# nothing')).toEqual([]);
  });

  it('has a hint for every page', () => {
    for (const id of ['workbench', 'compare', 'evaluate', 'sweep', 'cluster', 'live']) expect(PAGE_HINTS[id]?.length ?? 0).toBeGreaterThan(20);
  });
});
