#!/usr/bin/env python3
"""The Python peers of the side-by-side comparison (docs/baselines.md).

Reads the features handseg exports (`handseg features --json [--stacked]`: one JSON object
per trial per line, `values` = frame-major rows, mm; `--features` the 15-D points,
`--features75` the 75-D stacked vectors) and the reference lines (`handseg predict
--reference`: only their cut counts are used, for the configurations that are told the
number of segments), runs the given peer configurations one after the other in this one
process (`--config`, repeatable), and writes predictions in the shared JSON-lines format
that `handseg score` reads (see bench/README.md and wasm/src/evaluation/scoreboard.rs):

  {"set": ..., "trial": ..., "method": ..., "frames": n, "cuts": [...],
   "first_call_s": ..., "warm_s": ..., "peak_heap_bytes": ...}

Cuts are boundary positions p in (0, n): the 0-based index of the first frame of the new
segment, which is what ClaSP and ruptures return (ruptures' final n is dropped).

Configurations (`--config`):
  clasp-default        BinaryClaSPSegmentation() as users run it (z-normalised distance)
  clasp-euclid         distance="euclidean_distance" (claspy issue #19's advice)
  clasp-euclid-K       ... and told the number of segments (n_segments = reference cuts + 1,
                       validation=None)
  clasp-euclid-K-w<W>  ... with window_size=W instead of SuSS (claspy's warning for short
                       series says "Try setting a smaller window size")
  kcpd-pen<B>-<D>d     ruptures KernelCPD(kernel="rbf", min_size=10, jump=1), penalty
                       B * log(n), on the D-dimensional features (15 or 75)
  kcpd-K-<D>d          ... told the number of cuts (n_bkps = reference cuts)
Every ClaSP run has n_jobs=1; the process runs single-threaded (NUMBA_NUM_THREADS=1 and the
BLAS thread variables are set to 1 before numpy/numba load).

Timing: per trial the first call and the median of --repeat warm calls. With --prewarm
each configuration is first called once, untimed, on the first trial, so that numba's
compilation (claspy's `_profile` is `cache=False`: it compiles in every new process,
1-3 minutes on a loaded 2-core machine) is paid once per process and not charged to
whichever configuration happens to run first; without it the first trial's first call
includes the process's compilation (bench/run.mjs times one such cold process). Memory: tracemalloc's peak (Python and numpy allocations) in one extra call on the
first --memory-trials trials; numba-internal allocations are not seen.
"""
import os

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import json  # noqa: E402
import re  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import tracemalloc  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402


def seconds(s):
    """Seconds to 4 significant digits (the machine is noisier than that)."""
    return float(f"{s:.4g}")


def read_jsonl(path):
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if line:
                yield json.loads(line)


def clasp_runner(distance, told, window):
    from claspy.segmentation import BinaryClaSPSegmentation

    def run(x, n_cuts):
        kw = {"n_jobs": 1}
        if distance:
            kw["distance"] = distance
        if told:
            kw.update(n_segments=n_cuts + 1, validation=None)
        if window:
            kw["window_size"] = window
        with warnings.catch_warnings():
            # "Time series must at least have 2*min_seg_size data points": ClaSP then
            # returns no cut; that is its answer and it is scored as such.
            warnings.simplefilter("ignore")
            cps = BinaryClaSPSegmentation(**kw).fit_predict(x)
        return [int(c) for c in cps]

    return run


def kcpd_runner(told, beta):
    import ruptures as rpt

    def run(x, n_cuts):
        # jump=1 explicitly (Pelt's default of 5 is a known trap, ruptures #324; KernelCPD
        # forces 1 anyway); min_size 10 frames = 1/6 s at 60 Hz.
        algo = rpt.KernelCPD(kernel="rbf", min_size=10, jump=1).fit(x)
        bkps = algo.predict(n_bkps=n_cuts) if told else algo.predict(pen=beta * np.log(len(x)))
        return [int(b) for b in bkps if 0 < b < len(x)]

    return run


