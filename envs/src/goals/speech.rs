//! Spoken commands, "Go to the \[colour\] room.", as spectrogram pictures: the speech goals.
//!
//! One recording per colour and voice (made by `assets/speech/make.sh` with espeak-ng and built
//! into the crate), varied as the dissertation's were: a random pitch shift of each sample,
//! here with background noise too.

use super::noise::standard_normal;
use super::pitch::pitch_shift;
use super::recording::{SPEECH_SAMPLE_RATE, parse_wav, read_wav};
use super::spectrogram::{FFT_LEN, HOP, log_spectrogram, spectrogram_image};
use crate::EnvError;
use crate::rooms::RoomColour;
use image::RgbImage;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::path::Path;
use std::sync::OnceLock;

/// The voices of the recordings, the suffixes of their file names (`green_us.wav`, ...).
pub const SPEECH_VOICES: [&str; 3] = ["us", "female", "gb"];
/// The range of a sample's pitch factor: a fifth of an octave down to a third up.
const PITCH_FACTORS: std::ops::Range<f64> = 0.85..1.2;
/// The range of a sample's signal-to-noise ratio, in decibels: from a busy room to a quiet one.
const SNR_DB: std::ops::Range<f64> = 15.0..40.0;

/// The recordings built into the crate, in [`RoomColour::ALL`]'s order, then
/// [`SPEECH_VOICES`]' order.
const EMBEDDED: [(&str, &[u8]); 9] = {
    macro_rules! wav {
        ($name:literal) => {
            (
                $name,
                include_bytes!(concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/assets/speech/",
                    $name,
                    ".wav"
                ))
                .as_slice(),
            )
        };
    }
    [
        wav!("green_us"),
        wav!("green_female"),
        wav!("green_gb"),
        wav!("blue_us"),
        wav!("blue_female"),
        wav!("blue_gb"),
        wav!("yellow_us"),
        wav!("yellow_female"),
        wav!("yellow_gb"),
    ]
};

/// The spoken command of each room colour, in each of the [`SPEECH_VOICES`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpeechCommands {
    /// Indexed by colour (in [`RoomColour::ALL`]'s order), then voice.
    recordings: [Vec<Vec<f32>>; 3],
}

impl SpeechCommands {
    /// The recordings built into the crate, read once.
    pub fn embedded() -> &'static SpeechCommands {
        static EMBEDDED_COMMANDS: OnceLock<SpeechCommands> = OnceLock::new();
        EMBEDDED_COMMANDS.get_or_init(|| {
            Self::from_files(|name| parse_wav(&format!("{name}.wav"), embedded_bytes(name)))
                .expect("the built-in recordings are valid (checked by the tests)")
        })
    }

    /// The recordings `<colour>_<voice>.wav` in `dir`, for every colour and voice (e.g. remade
    /// by `make.sh`); an error naming the first file that is missing or not a 16 kHz 16-bit mono
    /// WAV with samples.
    pub fn load(dir: &Path) -> Result<Self, EnvError> {
        Self::from_files(|name| read_wav(&dir.join(format!("{name}.wav"))))
    }

    fn from_files(
        mut read: impl FnMut(&str) -> Result<Vec<f32>, EnvError>,
    ) -> Result<Self, EnvError> {
        let mut recordings: [Vec<Vec<f32>>; 3] = Default::default();
        for (colour, voices) in RoomColour::ALL.iter().zip(&mut recordings) {
            for voice in SPEECH_VOICES {
                voices.push(read(&format!("{colour}_{voice}"))?);
            }
        }
        Ok(Self { recordings })
    }

    /// The recordings of `colour`'s command, one per voice in [`SPEECH_VOICES`]' order, at
    /// [`super::SPEECH_SAMPLE_RATE`].
    pub fn recordings(&self, colour: RoomColour) -> &[Vec<f32>] {
        &self.recordings[colour as usize]
    }

    /// A sample of `colour`'s command: the recording of a voice drawn from `seed`, pitch
    /// shifted by a factor in 0.85 to 1.2, with white noise 15 to 40 dB below it. The same seed
    /// always gives the same sample, and the same voice, pitch and noise whatever the colour.
    /// Draw train, validation and test samples from disjoint seeds, e.g.
    /// [`crate::maze::MazeSplit::level_seed`]'s.
    pub fn utterance(&self, colour: RoomColour, seed: u64) -> Vec<f32> {
        let mut rng = StdRng::seed_from_u64(seed);
        let voices = self.recordings(colour);
        let recording = &voices[rng.random_range(0..voices.len())];
        let mut samples = pitch_shift(recording, rng.random_range(PITCH_FACTORS));
        let power =
            samples.iter().map(|&s| f64::from(s).powi(2)).sum::<f64>() / samples.len() as f64;
        let snr = rng.random_range(SNR_DB);
        let noise = (power / 10f64.powf(snr / 10.0)).sqrt();
        for sample in &mut samples {
            *sample += (noise * standard_normal(&mut rng)) as f32;
        }
        samples
    }

    /// The speech goal for `colour`: the spectrogram of [`SpeechCommands::utterance`] as a
    /// `side` x `side` grey picture (see [`super::spectrogram_image`]).
    pub fn spectrogram(&self, colour: RoomColour, seed: u64, side: usize) -> RgbImage {
        let utterance = self.utterance(colour, seed);
        spectrogram_image(
            &log_spectrogram(&utterance, FFT_LEN, HOP),
            SPEECH_SAMPLE_RATE as f32,
            side,
        )
    }
}

/// The bytes of the built-in recording `name` (without `.wav`).
fn embedded_bytes(name: &str) -> &'static [u8] {
    EMBEDDED
        .iter()
        .find(|(embedded, _)| *embedded == name)
        .map(|(_, bytes)| *bytes)
        .unwrap_or_else(|| panic!("no built-in recording {name}"))
}
