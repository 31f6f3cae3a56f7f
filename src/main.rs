//! `pgs`: train, record, clone and evaluate agents that learn from perceptual goals.

mod cli;

fn main() -> std::process::ExitCode {
    // Before any other thread allocates: threads keep the glibc arenas they started with.
    perceptual_goals_models::keep_freed_memory();
    match cli::run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
