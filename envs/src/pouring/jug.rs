//! The jug: it moves in beside the glass, tilts until liquid flows from its spout, and tilts
//! further as it empties.

use super::glass::Glass;
use super::palette::Palette;
use super::pour::Moment;
use crate::raster::{self, Point};
use image::RgbImage;
use rand::RngExt;
use rand::rngs::StdRng;

/// A jug's shape, in pixels around its spout tip, and its motion. It turns about the spout tip
/// (clockwise, towards the glass on its right), so the stream always leaves from one point.
#[derive(Debug, Clone)]
pub(super) struct Jug {
    /// Where the spout tip is while pouring: above the glass's rim.
    pub(super) spout: Point,
    /// How far left of and above `spout` the tip is at rest; the jug covers it while tilting in.
    approach: Point,
    /// The body upright, spout tip at the origin: top left, top right, bottom right, bottom left.
    body: [Point; 4],
    /// The spout, a triangle from the body's top right corner to the tip.
    lip: [Point; 3],
    /// The handle on the body's left, a polyline.
    handle: [Point; 4],
    /// Width of the handle and of the rim line.
    trim: f64,
    /// Tilts in radians: at rest, when liquid starts to flow, and when the glass is full.
    rest_tilt: f64,
    pour_tilt: f64,
    final_tilt: f64,
}

impl Jug {
    /// A jug sized by `unit` (the frame's shorter side) that pours from `spout` and at rest keeps
    /// clear of `glass`.
    pub(super) fn sample(rng: &mut StdRng, unit: f64, spout: Point, glass: &Glass) -> Self {
        let lip_length = unit * rng.random_range(0.05..0.08);
        let top_width = unit * rng.random_range(0.12..0.18);
        let bottom_width = top_width * rng.random_range(1.0..1.35);
        let height = unit * rng.random_range(0.24..0.34);
        let top = lip_length * 0.5;
        let centre = -lip_length - top_width / 2.0;
        let edge = |side: f64, y: f64| {
            let widening = (bottom_width - top_width) * (y - top) / height;
            (centre + side * (top_width + widening) / 2.0, y)
        };
        let body = [
            edge(-1.0, top),
            edge(1.0, top),
            edge(1.0, top + height),
            edge(-1.0, top + height),
        ];
        let lip = [
            (body[1].0 - lip_length * 0.6, top),
            (0.0, 0.0),
            edge(1.0, top + lip_length * 0.9),
        ];
        let reach = unit * rng.random_range(0.05..0.09);
        let (upper, lower) = (
            edge(-1.0, top + 0.15 * height),
            edge(-1.0, top + 0.6 * height),
        );
        let handle = [
            upper,
            (upper.0 - reach, upper.1 + 0.05 * height),
            (lower.0 - reach, lower.1 - 0.05 * height),
            lower,
        ];
        let rest_tilt = rng.random_range(0.0..12.0_f64).to_radians();
        // At rest the body's right side must be left of the glass, not in front of it.
        let right_at_rest = body
            .iter()
            .chain(&handle)
            .map(|&p| rotate(p, rest_tilt).0)
            .fold(f64::NEG_INFINITY, f64::max);
        let clearance = spout.0 + right_at_rest - glass.outer_left() + unit * 0.03;
        Self {
            spout,
            approach: (
                clearance.max(unit * rng.random_range(0.06..0.14)),
                unit * rng.random_range(0.0..0.06),
            ),
            body,
            lip,
            handle,
            trim: (unit * 0.03).max(1.0),
            rest_tilt,
            pour_tilt: rng.random_range(35.0..55.0_f64).to_radians(),
            final_tilt: rng.random_range(80.0..105.0_f64).to_radians(),
        }
    }

    /// Where the spout tip is at `moment`.
    pub(super) fn spout_at(&self, moment: Moment) -> Point {
        let away = 1.0 - moment.tilt_in;
        (
            self.spout.0 - away * self.approach.0,
            self.spout.1 - away * self.approach.1,
        )
    }

    /// The tilt at `moment`: rising while the jug tilts in, then with the share poured.
    pub(super) fn tilt_at(&self, moment: Moment) -> f64 {
        self.rest_tilt
            + (self.pour_tilt - self.rest_tilt) * moment.tilt_in
            + (self.final_tilt - self.pour_tilt) * moment.poured
    }

    pub(super) fn draw(&self, image: &mut RgbImage, palette: &Palette, moment: Moment) {
        let (tip, tilt) = (self.spout_at(moment), self.tilt_at(moment));
        let place = |p: Point| {
            let (x, y) = rotate(p, tilt);
            (tip.0 + x, tip.1 + y)
        };
        let handle = self.handle.map(place);
        for pair in handle.windows(2) {
            raster::thick_line(image, pair[0], pair[1], self.trim, palette.jug_trim);
            raster::fill_circle(image, pair[1], self.trim / 2.0, palette.jug_trim);
        }
        raster::fill_convex_polygon(image, &self.body.map(place), palette.jug);
        raster::fill_convex_polygon(image, &self.lip.map(place), palette.jug);
        let (left, right) = (place(self.body[0]), place(self.body[1]));
        raster::thick_line(image, left, right, self.trim, palette.jug_trim);
    }
}

/// `p` turned by `angle` about the origin; with y pointing down, a positive angle turns it
/// clockwise on screen.
fn rotate((x, y): Point, angle: f64) -> Point {
    let (sin, cos) = angle.sin_cos();
    (x * cos - y * sin, x * sin + y * cos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quarter_turn_clockwise_takes_right_to_down() {
        let (x, y) = rotate((1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert!(x.abs() < 1e-12 && (y - 1.0).abs() < 1e-12);
    }
}
