//! The platformer through the public interface: what it shows, how it ends, its levels and its
//! expert.

use perceptual_goals_envs::platformer::{
    AGENT_COLOUR, AGENT_WIDTH, Action, BACKGROUND_COLOUR, BACKGROUND_END_COLOUR, COIN_COLOUR,
    CRATE_COLOUR, Difficulty, ENEMY_COLOUR, GROUND_COLOUR, LevelSplit, Outcome, Platformer,
    PlatformerConfig, PlatformerExpert, PlatformerExpertOptions, PlatformerLevel, PlatformerState,
    SAW_COLOUR, Tile, WALL_COLOUR, record_demonstration, sky_colour,
};
use perceptual_goals_envs::{Env, EnvError, Frame, ObservationSpace, make};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

fn platformer(difficulty: Difficulty, split: LevelSplit) -> Platformer {
    Platformer::new(PlatformerConfig {
        difficulty,
        split,
        ..PlatformerConfig::default()
    })
    .unwrap()
}

fn easy() -> Platformer {
    platformer(Difficulty::Easy, LevelSplit::Train)
}

/// Standing at rest with the bottom-left corner at `(x, y)` at `tick`.
fn standing(x: f64, y: f64, tick: usize) -> PlatformerState {
    PlatformerState {
        grounded: true,
        tick,
        ..PlatformerState::at_rest(x, y)
    }
}

/// Pixels of `colour` in `frame`, as (column, row) pairs.
fn pixels_coloured(frame: &Frame, colour: image::Rgb<u8>) -> Vec<(usize, usize)> {
    frame
        .pixels
        .chunks_exact(3)
        .enumerate()
        .filter(|(_, p)| *p == colour.0)
        .map(|(i, _)| (i % frame.width, i / frame.width))
        .collect()
}

/// The first level of the set that `wanted` accepts, with `env` reset to it.
fn find_level(env: &mut Platformer, wanted: impl Fn(&PlatformerLevel) -> bool) -> u64 {
    (0..env.config().levels)
        .find(|&index| {
            env.reset_to_level(index).unwrap();
            wanted(env.level())
        })
        .expect("some level has the feature")
}

#[test]
fn observations_are_64_pixel_rgb_views_with_seven_actions_and_1000_steps() {
    for (name, difficulty) in [
        ("platformer-easy", Difficulty::Easy),
        ("platformer-hard", Difficulty::Hard),
    ] {
        let mut env = platformer(difficulty, LevelSplit::Train);
        let spec = env.spec();
        assert_eq!(spec.name, name);
        assert_eq!(
            spec.observation,
            ObservationSpace::Image {
                height: 64,
                width: 64,
                channels: 3
            }
        );
        assert_eq!(
            spec.action_names,
            [
                "noop",
                "right",
                "left",
                "jump",
                "right-jump",
                "left-jump",
                "down"
            ]
        );
        assert_eq!(spec.max_episode_steps, Some(1000));
        let observation = env.reset(5);
        assert_eq!(observation.space(), spec.observation);
        let frame = observation.as_image().unwrap();
        assert_eq!(Frame::from_rgb(&env.render()), *frame);
        let mut made = make(name).unwrap();
        assert_eq!(made.spec(), spec);
        assert_eq!(made.reset(5), observation);
    }
}

