"""The data sets of the accuracy suite (bench/accuracy/README.md). Every builder returns a
list of `Source(set, trial, person, path-or-Trial)`; nothing here writes into the repository.

- `graspdb14`: the one annotated real GraspDB14 trial (read from ../shared).
- `ninapro-trials`: the 40 converted NinaPro DB1 single repetitions (../shared, 60 Hz).
- `ninapro-seq`: multi-repetition sequences built from the raw MAT sessions (subjects 1–3;
  by default six (subject, movement) pairs, `DEFAULT_SEQ`; all 36 on request; one sequence
  per subject and movement: its 10 repetitions with the rests between them,
  1 s of rest before the first and after the last), converted with the same calibration as
  the shipped trials (`calibrate`) and resampled 100 → 60 Hz by linear interpolation.
- `ninapro-concat`: per subject of `ninapro-trials` (10 subjects, including the 7 without
  raw sessions here) its 4 trials concatenated in name order; at each junction the 0.5 s
  around it is replaced by a linear blend labelled as a transition (`join-blend`), so the
  join is not a jump and each trial keeps its own (0.75 s) rests.
- `generated`: `handseg generate --subjects P --setup both --seed S` for several seeds; a
  person is (seed, suNN); every k-th trial of each person in name order.
"""
import csv
import dataclasses
import datetime as dt
import glob
import os
import re

import numpy as np

import graspio
import matv5

SHARED = os.path.normpath(os.path.join(os.path.dirname(__file__), '..', '..', '..', 'shared', 'data'))
GRASPDB14_TRIAL = '01_11_ex03-rad-004-grasp-su04.txt'

MOVEMENTS = ['index-flexion', 'index-extension', 'middle-flexion', 'middle-extension', 'ring-flexion',
             'ring-extension', 'little-flexion', 'little-extension', 'thumb-adduction', 'thumb-abduction',
             'thumb-flexion', 'thumb-extension']

# NinaPro DB1 CyberGlove II counts → radians, as `ninapro-db1/trials/` were converted (README
# there; reproduced from the raw sessions to 1e-5 rad by least squares on subjects 1–3, see
# `check_calibration`): value = GAIN · (count − the subject's median count over restimulus
# == 0) + REST_POSE, per NinaPro column (= GraspDB14 column, skipping GraspDB14's 7 = I-AA).
GAIN = np.array([0.0155, 0.0155, 0.0155, 0.008, -0.0155, -0.0155, -0.008, -0.0155, -0.0155, -0.008, -0.008,
                 -0.0155, -0.0155, -0.008, -0.008, -0.0155, -0.0155, -0.008, -0.008, 0.0079, -0.0152, -0.0152])
REST_POSE = np.array([-0.811, 0.419, -0.118, -0.648, -0.118, -0.406, -0.016, -0.04, -0.307, -0.022, -0.04,
                      -0.087, -0.409, -0.016, -0.094, 0.027, -0.303, -0.022, -0.153, -0.194, -0.331, 0.13])
NATIVE_HZ = 100.0
RATE_HZ = 60.0


@dataclasses.dataclass
class Source:
    set: str
    trial: str  # file name of the trial
    person: str
    path: str = None  # a file to read …
    built: object = None  # … or an already built graspio.Trial

    def load(self):
        return self.built if self.built is not None else graspio.read(self.path)


def graspdb14():
    p = os.path.join(SHARED, 'graspdb14', GRASPDB14_TRIAL)
    if not os.path.exists(p):
        return []
    return [Source('graspdb14', GRASPDB14_TRIAL, 'graspdb14-su04', path=p)]


def _ninapro_trial_files():
    return sorted(glob.glob(os.path.join(SHARED, 'ninapro-db1', 'trials', 'npdb1_*.txt')))


def ninapro_trials(limit=None):
    out = []
    for p in _ninapro_trial_files():
        if p.endswith('_annot.txt'):
            continue
        name = os.path.basename(p)
        subj = re.search(r'_s(\d+)_', name).group(1)
        out.append(Source('ninapro-trials', name, f'ninapro-s{subj}', path=p))
    return out[:limit] if limit else out


def _runs(labels):
    """[(start, end_exclusive, value)] of the runs of equal values."""
    change = np.flatnonzero(np.diff(labels)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(labels)]])
    return [(int(a), int(b), int(labels[a])) for a, b in zip(starts, ends)]


_RAW_CACHE = {}


def _raw(subject):
    if subject not in _RAW_CACHE:
        p = os.path.join(SHARED, 'ninapro-db1', 'raw', f'S{subject}_A1_E1.mat')
        d = matv5.load(p)
        glove = d['glove']
        rest = d['restimulus'].ravel() == 0
        med = np.median(glove[rest], axis=0)
        rad22 = GAIN[None, :] * (glove - med[None, :]) + REST_POSE[None, :]
        rad23 = np.insert(rad22, 7, 0.0, axis=1)
        _RAW_CACHE[subject] = (rad23, d['restimulus'].ravel().astype(int))
    return _RAW_CACHE[subject]


def raw_subjects():
    return sorted(int(m.group(1)) for p in glob.glob(os.path.join(SHARED, 'ninapro-db1', 'raw', 'S*_A1_E1.mat'))
                  if (m := re.search(r'S(\d+)_A1_E1', p)))


