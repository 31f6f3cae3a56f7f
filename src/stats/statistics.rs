//! 95% intervals over seeds, so that a comparison is a result only when its interval says so.
//!
//! The intervals are percentile bootstraps, as the rliable library computes them for RL: resample
//! the seeds with replacement, recompute the statistic, and take the 2.5th and 97.5th
//! percentiles. A comparison of two methods resamples each method's seeds on its own (a
//! stratified bootstrap with one stratum per method). Training runs here are deterministic on one
//! machine but not across machines, so the seeds are the only honest measure of spread.

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;

/// Bootstrap resamples per interval: enough for stable 2.5% and 97.5% percentiles.
const RESAMPLES: usize = 10_000;

/// A statistic over seeds with its 95% interval; `None` bounds when there are too few seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Interval {
    pub estimate: f64,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub seeds: usize,
}

impl Interval {
    /// Whether the whole interval lies above `threshold`: `None` when it straddles it or is
    /// unknown.
    pub fn above(&self, threshold: f64) -> Option<bool> {
        match (self.low, self.high) {
            (Some(low), _) if low > threshold => Some(true),
            (_, Some(high)) if high <= threshold => Some(false),
            _ => None,
        }
    }

    /// Whether the whole interval lies at or above `threshold`: `None` when it straddles it or
    /// is unknown.
    pub fn at_least(&self, threshold: f64) -> Option<bool> {
        match (self.low, self.high) {
            (Some(low), _) if low >= threshold => Some(true),
            (_, Some(high)) if high < threshold => Some(false),
            _ => None,
        }
    }

    /// `0.42 [0.31, 0.55] (5 seeds)`.
    pub fn shown(&self, decimals: usize) -> String {
        match (self.low, self.high) {
            (Some(low), Some(high)) => format!(
                "{:.decimals$} [{low:.decimals$}, {high:.decimals$}] ({} seeds)",
                self.estimate, self.seeds
            ),
            _ => format!("{:.decimals$} ({} seeds)", self.estimate, self.seeds),
        }
    }
}

/// The mean of `values` (0 for none).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len().max(1) as f64
}

/// The half-width of a normal 95% confidence interval of the mean of `values` (sample
/// variance; 0 for one value).
pub fn normal_half_width(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    let m = mean(values);
    let var = values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    1.96 * (var / n).sqrt()
}

/// Population standard deviation.
pub fn std(values: &[f64]) -> f64 {
    let m = mean(values);
    let var = values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / values.len().max(1) as f64;
    var.sqrt()
}

