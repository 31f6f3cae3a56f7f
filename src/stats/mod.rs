//! Statistics over seeds and states: 95% bootstrap intervals, the interquartile mean and
//! Spearman's rank correlation.

pub mod rank_correlation;
pub mod statistics;
