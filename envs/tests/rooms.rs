//! The rooms environment through the public interface.

use perceptual_goals_envs::maze::{Cell, MazeSplit, Move};
use perceptual_goals_envs::rooms::{
    AGENT_COLOUR, FLOOR_COLOUR, MAX_ROOMS_SIZE, MIN_ROOMS_SIZE, WALL_COLOUR,
};
use perceptual_goals_envs::{
    Env, EnvError, ObservationSpace, RgbImage, RoomColour, Rooms, RoomsConfig, RoomsMaze, make,
};
use std::collections::HashSet;

fn rooms(goal: RoomColour) -> Rooms {
    Rooms::new(RoomsConfig::default(), goal).unwrap()
}

/// Every colour subset a maze can have, in `RoomColour::ALL`'s order.
fn colour_sets() -> Vec<Vec<RoomColour>> {
    (1..8u8)
        .map(|mask| {
            RoomColour::ALL
                .into_iter()
                .enumerate()
                .filter(|(i, _)| mask & (1 << i) != 0)
                .map(|(_, c)| c)
                .collect()
        })
        .collect()
}

/// The colour of every pixel of `cell`'s square, when they are all the same.
fn cell_colour(picture: &RgbImage, cell: Cell, pixels: u32) -> Option<image::Rgb<u8>> {
    let (x0, y0) = (cell.col as u32 * pixels, cell.row as u32 * pixels);
    let first = *picture.get_pixel(x0, y0);
    (0..pixels)
        .flat_map(|dy| (0..pixels).map(move |dx| (dx, dy)))
        .all(|(dx, dy)| *picture.get_pixel(x0 + dx, y0 + dy) == first)
        .then_some(first)
}

fn assert_connected(maze: &RoomsMaze, what: &str) {
    let layout = maze.layout();
    let start = maze.free_cells().next().unwrap();
    let distances = layout.distances_from(start);
    let unreached: Vec<Cell> = maze
        .free_cells()
        .filter(|&c| distances[layout.index(c)].is_none())
        .collect();
    assert!(unreached.is_empty(), "{what}: {unreached:?} unreachable");
}

#[test]
fn the_spec_is_a_60_pixel_rgb_maze_with_four_moves_and_50_steps() {
    for (name, goal) in [
        ("rooms-green", RoomColour::Green),
        ("rooms-blue", RoomColour::Blue),
        ("rooms-yellow", RoomColour::Yellow),
    ] {
        let spec = rooms(goal).spec();
        assert_eq!(spec.name, name);
        assert_eq!(
            spec.observation,
            ObservationSpace::Image {
                height: 60,
                width: 60,
                channels: 3
            }
        );
        assert_eq!(spec.action_names, ["up", "down", "left", "right"]);
        assert_eq!(spec.max_episode_steps, Some(50));
        let mut env = make(name).unwrap();
        assert_eq!(env.spec(), spec);
        assert_eq!(env.reset(3).space(), spec.observation);
    }
}

#[test]
fn every_free_cell_is_reachable_at_every_size() {
    for size in (MIN_ROOMS_SIZE..=MAX_ROOMS_SIZE).step_by(4) {
        for seed in 0..15 {
            for colours in colour_sets() {
                let maze = RoomsMaze::generate(size, seed, &colours).unwrap();
                assert_connected(&maze, &format!("size {size} seed {seed} {colours:?}"));
            }
        }
    }
    let mut env = rooms(RoomColour::Blue);
    for seed in 0..200 {
        env.reset(seed);
        assert_connected(env.maze(), &format!("reset {seed}"));
    }
}

