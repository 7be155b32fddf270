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

import numpy as np

import graspio
import measures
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


def read_results(path):
    """The cached results {key: result} of a results file (one `{"k", "r"}` object a line)."""
    out = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                try:
                    d = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut short by an interrupted run
                out[d['k']] = d['r']
    return out


def append_results(path, new):
    """Appends {key: result} to a results file."""
    if new:
        with open(path, 'a') as f:
            for k, r in new.items():
                f.write(json.dumps({'k': k, 'r': r}, separators=(',', ':')) + '\n')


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
        self.results = read_results(self.path)
        self.calls = 0
        self.cached_hits = 0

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
        append_results(self.path, new)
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


def features_json(handseg, paths, stacked=False):
    """The 15-D points (or 75-D stacked vectors) of each trial, as `handseg features --json`
    prints them (`[{'values': …}]` in the order of `paths`), or (None, the error)."""
    cmd = [handseg, 'features', '--json', *(['--stacked'] if stacked else []), *paths]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip()
    return [json.loads(line) for line in p.stdout.splitlines() if line.strip()], None


class GloveRests:
    """Per trial variant and labelled rest, whether the glove agrees with the label
    (`measures.glove_rest_flags` on the 15-D points of `handseg features --json`). Cached in
    `<cache>/glove-rests.jsonl`, keyed by the binary's hash, GLOVE_VERSION and the variant."""

    GLOVE_VERSION = 1

    def __init__(self, handseg, cache, log=print):
        self.handseg = handseg
        self.sha = sha(file_sha(handseg), str(self.GLOVE_VERSION), str(measures.GLOVE_REST_RADIUS_MM))
        self.path = os.path.join(cache, 'glove-rests.jsonl')
        self.log = log
        self.results = read_results(self.path)

    def flags(self, items):
        """[[0/1 per labelled rest] or None] in the order of `items`."""
        keys = [sha(self.sha, it['key'])[:24] for it in items]
        todo = [(k, it) for k, it in zip(keys, items) if k not in self.results]
        for start in range(0, len(todo), CHUNK):
            chunk = todo[start:start + CHUNK]
            feats, err = features_json(self.handseg, [it['path'] for _, it in chunk])
            if feats is None or len(feats) != len(chunk):
                self.log(f'  handseg features failed on {len(chunk)} trial variants: {(err or "")[:200]}')
                feats = [None] * len(chunk)
            new = {}
            for (k, it), feat in zip(chunk, feats):
                rests = [(a, b) for a, b, lab in it['meta']['annotation'] if lab == '.rest']
                new[k] = None if feat is None else measures.glove_rest_flags(np.asarray(feat['values'], dtype=np.float64), rests)
            append_results(self.path, new)
            self.results.update(new)
        return [self.results[k] for k in keys]


class PeerEvaluator:
    """The Python peers of `bench/peers.py` (ClaSP, KernelCPD) on the same trial variants, in
    this process (its interpreter must have them: `bench/.venv`, made by `npm run bench:peers`).

    Each variant's features come from `handseg features --json [--stacked]` (15-D points or
    75-D stacked vectors, mm). A peer only cuts: every interval between its cuts counts as a
    segment (also for "rests found"). Results are cached like `handseg evaluate`'s, keyed by
    peers.py's and the binary's hashes, the configuration and the variant."""

    def __init__(self, handseg, cache, log=print):
        import importlib.util
        here = os.path.dirname(os.path.abspath(__file__))
        path = os.path.join(here, '..', 'peers.py')
        spec = importlib.util.spec_from_file_location('peers', path)
        self.peers = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(self.peers)
        self.handseg = handseg
        self.sha = sha(file_sha(path), file_sha(handseg))
        self.path = os.path.join(cache, 'peer-results.jsonl')
        self.log = log
        self.results = read_results(self.path)

    @staticmethod
    def available():
        """Whether this interpreter has the peers' packages (claspy, ruptures)."""
        import importlib.util
        return all(importlib.util.find_spec(m) is not None for m in ('claspy', 'ruptures'))

    def evaluate(self, config, items):
        """Like `Evaluator.evaluate`: [{'frames', 'segments' (1-based inclusive), 'cuts'}] or
        [{'error'}], in the order of `items`."""
        dim, run = self.peers.runner_for(config)
        keys = [sha(self.sha, config, it['key'])[:24] for it in items]
        todo = [(k, it) for k, it in zip(keys, items) if k not in self.results]
        for start in range(0, len(todo), CHUNK):
            chunk = todo[start:start + CHUNK]
            new = {}
            feats, err = features_json(self.handseg, [it['path'] for _, it in chunk], dim == 75)
            if feats is None or len(feats) != len(chunk):
                for k, _ in chunk:
                    new[k] = {'error': err or 'features returned another number of trials'}
                continue
            for (k, it), feat in zip(chunk, feats):
                x = np.asarray(feat['values'], dtype=np.float64)
                n = x.shape[0]
                n_ref = len(measures.reference_cuts(it['meta']['annotation'], n))
                try:
                    cuts = sorted({int(c) for c in run(x, n_ref) if 0 < c < n})
                except Exception as e:  # a peer failing on a trial is a result
                    new[k] = {'error': f'{type(e).__name__}: {e}'}
                    continue
                new[k] = {'frames': n, 'cuts': cuts, 'segments': [[a + 1, b] for a, b in measures.partition(cuts, n)]}
            # Kept chunk by chunk: a slow peer's run can be stopped and resumed.
            append_results(self.path, new)
            self.results.update(new)
            self.log(f'    {config}: {min(start + CHUNK, len(todo))} / {len(todo)} new trial variants')
        return [self.results[k] for k in keys]
