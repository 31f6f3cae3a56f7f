//! A room: a coloured rectangle of free cells, walled but for its doorways.

use super::RoomColour;
use crate::maze::Cell;

/// A room of a [`super::RoomsMaze`]: rows `top..top + height` and columns
/// `left..left + width`. Its doorways are outside it, in its surrounding wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Room {
    pub colour: RoomColour,
    pub top: usize,
    pub left: usize,
    pub height: usize,
    pub width: usize,
}

impl Room {
    pub fn contains(&self, cell: Cell) -> bool {
        (self.top..self.top + self.height).contains(&cell.row)
            && (self.left..self.left + self.width).contains(&cell.col)
    }

    /// The middle cell (sides are odd, so there is one).
    pub fn centre(&self) -> Cell {
        Cell::new(self.top + self.height / 2, self.left + self.width / 2)
    }

    /// Every cell of the room, row-major.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (self.top..self.top + self.height)
            .flat_map(|row| (self.left..self.left + self.width).map(move |col| Cell::new(row, col)))
    }

    /// At least one corridor lies between the two rooms, above, below or beside: their cells
    /// are three or more rows or columns apart (wall, corridor, wall).
    pub(super) fn apart_from(&self, other: &Room) -> bool {
        let gap =
            |start: usize, length: usize, other_start: usize| other_start >= start + length + 3;
        gap(self.top, self.height, other.top)
            || gap(other.top, other.height, self.top)
            || gap(self.left, self.width, other.left)
            || gap(other.left, other.width, self.left)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn room(top: usize, left: usize) -> Room {
        Room {
            colour: RoomColour::Green,
            top,
            left,
            height: 3,
            width: 5,
        }
    }

    #[test]
    fn cells_centre_and_contains_agree() {
        let room = room(1, 3);
        let cells: Vec<Cell> = room.cells().collect();
        assert_eq!(cells.len(), 15);
        assert!(cells.iter().all(|&c| room.contains(c)));
        assert_eq!(room.centre(), Cell::new(2, 5));
        assert!(!room.contains(Cell::new(4, 3)));
        assert!(!room.contains(Cell::new(1, 8)));
    }

    #[test]
    fn rooms_are_apart_only_with_a_corridor_between() {
        let a = room(1, 1);
        // Rows 1..=3; a room from row 7 leaves wall 4, corridor 5, wall 6 between.
        assert!(a.apart_from(&room(7, 1)) && room(7, 1).apart_from(&a));
        assert!(!a.apart_from(&room(5, 1)));
        // Columns 1..=5; from column 9 on there is a corridor between.
        assert!(a.apart_from(&room(1, 9)));
        assert!(!a.apart_from(&room(3, 7)));
    }
}
