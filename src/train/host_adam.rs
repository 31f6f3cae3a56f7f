//! burn's Adam with each parameter's update done in one pass over host memory, its moments
//! kept there between steps, on burn's Flex CPU backend. burn's Adam runs some 13 tensor operations a
//! parameter tensor, each a pass of its own over memory; for ILPO's step-1 network (about
//! 200,000 parameters, one small batch a step) they cost as much as the forward and backward
//! passes together.

use burn::optim::{
    Adam, AdamConfig, AdamState, AdaptiveMomentumState, LearningRate, Optimizer, RecordState,
    StateSink, StateSource, join_path,
};
use burn::prelude::*;

/// Adam (no weight decay, no AMSGrad) whose arithmetic is burn's, operation for operation.
#[derive(Clone)]
pub struct HostAdam {
    beta_1: f32,
    beta_2: f32,
    epsilon: f32,
    /// burn's own, for devices whose memory is not the host's.
    on_device: Adam,
}

impl HostAdam {
    /// burn's `AdamConfig::new()` settings: betas 0.9 and 0.999, epsilon 1e-5.
    pub fn burn_defaults() -> Self {
        Self::new(0.9, 0.999, 1e-5)
    }

    pub fn new(beta_1: f32, beta_2: f32, epsilon: f32) -> Self {
        Self {
            beta_1,
            beta_2,
            epsilon,
            on_device: AdamConfig::new()
                .with_beta_1(beta_1)
                .with_beta_2(beta_2)
                .with_epsilon(epsilon)
                .build(),
        }
    }
}

/// A parameter's Adam state: in host memory on Flex, burn's elsewhere. Both save
/// as burn's `AdamState`, so checkpoints of either optimizer load into the other.
#[derive(Clone)]
#[expect(
    clippy::large_enum_variant,
    reason = "one state per parameter tensor: a few hundred bytes each are not worth a box"
)]
pub enum HostAdamState<const D: usize> {
    Host(HostMoments),
    Device(AdamState<D>),
}

/// Adam's step count and moments of one parameter tensor of shape `shape`.
#[derive(Clone)]
pub struct HostMoments {
    time: usize,
    shape: Vec<usize>,
    moment_1: Vec<f32>,
    moment_2: Vec<f32>,
}

impl HostMoments {
    fn from_adam<const D: usize>(state: AdamState<D>) -> Self {
        let momentum = state.momentum;
        Self {
            time: momentum.time,
            shape: momentum.moment_1.dims().to_vec(),
            moment_1: host_values(momentum.moment_1),
            moment_2: host_values(momentum.moment_2),
        }
    }

    fn into_adam<const D: usize>(self, device: &Device) -> AdamState<D> {
        let tensor = |values: Vec<f32>| {
            Tensor::<D>::from_data(TensorData::new(values, self.shape.clone()), device)
        };
        AdamState {
            momentum: AdaptiveMomentumState {
                time: self.time,
                moment_1: tensor(self.moment_1),
                moment_2: tensor(self.moment_2),
                max_moment_2: None,
            },
        }
    }
}

/// Whether `device` is Flex, which computes in host memory and hands its buffers over without
/// copying (NdArray copies them element by element, which costs more than burn's Adam).
fn on_host(device: &Device) -> bool {
    device.clone().inner() == Device::flex()
}

fn host_values<const D: usize>(tensor: Tensor<D>) -> Vec<f32> {
    tensor
        .try_into_vec_as::<f32>()
        .expect("a float tensor on a CPU device")
}

impl HostAdam {
    /// One step of `values` (updated in place) for gradient `grad`.
    fn host_step(
        &self,
        lr: LearningRate,
        values: &mut [f32],
        grad: &[f32],
        state: &mut HostMoments,
    ) {
        state.time += 1;
        let time = state.time as i32;
        let (factor_1, factor_2) = (1.0 - self.beta_1, 1.0 - self.beta_2);
        let bias_correction_2_sqrt = (1.0 - self.beta_2.powi(time)).sqrt();
        let combined = bias_correction_2_sqrt / (1.0 - self.beta_1.powi(time));
        let epsilon = self.epsilon * bias_correction_2_sqrt;
        let lr = lr as f32;
        // Slices of one length, so that the loop vectorises.
        let n = values.len();
        let (grad, m, v) = (
            &grad[..n],
            &mut state.moment_1[..n],
            &mut state.moment_2[..n],
        );
        for i in 0..n {
            let g = grad[i];
            m[i] = m[i] * self.beta_1 + g * factor_1;
            v[i] = v[i] * self.beta_2 + (g * g) * factor_2;
            values[i] -= (m[i] * combined) / (v[i].sqrt() + epsilon) * lr;
        }
    }
}

impl Optimizer for HostAdam {
    type State<const D: usize> = HostAdamState<D>;

