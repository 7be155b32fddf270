#!/usr/bin/env node
// `npm run bench:accuracy`: the accuracy suite, bench/accuracy/README.md.
//
//   npm run bench:accuracy                          full run → bench/results/accuracy/
//   npm run bench:accuracy -- --smoke               a few trials of everything, < 2 min
//   npm run bench:accuracy -- --handseg PATH        another binary (default wasm/target/release/handseg,
//                                                   built or brought up to date by cargo)
//   npm run bench:accuracy -- --lopo --candidates bench/accuracy/candidates.json
//                                                   leave-one-person-out preset selection
//
// Every other option goes to bench/accuracy/accuracy.py (--help lists them). This wrapper only
// finds the binary and the Python environment: bench/.venv when the peer harness made it (its
// pinned numpy is all the suite needs), otherwise bench/accuracy/.venv from the pinned
// bench/accuracy/requirements.txt (numpy only), rebuilt when that file changes, as run.mjs does.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { argv, opt } from '../scripts/cli-args.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const bench = join(root, 'bench');

function sh(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { cwd: root, stdio: 'inherit', ...opts });
  if (r.status !== 0) throw new Error(`${cmd} ${args.slice(0, 6).join(' ')}… exited with ${r.status ?? r.error}`);
}

// --- handseg ---------------------------------------------------------------------------
let handseg = opt('--handseg', null);
if (handseg) handseg = resolve(handseg);
else {
  // Always through cargo (a no-op when the binary is current), so a stale binary is never scored.
  handseg = join(root, 'wasm', 'target', 'release', 'handseg');
  console.log('building handseg (release)…');
  sh('cargo', ['build', '--release', '--quiet', '--features', 'tools', '--bin', 'handseg', '--manifest-path', join(root, 'wasm', 'Cargo.toml')]);
}
if (!existsSync(handseg)) throw new Error(`${handseg} not found`);

// --- Python ------------------------------------------------------------------------------
const stamped = (venv, reqFile) => {
  const stamp = join(venv, 'requirements.sha256');
  const want = createHash('sha256').update(readFileSync(reqFile, 'utf8')).digest('hex');
  return { stamp, want, ok: existsSync(stamp) && readFileSync(stamp, 'utf8').trim() === want };
};
let py;
const peers = stamped(join(bench, '.venv'), join(bench, 'requirements.txt'));
if (peers.ok) py = join(bench, '.venv', 'bin', 'python');
else {
  const venv = join(bench, 'accuracy', '.venv');
  const req = join(bench, 'accuracy', 'requirements.txt');
  const s = stamped(venv, req);
  if (!s.ok) {
    const python = process.env.PYTHON ?? 'python3';
    console.log(`creating ${venv} with ${python} from bench/accuracy/requirements.txt (pinned numpy)…`);
    rmSync(venv, { recursive: true, force: true });
    sh(python, ['-m', 'venv', venv]);
    sh(join(venv, 'bin', 'python'), ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', '-r', req]);
    writeFileSync(s.stamp, s.want + '\n');
  }
  py = join(venv, 'bin', 'python');
}

// --- run ----------------------------------------------------------------------------------
const rest = [];
for (let k = 0; k < argv.length; k++) {
  if (argv[k] === '--handseg') k++;
  else rest.push(argv[k]);
}
const r = spawnSync(py, [join(bench, 'accuracy', 'accuracy.py'), '--handseg', handseg, ...rest], { cwd: root, stdio: 'inherit' });
process.exit(r.status ?? 1);
