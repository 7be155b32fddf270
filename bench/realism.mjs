#!/usr/bin/env node
// `npm run bench:realism[:smoke]`: the realism two-sample test
// (bench/realism.py) in the peer harness's venv. Creates bench/.venv from the pinned
// bench/requirements.txt exactly as bench/run.mjs does (same hash stamp, so the two share
// it), then runs `python bench/realism.py` with this script's arguments.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const bench = dirname(fileURLToPath(import.meta.url));
const venv = join(bench, '.venv');
const py = join(venv, 'bin', 'python');
const requirements = join(bench, 'requirements.txt');
const stamp = join(venv, 'requirements.sha256');
const want = createHash('sha256').update(readFileSync(requirements, 'utf8')).digest('hex');
const run = (cmd, args) => {
  const r = spawnSync(cmd, args, { stdio: 'inherit' });
  if (r.status !== 0) process.exit(r.status ?? 1);
};
if (!existsSync(stamp) || readFileSync(stamp, 'utf8').trim() !== want) {
  const python = process.env.PYTHON ?? 'python3';
  console.log(`creating ${venv} with ${python} from bench/requirements.txt (pinned)…`);
  rmSync(venv, { recursive: true, force: true });
  run(python, ['-m', 'venv', venv]);
  run(py, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', '-r', requirements]);
  writeFileSync(stamp, want + '\n');
}
run(py, [join(bench, 'realism.py'), ...process.argv.slice(2)]);
