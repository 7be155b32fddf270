"""Per-trial measures (paper §6.2 as docs/method.md §5 and wasm/src/evaluation/measures.rs define them, plus
the rest measures the NinaPro README asks for), computed here from `handseg evaluate
--json`'s segments and cuts; `accuracy.py` checks the §6.2 ones against evaluate's own
per-trial numbers on every run.

Conventions: a cut `p` is a boundary position in (0, n) — the 1-based number of the last
frame before it (evaluate's `cuts`, the annotation's `end` column). Reference cuts are the
boundaries of the annotation's segments (labels starting with '.') inside (0, n).

- overlap union: the partitions of [0, n) by the reference and by the computed cuts; per
  reference interval the best IoU over the computed intervals (0 if none overlaps); the trial's
  value is the mean over its reference intervals.
- cut localisation: per reference cut the distance in frames to the closest computed cut, the
  borders 0 and n counting as cuts; the trial's value is the mean (also in ms at the trial's
  nominal rate). Extra cuts only help it, so beside it the *matched* cut localisation: each
  computed cut serves at most one reference cut (the order-preserving matching of least total
  distance; a reference cut left without one takes its distance to the nearer border).
  Per reference cut also the signed offset of that closest cut (computed − reference, frames;
  positive = late), for the per-cut report.
- number of cuts, and |cuts − reference cuts|.
- rests (every labelled `.rest`): found = some computed *segment* (a square the method
  reported, not a transition) has IoU ≥ 0.5 with it; best IoU over computed segments; each
  rest boundary inside (0, n) is within tolerance when a computed cut lies within
  `tol_s` seconds (0.3, 0.4 — the primary — and 0.5 s). Edge rests (a rest starting at
  frame 0 or ending at n) are also reported apart.
- whether the glove agrees with a rest's label ([`glove_rest_flags`]): NinaPro's rests are
  labelled from the EMG, and the glove can still move in a labelled rest or be still well
  before it starts. A rest counts as agreeing when the frames whose 15-D point lies within
  GLOVE_REST_RADIUS_MM of the rest's median posture make a run with IoU ≥ 0.5 with it, so a
  segmentation that finds that still run would find the rest. "Rests found where the glove
  agrees" pools the found ones among those.
"""
import numpy as np

FOUND_IOU = 0.5
TOLERANCES_S = (0.3, 0.4, 0.5)
PRIMARY_TOL_S = 0.4


def partition(cuts, n):
    b = [0] + [c for c in cuts if 0 < c < n] + [n]
    return [(b[k], b[k + 1]) for k in range(len(b) - 1) if b[k + 1] > b[k]]


def iou(a, b):
    inter = min(a[1], b[1]) - max(a[0], b[0])
    if inter <= 0:
        return 0.0
    return inter / ((a[1] - a[0]) + (b[1] - b[0]) - inter)


def reference_cuts(annotation, n):
    """The boundaries of the annotation's segments (labels starting with '.') inside (0, n)."""
    return sorted({p for a, b, lab in annotation if lab.startswith('.') for p in (a, b) if 0 < p < n})


# R·√15 at the paper's R = 4.25 mm: the stacked radius r = R·√N per frame (docs/method.md §3).
GLOVE_REST_RADIUS_MM = 4.25 * 15 ** 0.5


def matched_cut_loc(ref_cuts, cuts, n):
    """Mean distance of each reference cut to its partner when every computed cut serves at most
    one of them: the order-preserving matching of least total distance (on a line an optimal
    matching never crosses), a reference cut without a partner taking its distance to the nearer
    border (the borders serve any number)."""
    m, k = len(ref_cuts), len(cuts)
    if not m:
        return 0.0
    inf = float('inf')
    # d[i][j]: least cost of the first i reference cuts with the first j computed cuts
    d = [[inf] * (k + 1) for _ in range(m + 1)]
    d[0] = [0.0] * (k + 1)
    for i in range(1, m + 1):
        r = ref_cuts[i - 1]
        border = min(r, n - r)
        for j in range(k + 1):
            best = d[i - 1][j] + border
            if j:
                best = min(best, d[i][j - 1], d[i - 1][j - 1] + abs(r - cuts[j - 1]))
            d[i][j] = best
    return d[m][k] / m


def glove_rest_flags(points_mm, rests, radius_mm=GLOVE_REST_RADIUS_MM):
    """Per labelled rest `(start0, end0_excl)`, 1 when the glove agrees with the label (module docs):
    the run of frames within `radius_mm` of the rest's median 15-D posture that holds most of the
    rest's frames has IoU ≥ FOUND_IOU with it. `points_mm`: n × 15 array (mm)."""
    x = np.asarray(points_mm, dtype=float)
    n = len(x)
    flags = []
    for a, b in rests:
        if b <= a or b > n:
            flags.append(0)
            continue
        close = np.linalg.norm(x - np.median(x[a:b], axis=0), axis=1) <= radius_mm
        edges = np.flatnonzero(np.diff(np.concatenate(([0], close.astype(np.int8), [0]))))
        runs = list(zip(edges[::2], edges[1::2]))  # half-open runs of close frames
        inside = [max(0, min(j, b) - max(i, a)) for i, j in runs]
        k = int(np.argmax(inside)) if runs else 0
        flags.append(int(bool(runs) and inside[k] > 0 and iou((a, b), (int(runs[k][0]), int(runs[k][1]))) >= FOUND_IOU))
    return flags


