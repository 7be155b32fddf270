#!/usr/bin/env python3
"""How stable are a method's cuts under re-sampling? (docs/method.md §4, "Lengths in time")

For every trial (the real GraspDB14 trial, the 40 NinaPro trials, every `--every`-th generated
trial of `handseg generate --subjects 3 --setup both --seed 11`) it compares the cuts of the
trial as recorded with those of

- `regrid`: the same trial linearly re-sampled onto a uniform grid at its own rate (60 Hz):
  each frame moves by less than one frame period;
- `direct-R`: the trial re-sampled to R = 30 / 100 / 120 Hz and segmented at that rate (what
  the method does);
- `via60-R`: that R Hz trial re-sampled back to 60 Hz, segmented, the cuts read at 60 Hz (what
  running every trial at 60 Hz would give).

A cut's time is the middle between the two frames it separates, from each trial's own stamps.
Printed per set: the share of trials with the same number of cuts and the share whose cuts are
all within 33 ms.

A second real set was recorded at other rates: West & Hogan's reach-and-grasp takes
(`../shared/data/west-r2g/raw`, 7 people × 5 objects × 4 takes, 33–172 Hz as recorded, no
labels; each take opens the hand, closes it on the object within 1–2 s and holds it to the
take's end). Each take is segmented at its recorded stamps and re-sampled to 30, 60 and 120 Hz.
A second table gives, per recorded rate, for 60 Hz against the recording and for 30 and 120 Hz
against 60 Hz (the requirement: the same cuts as at 60 Hz within 33 ms): the same two shares,
the share of all cuts of either that have a cut of the other within 33 ms, and the median |Δt|
of the paired cuts of the takes with the same number; then the share of takes whose last
segment holds the grasp (it ends on the take's last frame and lasts at least 1 s) as recorded
and at 60 Hz, and the median |Δt| of that segment's start between the two. Reading the MAT
cells needs scipy (the peer harness's `bench/.venv`); without it or the folder the table says
it skipped.

Not part of `npm test`; about two minutes.

    bench/.venv/bin/python bench/accuracy/stability.py --handseg wasm/target/release/handseg [--method M] [--options "…"]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import data  # noqa: E402
import graspio  # noqa: E402
import measures  # noqa: E402
import perturb  # noqa: E402

RATES = (30, 100, 120)
WEST = os.path.join(data.SHARED, 'west-r2g', 'raw')
# Recorded rates of the West takes, grouped as the data README describes them.
WEST_GROUPS = ((0, 50, '≈ 33 Hz'), (50, 90, '≈ 70 Hz'), (90, 160, '90–160 Hz'), (160, 1000, '≈ 170 Hz'))
HOLD_MIN_S = 1.0


def segment(handseg, args, tr, folder, tag):
    """`handseg segment --json` on `tr`, written into `folder` as `tag`.txt."""
    path = graspio.write(tr, folder, f'{tag}.txt')
    out = subprocess.run([handseg, 'segment', path, '--json', *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def times(tr, result):
    """The cuts of a `segment --json` result as times (s) from the trial's own stamps."""
    t = tr.time_s
    return [0.5 * (t[c - 1] + t[c]) for c in result['cuts']]


def cut_times(handseg, args, tr, folder, tag):
    """`handseg segment` on `tr`: its cuts as times (s)."""
    return times(tr, segment(handseg, args, tr, folder, tag))


def hold_start(tr, result):
    """When the last segment ends on the last frame and lasts at least HOLD_MIN_S, the time (s)
    it starts at (the middle between its first frame and the one before); else None."""
    if not result['segments']:
        return None
    a, b = result['segments'][-1]
    t = tr.time_s
    if b != tr.n or t[b - 1] - t[a - 1] < HOLD_MIN_S:
        return None
    return t[0] if a == 1 else 0.5 * (t[a - 2] + t[a - 1])


def matched(a, b):
    """(cuts of `a` with a cut of `b` within RATE_SAME_S, and the reverse; the number of cuts of both)."""
    near = lambda x, ys: any(abs(x - y) <= measures.RATE_SAME_S for y in ys)
    return sum(near(x, b) for x in a) + sum(near(y, a) for y in b), len(a) + len(b)


def median(values):
    return statistics.median(values) if values else float('nan')


def west_takes(folder=WEST):
    """[(recorded rate Hz, Trial)] of every West take of at least 60 rows (bench/realism.py
    reads the recordings), or a reason string when they cannot be read."""
    if not os.path.isdir(folder):
        return f'{folder} not found'
    try:
        import scipy.io  # noqa: F401
    except ImportError:
        return 'scipy not installed (npm run bench:peers makes bench/.venv with it)'
    import datetime as dt
    import numpy as np
    from pathlib import Path
    sys.path.insert(0, os.path.dirname(HERE))
    import realism
    out = []
    for s, o, takes in realism.west_recordings(Path(folder)):
        for k, (t, x) in enumerate(takes):
            if len(t) < 60:
                continue
            tk = t - t[0]
            tr = graspio.Trial(f'west-s{s}-o{o}-take{k + 1}.txt', x, tk, dt.datetime(2024, 1, 1),
                               np.zeros(len(t), dtype=int), [(0, len(t), '.take')])
            out.append(((len(t) - 1) / tk[-1], tr))
    return out


