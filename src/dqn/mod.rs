//! Deep Q-learning (Mnih et al. 2015) with the options the experiments need.
//!
//! One trainer serves every method: the reward it learns from and the value it bootstraps from
//! are plug-ins ([`RewardSource`], [`BootstrapTarget`]), so PRF, CDPR, IFO and PVO reuse this loop
//! instead of forking it.

mod bootstrap;
mod checkpoint;
mod config;
mod lockstep;
mod reward;
mod trainer;

pub use bootstrap::{BootstrapTarget, DoubleQ, MaxTargetQ};
pub use checkpoint::DqnCheckpoint;
pub use config::{DqnConfig, NetworkConfig, TargetUpdate};
pub use lockstep::{LockstepDqn, trains_in_lockstep};
pub use reward::{EnvReward, RewardSource, ScaledReward, StandardisedReward};
pub use trainer::{DqnMonitor, DqnOutcome, DqnTrainer, EvalPoint, build_network, td_targets};
