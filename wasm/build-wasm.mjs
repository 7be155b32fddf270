#!/usr/bin/env node
// Builds the core for the browser: cargo (wasm32, release) → version check → wasm-bindgen
// --target web into web/src/wasm/pkg (generated, gitignored). Skips work when the output is
// newer than every source file and was built with the same profile.
// HANDSEG_WASM_FAST=1 builds the `wasm-fast` profile (no LTO, parallel codegen: about 4×
// quicker to build, somewhat slower to run) for iterating on the front end; tests, benches
// and `npm start` use the release profile unless it is set.
// Features: `tools` (the benchmark exports, api/bench.rs, used by scripts/bench*.mjs) and
// `debug-hooks` (`debug_exhaust_memory`, called by the end-to-end tests through
// web/src/wasm/core.ts) are always on here: there is one browser build, and the front end
// imports both. The library's default build (native `cargo build`) has neither.
// cargo runs in wasm/, so wasm/.cargo/config.toml applies: WebAssembly SIMD (simd128) on
// (same results bit for bit; see that file).
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const crate = dirname(fileURLToPath(import.meta.url));
const root = join(crate, '..');
const outDir = join(root, 'web', 'src', 'wasm', 'pkg');
const profile = process.env.HANDSEG_WASM_FAST === '1' ? 'wasm-fast' : 'release';
const wasmOut = join(crate, 'target', 'wasm32-unknown-unknown', profile, 'handseg.wasm');
const features = 'tools,debug-hooks';
const stamp = join(outDir, '.profile');

function newest(dir) {
  let t = 0;
  for (const e of readdirSync(dir, { withFileTypes: true })) {
    const p = join(dir, e.name);
    t = Math.max(t, e.isDirectory() ? newest(p) : statSync(p).mtimeMs);
  }
  return t;
}

function run(cmd, args) {
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: crate });
  if (r.status !== 0) {
    console.error(`[build-wasm] ${cmd} ${args.join(' ')} failed`);
    process.exit(1);
  }
}

const glue = join(outDir, 'handseg_bg.wasm');
const config = join(crate, '.cargo', 'config.toml');
const sources = Math.max(newest(join(crate, 'src')), statSync(join(crate, 'Cargo.toml')).mtimeMs,
  statSync(join(crate, 'Cargo.lock')).mtimeMs, existsSync(config) ? statSync(config).mtimeMs : 0);
const sameProfile = existsSync(stamp) && readFileSync(stamp, 'utf8').trim() === profile;
if (existsSync(glue) && sameProfile && statSync(glue).mtimeMs > sources && !process.argv.includes('--force')) {
  console.log(`[build-wasm] up to date (${profile})`);
  process.exit(0);
}

run('cargo', ['build', '--lib', '--profile', profile, '--target', 'wasm32-unknown-unknown', '--features', features]);

const lock = execFileSync('cargo', ['metadata', '--format-version', '1', '--locked'],
  { cwd: crate, encoding: 'utf8', maxBuffer: 64 << 20 });
const pinned = JSON.parse(lock).packages.find((p) => p.name === 'wasm-bindgen')?.version;
const cli = execFileSync('wasm-bindgen', ['--version'], { encoding: 'utf8' }).trim();
if (!pinned || !cli.endsWith(pinned)) {
  console.error(`[build-wasm] wasm-bindgen crate ${pinned} but CLI "${cli}": run \`npm run setup\``);
  process.exit(1);
}
run('wasm-bindgen', ['--target', 'web', '--out-dir', outDir, '--out-name', 'handseg', wasmOut]);
writeFileSync(stamp, `${profile}\n`);
console.log(`[build-wasm] ${(statSync(glue).size / 1024).toFixed(0)} KiB (${profile}) → ${outDir}`);
