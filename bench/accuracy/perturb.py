"""Perturbations of an annotated trial. Each takes a `graspio.Trial` and a
`numpy.random.Generator` and returns a new trial with its annotation adjusted.

| kind | what |
|---|---|
| `none` | the trial as it is |
| `timewarp` | every annotated phase resampled on its own by a factor drawn from U(0.6, 1.6) (linear interpolation inside the phase); timestamps rewritten at the file's rate |
| `warp-smooth` | a continuous random time warp: local speed exp(0.5 · g(t)), g a sum of three random sinusoids (periods U(0.5, 3) s, unit variance), so phases speed up and slow down within themselves; timestamps at the file's rate |
| `crop-edge` | the first rest (variant 0 mod 3), the last rest (1 mod 3) or both (2 mod 3) cropped to U(0.25, 0.5) s, keeping the frames next to the transition; a rest already shorter is left; original timestamps kept |
| `rate-30`, `rate-100`, `rate-120` | resampled to that rate on the time axis (linear interpolation between the recorded timestamps, so jitter and gaps are honoured), timestamps k / rate; a cut at the midpoint time between two frames goes to the first new frame after that time |
| `drift` | per sensor: constant offset U(−0.04, 0.04) rad + linear drift reaching U(−0.03, 0.03) rad at the end + sinusoid of amplitude U(0, 0.02) rad, period U(2, 8) s, random phase |
| `drop` | isolated frames removed (each interior frame with probability 0.04, never two neighbours, never the first or last), timestamps kept so the gaps show |

All changes are deterministic given the generator; the annotation stays a tiling of the
trial in 0-based half-open intervals.
"""
import zlib

import numpy as np

KINDS = ['none', 'timewarp', 'warp-smooth', 'crop-edge', 'rate-30', 'rate-100', 'rate-120', 'drift', 'drop']
# Bumped when a perturbation's output changes (part of every cache key).
VERSION = 1

WARP_RANGE = (0.6, 1.6)
# warp-smooth: local speed exp(SMOOTH_SIGMA · g(t)), g a sum of SMOOTH_TERMS sinusoids of
# unit total variance with periods U(SMOOTH_PERIOD_S): speeds mostly within 0.5–2×.
SMOOTH_SIGMA = 0.5
SMOOTH_TERMS = 3
SMOOTH_PERIOD_S = (0.5, 3.0)
CROP_RANGE_S = (0.25, 0.5)
DRIFT_OFFSET = 0.04
DRIFT_LINEAR = 0.03
DRIFT_SINE = 0.02
DRIFT_PERIOD_S = (2.0, 8.0)
DROP_P = 0.04


def _bounds(ann):
    return [a for a, _, _ in ann] + [ann[-1][1]]


def _bounds_at(annotation, t, tn):
    """The annotation's phase boundaries on new frame times `tn` (old frame times `t`): a cut
    between old frames p−1 and p sits at their midpoint time and goes before the first new
    frame at or after that time; every phase keeps at least one frame."""
    n = len(tn)
    bounds = [0]
    for p in _bounds(annotation)[1:-1]:
        bounds.append(int(np.searchsorted(tn, 0.5 * (t[p - 1] + t[p]))))
    bounds.append(n)
    for k in range(1, len(bounds) - 1):
        bounds[k] = min(max(bounds[k], bounds[k - 1] + 1), n - (len(bounds) - 1 - k))
    return bounds


def _relabel(ann, bounds):
    return [(bounds[k], bounds[k + 1], lab) for k, (_, _, lab) in enumerate(ann)]


def timewarp(tr, rng, variant=0):
    rate = tr.rate_hz()
    pieces = []
    bounds = [0]
    factors = []
    for a, b, _ in tr.annotation:
        length = b - a
        f = rng.uniform(*WARP_RANGE)
        factors.append(f)
        new = max(1, int(round(length * f)))
        # sample centres of the new frames mapped into the old phase
        pos = a + (np.arange(new) + 0.5) * length / new - 0.5
        pos = np.clip(pos, a, b - 1)
        idx = np.arange(a, b)
        pieces.append(np.stack([np.interp(pos, idx, tr.angles[a:b, j]) for j in range(tr.angles.shape[1])], 1))
        bounds.append(bounds[-1] + new)
    angles = np.concatenate(pieces)
    n = len(angles)
    sw = np.full(n, int(np.bincount(tr.switch - tr.switch.min()).argmax() + tr.switch.min()))
    out = tr.replace(angles=angles, time_s=np.arange(n) / rate, switch=sw, annotation=_relabel(tr.annotation, bounds))
    return out, {'factors': [round(f, 4) for f in factors]}


