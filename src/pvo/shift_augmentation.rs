//! Shift augmentation for value training: the value of a picture does not change when all of
//! its content moves together, so each sampled picture is shown with its content (every pixel
//! not of the margin colour) moved to a random place where all of it still fits, the rest
//! filled with the margin colour.
//!
//! A maze drawn on a larger canvas is padded with its obstacle colour ([`MAZE_MARGIN`]), so this
//! re-places the whole maze, agent and goal included; a picture without such margins stays as
//! it is. Without it the value network memorises the demonstrated paths at their places on the
//! canvas instead of learning where the agent stands relative to the goal.

use perceptual_goals_envs::Frame;
use perceptual_goals_envs::maze::OBSTACLE_COLOR;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The colour a maze canvas is padded with.
pub const MAZE_MARGIN: [u8; 3] = OBSTACLE_COLOR.0;

/// `frame` with its content (what is not `margin`) moved to a place drawn from `seed`. The
/// margin colour is RGB; other channel counts are left as they are.
pub fn shift_content(frame: &Frame, margin: [u8; 3], seed: u64) -> Frame {
    let (height, width, channels) = (frame.height, frame.width, frame.channels);
    if channels != margin.len() {
        return frame.clone();
    }
    let pixel = |y: usize, x: usize| &frame.pixels[(y * width + x) * channels..][..channels];
    let (mut top, mut bottom, mut left, mut right) = (height, 0, width, 0);
    for y in 0..height {
        for x in 0..width {
            if pixel(y, x) != margin {
                (top, bottom) = (top.min(y), bottom.max(y));
                (left, right) = (left.min(x), right.max(x));
            }
        }
    }
    if top > bottom {
        return frame.clone();
    }
    let mut rng = StdRng::seed_from_u64(seed);
    let new_top = rng.random_range(0..=height - (bottom - top + 1));
    let new_left = rng.random_range(0..=width - (right - left + 1));
    let mut pixels = margin.repeat(height * width);
    for y in top..=bottom {
        for x in left..=right {
            let target = ((y - top + new_top) * width + (x - left + new_left)) * channels;
            pixels[target..target + channels].copy_from_slice(pixel(y, x));
        }
    }
    Frame {
        pixels,
        ..frame.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 6x6 black frame with a 2x2 patch at `(row, col)`, one pixel of it distinct.
    fn patch_at(row: usize, col: usize) -> Frame {
        let mut pixels = vec![0u8; 6 * 6 * 3];
        for (dy, dx, value) in [(0, 0, 200), (0, 1, 100), (1, 0, 100), (1, 1, 100)] {
            let i = ((row + dy) * 6 + col + dx) * 3;
            pixels[i..i + 3].copy_from_slice(&[value, value, value]);
        }
        Frame::new(6, 6, 3, pixels).unwrap()
    }

    #[test]
    fn content_moves_whole_and_stays_inside() {
        let frame = patch_at(1, 3);
        let mut places = std::collections::HashSet::new();
        for seed in 0..200 {
            let shifted = shift_content(&frame, [0, 0, 0], seed);
            let lit: Vec<usize> = (0..36).filter(|&i| shifted.pixels[i * 3] != 0).collect();
            assert_eq!(lit.len(), 4, "seed {seed}: the whole patch survives");
            let corner = lit[0];
            let (row, col) = (corner / 6, corner % 6);
            assert_eq!(
                shifted,
                patch_at(row, col),
                "seed {seed}: moved, not changed"
            );
            places.insert((row, col));
        }
        assert_eq!(
            places.len(),
            25,
            "every place a 2x2 patch fits in a 6x6 frame"
        );
    }

    #[test]
    fn frames_without_margins_and_black_frames_are_unchanged() {
        let full = Frame::new(2, 2, 3, vec![9; 12]).unwrap();
        assert_eq!(shift_content(&full, [0, 0, 0], 5), full);
        let black = Frame::new(3, 3, 3, vec![0; 27]).unwrap();
        assert_eq!(shift_content(&black, [0, 0, 0], 5), black);
    }

    #[test]
    fn a_maze_moves_within_its_obstacle_coloured_margin() {
        // A 2x2 dark maze with a blue agent, top-left on a 5x5 canvas of the margin colour.
        let mut pixels = MAZE_MARGIN.repeat(25);
        for (y, x) in [(0, 0), (0, 1), (1, 0)] {
            pixels[(y * 5 + x) * 3..][..3].copy_from_slice(&[0, 0, 0]);
        }
        pixels[(5 + 1) * 3..][..3].copy_from_slice(&[0, 0, 255]);
        let frame = Frame::new(5, 5, 3, pixels).unwrap();
        let moved: Vec<Frame> = (0..50)
            .map(|seed| shift_content(&frame, MAZE_MARGIN, seed))
            .filter(|shifted| *shifted != frame)
            .collect();
        assert!(moved.len() > 30, "{} of 50 moved", moved.len());
        for shifted in moved {
            let margin = shifted
                .pixels
                .chunks(3)
                .filter(|p| *p == MAZE_MARGIN)
                .count();
            let agent = shifted
                .pixels
                .chunks(3)
                .filter(|p| *p == [0, 0, 255])
                .count();
            assert_eq!((margin, agent), (21, 1), "the maze moved whole");
        }
    }
}
