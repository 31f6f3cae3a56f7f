//! Handshapes: a hand fingerspelling the first letter of a room's colour (American Sign
//! Language G, B and Y), drawn in a style from a seed. The dissertation took these from a
//! dataset of photographs; here they are drawn, with the variation a dataset has.

use super::hand_style::HandStyle;
use super::noise::standard_normal;
use crate::maze::MAX_IMAGE_SIDE;
use crate::raster::{Point, fill_circle, fill_convex_polygon, polyline};
use crate::rooms::RoomColour;
use image::{Rgb, RgbImage};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::f64::consts::FRAC_PI_2;

/// Hands are drawn this many times finer than the picture and averaged down, so their edges
/// are smooth at any size.
const SUPERSAMPLE: u32 = 3;
/// Points per quarter circle of a palm's rounded corner.
const CORNER_POINTS: usize = 6;

/// A picture of a hand fingerspelling `colour`'s letter, `side` x `side` RGB. The seed fixes the
/// style and the small differences of finger lengths and angles, so the same seed always gives
/// the same picture, and a seed shows the same hand and backdrop whatever the letter. Draw train,
/// validation and test samples from disjoint seeds, e.g. [`crate::maze::MazeSplit::level_seed`]'s.
///
/// Every pixel is warm (red over green over blue, strictly), which no maze colour is, so a
/// network cannot match a handshape to a maze by colour. Below about 32 pixels fingers merge.
/// Panics for a side over [`MAX_IMAGE_SIDE`], a bug of the caller.
pub fn handshape_image(colour: RoomColour, seed: u64, side: usize) -> RgbImage {
    assert!(
        side <= MAX_IMAGE_SIDE,
        "a handshape picture is at most {MAX_IMAGE_SIDE} pixels wide, asked for {side}"
    );
    let mut rng = StdRng::seed_from_u64(seed);
    let style = HandStyle::draw(&mut rng);
    let hand = Hand::of(colour, &mut rng);
    let fine = draw_fine(&hand, &style, side as u32 * SUPERSAMPLE);
    let mut picture = average_down(&fine, SUPERSAMPLE);
    finish(&mut picture, &style, &mut rng);
    picture
}

/// A shape of the hand, in hand units (the palm is about 1 wide, y down, centred on the palm).
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// A finger, a thumb, a knuckle or a forearm: the polyline through the points, `radius`
    /// thick either side, with round ends.
    Capsule(Vec<Point>, f64),
    /// A palm: a rectangle of half-sides `half` with corners rounded by `corner`.
    Palm { half: Point, corner: f64 },
}

impl Shape {
    /// The shape grown by `by` all round, for its outline.
    fn grown(&self, by: f64) -> Shape {
        match self {
            Shape::Capsule(points, radius) => Shape::Capsule(points.clone(), radius + by),
            Shape::Palm { half, corner } => Shape::Palm {
                half: (half.0 + by, half.1 + by),
                corner: corner + by,
            },
        }
    }
}

/// A letter's hand: the silhouette (outlined as one), digits lying over it (each outlined), and
/// creases drawn on top. `focus` is the middle of the hand's extent, which the picture centres.
#[derive(Debug, Clone, PartialEq)]
struct Hand {
    silhouette: Vec<Shape>,
    over: Vec<Shape>,
    creases: Vec<Vec<Point>>,
    focus: Point,
}

impl Hand {
    /// The right hand making `colour`'s letter, palm towards the viewer, with lengths and angles
    /// varied by `rng`.
    fn of(colour: RoomColour, rng: &mut StdRng) -> Self {
        match colour {
            RoomColour::Blue => letter_b(rng),
            RoomColour::Green => letter_g(rng),
            RoomColour::Yellow => letter_y(rng),
        }
    }
}

/// `value` scaled by a random factor within `share` of 1.
fn vary(rng: &mut StdRng, value: f64, share: f64) -> f64 {
    value * rng.random_range(1.0 - share..1.0 + share)
}

/// The point `length` from `from` in the direction `angle` from straight up (clockwise).
fn towards(from: Point, angle: f64, length: f64) -> Point {
    (from.0 + length * angle.sin(), from.1 - length * angle.cos())
}

