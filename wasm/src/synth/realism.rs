//! The realism two-sample test in Rust: can a classifier tell generated glove data from
//! real recordings? The same windows and features as the project's Python test
//! (`bench/realism.py`, bench/REALISM.md) and a small random forest of our own, so that
//! `handseg synth-stats` can print the test's AUC beside the glove statistics.
//!
//! - **Windows**: 1 s (60 frames) every 0.25 s (15 frames), never across a recording.
//! - **Dynamics** (190 features): per sensor the sd of the frame steps, the share of
//!   unchanged steps (|Δ| < 1e-6 rad), the mean |second difference|, the five largest
//!   |steps|; the summed speed Σ_c|Δ_c| per frame: its mean, log power and power share in
//!   0.5–2, 2–4, 4–8, 8–12, 12–20, 20–30 Hz (Hann window, de-meaned).
//! - **Postures** (52): per sensor the window mean and range; six within-window
//!   correlations (T-MCPJ/T-IPJ, I-MCPJ/I-PIPJ, M-MCPJ/M-PIPJ, I-MCPJ/M-MCPJ,
//!   R-MCPJ/L-MCPJ, W-FE/W-AA).
//! - **Classifier**: random forest (Gini, bootstraps of at most 2 000 windows, √p
//!   features per split, at least 2 samples per leaf, classes weighted to balance). Fold
//!   k holds out real recording k and a 1/K share of the generated trials (whole trials,
//!   dealt within person × set-up).
//! - **AUC**: pooled over every window's out-of-fold score (Mann–Whitney, ties halved),
//!   and per fold.
//!
//! It agrees with the Python test to a few hundredths (docs/synthetic.md); it is not a
//! replacement for its bootstrap intervals and feature report. Not part of the generator:
//! it may use `cos` (the Hann window and the DFT), and its answers need not be the same
//! bytes on every platform.
use super::rng::Rng;
use crate::io::graspdb14::N_SENSORS;

/// Window length (frames at 60 Hz).
pub const WINDOW: usize = 60;
/// Window hop (frames).
pub const HOP: usize = 15;
/// Sample rate the windows assume (Hz).
pub const RATE_HZ: f64 = 60.0;
/// A step counts as unchanged below this (rad; the files have 5 decimals).
pub const UNCHANGED_EPS: f64 = 1e-6;
/// Bands of the summed-speed spectrum (Hz, `[lo, hi)`).
pub const SPEED_BANDS_HZ: [(f64, f64); 6] = [(0.5, 2.0), (2.0, 4.0), (4.0, 8.0), (8.0, 12.0), (12.0, 20.0), (20.0, 30.01)];
/// Pairs of columns correlated within a window (posture features).
pub const CORR_PAIRS: [(usize, usize); 6] = [(1, 2), (4, 5), (8, 9), (4, 8), (12, 16), (21, 22)];
/// Number of dynamics features.
pub const N_DYNAMICS: usize = 8 * N_SENSORS + 1 + 2 * SPEED_BANDS_HZ.len();
/// Number of posture features.
pub const N_POSTURES: usize = 2 * N_SENSORS + CORR_PAIRS.len();

/// Which features the classifier sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FeatureSet {
    /// Frame-step statistics and the summed-speed spectrum.
    Dynamics,
    /// Window means, ranges and correlations.
    Postures,
    /// Both.
    Both,
}

impl FeatureSet {
    /// All three, in the report's order.
    pub const ALL: [FeatureSet; 3] = [FeatureSet::Dynamics, FeatureSet::Postures, FeatureSet::Both];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            FeatureSet::Dynamics => "dynamics",
            FeatureSet::Postures => "postures",
            FeatureSet::Both => "both",
        }
    }
}

/// Features of one window: dynamics then postures.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowFeatures {
    /// The [`N_DYNAMICS`] dynamics features.
    pub dynamics: Vec<f64>,
    /// The [`N_POSTURES`] posture features.
    pub postures: Vec<f64>,
}

impl WindowFeatures {
    fn of(&self, set: FeatureSet) -> Vec<f64> {
        match set {
            FeatureSet::Dynamics => self.dynamics.clone(),
            FeatureSet::Postures => self.postures.clone(),
            FeatureSet::Both => self.dynamics.iter().chain(&self.postures).copied().collect(),
        }
    }
}

