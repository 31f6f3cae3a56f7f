//! Train a DQN expert on CartPole-v1 with the crate's `DqnTrainer`, then evaluate its best
//! greedy policy on fresh episodes.
//!
//! It shows the one DQN loop every method here plugs into: the reward (`EnvReward`, the
//! environment's own) and the bootstrap target (`MaxTargetQ`) are arguments, which is where PRF,
//! CDPR and PVO put theirs. Runs in about 20 s on two cores:
//!
//! ```text
//! cargo run --release --example dqn_cartpole
//! ```

use burn::prelude::Device;
use perceptual_goals::dqn::{DqnConfig, DqnTrainer, EnvReward, MaxTargetQ};
use perceptual_goals::envs::make;
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::{Greedy, RandomPolicy};
use rand::SeedableRng;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> perceptual_goals::Result<()> {
    // Any burn device: Flex or NdArray on the CPU, a wgpu device on a GPU.
    let device = Device::flex();
    let make_env = || make("cartpole").expect("a known environment");
    let mut env = make_env();

    // The tuned CartPole settings, shortened: a smaller network, at most 20,000 env steps,
    // stopping as soon as a greedy evaluation averages 475 (CartPole's "solved").
    let config = DqnConfig::cartpole();
    let mut trainer = DqnTrainer::new(config, env.spec(), 0, &device)?;
    let outcome = trainer.run(&mut env, &make_env, &mut EnvReward, &MaxTargetQ, &mut ())?;
    for point in &outcome.evaluations {
        println!(
            "env steps {:>6}  greedy return {:6.1} ± {:5.1}",
            point.env_steps, point.eval_return_mean, point.eval_return_std
        );
    }

    // The best evaluated network, as a greedy policy on 20 episodes it has not seen.
    let (best, network) = outcome.best.expect("at least one evaluation");
    let mut expert = Greedy::new(&network, env.spec().observation, &device);
    let greedy = evaluate(&make_env, &mut expert, 20, 1);
    let mut random = RandomPolicy {
        num_actions: env.spec().num_actions(),
        rng: rand::rngs::StdRng::seed_from_u64(1),
    };
    let chance = evaluate(&make_env, &mut random, 20, 1);
    println!(
        "best network (from {} env steps): {:.1} ± {:.1} over 20 new episodes; random actions {:.1}",
        best.env_steps,
        greedy.mean(),
        greedy.std(),
        chance.mean()
    );
    Ok(())
}
