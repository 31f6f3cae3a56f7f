//! The A* expert, optionally imperfect, and observation-only demonstrations recorded with it.

use super::{Maze, Move, optimal_move};
use crate::{Env, EnvError, Frame};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Mixed into a demonstration's seed so the expert's random draws are not the level's.
const EXPERT_STREAM: u64 = 0x5EED_E4E2_7A57_0001;

/// How far the expert departs from A*. Random actions only lengthen an episode (A* replans
/// from wherever they lead, and the default step limit of `4 * size^2` is far off), while a cut
/// always stops short of the goal, so the success rate is about `1 - cut_probability`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExpertOptions {
    /// Probability, at each step, of a uniformly random action (of all four) instead of A*'s.
    pub random_action_share: f64,
    /// Probability that an episode is cut, after a number of steps drawn uniformly from
    /// `1..d` where `d` is the shortest distance from the start, so before the goal but after
    /// at least one step (an observer learns nothing from a lone picture). Starts next to the
    /// goal are never cut.
    pub cut_probability: f64,
}

impl Default for ExpertOptions {
    fn default() -> Self {
        Self::OPTIMAL
    }
}

impl ExpertOptions {
    /// Always A*'s action, never cut: every episode reaches the goal by a shortest path.
    pub const OPTIMAL: Self = Self {
        random_action_share: 0.0,
        cut_probability: 0.0,
    };
    /// Demonstrations that reach the goal in about two episodes of three, by detours and cuts,
    /// for testing how learning copes with imperfect experts.
    pub const TWO_THIRDS_SUCCESS: Self = Self {
        random_action_share: 0.2,
        cut_probability: 1.0 / 3.0,
    };

    /// An error unless both probabilities are in `[0, 1]`.
    pub fn validate(&self) -> Result<(), EnvError> {
        for (name, value) in [
            ("random_action_share", self.random_action_share),
            ("cut_probability", self.cut_probability),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(EnvError::InvalidConfig {
                    what: "maze expert options",
                    reason: format!("{name} must be in [0, 1], got {value}"),
                });
            }
        }
        Ok(())
    }
}

/// A policy that knows the maze: A*'s next move, or a random one, until the goal or its cut.
#[derive(Debug)]
pub struct MazeExpert {
    options: ExpertOptions,
    rng: StdRng,
    /// The step count at which the current episode stops, if it is cut.
    cut_at: Option<usize>,
}

impl MazeExpert {
    /// An error for options out of range; `seed` fixes the expert's random choices.
    pub fn new(options: ExpertOptions, seed: u64) -> Result<Self, EnvError> {
        options.validate()?;
        Ok(Self {
            options,
            rng: StdRng::seed_from_u64(seed),
            cut_at: None,
        })
    }

    /// Call after every reset: draws whether, and after how many steps, this episode is cut.
    pub fn start_episode(&mut self, maze: &Maze) {
        let distance =
            maze.shortest_path_lengths_to_goal()[maze.layout().index(maze.agent())].unwrap_or(0);
        self.cut_at = (self.rng.random_bool(self.options.cut_probability) && distance > 1)
            .then(|| self.rng.random_range(1..distance));
    }

    /// The action to take in `maze` now; `None` when the expert stops, on the goal or at the
    /// episode's cut.
    pub fn act(&mut self, maze: &Maze) -> Option<usize> {
        if self.cut_at.is_some_and(|cut| maze.steps() >= cut) {
            return None;
        }
        let optimal = optimal_move(maze)?;
        let mv = if self.rng.random_bool(self.options.random_action_share) {
            Move::ALL[self.rng.random_range(0..Move::ALL.len())]
        } else {
            optimal
        };
        Some(mv.action())
    }
}

/// One episode as an observer sees it: no actions, no rewards.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    /// The observation images from the reset to the last step.
    pub observations: Vec<Frame>,
    /// Whether the episode ended on the goal (rather than cut or truncated).
    pub reached_goal: bool,
}

