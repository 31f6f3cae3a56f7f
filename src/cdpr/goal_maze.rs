//! One maze and one goal, as the RL experiments of section 5.5 play them: every episode is on the
//! same level; training episodes start on any free cell, evaluation episodes in a room that is not
//! the goal's (section 5.5.1).

use crate::Result;
use image::RgbImage;
use perceptual_goals_envs::maze::Cell;
use perceptual_goals_envs::rooms::{RoomColour, Rooms, RoomsConfig, RoomsMaze};
use perceptual_goals_envs::{Env, EnvSpec, Observation, Step};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// Where a [`GoalMaze`] episode starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// A free cell drawn from the reset seed (training).
    Anywhere,
    /// [`RoomsMaze::evaluation_start`] (evaluation).
    Evaluation,
}

/// Level `level` of `config.split` with the rooms of `colours`, the goal `goal`; its reward is
/// the standard one (1 in the goal's room).
#[derive(Debug, Clone)]
pub struct GoalMaze {
    rooms: Rooms,
    level: u64,
    colours: Vec<RoomColour>,
    start: Start,
}

impl GoalMaze {
    /// An error for a bad configuration or colour list, or a goal that is not among `colours`.
    pub fn new(
        config: RoomsConfig,
        level: u64,
        colours: &[RoomColour],
        goal: RoomColour,
        start: Start,
    ) -> Result<Self> {
        if !colours.contains(&goal) {
            return Err(crate::Error::Config(format!(
                "the goal {goal} is not among the maze's rooms {colours:?}"
            )));
        }
        let mut rooms = Rooms::new(config, goal)?;
        rooms.reset_with(level, colours)?;
        Ok(Self {
            rooms,
            level,
            colours: colours.to_vec(),
            start,
        })
    }

    pub fn maze(&self) -> &RoomsMaze {
        self.rooms.maze()
    }

    pub fn goal(&self) -> RoomColour {
        self.rooms.goal()
    }

    pub fn agent(&self) -> Cell {
        self.rooms.agent()
    }

    /// The maze with the agent at the evaluation start: the context a goal is translated into
    /// (see [`super::GoalReward::encode_goal`]).
    pub fn context_picture(&self) -> RgbImage {
        let start = self.maze().evaluation_start(self.goal());
        self.rooms
            .render_with_agent(start)
            .expect("the evaluation start is a free cell")
    }
}

impl Env for GoalMaze {
    fn spec(&self) -> EnvSpec {
        self.rooms.spec()
    }

    fn reset(&mut self, seed: u64) -> Observation {
        self.rooms
            .reset_with(self.level, &self.colours)
            .expect("the level and colours were checked on construction");
        let cell = match self.start {
            Start::Anywhere => {
                let free: Vec<Cell> = self.maze().free_cells().collect();
                free[StdRng::seed_from_u64(seed).random_range(0..free.len())]
            }
            Start::Evaluation => self.maze().evaluation_start(self.goal()),
        };
        self.rooms
            .set_agent(cell)
            .expect("the start is a free cell of the maze");
        self.rooms.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        self.rooms.step(action)
    }

    fn render(&self) -> RgbImage {
        self.rooms.render()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maze(start: Start) -> GoalMaze {
        GoalMaze::new(
            RoomsConfig::default(),
            3,
            &RoomColour::ALL,
            RoomColour::Green,
            start,
        )
        .unwrap()
    }

    #[test]
    fn every_episode_is_on_the_same_level_from_the_chosen_start() {
        let mut training = maze(Start::Anywhere);
        let level = training.maze().clone();
        let starts: Vec<Cell> = (0..20)
            .map(|seed| {
                training.reset(seed);
                assert_eq!(*training.maze(), level);
                training.agent()
            })
            .collect();
        assert!(starts.iter().any(|&c| c != starts[0]), "starts vary");
        let mut evaluation = maze(Start::Evaluation);
        for seed in 0..3 {
            evaluation.reset(seed);
            assert_eq!(
                evaluation.agent(),
                level.evaluation_start(RoomColour::Green)
            );
            assert_ne!(level.room_of(evaluation.agent()), Some(RoomColour::Green));
        }
    }

    #[test]
    fn a_goal_without_its_room_is_an_error() {
        let error = GoalMaze::new(
            RoomsConfig::default(),
            0,
            &[RoomColour::Blue],
            RoomColour::Green,
            Start::Anywhere,
        )
        .unwrap_err();
        assert!(error.to_string().contains("green"), "{error}");
    }
}
