//! Errors for user-facing inputs of this crate (names, configurations).

/// An environment could not be made from what the user asked for.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    #[error("unknown environment '{name}'; known environments: {known}")]
    UnknownEnv { name: String, known: String },
}
