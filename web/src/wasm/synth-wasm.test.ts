// The generator in WASM (the browser's "Generate…") gives the same bytes as the native
// command line `handseg generate` (same seed, same bytes; docs/cli.md).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreError, CoreSynthPlan, loadCoreSync } from './core';

const CLI = new URL('../../../wasm/target/debug/handseg', import.meta.url).pathname;
const haveCli = existsSync(CLI);
if (!haveCli) console.log(`skipped: ${CLI} not built (run cargo test or cargo build first)`);

beforeAll(() => {
  loadCoreSync(readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)));
});

describe('synthetic database in WASM', () => {
  it('plans the paper protocol and refuses bad settings', () => {
    const plan = new CoreSynthPlan({ subjects: 2, setup: 'both', seed: 3 });
    expect(plan.total).toBe(400);
    plan.free();
    expect(() => new CoreSynthPlan({ subjects: 11, setup: 'both', seed: 3 })).toThrow(CoreError);
  });

  it.skipIf(!haveCli)('equals handseg generate byte for byte', () => {
    const out = mkdtempSync(join(tmpdir(), 'handseg-gen-'));
    execFileSync(CLI, ['generate', '--out', out, '--subjects', '1', '--setup', 'uncontrolled', '--seed', '7'], { stdio: 'ignore' });
    const plan = new CoreSynthPlan({ subjects: 1, setup: 'uncontrolled', seed: 7 });
    try {
      for (const k of [0, 1, 37, 74]) {
        for (const f of plan.files(k)) expect(readFileSync(join(out, f.name), 'utf8'), f.name).toBe(f.text);
      }
    } finally {
      plan.free();
    }
  });
});
