//! The maze environment: an agent walks the grid to a goal and sees the whole maze as an image.

use super::generation::Level;
use super::{Cell, MazeConfig, MazeFamily, MazeLayout, Move};
use crate::{Env, EnvError, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};
use image::Rgb;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Free cells are dark and obstacles red, so the agent (blue) and the goal (green) are the only
/// lit pixels of their channels: drawn on a white floor, a value network did not learn where
/// they are relative to each other in 20,000 steps; on a dark one it did in about 6,000.
const FREE_COLOR: Rgb<u8> = Rgb([0, 0, 0]);
/// Obstacles, and the canvas around a maze smaller than it.
pub const OBSTACLE_COLOR: Rgb<u8> = Rgb([192, 0, 0]);
/// The agent's colour in observations, by which image code can find it.
pub const AGENT_COLOR: Rgb<u8> = Rgb([0, 0, 255]);
/// The goal's colour in observations (hidden under the agent once it arrives).
pub const GOAL_COLOR: Rgb<u8> = Rgb([0, 255, 0]);
/// Reward for the step onto the goal, on top of the step reward.
pub const GOAL_REWARD: f64 = 1.0;

/// A procedurally generated grid maze. Actions move the agent up, down, left or right; a move
/// into an obstacle or off the grid leaves it where it is. Reaching the goal terminates with
/// +1; the episode is truncated at the configured step limit.
///
/// The observation is the whole maze as an RGB image, `cell_pixels` per cell side: free cells
/// black, obstacles red, the agent blue and the goal green (the agent hides the goal once on
/// it).
#[derive(Debug, Clone)]
pub struct Maze {
    config: MazeConfig,
    level_seed: u64,
    level: Level,
    /// Cells between the canvas's top-left corner and the maze's: `(rows, columns)`.
    offset: (usize, usize),
    steps: usize,
}

impl Maze {
    /// A maze showing level 0 of its split; an error for an invalid configuration.
    pub fn new(config: MazeConfig) -> Result<Self, EnvError> {
        config.validate()?;
        let level_seed = config.split.level_seed(0);
        let level = Level::generate(config.size, config.family, level_seed);
        let offset = placement(&config, level_seed);
        Ok(Self {
            config,
            level_seed,
            level,
            offset,
            steps: 0,
        })
    }

    pub fn config(&self) -> &MazeConfig {
        &self.config
    }

    /// The seed of the current level; [`super::MazeSplit::of_level_seed`] tells its split.
    pub fn level_seed(&self) -> u64 {
        self.level_seed
    }

    pub fn layout(&self) -> &MazeLayout {
        &self.level.layout
    }

    pub fn agent(&self) -> Cell {
        self.level.agent
    }

    pub fn goal(&self) -> Cell {
        self.level.goal
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Puts the agent on any free cell (the goal included), e.g. to compute a value at every
    /// cell for a heat map; the step count is left as it is.
    pub fn set_agent(&mut self, cell: Cell) -> Result<(), EnvError> {
        if !self.layout().is_free(cell) {
            return Err(EnvError::NotAFreeCell {
                row: cell.row,
                col: cell.col,
                size: self.config.size,
            });
        }
        self.level.agent = cell;
        Ok(())
    }

    /// The fewest moves from every cell to the goal, row-major (index with
    /// [`MazeLayout::index`]); `None` for obstacles. Every free cell has a distance, since the
    /// generator keeps the free cells connected.
    pub fn shortest_path_lengths_to_goal(&self) -> Vec<Option<usize>> {
        self.layout().distances_from(self.goal())
    }

    /// The current picture as an observation image.
    pub fn frame(&self) -> Frame {
        Frame::from_rgb(&self.picture())
    }

    /// The current observation, as [`Env::reset`] and [`Env::step`] return it.
    pub fn observation(&self) -> Observation {
        Observation::Image(self.frame())
    }

    fn picture(&self) -> RgbImage {
        let pixels = self.config.cell_pixels;
        // Validation caps the side at MAX_IMAGE_SIDE, so it fits a u32.
        let side = self.config.image_side() as u32;
        let (top, left) = self.offset;
        RgbImage::from_fn(side, side, |x, y| {
            let (Some(row), Some(col)) = (
                (y as usize / pixels).checked_sub(top),
                (x as usize / pixels).checked_sub(left),
            ) else {
                return OBSTACLE_COLOR;
            };
            let cell = Cell::new(row, col);
            if cell == self.agent() {
                AGENT_COLOR
            } else if cell == self.goal() {
                GOAL_COLOR
            } else if self.layout().is_free(cell) {
                FREE_COLOR
            } else {
                OBSTACLE_COLOR
            }
        })
    }
}

/// Where a level sits on the canvas: the top-left corner, or an offset drawn from its seed (a
/// stream apart from the one that generates the level, which placement leaves unchanged).
fn placement(config: &MazeConfig, level_seed: u64) -> (usize, usize) {
    let room = config.canvas() - config.size;
    if !config.place_randomly || room == 0 {
        return (0, 0);
    }
    let mut rng = StdRng::seed_from_u64(level_seed ^ 0x9e37_79b9_7f4a_7c15);
    (rng.random_range(0..=room), rng.random_range(0..=room))
}

impl Env for Maze {
    fn spec(&self) -> EnvSpec {
        let side = self.config.image_side();
        let name = match self.config.family {
            MazeFamily::Empty => "maze",
            MazeFamily::Obstacles => "maze-obstacles",
        };
        EnvSpec {
            name: name.to_string(),
            observation: ObservationSpace::Image {
                height: side,
                width: side,
                channels: 3,
            },
            action_names: Move::ALL.iter().map(|mv| mv.name().to_string()).collect(),
            max_episode_steps: Some(self.config.step_limit()),
            reward_threshold: None,
        }
    }

