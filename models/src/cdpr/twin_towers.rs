//! CDPR's network (dissertation §5.4, Fig. 14): two towers of one architecture with separate
//! weights, one for agent states `G` and one for cross-domain goals `Ĝ`; the reward is the dot
//! product of their embeddings (eq. 28), trained with the hinge ranking loss of eq. 29.

use crate::{EmbeddingTower, EmbeddingTowerConfig};
use burn::prelude::*;
use burn::tensor::activation::relu;

/// The margin of eq. 29: a matching pair must out-reward a mismatched one by at least 1.
const MARGIN: f64 = 1.0;

/// Configuration of [`TwinTowers`]: both towers are built from `tower`, unless goal pictures
/// come in another size than states (a user's drawings beside an environment's frames), when
/// the goal tower is the same architecture on `goal_tower`'s pictures.
#[derive(Config, Debug)]
pub struct TwinTowersConfig {
    pub tower: EmbeddingTowerConfig,
    /// The goal tower's own configuration (`None`: `tower`).
    pub goal_tower: Option<EmbeddingTowerConfig>,
}

/// `R(G, Ĝ) = Φ_state(G)ᵀ Φ_goal(Ĝ)`.
#[derive(Module, Debug)]
pub struct TwinTowers {
    state_tower: EmbeddingTower,
    goal_tower: EmbeddingTower,
}

/// Eq. 29's two sampled pairs per batch row: `(G_i, Ĝ_i)` matching and `(G_j, Ĝ_j)` standing
/// for other goals, each `[batch, channels, height, width]` in [0, 1].
#[derive(Debug, Clone)]
pub struct GoalPairs {
    pub states_i: Tensor<4>,
    pub goals_i: Tensor<4>,
    pub states_j: Tensor<4>,
    pub goals_j: Tensor<4>,
}

impl TwinTowersConfig {
    /// Both towers, with independently drawn weights.
    pub fn try_init(&self, device: &Device) -> Result<TwinTowers, String> {
        Ok(TwinTowers {
            state_tower: self.tower.try_init(device)?,
            goal_tower: self
                .goal_tower
                .as_ref()
                .unwrap_or(&self.tower)
                .try_init(device)?,
        })
    }
}

impl TwinTowers {
    /// The state tower's configuration (the goal tower's too, unless goals have their own size).
    pub fn tower_config(&self) -> &EmbeddingTowerConfig {
        self.state_tower.config()
    }

    /// The goal tower's configuration.
    pub fn goal_tower_config(&self) -> &EmbeddingTowerConfig {
        self.goal_tower.config()
    }

    /// `[batch, embedding]` embeddings of agent states.
    pub fn embed_states(&self, states: Tensor<4>) -> Tensor<2> {
        self.state_tower.forward(states)
    }

    /// `[batch, embedding]` embeddings of cross-domain goals.
    pub fn embed_goals(&self, goals: Tensor<4>) -> Tensor<2> {
        self.goal_tower.forward(goals)
    }

    /// Eq. 28 row by row: `[batch]` rewards of `states[k]` for `goals[k]`.
    pub fn reward(&self, states: Tensor<4>, goals: Tensor<4>) -> Tensor<1> {
        dot_rows(self.embed_states(states), self.embed_goals(goals))
    }

    /// `[batch]` rewards of `states` for one goal, given its `[1, embedding]` embedding (the RL
    /// case: the goal is embedded once, every sampled state is scored against it).
    pub fn rewards_for_goal(&self, states: Tensor<4>, goal_embedding: Tensor<2>) -> Tensor<1> {
        self.embed_states(states)
            .matmul(goal_embedding.transpose())
            .flatten(0, 1)
    }

    /// Eq. 29, averaged over the batch:
    /// `max(0, R(G_j, Ĝ_i) - R(G_i, Ĝ_i) + 1) + max(0, R(G_i, Ĝ_j) - R(G_i, Ĝ_i) + 1)`.
    /// Each tower sees its `i` and `j` images as one batch, so batch norm sees both.
    pub fn hinge_loss(&self, pairs: GoalPairs) -> Tensor<1> {
        let batch = pairs.states_i.dims()[0];
        let states = self.embed_states(Tensor::cat(vec![pairs.states_i, pairs.states_j], 0));
        let goals = self.embed_goals(Tensor::cat(vec![pairs.goals_i, pairs.goals_j], 0));
        let (state_i, state_j) = split_rows(states, batch);
        let (goal_i, goal_j) = split_rows(goals, batch);
        let matching = dot_rows(state_i.clone(), goal_i.clone());
        let other_state = dot_rows(state_j, goal_i);
        let other_goal = dot_rows(state_i, goal_j);
        let hinge =
            |mismatched: Tensor<1>| relu((mismatched - matching.clone()).add_scalar(MARGIN));
        (hinge(other_state) + hinge(other_goal)).mean()
    }
}

