//! Pitch shifting by resampling, which made the dissertation's many speech samples out of one
//! recording per command.

/// `samples` played `factor` times as fast (linear interpolation between samples): every
/// frequency is multiplied by `factor` and the length divided by it, as a tape played faster.
/// A spectrogram stretched to a fixed width undoes the length and keeps the pitch. Panics for a
/// factor that is not positive and finite, a bug of the caller.
pub fn pitch_shift(samples: &[f32], factor: f64) -> Vec<f32> {
    assert!(
        factor.is_finite() && factor > 0.0,
        "a pitch factor must be positive, got {factor}"
    );
    let Some(last) = samples.len().checked_sub(1) else {
        return Vec::new();
    };
    let count = (last as f64 / factor).floor() as usize + 1;
    (0..count)
        .map(|i| {
            let at = i as f64 * factor;
            let (before, share) = (at.floor() as usize, at.fract() as f32);
            let after = (before + 1).min(last);
            samples[before] * (1.0 - share) + samples[after] * share
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::TAU;

    /// Zero crossings of a signal, which count its frequency.
    fn crossings(samples: &[f32]) -> usize {
        samples
            .windows(2)
            .filter(|pair| (pair[0] < 0.0) != (pair[1] < 0.0))
            .count()
    }

    #[test]
    fn shifting_scales_length_and_keeps_the_cycles() {
        let tone: Vec<f32> = (0..16_000)
            .map(|i| (TAU * 200.0 * i as f32 / 16_000.0 + 0.1).sin())
            .collect();
        for factor in [0.85, 1.0, 1.2] {
            let shifted = pitch_shift(&tone, factor);
            let expected = 16_000.0 / factor;
            assert!((shifted.len() as f64 - expected).abs() <= 1.0, "{factor}");
            // The same cycles in a shorter or longer time: a higher or lower pitch.
            assert!(
                crossings(&shifted).abs_diff(crossings(&tone)) <= 1,
                "{factor}"
            );
        }
        assert_eq!(pitch_shift(&tone, 1.0), tone);
        assert!(pitch_shift(&[], 1.1).is_empty());
        assert_eq!(pitch_shift(&[0.5], 0.9), vec![0.5]);
    }
}
