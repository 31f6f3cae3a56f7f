//! Helpers shared by the integration tests.

// Each test crate that includes this module uses only some of its helpers.
#![allow(dead_code)]

use burn::module::{Module, ModuleVisitor, Param};
use burn::prelude::*;
use perceptual_goals::envs::Observation;
use perceptual_goals::rl::policy::Policy;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};

/// A hand-written CartPole controller: push towards where the pole is falling.
pub struct Balancer;

impl Policy for Balancer {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        observations
            .iter()
            .map(|o| {
                let s = o.as_vector().unwrap();
                usize::from(s[2] + 0.5 * s[3] > 0.0)
            })
            .collect()
    }
}

/// A silent training plan in a temporary directory, removed when this is dropped.
pub struct TempPlan {
    _dir: tempfile::TempDir,
    pub plan: TrainingPlan,
}

pub fn temp_plan(epochs: usize) -> TempPlan {
    let dir = tempfile::tempdir().unwrap();
    let plan = TrainingPlan {
        dir: dir.path().to_path_buf(),
        epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    TempPlan { _dir: dir, plan }
}

/// Every parameter of a network, in visiting order.
pub fn parameters(network: &impl Module) -> Vec<f32> {
    struct Collect(Vec<f32>);
    impl ModuleVisitor for Collect {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            self.0.extend(param.val().into_data().iter::<f32>());
        }
    }
    let mut collect = Collect(Vec::new());
    network.visit(&mut collect);
    collect.0
}
