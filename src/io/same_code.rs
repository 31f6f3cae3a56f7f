//! Whether two commits run the experiments with the same code: a unit of a full run recorded at
//! one commit stands for another commit's only if nothing that computes its figures changed in
//! between. The program's own argument handling (`src/cli`) computes none of them.

use crate::{Error, Result};
use std::path::Path;
use std::process::Command;

/// The paths whose changes change what an experiment computes, as `git diff` pathspecs.
pub const EXPERIMENT_CODE: [&str; 5] = ["src", "models", "envs", "Cargo.lock", ":(exclude)src/cli"];

/// Whether the experiments' code differs between commits `a` and `b` of the repository at
/// `root` (`git diff --quiet A B -- src models envs Cargo.lock ':(exclude)src/cli'`). An error
/// names a commit git does not know, or says that `root` is no git checkout.
pub fn code_differs(root: &Path, a: &str, b: &str) -> Result<bool> {
    let output = Command::new("git")
        .arg("-C")
        .arg(root)
        .args(["diff", "--quiet", a, b, "--"])
        .args(EXPERIMENT_CODE)
        .output()
        .map_err(|e| Error::io(root, e))?;
    match output.status.code() {
        Some(0) => Ok(false),
        Some(1) => Ok(true),
        _ => Err(Error::data(
            root,
            format!(
                "cannot compare commits {a} and {b}: {}",
                String::from_utf8_lossy(&output.stderr).trim()
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A repository in a temporary directory, committing as a test user.
    struct Repo(tempfile::TempDir);

    impl Repo {
        fn new() -> Self {
            let repo = Self(tempfile::tempdir().unwrap());
            repo.git(&["init", "--quiet"]);
            repo
        }

        fn git(&self, args: &[&str]) -> String {
            let output = Command::new("git")
                .arg("-C")
                .arg(self.0.path())
                .args(["-c", "user.name=test", "-c", "user.email=test@example.com"])
                .args(args)
                .output()
                .unwrap();
            assert!(output.status.success(), "git {args:?}: {output:?}");
            String::from_utf8(output.stdout).unwrap().trim().to_string()
        }

        /// Commits `path` with `text`; returns the commit.
        fn commit(&self, path: &str, text: &str) -> String {
            let file = self.0.path().join(path);
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(file, text).unwrap();
            self.git(&["add", "."]);
            self.git(&["commit", "--quiet", "-m", path]);
            self.git(&["rev-parse", "HEAD"])
        }
    }

    #[test]
    fn only_the_experiments_code_makes_commits_differ() {
        let repo = Repo::new();
        let root = repo.0.path();
        let first = repo.commit("src/lib.rs", "one");
        for (path, differs) in [
            ("src/cli/reproduce.rs", false),
            ("docs/long-runs.md", false),
            ("results/full/ilpo/pin.json", false),
            ("Cargo.toml", false),
            ("src/experiments/ilpo.rs", true),
            ("models/src/lib.rs", true),
            ("envs/src/lib.rs", true),
            ("Cargo.lock", true),
        ] {
            let base = repo.git(&["rev-parse", "HEAD"]);
            let changed = repo.commit(path, "changed");
            assert_eq!(
                code_differs(root, &base, &changed).unwrap(),
                differs,
                "{path}"
            );
        }
        let last = repo.git(&["rev-parse", "HEAD"]);
        assert!(code_differs(root, &first, &last).unwrap());
        assert!(!code_differs(root, &last, &last).unwrap());
        let unknown = code_differs(root, &"0".repeat(40), &last).unwrap_err();
        assert!(unknown.to_string().contains(&"0".repeat(40)), "{unknown}");
    }
}