#[test]
fn the_picture_shows_the_agent_centred_the_coin_in_view_and_velocities_in_the_corner() {
    let mut env = easy();
    let frame = env.reset(0).as_image().unwrap().clone();
    for colour in [AGENT_COLOUR, GROUND_COLOUR, WALL_COLOUR] {
        assert!(!pixels_coloured(&frame, colour).is_empty(), "{colour:?}");
    }
    // At rest both velocity patches are mid grey.
    assert_eq!(&frame.pixels[..3], &[128, 128, 128]);
    assert_eq!(&frame.pixels[4 * 3..4 * 3 + 3], &[128, 128, 128]);
    // Four ticks of running stay on the start platform.
    let mut running = env.step(Action::Right.index());
    for _ in 0..3 {
        running = env.step(Action::Right.index());
    }
    assert!(
        running.observation.as_image().unwrap().pixels[0] > 200,
        "running right is bright"
    );
    let jumping = env.step(Action::Jump.index());
    let frame = jumping.observation.as_image().unwrap();
    assert!(frame.pixels[4 * 3] > 200, "rising is bright");

    // Patches of a quarter of the side: the y patch starts 16 pixels in.
    let mut wide = Platformer::new(PlatformerConfig {
        velocity_patch: 4,
        ..PlatformerConfig::default()
    })
    .unwrap();
    wide.reset(0);
    let wide_view = wide.step(Action::Jump.index()).observation;
    let pixels = &wide_view.as_image().unwrap().pixels;
    assert_eq!(&pixels[15 * 3..15 * 3 + 3], &[128, 128, 128], "x: at rest");
    assert!(pixels[16 * 3] > 200, "y: rising, 16 pixels in");
    assert!(
        pixels[(15 * 64 + 31) * 3] > 200,
        "the y patch is 16 pixels square"
    );
    let agent = pixels_coloured(frame, AGENT_COLOUR);
    let mean_column = agent.iter().map(|p| p.0).sum::<usize>() as f64 / agent.len() as f64;
    assert!(
        (mean_column - 32.0).abs() < 2.0,
        "camera follows: {mean_column}"
    );

    // Next to the coin, it is drawn.
    let (coin_x, _) = env.coin();
    env.set_state(PlatformerState::at_rest(coin_x - 2.0, 10.0))
        .unwrap();
    assert!(!pixels_coloured(&env.frame(), COIN_COLOUR).is_empty());
}

/// The red channel of every sky pixel of `frame` (the sky alone has the green and blue of
/// [`BACKGROUND_COLOUR`]).
fn sky_reds(frame: &Frame) -> Vec<u8> {
    let [_, green, blue] = BACKGROUND_COLOUR.0;
    frame
        .pixels
        .chunks_exact(3)
        .filter(|p| p[1] == green && p[2] == blue)
        .map(|p| p[0])
        .collect()
}

#[test]
fn the_sky_shades_along_the_level_so_a_view_tells_how_far_the_agent_has_come() {
    assert_eq!(sky_colour(0.0), BACKGROUND_COLOUR);
    assert_eq!(sky_colour(-1.0), BACKGROUND_COLOUR);
    assert_eq!(sky_colour(1.0), BACKGROUND_END_COLOUR);
    assert_eq!(sky_colour(2.0), BACKGROUND_END_COLOUR);
    let mut env = easy();
    let start = sky_reds(env.reset(0).as_image().unwrap());
    let (coin_x, _) = env.coin();
    env.set_state(PlatformerState::at_rest(coin_x - 2.0, 10.0))
        .unwrap();
    let near_coin = sky_reds(&env.frame());
    assert!(!start.is_empty() && !near_coin.is_empty());
    let brightest_at_start = *start.iter().max().unwrap();
    let darkest_near_coin = *near_coin.iter().min().unwrap();
    assert!(
        brightest_at_start < sky_colour(0.3).0[0] && darkest_near_coin > sky_colour(0.6).0[0],
        "start sky up to {brightest_at_start}, sky by the coin from {darkest_near_coin}"
    );
}

#[test]
fn hazards_crates_and_every_kind_of_thing_have_their_own_colour() {
    let [_, sky_green, sky_blue] = BACKGROUND_COLOUR.0;
    let colours = [
        GROUND_COLOUR,
        CRATE_COLOUR,
        WALL_COLOUR,
        AGENT_COLOUR,
        COIN_COLOUR,
        SAW_COLOUR,
        ENEMY_COLOUR,
    ];
    for (i, a) in colours.iter().enumerate() {
        assert!(colours[..i].iter().all(|b| b != a), "{a:?} twice");
        assert!(a.0[0] != a.0[1] || a.0[1] != a.0[2], "{a:?} is grey");
        assert!(
            a.0[1] != sky_green || a.0[2] != sky_blue,
            "{a:?} is a sky colour"
        );
    }
    let mut env = platformer(Difficulty::Hard, LevelSplit::Train);
    let index = find_level(&mut env, |l| !l.saws().is_empty());
    env.reset_to_level(index).unwrap();
    let saw = env.level().saws()[0];
    env.set_state(PlatformerState::at_rest(saw.x - 2.0, 10.0))
        .unwrap();
    assert!(!pixels_coloured(&env.frame(), SAW_COLOUR).is_empty());
}

