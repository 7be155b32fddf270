#!/usr/bin/env python3
"""The accuracy suite: handseg's methods on real and generated data, unperturbed
and perturbed, scored per trial; one table per data set × perturbation. See
bench/accuracy/README.md. Run through `npm run bench:accuracy` (bench/accuracy.mjs makes
the venv and finds the binary) or directly:

    python bench/accuracy/accuracy.py --handseg PATH [--smoke] [--out DIR] [--cache DIR]
        [--candidates FILE.json] [--sets a,b] [--kinds a,b] [--lopo] [--all-seq]
"""
import argparse
import gzip
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import data  # noqa: E402
import measures  # noqa: E402
import perturb  # noqa: E402
import runner  # noqa: E402
import transports  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, '..', '..'))
FORMAT = 'handseg-accuracy/1'
METHODS = ['paper', 'paper-nr', 'handseg', 'speed', 'voegele']
# The peer scored beside them where installed (bench/peers.py; docs/baselines.md): KernelCPD
# with the peer comparison's tuned penalty. ClaSP (`--peers kcpd-pen1-15d,clasp-euclid-K-w10`)
# is opt-in: on the long NinaPro sequences it takes far longer than the rest of the suite.
PEERS = ['kcpd-pen1-15d']
SETS = ['graspdb14', 'ninapro-trials', 'ninapro-seq', 'ninapro-concat', 'generated']

# Variants per source trial and perturbation (kinds not listed: 1; `none` and `rate-*` are
# deterministic: always 1). With 1 variant, the variant number is the source's index, so
# crop-edge's first / last / both and the random draws differ from trial to trial.
FULL = {
    'variants': {
        'graspdb14': {'timewarp': 60, 'warp-smooth': 60, 'crop-edge': 30, 'drift': 20, 'drop': 20},
        'ninapro-trials': {'timewarp': 3, 'warp-smooth': 3, 'crop-edge': 3, 'drift': 2, 'drop': 2},
        'ninapro-seq': {'crop-edge': 3},
        'ninapro-concat': {'timewarp': 3, 'warp-smooth': 3, 'crop-edge': 3, 'drift': 2, 'drop': 2},
        'generated': {},
    },
    'generated': {'seeds': [11, 12, 13], 'subjects': 3, 'setup': 'both', 'every': 5, 'per_person': None},
    'ninapro_trials_limit': None,
    'ninapro_seq': {'pairs': None, 'reps': None},
    'ninapro_concat_limit': None,
    'crop_sweep_s': [0.25, 0.3, 0.35, 0.4],
}
SMOKE = {
    'variants': {
        'graspdb14': {'timewarp': 3, 'warp-smooth': 3, 'crop-edge': 3, 'drift': 2, 'drop': 2},
        'ninapro-trials': {},
        'ninapro-seq': {},
        'ninapro-concat': {},
        'generated': {},
    },
    'generated': {'seeds': [11], 'subjects': 1, 'setup': 'both', 'every': 25, 'per_person': 6},
    'ninapro_trials_limit': 4,
    'ninapro_seq': {'pairs': [(1, 1)], 'reps': 3},
    'ninapro_concat_limit': 1,
    'crop_sweep_s': [0.3, 0.4],
}

T0 = time.time()


def log(*a):
    print(f'[{time.time() - T0:6.1f} s]', *a, flush=True)


# --- candidates ------------------------------------------------------------------------

def option_args(options):
    """{'method': 'handseg', 'offsets': '-6,-1,0,1,6'} → ['--method', 'handseg', '--offsets', …]."""
    out = []
    for k, v in options.items():
        out += [f'--{k}', str(v)]
    return out


def load_candidates(path):
    """A JSON list of {"name", "args": [...]} or {"name", "options": {...}} (see README)."""
    with open(path) as f:
        raw = json.load(f)
    if isinstance(raw, dict):
        raw = raw.get('candidates', [])
    out = []
    for c in raw:
        args = list(c.get('args') or option_args(c.get('options', {})))
        out.append({'name': c['name'], 'args': args, 'note': c.get('note', '')})
    names = [c['name'] for c in out]
    if len(set(names)) != len(names):
        raise SystemExit(f'{path}: candidate names must be unique')
    return out


def default_candidates():
    return [{'name': m, 'args': ['--method', m], 'note': 'the preset as it is'} for m in METHODS]


# --- data ---------------------------------------------------------------------------------

def generated_sources(handseg, cache, g, bin_sha):
    out = []
    for seed in g['seeds']:
        folder = os.path.join(cache, 'generated', f'seed{seed}-p{g["subjects"]}-{g["setup"]}-{bin_sha[:12]}')
        if not os.path.exists(os.path.join(folder, '.done')):
            os.makedirs(folder, exist_ok=True)
            subprocess.run([handseg, 'generate', '--out', folder, '--subjects', str(g['subjects']), '--setup', g['setup'],
                            '--seed', str(seed)], check=True, capture_output=True)
            open(os.path.join(folder, '.done'), 'w').close()
        out += data.generated(folder, seed, every=g['every'], per_person=g['per_person'])
    return out


def build_sources(plan, sets, handseg, cache, bin_sha):
    src = {}
    if 'graspdb14' in sets:
        src['graspdb14'] = data.graspdb14()
        if not src['graspdb14']:
            log('the real annotated GraspDB14 trial is absent: set graspdb14 skipped')
    if 'ninapro-trials' in sets:
        src['ninapro-trials'] = data.ninapro_trials(plan['ninapro_trials_limit'])
    if 'ninapro-seq' in sets:
        src['ninapro-seq'] = data.ninapro_seq(plan['ninapro_seq']['pairs'], plan['ninapro_seq']['reps'])
    if 'ninapro-concat' in sets:
        src['ninapro-concat'] = data.ninapro_concat(plan['ninapro_concat_limit'])
    if 'generated' in sets:
        src['generated'] = generated_sources(handseg, cache, plan['generated'], bin_sha)
    return {k: v for k, v in src.items() if v}


