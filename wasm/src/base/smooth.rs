//! A centred moving average, shared by the speed baseline (docs/baselines.md) and the
//! still merge (docs/method.md §4 step 4).

/// Centred moving average over `window` frames (shrinking at the borders).
pub fn smooth(values: &[f64], window: usize) -> Vec<f64> {
    let half = window.max(1) / 2;
    let n = values.len();
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + values[i];
    }
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(n));
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_averages_a_centred_window() {
        assert_eq!(smooth(&[0.0, 3.0, 0.0, 0.0], 3), vec![1.5, 1.0, 1.0, 0.0]);
        assert_eq!(smooth(&[1.0, 2.0], 1), vec![1.0, 2.0]);
        assert!(smooth(&[], 5).is_empty());
    }
}
