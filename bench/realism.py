#!/usr/bin/env python3
"""Realism two-sample test: can a classifier tell generated glove data
from real recordings?

    bench/.venv/bin/python bench/realism.py            # full run (GraspDB14 + West), ~5–10 min on 2 shared cores
    bench/.venv/bin/python bench/realism.py --smoke    # < 1 min: fewer trials/trees/bootstraps
    npm run bench:realism[:smoke]                      # the same through npm

What it does (bench/REALISM.md has the full description):
  real sets    GraspDB14's real trials (../shared/data/graspdb14, `*_annot.txt` skipped, the
               calibration stream `00_calib-*` left out unless --include-calib) and the West &
               Hogan reach-to-grasp recordings (../shared/data/west-r2g/raw, each take resampled
               to 60 Hz on its own time vector; linear interpolation by default).
  generated    `handseg generate --subjects 2 --setup both --seed 5` (cached under bench/.cache).
  windows      --window s long every --hop s at 60 Hz, never across a take or a trial.
  features     dynamics (per sensor: sd of frame steps, share of unchanged steps |Δ| < 1e-6 rad,
               mean |2nd difference|, five largest |Δ|; the summed speed Σ|Δ|: mean and band
               powers), postures (per sensor mean and range, six pairwise correlations), both.
  classifier   random forest (200 trees, n_jobs=1, balanced class weights); fold k holds out
               real group k (a GraspDB14 recording; a West subject by default) and 1/K of the
               generated trials (whole trials, dealt per person and set-up).
  AUC          pooled over the out-of-fold scores, with a 95 % bootstrap interval that
               resamples real groups and generated trials (not windows); per-fold AUCs too.
  report       top separating features: impurity importance (mean over folds), the pooled
               AUC lost when the feature is permuted within each test fold, the feature's own
               AUC (> 0.5: real larger), real vs generated medians. Plus the glove-dynamics
               statistics a generator change should match (unchanged share, smallest step,
               step percentiles, quiet-window tremor).
"""
from __future__ import annotations

import os

# One thread everywhere (the machine is shared): before numpy loads.
for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse
import datetime as _dt
import hashlib
import json
import platform
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BENCH = ROOT / "bench"
CACHE = BENCH / ".cache" / "realism"
FEATURE_VERSION = 3  # bump when a feature definition changes (invalidates the cache)

N_SENSORS = 23
SENSOR_NAMES = [
    "T-TMCJ", "T-MCPJ", "T-IPJ", "TI-AA", "I-MCPJ", "I-PIPJ", "I-DIPJ", "I-AA", "M-MCPJ",
    "M-PIPJ", "M-DIPJ", "MI-AA", "R-MCPJ", "R-PIPJ", "R-DIPJ", "RM-AA", "L-MCPJ", "L-PIPJ",
    "L-DIPJ", "LR-AA", "P-Arch", "W-FE", "W-AA",
]
#: Columns the database derives from others (DIPs from PIPs; the four abductions from three
#: relative sensors) — kept as features, but their dynamics follow their sources.
DERIVED = {6, 7, 10, 11, 14, 15, 18, 19}
#: Grid steps (rad) of the measured columns in GraspDB14 (wasm/src/synth/sensor.rs,
#: GRID_STEP_RAD); only used to express steps in grid units in the glove statistics.
GRID_STEP_RAD = [
    0.01584, 0.01459, 0.01427, 0.00502, 0.01616, 0.01459, 0.0, 0.0, 0.01725, 0.01804, 0.0, 0.0,
    0.01757, 0.01788, 0.0, 0.0, 0.01663, 0.01820, 0.0, 0.0, 0.00910, 0.00863, 0.00392,
]
UNCHANGED_EPS = 1e-6  # a step counts as "unchanged" when |Δ| < 1e-6 rad (files have 5 decimals)
SPEED_BANDS_HZ = [(0.5, 2.0), (2.0, 4.0), (4.0, 8.0), (8.0, 12.0), (12.0, 20.0), (20.0, 30.01)]
#: Pairs for the posture correlations (within a window; 0 when a sensor is constant).
CORR_PAIRS = [(1, 2), (4, 5), (8, 9), (4, 8), (12, 16), (21, 22)]


# ----------------------------------------------------------------------------------------
# data


@dataclass
class Recording:
    """One recording: its group (the unit held out and resampled), and its takes at 60 Hz."""

    name: str
    group: str
    segments: list  # list of (n, 23) float arrays at the analysis rate
    info: dict = field(default_factory=dict)


def read_graspdb14(path: Path) -> np.ndarray:
    """A GraspDB14 trial: rows `YYYY MM DD hh mm ss.sss switch a0 … a22`; returns n × 23 rad."""
    rows = []
    with open(path) as f:
        for line in f:
            if not line.strip() or line.startswith("#"):
                continue
            parts = line.split()
            if len(parts) != 30:
                raise ValueError(f"{path}: expected 30 columns, got {len(parts)}")
            rows.append(parts[7:])
    return np.asarray(rows, dtype=float)


