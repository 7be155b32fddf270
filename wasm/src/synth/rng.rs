//! The generator's own pseudo-random numbers: SplitMix64 to seed, xoshiro256** to draw.
//!
//! Only integer operations, `+ − × /` and `sqrt` on `f64` are used (no `ln` or `sin`;
//! `exp` is [`portable_exp`], built from them), so
//! a seed gives the same numbers — and the generator the same bytes — on every platform,
//! natively and in WebAssembly. Normal deviates are Irwin–Hall sums of four uniforms
//! scaled to unit variance (bounded at ±3.46 σ, which suits sensor noise and person
//! variation: no absurd outliers).

/// One step of SplitMix64 (Steele, Lea, Flood 2014): advances `state`, returns 64 bits.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A stream seed derived from a base seed and a path of keys (subject, setup, trial …),
/// so that each trial has its own stream and can be generated alone, in any order.
pub fn derive_seed(seed: u64, keys: &[u64]) -> u64 {
    let mut state = seed;
    let mut out = splitmix64(&mut state);
    for &k in keys {
        state ^= k.wrapping_mul(0xD6E8_FEB8_6659_FD93).rotate_left(17) ^ out;
        out = splitmix64(&mut state);
    }
    out
}

/// xoshiro256** (Blackman, Vigna 2018) seeded through SplitMix64.
#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    /// A generator whose four state words come from SplitMix64 on `seed`.
    pub fn new(seed: u64) -> Rng {
        let mut st = seed;
        Rng {
            s: [
                splitmix64(&mut st),
                splitmix64(&mut st),
                splitmix64(&mut st),
                splitmix64(&mut st),
            ],
        }
    }

    /// A generator for the stream `derive_seed(seed, keys)`.
    pub fn for_keys(seed: u64, keys: &[u64]) -> Rng {
        Rng::new(derive_seed(seed, keys))
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in `0..n` (0 when `n == 0`), by the multiply-high method.
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// Approximately standard normal: Irwin–Hall sum of 4 uniforms, unit variance,
    /// bounded at ±2·√3.
    pub fn normal(&mut self) -> f64 {
        let s = self.uniform() + self.uniform() + self.uniform() + self.uniform();
        (s - 2.0) * 1.732_050_807_568_877_2
    }

    /// Normal with mean `mean` and standard deviation `sd`.
    pub fn gauss(&mut self, mean: f64, sd: f64) -> f64 {
        mean + sd * self.normal()
    }

    /// Log-uniform factor of mean square 1: `e^(spread·u)` for `u` uniform in [−1, 1),
    /// divided by the root of its mean square `sinh(2·spread)/(2·spread)`, so it scales a
    /// standard deviation without changing the variance it gives on average; the
    /// extremes are `e^(±spread)` times that.
    pub fn log_uniform_factor(&mut self, spread: f64) -> f64 {
        if spread <= 0.0 {
            return 1.0;
        }
        let u = self.range(-1.0, 1.0);
        let mean_square = (portable_exp(2.0 * spread) - portable_exp(-2.0 * spread)) / (4.0 * spread);
        portable_exp(spread * u) / mean_square.sqrt()
    }

    /// Index drawn with probability proportional to `weights` (all ≥ 0, not all 0;
    /// otherwise 0).
    pub fn weighted(&mut self, weights: &[f64]) -> usize {
        let total: f64 = weights.iter().sum();
        if total <= 0.0 {
            return 0;
        }
        let mut x = self.uniform() * total;
        for (i, &w) in weights.iter().enumerate() {
            if x < w {
                return i;
            }
            x -= w;
        }
        weights.len().saturating_sub(1)
    }

    /// Fisher–Yates shuffle in place.
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i + 1);
            items.swap(i, j);
        }
    }
}

