//! PRF: perceptual reward functions (dissertation ch. 4).
//!
//! The reward is how much the agent's picture looks like the goal's:
//! `F(T_A, T_G) = e^{-||H(T_A) - H(T_G)||^2}` over HOG features ([`PerceptualReward`]). `T_A`
//! is the agent's mirror state (a direct task descriptor) or the motion template of its episode
//! ([`MotionTemplate`], [`MotionTemplateObservation`]); `T_G` may come from another domain
//! altogether, here videos of a human face. Both rewards are env wrappers
//! ([`PerceptualRewardEnv`]), so the foundation's DQN trains on them unchanged. The chapter's
//! experiment, a robot face learning expressions, is `experiments::prf`.

mod episode_log;
mod motion_observation;
mod motion_template;
mod perceptual_reward;
mod perceptual_reward_env;

pub use episode_log::{EpisodeLog, EpisodeRecord};
pub use motion_observation::{MotionTemplateObservation, grey_image};
pub use motion_template::{DurationUnits, MotionTemplate, MotionTemplateConfig};
pub use perceptual_reward::{Cropping, PerceptualReward, Template};
pub use perceptual_reward_env::PerceptualRewardEnv;
