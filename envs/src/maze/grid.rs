//! The grid a maze lives on: cells, the four moves, which cells are free, and BFS distances.

use std::collections::VecDeque;

/// A cell of the grid: `row` counts down from the top, `col` right from the left, both from 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Cell {
    pub row: usize,
    pub col: usize,
}

impl Cell {
    pub fn new(row: usize, col: usize) -> Self {
        Self { row, col }
    }

    /// The adjacent cell in direction `mv` on a `size` x `size` grid; `None` past the edge.
    pub fn moved(self, mv: Move, size: usize) -> Option<Cell> {
        let Cell { row, col } = self;
        let (row, col) = match mv {
            Move::Up => (row.checked_sub(1)?, col),
            Move::Down => (row + 1, col),
            Move::Left => (row, col.checked_sub(1)?),
            Move::Right => (row, col + 1),
        };
        (row < size && col < size).then_some(Cell { row, col })
    }

    /// Steps between two cells when nothing is in the way: A*'s heuristic.
    pub fn manhattan_distance(self, other: Cell) -> usize {
        self.row.abs_diff(other.row) + self.col.abs_diff(other.col)
    }
}

/// The four moves, numbered as the maze's actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Move {
    Up = 0,
    Down = 1,
    Left = 2,
    Right = 3,
}

impl Move {
    /// Every move, in action order.
    pub const ALL: [Move; 4] = [Move::Up, Move::Down, Move::Left, Move::Right];

    /// The action index [`crate::Env::step`] takes for this move.
    pub fn action(self) -> usize {
        self as usize
    }

    /// The move of an action index; `None` outside `0..4`.
    pub fn from_action(action: usize) -> Option<Move> {
        Move::ALL.get(action).copied()
    }

    /// The move that undoes this one.
    pub fn opposite(self) -> Move {
        match self {
            Move::Up => Move::Down,
            Move::Down => Move::Up,
            Move::Left => Move::Right,
            Move::Right => Move::Left,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Move::Up => "up",
            Move::Down => "down",
            Move::Left => "left",
            Move::Right => "right",
        }
    }
}

/// Which cells of a `size` x `size` grid are free and which are obstacles. Outside the grid
/// counts as an obstacle, so the picture's edge is the maze's outer wall.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MazeLayout {
    size: usize,
    /// Row-major, `size * size` entries.
    blocked: Vec<bool>,
}

impl MazeLayout {
    /// A grid with every cell free.
    pub(crate) fn open(size: usize) -> Self {
        Self {
            size,
            blocked: vec![false; size * size],
        }
    }

    /// A grid with every cell an obstacle, for generators that carve corridors and rooms out of
    /// solid rock (the rooms mazes).
    pub(crate) fn solid(size: usize) -> Self {
        Self {
            size,
            blocked: vec![true; size * size],
        }
    }

    /// Makes `cell` (inside the grid) free.
    pub(crate) fn carve(&mut self, cell: Cell) {
        let index = self.index(cell);
        self.blocked[index] = false;
    }

    /// Cells per side.
    pub fn size(&self) -> usize {
        self.size
    }

    /// The position of `cell` in row-major per-cell vectors such as
    /// [`MazeLayout::distances_from`]'s.
    pub fn index(&self, cell: Cell) -> usize {
        cell.row * self.size + cell.col
    }

    fn cell_at(&self, index: usize) -> Cell {
        Cell::new(index / self.size, index % self.size)
    }

    /// Inside the grid and not an obstacle.
    pub fn is_free(&self, cell: Cell) -> bool {
        cell.row < self.size && cell.col < self.size && !self.blocked[self.index(cell)]
    }

