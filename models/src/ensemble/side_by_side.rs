//! What the ensembles' tests share: `MEMBERS` separate networks, each seeded as its own
//! training would seed it, and one ensemble stacked from them, trained side by side on the
//! same per-member batches; the largest differences of their losses, gradients and parameters.

use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::optim::{AdamConfig, GradientsParams};
use burn::prelude::*;

pub(crate) const MEMBERS: usize = 4;
pub(crate) const STEPS: usize = 20;

#[allow(deprecated)]
pub(crate) fn device() -> Device {
    Device::ndarray().autodiff()
}

/// Every float parameter's values, in visiting order.
#[derive(Default)]
struct Values(Vec<Vec<f32>>);

impl ModuleVisitor for Values {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.0.push(
            param
                .val()
                .into_data()
                .convert::<f32>()
                .try_to_vec()
                .unwrap(),
        );
    }
}

fn values<M: Module>(module: &M) -> Vec<f32> {
    let mut values = Values::default();
    module.visit(&mut values);
    values.0.concat()
}

/// `module` seeded with `seed` and its lazily initialised weights drawn right away, as the
/// trainers' `initialise_seeded` draws a run's network.
pub(crate) fn seeded<M: Module>(module: M, seed: u64, device: &Device) -> M {
    device.seed(seed);
    let _ = values(&module);
    module
}

/// The largest difference between two lists of numbers relative to their size (with a floor
/// of 1e-3, so values near zero compare absolutely).
fn max_relative_difference(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len(), "compared lists of different sizes");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1e-3))
        .fold(0.0, f32::max)
}

/// The largest relative difference between two modules' parameters.
pub(crate) fn parameter_difference<M: Module>(a: &M, b: &M) -> f32 {
    max_relative_difference(&values(a), &values(b))
}

/// A module's parameters replaced by their gradients in `grads`, so that an ensemble of
/// gradients splits into its members' gradients as an ensemble of parameters does.
struct AsGradients<'a>(&'a GradientsParams);

impl ModuleMapper for AsGradients<'_> {
    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let gradient = self
            .0
            .get::<D>(param.id)
            .unwrap_or_else(|| panic!("no gradient for parameter {}", param.id));
        Param::from_tensor(gradient)
    }
}

fn gradients<M: Module>(module: &M, grads: &GradientsParams) -> M {
    module.clone().map(&mut AsGradients(grads))
}

/// A network, its ensemble, and how its trainer computes a step's loss and gradients.
pub(crate) trait SideBySide {
    type Network: Module;
    type Ensemble: Module;
    /// One member's batch.
    type Batch;

    /// A network of the tested configuration (its weights not yet drawn).
    fn network(&self, device: &Device) -> Self::Network;
    fn stack(&self, networks: &[Self::Network]) -> Self::Ensemble;
    fn member(&self, ensemble: &Self::Ensemble, index: usize) -> Self::Network;
    /// Member `member`'s batch at `step`, drawn once and given to both sides.
    fn batch(&self, device: &Device) -> Self::Batch;
    /// The network's loss `[1]` on `batch` and its gradients, as the trainer takes them.
    fn network_step(
        &self,
        network: &Self::Network,
        batch: &Self::Batch,
    ) -> (Tensor<1>, GradientsParams);
    /// Every member's loss `[MEMBERS]` on its own batch and the ensemble's gradients.
    fn ensemble_step(
        &self,
        ensemble: &Self::Ensemble,
        batches: &[Self::Batch],
    ) -> (Tensor<1>, GradientsParams);
    /// The separate networks' optimizer (the trainer's).
    fn optimizer(&self) -> AdamConfig;
    /// The ensemble's optimizer.
    fn ensemble_optimizer(&self) -> AdamConfig {
        self.optimizer()
    }
    /// What the ensemble's trainer does to its gradients, once compared, before its step.
    fn before_ensemble_step(&self, _ensemble: &Self::Ensemble, _grads: &mut GradientsParams) {}
    fn learning_rate(&self) -> f64;
}

/// The gradients of `loss` (summed, for an ensemble's `[S]` losses) for `module`'s
/// parameters, as the trainers' autodiff steps take them.
pub(crate) fn autodiff_step<M: Module>(
    loss: Tensor<1>,
    module: &M,
) -> (Tensor<1>, GradientsParams) {
    let grads = GradientsParams::from_grads(loss.clone().sum().backward(), module);
    (loss, grads)
}

/// The largest relative differences of a side-by-side training, ensemble member against its
/// separate network.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Differences {
    pub losses: f32,
    pub gradients: f32,
    pub parameters: f32,
    /// How far the training moved the separate networks' parameters from where they started,
    /// so that agreeing parameters are not merely untrained ones.
    pub moved: f32,
}

impl Differences {
    /// Whether losses, gradients and parameters all agree to within 1e-5, after a training
    /// that moved the parameters.
    pub(crate) fn agree(&self) -> bool {
        self.losses < 1e-5 && self.gradients < 1e-5 && self.parameters < 1e-5 && self.moved > 1e-3
    }

