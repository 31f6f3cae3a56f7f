//! The colours of one video, drawn from its seed.

use crate::colour::{hsv, luma, mix};
use image::Rgb;
use rand::RngExt;
use rand::rngs::StdRng;

const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
/// Glass edges on a light wall: a grey dark enough to show against it.
const DARK_EDGE: Rgb<u8> = Rgb([70, 70, 80]);
/// The least RGB distance between colours that must stand apart (the liquid from the empty
/// glass, the jug from the wall), so the fill level is always visible.
const MIN_CONTRAST: f64 = 70.0;
/// Redraws before a colour is taken as it is, so drawing always ends.
const MAX_REDRAWS: usize = 50;

/// Every colour a video's frames are drawn in (before pixel noise).
#[derive(Debug, Clone)]
pub(super) struct Palette {
    pub(super) wall: Rgb<u8>,
    /// The table's top surface, on which the glass stands.
    pub(super) table_top: Rgb<u8>,
    /// The table's front edge, below its surface.
    pub(super) table_front: Rgb<u8>,
    /// The wall seen through the empty part of the glass.
    pub(super) glass: Rgb<u8>,
    /// The glass's walls and base.
    pub(super) glass_edge: Rgb<u8>,
    /// A reflection streak on the glass.
    pub(super) highlight: Rgb<u8>,
    /// The liquid in the glass and in the stream.
    pub(super) liquid: Rgb<u8>,
    pub(super) jug: Rgb<u8>,
    /// The jug's rim and handle.
    pub(super) jug_trim: Rgb<u8>,
}

impl Palette {
    pub(super) fn sample(rng: &mut StdRng) -> Self {
        let wall = hsv(
            rng.random_range(0.0..360.0),
            rng.random_range(0.05..0.35),
            rng.random_range(0.55..0.95),
        );
        let table_top = distinct_from(&[wall], || {
            hsv(
                rng.random_range(0.0..360.0),
                rng.random_range(0.2..0.6),
                rng.random_range(0.35..0.75),
            )
        });
        let tint = hsv(
            rng.random_range(0.0..360.0),
            rng.random_range(0.0..0.3),
            1.0,
        );
        let glass = mix(wall, tint, rng.random_range(0.25..0.5));
        let edge_contrast = if luma(wall) > 150.0 { DARK_EDGE } else { WHITE };
        let glass_edge = mix(glass, edge_contrast, 0.6);
        let liquid = liquid(rng, &[glass, glass_edge]);
        let jug = distinct_from(&[wall, glass, liquid], || {
            hsv(
                rng.random_range(0.0..360.0),
                rng.random_range(0.3..0.9),
                rng.random_range(0.35..0.9),
            )
        });
        Self {
            wall,
            table_top,
            table_front: mix(table_top, BLACK, 0.35),
            glass,
            glass_edge,
            highlight: mix(glass, WHITE, 0.7),
            liquid,
            jug,
            jug_trim: mix(jug, BLACK, 0.4),
        }
    }
}

/// A water-, juice- or wine-like colour (one kind drawn first, then its shade), standing out
/// from `others`.
fn liquid(rng: &mut StdRng, others: &[Rgb<u8>]) -> Rgb<u8> {
    // (hue, saturation, value) ranges of each kind; wine's hue wraps past 360.
    let (hue, saturation, value) = match rng.random_range(0..3) {
        0 => (185.0..215.0, 0.25..0.5, 0.8..0.97),
        1 => (22.0..50.0, 0.75..1.0, 0.88..1.0),
        _ => (335.0..365.0, 0.6..0.9, 0.3..0.5),
    };
    distinct_from(others, || {
        hsv(
            rng.random_range(hue.clone()),
            rng.random_range(saturation.clone()),
            rng.random_range(value.clone()),
        )
    })
}

/// The first of `draw`'s colours at least [`MIN_CONTRAST`] from all of `others` (the last one
/// drawn if none is within [`MAX_REDRAWS`]).
fn distinct_from(others: &[Rgb<u8>], mut draw: impl FnMut() -> Rgb<u8>) -> Rgb<u8> {
    let mut colour = draw();
    for _ in 0..MAX_REDRAWS {
        if others
            .iter()
            .all(|&other| distance(colour, other) >= MIN_CONTRAST)
        {
            break;
        }
        colour = draw();
    }
    colour
}

/// Euclidean distance in RGB.
pub(super) fn distance(a: Rgb<u8>, b: Rgb<u8>) -> f64 {
    a.0.iter()
        .zip(b.0)
        .map(|(&x, y)| (f64::from(x) - f64::from(y)).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn liquids_span_water_juice_and_wine_and_stand_out() {
        let (mut water, mut juice, mut wine) = (0, 0, 0);
        for seed in 0..60 {
            let palette = Palette::sample(&mut StdRng::seed_from_u64(seed));
            let [r, g, b] = palette.liquid.0;
            if b > r && b > 150 {
                water += 1;
            } else if r > g && g > b && r > 200 {
                juice += 1;
            } else if r > g && r < 140 {
                wine += 1;
            }
            assert!(distance(palette.liquid, palette.glass) >= MIN_CONTRAST);
            assert!(distance(palette.jug, palette.wall) >= MIN_CONTRAST);
        }
        assert!(
            water >= 10 && juice >= 10 && wine >= 10,
            "{water} {juice} {wine}"
        );
    }
}