def variants_for(plan, set_name, kind, index):
    if kind == 'none' or kind.startswith('rate-') or kind.startswith('crop-first-'):
        return [0]
    count = plan['variants'].get(set_name, {}).get(kind, 1)
    return [index] if count == 1 else list(range(count))


def materialise(plan, sources, kinds, mat):
    items = []
    for set_name, srcs in sources.items():
        n0 = len(items)
        for i, src in enumerate(srcs):
            for kind in kinds:
                for v in variants_for(plan, set_name, kind, i):
                    it = mat.get(src, kind, v)
                    items.append({'set': set_name, 'trial': src.trial, 'person': src.person, 'kind': kind, 'variant': v, **it})
        log(f'  {set_name}: {len(srcs)} trials → {len(items) - n0} trial variants')
    return items


# --- scoring ------------------------------------------------------------------------------

def score_items(items, candidates, ev, checks, peer_ev=None, glove=None):
    """[{…item, method, measures…}] for every candidate × item; `glove`: per item, whether the
    glove agrees with each labelled rest (`runner.GloveRests`), or None."""
    rows = []
    glove = glove or [None] * len(items)
    for c in candidates:
        t = time.time()
        peer = 'peer' in c
        results = peer_ev.evaluate(c['peer'], items) if peer else ev.evaluate(c['args'], items)
        for it, r, gl in zip(items, results, glove):
            meta = it['meta']
            row = {'set': it['set'], 'trial': it['trial'], 'person': it['person'], 'kind': it['kind'],
                   'variant': it['variant'], 'method': c['name']}
            if 'error' in r:
                row['error'] = r['error']
                rows.append(row)
                continue
            ann = [tuple(x) for x in meta['annotation']]
            m = measures.trial_measures(ann, r['frames'], r['segments'], r['cuts'], meta['rate_hz'], gl)
            m['score'] = measures.selection_score(m, it['set'])
            row.update(m)
            if it['kind'] == 'none' or it['kind'].startswith('rate-'):
                # the cut times, for the rate-invariance check: a cut p lies between frames p−1
                # and p, at the midpoint of their times (p − 0.5) / rate, as the Rust tests time
                # it (p / rate would put a 30 Hz cut 8 ms later than the same cut at 60 Hz)
                row['cut_s'] = [(c - 0.5) / meta['rate_hz'] for c in r['cuts']]
            if it['kind'] != 'none':
                row['info'] = meta.get('info')
            rows.append(row)
            if peer:
                continue
            # the check: our §6.2 numbers against handseg evaluate's own
            d = max(abs(m['overlap_union'] - r['overlap_union']), abs(m['cut_loc_frames'] - r['cut_localisation']),
                    abs(m['cuts'] - r['number_of_cuts']))
            key = 'unperturbed' if it['kind'] == 'none' else 'perturbed'
            checks[key]['rows'] += 1
            checks[key]['max_abs_diff'] = max(checks[key]['max_abs_diff'], d)
            if r['frames'] != meta['frames']:
                checks['frame_count_mismatch'] += 1
        log(f'  {c["name"]:<28} {len(items)} trial variants, {time.time() - t:.1f} s')
    return rows


SIX2 = ['overlap_union', 'cut_loc_frames', 'cut_loc_ms', 'cut_loc_matched_frames', 'cuts', 'ref_cuts', 'cuts_abs_err']
REST = ['rests', 'rests_found', 'rests_glove_n', 'rests_glove_found_n', 'rest_bound_within_0.3s', 'rest_bound_within_0.4s', 'rest_bound_within_0.5s', 'rest_best_iou',
        'rest_bound_err_s', 'edge_rests_found', 'edge_rest_best_iou', 'inner_rests_found', 'score']


def summaries(rows, group=('set', 'kind', 'method')):
    by = {}
    for r in rows:
        by.setdefault(tuple(r[g] for g in group), []).append(r)
    out = {}
    for key, rs in by.items():
        ok = [r for r in rs if 'error' not in r]
        s = measures.summarise(ok, SIX2 + REST)
        s['failed'] = len(rs) - len(ok)
        out[key] = s
    return out


# --- tables -------------------------------------------------------------------------------

def f(v, digits):
    return '–' if v is None else f'{v:.{digits}f}'


def cell(s, key, digits, scale=1.0):
    m = s.get(key)
    if not m:
        return '–', '–'
    return f(m['mean'] * scale, digits), f(m['worst_decile'] * scale, digits)


def table(set_name, kind, summ, methods):
    lines = []
    first = summ.get((set_name, kind, methods[0]))
    if not first:
        return ''
    ref = first.get('ref_cuts', {}).get('mean')
    lines.append(f'### {set_name} × {kind} ({first["trials"]} trial variants; reference cuts {f(ref, 2)})')
    lines.append('')
    lines.append('| method | overlap union | w10 | cut loc. frames | w10 | cut loc. ms | w10 | cuts | \\|Δcuts\\| | w10 '
                 '| rests found % | w10 | rest bound. ≤0.4 s % | w10 | rest best IoU | w10 | edge rests found % | failed |')
    lines.append('|' + '---|' * 19)
    for mth in methods:
        s = summ.get((set_name, kind, mth))
        if not s:
            continue
        ou = cell(s, 'overlap_union', 3)
        clf = cell(s, 'cut_loc_frames', 1)
        clm = cell(s, 'cut_loc_ms', 0)
        cu = cell(s, 'cuts', 2)
        ce = cell(s, 'cuts_abs_err', 2)
        rf = cell(s, 'rests_found', 0, 100)
        rb = cell(s, 'rest_bound_within_0.4s', 0, 100)
        ri = cell(s, 'rest_best_iou', 3)
        er = cell(s, 'edge_rests_found', 0, 100)
        lines.append(f'| {mth} | {ou[0]} | {ou[1]} | {clf[0]} | {clf[1]} | {clm[0]} | {clm[1]} | {cu[0]} | {ce[0]} | {ce[1]} '
                     f'| {rf[0]} | {rf[1]} | {rb[0]} | {rb[1]} | {ri[0]} | {ri[1]} | {er[0]} | {s["failed"]} |')
    lines.append('')
    return '\n'.join(lines)


