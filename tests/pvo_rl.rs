//! PVO step 2 on unseen mazes: the runs `pgs pvo rl` and `pgs reproduce pvo` make.

use perceptual_goals::device::ndarray;
use perceptual_goals::envs::maze::{MazeFamily, MazeSplit};
use perceptual_goals::experiments::pvo::maze_rl::{MazeLevel, MazeRlConfig, maze_dqn, maze_rl_run};
use perceptual_goals::pvo::PvoRlMethod;
use perceptual_goals_models::ValueNetworkConfig;

/// Validation level 0: these runs check the code, they report no figure.
const LEVEL: MazeLevel = MazeLevel {
    split: MazeSplit::Validation,
    index: 0,
};

/// A 3x3 unseen maze on the 25x25 canvas, short episodes and a short run.
fn small_maze(env_steps: usize) -> MazeRlConfig {
    let mut dqn = maze_dqn(env_steps);
    dqn.learning_starts = 200;
    dqn.eval_every = 250;
    MazeRlConfig {
        family: MazeFamily::Empty,
        size: 3,
        max_steps: 12,
        dqn,
    }
}

#[test]
fn sparse_dqn_learns_a_small_unseen_maze_and_evaluates_with_a_step_cost() {
    let config = small_maze(3_000);
    let outcome = maze_rl_run(
        &config,
        PvoRlMethod::Sparse,
        None,
        LEVEL,
        0,
        &ndarray(),
        &mut (),
    )
    .unwrap();
    assert_eq!(outcome.evaluations.len(), 3_000 / 250);
    for point in &outcome.evaluations {
        let r = point.eval_return_mean;
        // Reached at step k: 1 - k (k <= 4 on a 3x3 grid would be a shortest path); missed: -12.
        assert!(r == -12.0 || (-11.0..=0.0).contains(&r), "return {r}");
        assert_eq!(r.fract(), 0.0, "one unit of cost a step");
    }
    // An episode that reaches the goal at step k returns 1 - k, even at the last step it may
    // take; one that misses it returns -max_steps.
    for k in 1..=config.max_steps {
        assert!(config.reached_goal(1.0 - k as f64), "reached at step {k}");
    }
    assert!(!config.reached_goal(-(config.max_steps as f64)));
    let last = outcome.evaluations.last().unwrap().eval_return_mean;
    assert!(
        config.reached_goal(last),
        "greedy return {last} after 3000 steps"
    );
}

#[test]
fn pvo_value_and_shaping_need_a_value_network_for_the_maze_pictures() {
    let config = small_maze(300);
    for method in [PvoRlMethod::Value, PvoRlMethod::Shaping] {
        let error = maze_rl_run(&config, method, None, LEVEL, 0, &ndarray(), &mut ())
            .unwrap_err()
            .to_string();
        assert!(error.contains("needs a value network"), "{error}");
    }
    let wrong = ValueNetworkConfig::new(3, 10, 10)
        .try_init(&ndarray())
        .unwrap();
    let error = maze_rl_run(
        &config,
        PvoRlMethod::Value,
        Some(&wrong),
        LEVEL,
        0,
        &ndarray(),
        &mut (),
    )
    .unwrap_err()
    .to_string();
    assert!(error.contains("10x10x3"), "{error}");
}
