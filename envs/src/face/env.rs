//! The robot face environment: the agent moves its face with action units towards an
//! expression and sees its own face.

use super::robot::{render_robot_face, robot_picture};
use super::{Expression, FaceAction, FaceConfig, FaceState};
use crate::{Env, EnvError, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};

/// A simulated Kobian face (the dissertation's chapter 4). Each episode starts from the neutral
/// face; each step applies one of 15 actions (a no-op or an [`super::ActionUnit`]); the episode
/// terminates after [`FaceConfig::episode_steps`]. The task is a finite one, making a face in
/// ten moves, not a time limit on an endless one: learners must not value moves past the end
/// (bootstrapping past it would make every Q-value about 100 rewards large, and the small
/// differences between faces hard to learn).
///
/// The reward is the *standard reward* of the expression's goal state
/// ([`FaceState::standard_reward`]); perceptual rewards replace it outside. The observation is
/// the mirror state: the face as a one-channel `size x size` grayscale image.
#[derive(Debug, Clone)]
pub struct RobotFace {
    config: FaceConfig,
    expression: Expression,
    goal: FaceState,
    state: FaceState,
    steps: usize,
}

impl RobotFace {
    /// A neutral face learning `expression`; an error for an invalid configuration.
    pub fn new(config: FaceConfig, expression: Expression) -> Result<Self, EnvError> {
        config.validate()?;
        Ok(Self {
            config,
            expression,
            goal: expression.goal_state(),
            state: FaceState::NEUTRAL,
            steps: 0,
        })
    }

    pub fn config(&self) -> &FaceConfig {
        &self.config
    }

    pub fn expression(&self) -> Expression {
        self.expression
    }

    /// The goal of the standard reward, [`Expression::goal_state`].
    pub fn goal(&self) -> &FaceState {
        &self.goal
    }

    pub fn state(&self) -> &FaceState {
        &self.state
    }

    /// Puts the face in any state (clamped to the bounds), e.g. to render or score a goal; the
    /// step count is left as it is.
    pub fn set_state(&mut self, state: FaceState) {
        self.state = state.clamped();
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The current observation, as [`Env::reset`] and [`Env::step`] return it.
    pub fn observation(&self) -> Observation {
        Observation::Image(Frame::from_gray(&render_robot_face(
            &self.state,
            self.config.size,
        )))
    }
}

impl Env for RobotFace {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: format!("face-{}", self.expression.name()),
            observation: ObservationSpace::Image {
                height: self.config.size,
                width: self.config.size,
                channels: 1,
            },
            action_names: FaceAction::ALL
                .iter()
                .map(|a| a.name().to_string())
                .collect(),
            max_episode_steps: Some(self.config.episode_steps),
            reward_threshold: None,
        }
    }

    /// Back to the neutral face; every episode starts the same, so the seed is not used.
    fn reset(&mut self, _seed: u64) -> Observation {
        self.state = FaceState::NEUTRAL;
        self.steps = 0;
        self.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        let action = FaceAction::from_index(action).unwrap_or_else(|| {
            panic!("the face has actions 0 (no-op) to 14 (action units); got {action}")
        });
        if let FaceAction::Unit(unit) = action {
            self.state.apply(unit);
        }
        self.steps += 1;
        Step {
            observation: self.observation(),
            reward: self.state.standard_reward(&self.goal),
            terminated: self.steps >= self.config.episode_steps,
            truncated: false,
        }
    }

    /// The observation's grey replicated into RGB, so templates and figures show exactly what
    /// the agent sees.
    fn render(&self) -> RgbImage {
        robot_picture(&self.state, self.config.size)
    }
}
