//! How a person in a goal video looks, drawn from a seed: everything a perceptual reward
//! should see past (skin, hair, jewellery, light, framing), since only the motion is the goal.

use crate::colour::{hsv, mix};
use image::Rgb;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
/// The palest and darkest skin tones; a person's lies between them.
const PALE_SKIN: Rgb<u8> = Rgb([242, 208, 182]);
const DARK_SKIN: Rgb<u8> = Rgb([88, 56, 38]);
const HAIR_COLOURS: [Rgb<u8>; 6] = [
    Rgb([28, 22, 20]),
    Rgb([72, 46, 30]),
    Rgb([125, 82, 45]),
    Rgb([205, 170, 105]),
    Rgb([150, 62, 32]),
    Rgb([165, 162, 160]),
];
const IRIS_COLOURS: [Rgb<u8>; 4] = [
    Rgb([92, 56, 30]),
    Rgb([70, 112, 170]),
    Rgb([82, 122, 72]),
    Rgb([125, 92, 52]),
];
const GOLD: Rgb<u8> = Rgb([214, 176, 60]);
const SILVER: Rgb<u8> = Rgb([205, 205, 215]);
/// Lips are skin tinted towards this red.
const LIP_RED: Rgb<u8> = Rgb([185, 55, 70]);
/// The largest framing offset either way, as a share of the picture's side.
pub const MAX_FRAMING_SHIFT: f64 = 0.06;

/// How the hair is cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HairStyle {
    /// No hair: a bare scalp with a highlight.
    Bald,
    /// Short hair with a fringe over the forehead, above the brows.
    Fringe,
    /// Hair falling beside the face down to the shoulders.
    Long,
}

/// One person's look and framing in a goal video.
///
/// Face coordinates run 0 to 1 across a centred face's square (see [`super::render_human_face`]);
/// the features sit where the robot's do, so only the framing moves them.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanStyle {
    pub skin: Rgb<u8>,
    pub hair: Rgb<u8>,
    pub hair_style: HairStyle,
    pub iris: Rgb<u8>,
    pub lips: Rgb<u8>,
    pub background: Rgb<u8>,
    pub clothing: Rgb<u8>,
    /// Half-width and half-height of the face's oval in face coordinates: narrower and longer
    /// than the robot's round head (0.38 by 0.42).
    pub face_radii: (f64, f64),
    /// Light falling across the picture: brightness changes by this share from its left edge
    /// to its right (negative: lit from the left).
    pub light: f64,
    /// The earrings' metal, if any.
    pub earrings: Option<Rgb<u8>>,
    /// The necklace's colour, if any.
    pub necklace: Option<Rgb<u8>>,
    /// Size of the face relative to the robot's (0.9 to 1.1).
    pub scale: f64,
    /// Offset of the face `(right, down)` as shares of the side, each within
    /// [`MAX_FRAMING_SHIFT`].
    pub shift: (f64, f64),
}

impl HumanStyle {
    /// The person of `seed`: the same seed always gives the same look.
    pub fn from_seed(seed: u64) -> Self {
        let mut rng = StdRng::seed_from_u64(seed);
        let skin = mix(PALE_SKIN, DARK_SKIN, rng.random_range(0.0..1.0));
        let pick =
            |rng: &mut StdRng, colours: &[Rgb<u8>]| colours[rng.random_range(0..colours.len())];
        let hair = pick(&mut rng, &HAIR_COLOURS);
        let hair_style =
            [HairStyle::Bald, HairStyle::Fringe, HairStyle::Long][rng.random_range(0..3)];
        let iris = pick(&mut rng, &IRIS_COLOURS);
        let lips = mix(skin, LIP_RED, rng.random_range(0.35..0.6));
        let background = hsv(
            rng.random_range(0.0..360.0),
            rng.random_range(0.1..0.5),
            rng.random_range(0.3..0.9),
        );
        let clothing = hsv(
            rng.random_range(0.0..360.0),
            rng.random_range(0.2..0.8),
            rng.random_range(0.25..0.85),
        );
        let face_radii = (rng.random_range(0.29..0.34), rng.random_range(0.40..0.45));
        let light = rng.random_range(-0.35..0.35);
        let metal = |rng: &mut StdRng| pick(rng, &[GOLD, SILVER]);
        let earrings = rng.random_bool(0.4).then(|| metal(&mut rng));
        let necklace = rng
            .random_bool(0.35)
            .then(|| mix(metal(&mut rng), BLACK, rng.random_range(0.0..0.3)));
        let scale = rng.random_range(0.9..=1.1);
        let shift = (
            rng.random_range(-MAX_FRAMING_SHIFT..=MAX_FRAMING_SHIFT),
            rng.random_range(-MAX_FRAMING_SHIFT..=MAX_FRAMING_SHIFT),
        );
        Self {
            skin,
            hair,
            hair_style,
            iris,
            lips,
            background,
            clothing,
            face_radii,
            light,
            earrings,
            necklace,
            scale,
            shift,
        }
    }
}

impl Default for HumanStyle {
    /// The goal person: [`HumanStyle::from_seed`]`(0)`, the same for every experiment.
    fn default() -> Self {
        Self::from_seed(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_give_fixed_and_varied_looks_within_the_framing_limits() {
        assert_eq!(HumanStyle::from_seed(5), HumanStyle::from_seed(5));
        assert_eq!(HumanStyle::default(), HumanStyle::from_seed(0));
        let styles: Vec<HumanStyle> = (0..60).map(HumanStyle::from_seed).collect();
        for style in &styles {
            assert!((0.9..=1.1).contains(&style.scale));
            assert!(style.shift.0.abs() <= MAX_FRAMING_SHIFT);
            assert!(style.shift.1.abs() <= MAX_FRAMING_SHIFT);
        }
        for hair in [HairStyle::Bald, HairStyle::Fringe, HairStyle::Long] {
            assert!(styles.iter().any(|s| s.hair_style == hair), "{hair:?}");
        }
        assert!(styles.iter().any(|s| s.earrings.is_some()));
        assert!(styles.iter().any(|s| s.necklace.is_none()));
        assert!(styles.windows(2).any(|pair| pair[0].skin != pair[1].skin));
    }
}
