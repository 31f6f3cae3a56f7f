//! PVO's value network and the value-iteration planner that can be its body on grid mazes.

pub(crate) mod value_network;
pub(crate) mod value_planner;
