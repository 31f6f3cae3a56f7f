//! 95% intervals over seeds, so that a comparison is a result only when its interval says so.
//!
//! A mean over seeds gets a Student-t interval with n - 1 degrees of freedom, a difference of
//! two methods' means a Welch interval (each method's own variance, Welch-Satterthwaite degrees
//! of freedom). At 5 seeds these cover the true mean 95% of the time for normal values, where a
//! percentile bootstrap covers it about 83% of the time (the coverage tests below). Training
//! runs are deterministic on one machine but not across machines, so the seeds are the only
//! honest measure of spread.
//!
//! Bounds exist from two seeds on, but a claim is decided only from
//! [`MIN_SEEDS_TO_DECIDE`] seeds: below that [`Interval::above`] and [`Interval::at_least`]
//! answer `None` whatever the bounds say.

use super::student_t::t_quantile;
use serde::{Deserialize, Serialize};

/// The fewest seeds (or trainings) on whose interval a claim is decided.
pub const MIN_SEEDS_TO_DECIDE: usize = 5;

/// A statistic over seeds with its 95% interval; `None` bounds when there are too few seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    pub estimate: f64,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub seeds: usize,
}

impl Interval {
    /// The bounds, when there are enough seeds to decide on them.
    fn decisive_bounds(&self) -> Option<(f64, f64)> {
        (self.seeds >= MIN_SEEDS_TO_DECIDE)
            .then_some(())
            .and(self.low.zip(self.high))
    }

    /// Whether the whole interval lies above `threshold`: `None` when it straddles it, or rests
    /// on fewer than [`MIN_SEEDS_TO_DECIDE`] seeds.
    pub fn above(&self, threshold: f64) -> Option<bool> {
        let (low, high) = self.decisive_bounds()?;
        if low > threshold {
            Some(true)
        } else if high <= threshold {
            Some(false)
        } else {
            None
        }
    }

