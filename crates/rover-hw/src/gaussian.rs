//! Standard normal samples by the Box-Muller transform, so no distribution crate is needed.

use rand::{Rng, RngExt};

/// One standard normal sample. Box-Muller: for `u1` in `(0, 1]` and `u2` in `[0, 1)`,
/// `sqrt(-2 ln u1) cos(2 pi u2)` is N(0, 1). The sine half is discarded to keep the
/// stream of draws simple to reason about (one sample, two uniforms).
pub(crate) fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::standard_normal;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn samples_have_zero_mean_and_unit_variance() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let samples: Vec<f64> = (0..n).map(|_| standard_normal(&mut rng)).collect();
        let mean = samples.iter().sum::<f64>() / n as f64;
        let variance = samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n as f64;
        // Five standard errors: sd(mean) = 1/sqrt(n), sd(variance) = sqrt(2/n).
        assert!(mean.abs() < 5.0 / (n as f64).sqrt(), "mean {mean}");
        assert!(
            (variance - 1.0).abs() < 5.0 * (2.0 / n as f64).sqrt(),
            "variance {variance}"
        );
    }
}