def trial_measures(annotation, n, seg_1based, cuts, rate_hz, glove_flags=None):
    """`annotation`: [(start0, end0_excl, label)]; `seg_1based`: [[a, b]] inclusive;
    `cuts`: computed cut positions; `rate_hz`: the trial's nominal rate; `glove_flags`: per
    labelled rest whether the glove agrees with it ([`glove_rest_flags`]), if known."""
    ref_cuts = reference_cuts(annotation, n)
    cuts = sorted(set(cuts))
    ref_iv = partition(ref_cuts, n)
    comp_iv = partition(cuts, n)
    ou = [max([iou(r, c) for c in comp_iv] + [0.0]) for r in ref_iv]
    closest = [min(cuts + [0, n], key=lambda c: (abs(r - c), c)) for r in ref_cuts]
    cl = [abs(c - r) for r, c in zip(ref_cuts, closest)]
    segs = [(a - 1, b) for a, b in seg_1based]
    out = {
        'frames': n,
        'rate_hz': rate_hz,
        'overlap_union': float(np.mean(ou)) if ou else 0.0,
        'cut_loc_frames': float(np.mean(cl)) if cl else 0.0,
        'cut_loc_ms': (float(np.mean(cl)) / rate_hz * 1000.0) if cl else 0.0,
        'cut_loc_matched_frames': matched_cut_loc(ref_cuts, cuts, n),
        'cuts': len(cuts),
        'ref_cuts': len(ref_cuts),
        'cuts_abs_err': abs(len(cuts) - len(ref_cuts)),
        'cut_loc_per_ref_cut': [int(x) for x in cl],
        'cut_off_per_ref_cut': [int(c - r) for r, c in zip(ref_cuts, closest)],
    }
    rests = [(a, b) for a, b, lab in annotation if lab == '.rest']
    if rests:
        best = [max([iou(r, s) for s in segs] + [0.0]) for r in rests]
        out['rests'] = len(rests)
        out['rest_best_iou'] = float(np.mean(best))
        out['rests_found'] = float(np.mean([b >= FOUND_IOU for b in best]))
        bounds = [p for a, b in rests for p in (a, b) if 0 < p < n]
        for tol in TOLERANCES_S:
            key = f'rest_bound_within_{tol:g}s'
            if bounds:
                out[key] = float(np.mean([min(abs(p - c) for c in cuts + [-10 ** 9]) <= tol * rate_hz for p in bounds]))
        if bounds:
            err = [min(abs(p - c) for c in cuts + [0, n]) / rate_hz for p in bounds]
            out['rest_bound_err_s'] = float(np.mean(err))
        out['rest_found_flags'] = [int(b >= FOUND_IOU) for b in best]
        if glove_flags is not None and len(glove_flags) == len(rests):
            out['rest_glove_flags'] = list(glove_flags)
            out['rests_glove_n'] = sum(glove_flags)
            out['rests_glove_found_n'] = sum(g and b >= FOUND_IOU for g, b in zip(glove_flags, best))
        edge = [(k, r) for k, r in enumerate(rests) if r[0] == 0 or r[1] == n]
        if edge:
            out['edge_rests_found'] = float(np.mean([best[k] >= FOUND_IOU for k, _ in edge]))
            out['edge_rest_best_iou'] = float(np.mean([best[k] for k, _ in edge]))
        inner = [k for k, r in enumerate(rests) if not (r[0] == 0 or r[1] == n)]
        if inner:
            out['inner_rests_found'] = float(np.mean([best[k] >= FOUND_IOU for k in inner]))
    return out


# The selection score of the leave-one-person-out mode (README): overlap union minus 0.5 per
# second of mean cut localisation minus 0.05 per cut too many or too few. Seconds, not
# frames, so one candidate scores the same trial alike at any rate. On the NinaPro sets, whose
# labels do not split a movement into go / hold / return (a correct segmentation has about
# twice the reference's cuts), the score is the rests': mean best IoU of the labelled rests
# minus 0.5 per second of mean rest-boundary error.
RATE_SAME_S = 0.0334  # "the same cuts": the same number, each within 33 ms (two frames at 60 Hz)


def same_cuts(a, b):
    """Two cut lists (times, s): (the same number of cuts, and each within RATE_SAME_S)."""
    n = len(a) == len(b)
    return n, n and all(abs(x - y) <= RATE_SAME_S for x, y in zip(a, b))


SCORE_CL_PER_S = 0.5
SCORE_CUT = 0.05


def selection_score(m, set_name=''):
    if set_name.startswith('ninapro') and 'rest_best_iou' in m:
        return m['rest_best_iou'] - SCORE_CL_PER_S * m.get('rest_bound_err_s', 0.0)
    return m['overlap_union'] - SCORE_CL_PER_S * m['cut_loc_ms'] / 1000.0 - SCORE_CUT * m['cuts_abs_err']


# Summaries: for each measure the mean over trials and the "worst decile": the mean of the
# worst tenth of the trials (at least one) — the lowest values for higher-is-better measures,
# the highest for lower-is-better ones.
HIGHER_BETTER = {'overlap_union', 'rest_best_iou', 'rests_found', 'edge_rests_found', 'inner_rests_found',
                 'edge_rest_best_iou', 'score', *(f'rest_bound_within_{t:g}s' for t in TOLERANCES_S)}


def worst_decile(values, higher_better):
    v = np.sort(np.asarray(values, dtype=float))
    if not len(v):
        return None
    k = max(1, int(np.ceil(len(v) / 10)))
    return float(v[:k].mean() if higher_better else v[-k:].mean())


def summarise(rows, keys):
    out = {'trials': len(rows)}
    for key in keys:
        vals = [r[key] for r in rows if r.get(key) is not None]
        if not vals:
            continue
        out[key] = {'mean': float(np.mean(vals)), 'worst_decile': worst_decile(vals, key in HIGHER_BETTER), 'n': len(vals)}
    return out