    /// Whether the whole interval lies at or above `threshold`: `None` when it straddles it, or
    /// rests on fewer than [`MIN_SEEDS_TO_DECIDE`] seeds.
    pub fn at_least(&self, threshold: f64) -> Option<bool> {
        let (low, high) = self.decisive_bounds()?;
        if low >= threshold {
            Some(true)
        } else if high < threshold {
            Some(false)
        } else {
            None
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

/// The sample variance (n - 1 in the denominator; 0 for one value).
fn sample_variance(values: &[f64]) -> f64 {
    let m = mean(values);
    values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (values.len() as f64 - 1.0).max(1.0)
}

/// The two-sided 95% quantile of Student's t at `df` degrees of freedom.
fn t_95(df: f64) -> f64 {
    t_quantile(0.975, df)
}

/// The half-width of the Student-t 95% interval of the mean of `values` (0 below two values):
/// the band drawn around mean learning curves.
pub fn t_half_width(values: &[f64]) -> f64 {
    if values.len() < 2 {
        return 0.0;
    }
    let n = values.len() as f64;
    t_95(n - 1.0) * (sample_variance(values) / n).sqrt()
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

fn all_finite(values: &[f64]) -> bool {
    !values.is_empty() && values.iter().all(|v| v.is_finite())
}

/// `estimate ± half_width` over `seeds` seeds; no bounds when the half-width is unknown.
fn interval_of(estimate: f64, half_width: Option<f64>, seeds: usize) -> Interval {
    Interval {
        estimate,
        low: half_width.map(|h| estimate - h),
        high: half_width.map(|h| estimate + h),
        seeds,
    }
}

/// The mean over seeds with its Student-t interval (no bounds below two seeds; `None` without
/// values or with a non-finite one).
pub fn mean_interval(values: &[f64]) -> Option<Interval> {
    all_finite(values).then(|| {
        let half_width = (values.len() >= 2).then(|| t_half_width(values));
        interval_of(mean(values), half_width, values.len())
    })
}

/// `mean(a) - mean(b)` with its Welch interval: each method's own variance, and the
/// Welch-Satterthwaite degrees of freedom. Two methods with no spread at all get a point
/// interval at their difference. Its `seeds` are the smaller method's.
pub fn difference_interval(a: &[f64], b: &[f64]) -> Option<Interval> {
    (all_finite(a) && all_finite(b)).then(|| {
        let estimate = mean(a) - mean(b);
        let half_width = (a.len() >= 2 && b.len() >= 2).then(|| {
            let (va, vb) = (
                sample_variance(a) / a.len() as f64,
                sample_variance(b) / b.len() as f64,
            );
            let se2 = va + vb;
            if se2 == 0.0 {
                return 0.0;
            }
            let df =
                se2 * se2 / (va * va / (a.len() as f64 - 1.0) + vb * vb / (b.len() as f64 - 1.0));
            t_95(df) * se2.sqrt()
        });
        interval_of(estimate, half_width, a.len().min(b.len()))
    })
}

/// Figures measured once per seed, by name, for a summary object: each serialises as
/// `<name>_per_seed` (the value of every seed, the claims' input), `<name>_ci` (their mean
/// with its 95% interval; `null` without seeds) and `<name>_iqm` (their interquartile mean,
/// beside the mean for runs that can diverge; `null` without seeds).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SeedFigures(Vec<(String, Vec<f64>)>);

impl SeedFigures {
    /// These figures and `name`'s `values`, one per seed.
    pub fn with(mut self, name: &str, values: Vec<f64>) -> Self {
        self.0.push((name.to_string(), values));
        self
    }

    /// `name`'s value of every seed, if these figures hold it.
    pub fn per_seed(&self, name: &str) -> Option<&[f64]> {
        self.0
            .iter()
            .find(|(figure, _)| figure == name)
            .map(|(_, values)| values.as_slice())
    }
}

/// Reads back what [`Serialize`] wrote: every `<name>_per_seed` entry of the map (the
/// intervals and interquartile means beside them are recomputed from those, never read).
impl<'de> Deserialize<'de> for SeedFigures {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Entries;
        impl<'de> serde::de::Visitor<'de> for Entries {
            type Value = SeedFigures;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map of `<figure>_per_seed` arrays and their intervals")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<SeedFigures, A::Error> {
                let mut figures = SeedFigures::default();
                while let Some(key) = map.next_key::<String>()? {
                    match key.strip_suffix("_per_seed") {
                        Some(name) => {
                            let values: Vec<f64> = map.next_value()?;
                            figures = figures.with(name, values);
                        }
                        None => {
                            map.next_value::<serde::de::IgnoredAny>()?;
                        }
                    }
                }
                Ok(figures)
            }
        }
        deserializer.deserialize_map(Entries)
    }
}

impl Serialize for SeedFigures {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(3 * self.0.len()))?;
        for (name, values) in &self.0 {
            map.serialize_entry(&format!("{name}_per_seed"), values)?;
            map.serialize_entry(&format!("{name}_ci"), &mean_interval(values))?;
            let iqm = all_finite(values).then(|| interquartile_mean(values));
            map.serialize_entry(&format!("{name}_iqm"), &iqm)?;
        }
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_interval_is_students_t_and_narrows_with_agreeing_seeds() {
        let spread = mean_interval(&[1.0, 5.0, 2.0, 8.0, 4.0]).unwrap();
        assert_eq!(spread.estimate, 4.0);
        // s^2 = 7.5; half-width t(0.975, 4) * sqrt(7.5 / 5) = 2.776445 * 1.224745.
        let half = 2.776_445_105 * 1.5f64.sqrt();
        assert!(
            (spread.low.unwrap() - (4.0 - half)).abs() < 1e-6,
            "{spread:?}"
        );
        assert!(
            (spread.high.unwrap() - (4.0 + half)).abs() < 1e-6,
            "{spread:?}"
        );
        let tight = mean_interval(&[4.0, 4.1, 3.9, 4.0, 4.0]).unwrap();
        assert!(tight.high.unwrap() - tight.low.unwrap() < 2.0 * half);
        // One seed has no interval; no seeds or a NaN, no estimate at all.
        let one = mean_interval(&[3.0]).unwrap();
        assert_eq!((one.low, one.high, one.seeds), (None, None, 1));
        assert!(mean_interval(&[]).is_none() && mean_interval(&[1.0, f64::NAN]).is_none());
    }

    #[test]
    fn a_difference_is_decided_only_when_its_interval_excludes_zero() {
        let better =
            difference_interval(&[10.0, 11.0, 12.0, 10.5, 11.5], &[1.0, 2.0, 1.5, 0.5, 1.0])
                .unwrap();
        assert_eq!(better.above(0.0), Some(true));
        let worse =
            difference_interval(&[1.0, 2.0, 1.5, 1.0, 2.0], &[10.0, 11.0, 12.0, 11.0, 10.0])
                .unwrap();
        assert_eq!(worse.above(0.0), Some(false));
        let overlapping =
            difference_interval(&[1.0, 9.0, 2.0, 8.0, 5.0], &[4.0, 6.0, 5.0, 3.0, 4.0]).unwrap();
        assert_eq!(overlapping.above(0.0), None);
        assert!(
            overlapping.shown(1).contains("5 seeds"),
            "{}",
            overlapping.shown(1)
        );
    }

    #[test]
    fn fewer_than_five_seeds_decide_nothing_however_far_apart() {
        let four = difference_interval(&[10.0, 11.0, 12.0, 10.5], &[1.0, 2.0, 1.5, 0.5]).unwrap();
        assert!(four.low.unwrap() > 0.0, "the bounds exist: {four:?}");
        assert_eq!((four.above(0.0), four.at_least(0.0)), (None, None));
        let mean_of_four = mean_interval(&[0.95, 0.96, 0.97, 0.95]).unwrap();
        assert_eq!(mean_of_four.at_least(0.5), None);
    }

    #[test]
    fn welch_matches_a_hand_computed_case_and_constant_methods_give_a_point() {
        // a: mean 2, s^2 = 1 (n 5); b: mean 0, s^2 = 4 (n 5). se^2 = 0.2 + 0.8 = 1;
        // df = 1 / (0.04 / 4 + 0.64 / 4) = 5.882...
        let a = [1.0, 2.0, 3.0, 3.0, 1.0];
        let b = [-2.0, 0.0, 2.0, 2.0, -2.0];
        let d = difference_interval(&a, &b).unwrap();
        let df = 1.0 / (0.04 / 4.0 + 0.64 / 4.0);
        let half = t_quantile(0.975, df);
        assert!((d.estimate - 2.0).abs() < 1e-12);
        assert!(
            (d.high.unwrap() - (2.0 + half)).abs() < 1e-9,
            "{d:?} vs {half}"
        );
        let ceiling = difference_interval(&[500.0; 5], &[500.0; 5]).unwrap();
        assert_eq!((ceiling.low, ceiling.high), (Some(0.0), Some(0.0)));
    }

    #[test]
    fn the_interquartile_mean_ignores_a_diverged_run() {
        assert_eq!(
            interquartile_mean(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, -500.0]),
            3.5
        );
        assert_eq!(interquartile_mean(&[1.0, 3.0]), 2.0);
    }

