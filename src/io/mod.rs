//! Files a run reads and writes: atomic writes (a crash leaves the old file or the new one),
//! saved networks, run outputs (metrics, configs) and TOML configuration files.

pub mod atomic;
pub mod config_file;
pub mod csv_table;
pub mod module_file;
pub mod provenance;
pub mod run_output;