def runner_for(config):
    """(dimension of the features it reads, run(x, n_reference_cuts) -> cuts)."""
    m = re.fullmatch(r"clasp-(default|euclid)(-K)?(?:-w(\d+))?", config)
    if m:
        distance = "euclidean_distance" if m.group(1) == "euclid" else None
        if m.group(1) == "default" and (m.group(2) or m.group(3)):
            raise SystemExit(f"peers.py: {config}: told/window variants are defined for clasp-euclid only")
        return 15, clasp_runner(distance, bool(m.group(2)), int(m.group(3)) if m.group(3) else None)
    m = re.fullmatch(r"kcpd-(?:pen([0-9.]+)|(K))-(15|75)d", config)
    if m:
        return int(m.group(3)), kcpd_runner(bool(m.group(2)), float(m.group(1)) if m.group(1) else None)
    raise SystemExit(f"peers.py: unknown configuration '{config}' (see the module docstring)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", required=True, action="append", help="repeatable; run in the order given")
    ap.add_argument("--features", required=True, help="handseg features --json output (15-D)")
    ap.add_argument("--features75", help="handseg features --json --stacked output (75-D, for the -75d configs)")
    ap.add_argument("--references", required=True, help="handseg predict --reference output")
    ap.add_argument("--set", default="")
    ap.add_argument("--repeat", type=int, default=1, help="warm calls per trial (median)")
    ap.add_argument("--memory-trials", type=int, default=10)
    ap.add_argument("--prewarm", action="store_true", help="one untimed call per configuration first")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    runners = [(config, *runner_for(config)) for config in a.config]
    features = {15: list(read_jsonl(a.features))}
    if any(dim == 75 for _, dim, _ in runners):
        if not a.features75:
            raise SystemExit("peers.py: a -75d configuration needs --features75")
        features[75] = list(read_jsonl(a.features75))
    ref = {r["trial"]: r for r in read_jsonl(a.references)}
    with open(a.out, "w", encoding="utf-8") as out:
        for config, dim, run in runners:
            t_config = time.perf_counter()
            if a.prewarm and features[dim]:
                try:
                    feat = features[dim][0]
                    run(np.asarray(feat["values"], dtype=np.float64), len(ref[feat["trial"]]["cuts"]) if feat["trial"] in ref else 4)
                except Exception:
                    pass  # the timed call below reports the error
            for k, feat in enumerate(features[dim]):
                if feat["dim"] != dim:
                    raise SystemExit(f"peers.py: {config} needs {dim}-D features, got {feat['dim']}-D")
                trial = feat["trial"]
                x = np.asarray(feat["values"], dtype=np.float64)
                n = x.shape[0]
                n_cuts = len(ref[trial]["cuts"]) if trial in ref else 4
                line = {"set": a.set, "trial": trial, "method": config, "frames": n}
                try:
                    t0 = time.perf_counter()
                    cuts = run(x, n_cuts)
                    line["first_call_s"] = seconds(time.perf_counter() - t0)
                    warm = []
                    for _ in range(max(a.repeat, 0)):
                        t0 = time.perf_counter()
                        run(x, n_cuts)
                        warm.append(time.perf_counter() - t0)
                    if warm:
                        line["warm_s"] = seconds(float(np.median(warm)))
                    if k < a.memory_trials:
                        tracemalloc.start()
                        run(x, n_cuts)
                        line["peak_heap_bytes"] = tracemalloc.get_traced_memory()[1]
                        tracemalloc.stop()
                    line["cuts"] = sorted(set(c for c in cuts if 0 < c < n))
                except Exception as e:  # a peer failing on a trial is a result, not a crash
                    line["error"] = f"{type(e).__name__}: {e}"
                out.write(json.dumps(line) + "\n")
                out.flush()
            print(f"  {config} on {a.set or 'all'}: {time.perf_counter() - t_config:.1f} s", file=sys.stderr, flush=True)

if __name__ == "__main__":
    sys.exit(main())