/// Power of the de-meaned, Hann-windowed signal at the DFT frequencies `k·rate/n`,
/// `k = 0 … n/2` (what numpy's `rfft` gives).
fn power_spectrum(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let two_pi = 2.0 * std::f64::consts::PI;
    let w: Vec<f64> = (0..n)
        .map(|i| if n > 1 { 0.5 - 0.5 * (two_pi * i as f64 / (n - 1) as f64).cos() } else { 1.0 })
        .zip(x)
        .map(|(h, &v)| (v - m) * h)
        .collect();
    (0..=n / 2)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, &v) in w.iter().enumerate() {
                let a = two_pi * ((k * i) % n) as f64 / n as f64;
                re += v * a.cos();
                im -= v * a.sin();
            }
            re * re + im * im
        })
        .collect()
}

/// Features of the window of `frames` (frame-major, `len × 23`, rad) starting at frame
/// `start`.
pub fn window_features(frames: &[f64], start: usize) -> WindowFeatures {
    let w = &frames[start * N_SENSORS..(start + WINDOW) * N_SENSORS];
    let at = |i: usize, c: usize| w[i * N_SENSORS + c];
    let mut dynamics = Vec::with_capacity(N_DYNAMICS);
    let mut speed = vec![0.0; WINDOW - 1];
    for c in 0..N_SENSORS {
        let d: Vec<f64> = (1..WINDOW).map(|i| at(i, c) - at(i - 1, c)).collect();
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let sd = (d.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n).sqrt();
        let unchanged = d.iter().filter(|x| x.abs() < UNCHANGED_EPS).count() as f64 / n;
        let d2 = d.windows(2).map(|p| (p[1] - p[0]).abs()).sum::<f64>() / (d.len() - 1) as f64;
        let mut a: Vec<f64> = d.iter().map(|x| x.abs()).collect();
        for (s, x) in speed.iter_mut().zip(&a) {
            *s += x;
        }
        a.sort_by(|x, y| y.total_cmp(x));
        dynamics.extend_from_slice(&[sd, unchanged, d2]);
        dynamics.extend_from_slice(&a[..5]);
    }
    let m = speed.iter().sum::<f64>() / speed.len() as f64;
    let p = power_spectrum(&speed);
    let n = speed.len() as f64;
    let bands: Vec<f64> = SPEED_BANDS_HZ
        .iter()
        .map(|&(lo, hi)| {
            p.iter()
                .enumerate()
                .filter(|&(k, _)| {
                    let f = k as f64 * RATE_HZ / n;
                    f >= lo && f < hi
                })
                .map(|(_, v)| v)
                .sum::<f64>()
        })
        .collect();
    let total: f64 = bands.iter().sum();
    dynamics.push(m);
    dynamics.extend(bands.iter().map(|b| (b + 1e-10).log10()));
    dynamics.extend(bands.iter().map(|b| if total > 0.0 { b / total } else { 0.0 }));

    let mut postures = Vec::with_capacity(N_POSTURES);
    for c in 0..N_SENSORS {
        let col: Vec<f64> = (0..WINDOW).map(|i| at(i, c)).collect();
        let mean = col.iter().sum::<f64>() / WINDOW as f64;
        let lo = col.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = col.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        postures.extend_from_slice(&[mean, hi - lo]);
    }
    for (a, b) in CORR_PAIRS {
        let ma = (0..WINDOW).map(|i| at(i, a)).sum::<f64>() / WINDOW as f64;
        let mb = (0..WINDOW).map(|i| at(i, b)).sum::<f64>() / WINDOW as f64;
        let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
        for i in 0..WINDOW {
            let (x, y) = (at(i, a) - ma, at(i, b) - mb);
            sab += x * y;
            saa += x * x;
            sbb += y * y;
        }
        let den = (saa * sbb).sqrt();
        postures.push(if den > 1e-12 { sab / den } else { 0.0 });
    }
    WindowFeatures { dynamics, postures }
}

/// Features of every window of one recording (`n × 23`, frame-major).
pub fn recording_windows(frames: &[f64]) -> Vec<WindowFeatures> {
    let n = frames.len() / N_SENSORS;
    if n < WINDOW {
        return Vec::new();
    }
    (0..=n - WINDOW).step_by(HOP).map(|s| window_features(frames, s)).collect()
}

/// A recording's windows, as the test sees them.
#[derive(Clone, Debug)]
pub struct Sample {
    /// Window features.
    pub windows: Vec<WindowFeatures>,
    /// For generated trials, the stratum the folds are dealt within (person × set-up);
    /// ignored for real recordings.
    pub stratum: u64,
}

