//! Estimated wall times of the full run's units, for planning stretches of work: seconds on a
//! two-core AMD EPYC VM with the trainings the experiment runs side by side (`workers`, 2),
//! each rate taken from a measurement in docs/benchmarks.md or docs/results/ (named beside it)
//! and scaled by the unit's work as its settings give it. They are estimates: the VM's own
//! speed moves by 1.3x within an hour (docs/benchmarks.md), and rates marked "not measured"
//! are guesses from the nearest measured step. docs/long-runs.md tabulates them.

/// ILPO's DQN expert: the slowest training measured (benchmarks.md, "Single runs": Acrobot
/// 68-268 s, CartPole 1-64 s).
pub fn dqn_expert(env: &str) -> f64 {
    match env {
        "cartpole" => 64.0,
        _ => 268.0,
    }
}

/// BC, per epoch and demonstration transition: 95 and 88 epochs of 50,000 transitions in
/// 120 s, two side by side (benchmarks.md, "Full-scale estimates", ILPO).
pub fn bc(epochs: usize, transitions: usize) -> f64 {
    (epochs * transitions) as f64 * (120.0 / 91.5 / 50_000.0)
}

/// Vector ILPO step 1, per epoch and transition: 148 and 144 epochs of 50,000 transitions in
/// 150 s, two side by side (benchmarks.md, "Full-scale estimates", ILPO; 1.5 s an epoch on a
/// slower day).
pub fn ilpo_step1(epochs: usize, transitions: usize) -> f64 {
    (epochs * transitions) as f64 * (1.0 / 50_000.0)
}

/// Vector ILPO's remapping, per environment step: "under 2 hours" for the 240 remappings of
/// 1000 steps, two at a time (benchmarks.md, "Full-scale estimates", ILPO; not re-timed).
pub fn ilpo_remap(env_steps: usize) -> f64 {
    env_steps as f64 * (2.0 * 3600.0 * 2.0 / 240.0 / 1000.0)
}

/// Vector BCO, per gradient step: 156 s (Acrobot) for 20 iterations of 10,000 gradient steps,
/// two side by side (benchmarks.md, "Full-scale estimates", ILPO).
pub fn bco(gradient_steps: usize, iterations: usize) -> f64 {
    (gradient_steps * iterations) as f64 * (156.0 / 200_000.0)
}

/// A.3's full-width value network, per picture: 330 25x25 pictures a second beside the
/// planner (benchmarks.md, "Full-scale estimates", PVO), scaled by the pictures' area for
/// other sides (not measured at 64x64). A narrowed network is faster.
pub fn pvo_value(steps: usize, batch_size: usize, side: usize) -> f64 {
    let area = (side * side) as f64 / (25.0 * 25.0);
    (steps * batch_size) as f64 * area / 330.0
}

/// The value-iteration planner, per step: 10,000 steps in about 7 minutes (benchmarks.md,
/// "Full-scale estimates", PVO).
pub fn pvo_planner(steps: usize) -> f64 {
    steps as f64 * (420.0 / 10_000.0)
}

/// DQN on a 25x25 maze, per environment step: the quick run's 20 runs of 6,000 steps took
/// about 9 of its 23 minutes, two at a time (benchmarks.md, "The two commands": 1383 s, 14 min
/// of it the value networks).
pub fn maze_dqn(env_steps: usize) -> f64 {
    env_steps as f64 * (540.0 * 2.0 / 20.0 / 6_000.0)
}

/// PRF's DQN on the face, per environment step: 21 runs of 25,000 steps in 74 min alone, two
/// at a time (benchmarks.md, "Full runs, measured").
pub fn prf_dqn(env_steps: usize) -> f64 {
    env_steps as f64 * (74.0 * 60.0 * 2.0 / 21.0 / 25_000.0)
}

/// A CDPR's towers or an IFO translator, per gradient step: each seed's four trainings of
/// 1500 steps in about 8 minutes, two at a time (benchmarks.md, "The two commands", CDPR).
pub fn cdpr_training(steps: usize) -> f64 {
    steps as f64 * (240.0 / 1500.0)
}

/// DQN on a rooms maze, per environment step: 50 runs of 100,000 steps in 13 minutes, two at
/// a time (benchmarks.md, "The two commands", CDPR).
pub fn rooms_dqn(env_steps: usize) -> f64 {
    env_steps as f64 * (13.0 * 60.0 * 2.0 / 50.0 / 100_000.0)
}

/// The platformer's speed and the planning expert on unseen levels: the environment steps at
/// 133,000 a second (benchmarks.md, "Benches") and about half a second a level (not measured).
pub fn platformer_environment(speed_steps: usize, expert_levels: usize) -> f64 {
    speed_steps as f64 / 133_000.0 + expert_levels as f64 * 0.5
}

/// Transitions of a platformer demonstration: about 207 on the easy level and 255 on the hard
/// one (benchmarks.md, "Full-scale estimates", platformer).
pub fn platformer_episode(hard: bool) -> usize {
    if hard { 255 } else { 207 }
}

/// Image ILPO step 1, per sample: 2.2 s a batch of 100 64x64 pictures, the two levels side by
/// side (benchmarks.md, "Full-scale estimates", platformer), scaled by the pictures' area.
pub fn platformer_step1(epochs: usize, transitions: usize, side: usize) -> f64 {
    let area = (side * side) as f64 / (64.0 * 64.0);
    (epochs * transitions) as f64 * area * (2.2 / 100.0)
}

/// Image ILPO's remapping or image BCO, per environment step: not measured at full scale; half
/// a second a step, a guess from step 1's batch of 100 pictures (each step labels and trains
/// on a batch), scaled by the pictures' area.
pub fn platformer_imitation(env_steps: usize, side: usize) -> f64 {
    let area = (side * side) as f64 / (64.0 * 64.0);
    env_steps as f64 * area * 0.5
}

/// DQN with the Nature CNN on the platformer, per environment step: not measured at full
/// scale; a gradient step of 18.5-31.7 ms every 4 steps (benchmarks.md, "One heap for every
/// block") and about as long again for the evaluations' 10 episodes every 1,000 steps.
pub fn platformer_dqn(env_steps: usize) -> f64 {
    env_steps as f64 * (2.0 * 0.032 / 4.0)
}
