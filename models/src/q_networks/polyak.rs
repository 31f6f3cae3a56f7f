//! Polyak averaging of one module's parameters into another (soft target-network updates).

use burn::module::{ModuleMapper, ModuleVisitor, Param, ParamId};
use burn::prelude::*;
use std::collections::HashMap;

/// `target <- (1 - tau) * target + tau * online`, parameter by parameter (matched by `ParamId`,
/// which `valid()` copies keep). BatchNorm running statistics are blended the same way.
pub fn soft_update<M: Module>(target: M, online: &M, tau: f64) -> M {
    struct Collect(HashMap<ParamId, Tensor<1>>);
    impl ModuleVisitor for Collect {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            self.0
                .insert(param.id, param.val().inner().flatten(0, D - 1));
        }
    }
    struct Blend(HashMap<ParamId, Tensor<1>>, f64);
    impl ModuleMapper for Blend {
        fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
            let Some(source) = self.0.remove(&param.id) else {
                return param;
            };
            let tau = self.1;
            param.map(|t| {
                let source: Tensor<D> = source.reshape(t.shape()).to_device(&t.device());
                t * (1.0 - tau) + source * tau
            })
        }
    }
    let mut collect = Collect(HashMap::new());
    online.visit(&mut collect);
    target.map(&mut Blend(collect.0, tau))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MlpQNetworkConfig;
    use burn::optim::{AdamConfig, GradientsParams};

    #[test]
    #[allow(deprecated)]
    fn blends_parameters_of_a_valid_copy() {
        let device = Device::ndarray().autodiff();
        // No hidden layer: the network is affine in its parameters, so blending parameters
        // blends outputs exactly.
        let online = MlpQNetworkConfig::new(3, 2)
            .with_hidden(vec![])
            .init(&device);
        let target = online.valid();
        let x = Tensor::<2>::ones([1, 3], &device);
        let loss = online.forward(x.clone()).sum();
        let grads = GradientsParams::from_grads(loss.backward(), &online);
        let online = AdamConfig::new().init().step(0.5, online, grads);

        let x = x.inner();
        let (q_target, q_online) = (target.forward(x.clone()), online.valid().forward(x.clone()));
        assert!(
            (q_target.clone() - q_online.clone())
                .abs()
                .max()
                .into_scalar::<f32>()
                > 0.1
        );
        let blended = soft_update(target.clone(), &online, 0.25).forward(x.clone());
        let expected = q_target.clone() * 0.75 + q_online.clone() * 0.25;
        assert!((blended - expected).abs().max().into_scalar::<f32>() < 1e-5);
        let kept = soft_update(target, &online, 0.0).forward(x);
        assert!((kept - q_target).abs().max().into_scalar::<f32>() < 1e-6);
    }
}
