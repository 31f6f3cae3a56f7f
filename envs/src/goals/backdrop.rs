//! What a handshape is photographed against: a warm textured surface drawn from the seed, so a
//! reward must look at the hand, not at the wall behind it.

use crate::colour::{hsv, luma, mix};
use image::Rgb;
use rand::RngExt;
use rand::rngs::StdRng;
use std::f64::consts::TAU;

/// Hues of the backdrops, in degrees: reds through oranges to ochre, where red is over green
/// over blue, so no backdrop pixel is a maze colour.
const WARM_HUES: std::ops::Range<f64> = 12.0..48.0;
/// How far a backdrop's brightness must be from the hand's, in luminance levels (0 to 255), so
/// the hand always stands out.
const MIN_CONTRAST: f64 = 70.0;
const BLOTCHES: usize = 6;
/// The saturations and values a backdrop's base tone is drawn from.
const SATURATIONS: std::ops::Range<f64> = 0.2..0.7;
const VALUES: std::ops::Range<f64> = 0.12..0.97;
/// Values drawn before falling back to a sure contrast.
const VALUE_DRAWS: usize = 1_000;

/// The pattern over the backdrop's two tones.
#[derive(Debug, Clone, PartialEq)]
enum Texture {
    /// A smooth ramp from one tone to the other along `angle`.
    Gradient { angle: f64 },
    /// Wavy wood grain: stripes along `angle`, `frequency` per picture side, bent by `warp`.
    Grain {
        angle: f64,
        frequency: f64,
        warp: f64,
        phase: f64,
    },
    /// A checkerboard of tiles `tile` picture sides across, turned by `angle`.
    Tiles { angle: f64, tile: f64 },
    /// Soft round stains of the second tone: centres and radii as shares of the side.
    Blotches(Vec<((f64, f64), f64)>),
}

/// A backdrop: two warm tones and the texture that mixes them.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Backdrop {
    base: Rgb<u8>,
    accent: Rgb<u8>,
    texture: Texture,
}

impl Backdrop {
    /// A backdrop drawn from `rng` whose brightness is far from `hand_luma`'s.
    pub fn draw(rng: &mut StdRng, hand_luma: f64) -> Self {
        let hue = rng.random_range(WARM_HUES);
        let saturation = rng.random_range(SATURATIONS);
        let contrast = |saturation, value| (luma(hsv(hue, saturation, value)) - hand_luma).abs();
        let drawn = (0..VALUE_DRAWS)
            .map(|_| rng.random_range(VALUES))
            .find(|&value| contrast(saturation, value) >= MIN_CONTRAST);
        // A mid-grey hand can sit within MIN_CONTRAST of every value of a strongly saturated
        // tone; the palest tone's darkest and brightest values span more than twice
        // MIN_CONTRAST, so one of them always stands out.
        let (saturation, value) = drawn.map_or_else(
            || {
                let palest = SATURATIONS.start;
                let (dark, bright) = (VALUES.start, VALUES.end);
                let value = if contrast(palest, dark) > contrast(palest, bright) {
                    dark
                } else {
                    bright
                };
                (palest, value)
            },
            |value| (saturation, value),
        );
        let base = hsv(hue, saturation, value);
        let accent_value = (value + rng.random_range(-0.18..0.18)).clamp(0.08, 1.0);
        let accent = hsv(
            (hue + rng.random_range(-8.0..8.0)).clamp(WARM_HUES.start, WARM_HUES.end),
            saturation,
            accent_value,
        );
        let angle = rng.random_range(0.0..TAU);
        let texture = match rng.random_range(0..4) {
            0 => Texture::Gradient { angle },
            1 => Texture::Grain {
                angle,
                frequency: rng.random_range(3.0..12.0),
                warp: rng.random_range(0.0..1.5),
                phase: rng.random_range(0.0..TAU),
            },
            2 => Texture::Tiles {
                angle,
                tile: rng.random_range(0.12..0.35),
            },
            _ => Texture::Blotches(
                (0..BLOTCHES)
                    .map(|_| {
                        let centre = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
                        (centre, rng.random_range(0.08..0.3))
                    })
                    .collect(),
            ),
        };
        Self {
            base,
            accent,
            texture,
        }
    }

    /// The colour at `(u, v)`, shares of the picture's side from its top-left corner.
    pub fn colour_at(&self, u: f64, v: f64) -> Rgb<u8> {
        let along = |angle: f64| u * angle.cos() + v * angle.sin();
        let t = match &self.texture {
            Texture::Gradient { angle } => 0.5 + 0.5 * (along(*angle) - 0.5).clamp(-1.0, 1.0),
            Texture::Grain {
                angle,
                frequency,
                warp,
                phase,
            } => {
                let across = along(angle + TAU / 4.0);
                let bend = warp * (TAU * 1.3 * across).sin();
                0.5 + 0.5 * (TAU * frequency * along(*angle) + bend + phase).sin()
            }
            Texture::Tiles { angle, tile } => {
                let (a, b) = (along(*angle) / tile, along(angle + TAU / 4.0) / tile);
                ((a.floor() + b.floor()).rem_euclid(2.0) == 0.0) as u8 as f64
            }
            Texture::Blotches(blotches) => blotches
                .iter()
                .map(|&((x, y), radius)| {
                    let d2 = ((u - x).powi(2) + (v - y).powi(2)) / (radius * radius);
                    (-d2).exp()
                })
                .sum::<f64>()
                .min(1.0),
        };
        mix(self.base, self.accent, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn backdrops_are_warm_and_far_from_the_hand_in_brightness() {
        for seed in 0..200 {
            let mut rng = StdRng::seed_from_u64(seed);
            let hand = rng.random_range(60.0..215.0);
            let backdrop = Backdrop::draw(&mut rng, hand);
            assert!((luma(backdrop.base) - hand).abs() >= MIN_CONTRAST);
            for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.7)] {
                let [r, g, b] = backdrop.colour_at(u, v).0;
                assert!(r >= g && g >= b, "seed {seed}: {r} {g} {b}");
            }
        }
    }

    #[test]
    fn mid_grey_hands_still_get_a_contrasting_backdrop() {
        for hand in [80.0, 90.0, 100.0, 110.0, 120.0, 130.0] {
            for seed in 0..300 {
                let backdrop = Backdrop::draw(&mut StdRng::seed_from_u64(seed), hand);
                let contrast = (luma(backdrop.base) - hand).abs();
                assert!(
                    contrast >= MIN_CONTRAST,
                    "hand {hand}, seed {seed}: {contrast}"
                );
            }
        }
    }
}
