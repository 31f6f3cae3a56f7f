//! The `pgs` program end to end: outputs of the contract, resumption, clear errors.

use std::path::Path;
use std::process::Command;

fn pgs(args: &[&str]) -> std::process::Output {
    pgs_with_env(args, &[])
}

fn pgs_with_env(args: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pgs"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("pgs runs")
}

#[test]
fn every_training_subcommand_takes_the_common_flags() {
    let subcommands: [&[&str]; 10] = [
        &["dqn"],
        &["bc"],
        &["bco"],
        &["ilpo"],
        &["pvo", "train"],
        &["pvo", "rl"],
        &["cdpr", "train"],
        &["cdpr", "rl"],
        &["prf"],
        &["reproduce"],
    ];
    for subcommand in subcommands {
        let run = pgs(&[subcommand, &["--help"]].concat());
        assert!(run.status.success(), "pgs {subcommand:?} --help");
        let help = String::from_utf8_lossy(&run.stdout);
        for flag in ["--seed", "--device", "--out", "--config", "--no-tui"] {
            let listed = help.lines().any(|line| {
                line.trim_start()
                    .strip_prefix(flag)
                    .is_some_and(|rest| rest.is_empty() || rest.starts_with([' ', '<']))
            });
            assert!(
                listed,
                "pgs {} --help lacks {flag}:\n{help}",
                subcommand.join(" ")
            );
        }
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn dqn_writes_the_output_contract_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let out_s = out.to_str().unwrap();
    let config = dir.path().join("small.toml");
    std::fs::write(&config, "eval_every = 500\neval_episodes = 3\nlearning_starts = 200\ntrain_freq = 50\ngradient_steps = 5\n[network.mlp]\nhidden = [16]\n").unwrap();
    let config_s = config.to_str().unwrap();
    let base = [
        "dqn", "--env", "cartpole", "--device", "ndarray", "--out", out_s, "--config", config_s,
    ];

    let run = pgs(&[&base[..], &["--steps", "1000"]].concat());
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    for file in [
        "config.json",
        "metrics.csv",
        "summary.json",
        "learning_curve.png",
        "model.bpk",
        "model.json",
        "checkpoint/state.json",
    ] {
        assert!(out.join(file).is_file(), "missing {file}");
    }
    let summary = json(&out.join("summary.json"));
    for key in [
        "method",
        "env",
        "seed",
        "env_steps",
        "demo_transitions",
        "wall_seconds",
        "eval_return_mean",
        "eval_return_std",
        "eval_episodes",
    ] {
        let value = summary.get(key).filter(|v| !v.is_null());
        assert!(value.is_some(), "summary.json lacks {key}: {summary}");
    }
    assert_eq!(summary["env_steps_total"], 1000);
    assert_eq!(
        json(&out.join("config.json"))["dqn"]["network"]["mlp"]["hidden"][0],
        16
    );
    let metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    assert!(metrics.starts_with("env_steps,eval_return_mean,eval_return_std"));
    assert_eq!(
        metrics.lines().count(),
        3,
        "header and two evaluations:\n{metrics}"
    );

    let resumed = pgs(&[&base[..], &["--steps", "1500", "--resume"]].concat());
    let stdout = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert!(
        stdout.contains("resuming from") && stdout.contains("at env step 1000"),
        "{stdout}"
    );
    assert_eq!(json(&out.join("summary.json"))["env_steps_total"], 1500);
    // The resumed run keeps the two saved evaluations as they were and adds a third at 1500 env
    // steps, counting gradient steps and episodes on from the checkpoint's.
    let resumed_metrics = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let rows: Vec<Vec<f64>> = resumed_metrics
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let before: Vec<&str> = metrics.lines().collect();
    assert_eq!(
        resumed_metrics.lines().take(3).collect::<Vec<_>>(),
        before,
        "the saved evaluations are kept"
    );
    assert_eq!(rows.len(), 3, "{resumed_metrics}");
    let (saved, third) = (&rows[1], &rows[2]);
    assert_eq!(third[0], 1500.0, "{resumed_metrics}");
    assert!(
        third[3] > saved[3] && third[4] >= saved[4],
        "gradient steps and episodes continue from the checkpoint's:\n{resumed_metrics}"
    );

    let eval = pgs(&[
        "eval",
        "--policy",
        out_s,
        "--episodes",
        "2",
        "--device",
        "ndarray",
    ]);
    assert!(
        eval.status.success(),
        "{}",
        String::from_utf8_lossy(&eval.stderr)
    );
    assert!(String::from_utf8_lossy(&eval.stdout).contains("greedy return"));
}

#[test]
fn demos_then_bc_from_a_random_policy() {
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    let run = pgs(&[
        "demos",
        "--env",
        "acrobot",
        "--policy",
        "random",
        "--episodes",
        "1",
        "--out",
        demos.to_str().unwrap(),
        "--device",
        "ndarray",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        demos.join("demos.json").is_file() && demos.join("actions/episode_00000.npy").is_file()
    );
    assert_eq!(json(&demos.join("summary.json"))["demo_transitions"], 500);

    let bc = dir.path().join("bc");
    let run = pgs(&[
        "bc",
        "--env",
        "acrobot",
        "--demos",
        demos.to_str().unwrap(),
        "--out",
        bc.to_str().unwrap(),
        "--epochs",
        "1",
        "--device",
        "ndarray",
        "--no-tui",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary = json(&bc.join("summary.json"));
    assert_eq!(summary["method"], "bc");
    assert_eq!(summary["demo_transitions"], 500);
    assert!(bc.join("learner/checkpoint/model-1.bpk").is_file());

    // Resuming trains only the epochs after the last checkpoint.
    let run = pgs(&[
        "bc",
        "--env",
        "acrobot",
        "--demos",
        demos.to_str().unwrap(),
        "--out",
        bc.to_str().unwrap(),
        "--epochs",
        "2",
        "--resume",
        "--device",
        "ndarray",
        "--no-tui",
    ]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(
        stdout.contains("epoch 2/2") && !stdout.contains("epoch 1/2"),
        "{stdout}"
    );
    assert!(bc.join("learner/checkpoint/model-2.bpk").is_file());

    // Demonstrations of one env do not fit another.
    let run = pgs(&[
        "bc",
        "--env",
        "cartpole",
        "--demos",
        demos.to_str().unwrap(),
        "--out",
        bc.to_str().unwrap(),
        "--device",
        "ndarray",
    ]);
    assert!(!run.status.success());
    assert!(
        String::from_utf8_lossy(&run.stderr).contains("cartpole has"),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

#[test]
fn bad_input_gets_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let run = pgs(&["dqn", "--env", "pong", "--out", out]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !run.status.success()
            && stderr.contains("unknown environment 'pong'")
            && stderr.contains("cartpole"),
        "{stderr}"
    );

    let missing = dir.path().join("nothing-here");
    let run = pgs(&[
        "bc",
        "--env",
        "cartpole",
        "--demos",
        missing.to_str().unwrap(),
        "--out",
        out,
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !run.status.success() && stderr.contains("nothing-here"),
        "{stderr}"
    );

    let config = dir.path().join("bad.toml");
    std::fs::write(&config, "gamma = 2.0\n").unwrap();
    let run = pgs(&[
        "dqn",
        "--env",
        "cartpole",
        "--out",
        out,
        "--config",
        config.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(
        !run.status.success() && stderr.contains("gamma"),
        "{stderr}"
    );

    // A reproduction's configuration is checked before any work: a misspelt experiment table,
    // then a misspelt key inside a known one.
    for (text, named) in [
        ("[ilpoo]\nseeds = 2\n", "[ilpoo]"),
        ("[ilpo]\nseedz = 2\n", "seedz"),
    ] {
        std::fs::write(&config, text).unwrap();
        let run = pgs(&[
            "reproduce",
            "ilpo",
            "--quick",
            "--out",
            out,
            "--config",
            config.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(
            !run.status.success() && stderr.contains("bad.toml") && stderr.contains(named),
            "{stderr}"
        );
    }
}

/// Random-policy CartPole demonstrations recorded by `pgs demos` into `dir`.
fn record_random_demos(dir: &Path) {
    let run = pgs(&[
        "demos",
        "--env",
        "cartpole",
        "--policy",
        "random",
        "--episodes",
        "3",
        "--out",
        dir.to_str().unwrap(),
        "--device",
        "ndarray",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

/// A failed run's standard error.
fn failure(args: &[&str]) -> String {
    let run = pgs(args);
    assert!(!run.status.success(), "pgs {args:?} succeeded");
    String::from_utf8_lossy(&run.stderr).into_owned()
}

#[test]
fn a_missing_config_file_is_named_once_with_its_os_error_once() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nofile.toml");
    let missing = missing.to_str().unwrap();
    let stderr = failure(&[
        "dqn",
        "--env",
        "cartpole",
        "--config",
        missing,
        "--out",
        dir.path().join("run").to_str().unwrap(),
    ]);
    assert_eq!(stderr.matches(missing).count(), 1, "{stderr}");
    assert_eq!(stderr.matches("(os error").count(), 1, "{stderr}");
}

#[test]
fn eval_names_the_path_it_was_given_when_it_holds_no_policy() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nodir");
    let missing = missing.to_str().unwrap();
    let stderr = failure(&["eval", "--policy", missing, "--device", "ndarray"]);
    assert_eq!(stderr.matches(missing).count(), 1, "{stderr}");
    assert_eq!(stderr.matches("(os error").count(), 1, "{stderr}");
    assert!(!stderr.contains("model.json"), "{stderr}");

    let empty = dir.path().to_str().unwrap();
    let stderr = failure(&["eval", "--policy", empty, "--device", "ndarray"]);
    assert!(
        stderr.contains(&format!("{empty}: not a saved policy")),
        "{stderr}"
    );
}

#[test]
fn bc_on_observation_only_demonstrations_says_they_have_no_actions() {
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    record_random_demos(&demos);
    // The recording's observations folder alone: per-episode .npy arrays, no actions.
    let observations = demos.join("observations");
    let stderr = failure(&[
        "bc",
        "--env",
        "cartpole",
        "--demos",
        observations.to_str().unwrap(),
        "--out",
        dir.path().join("bc").to_str().unwrap(),
        "--device",
        "ndarray",
    ]);
    assert!(
        stderr.contains("BC needs actions; these demonstrations have none"),
        "{stderr}"
    );
    assert!(!stderr.contains("demos.json"), "{stderr}");
}

#[test]
fn ilpo_ends_with_a_line_free_of_option_syntax() {
    let dir = tempfile::tempdir().unwrap();
    let demos = dir.path().join("demos");
    record_random_demos(&demos);
    let config = dir.path().join("small.toml");
    std::fs::write(
        &config,
        "epochs = 1\nremap_env_steps = 40\neval_every = 20\neval_episodes = 1\n",
    )
    .unwrap();
    // With and without the demonstrations' returns (the .npy folder has none).
    for (i, source) in [demos.clone(), demos.join("observations")]
        .iter()
        .enumerate()
    {
        let run = pgs(&[
            "ilpo",
            "--env",
            "cartpole",
            "--demos",
            source.to_str().unwrap(),
            "--config",
            config.to_str().unwrap(),
            "--out",
            dir.path().join(format!("ilpo-{i}")).to_str().unwrap(),
            "--device",
            "ndarray",
            "--no-tui",
        ]);
        let stdout = String::from_utf8_lossy(&run.stdout);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        let last = stdout.lines().last().unwrap_or_default();
        assert!(last.starts_with("ILPO greedy return"), "{stdout}");
        assert!(!last.contains("None") && !last.contains("Some("), "{last}");
    }
}

#[test]
fn pvo_train_learns_from_png_frame_folders_and_names_bad_sources() {
    let dir = tempfile::tempdir().unwrap();
    // Three "videos" of a bar that grows, as folders of PNG frames.
    for video in 0..3u32 {
        let folder = dir.path().join(format!("videos/video_{video}"));
        std::fs::create_dir_all(&folder).unwrap();
        for t in 0..6u32 {
            let frame = image::RgbImage::from_fn(16, 16, |x, y| {
                let filled = y >= 16 - 2 * (t + 1) && x < 8 + video;
                image::Rgb(if filled { [200, 120, 0] } else { [20, 20, 60] })
            });
            frame
                .save(folder.join(format!("frame_{t:02}.png")))
                .unwrap();
        }
    }
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, "filters = [4, 4, 4, 4, 4]\n").unwrap();
    let out = dir.path().join("run");
    // A progress line at every batch instead of every 30 s.
    let run = pgs_with_env(
        &[
            "pvo",
            "train",
            "--demos",
            dir.path().join("videos").to_str().unwrap(),
            "--steps",
            "20",
            "--device",
            "ndarray",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-tui",
        ],
        &[("PGS_PROGRESS_SECONDS", "0")],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    let progress = lines
        .iter()
        .position(|l| l.contains("items ") && l.contains("eta"));
    let end = lines.iter().position(|l| l.starts_with("value_spearman"));
    assert!(
        matches!((progress, end), (Some(p), Some(e)) if p < e),
        "a progress line before the training ends:\n{stdout}"
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["method"], "pvo");
    assert!(summary["value_spearman"].is_number(), "{summary}");
    assert_eq!(summary["details"]["per_video"].as_array().unwrap().len(), 1);
    for file in ["value_network.json", "value_network.bpk", "values.png"] {
        assert!(out.join("pvo/video").join(file).exists(), "{file}");
    }
    assert!(out.join("report.md").exists());

    let missing = dir.path().join("no-such-videos");
    let run = pgs(&[
        "pvo",
        "train",
        "--demos",
        missing.to_str().unwrap(),
        "--out",
        dir.path().join("bad").to_str().unwrap(),
    ]);
    assert!(!run.status.success());
    let error = String::from_utf8_lossy(&run.stderr);
    assert!(error.contains("no-such-videos"), "{error}");
}

#[test]
fn cdpr_train_then_rl_write_their_outputs_and_name_a_missing_reward() {
    let dir = tempfile::tempdir().unwrap();
    let trained = dir.path().join("cdpr");
    let config = dir.path().join("tiny.toml");
    std::fs::write(
        &config,
        "accuracy_mazes = 2\naccuracy_samples = 1\n[cdpr]\nsteps = 3\nbatch_size = 4\n\
         training_mazes = 4\ngoal_samples = 2\nvalidation_mazes = 2\nvalidation_goal_samples = 1\n\
         validation_pairs = 4\n",
    )
    .unwrap();
    let train = pgs(&[
        "cdpr",
        "train",
        "--domain",
        "speech",
        "--device",
        "ndarray",
        "--config",
        config.to_str().unwrap(),
        "--out",
        trained.to_str().unwrap(),
    ]);
    assert!(
        train.status.success(),
        "{}",
        String::from_utf8_lossy(&train.stderr)
    );
    let summary = json(&trained.join("summary.json"));
    for key in ["room_accuracy", "ifo_room_accuracy"] {
        let accuracy = summary[key].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&accuracy), "{key} {accuracy}");
    }
    for file in [
        "cdpr/speech/towers.bpk",
        "cdpr/speech/ifo_translator.bpk",
        "cdpr_heat_map_speech_goal1.png",
        "ifo_heat_map_speech_goal2.png",
        "report.md",
    ] {
        assert!(trained.join(file).exists(), "{file}");
    }

    let rl_config = dir.path().join("rl.toml");
    std::fs::write(
        &rl_config,
        "learning_starts = 50\neval_every = 100\ntrain_freq = 20\n",
    )
    .unwrap();
    let rl_out = dir.path().join("rl");
    let rl = pgs(&[
        "cdpr",
        "rl",
        "--cdpr",
        trained.to_str().unwrap(),
        "--goal",
        "2",
        "--env-steps",
        "200",
        "--device",
        "ndarray",
        "--config",
        rl_config.to_str().unwrap(),
        "--out",
        rl_out.to_str().unwrap(),
    ]);
    assert!(
        rl.status.success(),
        "{}",
        String::from_utf8_lossy(&rl.stderr)
    );
    let summary = json(&rl_out.join("summary.json"));
    assert_eq!(summary["reward"], "speech");
    assert_eq!(summary["env_steps"], 200);
    let success = summary["success"].as_f64().unwrap();
    assert!(success == 0.0 || success == 1.0, "{success}");
    assert!(rl_out.join("metrics.csv").exists());

    let missing = pgs(&[
        "cdpr",
        "rl",
        "--cdpr",
        dir.path().join("nothing").to_str().unwrap(),
        "--out",
        rl_out.to_str().unwrap(),
    ]);
    assert!(!missing.status.success());
    let error = String::from_utf8_lossy(&missing.stderr);
    assert!(error.contains("config.json"), "{error}");
}

#[test]
fn cdpr_train_learns_goal_pictures_of_one_s_own_and_names_a_corrupt_one() {
    let dir = tempfile::tempdir().unwrap();
    // Two goals drawn as dark or light 8x8 pictures; 10x10 states in one sub-folder per goal.
    for (goal, shade) in [("dark", 40), ("light", 220)] {
        let (goals, states) = (
            dir.path().join("goals").join(goal),
            dir.path().join("states").join(goal),
        );
        std::fs::create_dir_all(&goals).unwrap();
        std::fs::create_dir_all(&states).unwrap();
        for k in 0..3u8 {
            image::RgbImage::from_pixel(8, 8, image::Rgb([shade + k, shade, shade]))
                .save(goals.join(format!("{k}.png")))
                .unwrap();
        }
        for k in 0..10u8 {
            image::RgbImage::from_pixel(10, 10, image::Rgb([shade, shade + k, 0]))
                .save(states.join(format!("{k}.png")))
                .unwrap();
        }
    }
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, "steps = 3\nbatch_size = 4\nvalidation_pairs = 4\n").unwrap();
    let out = dir.path().join("run");
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let train = |goals: &str| {
        pgs(&[
            "cdpr",
            "train",
            "--goals",
            goals,
            "--states",
            &path("states"),
            "--device",
            "ndarray",
            "--config",
            config.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let run = train(&path("goals"));
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["env"], "user");
    assert_eq!(summary["goal_accuracy_chance"], 0.5);
    let accuracy = summary["goal_accuracy"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&accuracy), "{accuracy}");
    assert!(out.join("cdpr/user/towers.bpk").exists());
    assert_eq!(json(&out.join("config.json"))["goal_ids"][1], "light");

    std::fs::write(dir.path().join("goals/light/1.png"), b"not a png").unwrap();
    let run = train(&path("goals"));
    assert!(!run.status.success());
    let error = String::from_utf8_lossy(&run.stderr);
    assert!(
        error.contains("light/1.png") && error.contains("unreadable image"),
        "{error}"
    );

    let neither = pgs(&["cdpr", "train", "--out", out.to_str().unwrap()]);
    assert!(!neither.status.success());
}

#[test]
fn pvo_rl_runs_with_saved_values_and_names_missing_ones() {
    let dir = tempfile::tempdir().unwrap();
    let trained = dir.path().join("values");
    let train = pgs(&[
        "pvo",
        "train",
        "--demos",
        "maze",
        "--episodes",
        "20",
        "--steps",
        "3",
        // Scoring values every cell of 20 unseen 25x25 mazes: Flex does it 3x faster.
        "--device",
        "flex",
        "--out",
        trained.to_str().unwrap(),
    ]);
    assert!(
        train.status.success(),
        "{}",
        String::from_utf8_lossy(&train.stderr)
    );
    let config = dir.path().join("rl.toml");
    std::fs::write(
        &config,
        "max_steps = 20\n[dqn]\nlearning_starts = 50\neval_every = 100\ntrain_freq = 10\n",
    )
    .unwrap();
    let out = dir.path().join("shaping");
    let rl = pgs(&[
        "pvo",
        "rl",
        "--method",
        "shaping",
        "--values",
        trained.join("pvo/empty").to_str().unwrap(),
        "--env-steps",
        "200",
        "--device",
        "ndarray",
        "--config",
        config.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        rl.status.success(),
        "{}",
        String::from_utf8_lossy(&rl.stderr)
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["method"], "pvo-shaping");
    assert_eq!(summary["env_steps"], 200);
    let greedy = summary["eval_return_mean"].as_f64().unwrap();
    assert!((-20.0..=0.0).contains(&greedy), "step-cost return {greedy}");
    assert!(out.join("metrics.csv").exists());

    let run = pgs(&[
        "pvo",
        "rl",
        "--method",
        "value",
        "--out",
        dir.path().join("bad").to_str().unwrap(),
    ]);
    assert!(!run.status.success());
    let error = String::from_utf8_lossy(&run.stderr);
    assert!(error.contains("--values"), "{error}");
}

/// An ILPO reproduction small enough for a test: one env and regime, two seeds, one epoch.
const TINY_ILPO: &str = r#"
[ilpo]
envs = ["cartpole"]
regimes = [["noisy", 0.25]]
seeds = 2
sweep_latents = [2]
sweep_seeds = 1
sweep_epochs = 1
demo_transitions = 600
reference_episodes = 2
workers = 2
expert_env_steps = 1500
shared_latent_policy = true
[ilpo.ilpo]
epochs = 1
remap_env_steps = 100
eval_every = 50
eval_episodes = 2
[ilpo.bco]
env_steps = 100
gradient_steps = 10
eval_episodes = 2
[ilpo.bc]
epochs = 1
eval_episodes = 2
"#;

/// The arguments of `pgs reproduce EXPERIMENTS --no-tui --split validation --out OUT --config
/// CONFIG EXTRA...`: these runs check the program, so they stay off the test split.
fn reproduce_args(experiments: &[&str], out: &Path, config: &Path, extra: &[&str]) -> Vec<String> {
    let mut args = vec!["reproduce".to_string()];
    args.extend(experiments.iter().map(|e| e.to_string()));
    args.extend(["--no-tui", "--split", "validation", "--out"].map(String::from));
    args.push(out.to_str().unwrap().into());
    args.push("--config".into());
    args.push(config.to_str().unwrap().into());
    args.extend(extra.iter().map(|e| e.to_string()));
    args
}

/// That reproduction, run in a process of its own.
fn reproduce(
    experiments: &[&str],
    out: &Path,
    config: &Path,
    extra: &[&str],
) -> std::process::Output {
    let args = reproduce_args(experiments, out, config, extra);
    pgs(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn a_reproduction_records_the_split_its_figures_come_from() {
    let dir = tempfile::tempdir().unwrap();
    let split_of = |extra: &[&str]| {
        let out = dir.path().join(format!("plan{}", extra.len()));
        let mut args = vec!["reproduce", "prf", "--quick", "--plan", "--out"];
        args.push(out.to_str().unwrap());
        args.extend(extra);
        let run = pgs(&args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        json(&out.join("config.json"))["prf"]["split"].clone()
    };
    assert_eq!(split_of(&["--split", "validation"]), "validation");
    assert_eq!(split_of(&[]), "test", "the report's split by default");
}

#[test]
fn reproduce_resume_keeps_finished_experiments_and_refuses_other_settings() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, TINY_ILPO).unwrap();
    let out = dir.path().join("reproduce");
    let run = |extra: &[&str]| reproduce(&["ilpo"], &out, &config, extra);

    // Resuming a directory that holds no reproduction is refused.
    let fresh = run(&["--resume"]);
    let stderr = String::from_utf8_lossy(&fresh.stderr);
    assert!(
        !fresh.status.success() && stderr.contains("no config.json"),
        "{stderr}"
    );

    let first = run(&[]);
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let summary = json(&out.join("summary.json"));
    assert!(out.join("finished/ilpo.json").exists());
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();

    // The finished experiment is kept, not run again: same figures, same report.
    let resumed = run(&["--resume"]);
    let stdout = String::from_utf8_lossy(&resumed.stdout);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert!(stdout.contains("ilpo: finished before, kept"), "{stdout}");
    assert_eq!(json(&out.join("summary.json"))["ilpo"], summary["ilpo"]);
    let resumed_report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let without_wall_time = |text: &str| {
        text.lines()
            .filter(|line| !line.starts_with("Wall time"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(
        without_wall_time(&resumed_report),
        without_wall_time(&report)
    );

    // Other settings are refused, naming the keys that differ.
    std::fs::write(&config, TINY_ILPO.replace("seeds = 2", "seeds = 3")).unwrap();
    let other = run(&["--resume"]);
    let stderr = String::from_utf8_lossy(&other.stderr);
    assert!(
        !other.status.success() && stderr.contains("ilpo.seeds"),
        "{stderr}"
    );
    assert!(!stderr.contains("ilpo.sweep_seeds"), "{stderr}");
}

/// A PRF reproduction of seconds: one seed, 200 environment steps a run.
const TINY_PRF: &str = r#"
[prf]
seeds = 1
smoothing = 2
workers = 2
[prf.task]
reward_standardisation_steps = 20
[prf.task.dqn]
total_env_steps = 200
learning_starts = 50
buffer_capacity = 1000
eval_every = 100
eval_episodes = 1
"#;

/// `summary` without what depends on the machine's speed or the clock (run times, dates).
fn without_timings(summary: &serde_json::Value) -> serde_json::Value {
    match summary {
        serde_json::Value::Object(map) => serde_json::Value::Object(
            map.iter()
                .filter(|(key, _)| {
                    !matches!(
                        key.as_str(),
                        "wall_seconds" | "step1_seconds_per_epoch" | "date"
                    )
                })
                .map(|(key, value)| (key.clone(), without_timings(value)))
                .collect(),
        ),
        serde_json::Value::Array(items) => {
            serde_json::Value::Array(items.iter().map(without_timings).collect())
        }
        other => other.clone(),
    }
}

#[test]
fn a_plan_run_unit_by_unit_in_separate_processes_equals_one_process() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, format!("{TINY_ILPO}{TINY_PRF}")).unwrap();
    let run = |out: &Path, extra: &[&str]| {
        let output = reproduce(&["ilpo", "prf"], out, &config, extra);
        assert!(
            output.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        output
    };

    let whole = dir.path().join("whole");
    run(&whole, &[]);

    let spread = dir.path().join("spread");
    let plan: serde_json::Value =
        serde_json::from_slice(&run(&spread, &["--plan"]).stdout).unwrap();
    let ids: Vec<&str> = plan["units"]
        .as_array()
        .unwrap()
        .iter()
        .map(|unit| {
            assert_eq!(unit["needs"], serde_json::json!([]), "{plan}");
            unit["id"].as_str().unwrap()
        })
        .collect();
    assert_eq!(ids, ["ilpo", "prf"]);
    // Assembling before every unit has run is refused, naming the missing one.
    let early = reproduce(&["ilpo", "prf"], &spread, &config, &["--merge"]);
    let stderr = String::from_utf8_lossy(&early.stderr);
    assert!(
        !early.status.success() && stderr.contains("unit ilpo is not finished"),
        "{stderr}"
    );
    // Units in another order than the plan's, each in a process of its own.
    for id in ids.iter().rev() {
        run(&spread, &["--unit", id]);
    }
    assert!(
        !spread.join("summary.json").exists(),
        "units leave the summary to --merge"
    );
    run(&spread, &["--merge"]);

    let (one, merged) = (
        json(&whole.join("summary.json")),
        json(&spread.join("summary.json")),
    );
    assert_eq!(merged["complete"], serde_json::json!(true));
    assert!(
        merged["prf"]["goal_state_distance"]["happiness"]["standard"].is_number(),
        "{merged}"
    );
    assert_eq!(without_timings(&merged), without_timings(&one));
    assert!(spread.join("report.md").exists());
    // The claims read every experiment's figures back: none says its summary does not read.
    let claims = merged["claims"].as_array().expect("the claims");
    assert!(
        claims.len() > 2
            && claims
                .iter()
                .all(|c| c["claim"] != "every claim of the chapter"),
        "{claims:?}"
    );
    // Every experiment records the commit and CPU it ran on, and the summary their common one.
    let commit = merged["commit"].as_str().expect("a commit").to_string();
    assert_eq!(
        merged["prf"]["provenance"]["commit"],
        serde_json::json!(commit)
    );
    assert!(merged["cpu"]["model_name"].is_string(), "{merged}");
    assert_eq!(merged["prf"]["settings"]["seeds"], serde_json::json!(1));

    // A unit from another commit is refused by --merge unless --allow-mixed is given, and
    // then the report's first line says so.
    let finished = spread.join("finished/prf.json");
    let mut unit = json(&finished);
    unit["summary"]["provenance"]["commit"] = serde_json::json!("0".repeat(40));
    std::fs::write(&finished, unit.to_string()).unwrap();
    let mixed = reproduce(&["ilpo", "prf"], &spread, &config, &["--merge"]);
    let stderr = String::from_utf8_lossy(&mixed.stderr);
    assert!(
        !mixed.status.success()
            && stderr.contains(&format!("ilpo from commit {commit}"))
            && stderr.contains("--allow-mixed"),
        "{stderr}"
    );
    run(&spread, &["--merge", "--allow-mixed"]);
    let report = std::fs::read_to_string(spread.join("report.md")).unwrap();
    assert!(
        report
            .lines()
            .next()
            .unwrap()
            .starts_with("**Assembled from experiments of different code"),
        "{report}"
    );
    assert_eq!(
        json(&spread.join("summary.json"))["commit"],
        serde_json::Value::Null
    );
}

#[test]
fn a_reproduction_killed_inside_an_experiment_resumes_from_its_finished_units() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    // BCO long enough (a few seconds) to be killed in, after the expert's unit.
    let ilpo = TINY_ILPO.replace(
        "env_steps = 100\ngradient_steps = 10",
        "env_steps = 1500\ngradient_steps = 10",
    );
    assert_ne!(ilpo, TINY_ILPO, "BCO's budget was raised");
    std::fs::write(&config, ilpo).unwrap();
    let uninterrupted = dir.path().join("uninterrupted");
    let output = reproduce(&["ilpo"], &uninterrupted, &config, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    // Killed (SIGKILL) once the expert, demonstrations and reference lines are recorded.
    let killed = dir.path().join("killed");
    let references = killed.join("ilpo/units/cartpole_references.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_pgs"))
        .args(reproduce_args(&["ilpo"], &killed, &config, &[]))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    while !references.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "pgs ended before the references were recorded"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    assert!(!child.wait().unwrap().success(), "the run was killed");
    assert!(
        !killed.join("finished/ilpo.json").exists(),
        "killed before ILPO ended"
    );

    let output = reproduce(&["ilpo"], &killed, &config, &["--resume"]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        stdout.contains("unit cartpole_references: finished before, kept"),
        "{stdout}"
    );
    assert!(
        !stdout.contains("expert for cartpole"),
        "no expert trained again: {stdout}"
    );
    assert_eq!(
        without_timings(&json(&killed.join("summary.json"))),
        without_timings(&json(&uninterrupted.join("summary.json")))
    );

    // A run without --resume into the same directory starts from no finished units.
    let output = reproduce(&["ilpo"], &killed, &config, &[]);
    assert!(String::from_utf8_lossy(&output.stdout).contains("expert for cartpole"));
}

#[test]
fn a_reproduction_killed_between_experiments_resumes_to_the_uninterrupted_summary() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    // PRF long enough (a few seconds) to be killed in.
    let prf = TINY_PRF.replace("total_env_steps = 200", "total_env_steps = 600");
    std::fs::write(&config, format!("{TINY_ILPO}{prf}")).unwrap();
    let experiments = ["ilpo", "prf"];
    let uninterrupted = dir.path().join("uninterrupted");
    let output = reproduce(&experiments, &uninterrupted, &config, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    // The process, killed (SIGKILL) once ILPO is recorded finished and PRF has begun.
    let killed = dir.path().join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_pgs"))
        .args(reproduce_args(&experiments, &killed, &config, &[]))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    while !killed.join("finished/ilpo.json").exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "pgs ended before ILPO was recorded"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success(), "the run was killed, not finished");
    assert!(
        !killed.join("finished/prf.json").exists(),
        "killed before PRF ended"
    );
    let partial = json(&killed.join("summary.json"));
    assert_eq!(partial["complete"], serde_json::json!(false), "{partial}");

    let output = reproduce(&experiments, &killed, &config, &["--resume"]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(stdout.contains("ilpo: finished before, kept"), "{stdout}");
    assert_eq!(
        without_timings(&json(&killed.join("summary.json"))),
        without_timings(&json(&uninterrupted.join("summary.json")))
    );
}

/// `pgs reproduce EXPERIMENT --full` with the tiny settings of `config` (on the validation
/// split, like every reproduction of these tests) and `extra` flags.
fn full(experiment: &str, out: &Path, config: &Path, extra: &[&str]) -> std::process::Output {
    reproduce(&[experiment], out, config, &[&["--full"], extra].concat())
}

/// `output`'s standard output, once it is known to have succeeded.
fn succeeded(output: std::process::Output) -> String {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// `output`'s standard error, once it is known to have failed.
fn failed(output: std::process::Output) -> String {
    assert!(
        !output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stdout)
    );
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The units of `TINY_ILPO`, in the order the experiment runs them.
const TINY_ILPO_UNITS: [&str; 6] = [
    "cartpole_references",
    "cartpole_step1_setting0_main_seed0",
    "cartpole_bco_setting0_seed0",
    "cartpole_bco_setting0_seed1",
    "cartpole_ilpo_setting0_main_seed0",
    "cartpole_ilpo_setting0_main_seed1",
];

#[test]
fn a_full_plan_lists_the_chapters_units_with_their_needs_and_estimates() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, TINY_ILPO).unwrap();
    let out = dir.path().join("ilpo");
    let plan: serde_json::Value =
        serde_json::from_str(&succeeded(full("ilpo", &out, &config, &["--plan"]))).unwrap();
    let units = plan["units"].as_array().unwrap();
    let ids: Vec<&str> = units.iter().map(|u| u["id"].as_str().unwrap()).collect();
    assert_eq!(ids, TINY_ILPO_UNITS);
    let needs = |id: &str| units.iter().find(|u| u["id"] == id).unwrap()["needs"].clone();
    assert_eq!(needs("cartpole_references"), serde_json::json!([]));
    assert_eq!(
        needs("cartpole_bco_setting0_seed1"),
        serde_json::json!(["cartpole_references"])
    );
    assert_eq!(
        needs("cartpole_ilpo_setting0_main_seed1"),
        serde_json::json!(["cartpole_step1_setting0_main_seed0"]),
        "a remapping needs its step-1 network"
    );
    // Estimates follow the settings: seconds for these, hours for the dissertation's.
    let estimate = |unit: &serde_json::Value| unit["estimate_seconds"].as_f64().unwrap();
    assert!(units.iter().all(|unit| estimate(unit) >= 0.0));
    assert!(estimate(&units[0]) > 0.0, "the expert's");
    assert!(!out.exists(), "a plan writes nothing");

    // At the dissertation's scale a training longer than a stretch is cut into slices of 90
    // minutes at most where it checkpoints every epoch, and says why it is one piece where not.
    let at_full_scale = |experiment: &str| -> Vec<serde_json::Value> {
        let run = pgs(&[
            "reproduce",
            experiment,
            "--full",
            "--plan",
            "--out",
            out.to_str().unwrap(),
        ]);
        let plan: serde_json::Value = serde_json::from_str(&succeeded(run)).unwrap();
        plan["units"].as_array().unwrap().clone()
    };
    let pvo = at_full_scale("pvo");
    let maze = pvo
        .iter()
        .find(|u| u["id"] == "empty_optimal_convolutional")
        .unwrap();
    let slices = &maze["slices"];
    assert_eq!(slices["learner_dir"], "pvo/empty/learner");
    let ends: Vec<f64> = slices["ends"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_f64().unwrap())
        .collect();
    assert_eq!(ends.last(), Some(&50.0), "100,000 steps in epochs of 2,000");
    let per_epoch = slices["seconds_per_epoch"].as_f64().unwrap();
    let mut previous = 0.0;
    for end in &ends {
        assert!((end - previous) * per_epoch <= 90.0 * 60.0, "{maze}");
        previous = *end;
    }
    let platformer = at_full_scale("platformer");
    let step1 = platformer.iter().find(|u| u["id"] == "step1_easy").unwrap();
    assert!(
        step1["note"].as_str().unwrap().contains("no checkpoints"),
        "{step1}"
    );
    assert!(!out.exists(), "a plan writes nothing");

    let quick = failed(pgs(&["reproduce", "ilpo", "--full", "--quick", "--plan"]));
    assert!(quick.contains("--quick"), "{quick}");
    let two = failed(pgs(&["reproduce", "ilpo", "prf", "--full", "--plan"]));
    assert!(two.contains("one chapter at a time"), "{two}");
}

#[test]
fn a_full_run_stops_within_its_budget_and_a_later_process_merges_its_units() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, TINY_ILPO).unwrap();
    let out = dir.path().join("ilpo");
    // Run from uncommitted code, every unit is stale, and a merge takes them only when asked.
    let clean = perceptual_goals::io::provenance::Provenance::of_this_build().dirty == Some(false);
    let merge: &[&str] = if clean {
        &["--merge"]
    } else {
        &["--merge", "--allow-mixed"]
    };

    // A stretch whose budget holds every unit runs them all and assembles the report.
    succeeded(full(
        "ilpo",
        &out,
        &config,
        &["--resume", "--budget-minutes", "60"],
    ));
    let pin = json(&out.join("pin.json"));
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["ilpo"]["provenance"]["commit"], pin["commit"]);
    let status = succeeded(full("ilpo", &out, &config, &["--status"]));
    let counts = if clean {
        "done 6 of 6, to do 0, stale 0"
    } else {
        "done 0 of 6, to do 0, stale 6"
    };
    assert!(status.contains(counts), "{status}");

    // With a unit dropped, a stretch without the time for it stops before it, cleanly.
    let dropped = TINY_ILPO_UNITS[5];
    std::fs::remove_file(out.join(format!("ilpo/units/{dropped}.json"))).unwrap();
    let stopped = succeeded(full(
        "ilpo",
        &out,
        &config,
        &["--resume", "--budget-minutes", "0"],
    ));
    assert!(
        stopped.contains(&format!("stopped before unit {dropped}")),
        "{stopped}"
    );
    assert!(
        stopped.contains("finished in this stretch, 0: none"),
        "{stopped}"
    );
    assert!(
        stopped.contains(&format!("left, 1: {dropped}")),
        "{stopped}"
    );
    let status = succeeded(full("ilpo", &out, &config, &["--status"]));
    let line = status.lines().find(|l| l.ends_with(dropped)).unwrap();
    assert!(line.trim_start().starts_with("to do"), "{status}");
    let refused = failed(full("ilpo", &out, &config, merge));
    assert!(
        refused.contains(&format!("not finished: {dropped}")),
        "{refused}"
    );

    // The next stretch runs it alone; a merge in another process trains nothing and gives the
    // same figures, recording its demonstrations again from the kept expert.
    let next = succeeded(full(
        "ilpo",
        &out,
        &config,
        &["--resume", "--budget-minutes", "60"],
    ));
    assert!(
        next.contains(&format!("unit {dropped}: finished\n")),
        "{next}"
    );
    assert_eq!(next.matches(": finished\n").count(), 1, "{next}");
    std::fs::remove_dir_all(out.join("ilpo/cartpole/noisy/demos")).unwrap();
    let merged = succeeded(full("ilpo", &out, &config, merge));
    assert!(!merged.contains(": finished\n"), "{merged}");
    assert!(
        merged.contains("demonstrations recorded again from the kept expert"),
        "{merged}"
    );
    assert_eq!(
        without_timings(&json(&out.join("summary.json"))),
        without_timings(&summary)
    );
}

#[test]
fn a_full_merge_refuses_units_of_other_settings_stale_code_or_another_pin() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("tiny.toml");
    std::fs::write(&config, TINY_ILPO).unwrap();
    let out = dir.path().join("ilpo");
    succeeded(full("ilpo", &out, &config, &["--resume"]));
    let record = |id: &str| out.join(format!("ilpo/units/{id}.json"));
    let edit = |id: &str, key: &str, value: serde_json::Value| {
        let mut unit = json(&record(id));
        let mut slot = &mut unit["run"];
        for part in key.split('.') {
            slot = &mut slot[part];
        }
        *slot = value;
        std::fs::write(record(id), unit.to_string()).unwrap();
    };
    let [references, step1, bco, ..] = TINY_ILPO_UNITS;
    edit(references, "settings", serde_json::json!("0".repeat(16)));
    let unknown = "0".repeat(40);
    edit(step1, "provenance.commit", serde_json::json!(unknown));
    edit(step1, "provenance.dirty", serde_json::json!(false));
    edit(bco, "pin", serde_json::json!("f".repeat(40)));

    let status = succeeded(full("ilpo", &out, &config, &["--status"]));
    let line = |id: &str| {
        status
            .lines()
            .find(|l| l.ends_with(id) || l.contains(&format!("{id}:")))
            .unwrap()
    };
    assert!(
        line(references).trim_start().starts_with("other settings"),
        "{status}"
    );
    assert!(line(step1).trim_start().starts_with("stale"), "{status}");
    assert!(line(step1).contains(&unknown), "{status}");
    let refused = failed(full("ilpo", &out, &config, &["--merge"]));
    assert!(
        refused.contains(&format!(
            "recorded with other settings than the pin's: {references}"
        )),
        "{refused}"
    );
    assert!(
        refused.contains(&format!("{step1} ("))
            && refused.contains(&format!("cannot compare commits {unknown}")),
        "{refused}"
    );
    assert!(
        refused.contains(&format!("{bco} (pin {})", "f".repeat(40))),
        "{refused}"
    );
    // --allow-mixed takes stale units and other pins, never other settings.
    let still = failed(full("ilpo", &out, &config, &["--merge", "--allow-mixed"]));
    assert!(
        still.contains(references) && !still.contains(step1),
        "{still}"
    );

    // Settings other than the pin's are refused before anything runs, naming the key.
    std::fs::write(&config, TINY_ILPO.replace("seeds = 2", "seeds = 3")).unwrap();
    let other = failed(full("ilpo", &out, &config, &["--resume"]));
    assert!(other.contains("ilpo.seeds"), "{other}");
}
