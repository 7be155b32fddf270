//! The clustering quality measures of paper §6.3 (Table 3), plus ARI and NMI, for one set
//! of trials from its trial clusters and the trials' classes.
//!
//! Exact definitions (Table 3's caption and text, checked against its numbers):
//! - A trial cluster of one trial is *disregarded*; its trial is **unidentified**.
//!   **found** = trials in clusters of at least two trials = trials − unidentified.
//! - **# clusters** counts the clusters of at least two trials (set 07 of Table 3 has 13
//!   unidentified trials but 10 clusters); **# classes** the distinct classes of all the
//!   set's trials.
//! - Each cluster takes its majority class (ties: the smallest class id). **correct** =
//!   Σ over clusters of the trials of its majority class; **incorrect** = found − correct.
//! - **purity** = correct / found (Table 3: set 02, 43 / 53 = 0.811; set 08, 43 / 54 = 0.796).
//! - **precision, recall** over pairs of *found* trials: a pair in one cluster is a
//!   predicted positive, a pair of one class a true one; precision = true positive pairs /
//!   pairs in clusters, recall = true positive pairs / pairs of one class among the found
//!   trials. Unidentified trials form no pairs (Table 3: set 01 with 2 unidentified trials
//!   has recall 1.000); F1 = 2PR / (P + R). A ratio with a zero denominator is 0.
//! - **ARI, NMI** (beyond the paper) compare the full partition, every unidentified trial
//!   its own cluster, with the classes, over all trials: the adjusted Rand index of
//!   Hubert and Arabie, and the mutual information normalised by the arithmetic mean of
//!   the two entropies (natural log). Both are 1 for identical partitions, including the
//!   degenerate ones (one block each, or all singletons each).
//! - **mean/total** (Table 3's last column): # clusters, # classes, purity, precision,
//!   recall, F1, ARI and NMI are means over the sets (Table 3's mean F1 0.892 is the mean of
//!   the sets' F1, not the F1 of the mean P and R); trials, found, correct, incorrect and
//!   unidentified are totals.
use super::ClusterError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The measures of one set (one row group of Table 3, one column there).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetScores {
    /// Trial clusters with at least two trials.
    pub clusters: usize,
    /// Distinct classes among the set's trials.
    pub classes: usize,
    /// correct / found.
    pub purity: f64,
    /// Trials in the set.
    pub trials: usize,
    /// Trials in clusters of at least two trials.
    pub found: usize,
    /// Found trials of their cluster's majority class.
    pub correct: usize,
    /// found − correct.
    pub incorrect: usize,
    /// Trials alone in their cluster.
    pub unidentified: usize,
    /// Pairwise precision over the found trials.
    pub precision: f64,
    /// Pairwise recall over the found trials.
    pub recall: f64,
    /// Harmonic mean of precision and recall.
    pub f1: f64,
    /// Adjusted Rand index over all trials (singletons as their own clusters).
    pub ari: f64,
    /// Normalised mutual information (arithmetic mean) over all trials.
    pub nmi: f64,
}

/// Table 3's last column over several sets (module docs: means and totals).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Mean number of clusters.
    pub clusters: f64,
    /// Mean number of classes.
    pub classes: f64,
    /// Mean purity.
    pub purity: f64,
    /// Total trials.
    pub trials: usize,
    /// Total found.
    pub found: usize,
    /// Total correct.
    pub correct: usize,
    /// Total incorrect.
    pub incorrect: usize,
    /// Total unidentified.
    pub unidentified: usize,
    /// Mean precision.
    pub precision: f64,
    /// Mean recall.
    pub recall: f64,
    /// Mean F1.
    pub f1: f64,
    /// Mean ARI.
    pub ari: f64,
    /// Mean NMI.
    pub nmi: f64,
}

fn pairs(n: usize) -> f64 {
    (n * n.saturating_sub(1) / 2) as f64
}

fn ratio(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        0.0
    } else {
        a / b
    }
}

