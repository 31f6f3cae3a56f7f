//! The output of a Learner step that reports only its loss.

use burn::prelude::*;
use burn::tensor::ExecutionError;
use burn::train::metric::{Adaptor, ItemLazy, LossInput};

/// A training or validation step's loss, for the Learner's loss metric (regressions such as
/// ILPO's step 1 and PVO's values, which have no accuracy to report).
pub struct LossOutput {
    pub loss: Tensor<1>,
}

impl ItemLazy for LossOutput {
    fn sync(self) -> Result<Self, ExecutionError> {
        Ok(Self {
            loss: self.loss.without_autodiff(),
        })
    }
}

impl Adaptor<LossInput> for LossOutput {
    fn adapt(&self) -> LossInput {
        LossInput::new(self.loss.clone())
    }
}

/// Implements burn's `TrainStep` and `InferenceStep` for a model whose steps report only a loss,
/// computed by its method `$loss(&self, $batch) -> Tensor<1>`.
#[macro_export]
macro_rules! loss_only_steps {
    ($model:ty, $batch:ty, $loss:ident) => {
        impl burn::train::TrainStep for $model {
            type Input = $batch;
            type Output = $crate::train::learner::LossOutput;
            fn step(&self, batch: $batch) -> burn::train::TrainOutput<Self::Output> {
                let loss = self.$loss(batch);
                burn::train::TrainOutput::new(
                    self,
                    loss.backward(),
                    $crate::train::learner::LossOutput { loss },
                )
            }
        }

        impl burn::train::InferenceStep for $model {
            type Input = $batch;
            type Output = $crate::train::learner::LossOutput;
            fn step(&self, batch: $batch) -> Self::Output {
                $crate::train::learner::LossOutput {
                    loss: self.$loss(batch),
                }
            }
        }
    };
}
