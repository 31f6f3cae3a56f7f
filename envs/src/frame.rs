//! Image observations, kept as u8 in memory.

use image::{GrayImage, RgbImage};

/// An image observation: `height x width x channels` bytes in HWC order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    pub height: usize,
    pub width: usize,
    pub channels: usize,
    pub pixels: Vec<u8>,
}

impl Frame {
    /// Wraps HWC bytes; `None` when the byte count does not match the shape.
    pub fn new(height: usize, width: usize, channels: usize, pixels: Vec<u8>) -> Option<Self> {
        (pixels.len() == height * width * channels).then_some(Self {
            height,
            width,
            channels,
            pixels,
        })
    }

    /// An RGB frame from an image.
    pub fn from_rgb(image: &RgbImage) -> Self {
        Self {
            height: image.height() as usize,
            width: image.width() as usize,
            channels: 3,
            pixels: image.as_raw().clone(),
        }
    }

    /// A one-channel frame from a grayscale image.
    pub fn from_gray(image: &GrayImage) -> Self {
        Self {
            height: image.height() as usize,
            width: image.width() as usize,
            channels: 1,
            pixels: image.as_raw().clone(),
        }
    }
}
