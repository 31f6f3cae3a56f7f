//! Procedural rooms mazes: rooms placed apart on the corridor lattice, joined by a random
//! spanning tree of corridors with a few loops, so every free cell reaches every other.
//!
//! Corridor cells ("nodes") sit where row and column are both odd; the cells between two
//! neighbouring nodes are walls until a corridor opens them. Rooms are odd-sided rectangles that
//! start on a node, so their edges line up with the lattice and a doorway is one opened wall.

use super::{Room, RoomColour};
use crate::maze::{Cell, MazeLayout};
use rand::rngs::StdRng;
use rand::seq::{IndexedRandom, SliceRandom};
use rand::{RngExt, SeedableRng};

/// Layouts tried with rooms of random sides before trying only the smallest rooms, which fit
/// far more often.
const SIZED_ATTEMPTS: usize = 20;
/// The smallest room side: a 3x3 room has a centre and a ring around it.
const MIN_ROOM_SIDE: usize = 3;
/// The share of corridor walls left closed by the spanning tree that are opened anyway, in
/// percent: loops give more than one way round, so the maze is not a tree of dead ends.
const LOOP_PERCENT: f64 = 10.0;
/// The random stream a level's room colours are drawn from, apart from its walls' stream.
const COLOUR_STREAM: u64 = 0x243f_6a88_85a3_08d3;

/// The walls and rooms of the level of `level_seed`, one room per colour in `colours`' order.
/// The walls depend only on the size, the seed and the number of rooms, so mazes that differ
/// only in their rooms' colours have the same walls.
pub(super) fn generate(
    size: usize,
    level_seed: u64,
    colours: &[RoomColour],
) -> (MazeLayout, Vec<Room>) {
    let mut rng = StdRng::seed_from_u64(level_seed);
    let rooms = place_rooms(size, colours, &mut rng);
    let layout = carve(size, &rooms, &mut rng);
    (layout, rooms)
}

/// The room colours of the level of `level_seed`: one to three distinct colours, each count
/// equally likely. With a `goal`, a level without it has one of its colours swapped for it, so
/// its room count (and so its walls) is the same as without.
pub(super) fn draw_colours(level_seed: u64, goal: Option<RoomColour>) -> Vec<RoomColour> {
    let mut rng = StdRng::seed_from_u64(level_seed ^ COLOUR_STREAM);
    let count = rng.random_range(1..=RoomColour::ALL.len());
    let mut colours = RoomColour::ALL.to_vec();
    colours.shuffle(&mut rng);
    colours.truncate(count);
    if let Some(goal) = goal
        && !colours.contains(&goal)
    {
        let swapped = rng.random_range(0..count);
        colours[swapped] = goal;
    }
    colours
}

/// Rooms that lie inside the outer wall with a corridor between any two. Each room goes at a
/// uniformly drawn place among those left; a layout that runs out of places is drawn again
/// from the start. [`super::MIN_ROOMS_SIZE`] leaves room for three of the smallest rooms in
/// three corners, so every attempt can succeed and drawing ends.
fn place_rooms(size: usize, colours: &[RoomColour], rng: &mut StdRng) -> Vec<Room> {
    (0..)
        .find_map(|attempt| try_placing_rooms(size, colours, attempt < SIZED_ATTEMPTS, rng))
        .expect("the attempts never end")
}

/// One attempt of [`place_rooms`]: rooms of random odd sides when `sized`, else the smallest;
/// `None` when a room finds no place left.
fn try_placing_rooms(
    size: usize,
    colours: &[RoomColour],
    sized: bool,
    rng: &mut StdRng,
) -> Option<Vec<Room>> {
    let max_side = largest_room_side(size);
    let mut rooms: Vec<Room> = Vec::with_capacity(colours.len());
    for &colour in colours {
        let mut side = || {
            if sized {
                2 * rng.random_range(MIN_ROOM_SIDE / 2..=max_side / 2) + 1
            } else {
                MIN_ROOM_SIDE
            }
        };
        let (height, width) = (side(), side());
        // Tops and lefts are odd and keep the room off the outer wall.
        let places: Vec<Room> = (1..size - height)
            .step_by(2)
            .flat_map(|top| {
                (1..size - width).step_by(2).map(move |left| Room {
                    colour,
                    top,
                    left,
                    height,
                    width,
                })
            })
            .filter(|room| rooms.iter().all(|placed| placed.apart_from(room)))
            .collect();
        rooms.push(*places.choose(rng)?);
    }
    Some(rooms)
}