#[test]
fn rooms_are_where_room_of_says_and_drawn_in_their_tint() {
    let mut env = rooms(RoomColour::Green);
    let pixels = env.config().cell_pixels as u32;
    for seed in 0..40 {
        env.reset(seed);
        let maze = env.maze();
        let picture = env.render();
        let size = maze.size();
        for row in 0..size {
            for col in 0..size {
                let cell = Cell::new(row, col);
                let expected = if cell == env.agent() {
                    AGENT_COLOUR
                } else if let Some(colour) = maze.room_of(cell) {
                    colour.tint()
                } else if maze.layout().is_free(cell) {
                    FLOOR_COLOUR
                } else {
                    WALL_COLOUR
                };
                assert_eq!(cell_colour(&picture, cell, pixels), Some(expected));
                let in_rooms: Vec<RoomColour> = maze
                    .rooms()
                    .iter()
                    .filter(|room| room.contains(cell))
                    .map(|room| room.colour)
                    .collect();
                assert_eq!(in_rooms, maze.room_of(cell).into_iter().collect::<Vec<_>>());
                if maze.room_of(cell).is_some() {
                    assert!(maze.layout().is_free(cell));
                }
            }
        }
        // Rooms are walled but for doorways: some wall, and at least one way in.
        for room in maze.rooms() {
            let ring: Vec<Cell> = (room.top - 1..=room.top + room.height)
                .flat_map(|r| {
                    (room.left - 1..=room.left + room.width).map(move |c| Cell::new(r, c))
                })
                .filter(|&c| !room.contains(c))
                .collect();
            let doors = ring.iter().filter(|&&c| maze.layout().is_free(c)).count();
            assert!(
                doors >= 1 && doors < ring.len() / 2,
                "seed {seed}: {doors} doors"
            );
        }
    }
}

#[test]
fn walls_block_moves_and_free_cells_do_not() {
    let mut env = rooms(RoomColour::Yellow);
    for seed in 0..10 {
        env.reset(seed);
        let mut blocked = 0;
        for cell in env.maze().free_cells().collect::<Vec<_>>() {
            for mv in Move::ALL {
                env.set_agent(cell).unwrap();
                let target = cell.moved(mv, env.maze().size()).unwrap();
                env.step(mv.action());
                if env.maze().layout().is_free(target) {
                    assert_eq!(env.agent(), target);
                } else {
                    assert_eq!(env.agent(), cell, "{cell:?} moved {mv:?} into a wall");
                    blocked += 1;
                }
            }
        }
        assert!(blocked > 0);
    }
}

#[test]
fn episodes_truncate_at_exactly_50_steps_and_never_terminate() {
    let mut env = rooms(RoomColour::Green);
    for seed in 0..5 {
        env.reset(seed);
        for t in 1..=50 {
            let step = env.step((t + seed as usize) % 4);
            assert!(!step.terminated);
            assert_eq!(step.truncated, t == 50, "step {t}");
            assert_eq!(env.steps(), t);
        }
        env.reset(seed);
        assert_eq!(env.steps(), 0);
    }
}

#[test]
fn the_standard_reward_is_one_exactly_in_the_goal_room() {
    for goal in RoomColour::ALL {
        let mut env = rooms(goal);
        for seed in 0..20 {
            env.reset(seed);
            assert!(env.maze().has_room(goal));
            let mut paid = 0;
            for cell in env.maze().free_cells().collect::<Vec<_>>() {
                env.set_agent(cell).unwrap();
                let in_goal = env.maze().room_of(cell) == Some(goal);
                assert_eq!(env.standard_reward(), f64::from(u8::from(in_goal)));
                paid += usize::from(in_goal);
            }
            let room = env.maze().room(goal).unwrap();
            assert_eq!(paid, room.height * room.width);
            // Step rewards are the reward of the cell the step ends on.
            env.reset(seed);
            for t in 0..50 {
                let step = env.step(t * 7 % 4);
                let in_goal = env.maze().room_of(env.agent()) == Some(goal);
                assert_eq!(step.reward, f64::from(u8::from(in_goal)));
            }
        }
    }
}

