//! The Berry-Esseen bound on the central-limit error of a sum of independent variables
//! (thesis sec. 3.3, eq. 3.5), and that error for sums of zero-mean uniform variables,
//! simulated and (for identical variables) exact: the two panels of Fig. 3-2.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::PlanError;

/// The constant `c` of eq. 3.5 as the thesis takes it: `(2 pi)^-0.5`, about 0.4.
pub const THESIS_C: f64 = 0.4;

/// The point `z` at which Fig. 3-2 compares the distributions.
pub const THESIS_Z: f64 = 1.0;

/// The largest variance of Fig. 3-2(b): variances are drawn uniformly on `[0, 20^2 / 3]`.
pub const FIG_3_2_MAX_VARIANCE: f64 = 400.0 / 3.0;

/// Samples per random stream in [`simulated_clt_error`].
const SAMPLES_PER_CHUNK: usize = 4096;

/// The Berry-Esseen bound `c L_n / (1 + |z|)^3` on `|P(Z_n <= z) - Phi(z)|` (eq. 3.5).
pub fn berry_esseen_bound(lyapunov_ratio: f64, z: f64, c: f64) -> f64 {
    c * lyapunov_ratio / (1.0 + z.abs()).powi(3)
}

/// `L_n = sum E|X_i|^3 / (sum sigma_i^2)^(3/2)` for zero-mean uniform variables of the given
/// variances. A uniform variable on `[-a, a]` has variance `a^2 / 3` and `E|X|^3 = a^3 / 4`.
pub fn lyapunov_ratio_uniform(variances: &[f64]) -> f64 {
    let third: f64 = variances
        .iter()
        .map(|&v| (3.0 * v).sqrt().powi(3) / 4.0)
        .sum();
    let total: f64 = variances.iter().sum();
    third / total.powf(1.5)
}

/// The standard normal distribution function `Phi(z)`, through the complementary error
/// function of Numerical Recipes (`erfcc`, fractional error below 1.2e-7), far below the
/// errors Fig. 3-2 measures.
pub fn standard_normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let polynomial = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let value = t * polynomial.exp();
    if x >= 0.0 { value } else { 2.0 - value }
}

/// `|P(Z_n <= z) - Phi(z)|` estimated from `samples` sums of zero-mean uniform variables with
/// the given variances, `Z_n` the standardised sum. Seeded and parallel; the same seed gives
/// the same answer whatever the thread count.
///
/// Errors: no variances, a variance negative or not finite, all variances zero, or no
/// samples.
pub fn simulated_clt_error(
    variances: &[f64],
    z: f64,
    samples: usize,
    seed: u64,
) -> Result<f64, PlanError> {
    check_variances(variances)?;
    if samples == 0 {
        return Err(PlanError::InvalidParameter {
            name: "samples",
            value: 0.0,
            requirement: "at least 1",
        });
    }
    let half_widths: Vec<f64> = variances.iter().map(|&v| (3.0 * v).sqrt()).collect();
    let threshold = z * variances.iter().sum::<f64>().sqrt();
    let chunks = samples.div_ceil(SAMPLES_PER_CHUNK);
    let below: usize = (0..chunks)
        .into_par_iter()
        .map(|chunk| {
            let count = SAMPLES_PER_CHUNK.min(samples - chunk * SAMPLES_PER_CHUNK);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(chunk as u64);
            (0..count)
                .filter(|_| {
                    let sum: f64 = half_widths
                        .iter()
                        .map(|&a| a * (2.0 * rng.random::<f64>() - 1.0))
                        .sum();
                    sum <= threshold
                })
                .count()
        })
        .sum();
    Ok((below as f64 / samples as f64 - standard_normal_cdf(z)).abs())
}

/// The exact `|P(Z_n <= z) - Phi(z)|` for the sum of `n` identical zero-mean uniform
/// variables (Irwin-Hall distribution); None for `n = 0` or `n > 20`, where the alternating
/// sum loses its precision in `f64`.
pub fn exact_clt_error_identical(n: usize, z: f64) -> Option<f64> {
    if n == 0 || n > 20 {
        return None;
    }
    // With U_i uniform on [0, 1], Z_n <= z exactly when sum U_i <= (n + z sqrt(n / 3)) / 2.
    let nf = n as f64;
    let t = (0.5 * (nf + z * (nf / 3.0).sqrt())).clamp(0.0, nf);
    let mut sum = 0.0;
    let mut binomial = 1.0;
    let mut factorial = 1.0;
    for k in 1..=n {
        factorial *= k as f64;
    }
    for k in 0..=(t.floor() as usize).min(n) {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        sum += sign * binomial * (t - k as f64).powi(n as i32);
        binomial = binomial * (nf - k as f64) / (k as f64 + 1.0);
    }
    Some((sum / factorial - standard_normal_cdf(z)).abs())
}

