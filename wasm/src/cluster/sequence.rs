//! Trials as sequences of segment-cluster ids and their similarity (paper §5.2): runs of
//! equal ids collapse (111233331 → 1231), and two sequences compare by the weighted
//! longest common subsequence, `LCS / min(len)`.

/// The sequence with runs of equal ids collapsed to one id (paper §5.2).
pub fn collapse_runs(ids: &[u32]) -> Vec<u32> {
    let mut out: Vec<u32> = Vec::with_capacity(ids.len());
    for &id in ids {
        if out.last() != Some(&id) {
            out.push(id);
        }
    }
    out
}

/// Length of the longest common subsequence (not necessarily contiguous), O(|a|·|b|)
/// time, O(|b|) memory.
pub fn lcs_len(a: &[u32], b: &[u32]) -> usize {
    let mut prev = vec![0usize; b.len() + 1];
    let mut cur = vec![0usize; b.len() + 1];
    for &x in a {
        for (j, &y) in b.iter().enumerate() {
            cur[j + 1] = if x == y { prev[j] + 1 } else { cur[j].max(prev[j + 1]) };
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// Weighted LCS `LCS(a, b) / min(|a|, |b|)` (paper §5.2), in [0, 1]; 0 when either
/// sequence is empty.
pub fn weighted_lcs(a: &[u32], b: &[u32]) -> f64 {
    let shorter = a.len().min(b.len());
    if shorter == 0 {
        0.0
    } else {
        lcs_len(a, b) as f64 / shorter as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_example_collapses() {
        assert_eq!(collapse_runs(&[1, 1, 1, 2, 3, 3, 3, 3, 1]), vec![1, 2, 3, 1]);
        assert_eq!(collapse_runs(&[]), Vec::<u32>::new());
        assert_eq!(collapse_runs(&[4, 4]), vec![4]);
    }

    /// Every subsequence of `a` checked against `b` (oracle for short sequences).
    fn lcs_brute(a: &[u32], b: &[u32]) -> usize {
        let is_sub = |s: &[u32], t: &[u32]| {
            let mut it = t.iter();
            s.iter().all(|x| it.any(|y| y == x))
        };
        (0u32..1 << a.len())
            .filter_map(|mask| {
                let s: Vec<u32> = (0..a.len()).filter(|k| mask >> k & 1 == 1).map(|k| a[k]).collect();
                is_sub(&s, b).then_some(s.len())
            })
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn lcs_equals_brute_force() {
        let mut s = 88172645463325252u64;
        let mut next = move |k: u64| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % k) as u32
        };
        for _ in 0..300 {
            let a: Vec<u32> = (0..next(9)).map(|_| next(4)).collect();
            let b: Vec<u32> = (0..next(9)).map(|_| next(4)).collect();
            assert_eq!(lcs_len(&a, &b), lcs_brute(&a, &b), "{a:?} {b:?}");
            assert_eq!(lcs_len(&a, &b), lcs_len(&b, &a));
        }
    }

    #[test]
    fn weighted_lcs_values() {
        // Rest–grasp–rest of the same grasp cluster, and of another one.
        assert_eq!(weighted_lcs(&[0, 5, 0], &[0, 5, 0]), 1.0);
        assert_eq!(weighted_lcs(&[0, 5, 0], &[0, 6, 0]), 2.0 / 3.0);
        // An over-segmented grasp still contains the other sequence.
        assert_eq!(weighted_lcs(&[0, 5, 7, 0], &[0, 5, 0]), 1.0);
        assert_eq!(weighted_lcs(&[1, 2, 3, 1], &[3, 1]), 1.0);
        assert_eq!(weighted_lcs(&[], &[1]), 0.0);
    }
}
