//! Gaussian noise, which both goal domains add: sensor noise on handshape pictures and
//! background hiss on spoken commands.

use rand::RngExt;
use rand::rngs::StdRng;
use std::f64::consts::TAU;

/// A draw from the standard normal distribution (Box-Muller).
pub(super) fn standard_normal(rng: &mut StdRng) -> f64 {
    // 1 - u lies in (0, 1], so its logarithm is finite.
    let u: f64 = 1.0 - rng.random::<f64>();
    let v: f64 = rng.random();
    (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn draws_have_zero_mean_and_unit_variance() {
        let mut rng = StdRng::seed_from_u64(7);
        let draws: Vec<f64> = (0..20_000).map(|_| standard_normal(&mut rng)).collect();
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        let variance = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / draws.len() as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((variance - 1.0).abs() < 0.05, "{variance}");
    }
}