/// One point of Fig. 3-2: the bound and the simulated error for the first `n` variables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CltErrorPoint {
    /// Number of variables summed.
    pub n: usize,
    /// `L_n` of the first `n` variables.
    pub lyapunov_ratio: f64,
    /// The Berry-Esseen bound with the given `c` and `z`.
    pub bound: f64,
    /// The simulated `|P(Z_n <= z) - Phi(z)|`.
    pub simulated: f64,
}

/// Fig. 3-2 for the sums of the first `n = 1, 2, ..., variances.len()` variables: the bound
/// (constant `c`) and the simulated error at `z`, each `n` from its own seeded stream.
pub fn clt_error_curve(
    variances: &[f64],
    z: f64,
    c: f64,
    samples: usize,
    seed: u64,
) -> Result<Vec<CltErrorPoint>, PlanError> {
    (1..=variances.len())
        .map(|n| {
            let prefix = &variances[..n];
            let lyapunov_ratio = lyapunov_ratio_uniform(prefix);
            Ok(CltErrorPoint {
                n,
                lyapunov_ratio,
                bound: berry_esseen_bound(lyapunov_ratio, z, c),
                simulated: simulated_clt_error(prefix, z, samples, seed.wrapping_add(n as u64))?,
            })
        })
        .collect()
}

/// `n` variances drawn uniformly on `[0, max_variance]` (Fig. 3-2(b) uses
/// [`FIG_3_2_MAX_VARIANCE`]).
pub fn random_variances(n: usize, max_variance: f64, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| max_variance * rng.random::<f64>()).collect()
}

fn check_variances(variances: &[f64]) -> Result<(), PlanError> {
    if variances.is_empty() {
        return Err(PlanError::InvalidParameter {
            name: "number of variables",
            value: 0.0,
            requirement: "at least 1",
        });
    }
    for &v in variances {
        PlanError::check_non_negative("variance", v)?;
    }
    if variances.iter().sum::<f64>() <= 0.0 {
        return Err(PlanError::InvalidParameter {
            name: "total variance",
            value: 0.0,
            requirement: "positive",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(n: usize) {
        let exact = exact_clt_error_identical(n, THESIS_Z).unwrap();
        let simulated = simulated_clt_error(&vec![1.0 / 3.0; n], THESIS_Z, 40_000, 11).unwrap();
        // Binomial standard error of the estimated probability is below 0.0025.
        assert!(
            (simulated - exact).abs() < 0.01,
            "n {n}: simulated {simulated}, exact {exact}"
        );
        let bound = berry_esseen_bound(lyapunov_ratio_uniform(&vec![2.0; n]), THESIS_Z, THESIS_C);
        assert!(
            exact <= bound,
            "n {n}: exact {exact} above the bound {bound}"
        );
    }

    #[test]
    fn simulation_matches_irwin_hall_and_stays_under_the_bound() {
        for n in [1, 2, 3, 5, 8, 12] {
            check(n);
        }
    }

    #[test]
    fn known_values() {
        assert!((standard_normal_cdf(0.0) - 0.5).abs() < 1e-7);
        assert!((standard_normal_cdf(1.0) - 0.841_344_746).abs() < 1e-7);
        assert!((standard_normal_cdf(-1.96) - 0.024_997_895).abs() < 1e-7);
        // One uniform: P(U <= sigma) = (1 + 1/sqrt(3)) / 2.
        let one = (0.5 * (1.0 + 1.0 / 3f64.sqrt()) - standard_normal_cdf(1.0)).abs();
        assert!((exact_clt_error_identical(1, 1.0).unwrap() - one).abs() < 1e-7);
        // L_1 of a uniform: (a^3 / 4) / (a^2 / 3)^1.5 = 3 sqrt(3) / 4.
        assert!((lyapunov_ratio_uniform(&[5.0]) - 0.75 * 3f64.sqrt()).abs() < 1e-12);
        assert_eq!(exact_clt_error_identical(21, 1.0), None);
    }

    #[test]
    fn curve_is_seeded() {
        let variances = random_variances(4, FIG_3_2_MAX_VARIANCE, 5);
        assert!(
            variances
                .iter()
                .all(|&v| (0.0..=FIG_3_2_MAX_VARIANCE).contains(&v))
        );
        let a = clt_error_curve(&variances, 1.0, 0.4, 2000, 9).unwrap();
        let b = clt_error_curve(&variances, 1.0, 0.4, 2000, 9).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), 4);
        let e = simulated_clt_error(&[0.0], 1.0, 10, 1).unwrap_err();
        assert!(matches!(
            e,
            PlanError::InvalidParameter {
                name: "total variance",
                ..
            }
        ));
    }
}