    #[test]
    fn seed_figures_read_back_their_values_and_ignore_what_is_derived_from_them() {
        let figures = SeedFigures::default()
            .with("ilpo", vec![1.0, 2.0])
            .with("bco", vec![3.0]);
        let json = serde_json::to_value(&figures).unwrap();
        let back: SeedFigures = serde_json::from_value(json).unwrap();
        assert_eq!(back.per_seed("ilpo"), Some([1.0, 2.0].as_slice()));
        assert_eq!(back.per_seed("bco"), Some([3.0].as_slice()));
        assert_eq!(back.per_seed("expert"), None);
    }

    #[test]
    fn seed_figures_carry_every_value_the_interval_and_the_interquartile_mean() {
        let figures = SeedFigures::default().with("success", vec![0.0, 1.0, 1.0, 1.0, 1.0]);
        let json = serde_json::to_value(&figures).unwrap();
        assert_eq!(
            json["success_per_seed"],
            serde_json::json!([0.0, 1.0, 1.0, 1.0, 1.0])
        );
        assert_eq!(json["success_ci"]["seeds"], 5);
        assert!((json["success_ci"]["estimate"].as_f64().unwrap() - 0.8).abs() < 1e-12);
        assert_eq!(json["success_iqm"], 1.0);
    }

    /// A standard normal draw (Box-Muller).
    fn normal(rng: &mut StdRng) -> f64 {
        let u: f64 = 1.0 - rng.random::<f64>();
        let v: f64 = rng.random();
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }

    /// The share of `EXPERIMENTS` experiments of `SEEDS` seeds, each seed drawn by `draw`,
    /// whose `interval` holds `true_mean`.
    fn coverage(
        draw: impl Fn(&mut StdRng) -> f64,
        true_mean: f64,
        interval: impl Fn(&[f64]) -> (f64, f64),
    ) -> f64 {
        const EXPERIMENTS: usize = 2000;
        const SEEDS: usize = 5;
        let mut rng = StdRng::seed_from_u64(44);
        let covered = (0..EXPERIMENTS)
            .filter(|_| {
                let values: Vec<f64> = (0..SEEDS).map(|_| draw(&mut rng)).collect();
                let (low, high) = interval(&values);
                low <= true_mean && true_mean <= high
            })
            .count();
        covered as f64 / EXPERIMENTS as f64
    }

    fn t_bounds(values: &[f64]) -> (f64, f64) {
        let i = mean_interval(values).unwrap();
        (i.low.unwrap(), i.high.unwrap())
    }

    /// The percentile bootstrap this module used before: 2,000 resamples of the seeds, the
    /// 2.5th and 97.5th percentiles of their means.
    fn percentile_bootstrap_bounds(values: &[f64]) -> (f64, f64) {
        let mut rng = StdRng::seed_from_u64(0);
        let mut means: Vec<f64> = (0..2000)
            .map(|_| {
                let resample: Vec<f64> = (0..values.len())
                    .map(|_| values[rng.random_range(0..values.len())])
                    .collect();
                mean(&resample)
            })
            .collect();
        means.sort_by(f64::total_cmp);
        let at = |q: f64| means[((means.len() - 1) as f64 * q).round() as usize];
        (at(0.025), at(0.975))
    }

    #[test]
    fn the_t_interval_covers_the_true_mean_95_percent_of_the_time_at_five_seeds() {
        let normal_coverage = coverage(|rng| 3.0 + 2.0 * normal(rng), 3.0, t_bounds);
        assert!(
            (0.93..=0.97).contains(&normal_coverage),
            "normal: {normal_coverage}"
        );
        // Lognormal with sigma 0.5: skewed, mean exp(sigma^2 / 2).
        let sigma = 0.5;
        let lognormal_coverage = coverage(
            |rng| (sigma * normal(rng)).exp(),
            (sigma * sigma / 2.0f64).exp(),
            t_bounds,
        );
        assert!(
            lognormal_coverage >= 0.90,
            "lognormal: {lognormal_coverage}"
        );
    }

    #[test]
    fn the_percentile_bootstrap_it_replaces_covers_too_rarely_at_five_seeds() {
        let bootstrap = coverage(
            |rng| 3.0 + 2.0 * normal(rng),
            3.0,
            percentile_bootstrap_bounds,
        );
        assert!(bootstrap < 0.93, "percentile bootstrap: {bootstrap}");
    }
}