def overview_table(sets, kinds, summ, methods, needs, cell, label):
    """One row per set × perturbation with any result: `cell(summary)` per method (`–` where the
    method has no summary or it lacks the `needs` key), the row named by `label(set, kind)`."""
    lines = ['| set × perturbation | ' + ' | '.join(methods) + ' |', '|---|' + '---|' * len(methods)]
    for s in sets:
        for k in kinds:
            xs = [summ.get((s, k, m)) for m in methods]
            cells = [cell(x) if x and needs in x else '–' for x in xs]
            if any(c != '–' for c in cells):
                lines.append(f'| {label(s, k)} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'


def overview(sets, kinds, summ, methods):
    def label(s, k):
        ref = summ.get((s, k, methods[0]), {}).get('ref_cuts', {}).get('mean')
        return f'{s} × {k} (ref {f(ref, 1)})'
    return overview_table(sets, kinds, summ, methods, 'overlap_union', lambda x: (
        f'{x["overlap_union"]["mean"]:.3f} / {x["cut_loc_frames"]["mean"]:.1f} / {x["cuts"]["mean"]:.2f}'), label)


def matched_overview(sets, kinds, summ, methods):
    return overview_table(sets, kinds, summ, methods, 'cut_loc_matched_frames', lambda x: (
        f'{x["cut_loc_matched_frames"]["mean"]:.1f} / {x["cut_loc_frames"]["mean"]:.1f}'), lambda s, k: f'{s} × {k}')


def glove_share(x):
    """Pooled share of the rests found among those the glove agrees with, and how many agree."""
    n, found = x.get('rests_glove_n'), x.get('rests_glove_found_n')
    if not n or not found or not n['mean']:
        return None, None
    return found['mean'] / n['mean'], n['mean'] * n['n']


def rest_overview(sets, kinds, summ, methods):
    def cell(x):
        b = x.get('rest_bound_within_0.4s', {}).get('mean')
        g, _ = glove_share(x)
        return (f'{100 * x["rests_found"]["mean"]:.0f} % / {f(None if b is None else 100 * b, 0)} % / '
                f'{x["rest_best_iou"]["mean"]:.2f} / {f(None if g is None else 100 * g, 1)} %')

    def label(s, k):
        x = summ.get((s, k, methods[0]), {})
        total = x.get('rests', {})
        _, agree = glove_share(x)
        return f'{s} × {k}' + (f', glove agrees with {agree:.0f} of {total["mean"] * total["n"]:.0f}' if agree and total else '')
    return overview_table(sets, kinds, summ, methods, 'rests_found', cell, label)


# --- the failure classes of the issue -------------------------------------------------------

def failure_classes(rows, sweep_rows):
    out = {}
    # 1. a short rest at a trial's edge disappears (crop sweep of the real trial's first rest)
    sweep = {}
    for r in sweep_rows:
        if 'error' in r:
            continue
        first = r.get('first_rest_iou')
        sweep.setdefault(r['method'], []).append({'first_rest_s': r['info']['first_s'], 'first_rest_frames': r['first_rest_frames'],
                                                  'first_rest_best_iou': round(first, 3), 'found': first >= measures.FOUND_IOU,
                                                  'cuts': r['cuts'], 'overlap_union': round(r['overlap_union'], 3)})
    out['crop_sweep_graspdb14_first_rest'] = sweep
    # … and over every crop-edge variant: edge rests found
    crop = {}
    for r in rows:
        if r['kind'] in ('crop-edge', 'none') and 'error' not in r and 'edge_rests_found' in r:
            d = crop.setdefault(r['set'], {}).setdefault(r['method'], {'none': [], 'crop-edge': []})
            d[r['kind']].append(r['edge_rests_found'])
    out['edge_rests_found'] = {s: {m: {k: round(100 * sum(v) / len(v), 1) if v else None for k, v in d.items()} for m, d in ms.items()}
                               for s, ms in crop.items()}
    # 2. after time-warping, a transition merges into a neighbour: fewer cuts than the reference.
    # Each such trial is put in one of two classes: an edge rest lost (the first or last labelled
    # rest has no computed segment with IoU ≥ 0.5 — failure class 1 again, the warp having made
    # it short) or an interior merge (both edge rests found, an inner cut missing).
    tw = {}
    for r in rows:
        if r['kind'] in ('timewarp', 'warp-smooth', 'none') and 'error' not in r and r['set'] in ('graspdb14', 'generated'):
            d = tw.setdefault(r['set'], {}).setdefault(r['method'], {}).setdefault(
                r['kind'], {'n': 0, 'fewer': 0, 'cuts': 0.0, 'edge_rest_lost': 0, 'interior_merge': 0, 'missed_cut': {}})
            d['n'] += 1
            d['cuts'] += r['cuts']
            if r['cuts'] < r['ref_cuts']:
                d['fewer'] += 1
                flags = r.get('rest_found_flags') or []
                if flags and (not flags[0] or not flags[-1]):
                    d['edge_rest_lost'] += 1
                else:
                    d['interior_merge'] += 1
                cl = r.get('cut_loc_per_ref_cut') or []
                if cl:
                    k = str(1 + max(range(len(cl)), key=lambda i: cl[i]))
                    d['missed_cut'][k] = d['missed_cut'].get(k, 0) + 1
    out['rate_invariance'] = rate_invariance(rows)
    out['per_reference_cut'] = per_reference_cut(rows)
    out['fewer_cuts_than_reference'] = {
        s: {m: {k: {'trials': d['n'], 'fewer_cuts_pct': round(100 * d['fewer'] / d['n'], 1), 'mean_cuts': round(d['cuts'] / d['n'], 3),
                    'fewer_with_edge_rest_lost': d['edge_rest_lost'], 'fewer_interior_merge': d['interior_merge'],
                    'worst_ref_cut_of_fewer (1-based)': d['missed_cut']}
                for k, d in ks.items()} for m, ks in ms.items()} for s, ms in tw.items()}
    return out




def per_reference_cut(rows):
    """Where a method loses its cut localisation: per reference cut of the four-cut sets (rest →
    reach, grasp start, grasp end, start of the final rest) the mean |offset| of the closest
    computed cut and the median signed offset (positive = late), both in frames at 60 Hz, so
    the rates compare. {set: {method: {kind: {'trials', 'mean_abs_60', 'median_signed_60'}}}}."""
    acc = {}
    for r in rows:
        off = r.get('cut_off_per_ref_cut')
        if 'error' in r or not off or len(off) != 4:
            continue
        k = 60.0 / r['rate_hz']
        acc.setdefault(r['set'], {}).setdefault(r['method'], {}).setdefault(r['kind'], []).append([x * k for x in off])
    out = {}
    for s, ms in acc.items():
        for m, ks in ms.items():
            for kind, offs in ks.items():
                a = np.array(offs)
                out.setdefault(s, {}).setdefault(m, {})[kind] = {
                    'trials': len(offs), 'mean_abs_60': [round(float(x), 2) for x in np.abs(a).mean(axis=0)],
                    'median_signed_60': [round(float(x), 1) for x in np.median(a, axis=0)]}
    return out


def rate_invariance(rows):
    """Each trial resampled to 30 / 100 / 120 Hz against itself at its own rate: the share of
    trials with the same number of cuts, the share whose cuts are all within 33 ms of the
    unperturbed ones, and the median |Δt| of paired cuts (trials with the same number).
    {set: {method: {kind: {...}}}}."""
    base = {(r['set'], r['method'], r['person'], r['trial']): r['cut_s']
            for r in rows if r['kind'] == 'none' and 'cut_s' in r}
    acc = {}
    for r in rows:
        if not r['kind'].startswith('rate-') or 'cut_s' not in r:
            continue
        a = base.get((r['set'], r['method'], r['person'], r['trial']))
        if a is None:
            continue
        d = acc.setdefault(r['set'], {}).setdefault(r['method'], {}).setdefault(r['kind'], {'n': 0, 'count': 0, 'same': 0, 'dt': []})
        b = r['cut_s']
        d['n'] += 1
        if len(a) == len(b):
            d['count'] += 1
            dt = [abs(x - y) for x, y in zip(a, b)]
            d['dt'] += dt
            d['same'] += all(x <= measures.RATE_SAME_S for x in dt)
    out = {}
    for s, ms in acc.items():
        for m, ks in ms.items():
            for k, d in ks.items():
                dt = sorted(d['dt'])
                out.setdefault(s, {}).setdefault(m, {})[k] = {
                    'trials': d['n'], 'same_count_pct': round(100 * d['count'] / d['n'], 1),
                    'same_cuts_pct': round(100 * d['same'] / d['n'], 1),
                    'median_abs_dt_ms': round(1000 * dt[len(dt) // 2], 1) if dt else None}
    return out


def sweep_rows(sources, mat, ev, candidates, seconds, peer_ev=None):
    """The real trial with its first rest cropped to each of `seconds`."""
    src = [s for s in sources.get('graspdb14', [])]
    if not src:
        return []
    items = []
    for s in seconds:
        it = mat.get(src[0], f'crop-first-{s:g}', 0)
        items.append({'set': 'graspdb14', 'trial': src[0].trial, 'person': src[0].person, 'kind': f'crop-first-{s:g}', 'variant': 0, **it})
    out = []
    for c in candidates:
        results = peer_ev.evaluate(c['peer'], items) if 'peer' in c else ev.evaluate(c['args'], items)
        for it, r in zip(items, results):
            row = {'method': c['name'], 'info': it['meta']['info']}
            if 'error' in r:
                row['error'] = r['error']
                out.append(row)
                continue
            ann = it['meta']['annotation']
            a, b, _ = ann[0]
            segs = [(x - 1, y) for x, y in r['segments']]
            row['first_rest_frames'] = b - a
            row['first_rest_iou'] = max([measures.iou((a, b), s) for s in segs] + [0.0])
            row.update(measures.trial_measures([tuple(x) for x in ann], r['frames'], r['segments'], r['cuts'], it['meta']['rate_hz']))
            out.append(row)
    return out


# --- leave one person out -------------------------------------------------------------------

def rounded(v, digits=4):
    """`v` with every float rounded to `digits` decimals (the JSON's figures; the tables print fewer)."""
    if isinstance(v, float):
        return round(v, digits)
    if isinstance(v, dict):
        return {k: rounded(x, digits) for k, x in v.items()}
    if isinstance(v, list):
        return [rounded(x, digits) for x in v]
    return v


def compact_json(doc):
    """The results document, floats rounded, one top-level key per line and one line per item
    of a list (summaries, failure-class rows): small enough to keep in git, still diffable."""
    one = lambda v: json.dumps(rounded(v), separators=(',', ':'), ensure_ascii=False)
    lines = []
    for k, v in doc.items():
        if isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            body = ',\n  '.join(one(x) for x in v)
            lines.append(f'{json.dumps(k)}: [\n  {body}\n]')
        else:
            lines.append(f'{json.dumps(k)}: {one(v)}')
    return '{\n' + ',\n'.join(lines) + '\n}\n'


def lopo(rows, candidates, pool_sets, default_name, weight='trial'):
    """For each person of `pool_sets`: the candidate with the best mean selection score on the
    other people (all perturbations pooled), and its score on the held-out person. `weight`:
    'trial' — the mean over the other people's trial variants (a person with more trials counts
    more); 'person' — the mean over the other people of each one's mean (every person alike, so
    the 9 generated people and the 11 real ones weigh by head count, not by trial count)."""
    names = [c['name'] for c in candidates]
    pool = [r for r in rows if r['set'] in pool_sets]
    people = sorted({r['person'] for r in pool})
    if len(people) < 2:
        log(f'LOPO: only {len(people)} person in {pool_sets}: nothing to hold out against (the smoke run has one '
            'generated person); the choice below is the first candidate')
    # mean score per (person, candidate); a failed trial scores 0 − penalties as if nothing was cut
    per = {}
    for r in pool:
        s = r.get('score', -1.0)
        d = per.setdefault((r['person'], r['method']), [0.0, 0])
        d[0] += s
        d[1] += 1
    mean = {k: v[0] / v[1] for k, v in per.items()}
    count = {k: v[1] for k, v in per.items()}
    folds = []
    for p in people:
        sel = {}
        for c in names:
            w = (lambda q: 1) if weight == 'person' else (lambda q: count[(q, c)])
            tot = sum(mean[(q, c)] * w(q) for q in people if q != p and (q, c) in mean)
            n = sum(w(q) for q in people if q != p and (q, c) in mean)
            sel[c] = tot / n if n else float('-inf')
        best = max(names, key=lambda c: (sel[c], -names.index(c)))
        folds.append({'held_out': p, 'chosen': best, 'selection_score': round(sel[best], 4),
                      'held_out_score': round(mean[(p, best)], 4),
                      'default_held_out_score': round(mean.get((p, default_name), float('nan')), 4),
                      'held_out_trials': count[(p, best)]})
    fixed = {c: round(sum(mean[(p, c)] for p in people) / len(people), 4) for c in names}
    # the held-out figures per perturbation: each person scored by its fold's choice, kind by kind
    pk = {}
    for r in pool:
        d = pk.setdefault((r['person'], r['method'], r['kind']), [0.0, 0])
        d[0] += r.get('score', -1.0)
        d[1] += 1
    by_kind = {}
    for kind in sorted({r['kind'] for r in pool}, key=lambda k: perturb.KINDS.index(k) if k in perturb.KINDS else 99):
        lo = [pk[(fo['held_out'], fo['chosen'], kind)] for fo in folds if (fo['held_out'], fo['chosen'], kind) in pk]
        de = [pk[(fo['held_out'], default_name, kind)] for fo in folds if (fo['held_out'], default_name, kind) in pk]
        if lo and de:
            by_kind[kind] = {'lopo': round(sum(a / n for a, n in lo) / len(lo), 4), 'default': round(sum(a / n for a, n in de) / len(de), 4)}
    chosen = {}
    for fo in folds:
        chosen[fo['chosen']] = chosen.get(fo['chosen'], 0) + 1
    return {
        'pool_sets': pool_sets, 'weight': weight, 'people': people, 'folds': folds,
        'lopo_held_out_mean': round(sum(fo['held_out_score'] for fo in folds) / len(folds), 4),
        'default': default_name,
        'default_held_out_mean': fixed.get(default_name),
        'chosen_counts': chosen,
        'held_out_by_kind': by_kind,
        'per_candidate_mean_over_people': fixed,  # in-sample: every person, no selection
    }


# --- main -------------------------------------------------------------------------------------

def machine():
    model = 'unknown'
    try:
        for line in open('/proc/cpuinfo'):
            if line.startswith('model name'):
                model = line.split(':', 1)[1].strip()
                break
    except OSError:
        pass
    return {'nproc': os.cpu_count(), 'cpu': model, 'loadavg': [round(x, 2) for x in os.getloadavg()],
            'python': platform.python_version()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--handseg', required=True, help='the handseg CLI binary')
    ap.add_argument('--smoke', action='store_true', help='a few trials of every set and perturbation (< 2 min)')
    ap.add_argument('--out', help='results folder (default bench/results/accuracy; smoke: <cache>/smoke)')
    ap.add_argument('--cache', default=os.path.join(HERE, '.cache'), help='perturbed trials and results cache')
    ap.add_argument('--candidates', help='JSON list of named CLI-option sets (default: the five methods)')
    ap.add_argument('--sets', default=','.join(SETS))
    ap.add_argument('--kinds', default=','.join(perturb.KINDS))
    ap.add_argument('--lopo', action='store_true', help='leave-one-person-out selection among the candidates')
    ap.add_argument('--lopo-sets', default='generated', help='sets whose people the selection pools (default generated)')
    ap.add_argument('--lopo-weight', default='trial', choices=['trial', 'person'],
                    help="selection mean over the other people's trials (default) or over the people")
    ap.add_argument('--default', default='handseg', help='the candidate the selection is compared with')
    ap.add_argument('--all-seq', action='store_true', help='all 36 raw NinaPro sequences instead of six')
    ap.add_argument('--stem', help='output file names (default accuracy, or lopo with --lopo)')
    ap.add_argument('--no-per-trial', action='store_true', help='leave per-trial rows out of the JSON')
    ap.add_argument('--peers', default=','.join(PEERS),
                    help=f'bench/peers.py configurations scored beside the candidates when this Python has '
                         f'claspy and ruptures (default {",".join(PEERS)}; "none" for none)')
    a = ap.parse_args()

    plan = json.loads(json.dumps(SMOKE if a.smoke else FULL))
    if a.all_seq:
        plan['ninapro_seq']['pairs'] = 'all'
    sets = [s for s in a.sets.split(',') if s]
    kinds = [k for k in a.kinds.split(',') if k]
    for k in kinds:
        if k not in perturb.KINDS:
            raise SystemExit(f'unknown perturbation {k} ({", ".join(perturb.KINDS)})')
    candidates = load_candidates(a.candidates) if a.candidates else default_candidates()
    out_dir = a.out or (os.path.join(a.cache, 'smoke') if a.smoke else os.path.join(ROOT, 'bench', 'results', 'accuracy'))
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(a.cache, exist_ok=True)

    ev = runner.Evaluator(a.handseg, a.cache, log)
    peer_ev = None
    peers = [p for p in a.peers.split(',') if p and p != 'none']
    if peers and runner.PeerEvaluator.available():
        peer_ev = runner.PeerEvaluator(a.handseg, a.cache, log)
        candidates += [{'name': p, 'peer': p, 'note': 'bench/peers.py'} for p in peers]
    elif peers:
        log('the Python peers are not installed here (claspy, ruptures: `npm run bench:peers` makes bench/.venv); scored without them')
    mat = runner.Materialiser(a.cache)
    load0 = os.getloadavg()
    log(f'handseg {a.handseg} (sha256 {ev.bin_sha[:12]}); {len(candidates)} candidates; '
        f'{"smoke" if a.smoke else "full"} run; cache {a.cache}')
    calib = None
    if any(s.startswith('ninapro-seq') for s in sets) and data.raw_subjects():
        calib = data.check_calibration()
        log(f'NinaPro raw calibration reproduces the shipped trials to {calib:.1e} rad')
    sources = build_sources(plan, sets, a.handseg, a.cache, ev.bin_sha)
    log('materialising perturbed trials…')
    items = materialise(plan, sources, kinds, mat)
    log(f'scoring {len(items)} trial variants × {len(candidates)} candidates…')
    checks = {'unperturbed': {'rows': 0, 'max_abs_diff': 0.0}, 'perturbed': {'rows': 0, 'max_abs_diff': 0.0},
              'frame_count_mismatch': 0}
    log('checking the labelled rests against the glove…')
    glove = runner.GloveRests(a.handseg, a.cache, log).flags(items)
    rows = score_items(items, candidates, ev, checks, peer_ev, glove)
    sw = sweep_rows(sources, mat, ev, candidates, plan['crop_sweep_s'], peer_ev) if 'graspdb14' in sources else []
    summ = summaries(rows)
    names = [c['name'] for c in candidates]
    set_order = [s for s in SETS if s in sources]

    md = [f'# Accuracy suite ({"smoke" if a.smoke else "full"} run)', '',
          f'handseg `{os.path.relpath(a.handseg, ROOT) if a.handseg.startswith(ROOT) else a.handseg}` sha256 {ev.bin_sha[:12]}; '
          f'{len(items)} trial variants × {len(names)} candidates; w10 = mean of the worst tenth of the trials. '
          'Definitions: bench/accuracy/README.md.', '',
          '## Overview: mean overlap union / cut localisation (frames) / number of cuts', '',
          overview(set_order, kinds, summ, names), '',
          '## Overview: cut localisation matched one-to-one / to the closest cut (frames)', '',
          'Matched: each computed cut serves at most one reference cut, so extra cuts do not help (README).', '',
          matched_overview(set_order, kinds, summ, names), '',
          '## Overview: rests found (IoU ≥ 0.5 with a computed segment) / rest boundaries within 0.4 s / mean best IoU of rests '
          '/ rests found where the glove agrees with the label', '',
          'The glove agrees with a labelled rest when the frames near its median posture make a run with IoU ≥ 0.5 with it (README).', '',
          rest_overview(set_order, kinds, summ, names), '', '## Per data set and perturbation', '']
    for s in set_order:
        for k in kinds:
            t = table(s, k, summ, names)
            if t:
                md.append(t)
    fc = failure_classes(rows, sw)
    lopo_res = None
    if a.lopo:
        pool = [s for s in a.lopo_sets.split(',') if s]
        lopo_res = lopo(rows, [c for c in candidates if 'peer' not in c], pool, a.default if a.default in names else names[0], a.lopo_weight)
        md += ['## Leave-one-person-out selection', '', lopo_markdown(lopo_res, summ, set_order, names), '']
    methods = {c['name']: c['args'] for c in candidates if 'peer' not in c}
    tp = transports.probe(a.handseg, transports.GRASPDB, methods) if 'graspdb14' in sources and not a.smoke else None
    if tp is not None:
        log(f'probed the real transports: {len(transports.TRANSPORTS)} × {sum(transports.VARIANTS.values())} variants')
    md += ['## Failure classes of the issue', '', failure_markdown(fc, names), '']
    if tp is not None:
        md += ['## The real uncontrolled transports, perturbed', '',
               'Kept rest → grasp → rest (%) [variants with a segment lost / split / moved] (`transports.py`, README):', '',
               transports.markdown(tp, list(methods)), '']
    md += [
           f'Check: our overlap union / cut localisation / number of cuts equal `handseg evaluate`\'s on '
           f'{checks["unperturbed"]["rows"]} unperturbed trial runs (max |diff| {checks["unperturbed"]["max_abs_diff"]:.2g}) and '
           f'{checks["perturbed"]["rows"]} perturbed ones (max |diff| {checks["perturbed"]["max_abs_diff"]:.2g}).', '']
    elapsed = time.time() - T0
    meta = {
        'format': FORMAT, 'smoke': a.smoke, 'handseg': a.handseg, 'handseg_sha256': ev.bin_sha,
        'machine': machine(), 'loadavg_start': [round(x, 2) for x in load0], 'elapsed_s': round(elapsed, 1),
        'evaluate_calls': ev.calls, 'cached_results_used': ev.cached_hits, 'perturb_version': perturb.VERSION,
        'plan': plan, 'kinds': kinds, 'sets': set_order, 'ninapro_calibration_max_abs_diff_rad': calib,
        'selection_score': {'formula': 'overlap_union - 0.5 * cut_loc_s - 0.05 * |cuts - ref_cuts|; '
                                       'NinaPro sets: rest_best_iou - 0.5 * rest_bound_err_s',
                            'cut_loc_per_s': measures.SCORE_CL_PER_S, 'per_cut': measures.SCORE_CUT},
        'worst_decile': 'mean of the worst ceil(10 %) of the trials',
    }
    doc = {
        **meta,
        'candidates': candidates,
        'checks': checks,
        'summaries': [{'set': k[0], 'kind': k[1], 'method': k[2], **v} for k, v in sorted(summ.items())],
        'failure_classes': fc,
        'real_transports': transports.as_json(tp) if tp is not None else None,
        'lopo': lopo_res,
        'crop_sweep_rows': sw,
    }
    stem = a.stem or ('lopo' if a.lopo else 'accuracy')
    with open(os.path.join(out_dir, f'{stem}.json'), 'w') as fh:
        fh.write(compact_json(doc))
    if not a.no_per_trial:
        text = ''.join(json.dumps({k: (round(v, 5) if isinstance(v, float) else v) for k, v in r.items()},
                                  separators=(',', ':')) + '\n' for r in rows)
        with open(os.path.join(out_dir, f'{stem}-per-trial.jsonl.gz'), 'wb') as raw:
            with gzip.GzipFile(fileobj=raw, mode='wb', compresslevel=9, mtime=0) as fh:  # mtime 0: same rows, same bytes
                fh.write(text.encode())
    with open(os.path.join(out_dir, f'{stem}.md'), 'w') as fh:
        fh.write('\n'.join(md))
    print('\n'.join(md[:12]))
    log(f'done: {len(items)} trial variants, {ev.calls} evaluate calls ({ev.cached_hits} cached results), '
        f'written to {os.path.relpath(out_dir, ROOT)}/{stem}.{{json,md}}')


def failure_markdown(fc, names):
    lines = ['**Cropped edge rest** — the real trial\'s first rest cropped (frames at 60 Hz): best IoU of a computed segment '
             'with it (found when ≥ 0.5), and the number of cuts:', '']
    sweep = fc.get('crop_sweep_graspdb14_first_rest', {})
    if sweep:
        secs = [x['first_rest_s'] for x in next(iter(sweep.values()))]
        frames = [x['first_rest_frames'] for x in next(iter(sweep.values()))]
        lines.append('| method | ' + ' | '.join(f'{s:g} s ({n} fr)' for s, n in zip(secs, frames)) + ' |')
        lines.append('|---|' + '---|' * len(secs))
        for m in names:
            if m in sweep:
                lines.append(f'| {m} | ' + ' | '.join(f'{x["first_rest_best_iou"]:.2f}{"" if x["found"] else " ✗"} ({x["cuts"]} cuts)'
                                                     for x in sweep[m]) + ' |')
        lines.append('')
    er = fc.get('edge_rests_found', {})
    if er:
        lines.append('Edge rests found (%), unperturbed → crop-edge:')
        lines.append('')
        lines.append('| set | ' + ' | '.join(names) + ' |')
        lines.append('|---|' + '---|' * len(names))
        for s, ms in er.items():
            lines.append(f'| {s} | ' + ' | '.join(f'{f(ms.get(m, {}).get("none"), 0)} → {f(ms.get(m, {}).get("crop-edge"), 0)}' for m in names) + ' |')
        lines.append('')
    tw = fc.get('fewer_cuts_than_reference', {})
    for warp in ('timewarp', 'warp-smooth'):
        if not any(warp in d for ms in tw.values() for d in ms.values()):
            continue
        lines.append(f'**Time warp** — trials with fewer cuts than the reference (%) and mean cuts, unperturbed → {warp}:')
        lines.append('')
        lines.append('| set | ' + ' | '.join(names) + ' |')
        lines.append('|---|' + '---|' * len(names))
        for s, ms in tw.items():
            cells = []
            for m in names:
                d = ms.get(m, {})
                a0, a1 = d.get('none'), d.get(warp)
                cells.append(f'{f(a0 and a0["fewer_cuts_pct"], 0)} % ({f(a0 and a0["mean_cuts"], 2)}) → '
                             f'{f(a1 and a1["fewer_cuts_pct"], 0)} % ({f(a1 and a1["mean_cuts"], 2)})'
                             + (f' [{a1["fewer_with_edge_rest_lost"]} edge rest lost, {a1["fewer_interior_merge"]} interior]' if a1 else ''))
            lines.append(f'| {s} | ' + ' | '.join(cells) + ' |')
        lines.append('')
        lines.append('(in brackets: of the time-warped trials with fewer cuts, how many lost an edge rest — the first or last '
                     'labelled rest has no computed segment with IoU ≥ 0.5 — and how many merged an inner transition)')
        lines.append('')
    pc = fc.get('per_reference_cut', {})
    if pc:
        lines.append('**Per reference cut** — of the four-cut trials, the mean |offset| of the closest computed cut for '
                     'cuts 1–4 (rest → reach, grasp start, grasp end, final rest), frames at 60 Hz; in brackets the '
                     'median signed offsets (+ = late):')
        lines.append('')
        lines.append('| set × perturbation | ' + ' | '.join(names) + ' |')
        lines.append('|---|' + '---|' * len(names))
        for s, ms in pc.items():
            for k in perturb.KINDS:
                cells = [ms.get(m, {}).get(k) for m in names]
                if not any(cells):
                    continue
                lines.append(f'| {s} × {k} | ' + ' | '.join(
                    '–' if c is None else ' / '.join(f'{x:.1f}' for x in c['mean_abs_60'])
                    + ' (' + ' '.join(f'{x:+.0f}' for x in c['median_signed_60']) + ')' for c in cells) + ' |')
        lines.append('')
    ri = fc.get('rate_invariance', {})
    if ri:
        lines.append('**Other rates** — each trial resampled against itself unperturbed: trials with the same cuts (the same '
                     'number, each within 33 ms) % / with the same number of cuts % / median |Δt| of paired cuts (ms):')
        lines.append('')
        lines.append('| set × rate | ' + ' | '.join(names) + ' |')
        lines.append('|---|' + '---|' * len(names))
        for s, ms in ri.items():
            for k in [k for k in perturb.KINDS if k.startswith('rate-')]:
                cells = [ms.get(m, {}).get(k) for m in names]
                if not any(cells):
                    continue
                lines.append(f'| {s} × {k} | ' + ' | '.join(
                    '–' if c is None else f'{c["same_cuts_pct"]:.0f} / {c["same_count_pct"]:.0f} / {f(c["median_abs_dt_ms"], 0)}'
                    for c in cells) + ' |')
        lines.append('')
    return '\n'.join(lines)


def lopo_markdown(res, summ, set_order, names):
    how = 'over the other people, each alike' if res.get('weight') == 'person' else "over the other people's trials"
    lines = [f'Pool: {", ".join(res["pool_sets"])} ({len(res["people"])} people, all perturbations pooled; the selection '
             f'mean {how}). '
             f'Score per trial: {measures.SCORE_CL_PER_S} per second of cut localisation and {measures.SCORE_CUT} per '
             'wrong cut subtracted from the overlap union (NinaPro sets: the rests\' mean best IoU minus '
             f'{measures.SCORE_CL_PER_S} per second of rest-boundary error); a candidate\'s score on a set of people is the '
             'mean over their trials.', '',
             f'**Held-out** (each person scored by the candidate chosen on the others): mean {res["lopo_held_out_mean"]:.4f}; '
             f'the default `{res["default"]}` fixed: {res["default_held_out_mean"]:.4f} '
             f'(Δ {res["lopo_held_out_mean"] - res["default_held_out_mean"]:+.4f}). Chosen: '
             + ', '.join(f'`{k}` ×{v}' for k, v in sorted(res['chosen_counts'].items(), key=lambda kv: -kv[1])) + '.', '',
             '| held-out person | chosen | selection score (others) | held-out score | default held-out |', '|---|---|---|---|---|']
    for fo in res['folds']:
        lines.append(f'| {fo["held_out"]} | {fo["chosen"]} | {fo["selection_score"]:.4f} | {fo["held_out_score"]:.4f} | '
                     f'{fo["default_held_out_score"]:.4f} |')
    if res.get('held_out_by_kind'):
        lines += ['', 'Held-out score by perturbation (mean over held-out people; chosen → default, Δ):', '',
                  '| perturbation | held-out (chosen) | default | Δ |', '|---|---|---|---|']
        for k, v in res['held_out_by_kind'].items():
            lines.append(f'| {k} | {v["lopo"]:.4f} | {v["default"]:.4f} | {v["lopo"] - v["default"]:+.4f} |')
    lines += ['', '**Selection figures** (in-sample: each candidate\'s mean score over all people of the pool, no selection), '
              'with the candidates\' figures on the sets outside the pool (never used to select; mean score, and '
              'rests found % for NinaPro, over all perturbations):', '']
    others = [s for s in set_order if s not in res['pool_sets']]
    lines.append('| candidate | pool score | ' + ' | '.join(others) + ' |')
    lines.append('|---|---|' + '---|' * len(others))
    ranked = sorted((c for c in names if c in res['per_candidate_mean_over_people']),  # the peers are not selected
                    key=lambda c: -res['per_candidate_mean_over_people'][c])
    for c in ranked:
        cells = []
        for s in others:
            vals = [v for k, v in summ.items() if k[0] == s and k[2] == c]
            if not vals:
                cells.append('–')
                continue
            sc = sum(v['score']['mean'] * v['score']['n'] for v in vals if 'score' in v) / max(1, sum(v['score']['n'] for v in vals if 'score' in v))
            rf = [v['rests_found'] for v in vals if 'rests_found' in v]
            rfm = sum(x['mean'] * x['n'] for x in rf) / max(1, sum(x['n'] for x in rf))
            cells.append(f'{sc:.3f}' + (f' / {100 * rfm:.0f} %' if s.startswith('ninapro') else ''))
        lines.append(f'| {c} | {res["per_candidate_mean_over_people"][c]:.4f} | ' + ' | '.join(cells) + ' |')
    win = max(res['chosen_counts'].items(), key=lambda kv: kv[1])[0]
    dflt = res['default']
    if win != dflt:
        lines += ['', f'**`{win}` (chosen most often) against `{dflt}`**, per set × perturbation (all trials, in-sample for the '
                  'pool sets): mean score, overlap union, cut localisation (ms), cuts, rests found % — default → chosen:', '',
                  '| set × perturbation | score | overlap union | cut loc. ms | cuts | rests found % |', '|---|---|---|---|---|---|']
        kinds = sorted({k[1] for k in summ}, key=lambda k: perturb.KINDS.index(k) if k in perturb.KINDS else 99)
        for st in set_order:
            for k in kinds:
                a, b = summ.get((st, k, dflt)), summ.get((st, k, win))
                if not a or not b:
                    continue
                def pair(key, digits, scale=1.0):
                    if key not in a or key not in b:
                        return '–'
                    x, y = a[key]['mean'] * scale, b[key]['mean'] * scale
                    return f'{x:.{digits}f} → {y:.{digits}f}'
                lines.append(f'| {st} × {k} | {pair("score", 3)} | {pair("overlap_union", 3)} | {pair("cut_loc_ms", 0)} | '
                             f'{pair("cuts", 2)} | {pair("rests_found", 0, 100)} |')
    return '\n'.join(lines)


if __name__ == '__main__':
    main()
