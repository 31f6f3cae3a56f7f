//! Flags every subcommand shares.

use clap::Args;
use perceptual_goals::device::DeviceChoice;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct CommonArgs {
    /// Environment name (cartpole, acrobot).
    #[arg(long)]
    pub env: String,
    /// Seed of everything random in the run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Compute device.
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    pub device: DeviceChoice,
    /// Output directory (config.json, metrics.csv, summary.json, figures, checkpoints).
    #[arg(long)]
    pub out: PathBuf,
    /// TOML file overriding the method's default configuration.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Plain text progress even on a terminal.
    #[arg(long)]
    pub no_tui: bool,
}
