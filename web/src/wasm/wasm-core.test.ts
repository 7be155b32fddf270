import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { initSync, version } from './pkg/handseg.js';

describe('wasm core', () => {
  it('loads under Node and reports the crate version', () => {
    initSync({ module: readFileSync(new URL('./pkg/handseg_bg.wasm', import.meta.url)) });
    const cargo = readFileSync(new URL('../../../wasm/Cargo.toml', import.meta.url), 'utf8');
    expect(version()).toBe(/version = "([^"]+)"/.exec(cargo)?.[1]);
  });
});
