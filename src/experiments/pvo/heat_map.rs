//! Fig. 20's picture: a maze whose every free cell is coloured by its learned value, brighter
//! for larger, obstacles black and the goal outlined in green.

use crate::pvo::ValueMap;
use image::{Rgb, RgbImage};

/// The heat map of `map`, the goal's cell outlined.
pub fn heat_map(map: &ValueMap) -> RgbImage {
    let goal = map.goal;
    crate::figures::heat_map::heat_map(
        map.size,
        &map.values,
        &|row, col| (row, col) == (goal.row, goal.col),
        Rgb([0, 255, 0]),
    )
}
