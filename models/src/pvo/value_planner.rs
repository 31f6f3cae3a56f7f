//! A planning body for PVO's value network on grid mazes, after Tamar et al.'s value iteration
//! networks (2016): per-pixel perception says which cells are free and which is the goal, value
//! iteration spreads the goal's value through the free cells, and a soft attention reads it out
//! where the agent is.
//!
//! Why: appendix A.3's stride-2 convolutions learn where the agent is relative to the goal, but
//! not the detours that obstacles force, so on unseen obstacle mazes their values follow the
//! Manhattan distance. Value iteration computes shortest paths on any maze size, so what the
//! planner learns from small mazes carries over to larger ones.

use crate::MatmulConv;
use burn::module::Param;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{LeakyRelu, LeakyReluConfig};
use burn::prelude::*;
use burn::tensor::activation::{sigmoid, softmax};
use burn::tensor::ops::PadMode;

/// The moves a backup follows, as `(row, column)` offsets into the picture padded by one:
/// from the cell above, below, left and right (the maze's four actions).
const MOVES: [(usize, usize); 4] = [(0, 1), (2, 1), (1, 0), (1, 2)];
/// Backups between checks whether the values have stopped changing.
const CONVERGENCE_CHECK_EVERY: usize = 8;
/// Starting bias of the free map: every cell free (0.998), so that at first values fall with
/// distance by the discount alone. Starting from 0.98 instead, walls were learned on fewer
/// seeds.
const INITIAL_FREE_LOGIT: f32 = 6.0;

/// Configuration of [`ValuePlanner`].
#[derive(Config, Debug, PartialEq)]
pub struct ValuePlannerConfig {
    /// Width of the hidden layer of each per-pixel reader.
    #[config(default = 16)]
    pub hidden: usize,
    /// Most value-iteration backups; it stops earlier once the values no longer change, which
    /// they do after as many backups as the longest shortest path. `None` for half the
    /// picture's pixels, at least the longest path a maze drawn one pixel per cell can have.
    #[config(default = "None")]
    pub max_iterations: Option<usize>,
    /// The value kept across one move: the targets' discount `gamma`, so that a free path of
    /// `d` moves is worth `gamma^d` as the targets `gamma^(T-t-1)` are.
    #[config(default = 0.99)]
    pub discount: f32,
}

/// The planner's per-cell maps, each `[batch, 1, height, width]`.
#[derive(Debug, Clone)]
pub struct Perception {
    /// In (0, 1): how far a backup passes through the cell.
    pub free: Tensor<4>,
    /// Sums to 1 over each picture: the value each cell has as the goal. A softmax over logits
    /// standardised across the picture, so that one distinct pixel can take it all, but many
    /// pixels of one colour (the floor, the obstacles) cannot.
    pub goal: Tensor<4>,
    /// Sums to 1 over each picture: where the value is read out.
    pub agent: Tensor<4>,
}

/// `V(s) = alpha * sum_x softmax(a)(x) * v_K(x) + beta`, where `v_0 = g` and
/// `v_{k+1}(x) = max(g(x), f(x) * gamma * max_m v_k(x + m))` over the four moves `m`: `f`, `g`
/// and `a` are the free, goal and agent maps a per-pixel network reads off the picture, and
/// `gamma` is the targets' discount. `K` is where `v` stops changing. Like A.3's network, it
/// returns the value in units of the targets' spread about their mean ([`crate::ValueNetwork`]
/// maps it back), and starts from `alpha` and `beta` that make `V` the read-out itself: with
/// `alpha` and `beta` at 1 and 0 instead, a 12x12 maze's small target spread left the read-out
/// too weak to train in 400 steps.
#[derive(Module, Debug)]
pub struct ValuePlanner {
    /// One per-pixel network per map, so that learning to find the agent and the goal does
    /// not shape the features that tell obstacles from free cells.
    free_reader: PixelReader,
    goal_reader: PixelReader,
    agent_reader: PixelReader,
    /// `ln alpha` and `beta`, from the read-out value to the targets' standardised units.
    log_output_scale: Param<Tensor<1>>,
    output_bias: Param<Tensor<1>>,
    #[module(skip)]
    max_iterations: usize,
    #[module(skip)]
    discount: f32,
}

