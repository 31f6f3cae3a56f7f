//! Grid heat maps (Fig. 16, Fig. 20): every free cell of a maze coloured by a number, brighter for
//! larger, obstacles black, and chosen cells outlined.

use image::{Rgb, RgbImage};

/// Pixels per maze cell in the picture.
const CELL_PIXELS: u32 = 12;

/// The heat map of a `size` x `size` grid of `values` (row-major, `None` on obstacles), scaled
/// from their minimum (dark blue) to their maximum (bright yellow); cells for which `outlined`
/// holds get a border of `outline`.
pub fn heat_map(
    size: usize,
    values: &[Option<f32>],
    outlined: &dyn Fn(usize, usize) -> bool,
    outline: Rgb<u8>,
) -> RgbImage {
    let free: Vec<f32> = values.iter().flatten().copied().collect();
    let low = free.iter().copied().fold(f32::INFINITY, f32::min);
    let high = free.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let side = size as u32 * CELL_PIXELS;
    RgbImage::from_fn(side, side, |x, y| {
        let (row, col) = ((y / CELL_PIXELS) as usize, (x / CELL_PIXELS) as usize);
        let on_border = [x % CELL_PIXELS, y % CELL_PIXELS]
            .iter()
            .any(|&p| !(2..CELL_PIXELS - 2).contains(&p));
        if on_border && outlined(row, col) {
            return outline;
        }
        match values[row * size + col] {
            None => Rgb([0, 0, 0]),
            Some(v) if high > low => colour((v - low) / (high - low)),
            Some(_) => colour(0.5),
        }
    })
}

/// A dark-blue to red to bright-yellow ramp for `t` in [0, 1], brighter all the way.
fn colour(t: f32) -> Rgb<u8> {
    let t = t.clamp(0.0, 1.0);
    let channel = |v: f32| (v * 255.0).round() as u8;
    Rgb([
        channel(t.sqrt()),
        channel(t.powf(1.5)),
        channel(0.4 - 0.2 * t),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brightness(p: &Rgb<u8>) -> u32 {
        p.0.iter().map(|&c| u32::from(c)).sum()
    }

    #[test]
    fn larger_values_are_brighter_and_obstacles_black() {
        let values = [Some(0.1), None, Some(0.5), Some(0.9)];
        let green = Rgb([0, 255, 0]);
        let picture = heat_map(2, &values, &|row, col| (row, col) == (1, 1), green);
        assert_eq!(picture.dimensions(), (24, 24));
        let centre = |row: u32, col: u32| *picture.get_pixel(col * 12 + 6, row * 12 + 6);
        assert_eq!(centre(0, 1), Rgb([0, 0, 0]));
        assert!(brightness(&centre(0, 0)) < brightness(&centre(1, 0)));
        assert!(brightness(&centre(1, 0)) < brightness(&centre(1, 1)));
        assert_eq!(*picture.get_pixel(12, 12), green, "the outline");
        assert_ne!(
            *picture.get_pixel(0, 0),
            green,
            "only outlined cells have one"
        );
    }
}
