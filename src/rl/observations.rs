//! Turns observations (f32 vectors, u8 HWC images) into batched tensors.

use burn::prelude::*;
use perceptual_goals_envs::{Observation, ObservationSpace};
use perceptual_goals_models::ObservationBatch;

/// `n` observations stored back to back as f32, shaped for the networks.
pub fn batch_from_f32(
    values: Vec<f32>,
    space: ObservationSpace,
    n: usize,
    device: &Device,
) -> ObservationBatch {
    match space {
        ObservationSpace::Vector { dim } => {
            ObservationBatch::Vector(Tensor::from_data(TensorData::new(values, [n, dim]), device))
        }
        ObservationSpace::Image {
            height,
            width,
            channels,
        } => {
            let hwc: Tensor<4> = Tensor::from_data(
                TensorData::new(values, [n, height, width, channels]),
                device,
            );
            ObservationBatch::Image(hwc.permute([0, 3, 1, 2]))
        }
    }
}

/// `n` u8 images stored back to back (HWC), scaled to [0, 1] and laid out as `[n, C, H, W]`.
pub fn batch_from_u8(
    pixels: &[u8],
    space: ObservationSpace,
    n: usize,
    device: &Device,
) -> ObservationBatch {
    batch_from_f32(
        pixels.iter().map(|&p| f32::from(p) / 255.0).collect(),
        space,
        n,
        device,
    )
}

/// Stacks observations of one space into a batch; `None` if one of them has another shape.
pub fn stack<'a>(
    observations: impl IntoIterator<Item = &'a Observation>,
    space: ObservationSpace,
    device: &Device,
) -> Option<ObservationBatch> {
    let mut values = Vec::new();
    let mut n = 0;
    for observation in observations {
        if observation.space() != space {
            return None;
        }
        match observation {
            Observation::Vector(v) => values.extend_from_slice(v),
            Observation::Image(f) => values.extend(f.pixels.iter().map(|&p| f32::from(p) / 255.0)),
        }
        n += 1;
    }
    Some(batch_from_f32(values, space, n, device))
}

/// `[n, c, h, w]` pictures with every pixel repeated into a `factor x factor` block: a maze
/// drawn one pixel per cell becomes exactly the maze drawn `factor` pixels per cell.
pub fn enlarge(pictures: Tensor<4>, factor: usize) -> Tensor<4> {
    if factor == 1 {
        return pictures;
    }
    let [n, c, h, w] = pictures.dims();
    pictures
        .reshape([n, c, h, 1, w, 1])
        .repeat_dim(3, factor)
        .repeat_dim(5, factor)
        .reshape([n, c, h * factor, w * factor])
}

/// RGB pictures as a `[n, 3, height, width]` batch in [0, 1]; `None` if they are not all of
/// one size (or there are none).
pub fn rgb_batch<'a>(
    pictures: impl IntoIterator<Item = &'a image::RgbImage>,
    device: &Device,
) -> Option<Tensor<4>> {
    let mut pictures = pictures.into_iter().peekable();
    let (width, height) = pictures.peek()?.dimensions();
    let mut pixels = Vec::new();
    let mut n = 0;
    for picture in pictures {
        if picture.dimensions() != (width, height) {
            return None;
        }
        pixels.extend_from_slice(picture.as_raw());
        n += 1;
    }
    let space = ObservationSpace::Image {
        height: height as usize,
        width: width as usize,
        channels: 3,
    };
    match batch_from_u8(&pixels, space, n, device) {
        ObservationBatch::Image(images) => Some(images),
        ObservationBatch::Vector(_) => unreachable!("an image space gives an image batch"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::Frame;

    #[test]
    fn images_become_nchw_in_unit_range() {
        let device = crate::device::ndarray();
        // 1x2 image, 3 channels: pixel (0,0) = (0, 51, 255), pixel (0,1) = (255, 0, 0).
        let frame = Frame::new(1, 2, 3, vec![0, 51, 255, 255, 0, 0]).unwrap();
        let obs = Observation::Image(frame);
        let ObservationBatch::Image(t) = stack([&obs], obs.space(), &device).unwrap() else {
            panic!("expected an image batch");
        };
        assert_eq!(t.dims(), [1, 3, 1, 2]);
        let v = t.into_data().try_into_vec::<f32>().unwrap();
        assert_eq!(v, vec![0.0, 1.0, 0.2, 0.0, 1.0, 0.0]);
    }

    #[test]
    fn rgb_pictures_of_one_size_batch_and_others_do_not() {
        let device = crate::device::ndarray();
        let red = image::RgbImage::from_pixel(2, 1, image::Rgb([255, 0, 0]));
        let batch = rgb_batch([&red, &red], &device).unwrap();
        assert_eq!(batch.dims(), [2, 3, 1, 2]);
        let v = batch.into_data().try_into_vec::<f32>().unwrap();
        assert_eq!(&v[..6], &[1.0, 1.0, 0.0, 0.0, 0.0, 0.0]);
        let other = image::RgbImage::new(1, 1);
        assert!(rgb_batch([&red, &other], &device).is_none());
        assert!(rgb_batch([], &device).is_none());
    }

    #[test]
    fn refuses_mixed_shapes() {
        let device = crate::device::ndarray();
        let a = Observation::Vector(vec![1.0, 2.0]);
        let b = Observation::Vector(vec![1.0]);
        assert!(stack([&a, &b], a.space(), &device).is_none());
    }
}
