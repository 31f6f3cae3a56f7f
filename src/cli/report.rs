//! `pgs report readme-table DIR`: what the README's results section holds for a reproduction.

use clap::{Args, Subcommand};
use std::path::PathBuf;

#[derive(Args)]
pub struct ReportArgs {
    #[command(subcommand)]
    what: ReportKind,
}

#[derive(Subcommand)]
enum ReportKind {
    /// Print the README's results table for the reproduction in DIR (its summary.json): the
    /// claims decided on its figures, under the commit, CPU and day that made them.
    ReadmeTable {
        /// A `pgs reproduce` output directory, e.g. docs/results/quick.
        dir: PathBuf,
    },
}

pub fn run(args: ReportArgs) -> anyhow::Result<()> {
    match args.what {
        ReportKind::ReadmeTable { dir } => {
            println!("{}", perceptual_goals::experiments::readme_table(&dir)?);
        }
    }
    Ok(())
}