/// `e^x` from `+ − × /` alone (the platform's `exp` may differ in the last bit between
/// targets): `x` is halved until |x| < 1/16, a 12-term Taylor series is summed, and the
/// result squared back up. Relative error below 1e-13 for |x| ≤ 8 (tested).
pub fn portable_exp(x: f64) -> f64 {
    let mut r = x;
    let mut halvings = 0;
    while r.abs() >= 0.0625 && halvings < 60 {
        r *= 0.5;
        halvings += 1;
    }
    let mut term = 1.0;
    let mut sum = 1.0;
    for k in 1..=12 {
        term *= r / k as f64;
        sum += term;
    }
    for _ in 0..halvings {
        sum *= sum;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn portable_exp_matches_exp_and_the_factor_has_mean_square_one() {
        for i in -80..=80 {
            let x = i as f64 / 10.0;
            let rel = (portable_exp(x) - x.exp()).abs() / x.exp();
            assert!(rel < 1e-13, "x {x}: {rel}");
        }
        let mut rng = Rng::new(4);
        let n = 200_000;
        let (mut sum_sq, mut lo, mut hi) = (0.0, f64::MAX, 0.0_f64);
        for _ in 0..n {
            let f = rng.log_uniform_factor(1.6);
            sum_sq += f * f;
            lo = lo.min(f);
            hi = hi.max(f);
        }
        assert!((sum_sq / n as f64 - 1.0).abs() < 0.01, "mean square {}", sum_sq / n as f64);
        let rms = (3.2_f64.sinh() / 3.2).sqrt();
        assert!((lo - (-1.6_f64).exp() / rms).abs() < 1e-3 && (hi - 1.6_f64.exp() / rms).abs() < 1e-3);
        assert_eq!(Rng::new(1).log_uniform_factor(0.0), 1.0);
    }

    #[test]
    fn same_seed_same_stream_and_keys_separate_streams() {
        let mut a = Rng::new(7);
        let mut b = Rng::new(7);
        let xs: Vec<u64> = (0..100).map(|_| a.next_u64()).collect();
        let ys: Vec<u64> = (0..100).map(|_| b.next_u64()).collect();
        assert_eq!(xs, ys);
        assert_ne!(derive_seed(7, &[1, 2]), derive_seed(7, &[2, 1]));
        assert_ne!(derive_seed(7, &[1]), derive_seed(8, &[1]));
    }

    #[test]
    fn splitmix_matches_reference_values() {
        // Reference output of SplitMix64 from state 0 (Vigna's splitmix64.c).
        let mut st = 0u64;
        assert_eq!(splitmix64(&mut st), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix64(&mut st), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn uniform_normal_and_below_have_the_right_moments() {
        let mut r = Rng::new(1);
        let n = 200_000;
        let (mut su, mut sn, mut sn2) = (0.0, 0.0, 0.0);
        let mut counts = [0usize; 5];
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            su += u;
            let z = r.normal();
            assert!(z.abs() <= 3.465);
            sn += z;
            sn2 += z * z;
            counts[r.below(5)] += 1;
        }
        let nf = n as f64;
        assert!((su / nf - 0.5).abs() < 0.005);
        assert!((sn / nf).abs() < 0.01);
        assert!((sn2 / nf - 1.0).abs() < 0.01);
        for c in counts {
            assert!((c as f64 / nf - 0.2).abs() < 0.005, "{counts:?}");
        }
    }

    #[test]
    fn weighted_and_shuffle() {
        let mut r = Rng::new(3);
        let mut hits = [0usize; 3];
        for _ in 0..30_000 {
            hits[r.weighted(&[1.0, 0.0, 3.0])] += 1;
        }
        assert_eq!(hits[1], 0);
        assert!((hits[2] as f64 / hits[0] as f64 - 3.0).abs() < 0.2, "{hits:?}");
        let mut v: Vec<u32> = (0..20).collect();
        r.shuffle(&mut v);
        let mut sorted = v.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..20).collect::<Vec<_>>());
        assert_ne!(v, sorted);
    }
}
