//! Flags every subcommand shares.

use burn::prelude::Device;
use clap::Args;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::train::learner::{Dashboard, StepProgress};
use std::path::PathBuf;

/// The chosen device. Some burn internals (optimizer-state loading, data loaders without a
/// device) fall back to `Device::default()`, which is wgpu whenever wgpu is compiled in; pinning
/// `BURN_DEVICE` to the chosen backend keeps a CPU run from starting a GPU device.
pub fn device(choice: DeviceChoice) -> perceptual_goals::Result<Device> {
    if std::env::var_os("BURN_DEVICE").is_none() {
        let name = match choice {
            DeviceChoice::Ndarray => "ndarray",
            DeviceChoice::Flex => "flex",
            DeviceChoice::Wgpu => "wgpu",
        };
        // SAFETY: called before any thread of this process is started.
        unsafe { std::env::set_var("BURN_DEVICE", name) };
    }
    choice.device()
}

/// The flags every subcommand that trains takes, with one meaning everywhere.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Seed of everything random in the run.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Compute device.
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    pub device: DeviceChoice,
    /// Output directory (config.json, metrics.csv, summary.json, figures, checkpoints).
    #[arg(long)]
    pub out: PathBuf,
    /// TOML file overriding the default configuration (unknown keys are errors).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Plain text progress even on a terminal: a line at least every 30 s
    /// (`PGS_PROGRESS_SECONDS` changes it) instead of a dashboard or a bar.
    #[arg(long)]
    pub no_tui: bool,
}

impl RunArgs {
    /// Progress over `total` steps of a loop: a bar on a terminal, text lines otherwise.
    pub fn progress(&self, label: &str, total: usize) -> StepProgress {
        StepProgress::new(label, total as u64, 0, Dashboard::detect(self.no_tui))
    }
}

/// [`RunArgs`] and the environment, for the methods that run on any registered one.
#[derive(Args, Debug, Clone)]
pub struct CommonArgs {
    /// Environment name (cartpole, acrobot).
    #[arg(long)]
    pub env: String,
    #[command(flatten)]
    pub run: RunArgs,
}
