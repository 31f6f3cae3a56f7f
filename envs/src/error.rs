//! Errors for user-facing inputs of this crate (names, configurations).

/// An environment could not be made from what the user asked for.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    #[error("unknown environment '{name}'; known environments: {known}")]
    UnknownEnv { name: String, known: String },
    /// A configuration value is out of its range; `what` names the configuration.
    #[error("invalid {what}: {reason}")]
    InvalidConfig { what: &'static str, reason: String },
    /// The agent can only be placed on a free cell inside the maze.
    #[error("cell (row {row}, column {col}) is not a free cell of the {size}x{size} maze")]
    NotAFreeCell { row: usize, col: usize, size: usize },
}