impl ValuePlannerConfig {
    /// The planner for pictures of `channels` x `height` x `width`, whose output is
    /// standardised by the targets' mean `value_offset` and spread `value_scale`; it starts
    /// as `V = read-out`, already a value in [0, 1] that falls with distance. An error for a
    /// zero size or a spread that is not positive.
    pub fn try_init(
        &self,
        channels: usize,
        height: usize,
        width: usize,
        (value_offset, value_scale): (f32, f32),
        device: &Device,
    ) -> Result<ValuePlanner, String> {
        if !(value_scale.is_finite() && value_scale > 0.0) {
            return Err(format!(
                "the value planner needs a positive target spread, got {value_scale}"
            ));
        }
        if self.hidden == 0 || channels == 0 || height == 0 || width == 0 {
            return Err(format!(
                "the value planner needs a non-empty picture and hidden width, got \
                 {height}x{width}x{channels} and hidden {}",
                self.hidden
            ));
        }
        let max_iterations = self.max_iterations.unwrap_or((height * width).div_ceil(2));
        if max_iterations == 0 {
            return Err("the value planner needs at least one backup".into());
        }
        if !(self.discount > 0.0 && self.discount <= 1.0) {
            return Err(format!(
                "the value planner's discount must lie in (0, 1], got {}",
                self.discount
            ));
        }
        let reader = || PixelReader::new(channels, self.hidden, device);
        Ok(ValuePlanner {
            free_reader: reader().starting_at(INITIAL_FREE_LOGIT, device),
            goal_reader: reader(),
            agent_reader: reader(),
            log_output_scale: Param::from_tensor(Tensor::from_floats([-value_scale.ln()], device)),
            output_bias: Param::from_tensor(Tensor::from_floats(
                [-value_offset / value_scale],
                device,
            )),
            max_iterations,
            discount: self.discount,
        })
    }
}

impl ValuePlanner {
    /// What the planner sees in `[batch, channels, height, width]` images: how free each
    /// cell is, how much it is the goal, and the read-out's attention on the agent.
    pub fn perceive(&self, images: Tensor<4>) -> Perception {
        let [batch, _, height, width] = images.dims();
        let spatial_softmax = |reader: &PixelReader| {
            let logits = reader
                .forward(images.clone())
                .reshape([batch, height * width]);
            // Standardised over the picture, a pixel unlike the rest stands out by about the
            // square root of the pixel count, a colour covering much of the picture by about 1.
            let centred = logits.clone() - logits.mean_dim(1);
            let spread = centred
                .clone()
                .powf_scalar(2.0)
                .mean_dim(1)
                .add_scalar(1e-6)
                .sqrt();
            softmax(centred / spread, 1).reshape([batch, 1, height, width])
        };
        Perception {
            free: sigmoid(self.free_reader.forward(images.clone())),
            goal: spatial_softmax(&self.goal_reader),
            agent: spatial_softmax(&self.agent_reader),
        }
    }

    /// `[batch, channels, height, width]` images in [0, 1] to `[batch]` values, standardised.
    pub fn forward(&self, images: Tensor<4>) -> Tensor<1> {
        let Perception { free, goal, agent } = self.perceive(images);
        let [batch, _, height, width] = agent.dims();
        let agent = agent.reshape([batch, height * width]);
        // The discount folds into the free map: `f * gamma * max` is one multiplication.
        let passage = free.mul_scalar(self.discount);
        let mut value = goal.clone();
        for iteration in 1..=self.max_iterations {
            let next = backup(&value, &passage, &goal);
            let check = iteration % CONVERGENCE_CHECK_EVERY == 0;
            let converged = check && unchanged(&value, &next);
            value = next;
            if converged {
                break;
            }
        }
        let read_out = (value.reshape([batch, height * width]) * agent)
            .sum_dim(1)
            .reshape([batch]);
        read_out * self.log_output_scale.val().exp() + self.output_bias.val()
    }
}

