//! `pgs`: train, record, clone and evaluate agents that learn from perceptual goals.

mod cli;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    // Rust ignores SIGPIPE, so printing into a closed pipe (`pgs ... | head`) would panic; a
    // command-line tool ends quietly instead, as `ls` and `cat` do.
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match cli::run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
