//! The cross-domain goals of the rooms task (chapter 5): pictures from outside the maze that name
//! a room by its colour. A handshape fingerspells the colour's first letter
//! ([`handshape_image`]); a spectrogram shows the spoken command "Go to the \[colour\] room."
//! ([`SpeechCommands::spectrogram`]).
//!
//! Both are RGB pictures of any side (give them the maze observation's), drawn from a seed with
//! the variation a dataset has; the same seed always gives the same picture. Seeds of
//! [`crate::maze::MazeSplit::level_seed`] keep training, validation and test samples apart.
//! Neither shares a colour with the maze pictures: handshapes are warm, spectrograms grey.

mod backdrop;
mod hand_style;
mod handshape;
mod noise;
mod pitch;
mod recording;
mod spectrogram;
mod speech;

pub use handshape::handshape_image;
pub use pitch::pitch_shift;
pub use recording::{SPEECH_SAMPLE_RATE, parse_wav, read_wav};
pub use spectrogram::{DYNAMIC_RANGE_DB, FFT_LEN, HOP, log_spectrogram, spectrogram_image};
pub use speech::{SPEECH_VOICES, SpeechCommands};