/// A map read off each pixel alone: a 1x1 convolution, a leaky ReLU, and a 1x1 convolution to
/// one logit.
#[derive(Module, Debug)]
struct PixelReader {
    hidden: Conv2d,
    output: Conv2d,
    activation: LeakyRelu,
}

impl PixelReader {
    /// A reader with burn's default initialisation: its logits differ from colour to colour,
    /// which breaks the tie between the goal and agent maps.
    fn new(channels: usize, hidden: usize, device: &Device) -> Self {
        Self {
            hidden: Conv2dConfig::new([channels, hidden], [1, 1]).init(device),
            output: Conv2dConfig::new([hidden, 1], [1, 1]).init(device),
            activation: LeakyReluConfig::new().with_negative_slope(0.2).init(),
        }
    }

    /// The same reader giving `logit` for every pixel at first: its output weights zeroed, so
    /// no colour starts deep in the sigmoid's flat tail, where its gradient vanishes.
    fn starting_at(mut self, logit: f32, device: &Device) -> Self {
        let shape = self.output.weight.val().dims();
        self.output.weight = Param::from_tensor(Tensor::zeros(shape, device));
        self.output.bias = Some(Param::from_tensor(Tensor::from_floats([logit], device)));
        self
    }

    /// `[batch, channels, height, width]` to `[batch, 1, height, width]` logits.
    fn forward(&self, images: Tensor<4>) -> Tensor<4> {
        let hidden = self.activation.forward(self.hidden.matmul_forward(images));
        self.output.matmul_forward(hidden)
    }
}

/// One value-iteration backup: the best neighbour's value times the cell's `passage` (how free
/// it is, discounted), and never below the goal map. Cells past the picture's edge are worth 0.
fn backup(value: &Tensor<4>, passage: &Tensor<4>, goal: &Tensor<4>) -> Tensor<4> {
    let [batch, channels, height, width] = value.dims();
    let padded = value.clone().pad((1, 1, 1, 1), PadMode::Constant(0.0));
    let best = MOVES
        .iter()
        .map(|&(row, col)| {
            padded
                .clone()
                .slice([0..batch, 0..channels, row..row + height, col..col + width])
        })
        .reduce(Tensor::max_pair)
        .expect("there are four moves");
    (passage.clone() * best).max_pair(goal.clone())
}