def graspdb14_files(d: Path, include_calib: bool, exclude=()) -> list[Path]:
    out = []
    for p in sorted(d.glob("*.txt")):
        if p.name.endswith("_annot.txt"):
            continue
        if "calib" in p.name and not include_calib:
            continue
        if any(x in p.name for x in exclude):
            continue
        out.append(p)
    return out


def load_graspdb14_real(d: Path, include_calib: bool, exclude=()) -> list[Recording]:
    # Frames are taken as 60 Hz samples: the stamps come from a coarse 15.625 ms clock
    # (steps of 15/16/31/32 ms) while the glove samples at 60 Hz, so resampling on the stamps
    # would only add interpolation artefacts. The generator writes the same clock.
    return [Recording(p.name, p.name, [read_graspdb14(p)], {"file": p.name}) for p in graspdb14_files(d, include_calib, exclude)]


def subject_of(name: str) -> str:
    stem = name.rsplit("-su", 1)
    return "su" + stem[1].split(".")[0] if len(stem) == 2 else "?"


def load_generated(d: Path, every: int = 1) -> list[Recording]:
    files = [p for p in sorted(d.glob("*.txt")) if not p.name.endswith("_annot.txt")]
    files = files[::every]
    out = []
    for p in files:
        setup = "controlled" if "_ex03-" in p.name else "uncontrolled"
        out.append(Recording(p.name, p.name, [read_graspdb14(p)], {"person": subject_of(p.name), "setup": setup}))
    return out


def resample(t: np.ndarray, x: np.ndarray, rate: float, mode: str) -> np.ndarray:
    """One take on a uniform `rate` grid from its first to its last time."""
    n = int(np.floor((t[-1] - t[0]) * rate)) + 1
    grid = t[0] + np.arange(n) / rate
    if mode == "linear":
        return np.column_stack([np.interp(grid, t, x[:, c]) for c in range(x.shape[1])])
    if mode == "previous":  # sample-and-hold: what a 60 Hz poll of the glove would read
        idx = np.clip(np.searchsorted(t, grid + 1e-9, side="right") - 1, 0, len(t) - 1)
        return x[idx]
    raise ValueError(mode)


def west_recordings(d: Path):
    """Yields (subject, object, takes) for the 35 West recordings in `d`, 1-based, each take a
    (times s, n × 23 rad) pair: the time restarts at each take, so they are split there (a
    one-frame jump between takes)."""
    from scipy.io import loadmat

    X = loadmat(d / "X_R2G_SUBJECTbyOBJECT_raw.mat")["X_R2G_SUBJECTbyOBJECT"]
    T = loadmat(d / "t_R2G_SUBJECTbyOBJECT_raw.mat")["t_R2G_SUBJECTbyOBJECT"]
    for s in range(X.shape[0]):
        for o in range(X.shape[1]):
            x = np.asarray(X[s, o], dtype=float)
            t = np.asarray(T[s, o], dtype=float).ravel()
            assert x.shape == (len(t), N_SENSORS), (s, o, x.shape, t.shape)
            cuts = np.flatnonzero(np.diff(t) <= 0) + 1
            yield s + 1, o + 1, [(t[a:b], x[a:b]) for a, b in zip(np.r_[0, cuts], np.r_[cuts, len(t)])]


def load_west(d: Path, rate: float, mode: str, group_by: str, subjects=None, objects=None) -> list[Recording]:
    out = []
    for s, o, takes in west_recordings(d):
        if (subjects and s not in subjects) or (objects and o not in objects):
            continue
        takes = [(t, x) for t, x in takes if len(t) >= 3]
        segs = [resample(t, x, rate, mode) for t, x in takes]
        rates = [(len(t) - 1) / (t[-1] - t[0]) for t, _ in takes]
        name = f"west-s{s}-o{o}"
        group = f"west-s{s}" if group_by == "subject" else name
        out.append(Recording(name, group, segs, {"subject": s, "object": o, "native_hz": float(np.mean(rates)), "takes": len(segs)}))
    return out


# ----------------------------------------------------------------------------------------
# windows and features


def dynamics_names() -> list[str]:
    names = []
    for c in range(N_SENSORS):
        s = f"c{c} {SENSOR_NAMES[c]}"
        names += [f"{s} step sd", f"{s} unchanged share", f"{s} mean |2nd diff|"]
        names += [f"{s} step max{k + 1}" for k in range(5)]
    names += ["speed mean"]
    names += [f"speed log power {a:g}-{min(b, 30):g} Hz" for a, b in SPEED_BANDS_HZ]
    names += [f"speed power share {a:g}-{min(b, 30):g} Hz" for a, b in SPEED_BANDS_HZ]
    return names


def posture_names() -> list[str]:
    names = []
    for c in range(N_SENSORS):
        s = f"c{c} {SENSOR_NAMES[c]}"
        names += [f"{s} mean", f"{s} range"]
    names += [f"corr c{a}-c{b} {SENSOR_NAMES[a]}/{SENSOR_NAMES[b]}" for a, b in CORR_PAIRS]
    return names


