//! One generated rooms maze: its walls, its rooms, and what cells belong to which room.

use super::config::validate_size;
use super::{Room, RoomColour, generation};
use crate::EnvError;
use crate::maze::{Cell, MazeLayout};

/// A maze of corridors with one to three coloured rooms, every free cell reachable from every
/// other. Generated from a level seed, the same seed always giving the same maze.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RoomsMaze {
    layout: MazeLayout,
    rooms: Vec<Room>,
}

impl RoomsMaze {
    /// The maze of `level_seed` with exactly the rooms of `colours` (one to three distinct
    /// colours), so experiments can ask for the goal's room; its walls are those of every maze
    /// of the seed with as many rooms. Pass [`crate::maze::MazeSplit::level_seed`] seeds to keep
    /// train and test mazes apart. An error for a bad size or colour list.
    pub fn generate(
        size: usize,
        level_seed: u64,
        colours: &[RoomColour],
    ) -> Result<Self, EnvError> {
        validate_size("rooms maze", size)?;
        validate_colours(colours)?;
        let (layout, rooms) = generation::generate(size, level_seed, colours);
        Ok(Self { layout, rooms })
    }

    /// The maze of `level_seed` with the rooms the seed draws (see [`super::Rooms`]'s reset).
    pub(super) fn of_level(size: usize, level_seed: u64, goal: Option<RoomColour>) -> Self {
        let colours = generation::draw_colours(level_seed, goal);
        let (layout, rooms) = generation::generate(size, level_seed, &colours);
        Self { layout, rooms }
    }

    /// Which cells are free; walls are obstacles.
    pub fn layout(&self) -> &MazeLayout {
        &self.layout
    }

    /// Cells per side, the outer wall included.
    pub fn size(&self) -> usize {
        self.layout.size()
    }

    /// The rooms, in the order their colours were given or drawn.
    pub fn rooms(&self) -> &[Room] {
        &self.rooms
    }

    /// The room of `colour`, if the maze has one.
    pub fn room(&self, colour: RoomColour) -> Option<&Room> {
        self.rooms.iter().find(|room| room.colour == colour)
    }

    pub fn has_room(&self, colour: RoomColour) -> bool {
        self.room(colour).is_some()
    }

    /// The colours of the maze's rooms, in [`RoomColour::ALL`]'s order.
    pub fn rooms_present(&self) -> Vec<RoomColour> {
        RoomColour::ALL
            .into_iter()
            .filter(|&colour| self.has_room(colour))
            .collect()
    }

    /// The colour of the room `cell` is in; `None` in a corridor, a doorway or a wall.
    pub fn room_of(&self, cell: Cell) -> Option<RoomColour> {
        self.rooms
            .iter()
            .find(|room| room.contains(cell))
            .map(|room| room.colour)
    }

    /// The free cells (corridors, doorways, rooms) in row-major order: where an agent can be.
    pub fn free_cells(&self) -> impl Iterator<Item = Cell> + '_ {
        self.layout.free_cells()
    }

    /// Where evaluation episodes start for `goal` (section 5.5.1 starts the agent in a room that
    /// is not the goal's): the centre of the first room in [`RoomColour::ALL`]'s order that is
    /// not the goal's; in a maze whose only room is the goal's, the free cell farthest from the
    /// room's centre (the first in row-major order among the farthest).
    pub fn evaluation_start(&self, goal: RoomColour) -> Cell {
        if let Some(room) = RoomColour::ALL
            .into_iter()
            .filter(|&colour| colour != goal)
            .find_map(|colour| self.room(colour))
        {
            return room.centre();
        }
        let centre = self.rooms[0].centre();
        let distances = self.layout.distances_from(centre);
        let farthest = self
            .free_cells()
            .map(|cell| distances[self.layout.index(cell)])
            .max()
            .flatten();
        self.free_cells()
            .find(|&cell| distances[self.layout.index(cell)] == farthest)
            .expect("the farthest distance is some free cell's")
    }
}

/// An error unless `colours` are one to three distinct colours.
fn validate_colours(colours: &[RoomColour]) -> Result<(), EnvError> {
    let distinct = colours
        .iter()
        .enumerate()
        .all(|(i, colour)| !colours[..i].contains(colour));
    if colours.is_empty() || !distinct {
        return Err(EnvError::InvalidConfig {
            what: "room colours",
            reason: format!("a maze needs one to three distinct room colours, got {colours:?}"),
        });
    }
    Ok(())
}
