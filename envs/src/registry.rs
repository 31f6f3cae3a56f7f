//! Makes environments by name, with their standard wrappers.

use crate::{Acrobot, CartPole, Env, EnvError, TimeLimit};

/// Every name [`make`] accepts.
pub const ENV_NAMES: &[&str] = &["cartpole", "acrobot"];

/// The named environment, wrapped in its Gymnasium time limit (500 steps for both v1 tasks).
pub fn make(name: &str) -> Result<Box<dyn Env>, EnvError> {
    match name {
        "cartpole" | "CartPole-v1" => Ok(Box::new(TimeLimit::new(CartPole::new(), 500))),
        "acrobot" | "Acrobot-v1" => Ok(Box::new(TimeLimit::new(Acrobot::new(), 500))),
        _ => Err(EnvError::UnknownEnv {
            name: name.to_string(),
            known: ENV_NAMES.join(", "),
        }),
    }
}
