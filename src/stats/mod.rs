//! Statistics over seeds and states: 95% Student-t and Welch intervals, the interquartile mean
//! and Spearman's rank correlation.

mod named_seed_figures;
pub mod rank_correlation;
pub mod statistics;
mod student_t;

pub(crate) use named_seed_figures::named_seed_figures;
