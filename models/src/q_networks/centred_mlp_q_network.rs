//! A Q-network for small pictures in which little changes from state to state, such as a maze
//! drawn one pixel per cell where only the agent moves: every pixel is centred on its usual
//! value by a batch norm, then an MLP reads them.
//!
//! A plain MLP on such pixels sees the agent as a small change to colours that are always
//! there, and on the rooms mazes it learned nearly the same value on every cell. Centred, the
//! input is near zero except where the agent is, so each cell gets its own weights in the first
//! layer, much as a table of values would. The batch norm's epsilon of 1 keeps pixels that
//! almost never change from being scaled up by their tiny spread (a small epsilon made the
//! values diverge), so it centres without rescaling.

use crate::{MlpQNetwork, MlpQNetworkConfig};
use burn::nn::{BatchNorm, BatchNormConfig};
use burn::prelude::*;

/// The batch norm's epsilon, added to each pixel's variance before dividing by its root.
const CENTRING_EPSILON: f64 = 1.0;

/// Configuration of [`CentredMlpQNetwork`].
#[derive(Config, Debug)]
pub struct CentredMlpQNetworkConfig {
    /// Number of discrete actions (one Q-value each).
    pub num_actions: usize,
    /// Values per observation (a picture's channels x height x width).
    pub input_dim: usize,
    /// Widths of the MLP's hidden layers.
    #[config(default = "vec![128]")]
    pub hidden: Vec<usize>,
}

/// `Q(s, .) = MLP(batch_norm(s))` on the flattened observation.
#[derive(Module, Debug)]
pub struct CentredMlpQNetwork {
    pub(crate) centring: BatchNorm,
    pub(crate) head: MlpQNetwork,
}

impl CentredMlpQNetworkConfig {
    pub fn init(&self, device: &Device) -> CentredMlpQNetwork {
        CentredMlpQNetwork {
            centring: BatchNormConfig::new(self.input_dim)
                .with_epsilon(CENTRING_EPSILON)
                .init(device),
            head: MlpQNetworkConfig::new(self.input_dim, self.num_actions)
                .with_hidden(self.hidden.clone())
                .init(device),
        }
    }
}

impl CentredMlpQNetwork {
    /// `[batch, input_dim]` observations to `[batch, num_actions]` Q-values. On an autodiff
    /// device the batch's own statistics centre it (and update the running ones); elsewhere
    /// (acting, the target network) the running statistics do.
    pub fn forward(&self, observations: Tensor<2>) -> Tensor<2> {
        self.head.forward(self.centring.forward(observations))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(deprecated)]
    fn maps_observations_to_one_value_per_action() {
        let device = Device::ndarray();
        let net = CentredMlpQNetworkConfig::new(4, 12)
            .with_hidden(vec![6])
            .init(&device);
        let q = net.forward(Tensor::zeros([3, 12], &device));
        assert_eq!(q.dims(), [3, 4]);
    }

    #[test]
    #[allow(deprecated)]
    fn training_batches_are_centred_on_their_mean() {
        let device = Device::ndarray().autodiff();
        let net = CentredMlpQNetworkConfig::new(2, 3).init(&device);
        // One column constant at 5, one at 0.3 but for a single sample, one alternating.
        let x = Tensor::<2>::from_floats(
            [
                [5.0, 0.3, 0.0],
                [5.0, 0.3, 1.0],
                [5.0, 1.3, 0.0],
                [5.0, 0.3, 1.0],
            ],
            &device,
        );
        let centred: Vec<f32> = net.centring.forward(x).into_data().iter().collect();
        let expected = [
            [0.0, -0.25, -0.5],
            [0.0, -0.25, 0.5],
            [0.0, 0.75, -0.5],
            [0.0, -0.25, 0.5],
        ];
        // Each column's spread (variance 0, 0.1875, 0.25) is dwarfed by the epsilon of 1.
        let variance = [0.0f32, 0.1875, 0.25];
        for (row, want) in expected.iter().enumerate() {
            for (col, w) in want.iter().enumerate() {
                let scaled = w / (variance[col] + 1.0).sqrt();
                let got = centred[row * 3 + col];
                assert!(
                    (got - scaled).abs() < 1e-5,
                    "[{row}][{col}] {got} vs {scaled}"
                );
            }
        }
    }
}
