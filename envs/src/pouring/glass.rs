//! The glass: a tapered tumbler standing on the table, seen from the side.

use super::palette::Palette;
use crate::raster::{self, Point};
use image::RgbImage;
use rand::RngExt;
use rand::rngs::StdRng;

/// A glass's shape and place in pixels. The inside is a trapezoid from the base up to the rim;
/// the liquid fills it from the base up to the fill level.
#[derive(Debug, Clone)]
pub(super) struct Glass {
    pub(super) centre_x: f64,
    /// The inside's bottom, on top of the base.
    pub(super) bottom_y: f64,
    /// Half the inside's width at the bottom and at the rim.
    pub(super) bottom_half: f64,
    pub(super) top_half: f64,
    /// The inside's height.
    pub(super) height: f64,
    wall: f64,
    base: f64,
}

impl Glass {
    /// A glass of side-scaled size (`unit` is the frame's shorter side) whose base stands at
    /// `stand_y`.
    pub(super) fn sample(rng: &mut StdRng, unit: f64, centre_x: f64, stand_y: f64) -> Self {
        let bottom_half = unit * rng.random_range(0.075..0.125);
        let base = (unit * rng.random_range(0.04..0.07)).max(1.0);
        Self {
            centre_x,
            bottom_y: stand_y - base,
            bottom_half,
            top_half: bottom_half * rng.random_range(0.95..1.4),
            height: unit * rng.random_range(0.25..0.38),
            wall: (unit * 0.025).max(1.0),
            base,
        }
    }

    pub(super) fn rim_y(&self) -> f64 {
        self.bottom_y - self.height
    }

    /// The liquid's surface at fill `level` (a share of the inside's height).
    pub(super) fn surface_y(&self, level: f64) -> f64 {
        self.bottom_y - level * self.height
    }

    /// The left edge of the glass's outside at the rim, which the jug keeps clear of at rest.
    pub(super) fn outer_left(&self) -> f64 {
        self.centre_x - self.top_half.max(self.bottom_half) - self.wall
    }

    /// The inside, filled to `level`; drawn before the stream so the walls cover its edges.
    pub(super) fn draw_inside(&self, image: &mut RgbImage, palette: &Palette, level: f64) {
        raster::fill_convex_polygon(image, &self.inside_up_to(1.0), palette.glass);
        if level > 0.0 {
            raster::fill_convex_polygon(image, &self.inside_up_to(level), palette.liquid);
        }
    }

    /// Walls, base and a reflection streak, over the liquid as a real glass's would be.
    pub(super) fn draw_walls(&self, image: &mut RgbImage, palette: &Palette) {
        let (top, bottom) = (self.rim_y(), self.bottom_y);
        for side in [-1.0, 1.0] {
            let offset = |half: f64| self.centre_x + side * (half + self.wall / 2.0);
            raster::thick_line(
                image,
                (offset(self.bottom_half), bottom),
                (offset(self.top_half), top),
                self.wall,
                palette.glass_edge,
            );
        }
        let base_half = self.bottom_half + self.wall;
        raster::fill_rect(
            image,
            (self.centre_x - base_half, bottom),
            (self.centre_x + base_half, bottom + self.base),
            palette.glass_edge,
        );
        // The streak runs along the left wall, a little inside it.
        let inset = |y: f64| self.centre_x - 0.6 * self.half_width_at(y);
        let (from, to) = (bottom - 0.15 * self.height, top + 0.2 * self.height);
        raster::thick_line(
            image,
            (inset(from), from),
            (inset(to), to),
            (self.wall * 0.6).max(1.0),
            palette.highlight,
        );
    }

    /// Half the inside's width at height `y`.
    fn half_width_at(&self, y: f64) -> f64 {
        let up = (self.bottom_y - y) / self.height;
        self.bottom_half + (self.top_half - self.bottom_half) * up
    }

    /// The part of the inside from the bottom up to `level`.
    fn inside_up_to(&self, level: f64) -> [Point; 4] {
        let (bottom, surface) = (self.bottom_y, self.surface_y(level));
        let (low, high) = (self.half_width_at(bottom), self.half_width_at(surface));
        [
            (self.centre_x - low, bottom),
            (self.centre_x + low, bottom),
            (self.centre_x + high, surface),
            (self.centre_x - high, surface),
        ]
    }
}