#[test]
fn same_seed_same_maze_and_the_three_splits_levels_are_disjoint() {
    let (mut a, mut b) = (rooms(RoomColour::Blue), rooms(RoomColour::Blue));
    assert_eq!(a.reset(9), b.reset(9));
    assert_eq!(a.maze(), b.maze());
    assert_eq!(a.agent(), b.agent());
    let mut mazes_of = |split: MazeSplit| -> HashSet<String> {
        let mut env = Rooms::new(
            RoomsConfig {
                split,
                ..RoomsConfig::default()
            },
            RoomColour::Blue,
        )
        .unwrap();
        let mazes: HashSet<String> = (0..100)
            .map(|seed| {
                env.reset(seed);
                assert_eq!(MazeSplit::of_level_seed(env.level_seed()), split);
                format!("{:?}", env.maze())
            })
            .collect();
        // Whatever the seed a trainer passes, the environment plays a level of its split.
        for seed in [u64::MAX, 1 << 63, 1 << 62, 0x9E37_79B9_7F4A_7C15] {
            env.reset(seed);
            assert_eq!(MazeSplit::of_level_seed(env.level_seed()), split);
        }
        mazes
    };
    let [train, validation, test] = MazeSplit::ALL.map(&mut mazes_of);
    assert_eq!(train.len(), 100, "distinct seeds give distinct mazes");
    assert!(train.is_disjoint(&validation));
    assert!(train.is_disjoint(&test));
    assert!(validation.is_disjoint(&test));
}

#[test]
fn generate_with_makes_exactly_the_asked_rooms_on_the_same_walls() {
    for seed in 0..30 {
        for colours in colour_sets() {
            let maze = RoomsMaze::generate(15, seed, &colours).unwrap();
            assert_eq!(maze.rooms_present(), colours);
            let order: Vec<RoomColour> = maze.rooms().iter().map(|r| r.colour).collect();
            assert_eq!(order, colours);
            let mut reversed = colours.clone();
            reversed.reverse();
            let other = RoomsMaze::generate(15, seed, &reversed).unwrap();
            assert_eq!(other.layout(), maze.layout(), "the colours leave the walls");
        }
    }
    let mut env = rooms(RoomColour::Green);
    let observation = env
        .reset_with(4, &[RoomColour::Yellow, RoomColour::Blue])
        .unwrap();
    assert_eq!(observation.space(), env.spec().observation);
    assert_eq!(
        env.maze().rooms_present(),
        [RoomColour::Blue, RoomColour::Yellow]
    );
    assert!(!env.maze().has_room(RoomColour::Green));
    assert_eq!(env.goal_image(), None);
    assert_eq!(env.standard_reward(), 0.0);
}

#[test]
fn bad_colour_lists_and_sizes_are_errors() {
    use RoomColour::{Blue, Green};
    for colours in [&[][..], &[Green, Green][..], &[Green, Blue, Green][..]] {
        let error = RoomsMaze::generate(15, 0, colours).unwrap_err();
        assert!(matches!(
            error,
            EnvError::InvalidConfig {
                what: "room colours",
                ..
            }
        ));
    }
    for size in [9, 14, MAX_ROOMS_SIZE + 2] {
        assert!(RoomsMaze::generate(size, 0, &[Green]).is_err(), "{size}");
    }
    let mut env = rooms(Green);
    env.reset(2);
    let before = env.maze().clone();
    assert!(env.reset_with(5, &[]).is_err());
    assert_eq!(env.maze(), &before, "a failed reset keeps the episode");
}

