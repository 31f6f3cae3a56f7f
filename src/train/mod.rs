//! What every training shares: burn's `Learner` glue (dashboard, checkpoints, resumption), the
//! optimiser settings of the dissertation's code, and seeded randomness.

pub mod adam;
pub mod learner;
pub mod seeding;
