//! Spectrograms: how loud each frequency is over time, as a picture a convolutional tower can
//! take, after the spoken-caption networks the dissertation's CDPR follows.

use image::{Rgb, RgbImage};
use realfft::RealFftPlanner;
use std::f32::consts::TAU;

/// The STFT's window: 512 samples, 32 ms at 16 kHz, long enough to resolve a voice's harmonics.
pub const FFT_LEN: usize = 512;
/// Samples between STFT frames: 8 ms at 16 kHz, a quarter window.
pub const HOP: usize = 128;
/// Loudness below the picture's loudest by more than this, in decibels, shows black.
pub const DYNAMIC_RANGE_DB: f32 = 70.0;
/// Added to magnitudes before the logarithm, so silence is a finite (very low) level.
const FLOOR: f32 = 1e-7;

/// The log-magnitude short-time Fourier transform of `samples`: one row per frame of `fft_len`
/// samples (Hann window), frames `hop` apart, each of `fft_len / 2 + 1` levels in decibels from
/// 0 Hz up to half the sample rate. A signal shorter than a window is zero-padded to one frame.
/// Panics for an odd or zero `fft_len` or a zero `hop`, bugs of the caller.
pub fn log_spectrogram(samples: &[f32], fft_len: usize, hop: usize) -> Vec<Vec<f32>> {
    assert!(
        fft_len > 0 && fft_len.is_multiple_of(2) && hop > 0,
        "an STFT needs an even window and a hop, got {fft_len} and {hop}"
    );
    let fft = RealFftPlanner::<f32>::new().plan_fft_forward(fft_len);
    // The periodic Hann window, which overlaps-adds to a constant at quarter-window hops.
    let window: Vec<f32> = (0..fft_len)
        .map(|i| 0.5 - 0.5 * (TAU * i as f32 / fft_len as f32).cos())
        .collect();
    let frames = samples.len().saturating_sub(fft_len) / hop + 1;
    let mut input = fft.make_input_vec();
    let mut spectrum = fft.make_output_vec();
    (0..frames)
        .map(|frame| {
            for (i, slot) in input.iter_mut().enumerate() {
                *slot = samples.get(frame * hop + i).copied().unwrap_or(0.0) * window[i];
            }
            fft.process(&mut input, &mut spectrum)
                .expect("the buffers come from the plan");
            spectrum
                .iter()
                .map(|bin| 20.0 * (bin.norm() + FLOOR).log10())
                .collect()
        })
        .collect()
}

/// A `side` x `side` grey picture (the level copied to all three channels) of a log spectrogram
/// of a signal sampled at `sample_rate` Hz: time runs left to right over the whole width,
/// frequency bottom to top over the whole height on the mel scale, each pixel the mean level of
/// the frames and frequencies it covers. On the mel scale half the rows show the frequencies
/// below about 1.8 kHz, where vowels have their first formant and most have their second; on a
/// linear scale those get a fifth of the rows. The loudest pixel is white and those
/// [`DYNAMIC_RANGE_DB`] or more below it black, so the picture does not depend on how loud the
/// recording is. Panics for an empty spectrogram.
pub fn spectrogram_image(spectrogram: &[Vec<f32>], sample_rate: f32, side: usize) -> RgbImage {
    assert!(
        !spectrogram.is_empty() && !spectrogram[0].is_empty(),
        "an empty spectrogram has no picture"
    );
    let columns = area_weights(spectrogram.len(), side);
    let rows = mel_weights(spectrogram[0].len(), f64::from(sample_rate), side);
    // Pool over time first (side columns of every frequency), then over frequency.
    let pooled_time: Vec<Vec<f32>> = columns
        .iter()
        .map(|weights| {
            (0..spectrogram[0].len())
                .map(|bin| weights.iter().map(|&(f, w)| w * spectrogram[f][bin]).sum())
                .collect()
        })
        .collect();
    let pooled: Vec<Vec<f32>> = pooled_time
        .iter()
        .map(|column| {
            rows.iter()
                .map(|weights| weights.iter().map(|&(b, w)| w * column[b]).sum())
                .collect()
        })
        .collect();
    let loudest = pooled.iter().flatten().copied().fold(f32::MIN, f32::max);
    let side = side as u32;
    RgbImage::from_fn(side, side, |x, y| {
        // Row 0 is the top of the picture, the highest frequency.
        let level = pooled[x as usize][(side - 1 - y) as usize];
        let shade = (1.0 - (loudest - level) / DYNAMIC_RANGE_DB).clamp(0.0, 1.0);
        let grey = (shade * 255.0).round() as u8;
        Rgb([grey; 3])
    })
}

/// For each of `outputs` equal cells over `inputs` equal cells, the inputs it overlaps and the
/// shares of its width they cover (summing to 1): an area-weighted mean that shrinks or
/// stretches a row of values to any length.
fn area_weights(inputs: usize, outputs: usize) -> Vec<Vec<(usize, f32)>> {
    let width = inputs as f64 / outputs as f64;
    let edges: Vec<f64> = (0..=outputs).map(|o| o as f64 * width).collect();
    band_weights(&edges, inputs)
}

/// The mel scale (O'Shaughnessy's formula): equal steps in mel sound equally far apart.
fn mel(hz: f64) -> f64 {
    2595.0 * (1.0 + hz / 700.0).log10()
}