/// Settings of the test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealismParams {
    /// Trees per forest.
    pub trees: usize,
    /// Fewest training samples in a leaf.
    pub min_leaf: usize,
    /// Bootstrap sample size per tree (at most the training set's size): keeps a test of
    /// 8 000 windows to seconds; scikit-learn's `max_samples`.
    pub max_samples: usize,
    /// Seed of the bootstrap draws, the feature choices and the dealing of folds.
    pub seed: u64,
}

impl Default for RealismParams {
    fn default() -> RealismParams {
        RealismParams { trees: 60, min_leaf: 2, max_samples: 2000, seed: 0 }
    }
}

/// AUC of one feature set.
#[derive(Clone, Debug, PartialEq)]
pub struct RealismResult {
    /// The features used.
    pub features: FeatureSet,
    /// Pooled out-of-fold AUC (real = positive).
    pub auc: f64,
    /// Per fold (one per real recording): the AUC of its test windows (NaN when it has no
    /// windows of one class).
    pub fold_auc: Vec<f64>,
    /// Real and generated windows.
    pub windows: (usize, usize),
}

/// AUC of `scores` for labels `y` (true = positive), ties counted half (Mann–Whitney).
pub fn auc(y: &[bool], scores: &[f64]) -> f64 {
    let mut idx: Vec<usize> = (0..y.len()).collect();
    idx.sort_by(|&a, &b| scores[a].total_cmp(&scores[b]));
    let (mut rank_sum, mut i) = (0.0, 0usize);
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && scores[idx[j + 1]] == scores[idx[i]] {
            j += 1;
        }
        let mid = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            if y[k] {
                rank_sum += mid;
            }
        }
        i = j + 1;
    }
    let p = y.iter().filter(|&&v| v).count() as f64;
    let n = y.len() as f64 - p;
    if p == 0.0 || n == 0.0 {
        return f64::NAN;
    }
    (rank_sum - p * (p + 1.0) / 2.0) / (p * n)
}

/// One node of a tree: a split or a leaf's probability of the positive class.
#[derive(Clone, Debug)]
enum Node {
    Leaf(f64),
    Split { feature: usize, threshold: f64, left: usize, right: usize },
}

#[derive(Clone, Debug)]
struct Tree {
    nodes: Vec<Node>,
}

impl Tree {
    fn predict(&self, x: &[f64]) -> f64 {
        let mut i = 0;
        loop {
            match self.nodes[i] {
                Node::Leaf(p) => return p,
                Node::Split { feature, threshold, left, right } => i = if x[feature] <= threshold { left } else { right },
            }
        }
    }
}

/// Grows one tree on the samples `rows` (with repeats: the bootstrap) of `x`, weighted by
/// `w`, labels `y`.
fn grow(x: &[Vec<f64>], y: &[bool], w: &[f64], rows: Vec<usize>, min_leaf: usize, rng: &mut Rng) -> Tree {
    let p = x[0].len();
    let mtry = ((p as f64).sqrt().round() as usize).max(1);
    let mut nodes = vec![Node::Leaf(0.0)];
    let mut stack = vec![(0usize, rows)];
    while let Some((id, rows)) = stack.pop() {
        let (mut wp, mut wt) = (0.0, 0.0);
        for &r in &rows {
            wt += w[r];
            if y[r] {
                wp += w[r];
            }
        }
        let prob = if wt > 0.0 { wp / wt } else { 0.5 };
        if rows.len() < 2 * min_leaf || wp == 0.0 || wp == wt {
            nodes[id] = Node::Leaf(prob);
            continue;
        }
        let parent_gini = 1.0 - (prob * prob + (1.0 - prob) * (1.0 - prob));
        let mut best: Option<(f64, usize, f64)> = None;
        // √p features drawn without replacement (partial Fisher–Yates).
        let mut feats: Vec<usize> = (0..p).collect();
        for k in 0..mtry {
            let j = k + rng.below(p - k);
            feats.swap(k, j);
        }
        let mut order = rows.clone();
        for &f in &feats[..mtry] {
            order.sort_by(|&a, &b| x[a][f].total_cmp(&x[b][f]));
            let (mut lw, mut lp) = (0.0, 0.0);
            for (k, &r) in order.iter().enumerate().take(order.len() - 1) {
                lw += w[r];
                if y[r] {
                    lp += w[r];
                }
                let (v, next) = (x[r][f], x[order[k + 1]][f]);
                if v == next || k + 1 < min_leaf || order.len() - k - 1 < min_leaf {
                    continue;
                }
                let (rw, rp) = (wt - lw, wp - lp);
                let gini = |pw: f64, tw: f64| {
                    let q = pw / tw;
                    1.0 - q * q - (1.0 - q) * (1.0 - q)
                };
                let impurity = (lw * gini(lp, lw) + rw * gini(rp, rw)) / wt;
                if impurity < parent_gini - 1e-12 && best.is_none_or(|b| impurity < b.0) {
                    best = Some((impurity, f, 0.5 * (v + next)));
                }
            }
        }
        match best {
            None => nodes[id] = Node::Leaf(prob),
            Some((_, feature, threshold)) => {
                let (l, r): (Vec<usize>, Vec<usize>) = rows.iter().partition(|&&r| x[r][feature] <= threshold);
                let (left, right) = (nodes.len(), nodes.len() + 1);
                nodes.push(Node::Leaf(0.0));
                nodes.push(Node::Leaf(0.0));
                nodes[id] = Node::Split { feature, threshold, left, right };
                stack.push((left, l));
                stack.push((right, r));
            }
        }
    }
    Tree { nodes }
}

