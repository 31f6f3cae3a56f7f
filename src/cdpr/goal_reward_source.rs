//! A learned cross-domain reward as the foundation DQN's reward plug-in: every stored
//! transition is rewarded by the state it arrives in, in batch on the device.

use super::GoalReward;
use super::reward_cache::RewardCache;
use crate::dqn::RewardSource;
use crate::rl::observations::{enlarge, stack};
use crate::rl::replay::TransitionBatch;
use crate::{Error, Result};
use burn::prelude::*;
use image::RgbImage;
use perceptual_goals_envs::{Env, Observation, ObservationSpace};
use perceptual_goals_models::ObservationBatch;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// `r = (R(s', Ĝ) - shift) / scale` for one goal picture `Ĝ`, encoded once. A learned reward has
/// no set scale (a CDPR's dot products run to tens, an IFO's distances to hundreds), so
/// [`GoalRewardSource::standardised`] can map it to zero mean and unit spread over states the
/// agent reaches by chance, as DQN's tuned steps expect rewards of about one. In episodes that
/// end only by a time limit, as in the rooms mazes, neither the shift nor the positive scale
/// changes which policy is best.
///
/// [`GoalRewardSource::rectified`] keeps only what lies above a threshold, the way the standard
/// reward is 0 outside the goal: a discounting learner otherwise prefers a middling bump near its
/// start to the best-scored room far away.
///
/// The learner may see its maze drawn smaller than the reward's pictures (one pixel per cell,
/// for the rooms DQN's centred MLP, where the reward takes three):
/// [`GoalRewardSource::for_states`] then enlarges states before the reward scores them. Each
/// distinct state is scored once: a maze shows one picture per free cell.
pub struct GoalRewardSource<R: GoalReward> {
    reward: R,
    goal: Tensor<2>,
    shift: f32,
    scale: f32,
    /// Rewards at or below this (after the shift and scale) are 0; those above it, the excess.
    threshold: Option<f32>,
    /// Each state pixel becomes an `enlargement x enlargement` block of the reward's picture.
    enlargement: usize,
    /// Raw rewards of the states seen so far.
    cache: RewardCache,
}

impl<R: GoalReward> GoalRewardSource<R> {
    /// `context` is the agent's maze at its start (see [`GoalReward::encode_goal`]); an error if
    /// a picture is not the size the reward takes. Rewards are the raw `R(s', Ĝ)`.
    pub fn new(reward: R, goal: &RgbImage, context: &RgbImage, device: &Device) -> Result<Self> {
        let goal = reward.encode_goal(goal, context, device)?;
        Ok(Self {
            reward,
            goal,
            shift: 0.0,
            scale: 1.0,
            threshold: None,
            enlargement: 1,
            cache: RewardCache::default(),
        })
    }

    /// For an environment of one's own that shows RGB pictures, of the reward's state size or a
    /// whole fraction of it (see [`GoalRewardSource::for_states`]): the context is the picture
    /// `env.reset(seed)` shows. An error naming the environment when its observations are not
    /// RGB pictures, and both sizes when they do not fit the reward's.
    pub fn for_env(
        reward: R,
        goal: &RgbImage,
        env: &mut dyn Env,
        seed: u64,
        device: &Device,
    ) -> Result<Self> {
        let spec = env.spec();
        let not_rgb = || {
            Error::Config(format!(
                "{} does not show RGB pictures ({:?}), and a learned goal reward scores pictures",
                spec.name, spec.observation
            ))
        };
        let ObservationSpace::Image {
            height,
            width,
            channels: 3,
        } = spec.observation
        else {
            return Err(not_rgb());
        };
        let factor = whole_factor(reward.picture_size(), height, width)?;
        let start = match env.reset(seed) {
            Observation::Image(frame) => {
                RgbImage::from_raw(width as u32, height as u32, frame.pixels)
            }
            Observation::Vector(_) => None,
        }
        .ok_or_else(not_rgb)?;
        let f = factor as u32;
        let context = RgbImage::from_fn(start.width() * f, start.height() * f, |x, y| {
            *start.get_pixel(x / f, y / f)
        });
        Self::new(reward, goal, &context, device)?.for_states(height, width)
    }

    /// For states of `height x width` pixels, a whole fraction of the reward's picture size:
    /// each state pixel is repeated into a block first, which turns a maze drawn one pixel per
    /// cell into exactly the maze drawn at the reward's pixels per cell. An error naming both
    /// sizes otherwise. Call it before [`GoalRewardSource::standardised`].
    pub fn for_states(mut self, height: usize, width: usize) -> Result<Self> {
        self.enlargement = whole_factor(self.reward.picture_size(), height, width)?;
        Ok(self)
    }

