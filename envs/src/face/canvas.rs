//! Drawing in face coordinates: a picture and the framing that maps face coordinates (0 to 1
//! across the centred face's square) onto its pixels.

use crate::raster::{self, Point};
use image::{Rgb, RgbImage};

/// Where a face sits in its square picture: scaled about the picture's centre, then shifted by
/// a share of the side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Framing {
    /// 1 fills the picture as the robot's face does.
    pub(super) scale: f64,
    /// Offset `(right, down)` as shares of the side.
    pub(super) shift: Point,
}

impl Framing {
    /// The robot's framing: centred and filling the picture.
    pub(super) const CENTRED: Framing = Framing {
        scale: 1.0,
        shift: (0.0, 0.0),
    };
}

/// A square picture drawn in face coordinates.
pub(super) struct Canvas {
    image: RgbImage,
    side: f64,
    framing: Framing,
}

impl Canvas {
    pub(super) fn new(size: usize, framing: Framing, background: Rgb<u8>) -> Self {
        let side = u32::try_from(size).expect("a picture side fits in u32");
        Self {
            image: RgbImage::from_pixel(side, side, background),
            side: size as f64,
            framing,
        }
    }

    /// Pixel position of a point in face coordinates.
    pub(super) fn pixel(&self, (x, y): Point) -> Point {
        let Framing { scale, shift } = self.framing;
        (
            ((x - 0.5) * scale + 0.5 + shift.0) * self.side,
            ((y - 0.5) * scale + 0.5 + shift.1) * self.side,
        )
    }

    /// Pixels of a length in face coordinates.
    fn pixels(&self, length: f64) -> f64 {
        length * self.framing.scale * self.side
    }

    pub(super) fn ellipse(&mut self, centre: Point, radii: Point, color: Rgb<u8>) {
        self.ellipse_band(centre, radii, (f64::NEG_INFINITY, f64::INFINITY), color);
    }

    /// The part of an ellipse between two heights `(top, bottom)` in face coordinates.
    pub(super) fn ellipse_band(
        &mut self,
        centre: Point,
        radii: Point,
        (top, bottom): (f64, f64),
        color: Rgb<u8>,
    ) {
        let centre_pixel = self.pixel(centre);
        let radii = (self.pixels(radii.0), self.pixels(radii.1));
        let rows = self.pixel((0.0, top)).1..=self.pixel((0.0, bottom)).1;
        raster::fill_ellipse_band(&mut self.image, centre_pixel, radii, rows, color);
    }

    pub(super) fn polygon(&mut self, vertices: &[Point], color: Rgb<u8>) {
        let vertices: Vec<Point> = vertices.iter().map(|&v| self.pixel(v)).collect();
        raster::fill_convex_polygon(&mut self.image, &vertices, color);
    }

    /// A polyline `width` thick (in face coordinates), never thinner than a pixel so it always
    /// shows.
    pub(super) fn line(&mut self, points: &[Point], width: f64, color: Rgb<u8>) {
        let points: Vec<Point> = points.iter().map(|&p| self.pixel(p)).collect();
        let width = self.pixels(width).max(1.0);
        raster::polyline(&mut self.image, &points, width, color);
    }

    /// The region between two curves over the same columns (see [`raster::fill_strip`]).
    pub(super) fn strip(&mut self, upper: &[Point], lower: &[Point], color: Rgb<u8>) {
        let upper: Vec<Point> = upper.iter().map(|&p| self.pixel(p)).collect();
        let lower: Vec<Point> = lower.iter().map(|&p| self.pixel(p)).collect();
        raster::fill_strip(&mut self.image, &upper, &lower, color);
    }

    pub(super) fn into_image(self) -> RgbImage {
        self.image
    }
}
