//! The cross-domain goals (handshapes and spoken commands) through the public interface.

use hound::{SampleFormat, WavSpec, WavWriter};
use perceptual_goals_envs::goals::{
    FFT_LEN, HOP, SPEECH_SAMPLE_RATE, SPEECH_VOICES, SpeechCommands, handshape_image,
    log_spectrogram, pitch_shift, read_wav,
};
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_envs::rooms::MAZE_COLOURS;
use perceptual_goals_envs::{EnvError, RgbImage, RoomColour};
use std::path::{Path, PathBuf};

const SIDE: usize = 60;

/// Mean absolute difference of two same-sized pictures, per channel value.
fn distance(a: &RgbImage, b: &RgbImage) -> f64 {
    let (a, b) = (a.as_raw(), b.as_raw());
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(&x, &y)| f64::from(x.abs_diff(y)))
        .sum::<f64>()
        / a.len() as f64
}

/// A picture's values less their mean, over their standard deviation: its pattern, whatever its
/// brightness and contrast.
fn standardised(picture: &RgbImage) -> Vec<f64> {
    let values: Vec<f64> = picture.as_raw().iter().map(|&v| f64::from(v)).collect();
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64;
    let deviation = variance.sqrt().max(1e-9);
    values.iter().map(|v| (v - mean) / deviation).collect()
}

fn mean_abs_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f64>() / a.len() as f64
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
}