#[test]
fn the_same_seed_and_actions_give_the_same_frames() {
    let run = || {
        let mut env = platformer(Difficulty::Hard, LevelSplit::Train);
        let mut rng = StdRng::seed_from_u64(3);
        let mut frames = vec![env.reset(11)];
        for _ in 0..400 {
            let step = env.step(rng.random_range(0..7));
            frames.push(step.observation.clone());
            if step.done() {
                frames.push(env.reset(12));
            }
        }
        frames
    };
    let first = run();
    assert_eq!(first, run());
    assert!(first.windows(2).any(|w| w[0] != w[1]));
    let mut env = easy();
    assert_ne!(env.reset(1), env.reset(2));
}

#[test]
fn the_three_splits_levels_are_disjoint_and_reset_stays_in_its_set() {
    for difficulty in [Difficulty::Easy, Difficulty::Hard] {
        let levels = |split: LevelSplit| -> Vec<PlatformerLevel> {
            (0..200)
                .map(|i| PlatformerLevel::generate(difficulty, split.level_seed(i)))
                .collect()
        };
        let [train, validation, test] = LevelSplit::ALL.map(levels);
        assert!(train.iter().all(|level| !validation.contains(level)));
        assert!(train.iter().all(|level| !test.contains(level)));
        assert!(validation.iter().all(|level| !test.contains(level)));
    }
    let mut env = Platformer::new(PlatformerConfig {
        split: LevelSplit::Validation,
        levels: 10,
        ..PlatformerConfig::default()
    })
    .unwrap();
    for seed in [0, 3, 10, 13, u64::MAX] {
        env.reset(seed);
        assert_eq!(env.level_index(), seed % 10);
        assert_eq!(
            LevelSplit::of_level_seed(env.level_seed()),
            LevelSplit::Validation
        );
    }
    env.reset(3);
    let third = env.level().clone();
    env.reset_to_level(3).unwrap();
    assert_eq!(*env.level(), third);

    // A set of one level that starts at the split's level 3 plays that level on every reset.
    let mut alone = Platformer::new(PlatformerConfig {
        split: LevelSplit::Validation,
        levels: 1,
        first_level: 3,
        ..PlatformerConfig::default()
    })
    .unwrap();
    assert_eq!(*alone.level(), third);
    alone.reset(7);
    assert_eq!((alone.level_index(), alone.level()), (0, &third));
    assert_eq!(alone.level_seed(), LevelSplit::Validation.level_seed(3));
}

#[test]
fn falling_into_a_pit_kills_with_no_reward() {
    let mut env = easy();
    find_level(&mut env, |l| {
        (0..l.width()).any(|c| l.ground_height(c) == 0)
    });
    let pit = (0..env.level().width())
        .find(|&c| env.level().ground_height(c) == 0)
        .unwrap();
    env.set_state(PlatformerState::at_rest(pit as f64 + 0.1, 8.0))
        .unwrap();
    let mut steps = 0;
    let last = loop {
        let step = env.step(Action::NoOp.index());
        steps += 1;
        assert_eq!(step.reward, 0.0);
        if step.done() {
            break step;
        }
    };
    assert!(last.terminated && !last.truncated, "after {steps} steps");
    assert_eq!(env.outcome(), Outcome::Fell);
    assert!(!env.is_alive());
    let after = env.step(Action::Right.index());
    assert!(after.terminated);
    assert_eq!(after.reward, 0.0);
    assert_eq!(env.steps(), steps, "the game stands still once over");
}

#[test]
fn touching_the_coin_pays_10_and_terminates() {
    for difficulty in [Difficulty::Easy, Difficulty::Hard] {
        let mut env = platformer(difficulty, LevelSplit::Validation);
        for seed in 0..10 {
            env.reset(seed);
            let (coin_x, coin_y) = env.coin();
            env.set_state(standing(coin_x - 2.5, coin_y - 0.5, 0))
                .unwrap();
            let mut total = 0.0;
            let last = loop {
                let step = env.step(Action::Right.index());
                total += step.reward;
                if step.done() {
                    break step;
                }
            };
            assert!(last.terminated && !last.truncated);
            assert_eq!(last.reward, 10.0);
            assert_eq!(total, 10.0);
            assert_eq!(env.outcome(), Outcome::CollectedCoin);
            assert!(env.is_alive());
            assert_eq!(env.step(Action::Left.index()).reward, 0.0);
        }
    }
}

