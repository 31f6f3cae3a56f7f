//! The library's error type: every bad input ends here with a message that names the problem.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Env(#[from] perceptual_goals_envs::EnvError),
    #[error("{path}: {message}")]
    Data { path: PathBuf, message: String },
    /// The message carries the OS error, so the OS error is not also this error's source: a
    /// printed chain would show it twice.
    #[error("{path}: {error}")]
    Io {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("invalid configuration: {0}")]
    Config(String),
    #[error("training diverged: {0}")]
    Diverged(String),
    #[error("{0}")]
    Model(String),
    /// A unit of a full run was not started because its estimate passes the stretch's time
    /// budget: the run stops here, every finished unit recorded.
    #[error("unit {unit} would end past the time budget")]
    OutOfBudget { unit: String },
}

impl Error {
    /// A problem with the contents of a data file.
    pub fn data(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Error::Data {
            path: path.into(),
            message: message.into(),
        }
    }

    /// An I/O failure on a path.
    pub fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error,
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
