//! ILPO and BCO on the NdArray CPU backend: short trainings that imitate, and bad input.

mod common;

use burn::prelude::*;
use common::{Balancer, temp_plan};
use perceptual_goals::data::{Demonstrations, record_demonstrations};
use perceptual_goals::device::ndarray;
use perceptual_goals::envs::make;
use perceptual_goals::imitation::bco::{BcoConfig, train_bco};
use perceptual_goals::imitation::bco_lockstep::train_bco_lockstep;
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, latent_usage, remap_actions, remap_actions_lockstep, train_latent_policy,
};
use perceptual_goals::train::learner::StepProgress;

/// Observation-only demonstrations of the controller with 25% random actions.
fn demos() -> Demonstrations {
    let mut env = make("cartpole").unwrap();
    let mut demos = record_demonstrations(env.as_mut(), &mut Balancer, 1, 6_000, 0.25, 5).unwrap();
    for episode in &mut demos.episodes {
        episode.actions = None;
    }
    demos
}

#[test]
fn ilpo_imitates_from_observations_and_a_few_interactions() {
    let device = ndarray();
    let demos = demos();
    let config = IlpoConfig {
        epochs: 4,
        learning_rate: 1e-3,
        remap_env_steps: 300,
        eval_every: 100,
        eval_episodes: 5,
        ..IlpoConfig::default()
    };
    let latent = train_latent_policy(
        &demos,
        2,
        &config,
        &temp_plan(config.epochs).plan,
        0,
        &device,
    )
    .unwrap();
    let usage = latent_usage(&latent, &demos, &device);
    assert!(
        usage.closest.iter().all(|&u| u > 0.1),
        "both latents explain transitions: {usage:?}"
    );

    let make_env = || make("cartpole").unwrap();
    let mut env = make_env();
    let outcome = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &config,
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
        vec![0, 100, 200, 300]
    );
    let last = outcome.curve.last().unwrap().eval_return_mean;
    assert!(
        last > 150.0,
        "ILPO after 300 env steps: {:?}",
        outcome.curve
    );

    // The same remapping with each transition weighted by 1 / p(a | s) learns as well.
    let weighted = IlpoConfig {
        remap_importance_weights: true,
        ..config
    };
    let mut env = make_env();
    let outcome = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &weighted,
        0,
        &device,
        &mut StepProgress::silent(),
    )
    .unwrap();
    let last = outcome.curve.last().unwrap().eval_return_mean;
    assert!(
        last > 150.0,
        "weighted ILPO after 300 env steps: {:?}",
        outcome.curve
    );
}

#[test]
fn bco_beats_random_within_its_budget() {
    let device = ndarray();
    let make_env = || make("cartpole").unwrap();
    let mut env = make_env();
    let config = BcoConfig {
        env_steps: 200,
        gradient_steps: 200,
        learning_rate: 1e-3,
        eval_episodes: 5,
        ..BcoConfig::default()
    };
    let outcome = train_bco(
        &demos(),
        env.as_mut(),
        &make_env,
        &config,
        0,
        &device,
        &mut StepProgress::silent(),
    )
    .unwrap();
    assert_eq!(
        outcome.curve.len(),
        4,
        "one evaluation per 50-step iteration"
    );
    let best = outcome
        .curve
        .iter()
        .map(|p| p.eval_return_mean)
        .fold(0.0, f64::max);
    assert!(best > 60.0, "BCO curve: {:?}", outcome.curve);
}