def warp_smooth(tr, rng, variant=0):
    """A continuous random time warp: the new frame k (at k / rate) shows the original
    motion at time s_k, s_0 = 0, s_{k+1} = s_k + v_k / rate with the local speed
    v_k = exp(SMOOTH_SIGMA · g(k / rate)), g a sum of random sinusoids; so a phase gets
    faster or slower within itself, not by one factor. Angles by linear interpolation on the
    recorded timestamps; each boundary (at the midpoint time of its two frames) moves to the
    first new frame whose s is at or after it."""
    rate = tr.rate_hz()
    t = tr.time_s
    per = rng.uniform(*SMOOTH_PERIOD_S, SMOOTH_TERMS)
    ph = rng.uniform(0, 2 * np.pi, SMOOTH_TERMS)
    amp = np.sqrt(2.0 / SMOOTH_TERMS)  # each sinusoid has variance amp² / 2
    s = [0.0]
    while s[-1] < t[-1]:
        k = len(s) - 1
        g = amp * np.sin(2 * np.pi * (k / rate) / per + ph).sum()
        s.append(s[-1] + np.exp(SMOOTH_SIGMA * g) / rate)
    s = np.minimum(np.array(s), t[-1])
    n = len(s)
    angles = np.stack([np.interp(s, t, tr.angles[:, j]) for j in range(tr.angles.shape[1])], 1)
    bounds = _bounds_at(tr.annotation, t, s)
    sw = np.full(n, int(np.bincount(tr.switch - tr.switch.min()).argmax() + tr.switch.min()))
    speeds = np.diff(s) * rate
    out = tr.replace(angles=angles, time_s=np.arange(n) / rate, switch=sw, annotation=_relabel(tr.annotation, bounds))
    return out, {'periods_s': [round(x, 3) for x in per], 'speed_min': round(float(speeds.min()), 3),
                 'speed_max': round(float(speeds.max()), 3)}


def crop_edge(tr, rng, variant=0):
    rate = tr.rate_hz()
    mode = ['first', 'last', 'both'][variant % 3]
    ann = list(tr.annotation)
    lo, hi = 0, tr.n
    info = {'mode': mode}
    if mode in ('first', 'both') and ann[0][2] == '.rest':
        d = rng.uniform(*CROP_RANGE_S)
        keep = max(1, int(round(d * rate)))
        length = ann[0][1] - ann[0][0]
        if keep < length:
            lo = length - keep
        info['first_s'] = round(d, 4)
        info['first_frames'] = min(keep, length)
    if mode in ('last', 'both') and ann[-1][2] == '.rest':
        d = rng.uniform(*CROP_RANGE_S)
        keep = max(1, int(round(d * rate)))
        length = ann[-1][1] - ann[-1][0]
        if keep < length:
            hi = tr.n - (length - keep)
        info['last_s'] = round(d, 4)
        info['last_frames'] = min(keep, length)
    new_ann = []
    for a, b, lab in ann:
        a2, b2 = max(a, lo) - lo, min(b, hi) - lo
        if b2 > a2:
            new_ann.append((a2, b2, lab))
    t = tr.time_s[lo:hi] - tr.time_s[lo]
    import datetime as dt
    start = tr.start + dt.timedelta(seconds=float(tr.time_s[lo]))
    return tr.replace(angles=tr.angles[lo:hi], time_s=t, switch=tr.switch[lo:hi], start=start, annotation=new_ann), info