/// B: a flat hand, the four fingers straight up and together, the thumb folded across the palm.
fn letter_b(rng: &mut StdRng) -> Hand {
    let radius = vary(rng, 0.118, 0.12);
    let spread = rng.random_range(0.0..0.07);
    let tilt = rng.random_range(-0.08..0.08);
    let mut silhouette = vec![
        Shape::Palm {
            half: (0.5, 0.56),
            corner: 0.2,
        },
        Shape::Capsule(vec![(0.0, 0.4), (0.0, 3.0)], 0.38),
    ];
    let mut tips = Vec::new();
    for (i, length) in [0.95, 1.05, 0.98, 0.78].into_iter().enumerate() {
        let base = (-0.36 + 0.24 * i as f64, -0.4);
        let angle = tilt + spread * (i as f64 - 1.5);
        let tip = towards(base, angle, vary(rng, length, 0.08));
        silhouette.push(Shape::Capsule(vec![base, tip], radius));
        tips.push((base, tip));
    }
    // A crease between each pair of fingers, up to the shorter one's tip.
    let creases = tips
        .windows(2)
        .map(|pair| {
            let [(base_a, tip_a), (base_b, tip_b)] = [pair[0], pair[1]];
            let bottom = ((base_a.0 + base_b.0) / 2.0, -0.45);
            let top_y = tip_a.1.max(tip_b.1) + radius;
            let top = ((tip_a.0 + tip_b.0) / 2.0, top_y);
            vec![bottom, top]
        })
        .collect();
    let thumb_tip = (vary(rng, 0.16, 0.3), rng.random_range(-0.08..0.04));
    let over = vec![Shape::Capsule(
        vec![(-0.5, 0.32), (-0.22, 0.08), thumb_tip],
        vary(rng, 0.125, 0.1),
    )];
    Hand {
        silhouette,
        over,
        creases,
        focus: (0.0, -0.45),
    }
}

/// G: the index finger pointing sideways with the thumb parallel above it, the other fingers
/// curled into the fist.
fn letter_g(rng: &mut StdRng) -> Hand {
    let point = -FRAC_PI_2 + rng.random_range(-0.12..0.12);
    let index_base = (-0.2, -0.26);
    let index = towards(index_base, point, vary(rng, 1.15, 0.08));
    let thumb_base = (-0.05, -0.6);
    let thumb = towards(
        thumb_base,
        point + rng.random_range(-0.06..0.04),
        vary(rng, 0.8, 0.1),
    );
    let mut silhouette = vec![
        Shape::Palm {
            half: (0.44, 0.48),
            corner: 0.24,
        },
        Shape::Capsule(vec![(0.05, 0.35), (0.1, 3.0)], 0.34),
        Shape::Capsule(vec![index_base, index], vary(rng, 0.115, 0.1)),
        Shape::Capsule(vec![thumb_base, thumb], vary(rng, 0.11, 0.1)),
    ];
    // The curled fingers' knuckles bulge from the fist's side, a crease under each.
    let mut creases = Vec::new();
    for y in [-0.02, 0.19, 0.39] {
        silhouette.push(Shape::Capsule(vec![(-0.42, y)], 0.12));
        creases.push(vec![(-0.52, y + 0.11), (-0.18, y + 0.1)]);
    }
    Hand {
        silhouette,
        over: Vec::new(),
        creases,
        focus: (-0.48, -0.12),
    }
}

/// Y: the thumb and the little finger spread out, the three middle fingers curled down.
fn letter_y(rng: &mut StdRng) -> Hand {
    let pinky_base = (0.33, -0.36);
    let pinky = towards(pinky_base, vary(rng, 0.45, 0.3), vary(rng, 0.8, 0.1));
    let thumb_base = (-0.38, 0.0);
    let thumb = towards(
        thumb_base,
        -FRAC_PI_2 + vary(rng, 0.55, 0.35),
        vary(rng, 0.82, 0.1),
    );
    let mut silhouette = vec![
        Shape::Palm {
            half: (0.47, 0.5),
            corner: 0.24,
        },
        Shape::Capsule(vec![(0.0, 0.35), (0.0, 3.0)], 0.36),
        Shape::Capsule(vec![pinky_base, pinky], vary(rng, 0.1, 0.1)),
        Shape::Capsule(vec![thumb_base, thumb], vary(rng, 0.125, 0.1)),
    ];
    // The curled fingers' knuckles along the fist's top, creases between them.
    let mut creases = Vec::new();
    for x in [-0.3, -0.06, 0.18] {
        silhouette.push(Shape::Capsule(vec![(x, -0.5)], 0.13));
        creases.push(vec![(x + 0.12, -0.58), (x + 0.12, -0.32)]);
    }
    Hand {
        silhouette,
        over: Vec::new(),
        creases,
        focus: (-0.2, -0.27),
    }
}

/// Where hand units land in a picture: turned, mirrored for a left hand, scaled to the palm's
/// share of the side and framed around the hand's focus.
struct Placement {
    centre: Point,
    scale: f64,
    turn: (f64, f64),
    mirror: f64,
    focus: Point,
}

impl Placement {
    fn new(style: &HandStyle, hand: &Hand, side: f64) -> Self {
        Self {
            centre: ((0.5 + style.shift.0) * side, (0.5 + style.shift.1) * side),
            scale: style.palm_share * side,
            turn: style.turn.sin_cos(),
            mirror: if style.left { -1.0 } else { 1.0 },
            focus: hand.focus,
        }
    }

    fn point(&self, (x, y): Point) -> Point {
        let (x, y) = (self.mirror * (x - self.focus.0), y - self.focus.1);
        let (sin, cos) = self.turn;
        let (x, y) = (x * cos - y * sin, x * sin + y * cos);
        (
            self.centre.0 + self.scale * x,
            self.centre.1 + self.scale * y,
        )
    }

