//! The fully-connected Q-network used on vector states.

use burn::nn::{Linear, LinearConfig, Relu};
use burn::prelude::*;

/// Configuration of [`MlpQNetwork`].
#[derive(Config, Debug)]
pub struct MlpQNetworkConfig {
    /// Size of the state vector.
    pub input_dim: usize,
    /// Number of discrete actions (one Q-value each).
    pub num_actions: usize,
    /// Widths of the hidden layers.
    #[config(default = "vec![256, 256]")]
    pub hidden: Vec<usize>,
}

/// `Q(s, .) = W_L relu(... relu(W_1 s + b_1) ...) + b_L`: one output per action.
#[derive(Module, Debug)]
pub struct MlpQNetwork {
    pub(crate) hidden: Vec<Linear>,
    pub(crate) output: Linear,
    pub(crate) activation: Relu,
}

impl MlpQNetworkConfig {
    pub fn init(&self, device: &Device) -> MlpQNetwork {
        let mut width = self.input_dim;
        let hidden = self
            .hidden
            .iter()
            .map(|&next| {
                let layer = LinearConfig::new(width, next).init(device);
                width = next;
                layer
            })
            .collect();
        MlpQNetwork {
            hidden,
            output: LinearConfig::new(width, self.num_actions).init(device),
            activation: Relu::new(),
        }
    }
}

impl MlpQNetwork {
    /// `[batch, input_dim]` states to `[batch, num_actions]` Q-values.
    pub fn forward(&self, states: Tensor<2>) -> Tensor<2> {
        let x = self
            .hidden
            .iter()
            .fold(states, |x, layer| self.activation.forward(layer.forward(x)));
        self.output.forward(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(deprecated)]
    fn maps_states_to_one_value_per_action() {
        let device = Device::ndarray();
        let net = MlpQNetworkConfig::new(4, 3)
            .with_hidden(vec![8])
            .init(&device);
        let q = net.forward(Tensor::zeros([5, 4], &device));
        assert_eq!(q.dims(), [5, 3]);
    }
}
