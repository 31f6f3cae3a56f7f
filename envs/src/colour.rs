//! Colour arithmetic shared by the renderers that draw colours from a seed.

use image::Rgb;

/// Brightness as the eye sees it (Rec. 601 weights), 0 to 255.
pub(crate) fn luma(colour: Rgb<u8>) -> f64 {
    let [r, g, b] = colour.0.map(f64::from);
    0.299 * r + 0.587 * g + 0.114 * b
}

/// `a` moved the share `t` of the way to `b`.
pub(crate) fn mix(a: Rgb<u8>, b: Rgb<u8>, t: f64) -> Rgb<u8> {
    Rgb(std::array::from_fn(|i| {
        (f64::from(a.0[i]) * (1.0 - t) + f64::from(b.0[i]) * t).round() as u8
    }))
}

/// A colour from hue (degrees, any turn), saturation and value (both 0 to 1).
pub(crate) fn hsv(hue: f64, saturation: f64, value: f64) -> Rgb<u8> {
    let sector = hue.rem_euclid(360.0) / 60.0;
    let chroma = value * saturation;
    let second = chroma * (1.0 - (sector % 2.0 - 1.0).abs());
    let (r, g, b) = match sector as u32 {
        0 => (chroma, second, 0.0),
        1 => (second, chroma, 0.0),
        2 => (0.0, chroma, second),
        3 => (0.0, second, chroma),
        4 => (second, 0.0, chroma),
        _ => (chroma, 0.0, second),
    };
    let lift = value - chroma;
    Rgb([r, g, b].map(|c| ((c + lift) * 255.0).round() as u8))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hsv_gives_the_primary_colours() {
        assert_eq!(hsv(0.0, 1.0, 1.0), Rgb([255, 0, 0]));
        assert_eq!(hsv(120.0, 1.0, 1.0), Rgb([0, 255, 0]));
        assert_eq!(hsv(240.0, 1.0, 1.0), Rgb([0, 0, 255]));
        assert_eq!(hsv(360.0, 1.0, 1.0), Rgb([255, 0, 0]));
        assert_eq!(hsv(77.0, 0.0, 0.5), Rgb([128, 128, 128]));
    }

    #[test]
    fn mix_moves_the_share_of_the_way() {
        let (black, white) = (Rgb([0, 0, 0]), Rgb([255, 255, 255]));
        assert_eq!(mix(black, white, 0.0), black);
        assert_eq!(mix(black, white, 1.0), white);
        assert_eq!(mix(black, Rgb([200, 100, 0]), 0.5), Rgb([100, 50, 0]));
    }
}