def crop_to(tr, first_s=None, last_s=None):
    """Deterministic crop of the first / last rest to the given seconds (failure-class check)."""
    rate = tr.rate_hz()
    lo, hi = 0, tr.n
    if first_s is not None:
        length = tr.annotation[0][1]
        keep = max(1, int(round(first_s * rate)))
        lo = max(0, length - keep)
    if last_s is not None:
        length = tr.annotation[-1][1] - tr.annotation[-1][0]
        keep = max(1, int(round(last_s * rate)))
        hi = tr.n - max(0, length - keep)
    new_ann = [(max(a, lo) - lo, min(b, hi) - lo, lab) for a, b, lab in tr.annotation if min(b, hi) > max(a, lo)]
    import datetime as dt
    return tr.replace(angles=tr.angles[lo:hi], time_s=tr.time_s[lo:hi] - tr.time_s[lo], switch=tr.switch[lo:hi],
                      start=tr.start + dt.timedelta(seconds=float(tr.time_s[lo])), annotation=new_ann)


def resample(tr, rate):
    t = tr.time_s
    n = int(np.floor(t[-1] * rate + 1e-9)) + 1
    tn = np.arange(n) / rate
    angles = np.stack([np.interp(tn, t, tr.angles[:, j]) for j in range(tr.angles.shape[1])], 1)
    bounds = _bounds_at(tr.annotation, t, tn)
    sw = np.interp(tn, t, tr.switch).round().astype(int)
    return tr.replace(angles=angles, time_s=tn, switch=sw, annotation=_relabel(tr.annotation, bounds)), {'rate_hz': rate}


def drift(tr, rng, variant=0):
    m = tr.angles.shape[1]
    t = tr.time_s
    dur = max(t[-1], 1e-9)
    off = rng.uniform(-DRIFT_OFFSET, DRIFT_OFFSET, m)
    lin = rng.uniform(-DRIFT_LINEAR, DRIFT_LINEAR, m)
    amp = rng.uniform(0, DRIFT_SINE, m)
    per = rng.uniform(*DRIFT_PERIOD_S, m)
    ph = rng.uniform(0, 2 * np.pi, m)
    add = off[None, :] + lin[None, :] * (t[:, None] / dur) + amp[None, :] * np.sin(2 * np.pi * t[:, None] / per[None, :] + ph[None, :])
    return tr.replace(angles=tr.angles + add), {'max_abs_rad': round(float(np.abs(add).max()), 4)}


def drop(tr, rng, variant=0):
    n = tr.n
    pick = rng.random(n) < DROP_P
    pick[0] = pick[-1] = False
    for i in range(1, n):  # isolated: never two neighbours
        if pick[i] and pick[i - 1]:
            pick[i] = False
    keep = ~pick
    # never empty a phase
    for a, b, _ in tr.annotation:
        if not keep[a:b].any():
            keep[a] = True
    newpos = np.cumsum(keep) - keep  # new index of each old frame (for kept ones)
    bounds = [0] + [int(newpos[p]) if p < n else int(keep.sum()) for p in _bounds(tr.annotation)[1:]]
    bounds[-1] = int(keep.sum())
    return tr.replace(angles=tr.angles[keep], time_s=tr.time_s[keep], switch=tr.switch[keep],
                      annotation=_relabel(tr.annotation, bounds)), {'dropped': int((~keep).sum())}


def apply(tr, kind, seed, variant=0):
    """(perturbed trial, info) for `kind` with a generator seeded from (seed, variant)."""
    rng = np.random.default_rng([seed, variant, zlib.crc32(kind.encode())])
    if kind == 'none':
        return tr, {}
    if kind == 'timewarp':
        return timewarp(tr, rng, variant)
    if kind == 'warp-smooth':
        return warp_smooth(tr, rng, variant)
    if kind == 'crop-edge':
        return crop_edge(tr, rng, variant)
    if kind.startswith('rate-'):
        return resample(tr, float(kind[5:]))
    if kind == 'drift':
        return drift(tr, rng, variant)
    if kind == 'drop':
        return drop(tr, rng, variant)
    if kind.startswith('crop-first-'):  # the failure-class sweep: first rest cut to that many s
        return crop_to(tr, first_s=float(kind[len('crop-first-'):])), {'first_s': float(kind[len('crop-first-'):])}
    if kind.startswith('crop-last-'):
        return crop_to(tr, last_s=float(kind[len('crop-last-'):])), {'last_s': float(kind[len('crop-last-'):])}
    raise ValueError(f'unknown perturbation {kind}')
