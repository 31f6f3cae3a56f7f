//! PVO's value network, the value-iteration planner that can be its body on grid mazes, and
//! the MLP that is its body on vector states.

pub(crate) mod value_mlp;
pub(crate) mod value_network;
pub(crate) mod value_planner;