#[test]
fn remapping_seeds_in_lockstep_are_the_runs_of_their_seeds() {
    let device = ndarray();
    let demos = demos();
    let step1 = IlpoConfig {
        epochs: 2,
        learning_rate: 1e-3,
        ..IlpoConfig::default()
    };
    let train = |seed| {
        let plan = temp_plan(step1.epochs);
        train_latent_policy(&demos, 2, &step1, &plan.plan, seed, &device).unwrap()
    };
    // Seeds 0 and 2 share a latent network, as the full run's seeds do; seed 5 has its own.
    let (shared, own) = (train(0), train(5));
    let latents = [&shared, &shared, &own];
    let seeds = [0, 2, 5];
    let make_env = || make("cartpole").unwrap();
    let probe = Tensor::<2>::from_floats(
        [[0.01, -0.2, 0.03, 0.4], [-0.05, 0.3, -0.02, -0.6]],
        &device,
    );
    for weighted in [false, true] {
        let config = IlpoConfig {
            remap_env_steps: 120,
            eval_every: 40,
            eval_episodes: 3,
            remap_importance_weights: weighted,
            reset_after_eval: weighted,
            eval_fresh_starts: weighted,
            ..step1.clone()
        };
        let mut envs: Vec<_> = seeds.iter().map(|_| make_env()).collect();
        let together = remap_actions_lockstep(
            &latents,
            &mut envs,
            &make_env,
            &config,
            &seeds,
            &device,
            &mut StepProgress::silent(),
        )
        .unwrap();
        assert_eq!(together.len(), seeds.len());
        for ((outcome, latent), &seed) in together.iter().zip(latents).zip(&seeds) {
            let mut env = make_env();
            let alone = remap_actions(
                latent,
                env.as_mut(),
                &make_env,
                &config,
                seed,
                &device,
                &mut StepProgress::silent(),
            )
            .unwrap();
            assert_eq!(
                outcome.curve, alone.curve,
                "seed {seed}, weighted {weighted}"
            );
            let codes = Tensor::<1, Int>::from_ints([0, 1], &device);
            let difference = (outcome.policy.remap.forward(probe.clone(), codes.clone())
                - alone.policy.remap.forward(probe.clone(), codes))
            .abs()
            .max()
            .into_scalar::<f32>();
            assert!(
                difference < 1e-5,
                "seed {seed}: logits differ by {difference}"
            );
        }
    }
    let mut envs = vec![make_env(), make("acrobot").unwrap()];
    let config = IlpoConfig::default();
    let err = remap_actions_lockstep(
        &[&shared, &shared],
        &mut envs,
        &make_env,
        &config,
        &[0, 1],
        &device,
        &mut StepProgress::silent(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(err.contains("acrobot beside cartpole"), "{err}");
}

/// A short BCO run's settings, for the lockstep checks.
fn short_bco() -> BcoConfig {
    BcoConfig {
        env_steps: 150,
        gradient_steps: 80,
        learning_rate: 1e-3,
        eval_episodes: 3,
        ..BcoConfig::default()
    }
}

#[test]
fn bco_seeds_in_lockstep_are_the_runs_of_their_seeds() {
    let device = ndarray();
    let demos = demos();
    let make_env = || make("cartpole").unwrap();
    let config = short_bco();
    let seeds = [0, 1, 7];
    let mut envs: Vec<_> = seeds.iter().map(|_| make_env()).collect();
    let together = train_bco_lockstep(
        &demos,
        &mut envs,
        &make_env,
        &config,
        &seeds,
        &device,
        &mut StepProgress::silent(),
    )
    .unwrap();
    assert_eq!(together.len(), seeds.len());
    let probe = Tensor::<2>::from_floats(
        [[0.01, -0.2, 0.03, 0.4], [-0.05, 0.3, -0.02, -0.6]],
        &device,
    );
    for (outcome, &seed) in together.iter().zip(&seeds) {
        let mut env = make_env();
        let alone = train_bco(
            &demos,
            env.as_mut(),
            &make_env,
            &config,
            seed,
            &device,
            &mut StepProgress::silent(),
        )
        .unwrap();
        assert_eq!(outcome.curve, alone.curve, "seed {seed}");
        let difference = (outcome.agent.policy.forward(probe.clone())
            - alone.agent.policy.forward(probe.clone()))
        .abs()
        .max()
        .into_scalar::<f32>();
        assert!(
            difference < 1e-5,
            "seed {seed}: logits differ by {difference}"
        );
    }
    // The seeds' curves are their own: not all the same run.
    assert_ne!(together[0].curve, together[1].curve);
}

#[test]
fn lockstep_bco_refuses_what_it_cannot_run() {
    let device = ndarray();
    let demos = demos();
    let make_env = || make("cartpole").unwrap();
    let run = |envs: &mut Vec<_>, seeds: &[u64]| {
        train_bco_lockstep(
            &demos,
            envs,
            &make_env,
            &short_bco(),
            seeds,
            &device,
            &mut StepProgress::silent(),
        )
        .err()
        .unwrap()
        .to_string()
    };
    let err = run(&mut Vec::new(), &[]);
    assert!(err.contains("at least one seed"), "{err}");
    let err = run(&mut vec![make_env()], &[0, 1]);
    assert!(err.contains("1 environments for 2 seeds"), "{err}");
    let err = run(&mut vec![make_env(), make("acrobot").unwrap()], &[0, 1]);
    assert!(err.contains("acrobot beside cartpole"), "{err}");
}

#[test]
fn bad_input_is_refused_clearly() {
    let device = ndarray();
    let demos = demos();
    let no_latents = IlpoConfig {
        num_latents: Some(0),
        ..IlpoConfig::default()
    };
    let err = train_latent_policy(&demos, 2, &no_latents, &temp_plan(1).plan, 0, &device)
        .unwrap_err()
        .to_string();
    assert!(err.contains("num_latents = 0"), "{err}");

    let huge_batch = IlpoConfig {
        batch_size: 1_000_000,
        ..IlpoConfig::default()
    };
    let err = train_latent_policy(&demos, 2, &huge_batch, &temp_plan(1).plan, 0, &device)
        .unwrap_err()
        .to_string();
    assert!(err.contains("fewer than one batch"), "{err}");

    let make_env = || make("acrobot").unwrap();
    let mut env = make_env();
    let err = train_bco(
        &demos,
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
    assert!(
        err.contains("acrobot has"),
        "CartPole demonstrations on Acrobot: {err}"
    );
}