def windows_of(seg: np.ndarray, length: int, hop: int) -> np.ndarray:
    n = seg.shape[0]
    if n < length:
        return np.empty((0, length, seg.shape[1]))
    starts = np.arange(0, n - length + 1, hop)
    return np.stack([seg[s:s + length] for s in starts])


def dynamics_features(W: np.ndarray, rate: float) -> np.ndarray:
    D = np.diff(W, axis=1)  # (nw, L-1, 23)
    A = np.abs(D)
    sd = D.std(axis=1)
    unchanged = (A < UNCHANGED_EPS).mean(axis=1)
    d2 = np.abs(np.diff(D, axis=1)).mean(axis=1)
    top5 = -np.sort(-A, axis=1)[:, :5, :]  # (nw, 5, 23), largest first
    per = np.concatenate([sd[:, None, :], unchanged[:, None, :], d2[:, None, :], top5], axis=1)  # (nw, 8, 23)
    per = per.transpose(0, 2, 1).reshape(W.shape[0], -1)  # sensor-major, 8 per sensor
    speed = A.sum(axis=2)  # (nw, L-1) summed speed (rad per frame)
    m = speed.mean(axis=1)
    x = (speed - m[:, None]) * np.hanning(speed.shape[1])[None, :]
    P = np.abs(np.fft.rfft(x, axis=1)) ** 2
    f = np.fft.rfftfreq(speed.shape[1], 1.0 / rate)
    bands = np.column_stack([P[:, (f >= a) & (f < b)].sum(axis=1) for a, b in SPEED_BANDS_HZ])
    total = bands.sum(axis=1, keepdims=True)
    share = np.where(total > 0, bands / np.where(total > 0, total, 1), 0.0)
    return np.column_stack([per, m, np.log10(bands + 1e-10), share])


def posture_features(W: np.ndarray) -> np.ndarray:
    mean = W.mean(axis=1)
    rng = W.max(axis=1) - W.min(axis=1)
    per = np.stack([mean, rng], axis=2).reshape(W.shape[0], -1)
    cors = []
    for a, b in CORR_PAIRS:
        xa = W[:, :, a] - W[:, :, a].mean(axis=1, keepdims=True)
        xb = W[:, :, b] - W[:, :, b].mean(axis=1, keepdims=True)
        den = np.sqrt((xa ** 2).sum(axis=1) * (xb ** 2).sum(axis=1))
        cors.append(np.where(den > 1e-12, (xa * xb).sum(axis=1) / np.where(den > 1e-12, den, 1), 0.0))
    return np.column_stack([per] + cors)


def featurize(recs: list[Recording], length: int, hop: int, rate: float):
    """Windows of every recording → (dyn, pos, window group index, recording index, quiet flag)."""
    dyn, pos, rec_idx = [], [], []
    for i, r in enumerate(recs):
        for seg in r.segments:
            W = windows_of(seg, length, hop)
            if len(W) == 0:
                continue
            dyn.append(dynamics_features(W, rate))
            pos.append(posture_features(W))
            rec_idx.append(np.full(len(W), i))
    if not dyn:
        return np.empty((0, len(dynamics_names()))), np.empty((0, len(posture_names()))), np.empty(0, int)
    return np.vstack(dyn), np.vstack(pos), np.concatenate(rec_idx)


def cache_key(kind: str, recs_source: list[str], params: dict) -> str:
    h = hashlib.sha256()
    h.update(json.dumps({"v": FEATURE_VERSION, "kind": kind, "params": params}, sort_keys=True).encode())
    for s in recs_source:
        p = Path(s)
        st = p.stat()
        h.update(f"{p.resolve()}|{st.st_size}|{st.st_mtime_ns}".encode())
    return h.hexdigest()[:16]


def cached_features(kind: str, sources: list[str], params: dict, load, length, hop, rate, use_cache=True):
    """Loads recordings and their window features, from bench/.cache/realism when possible."""
    key = cache_key(kind, sources, params)
    path = CACHE / f"features-{kind}-{key}.npz"
    recs = load()
    if use_cache and path.exists():
        z = np.load(path, allow_pickle=False)
        return recs, z["dyn"], z["pos"], z["rec"]
    dyn, pos, rec = featurize(recs, length, hop, rate)
    CACHE.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, dyn=dyn, pos=pos, rec=rec)
    return recs, dyn, pos, rec


# ----------------------------------------------------------------------------------------
# the test


def deal_generated(recs: list[Recording], k: int, seed: int) -> np.ndarray:
    """Fold of every generated trial: shuffled within (person, set-up), dealt round-robin."""
    rng = np.random.default_rng(seed)
    fold = np.empty(len(recs), int)
    strata: dict = {}
    for i, r in enumerate(recs):
        strata.setdefault((r.info.get("person"), r.info.get("setup")), []).append(i)
    offset = 0
    for key in sorted(strata, key=str):
        idx = np.array(strata[key])
        rng.shuffle(idx)
        fold[idx] = (np.arange(len(idx)) + offset) % k
        offset += len(idx)
    return fold