/// Class counts per cluster: `cluster → (class → trials)`, both ordered.
fn contingency(trial_cluster: &[u32], class: &[u32]) -> Result<BTreeMap<u32, BTreeMap<u32, usize>>, ClusterError> {
    if trial_cluster.len() != class.len() {
        return Err(ClusterError(format!("{} cluster ids for {} classes", trial_cluster.len(), class.len())));
    }
    let mut table: BTreeMap<u32, BTreeMap<u32, usize>> = BTreeMap::new();
    for (&k, &c) in trial_cluster.iter().zip(class) {
        *table.entry(k).or_default().entry(c).or_default() += 1;
    }
    Ok(table)
}

/// The majority class of a cluster's class counts (ties: the smallest class id).
fn majority(counts: &BTreeMap<u32, usize>) -> (u32, usize) {
    counts.iter().fold((0, 0), |best, (&c, &n)| if n > best.1 { (c, n) } else { best })
}

/// Scores one set: `trial_cluster[t]` is trial `t`'s cluster id, `class[t]` its class.
pub fn score_set(trial_cluster: &[u32], class: &[u32]) -> Result<SetScores, ClusterError> {
    let table = contingency(trial_cluster, class)?;
    let trials = class.len();
    let mut classes: Vec<u32> = class.to_vec();
    classes.sort_unstable();
    classes.dedup();
    let (mut clusters, mut found, mut correct) = (0, 0, 0);
    let (mut tp, mut predicted) = (0.0, 0.0);
    let mut found_per_class: BTreeMap<u32, usize> = BTreeMap::new();
    for counts in table.values() {
        let size: usize = counts.values().sum();
        if size < 2 {
            continue;
        }
        clusters += 1;
        found += size;
        correct += majority(counts).1;
        predicted += pairs(size);
        for (&c, &n) in counts {
            tp += pairs(n);
            *found_per_class.entry(c).or_default() += n;
        }
    }
    let actual: f64 = found_per_class.values().map(|&n| pairs(n)).sum();
    let precision = ratio(tp, predicted);
    let recall = ratio(tp, actual);
    Ok(SetScores {
        clusters,
        classes: classes.len(),
        purity: ratio(correct as f64, found as f64),
        trials,
        found,
        correct,
        incorrect: found - correct,
        unidentified: trials - found,
        precision,
        recall,
        f1: ratio(2.0 * precision * recall, precision + recall),
        ari: adjusted_rand_index(&table, trials),
        nmi: normalised_mutual_information(&table, trials),
    })
}

/// Row (cluster) and column (class) sums of the contingency table.
fn marginals(table: &BTreeMap<u32, BTreeMap<u32, usize>>) -> (Vec<usize>, Vec<usize>) {
    let rows = table.values().map(|c| c.values().sum()).collect();
    let mut cols: BTreeMap<u32, usize> = BTreeMap::new();
    for counts in table.values() {
        for (&c, &n) in counts {
            *cols.entry(c).or_default() += n;
        }
    }
    (rows, cols.into_values().collect())
}

/// Adjusted Rand index (Hubert and Arabie 1985) of the clusters against the classes.
fn adjusted_rand_index(table: &BTreeMap<u32, BTreeMap<u32, usize>>, n: usize) -> f64 {
    let (rows, cols) = marginals(table);
    let index: f64 = table.values().flat_map(|c| c.values()).map(|&v| pairs(v)).sum();
    let a: f64 = rows.iter().map(|&v| pairs(v)).sum();
    let b: f64 = cols.iter().map(|&v| pairs(v)).sum();
    let total = pairs(n);
    let expected = if total == 0.0 { 0.0 } else { a * b / total };
    let max = 0.5 * (a + b);
    if max == expected {
        // Only when both partitions are one block or both all singletons: identical.
        1.0
    } else {
        (index - expected) / (max - expected)
    }
}

