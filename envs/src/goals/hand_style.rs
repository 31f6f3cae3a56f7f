//! How one handshape picture looks, drawn from its seed: everything a reward should see past
//! (skin, outline, size, turn, side, framing, backdrop, light, noise), since only the shape of
//! the hand is the goal.

use super::backdrop::Backdrop;
use crate::colour::{luma, mix};
use image::Rgb;
use rand::RngExt;
use rand::rngs::StdRng;

/// The palest and darkest skin tones; a hand's lies between them.
const PALE_SKIN: Rgb<u8> = Rgb([240, 206, 180]);
const DARK_SKIN: Rgb<u8> = Rgb([92, 58, 40]);
/// What outlines and creases darken the skin towards.
const SHADOW: Rgb<u8> = Rgb([34, 20, 12]);
/// The largest turn of the hand either way, in radians (25 degrees).
const MAX_TURN: f64 = 0.436;
/// The largest framing offset either way, as a share of the picture's side.
const MAX_SHIFT: f64 = 0.07;

#[derive(Debug, Clone, PartialEq)]
pub(super) struct HandStyle {
    pub skin: Rgb<u8>,
    /// The skin a little in shadow: digits folded over the palm.
    pub shaded_skin: Rgb<u8>,
    pub outline: Rgb<u8>,
    pub crease: Rgb<u8>,
    /// Widths of the outline and of the creases between fingers, in palm widths.
    pub outline_width: f64,
    pub crease_width: f64,
    /// The palm's width as a share of the picture's side.
    pub palm_share: f64,
    /// The hand's turn, in radians (positive clockwise on screen).
    pub turn: f64,
    /// A left hand: the right hand mirrored.
    pub left: bool,
    /// Offset of the hand `(right, down)` as shares of the side.
    pub shift: (f64, f64),
    pub backdrop: Backdrop,
    /// Brightness changes by this share across the picture, along `light_angle`.
    pub light: f64,
    pub light_angle: f64,
    /// Standard deviation of the sensor noise, in levels of 255.
    pub noise: f64,
}

impl HandStyle {
    /// A style drawn from `rng`.
    pub fn draw(rng: &mut StdRng) -> Self {
        let skin = mix(PALE_SKIN, DARK_SKIN, rng.random_range(0.0..1.0));
        let outline = mix(skin, SHADOW, rng.random_range(0.45..0.75));
        let crease = mix(skin, SHADOW, rng.random_range(0.3..0.5));
        let mut shift = || rng.random_range(-MAX_SHIFT..MAX_SHIFT);
        let shift = (shift(), shift());
        Self {
            skin,
            shaded_skin: mix(skin, SHADOW, rng.random_range(0.08..0.18)),
            outline,
            crease,
            outline_width: rng.random_range(0.025..0.08),
            crease_width: rng.random_range(0.02..0.04),
            palm_share: rng.random_range(0.22..0.3),
            turn: rng.random_range(-MAX_TURN..MAX_TURN),
            left: rng.random_bool(0.5),
            shift,
            backdrop: Backdrop::draw(rng, luma(skin)),
            light: rng.random_range(-0.25..0.25),
            light_angle: rng.random_range(0.0..std::f64::consts::TAU),
            noise: rng.random_range(1.0..9.0),
        }
    }
}