fn mel_to_hz(mel: f64) -> f64 {
    700.0 * (10f64.powf(mel / 2595.0) - 1.0)
}

/// [`band_weights`] for `outputs` bands of equal width on the mel scale over the `bins`
/// frequency bins of an STFT of a signal at `sample_rate` (bin `i` centred on
/// `i * sample_rate / (2 * (bins - 1))` Hz). A low band narrower than a bin takes that bin's
/// level.
fn mel_weights(bins: usize, sample_rate: f64, outputs: usize) -> Vec<Vec<(usize, f32)>> {
    if bins < 2 {
        return area_weights(bins, outputs);
    }
    let bin_hz = sample_rate / (2 * (bins - 1)) as f64;
    let top = mel(sample_rate / 2.0);
    let edges: Vec<f64> = (0..=outputs)
        .map(|o| match o {
            0 => 0.0,
            o if o == outputs => bins as f64,
            // Bin i covers [i, i + 1) here, so its centre frequency is at i + 0.5.
            o => mel_to_hz(top * o as f64 / outputs as f64) / bin_hz + 0.5,
        })
        .collect();
    band_weights(&edges, bins)
}

/// For each band `[edges[o], edges[o + 1])` over `inputs` cells `[i, i + 1)`, the cells it
/// overlaps and the shares of its width they cover (summing to 1). The edges rise.
fn band_weights(edges: &[f64], inputs: usize) -> Vec<Vec<(usize, f32)>> {
    edges
        .windows(2)
        .map(|band| {
            let (start, end) = (band[0], band[1]);
            let last = (end.ceil() as usize).min(inputs);
            (start.floor() as usize..last)
                .map(|i| {
                    let overlap = end.min(i as f64 + 1.0) - start.max(i as f64);
                    (i, (overlap / (end - start)) as f32)
                })
                .filter(|&(_, w)| w > 0.0)
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tone_peaks_at_its_frequency_bin() {
        // 1 kHz at 16 kHz is bin 1000 / (16000 / 512) = 32.
        let tone: Vec<f32> = (0..4000)
            .map(|i| (TAU * 1000.0 * i as f32 / 16_000.0).sin())
            .collect();
        let spectrogram = log_spectrogram(&tone, FFT_LEN, HOP);
        assert_eq!(spectrogram.len(), (4000 - FFT_LEN) / HOP + 1);
        for frame in &spectrogram {
            assert_eq!(frame.len(), FFT_LEN / 2 + 1);
            let peak = (0..frame.len())
                .max_by(|&a, &b| frame[a].total_cmp(&frame[b]))
                .unwrap();
            assert_eq!(peak, 32);
        }
        assert_eq!(log_spectrogram(&tone[..100], FFT_LEN, HOP).len(), 1);
    }

    #[test]
    fn area_weights_sum_to_one_when_shrinking_and_stretching() {
        for (inputs, outputs) in [(257, 60), (60, 60), (7, 60), (100, 3)] {
            let weights = area_weights(inputs, outputs);
            assert_eq!(weights.len(), outputs);
            for cell in &weights {
                let total: f32 = cell.iter().map(|&(_, w)| w).sum();
                assert!((total - 1.0).abs() < 1e-5, "{inputs} -> {outputs}: {total}");
                assert!(cell.iter().all(|&(i, _)| i < inputs));
            }
        }
    }

    #[test]
    fn mel_bands_sum_to_one_and_give_low_frequencies_more_rows() {
        let weights = mel_weights(FFT_LEN / 2 + 1, 16_000.0, 45);
        assert_eq!(weights.len(), 45);
        for band in &weights {
            let total: f32 = band.iter().map(|&(_, w)| w).sum();
            assert!((total - 1.0).abs() < 1e-5, "{total}");
            assert!(band.iter().all(|&(i, _)| i <= FFT_LEN / 2));
        }
        // Bin 32 is 1 kHz: a linear axis would give it row 5 of 45.
        let row_of_1khz = weights
            .iter()
            .position(|band| band.iter().any(|&(i, _)| i == 32))
            .unwrap();
        assert!((14..18).contains(&row_of_1khz), "{row_of_1khz}");
        assert_eq!(weights[44].last().unwrap().0, FFT_LEN / 2);
        assert_eq!(mel_to_hz(mel(1234.0)).round(), 1234.0);
    }

    #[test]
    fn the_picture_puts_low_frequencies_at_the_bottom_and_spans_black_to_white() {
        let low: Vec<f32> = (0..8000)
            .map(|i| (TAU * 300.0 * i as f32 / 16_000.0).sin())
            .collect();
        let picture = spectrogram_image(&log_spectrogram(&low, FFT_LEN, HOP), 16_000.0, 40);
        assert_eq!(picture.dimensions(), (40, 40));
        let row_mean = |y: u32| {
            (0..40)
                .map(|x| f32::from(picture.get_pixel(x, y).0[0]))
                .sum::<f32>()
        };
        let bottom = (36..40).map(row_mean).fold(0.0, f32::max);
        assert!(bottom > row_mean(0));
        assert!(picture.pixels().any(|p| p.0 == [255; 3]));
        assert!(
            picture
                .pixels()
                .all(|p| p.0[0] == p.0[1] && p.0[1] == p.0[2])
        );
    }
}
