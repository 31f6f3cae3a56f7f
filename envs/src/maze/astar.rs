//! A* search over the grid, the expert's planner.

use super::{Cell, Maze, MazeLayout, Move};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The moves of a shortest path from `from` to `to` (empty when they are the same cell), found
/// by A* with the Manhattan heuristic; `None` when either cell is not free or `to` cannot be
/// reached. The heuristic never overestimates and is consistent on a 4-connected grid, so the
/// first time the goal leaves the queue its path is optimal.
pub fn shortest_path(layout: &MazeLayout, from: Cell, to: Cell) -> Option<Vec<Move>> {
    if !layout.is_free(from) || !layout.is_free(to) {
        return None;
    }
    let cells = layout.size() * layout.size();
    let mut cost = vec![usize::MAX; cells];
    // The move that reached each cell on its cheapest known path.
    let mut arrived_by: Vec<Option<Move>> = vec![None; cells];
    // Lowest f = g + h first; among equal f, the one nearer the goal (lower h), then by index,
    // so ties break the same way on every run.
    let mut queue = BinaryHeap::new();
    cost[layout.index(from)] = 0;
    queue.push(Reverse((
        from.manhattan_distance(to),
        from.manhattan_distance(to),
        from,
    )));
    while let Some(Reverse((estimate, remaining, cell))) = queue.pop() {
        if cell == to {
            return Some(walk_back(layout, &arrived_by, from, to));
        }
        let here = cost[layout.index(cell)];
        // A stale entry: the cell was queued again later with a cheaper path.
        if estimate - remaining > here {
            continue;
        }
        for mv in Move::ALL {
            let Some(next) = layout.neighbour(cell, mv) else {
                continue;
            };
            let index = layout.index(next);
            if here + 1 < cost[index] {
                cost[index] = here + 1;
                arrived_by[index] = Some(mv);
                let h = next.manhattan_distance(to);
                queue.push(Reverse((here + 1 + h, h, next)));
            }
        }
    }
    None
}

/// The moves from `from` to `to`, read backwards from the move that reached each cell.
fn walk_back(layout: &MazeLayout, arrived_by: &[Option<Move>], from: Cell, to: Cell) -> Vec<Move> {
    let mut moves = Vec::new();
    let mut cell = to;
    while cell != from {
        let mv = arrived_by[layout.index(cell)].expect("every cell on the path was reached");
        moves.push(mv);
        cell = cell
            .moved(mv.opposite(), layout.size())
            .expect("a move's opposite stays on the grid");
    }
    moves.reverse();
    moves
}

/// The first move of a shortest path from the agent to the goal; `None` once on the goal.
pub fn optimal_move(maze: &Maze) -> Option<Move> {
    shortest_path(maze.layout(), maze.agent(), maze.goal())?
        .first()
        .copied()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Env;
    use crate::maze::{MazeConfig, MazeFamily};

    #[test]
    fn a_star_paths_are_as_short_as_bfs_and_lead_to_the_goal() {
        for size in [4, 7, 13, 20, 25] {
            let mut maze = Maze::new(MazeConfig {
                size,
                family: MazeFamily::Obstacles,
                ..MazeConfig::default()
            })
            .unwrap();
            for seed in 0..20 {
                maze.reset(seed);
                let layout = maze.layout();
                let distances = maze.shortest_path_lengths_to_goal();
                // From every free cell, not only the start.
                for from in layout.free_cells() {
                    let path = shortest_path(layout, from, maze.goal()).unwrap();
                    assert_eq!(Some(path.len()), distances[layout.index(from)]);
                    let end = path
                        .iter()
                        .try_fold(from, |cell, &mv| layout.neighbour(cell, mv));
                    assert_eq!(end, Some(maze.goal()), "size {size} seed {seed}");
                }
            }
        }
    }

    #[test]
    fn following_the_optimal_move_reaches_the_goal_in_the_shortest_distance() {
        let mut maze = Maze::new(MazeConfig {
            size: 15,
            family: MazeFamily::Obstacles,
            ..MazeConfig::default()
        })
        .unwrap();
        for seed in 0..50 {
            maze.reset(seed);
            let distance =
                maze.shortest_path_lengths_to_goal()[maze.layout().index(maze.agent())].unwrap();
            let mut steps = 0;
            while let Some(mv) = optimal_move(&maze) {
                let step = maze.step(mv.action());
                steps += 1;
                assert_eq!(step.terminated, steps == distance, "seed {seed}");
            }
            assert_eq!(steps, distance);
            assert_eq!(maze.agent(), maze.goal());
        }
    }

    #[test]
    fn paths_go_round_obstacles_and_never_into_them_or_off_the_grid() {
        let mut layout = MazeLayout::open(2);
        assert_eq!(
            shortest_path(&layout, Cell::new(1, 1), Cell::new(1, 1)),
            Some(vec![])
        );
        assert!(layout.block_keeping_connected(Cell::new(0, 1)));
        assert_eq!(
            shortest_path(&layout, Cell::new(0, 0), Cell::new(1, 1)),
            Some(vec![Move::Down, Move::Right])
        );
        assert_eq!(
            shortest_path(&layout, Cell::new(0, 0), Cell::new(0, 1)),
            None
        );
        assert_eq!(
            shortest_path(&layout, Cell::new(0, 0), Cell::new(2, 0)),
            None
        );
    }
}