    fn draw(&self, image: &mut RgbImage, shape: &Shape, colour: Rgb<u8>) {
        match shape {
            Shape::Capsule(points, radius) => {
                let points: Vec<Point> = points.iter().map(|&p| self.point(p)).collect();
                let radius = radius * self.scale;
                polyline(image, &points, 2.0 * radius, colour);
                for end in [points[0], points[points.len() - 1]] {
                    fill_circle(image, end, radius, colour);
                }
            }
            Shape::Palm { half, corner } => {
                let outline = rounded_rect(*half, *corner);
                let vertices: Vec<Point> = outline.into_iter().map(|p| self.point(p)).collect();
                fill_convex_polygon(image, &vertices, colour);
            }
        }
    }
}

/// The vertices of a rectangle centred on the origin with half-sides `half` and corners rounded
/// by `corner`, in order round it.
fn rounded_rect(half: Point, corner: f64) -> Vec<Point> {
    let corner = corner.min(half.0).min(half.1);
    let centres = [
        (half.0 - corner, half.1 - corner),
        (-(half.0 - corner), half.1 - corner),
        (-(half.0 - corner), -(half.1 - corner)),
        (half.0 - corner, -(half.1 - corner)),
    ];
    centres
        .iter()
        .enumerate()
        .flat_map(|(quarter, &(cx, cy))| {
            (0..=CORNER_POINTS).map(move |k| {
                let angle = (quarter as f64 + k as f64 / CORNER_POINTS as f64) * FRAC_PI_2;
                (cx + corner * angle.cos(), cy + corner * angle.sin())
            })
        })
        .collect()
}

/// The hand on its backdrop at `side` pixels: the silhouette's outline, then its fill (so the
/// outline shows only round the hand), then each overlying digit outlined and filled, then the
/// creases.
fn draw_fine(hand: &Hand, style: &HandStyle, side: u32) -> RgbImage {
    let extent = f64::from(side);
    let mut image = RgbImage::from_fn(side, side, |x, y| {
        let (u, v) = ((f64::from(x) + 0.5) / extent, (f64::from(y) + 0.5) / extent);
        style.backdrop.colour_at(u, v)
    });
    let place = Placement::new(style, hand, extent);
    for shape in &hand.silhouette {
        place.draw(&mut image, &shape.grown(style.outline_width), style.outline);
    }
    for shape in &hand.silhouette {
        place.draw(&mut image, shape, style.skin);
    }
    for shape in &hand.over {
        place.draw(&mut image, &shape.grown(style.outline_width), style.outline);
        place.draw(&mut image, shape, style.shaded_skin);
    }
    for crease in &hand.creases {
        let shape = Shape::Capsule(crease.clone(), style.crease_width / 2.0);
        place.draw(&mut image, &shape, style.crease);
    }
    image
}

/// Each `factor` x `factor` block of `fine` averaged into one pixel.
fn average_down(fine: &RgbImage, factor: u32) -> RgbImage {
    let side = fine.width() / factor;
    let count = f64::from(factor * factor);
    RgbImage::from_fn(side, side, |x, y| {
        let mut sum = [0.0; 3];
        for dy in 0..factor {
            for dx in 0..factor {
                let pixel = fine.get_pixel(x * factor + dx, y * factor + dy);
                for (total, &channel) in sum.iter_mut().zip(&pixel.0) {
                    *total += f64::from(channel);
                }
            }
        }
        Rgb(sum.map(|total| (total / count).round() as u8))
    })
}

/// The light falling across the picture and the sensor's noise, then every pixel made strictly
/// warm (red over green over blue), which the drawing already nearly is.
fn finish(picture: &mut RgbImage, style: &HandStyle, rng: &mut StdRng) {
    let side = f64::from(picture.width());
    let (sin, cos) = style.light_angle.sin_cos();
    for (x, y, pixel) in picture.enumerate_pixels_mut() {
        let (u, v) = (f64::from(x) / side - 0.5, f64::from(y) / side - 0.5);
        let light = 1.0 + style.light * (u * cos + v * sin);
        let noise = style.noise * standard_normal(rng);
        let [r, g, b] = pixel
            .0
            .map(|c| (f64::from(c) * light + noise).round().clamp(0.0, 255.0) as u8);
        let b = b.min(253);
        let g = g.clamp(b + 1, 254);
        *pixel = Rgb([r.max(g + 1), g, b]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounded_rects_keep_their_extent() {
        let vertices = rounded_rect((0.5, 0.25), 0.1);
        assert_eq!(vertices.len(), 4 * (CORNER_POINTS + 1));
        let max_x = vertices.iter().map(|v| v.0).fold(f64::MIN, f64::max);
        let min_y = vertices.iter().map(|v| v.1).fold(f64::MAX, f64::min);
        assert!((max_x - 0.5).abs() < 1e-12 && (min_y + 0.25).abs() < 1e-12);
    }

    #[test]
    fn averaging_down_keeps_flat_colours() {
        let fine = RgbImage::from_pixel(6, 6, Rgb([90, 60, 30]));
        let coarse = average_down(&fine, 3);
        assert_eq!(coarse.dimensions(), (2, 2));
        assert!(coarse.pixels().all(|&p| p == Rgb([90, 60, 30])));
    }
}