    /// Rewards standardised by their mean and standard deviation over `states`
    /// (`[n, 3, height, width]` as the learner stores them, e.g. a random walk's); an error if
    /// the reward is the same, or not finite, on all of them.
    pub fn standardised(mut self, states: Tensor<4>) -> Result<Self> {
        let raw = self.raw(states);
        let mean = raw.clone().mean().into_scalar::<f32>();
        let spread = (raw - mean)
            .powf_scalar(2.0)
            .mean()
            .sqrt()
            .into_scalar::<f32>();
        if !(spread.is_finite() && spread > 1e-6) {
            return Err(Error::Model(format!(
                "the learned reward cannot be standardised: its spread over the calibration states is {spread}"
            )));
        }
        self.shift = mean;
        self.scale = spread;
        Ok(self)
    }

    /// Rewards `max(0, r - threshold)`, `r` as [`GoalRewardSource::standardised`] makes it (so a
    /// threshold of 1 rewards only states scored more than a standard deviation above chance
    /// ones); an error for a threshold that is not finite.
    pub fn rectified(mut self, threshold: f32) -> Result<Self> {
        if !threshold.is_finite() {
            return Err(Error::Config(format!(
                "a learned reward's threshold must be finite, got {threshold}"
            )));
        }
        self.threshold = Some(threshold);
        Ok(self)
    }

    /// `R(s', Ĝ)` of `states` as the learner stores them.
    fn raw(&self, states: Tensor<4>) -> Tensor<1> {
        self.reward
            .rewards(enlarge(states, self.enlargement), &self.goal)
    }

    /// The reward of `states` as the learner gets it, computed once per distinct picture.
    fn of(&mut self, states: Tensor<4>) -> Tensor<1> {
        let Self {
            reward,
            goal,
            enlargement,
            cache,
            ..
        } = self;
        let raw = cache.rewards(states, |new| {
            reward.rewards(enlarge(new, *enlargement), goal)
        });
        let standardised = (raw - self.shift) / self.scale;
        match self.threshold {
            Some(threshold) => (standardised - threshold).clamp_min(0.0),
            None => standardised,
        }
    }
}

/// The factor that enlarges `height x width` states to the reward's `(height, width)` pictures;
/// an error naming both sizes when there is no whole one.
fn whole_factor(
    (reward_height, reward_width): (usize, usize),
    height: usize,
    width: usize,
) -> Result<usize> {
    let factor = reward_height.checked_div(height).unwrap_or(0);
    if factor == 0 || height * factor != reward_height || width * factor != reward_width {
        return Err(Error::Config(format!(
            "states of {width}x{height} pixels do not enlarge by a whole factor to the \
             {reward_width}x{reward_height} pictures this reward takes"
        )));
    }
    Ok(factor)
}

/// The pictures of `steps` uniformly random moves in `env` (a new episode from seed
/// `seed + k` whenever one ends), as `[steps, 3, height, width]`: the states an agent reaches by
/// chance, to standardise a learned reward on. An error if `env` does not show RGB pictures.
pub fn random_walk_pictures(
    env: &mut dyn Env,
    steps: usize,
    seed: u64,
    device: &Device,
) -> Result<Tensor<4>> {
    let spec = env.spec();
    let mut rng = StdRng::seed_from_u64(seed);
    let mut episodes = 0;
    env.reset(seed);
    let mut seen = Vec::with_capacity(steps);
    for _ in 0..steps {
        let step = env.step(rng.random_range(0..spec.num_actions()));
        if step.done() {
            episodes += 1;
            env.reset(seed.wrapping_add(episodes));
        }
        seen.push(step.observation);
    }
    match stack(&seen, spec.observation, device) {
        Some(ObservationBatch::Image(pictures)) if pictures.dims()[1] == 3 => Ok(pictures),
        _ => Err(Error::Config(format!(
            "{} does not show RGB pictures ({:?})",
            spec.name, spec.observation
        ))),
    }
}

impl<R: GoalReward> RewardSource for GoalRewardSource<R> {
    fn rewards(&mut self, batch: &TransitionBatch) -> Tensor<1> {
        match &batch.next_observations {
            ObservationBatch::Image(states) => self.of(states.clone()),
            ObservationBatch::Vector(_) => {
                unreachable!(
                    "a learned goal reward scores pictures; for_env refuses other observations"
                )
            }
        }
    }
}
