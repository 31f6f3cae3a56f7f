//! ILPO step 2 (§7.2.3): interact, label each transition with the latent it looks like, and
//! learn `pi_xi(a | z, s)` by cross-entropy, with the latent network frozen.

use super::{IlpoConfig, IlpoPolicy, LatentDistance};
use crate::adam::tensorflow_adam;
use crate::evaluation::{CurvePoint, evaluate};
use crate::interaction::Interaction;
use crate::policy::Policy;
use crate::replay::ReplayBuffer;
use crate::seeding::initialise_seeded;
use crate::{Error, Result};
use burn::optim::GradientsParams;
use burn::prelude::*;
use perceptual_goals_envs::{Env, ObservationSpace};
use perceptual_goals_models::{ActionRemapNetworkConfig, LatentPolicyNetwork};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// What step 2 produced.
pub struct RemapOutcome {
    pub policy: IlpoPolicy,
    /// Greedy evaluations, the first before any interaction.
    pub curve: Vec<CurvePoint>,
    pub env_steps: usize,
}

/// Learns the action remapping for a trained latent policy network in `env`.
pub fn remap_actions(
    latent: &LatentPolicyNetwork,
    env: &mut dyn Env,
    make_eval_env: &dyn Fn() -> Box<dyn Env>,
    config: &IlpoConfig,
    seed: u64,
    device: &Device,
) -> Result<RemapOutcome> {
    let spec = env.spec();
    let ObservationSpace::Vector { dim } = spec.observation else {
        return Err(Error::Config("ILPO here takes vector states".into()));
    };
    if config.remap_batch_size == 0 || config.eval_every == 0 || config.eval_episodes == 0 {
        return Err(Error::Config(
            "remap_batch_size, eval_every and eval_episodes must be at least 1".into(),
        ));
    }
    if !(0.0..=1.0).contains(&config.exploration) {
        return Err(Error::Config(format!(
            "exploration must be in [0, 1], got {}",
            config.exploration
        )));
    }
    let train_device = device.clone().autodiff();
    let inner = device.clone().inner();
    let latent = latent.valid();
    let num_latents = latent.num_latents();
    let mut remap = initialise_seeded(
        ActionRemapNetworkConfig::new(dim, num_latents, spec.num_actions()).init(&train_device),
        &train_device,
        seed,
    );
    let mut optimizer = tensorflow_adam().init();
    let mut buffer = ReplayBuffer::new(spec.observation, config.remap_env_steps.max(1))?;
    let mut rng = StdRng::seed_from_u64(seed);

    // The acting copy (no autodiff) is refreshed after each update, not rebuilt every step.
    let mut agent = IlpoPolicy::new(&latent, &remap, spec.observation, &inner);
    let evaluate_now = |agent: &mut IlpoPolicy, steps: usize| {
        CurvePoint::new(
            steps,
            &evaluate(make_eval_env, agent, config.eval_episodes, seed),
        )
    };
    let mut curve = vec![evaluate_now(&mut agent, 0)];
    let mut play = Interaction::start(env, seed, 0);
    for step in 1..=config.remap_env_steps {
        let action = if rng.random_bool(config.exploration) {
            rng.random_range(0..spec.num_actions())
        } else {
            agent.act(&[play.observation()])[0]
        };
        play.step(action, &mut buffer)?;

        if buffer.len() >= config.remap_batch_size {
            let batch = buffer.sample(config.remap_batch_size, &mut rng, &inner);
            let states = batch.observations.into_vectors().expect("vector states");
            let next = batch
                .next_observations
                .into_vectors()
                .expect("vector states");
            let labels = latent.closest_latent(
                states.clone(),
                next,
                config.latent_distance == LatentDistance::Embedding,
            );
            let loss = remap.loss(
                states.autodiff(),
                labels.autodiff(),
                batch.actions.autodiff(),
            );
            let grads = GradientsParams::from_grads(loss.backward(), &remap);
            remap = optimizer.step(config.remap_learning_rate, remap, grads);
            agent.remap = remap.valid();
        }
        if step % config.eval_every == 0 || step == config.remap_env_steps {
            curve.push(evaluate_now(&mut agent, step));
        }
    }
    Ok(RemapOutcome {
        policy: agent,
        curve,
        env_steps: config.remap_env_steps,
    })
}
