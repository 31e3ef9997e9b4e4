//! The statistics the figures report over graphs, instances and repeated timings: the mean,
//! the median, and [`Summary`] (mean, sample standard deviation and range), which is also
//! the ch. 4 figures' spread over seeds.

/// The mean of some values (NaN for none).
pub(crate) fn mean(values: impl IntoIterator<Item = f64>) -> f64 {
    let values: Vec<f64> = values.into_iter().collect();
    values.iter().sum::<f64>() / values.len() as f64
}

/// The median of some values (NaN for none).
pub(crate) fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => values[n / 2],
        _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
    }
}

/// Mean, standard deviation (n - 1) and range of some values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Summary {
    pub(crate) count: usize,
    pub(crate) mean: f64,
    pub(crate) sd: f64,
    pub(crate) min: f64,
    pub(crate) max: f64,
}

impl Summary {
    /// The summary of `values` (all NaN when empty).
    pub(crate) fn of(values: &[f64]) -> Summary {
        let count = values.len();
        if count == 0 {
            let nan = f64::NAN;
            return Summary {
                count,
                mean: nan,
                sd: nan,
                min: nan,
                max: nan,
            };
        }
        let mean = mean(values.iter().copied());
        let sd = if count > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (count - 1) as f64).sqrt()
        } else {
            0.0
        };
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Summary {
            count,
            mean,
            sd,
            min,
            max,
        }
    }

    /// `mean +- sd [min, max] (n = count)` with `decimals` decimals and a unit.
    pub(crate) fn describe(&self, decimals: usize, unit: &str) -> String {
        let d = decimals;
        format!(
            "{:+.d$}{unit} +- {:.d$} [{:+.d$}, {:+.d$}] (n = {})",
            self.mean, self.sd, self.min, self.max, self.count
        )
    }

    /// How far `other`'s mean lies above this one's, in standard errors of the difference of
    /// the two means (each of sd / sqrt(count), a count of 0 taken as 1): Welch's t. NaN
    /// where both spreads are 0 and the means equal.
    pub(crate) fn standard_errors_to(&self, other: &Summary) -> f64 {
        let variance = |s: &Summary| s.sd.powi(2) / s.count.max(1) as f64;
        (other.mean - self.mean) / (variance(self) + variance(other)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_known_values() {
        let s = Summary::of(&[1.0, 2.0, 3.0, 6.0]);
        assert_eq!((s.count, s.mean, s.min, s.max), (4, 3.0, 1.0, 6.0));
        assert!((s.sd - (14.0_f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(s.describe(1, "%"), "+3.0% +- 2.2 [+1.0, +6.0] (n = 4)");
        assert_eq!(Summary::of(&[5.0]).sd, 0.0);
        assert!(Summary::of(&[]).mean.is_nan());
    }

    #[test]
    fn a_difference_of_means_in_standard_errors() {
        // Means 10 and 13, each of sd 2 over 4 values: standard errors 1 each, sqrt(2) of
        // the difference.
        let (a, b) = (
            Summary::of(&[8.0, 8.0, 12.0, 12.0]),
            Summary::of(&[11.0, 11.0, 15.0, 15.0]),
        );
        let sd = (16.0_f64 / 3.0).sqrt();
        let expected = 3.0 / (2.0 * sd * sd / 4.0).sqrt();
        assert!((a.standard_errors_to(&b) - expected).abs() < 1e-12);
        assert!((b.standard_errors_to(&a) + expected).abs() < 1e-12);
        assert!(
            Summary::of(&[1.0])
                .standard_errors_to(&Summary::of(&[1.0]))
                .is_nan()
        );
    }

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        assert!(median(Vec::new()).is_nan());
    }

    #[test]
    fn mean_of_known_values() {
        assert_eq!(mean([1.0, 2.0, 6.0]), 3.0);
        assert!(mean([]).is_nan());
    }
}