#[test]
fn saws_and_enemies_kill_on_contact() {
    let mut env = platformer(Difficulty::Hard, LevelSplit::Train);
    find_level(&mut env, |l| !l.saws().is_empty());
    let saw = env.level().saws()[0];
    let ground = saw.y - 0.4;
    env.set_state(standing(saw.x - 1.5, ground, 0)).unwrap();
    let last = (0..20)
        .map(|_| env.step(Action::Right.index()))
        .find(|s| s.done())
        .unwrap();
    assert!(last.terminated);
    assert_eq!(last.reward, 0.0);
    assert_eq!(env.outcome(), Outcome::HitHazard);

    find_level(&mut env, |l| !l.enemies().is_empty());
    let enemy = env.level().enemies()[0];
    let tick = 7;
    env.set_state(standing(enemy.x_at(tick), enemy.y, tick))
        .unwrap();
    assert_eq!(env.outcome(), Outcome::HitHazard);
    assert!(env.step(Action::NoOp.index()).terminated);
}

#[test]
fn an_idle_agent_is_truncated_exactly_at_the_step_limit() {
    let mut env = easy();
    env.reset(4);
    for t in 1..=1000 {
        let step = env.step(Action::NoOp.index());
        assert!(!step.terminated, "ended at step {t}");
        assert_eq!(step.truncated, t == 1000, "step {t}");
    }
    let mut short = Platformer::new(PlatformerConfig {
        max_steps: 30,
        ..PlatformerConfig::default()
    })
    .unwrap();
    short.reset(0);
    let truncated: Vec<bool> = (0..30)
        .map(|_| short.step(Action::Down.index()).truncated)
        .collect();
    assert!(truncated[29] && !truncated[28]);
}

#[test]
fn the_agent_never_enters_a_solid_tile() {
    for difficulty in [Difficulty::Easy, Difficulty::Hard] {
        let mut env = platformer(difficulty, LevelSplit::Train);
        let mut rng = StdRng::seed_from_u64(9);
        let mut episode = 0;
        env.reset(episode);
        for _ in 0..20_000 {
            // Mostly right, so the agent meets crates, steps and walls, not only the start.
            let action = if rng.random_bool(0.5) {
                Action::RightJump.index()
            } else {
                rng.random_range(0..7)
            };
            let step = env.step(action);
            let state = env.state();
            assert!(!env.level().overlaps_solid(&state), "{state:?}");
            if step.done() {
                episode += 1;
                env.reset(episode);
            }
        }
    }

    // Pushing into a crate or the left wall goes nowhere.
    let mut env = easy();
    let crate_level = find_level(&mut env, |l| {
        (1..l.width()).any(|c| l.tile(c as i64, l.ground_height(c) as i64) == Tile::Crate)
    });
    let level = env.level().clone();
    let column = (1..level.width())
        .find(|&c| level.tile(c as i64, level.ground_height(c) as i64) == Tile::Crate)
        .unwrap();
    let ground = level.ground_height(column) as f64;
    env.set_state(standing(column as f64 - 0.9, ground, 0))
        .unwrap();
    for _ in 0..30 {
        env.step(Action::Right.index());
        assert!(env.state().x + AGENT_WIDTH <= column as f64 + 1e-9);
    }
    env.reset(0);
    for _ in 0..30 {
        env.step(Action::Left.index());
        assert!(env.state().x >= 0.0);
    }
    assert!(env.state().x < 1e-9, "stopped flush against the wall");
    env.reset_to_level(crate_level).unwrap();
    let inside_the_crate = standing(column as f64 + 0.1, ground, 0);
    let error = env.set_state(inside_the_crate).unwrap_err();
    assert!(error.to_string().contains("solid"), "{error}");
}

#[test]
fn the_expert_collects_the_coin_on_at_least_90_percent_of_50_easy_validation_levels() {
    let mut env = platformer(Difficulty::Easy, LevelSplit::Validation);
    let collected = (0..50)
        .filter(|&level| {
            record_demonstration(&mut env, level, PlatformerExpertOptions::OPTIMAL)
                .unwrap()
                .collected_coin
        })
        .count();
    assert!(collected >= 45, "{collected} of 50");
}

