"""Materialising perturbed trials and running `handseg evaluate --json` on them, both cached.

Perturbed trials: `<cache>/trials/<key>/<trial name>` (+ `_annot.txt`, `meta.json`), the key a
hash of the source trial's content, the perturbation kind, variant, seed and
`perturb.VERSION`: made once, reused by every later run.

Results: `<cache>/results.jsonl`, one line per (handseg binary, CLI options, perturbed trial)
hash with evaluate's per-trial object (segments, cuts, its §6.2 numbers) or an error.
"""
import hashlib
import json
import os
import subprocess
import zlib

import graspio
import perturb

CHUNK = 250


def sha(*parts):
    h = hashlib.sha256()
    for p in parts:
        h.update(p if isinstance(p, bytes) else str(p).encode())
        h.update(b'\0')
    return h.hexdigest()


def file_sha(path):
    with open(path, 'rb') as f:
        return hashlib.sha256(f.read()).hexdigest()


def source_sha(src):
    if src.path:
        annot = src.path[:-4] + '_annot.txt'
        return sha(file_sha(src.path), file_sha(annot) if os.path.exists(annot) else '')
    t = src.built
    return sha(t.angles.tobytes(), t.time_s.tobytes(), repr(t.annotation), t.start.isoformat())


def seed_of(name):
    return zlib.crc32(name.encode()) & 0x7FFFFFFF


class Materialiser:
    def __init__(self, cache):
        self.root = os.path.join(cache, 'trials')
        os.makedirs(self.root, exist_ok=True)
        self._src_sha = {}
        self._loaded = {}

    def get(self, src, kind, variant):
        """{'key', 'path', 'meta'} of the perturbed trial (made if missing)."""
        ident = (src.set, src.trial, src.path)
        if ident not in self._src_sha:
            self._src_sha[ident] = source_sha(src)
        key = sha(self._src_sha[ident], kind, variant, seed_of(src.trial), perturb.VERSION)[:20]
        folder = os.path.join(self.root, key)
        meta_path = os.path.join(folder, 'meta.json')
        if os.path.exists(meta_path):
            with open(meta_path) as f:
                meta = json.load(f)
            return {'key': key, 'path': os.path.join(folder, meta['file']), 'meta': meta}
        if ident not in self._loaded:
            self._loaded = {ident: src.load()}  # keep one source in memory
        tr = self._loaded[ident]
        out, info = perturb.apply(tr, kind, seed_of(src.trial), variant)
        rate = float(kind[5:]) if kind.startswith('rate-') else tr.rate_hz()
        os.makedirs(folder, exist_ok=True)
        graspio.write(out, folder, src.trial)
        meta = {'set': src.set, 'trial': src.trial, 'person': src.person, 'kind': kind, 'variant': variant,
                'file': src.trial, 'frames': out.n, 'rate_hz': rate, 'info': info,
                'annotation': [list(x) for x in out.annotation]}
        tmp = meta_path + '.tmp'
        with open(tmp, 'w') as f:
            json.dump(meta, f)
        os.replace(tmp, meta_path)
        return {'key': key, 'path': os.path.join(folder, src.trial), 'meta': meta}


class Evaluator:
    def __init__(self, handseg, cache, log=print):
        self.handseg = handseg
        self.bin_sha = file_sha(handseg)
        self.path = os.path.join(cache, 'results.jsonl')
        self.log = log
        self.results = {}
        self.calls = 0
        self.cached_hits = 0
        if os.path.exists(self.path):
            with open(self.path) as f:
                for line in f:
                    try:
                        d = json.loads(line)
                    except json.JSONDecodeError:
                        continue  # a line cut short by an interrupted run
                    self.results[d['k']] = d['r']

    def key(self, args, trial_key):
        return sha(self.bin_sha, json.dumps(args), trial_key)[:24]

    def _run(self, args, paths):
        cmd = [self.handseg, 'evaluate', '--json', *args, *paths]
        self.calls += 1
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            return None, p.stderr.strip()
        return json.loads(p.stdout)['trials'], None

    def evaluate(self, args, items):
        """items: [{'key', 'path'}]; returns [result dict] in order (cached when possible)."""
        keys = [self.key(args, it['key']) for it in items]
        todo = [(k, it) for k, it in zip(keys, items) if k not in self.results]
        self.cached_hits += len(items) - len(todo)
        new = {}
        for start in range(0, len(todo), CHUNK):
            chunk = todo[start:start + CHUNK]
            self._eval_chunk(args, chunk, new)
        if new:
            with open(self.path, 'a') as f:
                for k, r in new.items():
                    f.write(json.dumps({'k': k, 'r': r}, separators=(',', ':')) + '\n')
            self.results.update(new)
        return [self.results[k] for k in keys]

    def _eval_chunk(self, args, chunk, new):
        trials, err = self._run(args, [it['path'] for _, it in chunk])
        if trials is not None and len(trials) == len(chunk):
            for (k, _), t in zip(chunk, trials):
                new[k] = t
            return
        if len(chunk) == 1:
            new[chunk[0][0]] = {'error': err or 'evaluate returned no trial'}
            self.log(f'  handseg evaluate {" ".join(args)} failed on {chunk[0][1]["path"]}: {err}')
            return
        half = len(chunk) // 2
        self._eval_chunk(args, chunk[:half], new)
        self._eval_chunk(args, chunk[half:], new)