/// The largest odd room side for a maze of `size`: rooms up to about a quarter of the inside, so
/// there is maze around them.
fn largest_room_side(size: usize) -> usize {
    let side = (size - 1) / 2 - 1;
    (side - (side + 1) % 2).max(MIN_ROOM_SIDE)
}

/// The maze's free cells: the rooms, every node, and the walls a random spanning tree (Kruskal's
/// algorithm over the nodes, each room counting as one node) opens, plus a few loops away from
/// the rooms. The tree touches every node and every room, so all free cells are connected, and
/// each room's doorways are the tree's edges into it.
fn carve(size: usize, rooms: &[Room], rng: &mut StdRng) -> MazeLayout {
    let mut layout = MazeLayout::solid(size);
    for room in rooms {
        room.cells().for_each(|cell| layout.carve(cell));
    }
    let nodes = (size - 1) / 2;
    let node_cell = |i: usize| Cell::new(2 * (i / nodes) + 1, 2 * (i % nodes) + 1);
    let mut sets = DisjointSets::new(nodes * nodes);
    for i in 0..nodes * nodes {
        layout.carve(node_cell(i));
        // Join each room's nodes into one set, so the tree enters a room and does not wander in it.
        if let Some(room) = rooms.iter().find(|room| room.contains(node_cell(i))) {
            let first = (room.top / 2) * nodes + room.left / 2;
            sets.union(first, i);
        }
    }
    let mut edges: Vec<(usize, usize)> = (0..nodes * nodes)
        .flat_map(|i| {
            let right = (i % nodes + 1 < nodes).then_some((i, i + 1));
            let down = (i / nodes + 1 < nodes).then_some((i, i + nodes));
            right.into_iter().chain(down)
        })
        .collect();
    edges.shuffle(rng);
    for (a, b) in edges {
        let (from, to) = (node_cell(a), node_cell(b));
        let wall = Cell::new((from.row + to.row) / 2, (from.col + to.col) / 2);
        let in_room = |cell: Cell| rooms.iter().any(|room| room.contains(cell));
        if sets.union(a, b)
            || (!in_room(from) && !in_room(to) && rng.random_bool(LOOP_PERCENT / 100.0))
        {
            layout.carve(wall);
        }
    }
    layout
}

/// Union-find over node indices, for Kruskal's algorithm.
struct DisjointSets {
    parent: Vec<usize>,
}

impl DisjointSets {
    fn new(count: usize) -> Self {
        Self {
            parent: (0..count).collect(),
        }
    }

    fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    /// Joins the sets of `a` and `b`; false when they were one set already.
    fn union(&mut self, a: usize, b: usize) -> bool {
        let (a, b) = (self.find(a), self.find(b));
        self.parent[a] = b;
        a != b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rooms::{MAX_ROOMS_SIZE, MIN_ROOMS_SIZE};

    #[test]
    fn room_sides_grow_with_the_maze() {
        assert_eq!(largest_room_side(11), 3);
        assert_eq!(largest_room_side(13), 5);
        assert_eq!(largest_room_side(15), 5);
        assert_eq!(largest_room_side(17), 7);
    }

    #[test]
    fn every_size_and_count_places_rooms_apart_inside_the_wall() {
        for size in (MIN_ROOMS_SIZE..=MAX_ROOMS_SIZE).step_by(6) {
            for count in 1..=3 {
                for seed in 0..30 {
                    let (layout, rooms) = generate(size, seed, &RoomColour::ALL[..count]);
                    assert_eq!(rooms.len(), count);
                    for (i, room) in rooms.iter().enumerate() {
                        assert!(room.top >= 1 && room.top + room.height < size);
                        assert!(room.left >= 1 && room.left + room.width < size);
                        assert!(room.cells().all(|cell| layout.is_free(cell)));
                        assert!(rooms[..i].iter().all(|other| other.apart_from(room)));
                    }
                }
            }
        }
    }

    #[test]
    fn drawn_colours_are_distinct_and_contain_the_goal_when_asked() {
        let mut counts = [0; 3];
        for seed in 0..300 {
            let colours = draw_colours(seed, None);
            counts[colours.len() - 1] += 1;
            let mut sorted = colours.clone();
            sorted.sort();
            sorted.dedup();
            assert_eq!(sorted.len(), colours.len());
            for goal in RoomColour::ALL {
                let with_goal = draw_colours(seed, Some(goal));
                assert!(with_goal.contains(&goal));
                assert_eq!(with_goal.len(), colours.len());
            }
        }
        assert!(counts.iter().all(|&n| n > 70), "{counts:?}");
    }
}