/// Mutual information over the arithmetic mean of the entropies (natural log).
fn normalised_mutual_information(table: &BTreeMap<u32, BTreeMap<u32, usize>>, n: usize) -> f64 {
    if n == 0 {
        return 1.0;
    }
    let nf = n as f64;
    let (rows, cols) = marginals(table);
    let entropy = |m: &[usize]| -> f64 { m.iter().filter(|&&v| v > 0).map(|&v| -(v as f64 / nf) * (v as f64 / nf).ln()).sum() };
    let (hu, hv) = (entropy(&rows), entropy(&cols));
    let mut col_sum: BTreeMap<u32, usize> = BTreeMap::new();
    for counts in table.values() {
        for (&c, &v) in counts {
            *col_sum.entry(c).or_default() += v;
        }
    }
    let mut mi = 0.0;
    for (counts, &a) in table.values().zip(&rows) {
        for (c, &v) in counts {
            if v > 0 {
                let b = col_sum[c] as f64;
                mi += v as f64 / nf * (nf * v as f64 / (a as f64 * b)).ln();
            }
        }
    }
    if hu + hv == 0.0 {
        1.0
    } else {
        (2.0 * mi / (hu + hv)).clamp(0.0, 1.0)
    }
}

/// Table 3's last column (module docs).
pub fn summarise(sets: &[SetScores]) -> Summary {
    let mean = |f: &dyn Fn(&SetScores) -> f64| ratio(sets.iter().map(f).sum(), sets.len() as f64);
    let total = |f: &dyn Fn(&SetScores) -> usize| sets.iter().map(f).sum();
    Summary {
        clusters: mean(&|s| s.clusters as f64),
        classes: mean(&|s| s.classes as f64),
        purity: mean(&|s| s.purity),
        trials: total(&|s| s.trials),
        found: total(&|s| s.found),
        correct: total(&|s| s.correct),
        incorrect: total(&|s| s.incorrect),
        unidentified: total(&|s| s.unidentified),
        precision: mean(&|s| s.precision),
        recall: mean(&|s| s.recall),
        f1: mean(&|s| s.f1),
        ari: mean(&|s| s.ari),
        nmi: mean(&|s| s.nmi),
    }
}

/// The classes × clusters matrix of paper Fig. 7, flat for drawing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClassClusterMatrix {
    /// Class ids of the rows, ascending.
    pub classes: Vec<u32>,
    /// Trials per class (row totals, Fig. 7's right-hand number).
    pub class_trials: Vec<usize>,
    /// Trial-cluster ids of the columns: clusters of at least two trials ordered by
    /// (majority class, smallest trial index), then the singletons by trial index.
    pub clusters: Vec<u32>,
    /// Majority class of each column.
    pub majority: Vec<u32>,
    /// Trials per column.
    pub cluster_trials: Vec<usize>,
    /// Row-major `classes.len() × clusters.len()` trial counts.
    pub counts: Vec<usize>,
}

