//! One video's scene, drawn from its seed, and its noiseless picture at each frame.

use super::PouringConfig;
use super::glass::Glass;
use super::jug::Jug;
use super::palette::Palette;
use super::pour::{Moment, Pour};
use crate::raster::{self, Point};
use image::RgbImage;
use rand::RngExt;
use rand::rngs::StdRng;

/// Straight pieces the falling stream is drawn in.
const STREAM_PIECES: usize = 6;

/// Everything a video shows, in pixels: the camera offset is already in every position.
#[derive(Debug, Clone)]
pub(super) struct Scene {
    width: u32,
    height: u32,
    pub(super) palette: Palette,
    /// The table's top surface spans `table_y..table_y + table_depth`; its front is below.
    table_y: f64,
    table_depth: f64,
    pub(super) glass: Glass,
    pub(super) jug: Jug,
    /// How far right the stream drifts on its way from the spout down to the glass's bottom.
    stream_drift: f64,
    stream_width: f64,
    pub(super) pour: Pour,
    /// The largest pixel noise, in colour levels either way.
    pub(super) noise: u8,
}

impl Scene {
    /// `config` must be valid.
    pub(super) fn sample(config: &PouringConfig, rng: &mut StdRng) -> Self {
        let (width, height) = (config.width as f64, config.height as f64);
        // Sizes follow the shorter side so shapes keep their proportions in any aspect.
        let unit = width.min(height);
        let shake = 3.0 * unit / 64.0;
        let offset = (
            rng.random_range(-shake..=shake),
            rng.random_range(-shake..=shake),
        );
        let palette = Palette::sample(rng);
        let table_y = height * rng.random_range(0.8..0.88) + offset.1;
        let table_depth = unit * rng.random_range(0.06..0.12);
        let centre_x = width * rng.random_range(0.56..0.68) + offset.0;
        let glass = Glass::sample(rng, unit, centre_x, table_y + table_depth * 0.5);
        // The stream lands left of the glass's centre and drifts right as it falls.
        let narrowest = glass.bottom_half.min(glass.top_half);
        let landing = glass.centre_x - narrowest * rng.random_range(0.05..0.45);
        let stream_drift = unit * rng.random_range(0.0..0.04);
        let spout = (
            landing - stream_drift,
            glass.rim_y() - unit * rng.random_range(0.03..0.08),
        );
        let jug = Jug::sample(rng, unit, spout, &glass);
        Self {
            // Validation caps sides at MAX_IMAGE_SIDE, so they fit a u32.
            width: config.width as u32,
            height: config.height as u32,
            palette,
            table_y,
            table_depth,
            glass,
            jug,
            stream_drift,
            stream_width: (unit * rng.random_range(0.025..0.04)).max(1.0),
            pour: Pour::sample(rng, config.frames),
            noise: rng.random_range(1..=4),
        }
    }

    /// The picture at `frame`, before pixel noise.
    pub(super) fn draw(&self, frame: usize) -> RgbImage {
        let moment = self.pour.at(frame);
        let palette = &self.palette;
        let mut image = RgbImage::from_pixel(self.width, self.height, palette.wall);
        let (width, height) = (f64::from(self.width), f64::from(self.height));
        let table_front = self.table_y + self.table_depth;
        raster::fill_rect(
            &mut image,
            (0.0, self.table_y),
            (width, table_front),
            palette.table_top,
        );
        raster::fill_rect(
            &mut image,
            (0.0, table_front),
            (width, height),
            palette.table_front,
        );
        self.glass.draw_inside(&mut image, palette, moment.level);
        if moment.pouring {
            self.draw_stream(&mut image, moment);
        }
        self.glass.draw_walls(&mut image, palette);
        self.jug.draw(&mut image, palette, moment);
        image
    }

    /// The liquid falling from the spout: it leaves the spout sideways, so its drift grows with
    /// the square root of the drop. It is drawn down to the glass's bottom (below the surface it
    /// merges with the liquid), so its pixels are the same on every pouring frame and the liquid
    /// seen in the glass only grows as the surface rises.
    fn draw_stream(&self, image: &mut RgbImage, moment: Moment) {
        let tip = self.jug.spout_at(moment);
        let drop = self.glass.bottom_y - tip.1;
        let at = |share: f64| -> Point {
            (
                tip.0 + self.stream_drift * share.sqrt(),
                tip.1 + share * drop,
            )
        };
        let width = self.stream_width;
        let colour = self.palette.liquid;
        for piece in 0..STREAM_PIECES {
            let (from, to) = (
                at(piece as f64 / STREAM_PIECES as f64),
                at((piece + 1) as f64 / STREAM_PIECES as f64),
            );
            raster::thick_line(image, from, to, width, colour);
            raster::fill_circle(image, to, width / 2.0, colour);
        }
    }
}
