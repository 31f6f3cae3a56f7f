//! The few filled shapes the classic-control renderers draw.
//!
//! Coordinates are f64 image pixels (x right, y down). A pixel is painted when its centre lies
//! inside the shape, and everything is clipped to the image. There is no anti-aliasing, so a
//! picture is an exact function of the state it shows.

use image::{Rgb, RgbImage};
use std::ops::Range;

/// A point in image pixel coordinates (x right, y down).
pub(crate) type Point = (f64, f64);

/// Fills the axis-aligned rectangle with opposite corners `a` and `b`.
pub(crate) fn fill_rect(image: &mut RgbImage, a: Point, b: Point, color: Rgb<u8>) {
    fill_convex_polygon(image, &[a, (b.0, a.1), b, (a.0, b.1)], color);
}

/// Fills a convex polygon given by its vertices in order (either winding).
pub(crate) fn fill_convex_polygon(image: &mut RgbImage, vertices: &[Point], color: Rgb<u8>) {
    let (top, bottom) = extent(vertices.iter().map(|v| v.1));
    for row in pixel_centres(top, bottom, image.height()) {
        let y = f64::from(row) + 0.5;
        // A scanline meets a convex polygon in one interval, from its leftmost to its rightmost
        // edge crossing. Half-open edge tests count a vertex on the scanline once.
        let (mut left, mut right) = (f64::INFINITY, f64::NEG_INFINITY);
        for (i, &(x0, y0)) in vertices.iter().enumerate() {
            let (x1, y1) = vertices[(i + 1) % vertices.len()];
            if (y0 <= y) != (y1 <= y) {
                let x = x0 + (y - y0) * (x1 - x0) / (y1 - y0);
                left = left.min(x);
                right = right.max(x);
            }
        }
        fill_span(image, row, left, right, color);
    }
}

/// Fills the disc of `radius` around `centre`.
pub(crate) fn fill_circle(image: &mut RgbImage, centre: Point, radius: f64, color: Rgb<u8>) {
    let (cx, cy) = centre;
    for row in pixel_centres(cy - radius, cy + radius, image.height()) {
        let dy = f64::from(row) + 0.5 - cy;
        let half = (radius * radius - dy * dy).max(0.0).sqrt();
        fill_span(image, row, cx - half, cx + half, color);
    }
}

/// Fills the segment from `from` to `to` drawn `width` pixels thick, with square (unextended)
/// ends: the rectangle Gymnasium draws for a pole or a link.
pub(crate) fn thick_line(image: &mut RgbImage, from: Point, to: Point, width: f64, color: Rgb<u8>) {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let length = dx.hypot(dy);
    if length == 0.0 {
        return;
    }
    // Half the width along the segment's normal.
    let (nx, ny) = (-dy / length * width / 2.0, dx / length * width / 2.0);
    let corners = [
        (from.0 + nx, from.1 + ny),
        (to.0 + nx, to.1 + ny),
        (to.0 - nx, to.1 - ny),
        (from.0 - nx, from.1 - ny),
    ];
    fill_convex_polygon(image, &corners, color);
}

/// Paints the pixels of `row` whose centres lie in `[left, right]`.
fn fill_span(image: &mut RgbImage, row: u32, left: f64, right: f64, color: Rgb<u8>) {
    for column in pixel_centres(left, right, image.width()) {
        image.put_pixel(column, row, color);
    }
}

/// The smallest and largest of `values`.
fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// The pixel indices in `0..len` whose centres (`i + 0.5`) lie in `[lo, hi]`; empty when none do.
fn pixel_centres(lo: f64, hi: f64, len: u32) -> Range<u32> {
    let first = (lo - 0.5).ceil().max(0.0);
    let end = ((hi - 0.5).floor() + 1.0).min(f64::from(len));
    // `as` saturates, so an infinite or inverted interval gives an empty range.
    first as u32..end as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    const INK: Rgb<u8> = Rgb([1, 2, 3]);

    fn painted(image: &RgbImage) -> usize {
        image.pixels().filter(|&&p| p == INK).count()
    }

    #[test]
    fn rect_covers_the_pixels_whose_centres_it_contains() {
        let mut image = RgbImage::new(10, 10);
        fill_rect(&mut image, (2.0, 3.0), (5.0, 4.0), INK);
        assert_eq!(painted(&image), 3);
        assert_eq!(*image.get_pixel(2, 3), INK);
        assert_eq!(*image.get_pixel(4, 3), INK);
        assert_ne!(*image.get_pixel(5, 3), INK);
    }

    #[test]
    fn shapes_are_clipped_to_the_image() {
        let mut image = RgbImage::new(4, 4);
        fill_rect(&mut image, (-10.0, -10.0), (20.0, 2.0), INK);
        assert_eq!(painted(&image), 8);
        fill_circle(&mut image, (100.0, 100.0), 5.0, INK);
        thick_line(&mut image, (-9.0, -9.0), (-5.0, -5.0), 2.0, INK);
        assert_eq!(painted(&image), 8);
    }

    #[test]
    fn circle_area_is_close_to_pi_r_squared() {
        let mut image = RgbImage::new(100, 100);
        fill_circle(&mut image, (50.0, 50.0), 20.0, INK);
        let area = std::f64::consts::PI * 400.0;
        assert!((painted(&image) as f64 - area).abs() < 0.02 * area);
    }

    #[test]
    fn diagonal_thick_line_area_is_length_times_width() {
        let mut image = RgbImage::new(100, 100);
        thick_line(&mut image, (10.0, 10.0), (70.0, 90.0), 6.0, INK);
        let area = 100.0 * 6.0;
        assert!((painted(&image) as f64 - area).abs() < 0.05 * area);
    }
}