/// The mean of the middle half of `values` (the interquartile mean), robust to a run that
/// diverged; for fewer than four values, the plain mean.
pub fn interquartile_mean(values: &[f64]) -> f64 {
    if values.len() < 4 {
        return mean(values);
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let cut = sorted.len() / 4;
    mean(&sorted[cut..sorted.len() - cut])
}

fn percentiles(mut draws: Vec<f64>) -> (f64, f64) {
    draws.sort_by(f64::total_cmp);
    let at = |q: f64| draws[((draws.len() - 1) as f64 * q).round() as usize];
    (at(0.025), at(0.975))
}

fn resample(values: &[f64], rng: &mut StdRng) -> Vec<f64> {
    (0..values.len())
        .map(|_| values[rng.random_range(0..values.len())])
        .collect()
}

/// `estimate` over `seeds` seeds with the percentile interval of `RESAMPLES` draws of
/// `resampled` (no bounds below two seeds). Seeded, so the same values always give the same
/// interval.
fn bootstrap(
    estimate: f64,
    seeds: usize,
    mut resampled: impl FnMut(&mut StdRng) -> f64,
) -> Interval {
    if seeds < 2 {
        return Interval {
            estimate,
            low: None,
            high: None,
            seeds,
        };
    }
    let mut rng = StdRng::seed_from_u64(0);
    let draws = (0..RESAMPLES).map(|_| resampled(&mut rng)).collect();
    let (low, high) = percentiles(draws);
    Interval {
        estimate,
        low: Some(low),
        high: Some(high),
        seeds,
    }
}

fn all_finite(values: &[f64]) -> bool {
    !values.is_empty() && values.iter().all(|v| v.is_finite())
}

/// `statistic` of `values` with its bootstrap interval (none below two seeds).
pub fn interval(values: &[f64], statistic: fn(&[f64]) -> f64) -> Option<Interval> {
    all_finite(values).then(|| {
        bootstrap(statistic(values), values.len(), |rng| {
            statistic(&resample(values, rng))
        })
    })
}

/// The mean over seeds with its interval.
pub fn mean_interval(values: &[f64]) -> Option<Interval> {
    interval(values, mean)
}

/// `mean(a) - mean(b)` with its interval, each method's seeds resampled on their own.
pub fn difference_interval(a: &[f64], b: &[f64]) -> Option<Interval> {
    (all_finite(a) && all_finite(b)).then(|| {
        bootstrap(mean(a) - mean(b), a.len().min(b.len()), |rng| {
            mean(&resample(a, rng)) - mean(&resample(b, rng))
        })
    })
}

/// Figures measured once per seed, by name, for a summary object: each serialises as
/// `<name>_per_seed` (the value of every seed, the claims' input) and `<name>_ci` (their mean
/// with its 95% interval; `null` without seeds).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeedFigures(Vec<(String, Vec<f64>)>);

impl SeedFigures {
    /// These figures and `name`'s `values`, one per seed.
    pub fn with(mut self, name: &str, values: Vec<f64>) -> Self {
        self.0.push((name.to_string(), values));
        self
    }
}

impl Serialize for SeedFigures {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(2 * self.0.len()))?;
        for (name, values) in &self.0 {
            map.serialize_entry(&format!("{name}_per_seed"), values)?;
            map.serialize_entry(&format!("{name}_ci"), &mean_interval(values))?;
        }
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_holds_the_mean_and_narrows_with_agreeing_seeds() {
        let spread = mean_interval(&[1.0, 5.0, 2.0, 8.0, 4.0]).unwrap();
        assert_eq!(spread.estimate, 4.0);
        let (low, high) = (spread.low.unwrap(), spread.high.unwrap());
        assert!(
            low < 4.0 && 4.0 < high && low >= 1.0 && high <= 8.0,
            "{spread:?}"
        );
        let tight = mean_interval(&[4.0, 4.1, 3.9, 4.0, 4.0]).unwrap();
        assert!(tight.high.unwrap() - tight.low.unwrap() < high - low);
        // One seed has no interval; no seeds or a NaN, no estimate at all.
        let one = mean_interval(&[3.0]).unwrap();
        assert_eq!((one.low, one.high, one.seeds), (None, None, 1));
        assert!(mean_interval(&[]).is_none() && mean_interval(&[1.0, f64::NAN]).is_none());
    }

    #[test]
    fn a_difference_is_decided_only_when_its_interval_excludes_zero() {
        let better = difference_interval(&[10.0, 11.0, 12.0, 10.5], &[1.0, 2.0, 1.5, 0.5]).unwrap();
        assert_eq!(better.above(0.0), Some(true));
        let worse = difference_interval(&[1.0, 2.0, 1.5], &[10.0, 11.0, 12.0]).unwrap();
        assert_eq!(worse.above(0.0), Some(false));
        let overlapping =
            difference_interval(&[1.0, 9.0, 2.0, 8.0], &[4.0, 6.0, 5.0, 3.0]).unwrap();
        assert_eq!(overlapping.above(0.0), None);
        assert!(
            overlapping.shown(1).contains("4 seeds"),
            "{}",
            overlapping.shown(1)
        );
    }

    #[test]
    fn the_interquartile_mean_ignores_a_diverged_run() {
        assert_eq!(
            interquartile_mean(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, -500.0]),
            3.5
        );
        assert_eq!(interquartile_mean(&[1.0, 3.0]), 2.0);
    }
}
