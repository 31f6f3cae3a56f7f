//! PVO's regression targets (eq. 31): `V(s_t) = gamma^(T-t-1)` along a demonstration whose last
//! observation `s_{T-1}` is taken as the goal.

use crate::{Error, Result};

/// Checks that `gamma` is a discount PVO can use: in (0, 1].
pub fn check_gamma(gamma: f64) -> Result<()> {
    if gamma > 0.0 && gamma <= 1.0 {
        Ok(())
    } else {
        Err(Error::Config(format!(
            "the discount gamma must lie in (0, 1], got {gamma}"
        )))
    }
}

/// The value target of every observation of a demonstration of `len` observations.
pub fn value_targets(len: usize, gamma: f64) -> Result<Vec<f32>> {
    check_gamma(gamma)?;
    if len < 2 {
        return Err(Error::Config(format!(
            "a demonstration needs at least 2 observations to carry values, got {len}"
        )));
    }
    Ok((0..len)
        .map(|t| gamma.powi((len - t - 1) as i32) as f32)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_goal_is_worth_one_and_each_step_back_a_factor_gamma() {
        let targets = value_targets(4, 0.5).unwrap();
        assert_eq!(targets, vec![0.125, 0.25, 0.5, 1.0]);
    }

    #[test]
    fn gamma_outside_0_1_and_too_short_demonstrations_are_errors() {
        for gamma in [0.0, -0.5, 1.5, f64::NAN] {
            let error = value_targets(5, gamma).unwrap_err().to_string();
            assert!(error.contains("gamma"), "{error}");
        }
        assert!(value_targets(5, 1.0).is_ok());
        for len in [0, 1] {
            assert!(value_targets(len, 0.99).is_err());
        }
    }
}
