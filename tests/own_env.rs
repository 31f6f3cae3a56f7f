//! The `own_env` example's pipeline, shortened: a user's own environment goes through DQN,
//! demonstration recording, ILPO, BC and BCO, and every stage returns real returns.

// The example's `main` runs the full scale; this test runs the shortened one.
#[allow(dead_code)]
#[path = "../examples/own_env.rs"]
mod own_env;

use own_env::{GOAL_REWARD, LOWEST_RETURN, Scale, pipeline};

#[test]
fn every_stage_runs_on_an_environment_of_ones_own() {
    let returns = pipeline(&Scale::shortened(), &perceptual_goals::device::ndarray()).unwrap();
    for (name, stats) in [
        ("random", &returns.random),
        ("expert", &returns.expert),
        ("ILPO", &returns.ilpo),
        ("BC", &returns.bc),
        ("BCO", &returns.bco),
    ] {
        assert_eq!(stats.episodes(), Scale::shortened().eval_episodes, "{name}");
        assert!(
            stats
                .returns
                .iter()
                .all(|r| (LOWEST_RETURN..=GOAL_REWARD).contains(r)),
            "{name}'s returns {:?} leave [{LOWEST_RETURN}, {GOAL_REWARD}]",
            stats.returns
        );
    }
    assert!(returns.demo_transitions > 0);
    assert!(returns.ilpo_before_remap.is_finite());
    assert!(
        returns.expert.mean() > returns.random.mean() + 10.0,
        "the DQN expert {:.2} does not beat random actions {:.2}",
        returns.expert.mean(),
        returns.random.mean()
    );
}
