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
all within 33 ms. Not part of `npm test`; about a minute.

    bench/.venv/bin/python bench/accuracy/stability.py --handseg wasm/target/release/handseg [--method M] [--options "…"]
"""
import argparse
import json
import os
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


def cut_times(handseg, args, tr, folder, tag):
    """`handseg segment` on `tr`: its cuts as times (s) from the trial's own stamps."""
    path = graspio.write(tr, folder, f'{tag}.txt')
    out = subprocess.run([handseg, 'segment', path, '--json', *args], capture_output=True, text=True, check=True)
    t = tr.time_s
    return [0.5 * (t[c - 1] + t[c]) for c in json.loads(out.stdout)['cuts']]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--handseg', required=True)
    ap.add_argument('--method', default='handseg')
    ap.add_argument('--options', default='', help='more `handseg segment` options, e.g. "--refine 0"')
    ap.add_argument('--every', type=int, default=5, help='every k-th generated trial of each person (default 5: 120 trials)')
    a = ap.parse_args()
    args = ['--method', a.method, *a.options.split()]
    with tempfile.TemporaryDirectory(prefix='handseg-stability-') as work:
        report(a.handseg, args, work, a.every)


def report(handseg, args, work, every):
    gen = os.path.join(work, 'generated')
    subprocess.run([handseg, 'generate', '--out', gen, '--subjects', '3', '--setup', 'both', '--seed', '11'],
                   capture_output=True, check=True)
    sets = {'graspdb14': data.graspdb14(), 'ninapro-trials': data.ninapro_trials(),
            'generated': data.generated(gen, 11, every=every)}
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