    /// Whether losses, gradients and parameters all differ by more than 1e-3.
    pub(crate) fn all_differ(&self) -> bool {
        self.losses > 1e-3 && self.gradients > 1e-3 && self.parameters > 1e-3
    }
}

/// Trains `MEMBERS` separate networks (seeds 0, 1, ...) and one ensemble stacked from the
/// networks of `ensemble_seeds` on the same batches for `STEPS` optimizer steps; compares each
/// step's losses and gradients and the parameters after the last step.
///
/// Each seed's network is drawn once, as its trainer draws it, and both sides start from copies
/// of it: burn's generator is the process's, so a test drawing in another thread between a
/// second seeding and its draws would otherwise give the two sides different networks.
pub(crate) fn train_side_by_side<C: SideBySide>(case: &C, ensemble_seeds: &[usize]) -> Differences {
    let device = device();
    let drawn: Vec<C::Network> = (0..MEMBERS)
        .map(|seed| seeded(case.network(&device), seed as u64, &device))
        .collect();
    let stacked: Vec<C::Network> = ensemble_seeds.iter().map(|&s| drawn[s].clone()).collect();
    let mut ensemble = case.stack(&stacked);
    let initial = drawn.clone();
    let mut separate = drawn;
    let mut optimizers: Vec<_> = (0..MEMBERS).map(|_| case.optimizer().init()).collect();
    let mut ensemble_optimizer = case.ensemble_optimizer().init();
    let lr = case.learning_rate();
    let mut differences = Differences {
        losses: 0.0,
        gradients: 0.0,
        parameters: 0.0,
        moved: 0.0,
    };
    for _ in 0..STEPS {
        let batches: Vec<C::Batch> = (0..MEMBERS).map(|_| case.batch(&device)).collect();
        let (losses, mut grads) = case.ensemble_step(&ensemble, &batches);
        let losses = losses.try_to_vec_as::<f32>().unwrap();
        let member_gradients = gradients(&ensemble, &grads);
        for (s, batch) in batches.iter().enumerate() {
            let net = separate[s].clone();
            let (loss, net_grads) = case.network_step(&net, batch);
            let loss = loss.into_scalar::<f32>();
            differences.losses = differences
                .losses
                .max(max_relative_difference(&[loss], &[losses[s]]));
            differences.gradients = differences.gradients.max(parameter_difference(
                &gradients(&net, &net_grads),
                &case.member(&member_gradients, s),
            ));
            separate[s] = optimizers[s].step(lr, net, net_grads);
        }
        case.before_ensemble_step(&ensemble, &mut grads);
        ensemble = ensemble_optimizer.step(lr, ensemble, grads);
    }
    differences.parameters = (0..MEMBERS)
        .map(|s| parameter_difference(&case.member(&ensemble, s), &separate[s]))
        .fold(0.0, f32::max);
    differences.moved = (0..MEMBERS)
        .map(|s| parameter_difference(&initial[s], &separate[s]))
        .fold(f32::INFINITY, f32::min);
    differences
}

/// Asserts that an ensemble of the separate networks' own seeds trains as they do.
pub(crate) fn assert_members_train_as_their_networks<C: SideBySide>(case: &C) {
    let equal = train_side_by_side(case, &[0, 1, 2, 3]);
    println!("members stacked from their own seeds: {equal:?}");
    assert!(
        equal.agree(),
        "members differ from their networks: {equal:?}"
    );
}

/// Asserts that the comparison catches two members stacked from each other's seeds.
pub(crate) fn assert_swapped_seeds_are_caught<C: SideBySide>(case: &C) {
    let swapped = train_side_by_side(case, &[0, 2, 1, 3]);
    println!("two members stacked from swapped seeds: {swapped:?}");
    assert!(
        swapped.all_differ(),
        "swapped seeds went unnoticed: {swapped:?}"
    );
}

/// `rows` normal states of `dim` values.
pub(crate) fn random_states(rows: usize, dim: usize, device: &Device) -> Tensor<2> {
    Tensor::random(
        [rows, dim],
        burn::tensor::Distribution::Normal(0.0, 1.0),
        device,
    )
}

/// `rows` classes drawn uniformly from `0..classes`.
pub(crate) fn random_classes(rows: usize, classes: usize, device: &Device) -> Tensor<1, Int> {
    Tensor::<1>::random(
        [rows],
        burn::tensor::Distribution::Uniform(0.0, classes as f64),
        device,
    )
    .int()
    .clamp(0, classes as i64 - 1)
}

/// The members' tensors `part` picks out of their batches, stacked on a new first dimension.
pub(crate) fn stack_members<B, const D: usize, const E: usize, K>(
    batches: &[B],
    part: impl Fn(&B) -> Tensor<D, K>,
) -> Tensor<E, K>
where
    K: burn::tensor::kind::Basic,
{
    Tensor::stack(batches.iter().map(part).collect(), 0)
}
