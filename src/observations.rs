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
    fn refuses_mixed_shapes() {
        let device = crate::device::ndarray();
        let a = Observation::Vector(vec![1.0, 2.0]);
        let b = Observation::Vector(vec![1.0]);
        assert!(stack([&a, &b], a.space(), &device).is_none());
    }
}
