"""Do the real uncontrolled transports stay rest → grasp → rest when perturbed?

    bench/.venv/bin/python bench/accuracy/transports.py --handseg wasm/target/release/handseg [--candidates FILE.json]

GraspDB14's two real uncontrolled transports (`01_ex01`, `04_ex01`) have no reference
annotation, only the requirement that a method finds a rest, a grasp and a rest in them
(docs/method.md §8). This script perturbs them as the accuracy suite perturbs annotated trials
(`perturb.py`: time-warped, smoothly time-warped, edge rests cropped, resampled, drift, dropped
frames; seed 7), with `handseg`'s own three segments at 60 Hz as a pseudo-annotation that the
perturbations move along, and asks each method for `segment --json`. A variant is **kept** when
the method finds exactly three segments, each with IoU ≥ 0.5 against its moved pseudo-segment;
otherwise it **lost** a segment (fewer than three), **split** one (more) or **moved** one (three,
one of them elsewhere). Needs `../shared/data/graspdb14` (skips without it).
"""
import argparse
import collections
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

TRANSPORTS = ['01_ex01-rad-002-grasp-su01.txt', '04_ex01-rad-045-grasp-su03.txt']
METHODS = {'paper': ['--method', 'paper'], 'paper-nr': ['--method', 'paper-nr'], 'handseg': []}
VARIANTS = {'timewarp': 20, 'warp-smooth': 20, 'crop-edge': 30, 'rate-30': 1, 'rate-100': 1, 'rate-120': 1,
            'drift': 20, 'drop': 20}
SEED = 7
GRASPDB = os.path.join(data.SHARED, 'graspdb14')


def segments(handseg, path, args):
    """The method's segments as half-open 0-based intervals."""
    r = subprocess.run([handseg, 'segment', path, '--json'] + args, capture_output=True, text=True, check=True)
    return [(a - 1, b) for a, b in json.loads(r.stdout)['segments']]


def verdict(found, pseudo):
    if len(found) < 3:
        return 'lost'
    if len(found) > 3:
        return 'split'
    ok = all(measures.iou(p, f) >= measures.FOUND_IOU for p, f in zip(pseudo, found))
    return 'kept' if ok else 'moved'


def probe(handseg, graspdb, methods):
    """{(transport, perturbation, method): Counter of verdicts} for `methods` {name: CLI args}
    (module docs); None when the real recordings are absent."""
    if not os.path.isdir(graspdb):
        return None
    counts = collections.defaultdict(collections.Counter)
    with tempfile.TemporaryDirectory() as tmp:
        for name in TRANSPORTS:
            path = os.path.join(graspdb, name)
            tr = graspio.read(path, annotation=False)
            s = segments(handseg, path, [])
            if len(s) != 3:
                raise SystemExit(f'{name}: handseg finds {len(s)} segments at 60 Hz, not rest → grasp → rest')
            b = [0, s[0][1], s[1][0], s[1][1], s[2][0], tr.n]
            labels = ['.rest', 'reach', '.grasp', 'retract', '.rest']
            tr = tr.replace(annotation=[(b[k], b[k + 1], labels[k]) for k in range(5)])
            for kind, n in VARIANTS.items():
                for v in range(n):
                    p, _ = perturb.apply(tr, kind, SEED, v)
                    folder = os.path.join(tmp, f'{kind}-{v}')
                    os.makedirs(folder, exist_ok=True)
                    graspio.write(p, folder, name)
                    pseudo = [(x, y) for x, y, lab in p.annotation if lab.startswith('.')]
                    for m, args in methods.items():
                        counts[(name[:7], kind, m)][verdict(segments(handseg, os.path.join(folder, name), args), pseudo)] += 1
    return counts


def markdown(counts, names):
    """The probe's table: per transport × perturbation and method, kept % [lost / split / moved]."""
    lines = ['| transport × perturbation | variants | ' + ' | '.join(names) + ' |', '|---|---|' + '---|' * len(names)]
    for name in TRANSPORTS:
        for kind, n in VARIANTS.items():
            cells = []
            for m in names:
                c = counts[(name[:7], kind, m)]
                cells.append(f'{100 * c["kept"] / n:.0f} [{c["lost"]} / {c["split"]} / {c["moved"]}]')
            lines.append(f'| {name[:7]} × {kind} | {n} | ' + ' | '.join(cells) + ' |')
    n_all = len(TRANSPORTS) * sum(VARIANTS.values())
    kept = {m: sum(counts[(t[:7], k, m)]['kept'] for t in TRANSPORTS for k in VARIANTS) for m in names}
    lines += ['', f'All {n_all} variants kept: ' + ', '.join(f'{m} {100 * k / n_all:.0f} %' for m, k in kept.items()) + '.']
    return '\n'.join(lines)


def as_json(counts):
    return {'seed': SEED, 'variants': VARIANTS, 'counts': {' '.join(k): dict(c) for k, c in sorted(counts.items())}}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--handseg', required=True)
    ap.add_argument('--graspdb', default=GRASPDB)
    ap.add_argument('--out', help='write the counts as JSON here')
    ap.add_argument('--candidates', help='JSON list of named CLI-option sets (as the accuracy suite takes) '
                    'instead of paper, paper-nr and handseg')
    a = ap.parse_args()
    methods = METHODS
    if a.candidates:
        with open(a.candidates) as f:
            methods = {c['name']: c['args'] for c in json.load(f)}
    counts = probe(a.handseg, a.graspdb, methods)
    if counts is None:
        print(f'skipped: {a.graspdb} not found (the real GraspDB14 recordings)')
        return
    print('Real uncontrolled transports, perturbed: kept rest → grasp → rest (%) [lost / split / moved]\n')
    print(markdown(counts, list(methods)))
    if a.out:
        with open(a.out, 'w') as f:
            json.dump(as_json(counts), f, indent=1)


if __name__ == '__main__':
    main()