#[test]
fn without_the_goal_guarantee_some_mazes_lack_it_and_still_play() {
    let mut env = Rooms::new(
        RoomsConfig {
            goal_in_every_maze: false,
            ..RoomsConfig::default()
        },
        RoomColour::Yellow,
    )
    .unwrap();
    let mut guaranteed = rooms(RoomColour::Yellow);
    let mut lacking = 0;
    for seed in 0..60 {
        env.reset(seed);
        guaranteed.reset(seed);
        assert!(guaranteed.maze().has_room(RoomColour::Yellow));
        // The guarantee swaps a colour in; the walls and room places stay.
        assert_eq!(env.maze().layout(), guaranteed.maze().layout());
        if !env.maze().has_room(RoomColour::Yellow) {
            lacking += 1;
            assert_eq!(env.goal_image(), None);
            for _ in 0..50 {
                assert_eq!(env.step(1).reward, 0.0);
            }
        }
    }
    assert!((10..50).contains(&lacking), "{lacking}");
}

#[test]
fn evaluation_starts_in_a_room_that_is_not_the_goal() {
    for goal in RoomColour::ALL {
        let mut env = rooms(goal);
        for seed in 0..60 {
            env.reset_for_evaluation(seed);
            let maze = env.maze().clone();
            assert_eq!(env.steps(), 0);
            assert_ne!(maze.room_of(env.agent()), Some(goal));
            let first_other = RoomColour::ALL
                .into_iter()
                .find(|&c| c != goal && maze.has_room(c));
            match first_other {
                Some(colour) => assert_eq!(env.agent(), maze.room(colour).unwrap().centre()),
                None => {
                    // Only the goal's room: the start is as far from it as the maze allows.
                    let layout = maze.layout();
                    let centre = maze.room(goal).unwrap().centre();
                    let distances = layout.distances_from(centre);
                    let start = distances[layout.index(env.agent())].unwrap();
                    assert!(
                        maze.free_cells()
                            .all(|c| distances[layout.index(c)].unwrap() <= start)
                    );
                }
            }
            // The level is the training level of the seed.
            env.reset(seed);
            assert_eq!(env.maze(), &maze);
        }
    }
}

#[test]
fn the_agent_can_be_put_and_drawn_on_every_free_cell_and_no_wall() {
    let mut env = rooms(RoomColour::Blue);
    env.reset(6);
    let pixels = env.config().cell_pixels as u32;
    for cell in env.maze().free_cells().collect::<Vec<_>>() {
        let picture = env.render_with_agent(cell).unwrap();
        assert_eq!(cell_colour(&picture, cell, pixels), Some(AGENT_COLOUR));
        let agent_pixels = picture.pixels().filter(|&&p| p == AGENT_COLOUR).count();
        assert_eq!(agent_pixels, (pixels * pixels) as usize);
    }
    let wall = Cell::new(0, 0);
    let before = env.agent();
    assert!(matches!(
        env.set_agent(wall),
        Err(EnvError::NotAFreeCell {
            row: 0,
            col: 0,
            size: 15
        })
    ));
    assert!(env.render_with_agent(Cell::new(15, 3)).is_err());
    assert_eq!(env.agent(), before);
    // The observation is the rendered picture.
    let frame = env.observation();
    assert_eq!(frame.as_image().unwrap().pixels, env.render().into_raw());
}

#[test]
fn the_goal_image_shows_the_agent_inside_the_goal_room() {
    for goal in RoomColour::ALL {
        let mut env = rooms(goal);
        for seed in 0..10 {
            env.reset(seed);
            let image = env.goal_image().unwrap();
            let centre = env.maze().room(goal).unwrap().centre();
            env.set_agent(centre).unwrap();
            assert_eq!(image, env.render());
            assert_eq!(env.standard_reward(), 1.0);
        }
    }
}

#[test]
fn training_starts_cover_the_maze() {
    let mut env = rooms(RoomColour::Green);
    let (mut in_goal, mut in_corridor) = (0, 0);
    for seed in 0..300 {
        env.reset(seed);
        match env.maze().room_of(env.agent()) {
            Some(RoomColour::Green) => in_goal += 1,
            None => in_corridor += 1,
            Some(_) => {}
        }
    }
    assert!(in_goal > 10 && in_corridor > 100, "{in_goal} {in_corridor}");
}