def report_west(handseg, args, work):
    takes = west_takes()
    kinds = ['60 vs recorded', '30 vs 60', '120 vs 60']
    print(f'\nWest & Hogan takes, {" ".join(args)}: same number of cuts / all within 33 ms / cuts with a partner'
          ' within 33 ms / median |Δt| of the paired cuts (same number); the last segment holds the grasp (recorded / 60 Hz) and the median |Δt| of its start')
    print('| recorded rate | takes | cuts per take | ' + ' | '.join(kinds) + ' | holds | hold start |Δt| |')
    print('|---|---|---|' + '---|' * (len(kinds) + 2))
    if isinstance(takes, str):
        print(f'| skipped: {takes} | | | ' + ' | ' * len(kinds))
        return
    rows = {g: {'n': 0, 'cuts': 0, 'hold': [0, 0], 'dt': [],
                **{k: {'count': 0, 'same': 0, 'dt': [], 'near': 0, 'all': 0} for k in kinds}} for *_, g in WEST_GROUPS}
    for i, (rate, tr) in enumerate(takes):
        r = rows[next(name for lo, hi, name in WEST_GROUPS if lo <= rate < hi)]
        r['n'] += 1
        got = {}  # cut times and hold start per rate
        for key, v in (('rec', tr), (30, perturb.resample(tr, 30)[0]), (60, perturb.resample(tr, 60)[0]),
                       (120, perturb.resample(tr, 120)[0])):
            res = segment(handseg, args, v, work, f'west{i}-{key}')
            got[key] = (times(v, res), hold_start(v, res))
        for k, (x, y) in zip(kinds, (('rec', 60), (60, 30), (60, 120))):
            a, b = got[x][0], got[y][0]
            c = r[k]
            same_count, same_cuts = measures.same_cuts(a, b)
            c['count'] += same_count
            c['same'] += same_cuts
            if same_count:
                c['dt'] += [abs(p - q) for p, q in zip(a, b)]
            near, n_cuts = matched(a, b)
            c['near'] += near
            c['all'] += n_cuts
        r['cuts'] += len(got[60][0])
        h_rec, h60 = got['rec'][1], got[60][1]
        r['hold'][0] += h_rec is not None
        r['hold'][1] += h60 is not None
        if h_rec is not None and h60 is not None:
            r['dt'].append(abs(h_rec - h60))
    for g, r in rows.items():
        n = r['n']
        if not n:
            continue
        cells = [f'{100 * c["count"] / n:.0f} / {100 * c["same"] / n:.0f} / {100 * c["near"] / max(c["all"], 1):.0f} %'
                 f' / {1000 * median(c["dt"]):.0f} ms' for c in (r[k] for k in kinds)]
        print(f'| {g} | {n} | {r["cuts"] / n:.1f} | ' + ' | '.join(cells) + f' | {100 * r["hold"][0] / n:.0f} / {100 * r["hold"][1] / n:.0f} %'
              f' | {1000 * median(r["dt"]):.0f} ms |')


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--handseg', required=True)
    ap.add_argument('--method', default='handseg')
    ap.add_argument('--options', default='', help='more `handseg segment` options, e.g. "--refine 0"')
    ap.add_argument('--every', type=int, default=5, help='every k-th generated trial of each person (default 5: 120 trials)')
    ap.add_argument('--sets', default='graspdb14,ninapro-trials,generated,west', help='which sets (default: all four)')
    a = ap.parse_args()
    args = ['--method', a.method, *a.options.split()]
    sets = a.sets.split(',')
    with tempfile.TemporaryDirectory(prefix='handseg-stability-') as work:
        if set(sets) - {'west'}:
            report(a.handseg, args, work, a.every, sets)
        if 'west' in sets:
            report_west(a.handseg, args, work)


def report(handseg, args, work, every, names):
    sets = {}
    if 'graspdb14' in names:
        sets['graspdb14'] = data.graspdb14()
    if 'ninapro-trials' in names:
        sets['ninapro-trials'] = data.ninapro_trials()
    if 'generated' in names:
        gen = os.path.join(work, 'generated')
        subprocess.run([handseg, 'generate', '--out', gen, '--subjects', '3', '--setup', 'both', '--seed', '11'],
                       capture_output=True, check=True)
        sets['generated'] = data.generated(gen, 11, every=every)
    kinds = ['regrid'] + [f'{v}-{r}' for r in RATES for v in ('direct', 'via60')]
    print(f'{" ".join(args)}: cuts of the re-sampled trial against the recorded one (same number of cuts / all within 33 ms)')
    print('| set | trials | ' + ' | '.join(kinds) + ' |')
    print('|---|---|' + '---|' * len(kinds))
    for name, sources in sets.items():
        if not sources:
            print(f'| {name} | skipped: not found | ' + ' | ' * len(kinds))
            continue
        counts = {k: [0, 0] for k in kinds}
        for i, src in enumerate(sources):
            tr = src.load()
            base = cut_times(handseg, args, tr, work, f'{name}{i}')
            variants = {'regrid': perturb.resample(tr, 60)[0]}
            for r in RATES:
                at_r = perturb.resample(tr, r)[0]
                variants[f'direct-{r}'] = at_r
                variants[f'via60-{r}'] = perturb.resample(at_r, 60)[0]
            for k, v in variants.items():
                same_count, same_cuts = measures.same_cuts(base, cut_times(handseg, args, v, work, f'{name}{i}-{k}'))
                counts[k][0] += same_count
                counts[k][1] += same_cuts
        n = len(sources)
        cells = [f'{100 * x / n:.0f} / {100 * y / n:.0f} %' for x, y in (counts[k] for k in kinds)]
        print(f'| {name} | {n} | ' + ' | '.join(cells) + ' |')


if __name__ == '__main__':
    main()
