//! CDPR on one's own data, with `examples/cdpr_own_goals.rs` at a small scale: towers trained on
//! drawn symbols and rendered scenes beat chance on held-out ones, their reward drives DQN in an
//! environment of one's own, the example's PNG folders load back as they were written, and bad
//! files are errors that name them.

#[path = "../examples/cdpr_own_goals.rs"]
#[allow(dead_code)] // the example's `main` and full scale
mod own_goals;

use burn::prelude::*;
use image::{Rgb, RgbImage};
use own_goals::{GOALS, MarkerEnv, SCENE, SYMBOL, Scale};
use perceptual_goals::cdpr::{
    Cdpr, GoalRewardSource, UserGoalData, load_user_goals, user_cdpr_towers,
};
use perceptual_goals::data::npy::write_observations;
use perceptual_goals::envs::{CartPole, Frame, Observation};
use std::path::Path;

fn device() -> Device {
    perceptual_goals::device::ndarray()
}

const SMALL: Scale = Scale {
    scenes: 300,
    symbols: 20,
    cdpr_steps: 120,
    dqn_steps: 600,
    eval_episodes: 10,
};

#[test]
fn towers_trained_on_own_goals_beat_chance_on_held_out_goals_and_states_and_reward_dqn() {
    let data = own_goals::make_data(SMALL.scenes, SMALL.symbols, 0).unwrap();
    let (cdpr, score, test) = own_goals::train_and_score(&data, &SMALL, 0, &device()).unwrap();
    assert_eq!((score.goals, score.chance), (4, 0.25));
    assert_eq!(score.states, test.states().len());
    println!("{score:?}");
    assert!(
        score.goal_accuracy >= 0.6 && score.ranking_accuracy >= 0.7,
        "{score:?}"
    );
    // The reward of a held-out symbol trains DQN in the example's environment (too few steps
    // to succeed: this checks that the plug-in works there).
    let north_east = test
        .goal_ids()
        .iter()
        .position(|id| id == GOALS[1])
        .unwrap();
    let symbol = &test.goal_pictures(north_east)[0];
    let (success, chance) = own_goals::dqn_success(&cdpr, 1, symbol, &SMALL, 0, &device()).unwrap();
    assert!((0.0..=1.0).contains(&success) && (0.0..=1.0).contains(&chance));
}

#[test]
fn the_goal_reward_plug_in_takes_an_env_of_rgb_pictures_of_its_size_or_a_fraction() {
    let cdpr = Cdpr::new(&user_cdpr_towers((SYMBOL, SYMBOL), (SCENE, SCENE), &device()).unwrap());
    let symbol = RgbImage::new(SYMBOL as u32, SYMBOL as u32);
    let mut env = MarkerEnv::new(0);
    assert!(GoalRewardSource::for_env(&cdpr, &symbol, &mut env, 0, &device()).is_ok());
    let err = GoalRewardSource::for_env(&cdpr, &symbol, &mut CartPole::new(), 0, &device())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("does not show RGB pictures"), "{err}");
    // States of half the reward's side are enlarged; a scene of 24 pixels does not fit 30.
    let larger = Cdpr::new(&user_cdpr_towers((SYMBOL, SYMBOL), (48, 48), &device()).unwrap());
    assert!(GoalRewardSource::for_env(&larger, &symbol, &mut env, 0, &device()).is_ok());
    let other = Cdpr::new(&user_cdpr_towers((SYMBOL, SYMBOL), (30, 30), &device()).unwrap());
    let err = GoalRewardSource::for_env(&other, &symbol, &mut env, 0, &device())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("24x24") && err.contains("30x30"), "{err}");
    let wrong_goal = RgbImage::new(8, 8);
    assert!(GoalRewardSource::for_env(&cdpr, &wrong_goal, &mut env, 0, &device()).is_err());
}

fn written(dir: &Path) -> UserGoalData {
    let data = own_goals::make_data(12, 3, 1).unwrap();
    own_goals::write_folders(&data, dir).unwrap();
    data
}

fn load(dir: &Path) -> perceptual_goals::Result<UserGoalData> {
    load_user_goals(
        &dir.join("goals"),
        &dir.join("states"),
        Some(&dir.join("satisfies.csv")),
    )
}

fn error(result: perceptual_goals::Result<UserGoalData>) -> String {
    result.unwrap_err().to_string()
}

#[test]
fn the_example_s_folders_load_back_as_written_and_goal_folders_of_states_too() {
    let dir = tempfile::tempdir().unwrap();
    let data = written(dir.path());
    assert_eq!(load(dir.path()).unwrap(), data);

    // The same states, sorted into one sub-folder per goal, need no CSV.
    let by_goal = dir.path().join("by_goal");
    for (k, picture) in data.states().iter().enumerate() {
        let goal = &data.goal_ids()[data.goals_of(k)[0]];
        std::fs::create_dir_all(by_goal.join(goal)).unwrap();
        picture
            .save(by_goal.join(goal).join(format!("{k:04}.png")))
            .unwrap();
    }
    let loaded = load_user_goals(&dir.path().join("goals"), &by_goal, None).unwrap();
    assert_eq!(loaded.states().len(), data.states().len());
    for (k, _) in loaded.states().iter().enumerate() {
        assert_eq!(loaded.goals_of(k).len(), 1);
    }
}

