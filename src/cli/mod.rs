//! The command line: one module per subcommand, the flags they share in [`common`].

mod bc;
mod bco;
mod cdpr;
mod common;
mod demos;
mod dqn;
mod eval;
mod full_run;
mod ilpo;
mod imitation_outputs;
mod overall_progress;
mod prf;
mod pvo;
mod report;
mod reproduce;
mod saved_policy;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "pgs",
    version,
    about = "Agents that learn from what a goal looks like"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Train a DQN agent on an environment's reward (the experts of the imitation experiments).
    Dqn(dqn::DqnArgs),
    /// Record observation-only demonstrations from a trained policy or a random one.
    Demos(demos::DemosArgs),
    /// Behavioural cloning from demonstrations with actions.
    Bc(bc::BcArgs),
    /// Behavioural cloning from observation (the ILPO baseline).
    Bco(bco::BcoArgs),
    /// Evaluate a saved policy greedily.
    Eval(eval::EvalArgs),
    /// Imitate observation-only demonstrations with ILPO (latent policy, then action remapping).
    Ilpo(ilpo::IlpoArgs),
    /// CDPR: learn a reward from handshape or speech goals; DQN on unseen mazes with it.
    Cdpr(cdpr::CdprArgs),
    /// PRF: teach the robot face an expression from a human video, with DQN.
    ///
    /// Writes config.json, metrics.csv, episodes.csv, summary.json, figures and the model into
    /// --out. The --config file overrides the task configuration (its `dqn.total_env_steps`
    /// wins over --episodes).
    Prf(prf::PrfArgs),
    /// PVO: learn values from observation-only demonstrations (mazes, pouring videos, PNG frames).
    Pvo(pvo::PvoArgs),
    /// Regenerate the dissertation's experiments: figures, a report and summary.json.
    Reproduce(reproduce::ReproduceArgs),
    /// Text generated from a reproduction's outputs (the README's results table).
    Report(report::ReportArgs),
}

pub fn run() -> anyhow::Result<()> {
    match Cli::parse().command {
        Command::Dqn(args) => dqn::run(args),
        Command::Demos(args) => demos::run(args),
        Command::Bc(args) => bc::run(args),
        Command::Bco(args) => bco::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Ilpo(args) => ilpo::run(args),
        Command::Cdpr(args) => cdpr::run(args),
        Command::Prf(args) => prf::run(args),
        Command::Pvo(args) => pvo::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Report(args) => report::run(args),
    }
}
