//! When and how fast the glass fills, drawn from the seed.

use rand::RngExt;
use rand::rngs::StdRng;

/// A video's timing: the jug tilts in, then the level rises along an eased curve to its target
/// on the last frame.
#[derive(Debug, Clone)]
pub(super) struct Pour {
    /// The frame at which the jug is ready and liquid starts to flow; the glass is empty up to
    /// it.
    start: usize,
    /// The last frame, when the glass is as full as it gets.
    last: usize,
    /// The final fill level, a share of the glass's inner height.
    target: f64,
    /// Steepness of the ease-in/ease-out curve: 1 pours at an even rate, more starts and ends
    /// slowly, less starts and ends in a rush.
    steepness: f64,
    /// Warps time before easing: below 1 pours most early on, above 1 late.
    skew: f64,
}

/// Where a video is at one frame.
#[derive(Debug, Clone, Copy)]
pub(super) struct Moment {
    /// Fill level as a share of the glass's inner height.
    pub(super) level: f64,
    /// How far the jug has moved and tilted in, from 0 (at rest) to 1 (ready to pour).
    pub(super) tilt_in: f64,
    /// The share of the final level poured so far; the jug tilts further as it empties.
    pub(super) poured: f64,
    /// Whether liquid flows from the jug, as it does on every frame after the start.
    pub(super) pouring: bool,
}

impl Pour {
    pub(super) fn sample(rng: &mut StdRng, frames: usize) -> Self {
        let last = frames - 1;
        // A few frames of tilting in; at least one frame must pour.
        let delay = (frames as f64 * rng.random_range(0.05..0.15)).round() as usize;
        Self {
            start: delay.min(last - 1),
            last,
            target: rng.random_range(0.7..0.95),
            steepness: rng.random_range(0.7..2.5),
            skew: rng.random_range(0.6..1.6),
        }
    }

    pub(super) fn at(&self, frame: usize) -> Moment {
        let poured = self.poured(frame);
        let tilt_in = if frame >= self.start {
            1.0
        } else {
            smoothstep(frame as f64 / self.start as f64)
        };
        Moment {
            level: self.target * poured,
            tilt_in,
            poured,
            pouring: frame > self.start,
        }
    }

    /// The share of the final level in the glass at `frame`: 0 until the start, 1 on the last
    /// frame, and rising in between.
    fn poured(&self, frame: usize) -> f64 {
        if frame <= self.start {
            return 0.0;
        }
        let t = ((frame - self.start) as f64 / (self.last - self.start) as f64).min(1.0);
        let u = t.powf(self.skew);
        let (rise, rest) = (u.powf(self.steepness), (1.0 - u).powf(self.steepness));
        rise / (rise + rest)
    }
}

/// 0 at 0, 1 at 1, flat at both ends: the jug eases into position.
fn smoothstep(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_level_rises_from_empty_after_the_tilt_in_to_its_target() {
        for frames in [2, 3, 40, 100] {
            for seed in 0..20 {
                let pour = Pour::sample(&mut StdRng::seed_from_u64(seed), frames);
                let moments: Vec<Moment> = (0..frames).map(|f| pour.at(f)).collect();
                assert_eq!(moments[0].level, 0.0);
                assert_eq!(moments[frames - 1].level, pour.target);
                assert!((0.7..0.95).contains(&pour.target));
                assert!(pour.start < frames - 1);
                for (f, pair) in moments.windows(2).enumerate() {
                    assert!(pair[1].level >= pair[0].level, "{frames} {seed} {f}");
                    assert!(pair[1].tilt_in >= pair[0].tilt_in);
                    assert_eq!(pair[1].pouring, pair[1].level > pair[0].level, "{f}");
                }
                assert!(moments[pour.start..].iter().all(|m| m.tilt_in == 1.0));
            }
        }
    }

    #[test]
    fn start_and_speed_vary_between_videos() {
        let pours: Vec<Pour> = (0..50)
            .map(|seed| Pour::sample(&mut StdRng::seed_from_u64(seed), 40))
            .collect();
        let starts: Vec<usize> = pours.iter().map(|p| p.start).collect();
        assert!(starts.iter().all(|s| (2..=6).contains(s)), "{starts:?}");
        assert!(starts.iter().min() < starts.iter().max());
        // Halfway through the video some glasses are still nearly empty and others nearly full.
        let halfway: Vec<f64> = pours.iter().map(|p| p.at(20).poured).collect();
        let spread = halfway.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - halfway.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(spread > 0.3, "{halfway:?}");
    }
}
