//! Errors for user-facing inputs of this crate (names, configurations, recordings).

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
    /// A level was asked for by an index its configured set does not hold.
    #[error("level {index} is not one of the {levels} {split} levels (indices 0..{levels})")]
    LevelOutOfSet {
        index: u64,
        levels: u64,
        split: &'static str,
    },
    #[error("unknown room colour '{name}'; known colours: {known}")]
    UnknownRoomColour { name: String, known: String },
    /// A speech recording is missing, is not a WAV file, or is cut short.
    #[error("cannot read the recording {file}: {reason}")]
    UnreadableRecording { file: String, reason: String },
    /// A speech recording is not 16-bit integer mono, the one format the goals read.
    #[error("the recording {file} is {found}; speech goals need 16-bit integer mono")]
    UnsupportedRecording { file: String, found: String },
    /// A speech recording is not at the one sample rate the spectrograms assume.
    #[error("the recording {file} is sampled at {found} Hz, not {expected} Hz")]
    WrongSampleRate {
        file: String,
        found: u32,
        expected: u32,
    },
    #[error("the recording {file} has no samples")]
    EmptyRecording { file: String },
}
