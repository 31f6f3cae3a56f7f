//! Pictures laid out in rows (episode sequences, goals in each domain), for figures.

use image::{GrayImage, Rgb, RgbImage};

/// Rows of pictures on a white sheet, each cell `scale` times enlarged (nearest neighbour, so
/// pixels stay sharp) and `gap` pixels apart; cells are as large as the largest picture.
pub fn image_grid(rows: &[Vec<RgbImage>], scale: u32, gap: u32) -> RgbImage {
    let scale = scale.max(1);
    let cell_w = rows.iter().flatten().map(|i| i.width()).max().unwrap_or(1) * scale;
    let cell_h = rows.iter().flatten().map(|i| i.height()).max().unwrap_or(1) * scale;
    let columns = rows.iter().map(Vec::len).max().unwrap_or(1).max(1) as u32;
    let width = columns * cell_w + (columns + 1) * gap;
    let height = rows.len().max(1) as u32 * cell_h + (rows.len() as u32 + 1) * gap;
    let mut sheet = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
    for (r, row) in rows.iter().enumerate() {
        for (c, picture) in row.iter().enumerate() {
            let left = gap + c as u32 * (cell_w + gap);
            let top = gap + r as u32 * (cell_h + gap);
            for (x, y, pixel) in picture.enumerate_pixels() {
                for dy in 0..scale {
                    for dx in 0..scale {
                        sheet.put_pixel(left + x * scale + dx, top + y * scale + dy, *pixel);
                    }
                }
            }
        }
    }
    sheet
}

/// A grey picture as RGB.
pub fn grey_to_rgb(image: &GrayImage) -> RgbImage {
    RgbImage::from_fn(image.width(), image.height(), |x, y| {
        let v = image.get_pixel(x, y)[0];
        Rgb([v, v, v])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lays_out_enlarged_cells_with_gaps() {
        let black = RgbImage::from_pixel(2, 3, Rgb([0, 0, 0]));
        let grid = image_grid(&[vec![black.clone(), black.clone()], vec![black]], 2, 1);
        // Two columns of 4 px and two rows of 6 px, with gaps of 1 around them.
        assert_eq!(grid.dimensions(), (2 * 4 + 3, 2 * 6 + 3));
        assert_eq!(grid.get_pixel(0, 0), &Rgb([255, 255, 255]));
        assert_eq!(grid.get_pixel(1, 1), &Rgb([0, 0, 0]));
        assert_eq!(grid.get_pixel(4, 6), &Rgb([0, 0, 0]));
        // The second row has one picture: its second cell stays white.
        assert_eq!(grid.get_pixel(6, 8), &Rgb([255, 255, 255]));
    }
}