    /// The free cells in row-major order.
    pub fn free_cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.blocked.len())
            .filter(|&i| !self.blocked[i])
            .map(|i| self.cell_at(i))
    }

    pub fn free_cell_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| !b).count()
    }

    /// Where `mv` takes an agent standing on `cell`: the adjacent cell if it is free, `None` when
    /// an obstacle or the edge is in the way.
    pub fn neighbour(&self, cell: Cell, mv: Move) -> Option<Cell> {
        cell.moved(mv, self.size).filter(|&next| self.is_free(next))
    }

    /// Breadth-first distances (in moves) from `source` to every cell, row-major; `None` for
    /// obstacles and cells it cannot reach. Moves are reversible, so these are also the
    /// distances from every cell to `source`.
    pub fn distances_from(&self, source: Cell) -> Vec<Option<usize>> {
        let mut distances = vec![None; self.blocked.len()];
        if !self.is_free(source) {
            return distances;
        }
        distances[self.index(source)] = Some(0);
        let mut frontier = VecDeque::from([(source, 0)]);
        while let Some((cell, distance)) = frontier.pop_front() {
            for mv in Move::ALL {
                if let Some(next) = self.neighbour(cell, mv) {
                    let seen = &mut distances[self.index(next)];
                    if seen.is_none() {
                        *seen = Some(distance + 1);
                        frontier.push_back((next, distance + 1));
                    }
                }
            }
        }
        distances
    }

    /// Makes `cell` an obstacle if the free cells stay connected (and at least two stay free);
    /// reports whether it did. Keeping every free cell reachable from every other means any
    /// agent start and goal are connected, and every free cell has a finite distance to the goal.
    pub(crate) fn block_keeping_connected(&mut self, cell: Cell) -> bool {
        if !self.is_free(cell) || self.free_cell_count() <= 2 {
            return false;
        }
        let index = self.index(cell);
        self.blocked[index] = true;
        let connected = self.free_cells().next().is_some_and(|start| {
            let reached = self.distances_from(start).iter().flatten().count();
            reached == self.free_cell_count()
        });
        if !connected {
            self.blocked[index] = false;
        }
        connected
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moves_stop_at_the_edge_and_opposites_undo_them() {
        let corner = Cell::new(0, 0);
        assert_eq!(corner.moved(Move::Up, 3), None);
        assert_eq!(corner.moved(Move::Left, 3), None);
        assert_eq!(corner.moved(Move::Down, 3), Some(Cell::new(1, 0)));
        assert_eq!(corner.moved(Move::Right, 3), Some(Cell::new(0, 1)));
        assert_eq!(Cell::new(2, 2).moved(Move::Down, 3), None);
        assert_eq!(Cell::new(2, 2).moved(Move::Right, 3), None);
        let centre = Cell::new(1, 1);
        for mv in Move::ALL {
            let there = centre.moved(mv, 3).unwrap();
            assert_eq!(there.moved(mv.opposite(), 3), Some(centre));
            assert_eq!(Move::from_action(mv.action()), Some(mv));
        }
        assert_eq!(Move::from_action(4), None);
    }

    #[test]
    fn distances_on_an_open_grid_are_manhattan() {
        let layout = MazeLayout::open(5);
        let source = Cell::new(1, 3);
        let distances = layout.distances_from(source);
        for cell in layout.free_cells() {
            assert_eq!(
                distances[layout.index(cell)],
                Some(cell.manhattan_distance(source))
            );
        }
    }

    #[test]
    fn blocking_refuses_to_cut_the_free_cells_apart() {
        let mut layout = MazeLayout::open(3);
        // Blocking the middle column's top two cells leaves a path round the bottom...
        assert!(layout.block_keeping_connected(Cell::new(0, 1)));
        assert!(layout.block_keeping_connected(Cell::new(1, 1)));
        // ...which the last cell of the column must not close.
        assert!(!layout.block_keeping_connected(Cell::new(2, 1)));
        assert!(layout.is_free(Cell::new(2, 1)));
        let distances = layout.distances_from(Cell::new(0, 0));
        assert_eq!(distances[layout.index(Cell::new(0, 2))], Some(6));
        assert_eq!(distances[layout.index(Cell::new(0, 1))], None);
    }
}
