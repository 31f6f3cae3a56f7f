//! The few filled shapes the renderers draw (classic control, pouring, the faces).
//!
//! Coordinates are f64 image pixels (x right, y down). A pixel is painted when its centre lies
//! inside the shape, and everything is clipped to the image. There is no anti-aliasing, so a
//! picture is an exact function of the state it shows.

use image::{Rgb, RgbImage};
use std::ops::{Range, RangeInclusive};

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
    fill_ellipse(image, centre, (radius, radius), color);
}

/// Fills the axis-aligned ellipse with half-axes `radii` (horizontal, vertical) around `centre`.
pub(crate) fn fill_ellipse(image: &mut RgbImage, centre: Point, radii: Point, color: Rgb<u8>) {
    let all_rows = f64::NEG_INFINITY..=f64::INFINITY;
    fill_ellipse_band(image, centre, radii, all_rows, color);
}

/// Fills the part of an axis-aligned ellipse between two heights (`rows`, in pixels): an eye
/// between its lids, say, without a polygon for every lid position.
pub(crate) fn fill_ellipse_band(
    image: &mut RgbImage,
    centre: Point,
    radii: Point,
    rows: RangeInclusive<f64>,
    color: Rgb<u8>,
) {
    let ((cx, cy), (rx, ry)) = (centre, radii);
    let (top, bottom) = ((cy - ry).max(*rows.start()), (cy + ry).min(*rows.end()));
    for row in pixel_centres(top, bottom, image.height()) {
        let dy = f64::from(row) + 0.5 - cy;
        // Written so that a circle (rx == ry) gets exactly the spans of `r^2 - dy^2`.
        let half = rx / ry * (ry * ry - dy * dy).max(0.0).sqrt();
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

/// Draws the polyline through `points` `width` pixels thick, with round joins so bends have
/// no notches.
pub(crate) fn polyline(image: &mut RgbImage, points: &[Point], width: f64, color: Rgb<u8>) {
    for (i, pair) in points.windows(2).enumerate() {
        thick_line(image, pair[0], pair[1], width, color);
        if i + 2 < points.len() {
            fill_circle(image, pair[1], width / 2.0, color);
        }
    }
}

/// Fills the region between two polylines over the same columns, `upper[i]` above `lower[i]`
/// (a lip, the inside of a mouth): one convex quad per pair of neighbouring points. Where the
/// lines meet the region is empty.
pub(crate) fn fill_strip(image: &mut RgbImage, upper: &[Point], lower: &[Point], color: Rgb<u8>) {
    for i in 1..upper.len().min(lower.len()) {
        let quad = [upper[i - 1], upper[i], lower[i], lower[i - 1]];
        if quad[0].1 < quad[3].1 || quad[1].1 < quad[2].1 {
            fill_convex_polygon(image, &quad, color);
        }
    }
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
    fn ellipse_band_keeps_only_the_rows_between_its_heights() {
        let mut image = RgbImage::new(40, 40);
        fill_ellipse(&mut image, (20.0, 20.0), (15.0, 5.0), INK);
        let area = std::f64::consts::PI * 75.0;
        assert!((painted(&image) as f64 - area).abs() < 0.05 * area);
        let mut band = RgbImage::new(40, 40);
        fill_ellipse_band(&mut band, (20.0, 20.0), (15.0, 5.0), 20.0..=30.0, INK);
        // No row's centre is on the ellipse's centre line, so the band is its lower half.
        assert_eq!(painted(&band) * 2, painted(&image));
        assert!(
            band.enumerate_pixels()
                .all(|(_, y, &p)| p != INK || y >= 20)
        );
    }

    #[test]
    fn strip_fills_between_its_lines_and_nothing_where_they_meet() {
        let mut image = RgbImage::new(20, 20);
        let upper = [(2.0, 5.0), (10.0, 5.0), (18.0, 5.0)];
        fill_strip(&mut image, &upper, &upper, INK);
        assert_eq!(painted(&image), 0);
        let lower = [(2.0, 5.0), (10.0, 9.0), (18.0, 5.0)];
        fill_strip(&mut image, &upper, &lower, INK);
        // Two triangles of base 8 and height 4.
        assert!(
            (painted(&image) as i64 - 32).abs() <= 6,
            "{}",
            painted(&image)
        );
        assert_eq!(*image.get_pixel(10, 7), INK);
    }

    #[test]
    fn polyline_joins_its_segments() {
        let mut image = RgbImage::new(30, 30);
        polyline(
            &mut image,
            &[(5.0, 5.0), (15.0, 15.0), (25.0, 5.0)],
            3.0,
            INK,
        );
        assert_eq!(*image.get_pixel(15, 14), INK);
        assert_eq!(*image.get_pixel(5, 5), INK);
        assert_ne!(*image.get_pixel(15, 5), INK);
    }

    #[test]
    fn diagonal_thick_line_area_is_length_times_width() {
        let mut image = RgbImage::new(100, 100);
        thick_line(&mut image, (10.0, 10.0), (70.0, 90.0), 6.0, INK);
        let area = 100.0 * 6.0;
        assert!((painted(&image) as f64 - area).abs() < 0.05 * area);
    }
}