    fn step<const D: usize>(
        &self,
        lr: LearningRate,
        tensor: Tensor<D>,
        grad: Tensor<D>,
        state: Option<Self::State<D>>,
    ) -> (Tensor<D>, Option<Self::State<D>>) {
        let device = tensor.device();
        let mut moments = match state {
            Some(HostAdamState::Device(state)) => {
                let (tensor, state) = self.on_device.step(lr, tensor, grad, Some(state));
                return (tensor, state.map(HostAdamState::Device));
            }
            None if !on_host(&device) => {
                let (tensor, state) = self.on_device.step(lr, tensor, grad, None);
                return (tensor, state.map(HostAdamState::Device));
            }
            Some(HostAdamState::Host(moments)) => moments,
            // burn's first step sets the moments to `(1 - beta) g`: the update of zeros.
            None => HostMoments {
                time: 0,
                shape: tensor.dims().to_vec(),
                moment_1: vec![0.0; tensor.shape().num_elements()],
                moment_2: vec![0.0; tensor.shape().num_elements()],
            },
        };
        // Updated in the tensor's own buffer: no copy where the tensor is not shared.
        let mut values = tensor.into_data();
        let grad = grad.into_data();
        self.host_step(
            lr,
            values.as_mut_slice::<f32>().expect("float parameters"),
            grad.as_slice::<f32>().expect("float gradients"),
            &mut moments,
        );
        (
            Tensor::from_data(values, &device),
            Some(HostAdamState::Host(moments)),
        )
    }

    fn to_device<const D: usize>(state: Self::State<D>, device: &Device) -> Self::State<D> {
        match state {
            HostAdamState::Host(moments) if !on_host(device) => {
                HostAdamState::Device(moments.into_adam(device))
            }
            HostAdamState::Device(state) if on_host(device) => {
                HostAdamState::Host(HostMoments::from_adam(state))
            }
            HostAdamState::Host(moments) => HostAdamState::Host(moments),
            HostAdamState::Device(state) => {
                HostAdamState::Device(<Adam as Optimizer>::to_device(state, device))
            }
        }
    }
}

impl<const D: usize> RecordState for HostAdamState<D> {
    fn state_flatten(&self, prefix: &str, out: &mut StateSink) {
        match self {
            HostAdamState::Device(state) => state.state_flatten(prefix, out),
            // As `AdamState`'s derived flattening names them.
            HostAdamState::Host(moments) => {
                let momentum = join_path(prefix, "momentum");
                out.push_scalar(&momentum, "time", moments.time.into());
                for (leaf, values) in [
                    ("moment_1", &moments.moment_1),
                    ("moment_2", &moments.moment_2),
                ] {
                    let data = TensorData::new(values.clone(), moments.shape.clone());
                    out.push_tensor(&momentum, leaf, data);
                }
            }
        }
    }

    fn state_unflatten(prefix: &str, src: &mut StateSource, device: &Device) -> Option<Self> {
        let state = AdamState::<D>::state_unflatten(prefix, src, device)?;
        Some(if on_host(device) {
            HostAdamState::Host(HostMoments::from_adam(state))
        } else {
            HostAdamState::Device(state)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::{Linear, LinearConfig};
    use burn::optim::{GradientsParams, ModuleOptimizer};

    fn weights(layer: &Linear) -> Vec<f32> {
        layer.weight.val().inner().try_to_vec_as::<f32>().unwrap()
    }

    #[test]
    fn takes_burns_steps_and_resumes_from_its_checkpoints() {
        let device = Device::flex().autodiff();
        device.seed(4);
        let start = LinearConfig::new(5, 3).init(&device);
        let input = Tensor::<2>::random([4, 5], burn::tensor::Distribution::Default, &device);
        let grads = |layer: &Linear, scale: f32| {
            let loss = layer
                .forward(input.clone())
                .mul_scalar(scale)
                .powf_scalar(2.0);
            GradientsParams::from_grads(loss.sum().backward(), layer)
        };
        let mut host = ModuleOptimizer::from(HostAdam::new(0.5, 0.999, 1e-8));
        let mut burns = AdamConfig::new().with_beta_1(0.5).with_epsilon(1e-8).init();
        let (mut a, mut b) = (start.clone(), start);
        let same = |a: &Linear, b: &Linear| {
            for (x, y) in weights(a).iter().zip(weights(b)) {
                assert!((x - y).abs() <= 1e-6, "host {x}, burn {y}");
            }
        };
        for scale in [1.0, -0.5, 0.01] {
            a = host.step(2e-3, a.clone(), grads(&a, scale));
            b = burns.step(2e-3, b.clone(), grads(&b, scale));
            same(&a, &b);
        }
        // Each optimizer resumes from the other's checkpoint.
        let mut host_from_burns = ModuleOptimizer::from(HostAdam::new(0.5, 0.999, 1e-8))
            .from_bytes(burns.clone().into_bytes().unwrap())
            .unwrap();
        let mut burns_from_host = AdamConfig::new()
            .with_beta_1(0.5)
            .with_epsilon(1e-8)
            .init()
            .from_bytes(host.into_bytes().unwrap())
            .unwrap();
        let next = burns.step(2e-3, b.clone(), grads(&b, 0.3));
        same(
            &host_from_burns.step(2e-3, a.clone(), grads(&a, 0.3)),
            &next,
        );
        same(
            &burns_from_host.step(2e-3, a.clone(), grads(&a, 0.3)),
            &next,
        );
    }
}