def _native_window(rad, stim, n0, n1, name, move_label):
    """A 60 Hz Trial from native frames [n0, n1) (linear interpolation, labels by the nearest
    native frame) with the annotation from the runs of `stim`."""
    n = int(np.floor((n1 - 1 - n0) * RATE_HZ / NATIVE_HZ)) + 1
    pos = n0 + np.arange(n) * NATIVE_HZ / RATE_HZ
    idx = np.arange(len(rad))
    angles = np.stack([np.interp(pos, idx, rad[:, j]) for j in range(rad.shape[1])], 1)
    lab = stim[np.clip(np.round(pos).astype(int), 0, len(stim) - 1)]
    ann = [(a, b, '.rest' if v == 0 else f'move-{move_label(v)}') for a, b, v in _runs(lab)]
    start = dt.datetime(2014, 7, 28) + dt.timedelta(seconds=n0 / NATIVE_HZ)
    return graspio.Trial(name, angles, np.arange(n) / RATE_HZ, start, np.ones(n, dtype=int), ann)


def check_calibration():
    """Max |difference| (rad) between the shipped trials of the raw subjects and the same
    windows converted here: the calibration is the shipped one when this is ~1e-5."""
    worst = 0.0
    man = os.path.join(SHARED, 'ninapro-db1', 'trials', 'manifest.csv')
    subjects = set(raw_subjects())
    for row in csv.DictReader(open(man)):
        s = int(row['subject'])
        if s not in subjects:
            continue
        rad, stim = _raw(s)
        t = _native_window(rad, stim, int(row['native_start']), int(row['native_end_excl']), row['file'], str)
        ref = graspio.read(os.path.join(SHARED, 'ninapro-db1', 'trials', row['file']), annotation=False)
        k = min(t.n, ref.n)
        worst = max(worst, float(np.abs(t.angles[:k] - ref.angles[:k]).max()))
    return worst


# The default sequences: two movements per raw subject, six fingers' worth (the Vögele
# baseline's full neighbour lists cost ~7 s per 80 s sequence, so not all 36 by default).
DEFAULT_SEQ = [(1, 1), (1, 7), (2, 3), (2, 9), (3, 5), (3, 11)]


def ninapro_seq(pairs=None, reps=None):
    """Sequences for the (subject, movement) `pairs` (default `DEFAULT_SEQ`; 'all': 36);
    `reps`: only the first that many repetitions (the smoke run's short sequences)."""
    if pairs == 'all':
        pairs = [(s, m) for s in raw_subjects() for m in range(1, 13)]
    pairs = pairs or DEFAULT_SEQ
    out = []
    have = set(raw_subjects())
    for s, m in pairs:
        if s not in have:
            continue
        rad, stim = _raw(s)
        idx = np.flatnonzero(stim == m)
        if not len(idx):
            continue
        runs = [r for r in _runs((stim == m).astype(int)) if r[2] == 1]
        if reps:
            runs = runs[:reps]
        n0 = max(0, runs[0][0] - int(NATIVE_HZ))
        n1 = min(len(stim), runs[-1][1] + int(NATIVE_HZ))
        name = f'npdb1seq_s{s:02d}_e1_m{m:02d}_r01-{len(runs):02d}.txt'
        t = _native_window(rad, stim, n0, n1, name, lambda v: MOVEMENTS[v - 1])
        out.append(Source('ninapro-seq', name, f'ninapro-s{s:02d}', built=t))
    return out


JOIN_BLEND_S = 0.5


def _concat(trials, name):
    """The trials one after the other; at each junction the last w frames of one and the first
    w of the next (w = JOIN_BLEND_S / 2) become a linear blend labelled `join-blend` (a
    transition: the two trials' rest poses differ by up to 0.5 rad, so the join is a real
    change of pose, not part of a rest)."""
    angles, ann = [], []
    pos = 0
    w = int(round(JOIN_BLEND_S * RATE_HZ / 2))
    for k, t in enumerate(trials):
        a = t.angles.copy()
        tann = list(t.annotation)
        if k > 0:
            prev = angles[-1]
            left, right = prev[-w - 1], a[w]
            ramp = np.linspace(0, 1, 2 * w + 2)[1:-1, None]
            blend = left[None, :] * (1 - ramp) + right[None, :] * ramp
            prev[-w:] = blend[:w]
            a[:w] = blend[w:]
            s0, e0, lab0 = ann[-1]
            ann[-1] = (s0, e0 - w, lab0)
            ann.append((e0 - w, pos + w, 'join-blend'))
            s1, e1, lab1 = tann[0]
            tann[0] = (w, e1, lab1)
        angles.append(a)
        ann += [(pos + s, pos + e, lab) for s, e, lab in tann]
        pos += t.n
    angles = np.concatenate(angles)
    n = len(angles)
    return graspio.Trial(name, angles, np.arange(n) / RATE_HZ, trials[0].start, np.ones(n, dtype=int), ann)


def ninapro_concat(limit=None):
    by = {}
    for src in ninapro_trials():
        by.setdefault(src.person, []).append(src)
    out = []
    for person, srcs in sorted(by.items()):
        trials = [s.load() for s in srcs]
        subj = person.split('-s')[-1]
        name = f'npdb1cat_s{subj}_e1_{len(trials)}trials.txt'
        out.append(Source('ninapro-concat', name, person, built=_concat(trials, name)))
    return out[:limit] if limit else out


def generated(folder, seed, every=1, per_person=None):
    """The generated trials in `folder` (from `handseg generate … --seed seed`), every
    `every`-th of each person in name order (then at most `per_person`)."""
    by = {}
    for p in sorted(glob.glob(os.path.join(folder, '*.txt'))):
        if p.endswith('_annot.txt'):
            continue
        m = re.search(r'-su(\d+)\.txt$', p)
        by.setdefault(m.group(1) if m else '00', []).append(p)
    out = []
    for su, paths in sorted(by.items()):
        pick = paths[::every]
        if per_person:
            pick = pick[:per_person]
        out += [Source('generated', os.path.basename(p), f'gen-seed{seed}-su{su}', path=p) for p in pick]
    return out