/// A random forest (probability of the positive class = mean of the trees' leaf
/// probabilities, as scikit-learn's).
struct Forest {
    trees: Vec<Tree>,
}

impl Forest {
    fn fit(x: &[Vec<f64>], y: &[bool], params: &RealismParams, rng: &mut Rng) -> Forest {
        let n = x.len();
        let pos = y.iter().filter(|&&v| v).count().max(1) as f64;
        let neg = (n as f64 - pos).max(1.0);
        // Balanced class weights: n / (2 · class count).
        let w: Vec<f64> = y.iter().map(|&v| n as f64 / (2.0 * if v { pos } else { neg })).collect();
        let trees = (0..params.trees)
            .map(|_| {
                let rows: Vec<usize> = (0..params.max_samples.min(n)).map(|_| rng.below(n)).collect();
                grow(x, y, &w, rows, params.min_leaf, rng)
            })
            .collect();
        Forest { trees }
    }

    fn predict(&self, x: &[f64]) -> f64 {
        self.trees.iter().map(|t| t.predict(x)).sum::<f64>() / self.trees.len().max(1) as f64
    }
}

/// The test: real recordings (each its own fold) against generated trials, for each
/// feature set in `sets`.
pub fn realism_test(real: &[Sample], generated: &[Sample], sets: &[FeatureSet], params: &RealismParams) -> Vec<RealismResult> {
    let k = real.iter().filter(|s| !s.windows.is_empty()).count();
    if k < 2 || generated.iter().all(|s| s.windows.is_empty()) {
        return Vec::new();
    }
    // Folds: real recording i with windows is fold i; generated trials shuffled within
    // their stratum and dealt round-robin.
    let mut rng = Rng::new(params.seed ^ 0x5245_414c);
    let mut real_fold = Vec::new();
    let mut f = 0;
    for s in real {
        real_fold.push(f);
        if !s.windows.is_empty() {
            f += 1;
        }
    }
    let mut gen_fold = vec![0usize; generated.len()];
    let mut strata: Vec<u64> = generated.iter().map(|s| s.stratum).collect();
    strata.sort_unstable();
    strata.dedup();
    let mut offset = 0;
    for st in strata {
        let mut idx: Vec<usize> = (0..generated.len()).filter(|&i| generated[i].stratum == st).collect();
        rng.shuffle(&mut idx);
        for (j, &i) in idx.iter().enumerate() {
            gen_fold[i] = (j + offset) % k;
        }
        offset += idx.len();
    }
    let mut rows: Vec<(&WindowFeatures, bool, usize)> = Vec::new();
    for (s, &f) in real.iter().zip(&real_fold) {
        rows.extend(s.windows.iter().map(|w| (w, true, f)));
    }
    for (s, &f) in generated.iter().zip(&gen_fold) {
        rows.extend(s.windows.iter().map(|w| (w, false, f)));
    }
    let y: Vec<bool> = rows.iter().map(|r| r.1).collect();
    let n_real = y.iter().filter(|&&v| v).count();
    sets.iter()
        .map(|&set| {
            let x: Vec<Vec<f64>> = rows.iter().map(|r| r.0.of(set)).collect();
            let mut scores = vec![0.0; rows.len()];
            let mut fold_auc = Vec::with_capacity(k);
            for fold in 0..k {
                let train: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].2 != fold).collect();
                let test: Vec<usize> = (0..rows.len()).filter(|&i| rows[i].2 == fold).collect();
                let xt: Vec<Vec<f64>> = train.iter().map(|&i| x[i].clone()).collect();
                let yt: Vec<bool> = train.iter().map(|&i| y[i]).collect();
                let mut frng = Rng::for_keys(params.seed, &[fold as u64, set as u64]);
                let forest = Forest::fit(&xt, &yt, params, &mut frng);
                for &i in &test {
                    scores[i] = forest.predict(&x[i]);
                }
                let ys: Vec<bool> = test.iter().map(|&i| y[i]).collect();
                let ss: Vec<f64> = test.iter().map(|&i| scores[i]).collect();
                fold_auc.push(auc(&ys, &ss));
            }
            RealismResult { features: set, auc: auc(&y, &scores), fold_auc, windows: (n_real, rows.len() - n_real) }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auc_counts_ties_half() {
        assert_eq!(auc(&[true, false], &[1.0, 0.0]), 1.0);
        assert_eq!(auc(&[true, false], &[0.0, 1.0]), 0.0);
        assert_eq!(auc(&[true, false, true, false], &[0.5, 0.5, 0.5, 0.5]), 0.5);
        assert!((auc(&[true, true, false, false], &[0.9, 0.4, 0.5, 0.1]) - 0.75).abs() < 1e-12);
    }

    #[test]
    fn features_of_a_still_and_a_stepping_window() {
        let mut frames = vec![0.0; WINDOW * N_SENSORS];
        for i in 0..WINDOW {
            frames[i * N_SENSORS + 1] = 0.05 * (i / 10) as f64; // T-MCPJ: a step every 10 frames
        }
        let f = window_features(&frames, 0);
        assert_eq!(f.dynamics.len(), N_DYNAMICS);
        assert_eq!(f.postures.len(), N_POSTURES);
        // Sensor 0 is still: everything unchanged, no steps.
        assert_eq!(f.dynamics[1], 1.0);
        assert_eq!(f.dynamics[3], 0.0);
        // Sensor 1: five changes of 0.05 in 59 steps.
        assert!((f.dynamics[8 + 1] - 54.0 / 59.0).abs() < 1e-12);
        assert!((f.dynamics[8 + 3] - 0.05).abs() < 1e-12 && (f.dynamics[8 + 7] - 0.05).abs() < 1e-12);
        // Its range is 0.25; the correlation with a constant T-IPJ is 0.
        assert!((f.postures[2 + 1] - 0.25).abs() < 1e-12);
        assert_eq!(f.postures[2 * N_SENSORS], 0.0);
        // Summed speed: all power in the bands, shares sum to 1.
        let shares: f64 = f.dynamics[N_DYNAMICS - 6..].iter().sum();
        assert!((shares - 1.0).abs() < 1e-9, "{shares}");
    }

    #[test]
    fn the_test_separates_different_signals_and_not_equal_ones() {
        // Random walks on a coarse grid (real-like) against ones on a finer grid.
        let make = |seed: u64, step: f64| -> Sample {
            let mut rng = Rng::new(seed);
            let mut v = [0.0; N_SENSORS];
            let mut frames = Vec::new();
            for _ in 0..240 {
                for x in v.iter_mut() {
                    if rng.chance(0.1) {
                        *x += if rng.chance(0.5) { step } else { -step };
                    }
                }
                frames.extend_from_slice(&v);
            }
            Sample { windows: recording_windows(&frames), stratum: seed % 2 }
        };
        let real: Vec<Sample> = (0..3).map(|s| make(s, 0.06)).collect();
        let params = RealismParams { trees: 20, ..RealismParams::default() };
        let other: Vec<Sample> = (10..22).map(|s| make(s, 0.02)).collect();
        let r = realism_test(&real, &other, &[FeatureSet::Dynamics], &params);
        assert!(r[0].auc > 0.95, "{r:?}");
        let same: Vec<Sample> = (10..22).map(|s| make(s, 0.06)).collect();
        let r = realism_test(&real, &same, &[FeatureSet::Dynamics], &params);
        assert!(r[0].auc < 0.75, "{r:?}");
        assert_eq!(r[0].fold_auc.len(), 3);
    }
}
