//! Our tensor HOG against `imageproc::hog` on the same images: the two agree within 1e-4 on
//! every feature (float rounding of atan2 and of the summation order is all that differs).

use burn::prelude::*;
use image::GrayImage;
use imageproc::hog::{HogOptions, hog};
use perceptual_goals_models::HogConfig;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const TOLERANCE: f32 = 1e-4;

/// Noise, a gradient ramp and a filled disc: every orientation, smooth and sharp edges.
fn test_images(side: u32) -> Vec<GrayImage> {
    let mut rng = StdRng::seed_from_u64(7);
    let noise = GrayImage::from_fn(side, side, |_, _| {
        image::Luma([rng.random_range(0..=255u8)])
    });
    let ramp = GrayImage::from_fn(side, side, |x, y| image::Luma([((3 * x + y) % 256) as u8]));
    let centre = side as f32 / 2.0;
    let disc = GrayImage::from_fn(side, side, |x, y| {
        let r = ((x as f32 - centre).powi(2) + (y as f32 - centre).powi(2)).sqrt();
        image::Luma([if r < side as f32 / 3.0 { 200 } else { 30 }])
    });
    vec![noise, ramp, disc]
}

fn ours(config: &HogConfig, image: &GrayImage) -> Vec<f32> {
    #[allow(deprecated)] // the CPU reference backend the tests run on
    let device = Device::ndarray();
    let (w, h) = image.dimensions();
    let pixels = image.as_raw().iter().map(|&p| f32::from(p)).collect();
    let input = Tensor::from_data(
        TensorData::new(pixels, [1, 1, h as usize, w as usize]),
        &device,
    );
    let hog = config.try_init().unwrap();
    hog.forward(input)
        .unwrap()
        .into_data()
        .try_to_vec::<f32>()
        .unwrap()
}

fn compare(side: u32, cell_side: usize, signed: bool, block_side: usize, block_stride: usize) {
    let config = HogConfig::new(side as usize, side as usize, cell_side)
        .with_signed(signed)
        .with_block_side(block_side)
        .with_block_stride(block_stride);
    let options = HogOptions::new(9, signed, cell_side, block_side, block_stride);
    for (i, image) in test_images(side).iter().enumerate() {
        let reference = hog(image, options).unwrap();
        let ours = ours(&config, image);
        assert_eq!(ours.len(), reference.len(), "descriptor length");
        let worst = ours
            .iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0f32, f32::max);
        assert!(
            worst < TOLERANCE,
            "image {i}, side {side}, cell {cell_side}, signed {signed}: max |ours - imageproc| = {worst}"
        );
    }
}

#[test]
fn unsigned_hog_matches_imageproc() {
    compare(40, 5, false, 2, 1);
    compare(60, 3, false, 2, 1);
}

#[test]
fn signed_hog_matches_imageproc() {
    compare(40, 4, true, 2, 1);
}

#[test]
fn strided_and_larger_blocks_match_imageproc() {
    compare(48, 4, false, 2, 2);
    compare(48, 4, false, 3, 1);
}