/// Records the expert's episode on level `seed` of `maze`'s split: the same seed and options
/// give the same demonstration, whatever was recorded before. An error for invalid options.
pub fn record_demonstration(
    maze: &mut Maze,
    seed: u64,
    options: ExpertOptions,
) -> Result<Demonstration, EnvError> {
    let mut expert = MazeExpert::new(options, seed ^ EXPERT_STREAM)?;
    maze.reset(seed);
    expert.start_episode(maze);
    let mut observations = vec![maze.frame()];
    while let Some(action) = expert.act(maze) {
        let step = maze.step(action);
        observations.push(maze.frame());
        if step.done() {
            break;
        }
    }
    Ok(Demonstration {
        observations,
        reached_goal: maze.agent() == maze.goal(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maze::{MazeConfig, MazeFamily};

    fn obstacle_maze(size: usize) -> Maze {
        Maze::new(MazeConfig {
            size,
            family: MazeFamily::Obstacles,
            ..MazeConfig::default()
        })
        .unwrap()
    }

    /// Shortest distance from the start of level `seed`.
    fn start_distance(maze: &mut Maze, seed: u64) -> usize {
        maze.reset(seed);
        maze.shortest_path_lengths_to_goal()[maze.layout().index(maze.agent())].unwrap()
    }

    fn success_rate(maze: &mut Maze, options: ExpertOptions, episodes: u64) -> f64 {
        let reached = (0..episodes)
            .filter(|&seed| {
                record_demonstration(maze, seed, options)
                    .unwrap()
                    .reached_goal
            })
            .count();
        reached as f64 / episodes as f64
    }

    #[test]
    fn the_optimal_expert_walks_a_shortest_path_to_the_goal() {
        let mut maze = obstacle_maze(12);
        for seed in 0..50 {
            let distance = start_distance(&mut maze, seed);
            let demo = record_demonstration(&mut maze, seed, ExpertOptions::OPTIMAL).unwrap();
            assert!(demo.reached_goal);
            assert_eq!(demo.observations.len(), distance + 1, "seed {seed}");
            assert_eq!(demo.observations[0], {
                maze.reset(seed);
                maze.frame()
            });
        }
    }

    #[test]
    fn two_thirds_options_succeed_in_about_two_thirds_of_300_episodes() {
        let mut maze = obstacle_maze(10);
        let rate = success_rate(&mut maze, ExpertOptions::TWO_THIRDS_SUCCESS, 300);
        assert!((0.55..=0.8).contains(&rate), "success rate {rate}");
    }

    #[test]
    fn success_drops_with_the_cut_probability_and_random_actions_only_add_detours() {
        let mut maze = obstacle_maze(10);
        let options = |random_action_share, cut_probability| ExpertOptions {
            random_action_share,
            cut_probability,
        };
        assert_eq!(success_rate(&mut maze, options(0.0, 0.0), 100), 1.0);
        assert_eq!(success_rate(&mut maze, options(0.3, 0.0), 100), 1.0);
        let half = success_rate(&mut maze, options(0.0, 0.5), 200);
        assert!((0.4..=0.6).contains(&half), "{half}");
        // Every episode is cut but those starting beside the goal, which have no step to cut.
        let beside = (0..100).filter(|&seed| start_distance(&mut maze, seed) == 1);
        let beside = beside.count() as f64 / 100.0;
        assert_eq!(success_rate(&mut maze, options(0.0, 1.0), 100), beside);

        let (mut optimal_steps, mut noisy_steps) = (0, 0);
        for seed in 0..100 {
            let mut length = |o| {
                record_demonstration(&mut maze, seed, o)
                    .unwrap()
                    .observations
                    .len()
            };
            optimal_steps += length(options(0.0, 0.0));
            noisy_steps += length(options(0.3, 0.0));
        }
        assert!(noisy_steps > optimal_steps);
    }

    #[test]
    fn cut_episodes_stop_before_the_goal_after_at_least_one_step() {
        let mut maze = obstacle_maze(10);
        for seed in 0..50 {
            let distance = start_distance(&mut maze, seed);
            let demo = record_demonstration(
                &mut maze,
                seed,
                ExpertOptions {
                    random_action_share: 0.0,
                    cut_probability: 1.0,
                },
            )
            .unwrap();
            if distance > 1 {
                assert!(!demo.reached_goal, "seed {seed}");
                let len = demo.observations.len();
                assert!((2..=distance).contains(&len), "seed {seed}: {len} pictures");
            } else {
                assert!(
                    demo.reached_goal,
                    "seed {seed}: a start beside the goal is never cut"
                );
            }
        }
    }

    #[test]
    fn demonstrations_are_reproducible_per_seed() {
        let mut maze = obstacle_maze(8);
        let options = ExpertOptions::TWO_THIRDS_SUCCESS;
        let first = record_demonstration(&mut maze, 7, options).unwrap();
        record_demonstration(&mut maze, 8, options).unwrap();
        assert_eq!(record_demonstration(&mut maze, 7, options).unwrap(), first);
    }

    #[test]
    fn probabilities_outside_0_to_1_are_errors() {
        let mut maze = obstacle_maze(4);
        for (random_action_share, cut_probability) in [(-0.1, 0.0), (0.0, 1.5), (f64::NAN, 0.0)] {
            let options = ExpertOptions {
                random_action_share,
                cut_probability,
            };
            assert!(matches!(
                record_demonstration(&mut maze, 0, options),
                Err(EnvError::InvalidConfig { .. })
            ));
            assert!(MazeExpert::new(options, 0).is_err());
        }
    }
}
