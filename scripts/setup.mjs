#!/usr/bin/env node
// Installs what handseg needs on a fresh machine, skipping what is already there:
//   - the Rust target wasm32-unknown-unknown (rustup),
//   - wasm-bindgen-cli at exactly the version that wasm/Cargo.lock pins,
//   - the npm packages (npm ci, from package-lock.json),
//   - with --test also Debian's chromium for the end-to-end tests (apt-get).
// Uses only Node built-ins, so it runs before `npm ci`.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const forTests = process.argv.includes('--test');

function log(msg) {
  console.log(`[setup] ${msg}`);
}

function run(cmd, args, opts = {}) {
  log(`$ ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { stdio: 'inherit', cwd: root, ...opts });
  if (r.error) throw new Error(`${cmd} could not start: ${r.error.message}`);
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')} exited with ${r.status}`);
}

function output(cmd, args) {
  try {
    return execFileSync(cmd, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
  } catch {
    return null;
  }
}

/** The wasm-bindgen version pinned in wasm/Cargo.toml (`=0.2.x`). */
export function pinnedWasmBindgen() {
  const toml = readFileSync(join(root, 'wasm', 'Cargo.toml'), 'utf8');
  const m = toml.match(/wasm-bindgen\s*=\s*"=([0-9.]+)"/);
  if (!m) throw new Error('wasm/Cargo.toml does not pin wasm-bindgen exactly ("=0.2.x")');
  return m[1];
}

function ensureRust() {
  if (!output('cargo', ['--version'])) {
    throw new Error('cargo not found: install Rust with rustup (https://rustup.rs) and run again');
  }
  const targets = output('rustup', ['target', 'list', '--installed']) ?? '';
  if (!targets.split('\n').includes('wasm32-unknown-unknown')) {
    run('rustup', ['target', 'add', 'wasm32-unknown-unknown']);
  }
  const want = pinnedWasmBindgen();
  const have = output('wasm-bindgen', ['--version']);
  if (!have || !have.includes(want)) {
    log(`wasm-bindgen-cli ${want} is missing (found: ${have ?? 'none'}); building it (about 7 minutes, once)`);
    run('cargo', ['install', 'wasm-bindgen-cli', '--version', want, '--force']);
  }
}

function ensureNpm() {
  const lock = join(root, 'package-lock.json');
  const stamp = join(root, 'node_modules', '.package-lock.json');
  const fresh = existsSync(stamp) && readFileSync(stamp, 'utf8').length > 0 &&
    existsSync(join(root, 'node_modules', 'vite'));
  if (!fresh || !existsSync(lock)) run('npm', ['ci', '--no-audit', '--no-fund']);
}

function ensureChromium() {
  if (existsSync('/usr/bin/chromium')) return;
  const sudo = process.getuid && process.getuid() === 0 ? [] : ['sudo'];
  const apt = (args) => sudo.length ? run('sudo', ['apt-get', ...args]) : run('apt-get', args);
  apt(['update']);
  apt(['install', '-y', 'chromium']);
}

try {
  ensureRust();
  ensureNpm();
  if (forTests) ensureChromium();
  log('ready');
} catch (e) {
  console.error(`[setup] ${e.message}`);
  process.exit(1);
}
