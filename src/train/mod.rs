//! What every training shares: burn's `Learner` glue (dashboard, checkpoints, resumption), the
//! optimiser settings of the dissertation's code, Adam in one pass over host memory, and seeded
//! randomness.

pub mod adam;
mod host_adam;
pub mod learner;
pub mod seeding;

pub use host_adam::HostAdam;
