//! Image ILPO and BCO on small platformer pictures (NdArray): the pipelines run end to end
//! on pictures, and pictures of the wrong size or shape are refused clearly.

mod common;

use common::temp_plan;
use perceptual_goals::data::{Demonstrations, record_platformer_demonstrations};
use perceptual_goals::device::ndarray;
use perceptual_goals::envs::platformer::PlatformerExpertOptions;
use perceptual_goals::envs::{Env, Platformer, PlatformerConfig};
use perceptual_goals::imitation::bco::{BcoConfig, train_bco};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, LatentDistance, latent_usage, remap_actions, train_latent_policy,
};
use perceptual_goals::train::learner::StepProgress;

/// One easy training level in 16x16 pictures, with short episodes.
fn level(image_side: usize) -> PlatformerConfig {
    PlatformerConfig {
        levels: 1,
        image_side,
        max_steps: 40,
        ..PlatformerConfig::default()
    }
}

fn demos(config: &PlatformerConfig, episodes: usize) -> Demonstrations {
    let mut env = Platformer::new(config.clone()).unwrap();
    let options = PlatformerExpertOptions {
        random_action_share: 0.2,
    };
    record_platformer_demonstrations(&mut env, episodes, options, 0).unwrap()
}

fn ilpo_config() -> IlpoConfig {
    IlpoConfig {
        num_latents: Some(3),
        epochs: 1,
        batch_size: 8,
        learning_rate: 1e-3,
        remap_env_steps: 24,
        remap_batch_size: 8,
        exploration: 0.2,
        eval_exploration: 0.1,
        latent_distance: LatentDistance::Embedding,
        eval_every: 12,
        eval_episodes: 2,
        ..IlpoConfig::default()
    }
}

#[test]
fn image_ilpo_trains_on_pictures_and_remaps_in_the_game() {
    let device = ndarray();
    let config = level(16);
    let demos = demos(&config, 2);
    let ilpo = ilpo_config();
    let latent = train_latent_policy(&demos, 7, &ilpo, &temp_plan(1).plan, 0, &device).unwrap();
    assert_eq!(latent.num_latents(), 3);
    assert_eq!(latent.state_dim(), 3 * 16 * 16);
    let usage = latent_usage(&latent, &demos, &device);
    assert!((usage.closest.iter().sum::<f64>() - 1.0).abs() < 1e-9);

    let make_env = || -> Box<dyn Env> { Box::new(Platformer::new(level(16)).unwrap()) };
    let mut env = make_env();
    let outcome = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &ilpo,
        0,
        &device,
        &mut StepProgress::silent(),
    )
    .unwrap();
    let steps: Vec<usize> = outcome.curve.iter().map(|p| p.env_steps).collect();
    assert_eq!(steps, vec![0, 12, 24]);
    // The only reward is the coin's 10, so every mean return is 10 times a success rate.
    for point in &outcome.curve {
        assert!((0.0..=10.0).contains(&point.eval_return_mean), "{point:?}");
    }
    let (latents, actions) = outcome
        .policy
        .latents_and_actions(&[&env.reset(3), &env.reset(4)]);
    assert!(latents.iter().all(|&z| z < 3) && actions.iter().all(|&a| a < 7));
}

#[test]
fn image_bco_labels_the_demonstrations_and_clones_them() {
    let device = ndarray();
    let config = level(16);
    let make_env = || -> Box<dyn Env> { Box::new(Platformer::new(level(16)).unwrap()) };
    let mut env = make_env();
    let bco = BcoConfig {
        env_steps: 40,
        steps_per_iteration: 20,
        gradient_steps: 5,
        batch_size: 8,
        learning_rate: 1e-3,
        eval_episodes: 2,
        eval_every: None,
        exploration: 0.2,
        eval_exploration: 0.1,
    };
    let outcome = train_bco(
        &demos(&config, 2),
        env.as_mut(),
        &make_env,
        &bco,
        0,
        &device,
        &mut StepProgress::silent(),
    )
    .unwrap();
    assert_eq!(
        outcome
            .curve
            .iter()
            .map(|p| p.env_steps)
            .collect::<Vec<_>>(),
        vec![20, 40]
    );
}

#[test]
fn pictures_of_the_wrong_size_or_shape_are_refused() {
    let device = ndarray();
    let small = demos(&level(16), 1);
    let ilpo = ilpo_config();
    let latent = train_latent_policy(&small, 7, &ilpo, &temp_plan(1).plan, 0, &device).unwrap();

    // A network for 16x16 pictures in a game showing 32x32 ones.
    let make_env = || -> Box<dyn Env> { Box::new(Platformer::new(level(32)).unwrap()) };
    let mut env = make_env();
    let err = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &ilpo,
        0,
        &device,
        &mut StepProgress::silent(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("768 values"), "{err}");

    // BCO refuses demonstrations of another picture size.
    let err = train_bco(
        &small,
        env.as_mut(),
        &make_env,
        &BcoConfig::default(),
        0,
        &device,
        &mut StepProgress::silent(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("platformer-easy"), "{err}");

    // 24 pixels do not halve evenly through ILPO's four stride-2 layers.
    let odd = demos(&level(24), 1);
    let err = train_latent_policy(&odd, 7, &ilpo, &temp_plan(1).plan, 0, &device)
        .unwrap_err()
        .to_string();
    assert!(err.contains("halve evenly"), "{err}");

    // |Z| = 0.
    let none = IlpoConfig {
        num_latents: Some(0),
        ..ilpo
    };
    let err = train_latent_policy(&small, 7, &none, &temp_plan(1).plan, 0, &device)
        .unwrap_err()
        .to_string();
    assert!(err.contains("num_latents = 0"), "{err}");
}