    /// Generates the level of index `seed` in the configured split.
    fn reset(&mut self, seed: u64) -> Observation {
        self.level_seed = self.config.split.level_seed(seed);
        self.level = Level::generate(self.config.size, self.config.family, self.level_seed);
        self.offset = placement(&self.config, self.level_seed);
        self.steps = 0;
        self.observation()
    }

    /// Past the goal the agent stays put and earns nothing, so a terminal step is rewarded once.
    fn step(&mut self, action: usize) -> Step {
        let mv = Move::from_action(action).unwrap_or_else(|| {
            panic!("the maze has actions 0 up, 1 down, 2 left, 3 right; got {action}")
        });
        let was_at_goal = self.agent() == self.goal();
        if !was_at_goal && let Some(next) = self.layout().neighbour(self.agent(), mv) {
            self.level.agent = next;
        }
        self.steps += 1;
        let terminated = self.agent() == self.goal();
        let reward = match (was_at_goal, terminated) {
            (true, _) => 0.0,
            (false, true) => self.config.step_reward + GOAL_REWARD,
            (false, false) => self.config.step_reward,
        };
        Step {
            observation: self.observation(),
            reward,
            terminated,
            truncated: self.steps >= self.config.step_limit(),
        }
    }

    /// The observation picture itself, so templates and figures show exactly what agents see.
    fn render(&self) -> RgbImage {
        self.picture()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::MazeSplit;

    /// Puts the agent on a cell beside the goal (on an empty maze) and returns the move onto it.
    fn place_next_to_goal(env: &mut Maze) -> Move {
        let (goal, size) = (env.goal(), env.config().size);
        let (start, mv) = Move::ALL
            .iter()
            .find_map(|&mv| Some((goal.moved(mv.opposite(), size)?, mv)))
            .unwrap();
        env.set_agent(start).unwrap();
        mv
    }

    fn maze(size: usize, family: MazeFamily) -> Maze {
        Maze::new(MazeConfig {
            size,
            family,
            ..MazeConfig::default()
        })
        .unwrap()
    }

    fn cells_coloured(frame: &Frame, pixels: usize, color: Rgb<u8>) -> Vec<Cell> {
        let mut cells: Vec<Cell> = frame
            .pixels
            .chunks_exact(3)
            .enumerate()
            .filter(|(_, p)| *p == color.0)
            .map(|(i, _)| Cell::new(i / frame.width / pixels, i % frame.width / pixels))
            .collect();
        cells.sort();
        cells.dedup();
        cells
    }

    #[test]
    fn the_image_shows_the_maze_at_cell_pixels_per_cell() {
        let mut env = Maze::new(MazeConfig {
            size: 9,
            family: MazeFamily::Obstacles,
            cell_pixels: 3,
            ..MazeConfig::default()
        })
        .unwrap();
        let observation = env.reset(4);
        assert_eq!(observation.space(), env.spec().observation);
        let frame = observation.as_image().unwrap();
        assert_eq!((frame.height, frame.width, frame.channels), (27, 27, 3));
        let count = |color: Rgb<u8>| {
            frame
                .pixels
                .chunks_exact(3)
                .filter(|p| *p == color.0)
                .count()
        };
        assert_eq!(count(AGENT_COLOR), 9);
        assert_eq!(count(GOAL_COLOR), 9);
        assert_eq!(cells_coloured(frame, 3, AGENT_COLOR), [env.agent()]);
        assert_eq!(cells_coloured(frame, 3, GOAL_COLOR), [env.goal()]);
        let obstacles = 81 - env.layout().free_cell_count();
        assert!(obstacles > 0);
        assert_eq!(count(OBSTACLE_COLOR), 9 * obstacles);
        assert_eq!(count(FREE_COLOR), 9 * (81 - obstacles - 2));
        assert_eq!(Frame::from_rgb(&env.render()), *frame);
    }

    #[test]
    fn a_larger_canvas_pads_the_maze_with_obstacles() {
        let config = |canvas_cells| MazeConfig {
            size: 5,
            cell_pixels: 2,
            canvas_cells,
            ..MazeConfig::default()
        };
        let mut plain = Maze::new(config(None)).unwrap();
        let mut padded = Maze::new(config(Some(8))).unwrap();
        let (small, large) = (plain.reset(3), padded.reset(3));
        assert_eq!(padded.spec().observation, large.space());
        let (small, large) = (small.as_image().unwrap(), large.as_image().unwrap());
        assert_eq!((large.height, large.width), (16, 16));
        for y in 0..16 {
            for x in 0..16 {
                let pixel = &large.pixels[(y * 16 + x) * 3..][..3];
                if y < 10 && x < 10 {
                    assert_eq!(pixel, &small.pixels[(y * 10 + x) * 3..][..3]);
                } else {
                    assert_eq!(pixel, OBSTACLE_COLOR.0);
                }
            }
        }
        assert!(
            Maze::new(config(Some(4))).is_err(),
            "a canvas smaller than the maze"
        );
        let mut placed = Maze::new(MazeConfig {
            place_randomly: true,
            ..config(Some(8))
        })
        .unwrap();
        let offsets: Vec<(usize, usize)> = (0..20)
            .map(|level| {
                placed.reset(level);
                padded.reset(level);
                assert_eq!(
                    placed.layout(),
                    padded.layout(),
                    "placement keeps the level"
                );
                placed.offset
            })
            .collect();
        assert!(offsets.iter().all(|&(r, c)| r <= 3 && c <= 3));
        assert!(offsets.iter().filter(|&&o| o != (0, 0)).count() >= 10);
    }

    #[test]
    fn same_seed_same_maze_and_different_seeds_differ() {
        let (mut a, mut b) = (
            maze(10, MazeFamily::Obstacles),
            maze(10, MazeFamily::Obstacles),
        );
        assert_eq!(a.reset(3), b.reset(3));
        assert_eq!(a.layout(), b.layout());
        assert_ne!(a.reset(3), b.reset(4));
    }

    #[test]
    fn a_held_out_maze_plays_only_its_own_split_whatever_the_reset_seed() {
        for split in [MazeSplit::Validation, MazeSplit::Test] {
            let mut env = Maze::new(MazeConfig {
                split,
                ..MazeConfig::default()
            })
            .unwrap();
            assert_eq!(MazeSplit::of_level_seed(env.level_seed()), split);
            for seed in [0, 1, 2, u64::MAX, 0x9E37_79B9_7F4A_7C15] {
                env.reset(seed);
                assert_eq!(MazeSplit::of_level_seed(env.level_seed()), split);
            }
        }
    }

    #[test]
    fn obstacles_and_edges_block_moves() {
        let mut env = maze(8, MazeFamily::Obstacles);
        // The edge: from the top-left corner (free in some level), up and left go nowhere.
        let seed = (0..)
            .find(|&s| {
                env.reset(s);
                env.layout().is_free(Cell::new(0, 0)) && env.goal() != Cell::new(0, 0)
            })
            .unwrap();
        env.reset(seed);
        env.set_agent(Cell::new(0, 0)).unwrap();
        for mv in [Move::Up, Move::Left] {
            assert_eq!(env.step(mv.action()).reward, 0.0);
            assert_eq!(env.agent(), Cell::new(0, 0));
        }
        // An obstacle: every free cell next to one must refuse to move into it.
        let mut blocked_moves = 0;
        for cell in env.layout().free_cells().collect::<Vec<_>>() {
            for mv in Move::ALL {
                let Some(next) = cell.moved(mv, 8) else {
                    continue;
                };
                if cell == env.goal() || env.layout().is_free(next) {
                    continue;
                }
                env.set_agent(cell).unwrap();
                env.step(mv.action());
                assert_eq!(env.agent(), cell, "{cell:?} moved {mv:?} into an obstacle");
                blocked_moves += 1;
            }
        }
        assert!(blocked_moves > 0);
    }

    #[test]
    fn reaching_the_goal_terminates_with_reward_one_then_pays_nothing() {
        let mut env = maze(5, MazeFamily::Empty);
        for seed in 0..20 {
            env.reset(seed);
            let goal = env.goal();
            let mv = place_next_to_goal(&mut env);
            let step = env.step(mv.action());
            assert_eq!(env.agent(), goal);
            assert!(step.terminated && !step.truncated, "seed {seed}");
            assert_eq!(step.reward, 1.0);
            let after = env.step(mv.opposite().action());
            assert!(after.terminated);
            assert_eq!(after.reward, 0.0);
            assert_eq!(env.agent(), goal);
        }
    }

    #[test]
    fn the_step_reward_is_paid_on_every_step_and_beside_the_goal_reward() {
        let mut env = Maze::new(MazeConfig {
            size: 6,
            step_reward: -0.25,
            ..MazeConfig::default()
        })
        .unwrap();
        env.reset(0);
        let goal = env.goal();
        let far = env
            .layout()
            .free_cells()
            .find(|c| c.manhattan_distance(goal) >= 2)
            .unwrap();
        env.set_agent(far).unwrap();
        for mv in Move::ALL {
            assert_eq!(env.step(mv.action()).reward, -0.25);
        }
        let mv = place_next_to_goal(&mut env);
        let arrival = env.step(mv.action());
        assert!(arrival.terminated);
        assert_eq!(arrival.reward, 0.75);
    }

    #[test]
    fn episodes_are_truncated_at_the_step_limit_without_terminating() {
        let mut env = Maze::new(MazeConfig {
            size: 4,
            ..MazeConfig::default()
        })
        .unwrap();
        assert_eq!(env.spec().max_episode_steps, Some(64));
        for seed in 0..3 {
            env.reset(seed);
            // From a corner that is not the goal, bumping into the edge never gets anywhere.
            let corner = [Cell::new(0, 0), Cell::new(3, 3)]
                .into_iter()
                .find(|&c| c != env.goal())
                .unwrap();
            env.set_agent(corner).unwrap();
            let bump = if corner.row == 0 {
                Move::Up
            } else {
                Move::Down
            };
            for t in 1..=64 {
                let step = env.step(bump.action());
                assert!(!step.terminated);
                assert_eq!(step.truncated, t == 64, "step {t}");
                assert_eq!(env.steps(), t);
            }
        }
    }

    #[test]
    fn set_agent_refuses_obstacles_and_cells_off_the_grid() {
        let mut env = maze(10, MazeFamily::Obstacles);
        env.reset(1);
        let obstacle = (0..100)
            .map(|i| Cell::new(i / 10, i % 10))
            .find(|&c| !env.layout().is_free(c))
            .unwrap();
        let before = env.agent();
        for cell in [obstacle, Cell::new(10, 0), Cell::new(0, 10)] {
            let error = env.set_agent(cell).unwrap_err();
            assert!(matches!(error, EnvError::NotAFreeCell { .. }));
            assert_eq!(env.agent(), before);
        }
    }

    #[test]
    fn shortest_path_lengths_are_zero_at_the_goal_and_none_on_obstacles() {
        let mut env = maze(12, MazeFamily::Obstacles);
        env.reset(2);
        let lengths = env.shortest_path_lengths_to_goal();
        let layout = env.layout();
        assert_eq!(lengths[layout.index(env.goal())], Some(0));
        assert_eq!(lengths.len(), 144);
        for (i, length) in lengths.iter().enumerate() {
            let cell = Cell::new(i / 12, i % 12);
            assert_eq!(length.is_some(), layout.is_free(cell), "{cell:?}");
        }
    }

    #[test]
    #[should_panic(expected = "got 4")]
    fn out_of_range_action_panics() {
        maze(4, MazeFamily::Empty).step(4);
    }
}