def auc(y, s) -> float:
    from sklearn.metrics import roc_auc_score

    if len(np.unique(y)) < 2:
        return float("nan")
    return float(roc_auc_score(y, s))


def bootstrap_auc(y, s, groups, n_boot: int, seed: int):
    """95 % percentile interval resampling whole groups (real recordings/subjects and generated
    trials), each class on its own, so the interval reflects how few real recordings we have."""
    from sklearn.metrics import roc_auc_score

    rng = np.random.default_rng(seed)
    by_class = []
    for cls in (0, 1):
        g = np.unique(groups[y == cls])
        members = [np.flatnonzero((groups == gg) & (y == cls)) for gg in g]
        by_class.append(members)
    vals = []
    for _ in range(n_boot):
        idx = []
        for members in by_class:
            pick = rng.integers(0, len(members), len(members))
            idx.extend(members[j] for j in pick)
        idx = np.concatenate(idx)
        vals.append(roc_auc_score(y[idx], s[idx]))
    lo, hi = np.percentile(vals, [2.5, 97.5])
    return float(lo), float(hi)


def univariate_auc(x_real, x_gen) -> float:
    """P(real > gen) + ½P(tie): > 0.5 means the feature is larger on real windows."""
    from scipy.stats import mannwhitneyu

    if len(x_real) == 0 or len(x_gen) == 0:
        return float("nan")
    u = mannwhitneyu(x_real, x_gen, alternative="two-sided").statistic
    return float(u / (len(x_real) * len(x_gen)))


def run_test(name: str, Xr, gr, Xg, gg, gen_fold, real_groups, feat_names, args, log, labels=("real", "gen")):
    """Leave-one-real-group-out random forest; returns the result dict."""
    from sklearn.ensemble import RandomForestClassifier

    k = len(real_groups)
    X = np.vstack([Xr, Xg])
    y = np.r_[np.ones(len(Xr), int), np.zeros(len(Xg), int)]
    real_fold = np.array([real_groups.index(g) for g in gr])
    fold = np.r_[real_fold, gen_fold[gg]]
    group_id = np.r_[np.array(gr, dtype=object), np.array([f"gen:{g}" for g in gg], dtype=object)]
    scores = np.full(len(y), np.nan)
    models, per_fold, importances = [], [], []
    for f in range(k):
        te = fold == f
        tr = ~te
        clf = RandomForestClassifier(n_estimators=args.trees, n_jobs=1, class_weight="balanced",
                                     min_samples_leaf=2, random_state=args.seed + f)
        clf.fit(X[tr], y[tr])
        scores[te] = clf.predict_proba(X[te])[:, 1]
        models.append(clf)
        importances.append(clf.feature_importances_)
        per_fold.append({"held_out": real_groups[f], "real_windows": int((te & (y == 1)).sum()),
                         "gen_windows": int((te & (y == 0)).sum()), "auc": auc(y[te], scores[te])})
    pooled = auc(y, scores)
    lo, hi = bootstrap_auc(y, scores, group_id, args.boot, args.seed)
    imp = np.mean(importances, axis=0)
    order = np.argsort(-imp)[: args.top]
    # Permutation importance on the out-of-fold scores: a column (or a group of columns,
    # permuted together, rows kept aligned) shuffled within each test fold; the pooled AUC lost.
    rng = np.random.default_rng(args.seed)

    def perm_drop(cols, repeats):
        drops = []
        for _ in range(repeats):
            s2 = scores.copy()
            for f in range(k):
                te = np.flatnonzero(fold == f)
                if len(te) == 0:
                    continue
                Xt = X[te].copy()
                Xt[:, cols] = Xt[rng.permutation(len(te))][:, cols]
                s2[te] = models[f].predict_proba(Xt)[:, 1]
            drops.append(pooled - auc(y, s2))
        return float(np.mean(drops)) if drops else None

    by_sensor = []
    if args.perm_repeats > 0:
        groups_of = {}
        for j, n in enumerate(feat_names):
            head = n.split(" ")[0]
            key = head if head.startswith("c") and head[1:].isdigit() else head  # "c21", "speed", "corr"
            groups_of.setdefault(key, []).append(j)
        for key, cols in groups_of.items():
            label = f"{key} {SENSOR_NAMES[int(key[1:])]}" if key[0] == "c" and key[1:].isdigit() else key
            by_sensor.append({"group": label, "features": len(cols), "permutation_auc_drop": perm_drop(cols, args.perm_repeats),
                              "impurity_importance": float(imp[cols].sum())})
        by_sensor.sort(key=lambda g: -(g["permutation_auc_drop"] or 0))
    top = []
    for j in order:
        top.append({
            "feature": feat_names[j],
            "impurity_importance": float(imp[j]),
            "permutation_auc_drop": perm_drop([j], args.perm_repeats) if args.perm_repeats > 0 else None,
            "feature_auc_real_gt_gen": univariate_auc(Xr[:, j], Xg[:, j]),
            "real_median": float(np.median(Xr[:, j])),
            "gen_median": float(np.median(Xg[:, j])),
            "real_p10_p90": [float(v) for v in np.percentile(Xr[:, j], [10, 90])],
            "gen_p10_p90": [float(v) for v in np.percentile(Xg[:, j], [10, 90])],
        })
    log(f"  {name}: AUC {pooled:.3f} [{lo:.3f}, {hi:.3f}]  ({len(Xr)} {labels[0]} / {len(Xg)} {labels[1]} windows, {k} folds)")
    return {"positive": labels[0], "negative": labels[1], "auc": pooled, "ci95": [lo, hi], "real_windows": int(len(Xr)), "gen_windows": int(len(Xg)),
            "folds": per_fold, "top_features": top, "by_sensor": by_sensor[: args.top], "n_features": int(X.shape[1])}


