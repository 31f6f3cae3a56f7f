//! Files a run reads and writes: atomic writes (a crash leaves the old file or the new one),
//! saved networks, run outputs (metrics, configs), TOML configuration files, and where a run's
//! code came from.

pub mod atomic;
pub mod config_file;
pub mod csv_table;
pub mod module_file;
pub mod provenance;
pub mod run_output;
pub mod same_code;
