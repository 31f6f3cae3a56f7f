//! Statistics over seeds and states: 95% Student-t and Welch intervals, the interquartile mean
//! and Spearman's rank correlation.

pub mod rank_correlation;
pub mod statistics;
mod student_t;