/// The first `rows` rows and the rest.
fn split_rows(x: Tensor<2>, rows: usize) -> (Tensor<2>, Tensor<2>) {
    let total = x.dims()[0];
    (x.clone().slice(0..rows), x.slice(rows..total))
}

/// `[batch]` dot products of matching rows.
fn dot_rows(a: Tensor<2>, b: Tensor<2>) -> Tensor<1> {
    (a * b).sum_dim(1).flatten(0, 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::momentum::MomentumConfig;
    use burn::optim::{GradientsParams, SgdConfig};

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    fn small_config(side: usize) -> TwinTowersConfig {
        TwinTowersConfig::new(
            EmbeddingTowerConfig::new(1, side, side)
                .with_conv1_filters(4)
                .with_conv2_filters(8)
                .with_hidden(16)
                .with_embedding(8),
        )
    }

    fn random_images(batch: usize, side: usize, device: &Device) -> Tensor<4> {
        Tensor::random(
            [batch, 1, side, side],
            burn::tensor::Distribution::Uniform(0.0, 1.0),
            device,
        )
    }

    #[test]
    fn the_reward_is_the_dot_product_of_the_two_embeddings() {
        let device = device();
        let towers = small_config(16).try_init(&device).unwrap();
        let (states, goals) = (random_images(3, 16, &device), random_images(3, 16, &device));
        let reward: Vec<f32> = towers
            .reward(states.clone(), goals.clone())
            .into_data()
            .iter()
            .collect();
        let phi_s: Vec<f32> = towers
            .embed_states(states.clone())
            .into_data()
            .iter()
            .collect();
        let phi_g: Vec<f32> = towers
            .embed_goals(goals.clone())
            .into_data()
            .iter()
            .collect();
        for k in 0..3 {
            let dot: f32 = (0..8).map(|d| phi_s[k * 8 + d] * phi_g[k * 8 + d]).sum();
            assert!(
                (reward[k] - dot).abs() < 1e-4,
                "{k}: {} vs {dot}",
                reward[k]
            );
        }
        let one_goal = towers.embed_goals(goals.slice(0..1));
        let for_goal: Vec<f32> = towers
            .rewards_for_goal(states, one_goal)
            .into_data()
            .iter()
            .collect();
        assert!((for_goal[0] - reward[0]).abs() < 1e-4);
        assert_eq!(for_goal.len(), 3);
    }

    #[test]
    fn the_two_towers_have_separate_weights() {
        let device = device();
        let towers = small_config(16).try_init(&device).unwrap();
        let images = random_images(2, 16, &device);
        let states = towers.embed_states(images.clone());
        let goals = towers.embed_goals(images);
        let difference: f32 = (states - goals).abs().sum().into_scalar();
        assert!(difference > 1e-3, "the towers embed an image alike");
    }

    #[test]
    fn goals_may_come_in_their_own_size() {
        let device = device();
        let small = small_config(16);
        let goal_tower = EmbeddingTowerConfig {
            height: 12,
            width: 20,
            ..small.tower.clone()
        };
        let towers = small
            .with_goal_tower(Some(goal_tower))
            .try_init(&device)
            .unwrap();
        assert_eq!(towers.goal_tower_config().width, 20);
        assert_eq!(towers.tower_config().width, 16);
        let goals = Tensor::random(
            [3, 1, 12, 20],
            burn::tensor::Distribution::Uniform(0.0, 1.0),
            &device,
        );
        let rewards = towers.reward(random_images(3, 16, &device), goals);
        assert_eq!(rewards.dims(), [3]);
    }

    /// A one-row batch whose embeddings are fixed by hand, to check eq. 29 itself: the hinge
    /// of each mismatched reward against the matching one.
    #[test]
    fn the_hinge_loss_is_eq_29() {
        let device = device();
        let towers = small_config(16).try_init(&device).unwrap();
        let pairs = GoalPairs {
            states_i: random_images(4, 16, &device),
            goals_i: random_images(4, 16, &device),
            states_j: random_images(4, 16, &device),
            goals_j: random_images(4, 16, &device),
        };
        let loss: f32 = towers.hinge_loss(pairs.clone()).into_scalar();
        // Recompute with the same batch statistics the loss used: both halves at once.
        let states = towers.embed_states(Tensor::cat(
            vec![pairs.states_i.clone(), pairs.states_j.clone()],
            0,
        ));
        let goals = towers.embed_goals(Tensor::cat(vec![pairs.goals_i, pairs.goals_j], 0));
        let s: Vec<f32> = states.into_data().iter().collect();
        let g: Vec<f32> = goals.into_data().iter().collect();
        let r = |a: usize, b: usize| (0..8).map(|d| s[a * 8 + d] * g[b * 8 + d]).sum::<f32>();
        let expected: f32 = (0..4)
            .map(|k| {
                let matching = r(k, k);
                (r(4 + k, k) - matching + 1.0).max(0.0) + (r(k, 4 + k) - matching + 1.0).max(0.0)
            })
            .sum::<f32>()
            / 4.0;
        assert!((loss - expected).abs() < 1e-4, "{loss} vs {expected}");
    }

    #[test]
    fn the_hinge_loss_trains_both_towers() {
        let device = device().autodiff();
        let towers = small_config(16).try_init(&device).unwrap();
        let pairs = GoalPairs {
            states_i: random_images(4, 16, &device),
            goals_i: random_images(4, 16, &device),
            states_j: random_images(4, 16, &device),
            goals_j: random_images(4, 16, &device),
        };
        let gradients = towers.hinge_loss(pairs).backward();
        for (tower, weight) in [
            ("state", &towers.state_tower.fc2_weight()),
            ("goal", &towers.goal_tower.fc2_weight()),
        ] {
            let grad = weight.grad(&gradients).expect("a gradient");
            let size: f32 = grad.abs().sum().into_scalar();
            assert!(size > 0.0, "the {tower} tower got no gradient");
        }
    }

    /// Bright squares at the top left or the bottom right of a noisy picture: class 0 or 1.
    fn class_image(class: usize, flip: bool, device: &Device) -> Tensor<4> {
        let side = 16;
        let mut pixels = vec![0.1f32; side * side];
        let (top, left) = if class == 0 { (2, 2) } else { (9, 9) };
        let (top, left) = if flip { (left, top) } else { (top, left) };
        for row in top..top + 5 {
            for col in left..left + 5 {
                pixels[row * side + col] = 0.9;
            }
        }
        Tensor::from_data(TensorData::new(pixels, [1, 1, side, side]), device)
    }

    #[test]
    fn training_ranks_matching_pairs_above_mismatched_ones() {
        let device = device().autodiff();
        device.seed(3);
        let mut towers = small_config(16).try_init(&device).unwrap();
        // States and goals of one class look unlike each other (the goal's square is mirrored),
        // so the towers must learn the correspondence.
        let batch = |device: &Device| {
            let classes = [0usize, 1, 0, 1, 1, 0, 1, 0];
            let states_i = classes.iter().map(|&c| class_image(c, false, device));
            let goals_i = classes.iter().map(|&c| class_image(c, true, device));
            let states_j = classes.iter().map(|&c| class_image(1 - c, false, device));
            let goals_j = classes.iter().map(|&c| class_image(1 - c, true, device));
            GoalPairs {
                states_i: Tensor::cat(states_i.collect(), 0),
                goals_i: Tensor::cat(goals_i.collect(), 0),
                states_j: Tensor::cat(states_j.collect(), 0),
                goals_j: Tensor::cat(goals_j.collect(), 0),
            }
        };
        let mut optim = SgdConfig::new()
            .with_momentum(Some(
                MomentumConfig::new().with_momentum(0.9).with_dampening(0.0),
            ))
            .init();
        let first: f32 = towers.hinge_loss(batch(&device)).into_scalar();
        for _ in 0..60 {
            let loss = towers.hinge_loss(batch(&device));
            let grads = GradientsParams::from_grads(loss.backward(), &towers);
            towers = optim.step(1e-2, towers, grads);
        }
        let last: f32 = towers.hinge_loss(batch(&device)).into_scalar();
        assert!(last < 0.25 * first, "{first} -> {last}");
        // At inference (running statistics) the matching goal out-rewards the other one.
        let towers = towers.valid();
        let inner = device.inner();
        for class in 0..2 {
            let state = class_image(class, false, &inner);
            let right = towers.reward(state.clone(), class_image(class, true, &inner));
            let wrong = towers.reward(state, class_image(1 - class, true, &inner));
            let (right, wrong): (f32, f32) = (right.into_scalar(), wrong.into_scalar());
            assert!(right > wrong, "class {class}: {right} <= {wrong}");
        }
    }
}