/// The classes × clusters matrix (paper Fig. 7) of one set.
pub fn class_cluster_matrix(trial_cluster: &[u32], class: &[u32]) -> Result<ClassClusterMatrix, ClusterError> {
    let table = contingency(trial_cluster, class)?;
    let mut classes: Vec<u32> = class.to_vec();
    classes.sort_unstable();
    classes.dedup();
    let first_trial = |k: u32| trial_cluster.iter().position(|&c| c == k).unwrap_or(usize::MAX);
    let mut columns: Vec<(bool, u32, usize, u32)> = table
        .iter()
        .map(|(&k, counts)| {
            let size: usize = counts.values().sum();
            let singleton = size < 2;
            let major = majority(counts).0;
            (singleton, if singleton { 0 } else { major }, first_trial(k), k)
        })
        .collect();
    columns.sort_unstable();
    let mut counts = vec![0; classes.len() * columns.len()];
    for (col, &(_, _, _, k)) in columns.iter().enumerate() {
        for (c, &n) in &table[&k] {
            if let Ok(row) = classes.binary_search(c) {
                counts[row * columns.len() + col] = n;
            }
        }
    }
    Ok(ClassClusterMatrix {
        class_trials: classes.iter().map(|c| class.iter().filter(|&x| x == c).count()).collect(),
        classes,
        clusters: columns.iter().map(|c| c.3).collect(),
        majority: columns.iter().map(|c| majority(&table[&c.3]).0).collect(),
        cluster_trials: columns.iter().map(|c| table[&c.3].values().sum()).collect(),
        counts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn a_hand_made_set() {
        // 10 trials, classes A = 1 (4 trials), B = 2 (3), C = 3 (3).
        // Clusters: k0 = {A, A, A, B}, k1 = {B, B}, k2 = {C, C}, k3 = {A} (singleton), k4 = {C}.
        let class = [1, 1, 1, 2, 2, 2, 3, 3, 1, 3];
        let cluster = [0, 0, 0, 0, 1, 1, 2, 2, 3, 4];
        let s = score_set(&cluster, &class).unwrap();
        assert_eq!((s.clusters, s.classes, s.trials), (3, 3, 10));
        assert_eq!((s.found, s.correct, s.incorrect, s.unidentified), (8, 7, 1, 2));
        assert!(close(s.purity, 7.0 / 8.0));
        // Pairs in clusters: C(4,2)+1+1 = 8; true ones: C(3,2)+1+1 = 5.
        // Same-class pairs among the found: A 3 → 3, B 3 → 3, C 2 → 1: 7.
        assert!(close(s.precision, 5.0 / 8.0));
        assert!(close(s.recall, 5.0 / 7.0));
        assert!(close(s.f1, 2.0 * (5.0 / 8.0) * (5.0 / 7.0) / (5.0 / 8.0 + 5.0 / 7.0)));
        // ARI over all 10 trials: cells 3,1 | 2 | 2 | 1 | 1 → Σ C(n,2) = 3+0+1+1 = 5;
        // clusters 4,2,2,1,1 → 6+1+1 = 8; classes 4,3,3 → 6+3+3 = 12; C(10,2) = 45.
        // expected = 8·12/45 = 32/15; max = 10; ARI = (5 − 32/15) / (10 − 32/15) = 43/118.
        assert!(close(s.ari, 43.0 / 118.0), "{}", s.ari);
        // NMI by hand: H(clusters) over sizes 4,2,2,1,1; H(classes) over 4,3,3;
        // I = Σ n_kc/N ln(N n_kc / (a_k b_c)).
        let l = |x: f64| x.ln();
        let h_u = -(0.4 * l(0.4) + 2.0 * 0.2 * l(0.2) + 2.0 * 0.1 * l(0.1));
        let h_v = -(0.4 * l(0.4) + 2.0 * 0.3 * l(0.3));
        let mi = 0.3 * l(10.0 * 3.0 / (4.0 * 4.0)) // k0, A
            + 0.1 * l(10.0 * 1.0 / (4.0 * 3.0)) // k0, B
            + 0.2 * l(10.0 * 2.0 / (2.0 * 3.0)) // k1, B
            + 0.2 * l(10.0 * 2.0 / (2.0 * 3.0)) // k2, C
            + 0.1 * l(10.0 * 1.0 / (1.0 * 4.0)) // k3, A
            + 0.1 * l(10.0 * 1.0 / (1.0 * 3.0)); // k4, C
        assert!(close(s.nmi, 2.0 * mi / (h_u + h_v)), "{} vs {}", s.nmi, 2.0 * mi / (h_u + h_v));
        // Cluster ids are arbitrary labels: renaming them changes nothing.
        let renamed: Vec<u32> = cluster.iter().map(|&k| 100 - k).collect();
        let r = score_set(&renamed, &class).unwrap();
        assert!(close(r.nmi, s.nmi));
        assert_eq!(SetScores { nmi: s.nmi, ..r }, s);
    }

    #[test]
    fn perfect_and_degenerate_sets() {
        let class = [1, 1, 2, 2, 3, 3];
        let s = score_set(&[5, 5, 7, 7, 9, 9], &class).unwrap();
        assert_eq!((s.purity, s.precision, s.recall, s.f1, s.ari, s.nmi), (1.0, 1.0, 1.0, 1.0, 1.0, 1.0));
        // Everything in one cluster: purity 1/3, precision 3/15, recall 1; ARI 0.
        let s = score_set(&[0; 6], &class).unwrap();
        assert!(close(s.purity, 2.0 / 6.0));
        assert!(close(s.precision, 3.0 / 15.0));
        assert_eq!(s.recall, 1.0);
        assert!(close(s.ari, 0.0));
        assert!(close(s.nmi, 0.0));
        // Nothing grouped: all unidentified, zero ratios; ARI/NMI of all singletons vs classes.
        let s = score_set(&[0, 1, 2, 3, 4, 5], &class).unwrap();
        assert_eq!((s.clusters, s.found, s.unidentified), (0, 0, 6));
        assert_eq!((s.purity, s.precision, s.recall, s.f1), (0.0, 0.0, 0.0, 0.0));
        assert!(close(s.ari, 0.0));
        // Identical degenerate partitions score 1.
        assert_eq!(score_set(&[0, 1, 2], &[4, 5, 6]).unwrap().ari, 1.0);
        assert_eq!(score_set(&[0, 0], &[3, 3]).unwrap().nmi, 1.0);
        assert!(score_set(&[0], &[1, 2]).is_err());
    }

    #[test]
    fn table_3_set_02_counts_and_the_summary() {
        // A set shaped like Table 3's set 02 (area): 55 trials, 11 classes × 5; one
        // cluster holds two classes (10 trials, majority 5), 8 classes are clean (40),
        // the last class splits 3 + 2 singletons — found 53, correct 48, incorrect 5.
        let mut class = Vec::new();
        let mut cluster = Vec::new();
        for c in 0..11u32 {
            for t in 0..5u32 {
                class.push(c);
                cluster.push(match c {
                    0 | 1 => 0,
                    10 if t >= 3 => 100 + t,
                    _ => c,
                });
            }
        }
        let s = score_set(&cluster, &class).unwrap();
        assert_eq!((s.clusters, s.classes, s.trials, s.found, s.correct, s.incorrect, s.unidentified), (10, 11, 55, 53, 48, 5, 2));
        // Pairs in clusters: C(10,2) + 8·C(5,2) + C(3,2) = 45 + 80 + 3 = 128; true: 20 + 80 + 3.
        assert!(close(s.precision, 103.0 / 128.0));
        assert_eq!(s.recall, 1.0);
        let perfect = score_set(&[0, 0, 1, 1], &[1, 1, 2, 2]).unwrap();
        let m = summarise(&[s.clone(), perfect]);
        assert_eq!((m.trials, m.found, m.unidentified), (59, 57, 2));
        assert!(close(m.clusters, 6.0));
        assert!(close(m.f1, (s.f1 + 1.0) / 2.0));
        assert_eq!(summarise(&[]).f1, 0.0);
    }

    #[test]
    fn the_fig_7_matrix() {
        let class = [1, 1, 1, 2, 2, 2, 3, 3, 1, 3];
        let cluster = [4, 4, 4, 4, 0, 0, 2, 2, 3, 1];
        let m = class_cluster_matrix(&cluster, &class).unwrap();
        assert_eq!(m.classes, vec![1, 2, 3]);
        assert_eq!(m.class_trials, vec![4, 3, 3]);
        // Columns: k4 (majority 1), k0 (2), k2 (3), then singletons k3 (trial 8), k1 (trial 9).
        assert_eq!(m.clusters, vec![4, 0, 2, 3, 1]);
        assert_eq!(m.majority, vec![1, 2, 3, 1, 3]);
        assert_eq!(m.cluster_trials, vec![4, 2, 2, 1, 1]);
        assert_eq!(m.counts, vec![3, 0, 0, 1, 0, 1, 2, 0, 0, 0, 0, 0, 2, 0, 1]);
    }
}
