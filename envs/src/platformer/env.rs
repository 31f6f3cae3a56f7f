//! The platformer environment: the agent runs and jumps to the coin and sees a camera view.

use super::render::Renderer;
use super::{Action, Outcome, PlatformerConfig, PlatformerLevel, PlatformerState};
use crate::{Env, EnvError, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};

/// Reward for the tick that touches the coin; every other tick earns nothing.
pub const COIN_REWARD: f64 = 10.0;

/// A procedurally generated side-scrolling level, after CoinRun. Each step is one tick of
/// [`PlatformerLevel::simulate`] under one of seven actions (no-op, right, left, jump,
/// right-jump, left-jump, down). Touching the coin terminates with +10; falling into a pit or
/// touching a saw or an enemy terminates with 0; the episode is truncated at the configured
/// step limit.
///
/// The observation is an RGB picture `image_side` pixels square of [`super::VIEW_TILES`]
/// tiles around the agent, with its velocities in the top-left corner.
#[derive(Debug, Clone)]
pub struct Platformer {
    config: PlatformerConfig,
    level_index: u64,
    level: PlatformerLevel,
    state: PlatformerState,
    outcome: Outcome,
    renderer: Renderer,
}

impl Platformer {
    /// A platformer on level 0 of its set; an error for an invalid configuration.
    pub fn new(config: PlatformerConfig) -> Result<Self, EnvError> {
        config.validate()?;
        let level = PlatformerLevel::generate(
            config.difficulty,
            config.split.level_seed(config.first_level),
        );
        let state = starting_state(&level);
        let mut renderer = Renderer::new(config.image_side, config.velocity_patch);
        renderer.draw(&level, &state);
        Ok(Self {
            config,
            level_index: 0,
            level,
            state,
            outcome: Outcome::Running,
            renderer,
        })
    }

    pub fn config(&self) -> &PlatformerConfig {
        &self.config
    }

    /// The current level's index in its set (0 is the split's level `first_level`).
    pub fn level_index(&self) -> u64 {
        self.level_index
    }

    /// The seed the current level was generated from; [`super::LevelSplit::of_level_seed`] tells its
    /// split.
    pub fn level_seed(&self) -> u64 {
        self.config
            .split
            .level_seed(self.config.first_level + self.level_index)
    }

    pub fn level(&self) -> &PlatformerLevel {
        &self.level
    }

    pub fn state(&self) -> PlatformerState {
        self.state
    }

    /// How the last step (or reset) left the episode.
    pub fn outcome(&self) -> Outcome {
        self.outcome
    }

    pub fn is_alive(&self) -> bool {
        !self.outcome.is_death()
    }

    /// The centre of the coin.
    pub fn coin(&self) -> (f64, f64) {
        self.level.coin()
    }

    /// Steps taken since the last reset (the state's tick).
    pub fn steps(&self) -> usize {
        self.state.tick
    }

    /// One tick from `state` under `action` in the current level, without touching the
    /// environment: the dynamics [`Env::step`] applies.
    pub fn simulate(&self, state: PlatformerState, action: Action) -> (PlatformerState, Outcome) {
        self.level.simulate(state, action)
    }

    /// Puts the agent in `state` (its tick included, which sets the enemies' places and the
    /// truncation), e.g. to test a situation or compute values over positions; the outcome is
    /// that of being there. An error for a non-finite state or one inside a solid tile.
    pub fn set_state(&mut self, state: PlatformerState) -> Result<(), EnvError> {
        let invalid = |reason: String| {
            Err(EnvError::InvalidConfig {
                what: "platformer state",
                reason,
            })
        };
        if ![state.x, state.y, state.vx, state.vy]
            .iter()
            .all(|v| v.is_finite())
        {
            return invalid(format!(
                "position and velocity must be finite, got {state:?}"
            ));
        }
        if self.level.overlaps_solid(&state) {
            return invalid(format!(
                "the agent at ({}, {}) would overlap a solid tile",
                state.x, state.y
            ));
        }
        self.state = state;
        self.outcome = self.level.outcome(&state);
        self.renderer.draw(&self.level, &self.state);
        Ok(())
    }

    /// Starts level `index` of the configured set; an error naming the set for an index past
    /// its end, so a mistyped level is never silently replaced by another.
    pub fn reset_to_level(&mut self, index: u64) -> Result<Observation, EnvError> {
        if index >= self.config.levels {
            return Err(EnvError::LevelOutOfSet {
                index,
                levels: self.config.levels,
                split: self.config.split.name(),
            });
        }
        self.start_level(index);
        Ok(self.observation())
    }

    /// The current picture as an observation image.
    pub fn frame(&self) -> Frame {
        let side = self.renderer.side();
        Frame {
            height: side,
            width: side,
            channels: 3,
            pixels: self.renderer.pixels().to_vec(),
        }
    }

    /// The current observation, as [`Env::reset`] and [`Env::step`] return it.
    pub fn observation(&self) -> Observation {
        Observation::Image(self.frame())
    }

    fn start_level(&mut self, index: u64) {
        if index != self.level_index {
            self.level_index = index;
            self.level = PlatformerLevel::generate(self.config.difficulty, self.level_seed());
        }
        self.state = starting_state(&self.level);
        self.outcome = Outcome::Running;
        self.renderer.draw(&self.level, &self.state);
    }
}

/// Standing at rest on the level's start, at tick 0.
fn starting_state(level: &PlatformerLevel) -> PlatformerState {
    let (x, y) = level.start();
    PlatformerState {
        grounded: true,
        ..PlatformerState::at_rest(x, y)
    }
}

impl Env for Platformer {
    fn spec(&self) -> EnvSpec {
        let side = self.config.image_side;
        EnvSpec {
            name: format!("platformer-{}", self.config.difficulty.name()),
            observation: ObservationSpace::Image {
                height: side,
                width: side,
                channels: 3,
            },
            action_names: Action::ALL.iter().map(|a| a.name().to_string()).collect(),
            max_episode_steps: Some(self.config.max_steps),
            reward_threshold: None,
        }
    }

    /// Starts level `seed % levels` of the configured set.
    fn reset(&mut self, seed: u64) -> Observation {
        self.start_level(seed % self.config.levels);
        self.observation()
    }

    /// After the episode has ended the game stands still and pays nothing, so the coin is
    /// rewarded once.
    fn step(&mut self, action: usize) -> Step {
        let action = Action::from_index(action).unwrap_or_else(|| {
            panic!(
                "the platformer has actions 0 to {}; got {action}",
                Action::ALL.len() - 1
            )
        });
        let mut reward = 0.0;
        if !self.outcome.is_terminal() {
            (self.state, self.outcome) = self.level.simulate(self.state, action);
            if self.outcome == Outcome::CollectedCoin {
                reward = COIN_REWARD;
            }
            self.renderer.draw(&self.level, &self.state);
        }
        Step {
            observation: self.observation(),
            reward,
            terminated: self.outcome.is_terminal(),
            truncated: self.state.tick >= self.config.max_steps,
        }
    }

    /// The observation picture itself, so figures show exactly what agents see.
    fn render(&self) -> RgbImage {
        let side = self.renderer.side() as u32;
        RgbImage::from_raw(side, side, self.renderer.pixels().to_vec())
            .expect("the renderer's buffer holds side * side RGB pixels")
    }
}
