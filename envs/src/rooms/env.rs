//! The rooms environment: an agent walks a maze to the room its goal names and sees the whole
//! maze as an image.

use super::{RoomColour, RoomsConfig, RoomsMaze};
use crate::maze::{Cell, Move};
use crate::{Env, EnvError, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The stream a level's training start is drawn from, apart from the maze's own.
const START_STREAM: u64 = 0x1319_8a2e_0370_7344;
/// The standard reward while the agent is in the goal's room.
const IN_GOAL_ROOM_REWARD: f64 = 1.0;

/// A maze with coloured rooms; the goal is the room of one colour. Actions move the agent up,
/// down, left or right; a move into a wall leaves it where it is. The standard reward is 1 on
/// every step that ends in the goal's room and 0 elsewhere; episodes never terminate and are
/// truncated after the configured steps (50).
///
/// `reset(seed)` plays level `seed` of the configured split from a start drawn from the seed
/// (any free cell, as in training); [`Rooms::reset_for_evaluation`] starts the same level in
/// another room. The observation is the whole maze (see [`RoomsMaze::render`]).
#[derive(Debug, Clone)]
pub struct Rooms {
    config: RoomsConfig,
    goal: RoomColour,
    level_seed: u64,
    maze: RoomsMaze,
    agent: Cell,
    steps: usize,
}

impl Rooms {
    /// An environment for `goal` showing level 0 of its split; an error for an invalid
    /// configuration.
    pub fn new(config: RoomsConfig, goal: RoomColour) -> Result<Self, EnvError> {
        config.validate()?;
        let level_seed = config.split.level_seed(0);
        let maze = RoomsMaze::of_level(config.size, level_seed, required_room(&config, goal));
        Ok(Self {
            agent: training_start(level_seed, &maze),
            config,
            goal,
            level_seed,
            maze,
            steps: 0,
        })
    }

    pub fn config(&self) -> &RoomsConfig {
        &self.config
    }

    pub fn goal(&self) -> RoomColour {
        self.goal
    }

    /// The seed of the current level; [`crate::maze::MazeSplit::of_level_seed`] tells its split.
    pub fn level_seed(&self) -> u64 {
        self.level_seed
    }

    pub fn maze(&self) -> &RoomsMaze {
        &self.maze
    }

    pub fn agent(&self) -> Cell {
        self.agent
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Puts the agent on any free cell; the step count is left as it is.
    pub fn set_agent(&mut self, cell: Cell) -> Result<(), EnvError> {
        self.check_free(cell)?;
        self.agent = cell;
        Ok(())
    }

    /// The standard reward of the agent's cell: 1 in the goal's room, else 0.
    pub fn standard_reward(&self) -> f64 {
        if self.maze.room_of(self.agent) == Some(self.goal) {
            IN_GOAL_ROOM_REWARD
        } else {
            0.0
        }
    }

    /// Level `seed` of the split with exactly the rooms of `colours` (see
    /// [`RoomsMaze::generate`]), from a start drawn from the seed; an error for a bad colour
    /// list, which leaves the episode as it was.
    pub fn reset_with(
        &mut self,
        seed: u64,
        colours: &[RoomColour],
    ) -> Result<Observation, EnvError> {
        let level_seed = self.config.split.level_seed(seed);
        let maze = RoomsMaze::generate(self.config.size, level_seed, colours)?;
        Ok(self.start(level_seed, maze))
    }

    /// Level `seed` as [`Env::reset`] makes it, started at [`RoomsMaze::evaluation_start`]: in
    /// a room that is not the goal's.
    pub fn reset_for_evaluation(&mut self, seed: u64) -> Observation {
        self.reset(seed);
        self.agent = self.maze.evaluation_start(self.goal);
        self.observation()
    }

    /// The maze with the agent on `cell` instead of where it is, e.g. for a reward heat map; an
    /// error unless `cell` is free.
    pub fn render_with_agent(&self, cell: Cell) -> Result<RgbImage, EnvError> {
        self.check_free(cell)?;
        Ok(self.maze.render(cell, self.config.cell_pixels))
    }

    /// The intra-domain goal: the maze with the agent at the centre of the goal's room; `None`
    /// when this maze has no such room.
    pub fn goal_image(&self) -> Option<RgbImage> {
        self.maze.goal_image(self.goal, self.config.cell_pixels)
    }

    /// The current observation, as [`Env::reset`] and [`Env::step`] return it.
    pub fn observation(&self) -> Observation {
        Observation::Image(Frame::from_rgb(&self.render()))
    }

    fn check_free(&self, cell: Cell) -> Result<(), EnvError> {
        if self.maze.layout().is_free(cell) {
            Ok(())
        } else {
            Err(EnvError::NotAFreeCell {
                row: cell.row,
                col: cell.col,
                size: self.maze.size(),
            })
        }
    }

    /// Starts an episode on `maze` at its training start.
    fn start(&mut self, level_seed: u64, maze: RoomsMaze) -> Observation {
        self.agent = training_start(level_seed, &maze);
        self.level_seed = level_seed;
        self.maze = maze;
        self.steps = 0;
        self.observation()
    }
}

/// The room every maze of `config` must have for `goal`, if any.
fn required_room(config: &RoomsConfig, goal: RoomColour) -> Option<RoomColour> {
    config.goal_in_every_maze.then_some(goal)
}

/// Where a training episode on `maze` starts: any free cell, drawn from the level's seed.
fn training_start(level_seed: u64, maze: &RoomsMaze) -> Cell {
    let mut rng = StdRng::seed_from_u64(level_seed ^ START_STREAM);
    let free: Vec<Cell> = maze.free_cells().collect();
    free[rng.random_range(0..free.len())]
}

impl Env for Rooms {
    fn spec(&self) -> EnvSpec {
        let side = self.config.image_side();
        EnvSpec {
            name: format!("rooms-{}", self.goal),
            observation: ObservationSpace::Image {
                height: side,
                width: side,
                channels: 3,
            },
            action_names: Move::ALL.iter().map(|mv| mv.name().to_string()).collect(),
            max_episode_steps: Some(self.config.episode_steps),
            reward_threshold: None,
        }
    }

    /// Generates level `seed` of the configured split (with the goal's room when the
    /// configuration asks for it) and starts anywhere on it.
    fn reset(&mut self, seed: u64) -> Observation {
        let level_seed = self.config.split.level_seed(seed);
        let required = required_room(&self.config, self.goal);
        let maze = RoomsMaze::of_level(self.config.size, level_seed, required);
        self.start(level_seed, maze)
    }

    fn step(&mut self, action: usize) -> Step {
        let mv = Move::from_action(action).unwrap_or_else(|| {
            panic!("the rooms maze has actions 0 up, 1 down, 2 left, 3 right; got {action}")
        });
        if let Some(next) = self.maze.layout().neighbour(self.agent, mv) {
            self.agent = next;
        }
        self.steps += 1;
        Step {
            observation: self.observation(),
            reward: self.standard_reward(),
            terminated: false,
            truncated: self.steps >= self.config.episode_steps,
        }
    }

    /// The observation picture itself, so goal images and figures show what the agent sees.
    fn render(&self) -> RgbImage {
        self.maze.render(self.agent, self.config.cell_pixels)
    }
}