#[test]
fn the_expert_also_wins_hard_levels_and_its_demonstrations_are_reproducible() {
    let mut env = platformer(Difficulty::Hard, LevelSplit::Validation);
    let collected = (0..10)
        .filter(|&level| {
            record_demonstration(&mut env, level, PlatformerExpertOptions::OPTIMAL)
                .unwrap()
                .collected_coin
        })
        .count();
    assert!(collected >= 8, "{collected} of 10");

    let noisy = PlatformerExpertOptions {
        random_action_share: 0.2,
    };
    let first = record_demonstration(&mut env, 3, noisy).unwrap();
    assert_eq!(first.observations.len(), first.actions.len() + 1);
    record_demonstration(&mut env, 4, noisy).unwrap();
    assert_eq!(record_demonstration(&mut env, 3, noisy).unwrap(), first);
}

#[test]
fn a_random_action_share_of_1_acts_uniformly_at_random() {
    let mut env = easy();
    let mut expert = PlatformerExpert::new(
        PlatformerExpertOptions {
            random_action_share: 1.0,
        },
        1,
    )
    .unwrap();
    let mut counts = [0usize; 7];
    let mut collected = 0;
    for seed in 0..40 {
        env.reset(seed);
        expert.start_episode();
        while let Some(action) = expert.act(&env) {
            counts[action] += 1;
            env.step(action);
        }
        collected += usize::from(env.outcome() == Outcome::CollectedCoin);
    }
    let total: usize = counts.iter().sum();
    for (action, &count) in counts.iter().enumerate() {
        let share = count as f64 / total as f64;
        assert!((share - 1.0 / 7.0).abs() < 0.03, "action {action}: {share}");
    }
    assert!(collected <= 2, "random play collected {collected} coins");
}

#[test]
fn bad_configurations_levels_and_options_are_errors_that_name_them() {
    let reason = |config: PlatformerConfig| match Platformer::new(config) {
        Err(EnvError::InvalidConfig { reason, .. }) => reason,
        Err(other) => panic!("{other}"),
        Ok(_) => panic!("accepted"),
    };
    let default = PlatformerConfig::default();
    for (config, field) in [
        (
            PlatformerConfig {
                levels: 0,
                ..default.clone()
            },
            "levels",
        ),
        (
            PlatformerConfig {
                max_steps: 0,
                ..default.clone()
            },
            "max_steps",
        ),
        (
            PlatformerConfig {
                first_level: u64::MAX,
                ..default.clone()
            },
            "first_level",
        ),
        (
            PlatformerConfig {
                image_side: 8,
                ..default.clone()
            },
            "image_side",
        ),
        (
            PlatformerConfig {
                image_side: 100_000,
                ..default.clone()
            },
            "image_side",
        ),
        (
            PlatformerConfig {
                velocity_patch: 9,
                ..default.clone()
            },
            "velocity_patch",
        ),
    ] {
        assert!(reason(config).contains(field), "{field}");
    }

    let mut env = Platformer::new(PlatformerConfig {
        split: LevelSplit::Validation,
        levels: 20,
        ..default
    })
    .unwrap();
    assert!(env.reset_to_level(19).is_ok());
    let error = env.reset_to_level(20).unwrap_err();
    assert!(matches!(
        error,
        EnvError::LevelOutOfSet {
            index: 20,
            levels: 20,
            ..
        }
    ));
    let message = error.to_string();
    assert!(
        message.contains("20") && message.contains("validation"),
        "{message}"
    );
    assert_eq!(env.level_index(), 19, "a refused level changes nothing");

    let not_finite = PlatformerState::at_rest(f64::NAN, 3.0);
    assert!(
        env.set_state(not_finite)
            .unwrap_err()
            .to_string()
            .contains("finite")
    );
    for share in [-0.1, 1.5, f64::NAN] {
        let options = PlatformerExpertOptions {
            random_action_share: share,
        };
        let error = PlatformerExpert::new(options, 0).unwrap_err();
        assert!(error.to_string().contains("random_action_share"));
        assert!(record_demonstration(&mut env, 0, options).is_err());
    }
}