/// The colour is what a colour's pictures have in common: (1) on average two pictures of
/// different colours are further apart than two of one colour (standardised mean pixel
/// distance), and (2) the nearest of the colours' mean training pictures names the colour of
/// unseen validation pictures at least `min_accuracy` of the time (chance is 1/3).
fn assert_colours_separate(
    picture: impl Fn(RoomColour, u64) -> RgbImage,
    train: u64,
    test: u64,
    min_accuracy: f64,
) {
    let samples = |split: MazeSplit, count: u64| -> Vec<Vec<Vec<f64>>> {
        RoomColour::ALL
            .iter()
            .map(|&colour| {
                (0..count)
                    .map(|i| standardised(&picture(colour, split.level_seed(i))))
                    .collect()
            })
            .collect()
    };
    let (train, test) = (
        samples(MazeSplit::Train, train),
        samples(MazeSplit::Validation, test),
    );

    let (mut within, mut between) = (Vec::new(), Vec::new());
    for (ci, colour_i) in test.iter().enumerate() {
        for (cj, colour_j) in test.iter().enumerate().skip(ci) {
            for (i, a) in colour_i.iter().enumerate() {
                for b in colour_j.iter().skip(if ci == cj { i + 1 } else { 0 }) {
                    let d = mean_abs_difference(a, b);
                    if ci == cj {
                        within.push(d)
                    } else {
                        between.push(d)
                    }
                }
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (within, between) = (mean(&within), mean(&between));
    assert!(
        between > within,
        "{between} between colours, {within} within one"
    );

    let means: Vec<Vec<f64>> = train
        .iter()
        .map(|pictures| {
            let mut mean = vec![0.0; pictures[0].len()];
            for picture in pictures {
                for (m, p) in mean.iter_mut().zip(picture) {
                    *m += p / pictures.len() as f64;
                }
            }
            mean
        })
        .collect();
    let mut right = 0;
    for (colour, pictures) in test.iter().enumerate() {
        for picture in pictures {
            let nearest = (0..means.len())
                .min_by(|&a, &b| {
                    squared_distance(picture, &means[a])
                        .total_cmp(&squared_distance(picture, &means[b]))
                })
                .unwrap();
            right += usize::from(nearest == colour);
        }
    }
    let accuracy = right as f64 / (3 * test[0].len()) as f64;
    assert!(accuracy >= min_accuracy, "nearest-mean accuracy {accuracy}");
}

#[test]
fn handshapes_are_the_same_for_a_seed_and_differ_between_seeds() {
    for colour in RoomColour::ALL {
        let picture = handshape_image(colour, 11, SIDE);
        assert_eq!(picture.dimensions(), (60, 60));
        assert_eq!(picture, handshape_image(colour, 11, SIDE));
        for other in 12..20 {
            assert!(distance(&picture, &handshape_image(colour, other, SIDE)) > 5.0);
        }
        assert_eq!(handshape_image(colour, 3, 84).dimensions(), (84, 84));
    }
    // A seed shows the same backdrop and hand for every letter; only the shape differs.
    let g = handshape_image(RoomColour::Green, 5, SIDE);
    let b = handshape_image(RoomColour::Blue, 5, SIDE);
    assert!(distance(&g, &b) > 2.0);
}

#[test]
fn a_mid_grey_hand_on_a_saturated_backdrop_is_still_drawn() {
    // Seed 699's green hand once made the backdrop search loop for ever.
    let picture = handshape_image(RoomColour::Green, 699, SIDE);
    assert_eq!(picture.dimensions(), (SIDE as u32, SIDE as u32));
}

#[test]
fn handshape_letters_differ_more_than_samples_of_one_letter() {
    assert_colours_separate(
        |colour, seed| handshape_image(colour, seed, SIDE),
        200,
        40,
        0.5,
    );
}

#[test]
fn handshape_pixels_are_never_maze_colours() {
    for colour in RoomColour::ALL {
        for seed in 0..100 {
            let picture = handshape_image(colour, seed, SIDE);
            for pixel in picture.pixels() {
                assert!(!MAZE_COLOURS.contains(pixel), "seed {seed}: {pixel:?}");
                let [r, g, b] = pixel.0;
                assert!(r > g && g > b, "seed {seed}: {pixel:?} is not warm");
            }
        }
    }
}

#[test]
fn the_built_in_recordings_load_and_match_the_asset_files() {
    let embedded = SpeechCommands::embedded();
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/speech");
    assert_eq!(&SpeechCommands::load(&assets).unwrap(), embedded);
    for colour in RoomColour::ALL {
        let recordings = embedded.recordings(colour);
        assert_eq!(recordings.len(), SPEECH_VOICES.len());
        for recording in recordings {
            // "Go to the <colour> room." takes about a second.
            let seconds = recording.len() as f64 / f64::from(SPEECH_SAMPLE_RATE);
            assert!((0.7..2.0).contains(&seconds), "{colour}: {seconds} s");
            assert!(recording.iter().any(|s| s.abs() > 0.1));
        }
    }
}

#[test]
fn spectrograms_have_the_asked_size_and_are_grey() {
    let speech = SpeechCommands::embedded();
    for side in [SIDE, 48, 84] {
        let picture = speech.spectrogram(RoomColour::Yellow, 2, side);
        assert_eq!(picture.dimensions(), (side as u32, side as u32));
        assert!(
            picture
                .pixels()
                .all(|p| p.0[0] == p.0[1] && p.0[1] == p.0[2])
        );
        assert!(picture.pixels().all(|p| !MAZE_COLOURS.contains(p)));
        assert!(picture.pixels().any(|p| p.0[0] == 255));
    }
    assert_eq!(
        speech.spectrogram(RoomColour::Blue, 9, SIDE),
        speech.spectrogram(RoomColour::Blue, 9, SIDE)
    );
}

#[test]
fn pitch_shifted_samples_differ_from_each_other() {
    let speech = SpeechCommands::embedded();
    let samples: Vec<Vec<f32>> = (0..10)
        .map(|seed| speech.utterance(RoomColour::Green, seed))
        .collect();
    assert_eq!(samples[3], speech.utterance(RoomColour::Green, 3));
    let lengths: std::collections::HashSet<usize> = samples.iter().map(Vec::len).collect();
    assert!(
        lengths.len() >= 8,
        "pitch shifts change the lengths: {lengths:?}"
    );
    let recording = &speech.recordings(RoomColour::Green)[0];
    let (low, high) = (pitch_shift(recording, 0.85), pitch_shift(recording, 1.2));
    assert!(low.len() > recording.len() && high.len() < recording.len());
    let pictures: Vec<RgbImage> = (0..10)
        .map(|seed| speech.spectrogram(RoomColour::Green, seed, SIDE))
        .collect();
    for i in 0..10 {
        for j in i + 1..10 {
            assert!(distance(&pictures[i], &pictures[j]) > 1.0, "{i} {j}");
        }
    }
}

#[test]
fn the_three_commands_spectrograms_differ() {
    let speech = SpeechCommands::embedded();
    for seed in 0..5 {
        let pictures: Vec<RgbImage> = RoomColour::ALL
            .iter()
            .map(|&c| speech.spectrogram(c, seed, SIDE))
            .collect();
        for i in 0..3 {
            for j in i + 1..3 {
                assert!(distance(&pictures[i], &pictures[j]) > 5.0, "seed {seed}");
            }
        }
    }
    assert_colours_separate(
        |colour, seed| speech.spectrogram(colour, seed, SIDE),
        60,
        30,
        0.9,
    );
    // The log spectrogram has one frame per hop and a level per frequency bin.
    let recording = &speech.recordings(RoomColour::Blue)[1];
    let spectrogram = log_spectrogram(recording, FFT_LEN, HOP);
    assert_eq!(spectrogram.len(), (recording.len() - FFT_LEN) / HOP + 1);
    assert!(
        spectrogram
            .iter()
            .all(|frame| frame.len() == FFT_LEN / 2 + 1)
    );
}

/// A folder of its own under the system's temporary folder, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("rooms-goals-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn write_wav(path: &Path, sample_rate: u32, channels: u16, samples: usize) {
    let spec = WavSpec {
        channels,
        sample_rate,
        bits_per_sample: 16,
        sample_format: SampleFormat::Int,
    };
    let mut writer = WavWriter::create(path, spec).unwrap();
    for i in 0..samples * usize::from(channels) {
        writer.write_sample((i % 100) as i16 * 100).unwrap();
    }
    writer.finalize().unwrap();
}

#[test]
fn bad_recordings_are_errors_naming_the_file_and_the_problem() {
    let dir = TempDir::new("bad");
    let good = dir.0.join("good.wav");
    write_wav(&good, SPEECH_SAMPLE_RATE, 1, 800);
    assert_eq!(read_wav(&good).unwrap().len(), 800);

    let fast = dir.0.join("fast.wav");
    write_wav(&fast, 22_050, 1, 800);
    let error = read_wav(&fast).unwrap_err();
    assert!(
        matches!(
            error,
            EnvError::WrongSampleRate {
                found: 22_050,
                expected: 16_000,
                ..
            }
        ),
        "{error:?}"
    );
    assert!(error.to_string().contains("fast.wav") && error.to_string().contains("22050 Hz"));

    let empty = dir.0.join("empty.wav");
    write_wav(&empty, SPEECH_SAMPLE_RATE, 1, 0);
    let error = read_wav(&empty).unwrap_err();
    assert!(
        matches!(error, EnvError::EmptyRecording { .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("empty.wav") && error.to_string().contains("no samples"));

    let stereo = dir.0.join("stereo.wav");
    write_wav(&stereo, SPEECH_SAMPLE_RATE, 2, 100);
    let error = read_wav(&stereo).unwrap_err();
    assert!(
        matches!(error, EnvError::UnsupportedRecording { .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("2 channels"));

    let garbage = dir.0.join("garbage.wav");
    std::fs::write(&garbage, b"not a wav file at all").unwrap();
    let error = read_wav(&garbage).unwrap_err();
    assert!(
        matches!(error, EnvError::UnreadableRecording { .. }),
        "{error:?}"
    );
    assert!(error.to_string().contains("garbage.wav"));

    let missing = read_wav(&dir.0.join("missing.wav")).unwrap_err();
    assert!(matches!(missing, EnvError::UnreadableRecording { .. }));
    assert!(missing.to_string().contains("missing.wav"));
}

#[test]
fn loading_a_folder_names_the_first_missing_or_bad_recording() {
    let dir = TempDir::new("load");
    let error = SpeechCommands::load(&dir.0).unwrap_err();
    assert!(error.to_string().contains("green_us.wav"), "{error}");
    for colour in RoomColour::ALL {
        for voice in SPEECH_VOICES {
            let path = dir.0.join(format!("{colour}_{voice}.wav"));
            write_wav(&path, SPEECH_SAMPLE_RATE, 1, 4000);
        }
    }
    let loaded = SpeechCommands::load(&dir.0).unwrap();
    assert_eq!(loaded.recordings(RoomColour::Blue)[2].len(), 4000);
    write_wav(&dir.0.join("blue_female.wav"), 44_100, 1, 4000);
    let error = SpeechCommands::load(&dir.0).unwrap_err();
    assert!(matches!(error, EnvError::WrongSampleRate { .. }));
    assert!(error.to_string().contains("blue_female.wav"), "{error}");
}
