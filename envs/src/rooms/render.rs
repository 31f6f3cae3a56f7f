//! Rooms mazes as pictures: the whole maze seen from above, one square per cell.

use super::{RoomColour, RoomsMaze};
use crate::maze::Cell;
use image::{Rgb, RgbImage};

/// Walls, dark and faintly blue.
pub const WALL_COLOUR: Rgb<u8> = Rgb([44, 48, 58]);
/// Corridor and doorway floors, light and faintly blue.
pub const FLOOR_COLOUR: Rgb<u8> = Rgb([212, 218, 224]);
/// The agent, red: no room's colour.
pub const AGENT_COLOUR: Rgb<u8> = Rgb([226, 34, 34]);
/// Every colour a maze picture has: wall, floor, agent and the rooms' tints. None is grey
/// (a spectrogram's) or warm with red over green over blue (a handshape picture's).
pub const MAZE_COLOURS: [Rgb<u8>; 6] = [
    WALL_COLOUR,
    FLOOR_COLOUR,
    AGENT_COLOUR,
    RoomColour::Green.tint(),
    RoomColour::Blue.tint(),
    RoomColour::Yellow.tint(),
];

impl RoomsMaze {
    /// The maze with the agent on `agent`, `cell_pixels` per cell side: walls dark, corridors
    /// light, rooms in their colour, the agent's cell red. Any cell can hold the agent, so a
    /// reward can be mapped over every position.
    pub fn render(&self, agent: Cell, cell_pixels: usize) -> RgbImage {
        let side = (self.size() * cell_pixels) as u32;
        RgbImage::from_fn(side, side, |x, y| {
            let cell = Cell::new(y as usize / cell_pixels, x as usize / cell_pixels);
            if cell == agent {
                AGENT_COLOUR
            } else if let Some(colour) = self.room_of(cell) {
                colour.tint()
            } else if self.layout().is_free(cell) {
                FLOOR_COLOUR
            } else {
                WALL_COLOUR
            }
        })
    }

    /// The intra-domain goal for `goal`: the maze with the agent at the centre of the goal's
    /// room; `None` when the maze has no such room.
    pub fn goal_image(&self, goal: RoomColour, cell_pixels: usize) -> Option<RgbImage> {
        let room = self.room(goal)?;
        Some(self.render(room.centre(), cell_pixels))
    }
}