/// Whether a backup left every value as it was (value iteration has then reached its fixed point).
fn unchanged(before: &Tensor<4>, after: &Tensor<4>) -> bool {
    let change: f32 = (after.clone().detach() - before.clone().detach())
        .abs()
        .max()
        .into_scalar();
    change == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::optim::{AdamConfig, GradientsParams};

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    /// A `side` x `side` RGB picture: black floor, red walls at `walls`, the agent blue and the
    /// goal green, as the maze draws them.
    fn picture(
        side: usize,
        walls: &[(usize, usize)],
        agent: (usize, usize),
        goal: (usize, usize),
    ) -> Vec<f32> {
        let mut pixels = vec![0.0f32; 3 * side * side];
        let mut paint = |(row, col): (usize, usize), rgb: [f32; 3]| {
            for (channel, value) in rgb.into_iter().enumerate() {
                pixels[channel * side * side + row * side + col] = value;
            }
        };
        for &wall in walls {
            paint(wall, [0.75, 0.0, 0.0]);
        }
        paint(goal, [0.0, 1.0, 0.0]);
        paint(agent, [0.0, 0.0, 1.0]);
        pixels
    }

    fn batch(pictures: Vec<Vec<f32>>, side: usize, device: &Device) -> Tensor<4> {
        let n = pictures.len();
        let data = TensorData::new(pictures.concat(), [n, 3, side, side]);
        Tensor::from_data(data, device)
    }

    #[test]
    fn one_value_per_picture_and_bad_sizes_are_errors() {
        let device = device();
        let planner = ValuePlannerConfig::new()
            .try_init(3, 6, 7, (0.0, 1.0), &device)
            .unwrap();
        assert_eq!(planner.max_iterations, 21);
        let values = planner.forward(Tensor::zeros([4, 3, 6, 7], &device));
        assert_eq!(values.dims(), [4]);
        assert!(
            ValuePlannerConfig::new()
                .try_init(3, 0, 7, (0.0, 1.0), &device)
                .is_err()
        );
        assert!(
            ValuePlannerConfig::new()
                .with_discount(1.5)
                .try_init(3, 6, 7, (0.0, 1.0), &device)
                .unwrap_err()
                .contains("discount")
        );
        assert!(
            ValuePlannerConfig::new()
                .with_max_iterations(Some(0))
                .try_init(3, 6, 7, (0.0, 1.0), &device)
                .unwrap_err()
                .contains("backup")
        );
    }

    /// Steps from every cell of a `side` x `side` grid to `goal` around `walls` (breadth-first).
    fn distances(
        side: usize,
        walls: &[(usize, usize)],
        goal: (usize, usize),
    ) -> Vec<Option<usize>> {
        let mut distance = vec![None; side * side];
        distance[goal.0 * side + goal.1] = Some(0);
        let mut frontier = std::collections::VecDeque::from([goal]);
        while let Some((row, col)) = frontier.pop_front() {
            let here = distance[row * side + col].unwrap();
            let neighbours = [
                (row.wrapping_sub(1), col),
                (row + 1, col),
                (row, col.wrapping_sub(1)),
                (row, col + 1),
            ];
            for (r, c) in neighbours {
                if r < side
                    && c < side
                    && !walls.contains(&(r, c))
                    && distance[r * side + c].is_none()
                {
                    distance[r * side + c] = Some(here + 1);
                    frontier.push_back((r, c));
                }
            }
        }
        distance
    }

    /// Trained on an open picture and one with a wall down a column, the planner values the
    /// far side of an unseen wall across a row by its path around it, not its straight-line
    /// distance.
    #[test]
    fn learns_values_that_go_around_walls() {
        let device = device().autodiff();
        device.seed(0);
        let gamma = 0.9f32;
        let side = 7;
        let goal = (0, 0);
        let column_wall: Vec<(usize, usize)> = (0..side - 1).map(|row| (row, 1)).collect();
        // Training: the agent at every free cell, valued gamma^(steps to the goal).
        let mut pictures = Vec::new();
        let mut targets = Vec::new();
        for walls in [&[][..], &column_wall] {
            let distance = distances(side, walls, goal);
            for row in 0..side {
                for col in 0..side {
                    if let Some(steps @ 1..) = distance[row * side + col] {
                        pictures.push(picture(side, walls, (row, col), goal));
                        targets.push(gamma.powi(steps as i32));
                    }
                }
            }
        }
        let count = targets.len();
        let images = batch(pictures, side, &device);
        let targets = Tensor::<1>::from_data(TensorData::new(targets, [count]), &device);
        let mut planner = ValuePlannerConfig::new()
            .with_discount(gamma)
            .try_init(3, side, side, (0.0, 1.0), &device)
            .unwrap();
        let mut optim = AdamConfig::new().init();
        let loss = |planner: &ValuePlanner| {
            (planner.forward(images.clone()) - targets.clone())
                .powf_scalar(2.0)
                .mean()
        };
        let first: f32 = loss(&planner).into_scalar();
        for _ in 0..300 {
            let grads = GradientsParams::from_grads(loss(&planner).backward(), &planner);
            planner = optim.step(3e-2, planner, grads);
        }
        let last: f32 = loss(&planner).into_scalar();
        assert!(last < 0.05 * first, "loss {first} -> {last}");

        // Unseen: a wall across row 1 but for its last cell. The cell below the goal is two
        // steps away in a straight line but fourteen around the wall.
        let wall: Vec<(usize, usize)> = (0..side - 1).map(|col| (1, col)).collect();
        let near_but_walled = picture(side, &wall, (2, 0), goal);
        let far_but_open = picture(side, &wall, (0, 5), goal);
        let values: Vec<f32> = planner
            .forward(batch(vec![near_but_walled, far_but_open], side, &device))
            .into_data()
            .iter()
            .collect();
        assert!(
            values[0] < values[1],
            "behind the wall {} should be worth less than five open steps {}",
            values[0],
            values[1]
        );
    }
}
