//! The reinforcement-learning core every trainer shares: the replay buffer, the loop that steps
//! an environment with a policy, the policies themselves, greedy evaluation, exploration
//! schedules and the conversion of observations into network inputs.

pub mod evaluation;
pub mod interaction;
pub mod observations;
pub mod policy;
pub mod replay;
pub mod schedule;