# ----------------------------------------------------------------------------------------
# glove statistics (what a generator change should match)


def glove_stats(recs: list[Recording], dyn_rate: float) -> dict:
    """Per sensor over all frame steps: unchanged share, smallest nonzero |step| (and in grid
    steps), percentiles of the nonzero |steps|, value changes per second; and over *quiet*
    windows (1 s, no sensor moves more than 0.1 rad): unchanged share, change rate, summed
    speed spectrum (the tremor/noise a held hand shows)."""
    steps = [np.diff(seg, axis=0) for r in recs for seg in r.segments if len(seg) > 1]
    D = np.vstack(steps)
    A = np.abs(D)
    per = []
    for c in range(N_SENSORS):
        a = A[:, c]
        nz = a[a >= UNCHANGED_EPS]
        g = GRID_STEP_RAD[c]
        row = {"col": c, "name": SENSOR_NAMES[c], "derived": c in DERIVED,
               "unchanged_share": float(np.mean(a < UNCHANGED_EPS)),
               "changes_per_s": float(np.mean(a >= UNCHANGED_EPS) * dyn_rate)}
        if len(nz):
            row["min_step"] = float(nz.min())
            row["step_pct_50_90_99_max"] = [float(v) for v in np.percentile(nz, [50, 90, 99])] + [float(nz.max())]
            if g > 0:
                row["min_step_grid"] = float(nz.min() / g)
                k = np.round(nz / g)
                row["change_grid_share_1to3_4_5_6plus"] = [float(np.mean((k >= 1) & (k <= 3))), float(np.mean(k == 4)),
                                                           float(np.mean(k == 5)), float(np.mean(k >= 6))]
        per.append(row)
    # Quiet windows: nothing moves more than 0.1 rad within 1 s.
    L = int(round(dyn_rate))
    quiet = {"windows": 0}
    Ws = [windows_of(seg, L, max(1, L // 4)) for r in recs for seg in r.segments]
    Ws = [w for w in Ws if len(w)]
    if Ws:
        W = np.vstack(Ws)
        rng = (W.max(axis=1) - W.min(axis=1)).max(axis=1)
        Q = W[rng <= 0.1]
        quiet = {"windows": int(len(Q)), "share_of_windows": float(len(Q) / len(W))}
        if len(Q):
            Dq = np.abs(np.diff(Q, axis=1))
            quiet["unchanged_share_per_sensor"] = [float(v) for v in (Dq < UNCHANGED_EPS).mean(axis=(0, 1))]
            quiet["changes_per_s_all_sensors"] = float((Dq >= UNCHANGED_EPS).mean() * dyn_rate * N_SENSORS)
            quiet["frac_windows_with_any_change"] = float(np.mean((Dq >= UNCHANGED_EPS).any(axis=(1, 2))))
            sp = Dq.sum(axis=2)
            x = (sp - sp.mean(axis=1, keepdims=True)) * np.hanning(sp.shape[1])[None, :]
            P = (np.abs(np.fft.rfft(x, axis=1)) ** 2).mean(axis=0)
            f = np.fft.rfftfreq(sp.shape[1], 1.0 / dyn_rate)
            quiet["speed_mean_rad_per_frame"] = float(sp.mean())
            quiet["speed_power_bands"] = {f"{a:g}-{min(b, 30):g} Hz": float(P[(f >= a) & (f < b)].sum()) for a, b in SPEED_BANDS_HZ}
    return {"steps": int(len(D)), "sensors": per, "quiet": quiet}


# ----------------------------------------------------------------------------------------
# driver


def find_handseg(explicit: str | None) -> Path:
    """`--handseg` or $HANDSEG; else the release CLI, always through cargo (a no-op when it is
    current), as bench/accuracy.mjs does, so a stale binary never generates the trials."""
    for c in [explicit, os.environ.get("HANDSEG")]:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return Path(c)
    subprocess.run(["cargo", "build", "--release", "--quiet", "--features", "tools", "--bin", "handseg",
                    "--manifest-path", str(ROOT / "wasm" / "Cargo.toml")], check=True)
    return ROOT / "wasm" / "target" / "release" / "handseg"


def ensure_cache() -> None:
    """bench/.cache is ours and untracked: it ignores itself (the root .gitignore is not ours)."""
    CACHE.mkdir(parents=True, exist_ok=True)
    gi = CACHE.parent / ".gitignore"
    if not gi.exists():
        gi.write_text("*\n")


def generated_dir(args, log) -> Path:
    if args.gen:
        return Path(args.gen)
    d = CACHE / f"gen-s{args.subjects}-{args.setup}-seed{args.gen_seed}"
    exe = find_handseg(args.handseg)
    # The stamp names the binary's hash: a changed generator makes the trials again.
    stamp = f"{exe}\n{hashlib.sha256(exe.read_bytes()).hexdigest()}\n"
    done = d / ".done"
    if not done.exists() or done.read_text() != stamp:
        if d.exists():
            shutil.rmtree(d)
        log(f"generating {d.name} with {exe} …")
        subprocess.run([str(exe), "generate", "--out", str(d), "--subjects", str(args.subjects), "--setup", args.setup,
                        "--seed", str(args.gen_seed)], check=True, stdout=subprocess.DEVNULL)
        done.write_text(stamp)
    return d


def fmt_table(results: dict) -> str:
    lines = ["| real set (positive) | features | AUC [95 % CI] | positive / negative windows | folds | per-fold AUC |", "|---|---|---|---|---|---|"]
    for rs, byf in results.items():
        for fs, r in byf.items():
            pf = " ".join(f"{x['auc']:.2f}" for x in r["folds"])
            lines.append(f"| {rs} | {fs} | {r['auc']:.3f} [{r['ci95'][0]:.3f}, {r['ci95'][1]:.3f}] | {r['real_windows']} / {r['gen_windows']} | {len(r['folds'])} | {pf} |")
    return "\n".join(lines)


def fmt_top(rs: str, fs: str, r: dict) -> str:
    pos, neg = r.get("positive", "real"), r.get("negative", "gen")
    lines = [f"top separating features — {rs}, {fs} (impurity importance; AUC lost when permuted; feature AUC, >0.5 = {pos} larger; medians {pos} / {neg})"]
    for i, t in enumerate(r["top_features"], 1):
        pd = t["permutation_auc_drop"]
        lines.append(f"  {i:2d}. {t['feature']:<40s} imp {t['impurity_importance']:.3f}  ΔAUC {(pd if pd is not None else float('nan')):+.3f}"
                     f"  fAUC {t['feature_auc_real_gt_gen']:.2f}  {pos} {t['real_median']:.4g}  {neg} {t['gen_median']:.4g}")
    if r.get("by_sensor"):
        lines.append("  by sensor (all its features permuted together): " + ", ".join(
            f"{g['group']} {g['permutation_auc_drop']:+.3f}" for g in r["by_sensor"][:6]))
    return "\n".join(lines)


def fmt_glove(stats: dict) -> str:
    names = list(stats)
    cols = [0, 1, 2, 3, 4, 5, 8, 9, 12, 13, 16, 17, 20, 21, 22]
    lines = ["glove dynamics per sensor (unchanged share of frame steps | smallest nonzero step rad | p99 nonzero step rad)",
             "  col name    " + "".join(f"{n[:24]:>26s}" for n in names)]
    for c in cols:
        cells = []
        for n in names:
            s = stats[n]["sensors"][c]
            p99 = s.get("step_pct_50_90_99_max", [float("nan")] * 4)[2]
            cells.append(f"{s['unchanged_share']:.3f} | {s.get('min_step', float('nan')):.4f} | {p99:.3f}")
        lines.append(f"  {c:3d} {SENSOR_NAMES[c]:<7s} " + "".join(f"{x:>26s}" for x in cells))
    q = "  quiet 1-s windows (no sensor range > 0.1 rad): " + "; ".join(
        f"{n}: {stats[n]['quiet'].get('share_of_windows', 0):.2f} of windows, {stats[n]['quiet'].get('changes_per_s_all_sensors', float('nan')):.1f} changes/s (all 23 sensors)"
        for n in names)
    lines.append(q)
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--graspdb", default=str(ROOT.parent / "shared" / "data" / "graspdb14"))
    ap.add_argument("--west", default=str(ROOT.parent / "shared" / "data" / "west-r2g" / "raw"))
    ap.add_argument("--sets", default="graspdb14,west", help="real sets to test: graspdb14,west")
    ap.add_argument("--features", default="dynamics,postures,both")
    ap.add_argument("--include-calib", action="store_true", help="also use GraspDB14's calibration stream 00_calib-* as a real recording")
    ap.add_argument("--graspdb-exclude", default="", help="comma-separated name parts of GraspDB14 trials to leave out (e.g. ex02)")
    ap.add_argument("--west-resample", choices=["linear", "previous"], default="linear")
    ap.add_argument("--west-group", choices=["subject", "recording"], default="subject",
                    help="unit held out and resampled for West (default: subject, 7 folds)")
    ap.add_argument("--gen", help="directory of generated trials (default: generate into bench/.cache/realism)")
    ap.add_argument("--gen-every", type=int, default=1, help="use every n-th generated trial")
    ap.add_argument("--subjects", type=int, default=2)
    ap.add_argument("--setup", default="both")
    ap.add_argument("--gen-seed", type=int, default=5)
    ap.add_argument("--handseg", help="path of the handseg binary")
    ap.add_argument("--rate", type=float, default=60.0)
    ap.add_argument("--window", type=float, default=1.0, help="window length (s)")
    ap.add_argument("--hop", type=float, default=0.25, help="window hop (s)")
    ap.add_argument("--trees", type=int, default=200)
    ap.add_argument("--boot", type=int, default=1000)
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("--perm-repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-cache", action="store_true")
    ap.add_argument("--control", action=argparse.BooleanOptionalAction, default=True,
                    help="also test West against GraspDB14 (real vs real) as a yardstick (default on)")
    ap.add_argument("--smoke", action="store_true", help="< 1 min: every 8th generated trial, 3 West subjects × 1 object, 40 trees, 200 bootstraps")
    ap.add_argument("--out", help="results JSON (default bench/results/realism/<date>.json; smoke: bench/.cache/realism/smoke.json)")
    args = ap.parse_args(argv)
    if args.smoke:
        args.gen_every, args.trees, args.boot, args.perm_repeats, args.top = 8, 40, 200, 1, 5
    t0 = time.time()
    log = lambda *a: print(f"[{time.time() - t0:5.0f} s]", *a, flush=True)
    length, hop = int(round(args.window * args.rate)), int(round(args.hop * args.rate))
    wparams = {"rate": args.rate, "length": length, "hop": hop}
    load_avg_start = os.getloadavg()

    ensure_cache()
    gdir = generated_dir(args, log)
    gen_files = [p for p in sorted(gdir.glob("*.txt")) if not p.name.endswith("_annot.txt")][:: args.gen_every]
    gen_recs, gen_dyn, gen_pos, gen_rec = cached_features(
        "gen", [str(p) for p in gen_files], {**wparams, "every": args.gen_every},
        lambda: load_generated(gdir, args.gen_every), length, hop, args.rate, not args.no_cache)
    log(f"generated: {len(gen_recs)} trials from {gdir}, {len(gen_dyn)} windows")
    gen_fold_cache = {}

    real_sets = {}
    for s in [x.strip() for x in args.sets.split(",") if x.strip()]:
        if s == "graspdb14":
            d = Path(args.graspdb)
            if not d.is_dir():
                log(f"GraspDB14 not found at {d}: skipped")
                continue
            excl = [x for x in args.graspdb_exclude.split(",") if x]
            files = graspdb14_files(d, args.include_calib, excl)
            real_sets["graspdb14"] = cached_features(
                "graspdb14", [str(p) for p in files], {**wparams, "calib": args.include_calib, "exclude": excl},
                lambda: load_graspdb14_real(d, args.include_calib, excl), length, hop, args.rate, not args.no_cache)
        elif s == "west":
            d = Path(args.west)
            if not (d / "X_R2G_SUBJECTbyOBJECT_raw.mat").exists():
                log(f"West data not found at {d}: skipped")
                continue
            subj, objs = ({1, 4, 7}, {1}) if args.smoke else (None, None)
            mats = [str(d / "X_R2G_SUBJECTbyOBJECT_raw.mat"), str(d / "t_R2G_SUBJECTbyOBJECT_raw.mat")]
            real_sets[f"west-{args.west_resample}"] = cached_features(
                f"west-{args.west_resample}-{args.west_group}", mats,
                {**wparams, "mode": args.west_resample, "group": args.west_group, "smoke": args.smoke},
                lambda: load_west(d, args.rate, args.west_resample, args.west_group, subj, objs), length, hop, args.rate, not args.no_cache)
        else:
            raise SystemExit(f"unknown real set {s}")
    for n, (recs, dyn, _, _) in real_sets.items():
        log(f"real {n}: {len(recs)} recordings, {len(set(r.group for r in recs))} groups, {len(dyn)} windows")

    names = {"dynamics": dynamics_names(), "postures": posture_names()}
    names["both"] = names["dynamics"] + names["postures"]
    results: dict = {}
    for rs, (recs, dyn, pos, rec) in real_sets.items():
        groups_all = sorted({r.group for r in recs})
        gr = [recs[i].group for i in rec]
        groups = [g for g in groups_all if g in set(gr)]
        k = len(groups)
        if k < 2:
            log(f"{rs}: fewer than 2 real groups with windows: skipped")
            continue
        if k not in gen_fold_cache:
            gen_fold_cache[k] = deal_generated(gen_recs, k, args.seed)
        results[rs] = {}
        for fs in [x.strip() for x in args.features.split(",") if x.strip()]:
            Xr = {"dynamics": dyn, "postures": pos, "both": np.hstack([dyn, pos])}[fs]
            Xg = {"dynamics": gen_dyn, "postures": gen_pos, "both": np.hstack([gen_dyn, gen_pos])}[fs]
            # Generated windows are grouped by their trial (gen_rec): folds and bootstrap
            # take whole trials.
            results[rs][fs] = run_test(f"{rs} × {fs}", Xr, gr, Xg, gen_rec, gen_fold_cache[k], groups, names[fs], args, log)
    # Control: real against real (West vs GraspDB14, GraspDB14 recordings dealt to the West
    # folds as whole recordings). If this is near 1 too, West differs from GraspDB14 as much as
    # the generator does, and its AUC against generated data says little about realism.
    west = [n for n in real_sets if n.startswith("west")]
    if args.control and "graspdb14" in real_sets and west:
        wn = west[0]
        wrecs, wdyn, wpos, wrec = real_sets[wn]
        grecs, gdyn, gpos, grec = real_sets["graspdb14"]
        wgr = [wrecs[i].group for i in wrec]
        wgroups = sorted(set(wgr))
        gfold = deal_generated(grecs, len(wgroups), args.seed)
        key = f"control: {wn} vs graspdb14"
        results[key] = {}
        for fs in [x.strip() for x in args.features.split(",") if x.strip()]:
            Xr = {"dynamics": wdyn, "postures": wpos, "both": np.hstack([wdyn, wpos])}[fs]
            Xg = {"dynamics": gdyn, "postures": gpos, "both": np.hstack([gdyn, gpos])}[fs]
            results[key][fs] = run_test(f"{key} × {fs}", Xr, wgr, Xg, grec, gfold, wgroups, names[fs], args, log,
                                        labels=(wn, "graspdb14"))
    return finish(args, results, real_sets, gen_recs, gdir, t0, load_avg_start, log)


def rounded(x, sig: int = 5):
    """Floats to `sig` significant digits (keeps the results file small and diffable)."""
    if isinstance(x, float):
        return float(f"{x:.{sig}g}") if np.isfinite(x) else None
    if isinstance(x, dict):
        return {k: rounded(v, sig) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [rounded(v, sig) for v in x]
    return x


def finish(args, results, real_sets, gen_recs, gdir, t0, load_avg_start, log) -> int:
    glove = {n: glove_stats(recs, args.rate) for n, (recs, _, _, _) in real_sets.items()}
    glove["generated"] = glove_stats(gen_recs, args.rate)
    print()
    print(fmt_table(results))
    for rs, byf in results.items():
        for fs, r in byf.items():
            print()
            print(fmt_top(rs, fs, r))
    print()
    print(fmt_glove(glove))

    def git(*a):
        try:
            return subprocess.run(["git", "-C", str(ROOT), *a], capture_output=True, text=True, check=True).stdout.strip()
        except Exception:
            return None

    import scipy
    import sklearn

    cpu = "unknown"
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except Exception:
        pass
    doc = {
        "format": "handseg-realism/1",
        "date": _dt.datetime.now().isoformat(timespec="seconds"),
        "smoke": args.smoke,
        "meta": {
            "git_commit": git("rev-parse", "HEAD"), "git_dirty": bool(git("status", "--porcelain")),
            "python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__, "sklearn": sklearn.__version__,
            "machine": {"nproc": os.cpu_count(), "cpu": cpu, "load_average_start": [round(x, 2) for x in load_avg_start],
                        "load_average_end": [round(x, 2) for x in os.getloadavg()]},
            "seconds": round(time.time() - t0, 1),
        },
        "config": {
            "rate_hz": args.rate, "window_s": args.window, "hop_s": args.hop, "unchanged_eps_rad": UNCHANGED_EPS,
            "speed_bands_hz": SPEED_BANDS_HZ, "corr_pairs": CORR_PAIRS,
            "classifier": {"kind": "RandomForestClassifier", "n_estimators": args.trees, "n_jobs": 1, "class_weight": "balanced",
                           "min_samples_leaf": 2},
            "bootstrap": {"reps": args.boot, "unit": "real group (GraspDB14 recording / West subject or recording) and generated trial, per class"},
            "graspdb14": {"dir": args.graspdb, "calibration_included": args.include_calib, "excluded": args.graspdb_exclude},
            "west": {"dir": args.west, "resample": args.west_resample, "group": args.west_group},
            "generated": {"dir": str(gdir), "subjects": args.subjects, "setup": args.setup, "seed": args.gen_seed,
                          "every": args.gen_every, "trials": len(gen_recs)},
        },
        "real_sets": {n: [{"name": r.name, "group": r.group, "frames_60hz": int(sum(len(s) for s in r.segments)), **r.info} for r in recs]
                      for n, (recs, _, _, _) in real_sets.items()},
        "results": results,
        "glove_stats": glove,
    }
    out = Path(args.out) if args.out else (CACHE / "smoke.json" if args.smoke else BENCH / "results" / "realism" / f"{_dt.date.today().isoformat()}.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(rounded(doc), indent=1, default=float) + "\n")
    log(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