#[test]
fn npy_arrays_load_as_goals_and_states() {
    let dir = tempfile::tempdir().unwrap();
    let frames = |n: usize, side: usize, channels: usize| -> Vec<Observation> {
        (0..n)
            .map(|i| {
                let pixels = vec![i as u8; side * side * channels];
                Observation::Image(Frame::new(side, side, channels, pixels).unwrap())
            })
            .collect()
    };
    let goals = dir.path().join("goals");
    std::fs::create_dir_all(&goals).unwrap();
    write_observations(&goals.join("left.npy"), &frames(3, 4, 1)).unwrap();
    write_observations(&goals.join("right.npy"), &frames(2, 4, 1)).unwrap();
    let states = dir.path().join("states.npy");
    write_observations(&states, &frames(3, 6, 3)).unwrap();
    let csv = dir.path().join("satisfies.csv");
    std::fs::write(&csv, "state,goals\n0,left\n1,right\n2, left ; right\n").unwrap();
    let data = load_user_goals(&goals, &states, Some(&csv)).unwrap();
    assert_eq!(data.goal_ids(), ["left", "right"]);
    assert_eq!(data.goal_pictures(0).len(), 3);
    assert_eq!((data.goal_size(), data.state_size()), ((4, 4), (6, 6)));
    assert_eq!(data.goals_of(2), [0, 1]);
    assert_eq!(data.states()[1].get_pixel(0, 0), &Rgb([1, 1, 1]));
}

#[test]
fn loaders_name_the_file_or_folder_of_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    written(root);
    let csv = root.join("satisfies.csv");
    let text = std::fs::read_to_string(&csv).unwrap();

    // A state naming an unknown goal.
    std::fs::write(&csv, text.replacen(GOALS[0], "nowhere", 1)).unwrap();
    let err = error(load(root));
    assert!(
        err.contains("satisfies.csv") && err.contains("\"nowhere\"") && err.contains("line"),
        "{err}"
    );
    // A state without a row, and a row without a state.
    let rows: Vec<&str> = text.lines().collect();
    std::fs::write(&csv, rows[..rows.len() - 1].join("\n")).unwrap();
    assert!(error(load(root)).contains("no row for state \"0011.png\""));
    std::fs::write(&csv, format!("{text}9999.png,\n")).unwrap();
    assert!(error(load(root)).contains("\"9999.png\""));
    std::fs::write(&csv, text.replacen("state,goals", "picture,goal", 1)).unwrap();
    assert!(error(load(root)).contains("header"));
    std::fs::write(&csv, &text).unwrap();

    // A corrupt PNG, and a picture of another size than the rest.
    let state = root.join("states/0003.png");
    std::fs::write(&state, b"not a png").unwrap();
    let err = error(load(root));
    assert!(
        err.contains("0003.png") && err.contains("unreadable image"),
        "{err}"
    );
    RgbImage::new(10, 10).save(&state).unwrap();
    let err = error(load(root));
    assert!(err.contains("0003.png") && err.contains("10x10"), "{err}");
    let goal = root.join("goals").join(GOALS[2]).join("0001.png");
    RgbImage::new(7, 7).save(&goal).unwrap();
    let err = error(load(root));
    assert!(err.contains("0001.png") && err.contains("7x7"), "{err}");
    written(root);

    // Empty folders.
    let empty = tempfile::tempdir().unwrap();
    let err = error(load_user_goals(
        empty.path(),
        &root.join("states"),
        Some(&csv),
    ));
    assert!(err.contains("no goals here"), "{err}");
    std::fs::create_dir_all(empty.path().join("a")).unwrap();
    let err = error(load_user_goals(
        empty.path(),
        &root.join("states"),
        Some(&csv),
    ));
    assert!(
        err.contains("no PNG pictures") && err.contains("/a"),
        "{err}"
    );

    // A states folder without a CSV must hold one sub-folder per known goal.
    let err = error(load_user_goals(
        &root.join("goals"),
        &root.join("states"),
        None,
    ));
    assert!(err.contains("no state sub-folders"), "{err}");
    let odd = root.join("odd_states").join("elsewhere");
    std::fs::create_dir_all(&odd).unwrap();
    let err = error(load_user_goals(
        &root.join("goals"),
        odd.parent().unwrap(),
        None,
    ));
    assert!(
        err.contains("elsewhere") && err.contains("no goal is named"),
        "{err}"
    );

    // A bad .npy file of states.
    let npy = root.join("states.npy");
    std::fs::write(&npy, b"not numpy").unwrap();
    let err = error(load_user_goals(&root.join("goals"), &npy, Some(&csv)));
    assert!(
        err.contains("states.npy") && err.contains("not a .npy file"),
        "{err}"
    );
}
