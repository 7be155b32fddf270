"""GraspDB14 text trials and their `_annot.txt` sidecars (docs/formats.md), numpy only.

A `Trial` holds what the perturbations need: the 23 sensor columns (radians), the glove
switch column, the time of each frame in seconds since the first, the first frame's wall
clock time, and the annotation as 0-based half-open intervals `(start, end, label)` that
tile `[0, n)`. `write()` produces the database's layout (`YYYY MM DD hh mm ss.sssss switch`
then `%8.5f` values), which `handseg` reads back to 5 decimals and 10 µs.
"""
import dataclasses
import datetime as dt
import os

import numpy as np

N_SENSORS = 23


@dataclasses.dataclass
class Trial:
    name: str  # file name (no folder)
    angles: np.ndarray  # (n, 23) radians
    time_s: np.ndarray  # (n,) seconds since the first frame, non-decreasing
    start: dt.datetime  # wall-clock time of the first frame
    switch: np.ndarray  # (n,) ints
    annotation: list  # [(start0, end0_exclusive, label)], tiling [0, n)

    @property
    def n(self):
        return len(self.time_s)

    def rate_hz(self):
        """Frames per second over the whole trial, (n − 1) / duration (dropped samples
        included in the duration). The perturbations' notion of the file's rate."""
        d = float(self.time_s[-1] - self.time_s[0]) if self.n > 1 else 0.0
        return (self.n - 1) / d if d > 0 else 60.0

    def replace(self, **kw):
        return dataclasses.replace(self, **kw)


def read_annotation(path):
    """[(start0, end0_exclusive, label)] from a 1-based inclusive `start end label` file."""
    out = []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith('#'):
                continue
            a, b, label = s.split(None, 2)
            out.append((int(a) - 1, int(b), label.strip()))
    return out


def read(path, annotation=True):
    """The trial at `path` (and its `<stem>_annot.txt` when `annotation` and present)."""
    data = np.loadtxt(path, ndmin=2)
    y, mo, d, h, mi = (int(v) for v in data[0, :5])
    sec = data[:, 5]
    base = dt.datetime(y, mo, d, h, mi)
    # seconds since the first frame; the date columns roll over minutes/hours/days
    stamp = np.array([(dt.datetime(int(r[0]), int(r[1]), int(r[2]), int(r[3]), int(r[4])) - base).total_seconds()
                      for r in data[:, :5]]) + sec
    t = stamp - stamp[0]
    start = base + dt.timedelta(seconds=float(sec[0]))
    ann = []
    annot_path = path[:-4] + '_annot.txt'
    if annotation and os.path.exists(annot_path):
        ann = read_annotation(annot_path)
    return Trial(os.path.basename(path), data[:, 7:7 + N_SENSORS].copy(), t, start, data[:, 6].astype(int), ann)


def _check_annotation(tr):
    pos = 0
    for a, b, label in tr.annotation:
        if a != pos or b <= a:
            raise ValueError(f'{tr.name}: annotation does not tile the trial at {a}-{b} {label} (expected start {pos})')
        pos = b
    if tr.annotation and pos != tr.n:
        raise ValueError(f'{tr.name}: annotation ends at {pos}, trial has {tr.n} frames')


def write(tr, folder, name=None):
    """Writes `tr` (and its annotation) into `folder`; returns the trial's path."""
    _check_annotation(tr)
    name = name or tr.name
    path = os.path.join(folder, name)
    # Wall-clock times in units of 10 µs (the files' 5 decimals), split into date columns.
    base = tr.start.replace(second=0, microsecond=0)
    first = (tr.start - base).total_seconds()
    units = np.round((first + tr.time_s) * 1e5).astype(np.int64)
    minutes = units // 6_000_000
    rest = units - minutes * 6_000_000
    rows = []
    cache = {}
    vals = np.char.mod('%8.5f', np.round(tr.angles, 5) + 0.0)
    for i in range(tr.n):
        m = int(minutes[i])
        if m not in cache:
            w = base + dt.timedelta(minutes=m)
            cache[m] = f'{w.year:04d} {w.month:02d} {w.day:02d} {w.hour:02d} {w.minute:02d}'
        r = int(rest[i])
        rows.append(f'{cache[m]} {r // 100_000:02d}.{r % 100_000:05d} {int(tr.switch[i])} ' + ' '.join(vals[i]) + ' \n')
    with open(path, 'w') as f:
        f.writelines(rows)
    if tr.annotation:
        with open(path[:-4] + '_annot.txt', 'w') as f:
            f.write('# interval   annotation\n')
            for a, b, label in tr.annotation:
                f.write(f'{a + 1:4d} {b:4d}    {label}\n')
    return path


def segments(annotation):
    """The annotation's segments (labels starting with '.': rests and grasps)."""
    return [(a, b, lab) for a, b, lab in annotation if lab.startswith('.')]


def reference_cuts(annotation, n):
    """The reference cuts (paper §6.2): segment boundaries strictly inside (0, n)."""
    cuts = sorted({p for a, b, _ in segments(annotation) for p in (a, b) if 0 < p < n})
    return cuts
