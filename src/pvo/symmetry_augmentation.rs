//! Symmetry augmentation for value training on mazes: a maze's moves are the same in every
//! direction, so mirroring or transposing the whole picture (agent, goal and obstacles
//! together) keeps every shortest-path distance, and with it the value. Each sampled picture is
//! shown under one of the square's eight symmetries. Not for videos: gravity is not symmetric.

use perceptual_goals_envs::Frame;

/// The square's symmetries: the three bits of `symmetry` transpose, flip the rows and flip the
/// columns, in that order, so `0..8` covers all eight.
pub const SYMMETRIES: u8 = 8;

/// `frame` under symmetry `symmetry % 8`. A frame that is not square is never transposed (its
/// shape would change), so it has only the four flips.
pub fn apply_symmetry(frame: &Frame, symmetry: u8) -> Frame {
    let (height, width, channels) = (frame.height, frame.width, frame.channels);
    let transpose = symmetry & 1 != 0 && height == width;
    let (flip_rows, flip_cols) = (symmetry & 2 != 0, symmetry & 4 != 0);
    let mut pixels = Vec::with_capacity(frame.pixels.len());
    for y in 0..height {
        for x in 0..width {
            let (y, x) = (
                if flip_rows { height - 1 - y } else { y },
                if flip_cols { width - 1 - x } else { x },
            );
            let (y, x) = if transpose { (x, y) } else { (y, x) };
            pixels.extend_from_slice(&frame.pixels[(y * width + x) * channels..][..channels]);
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
    use std::collections::HashSet;

    /// A `side`x`side` one-channel frame whose pixel at (y, x) is `y * side + x`.
    fn numbered(height: usize, width: usize) -> Frame {
        let pixels = (0..height * width).map(|i| i as u8).collect();
        Frame::new(height, width, 1, pixels).unwrap()
    }

    #[test]
    fn the_eight_symmetries_of_a_square_are_distinct_and_keep_its_pixels() {
        let frame = numbered(4, 4);
        let images: HashSet<Vec<u8>> = (0..SYMMETRIES)
            .map(|s| apply_symmetry(&frame, s).pixels)
            .collect();
        assert_eq!(images.len(), 8);
        for image in &images {
            let mut sorted = image.clone();
            sorted.sort();
            assert_eq!(sorted, frame.pixels, "a symmetry only moves pixels");
        }
        assert_eq!(apply_symmetry(&frame, 0), frame);
    }

    #[test]
    fn transposing_swaps_rows_and_columns_and_keeps_neighbours_adjacent() {
        let frame = numbered(3, 3);
        let t = apply_symmetry(&frame, 1);
        assert_eq!(t.pixels, vec![0, 3, 6, 1, 4, 7, 2, 5, 8]);
        // Flipping rows: the first row becomes the last.
        let f = apply_symmetry(&frame, 2);
        assert_eq!(f.pixels, vec![6, 7, 8, 3, 4, 5, 0, 1, 2]);
    }

    #[test]
    fn a_frame_that_is_not_square_keeps_its_shape() {
        let frame = numbered(2, 3);
        let images: HashSet<Vec<u8>> = (0..SYMMETRIES)
            .map(|s| {
                let out = apply_symmetry(&frame, s);
                assert_eq!((out.height, out.width), (2, 3));
                out.pixels
            })
            .collect();
        assert_eq!(images.len(), 4, "only the four flips apply");
    }

    #[test]
    fn channels_move_together() {
        let frame = Frame::new(1, 2, 3, vec![1, 2, 3, 4, 5, 6]).unwrap();
        assert_eq!(apply_symmetry(&frame, 4).pixels, vec![4, 5, 6, 1, 2, 3]);
    }
}
