//! Reading the spoken commands: 16-bit mono WAV files at one sample rate.

use crate::EnvError;
use hound::{SampleFormat, WavReader};
use std::io::Cursor;
use std::path::Path;

/// The one sample rate of the speech recordings, in Hz, so a spectrogram's rows always mean the
/// same frequencies.
pub const SPEECH_SAMPLE_RATE: u32 = 16_000;

/// The samples of the WAV file at `path`, scaled to [-1, 1); an error naming the file when it
/// cannot be read or is not 16-bit mono at [`SPEECH_SAMPLE_RATE`] with at least one sample.
pub fn read_wav(path: &Path) -> Result<Vec<f32>, EnvError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| EnvError::UnreadableRecording {
        file: file.clone(),
        reason: error.to_string(),
    })?;
    parse_wav(&file, &bytes)
}

/// The samples of the WAV file held in `bytes`, as [`read_wav`]; `file` names it in errors.
pub fn parse_wav(file: &str, bytes: &[u8]) -> Result<Vec<f32>, EnvError> {
    let unreadable = |error: hound::Error| EnvError::UnreadableRecording {
        file: file.to_string(),
        reason: error.to_string(),
    };
    let reader = WavReader::new(Cursor::new(bytes)).map_err(unreadable)?;
    let spec = reader.spec();
    if spec.channels != 1 || spec.bits_per_sample != 16 || spec.sample_format != SampleFormat::Int {
        let format = match spec.sample_format {
            SampleFormat::Int => "integer",
            SampleFormat::Float => "float",
        };
        return Err(EnvError::UnsupportedRecording {
            file: file.to_string(),
            found: format!(
                "{}-bit {format} with {} channels",
                spec.bits_per_sample, spec.channels
            ),
        });
    }
    if spec.sample_rate != SPEECH_SAMPLE_RATE {
        return Err(EnvError::WrongSampleRate {
            file: file.to_string(),
            found: spec.sample_rate,
            expected: SPEECH_SAMPLE_RATE,
        });
    }
    let samples = reader
        .into_samples::<i16>()
        .map(|sample| sample.map(|s| f32::from(s) / 32768.0))
        .collect::<Result<Vec<f32>, _>>()
        .map_err(unreadable)?;
    if samples.is_empty() {
        return Err(EnvError::EmptyRecording {
            file: file.to_string(),
        });
    }
    Ok(samples)
}
