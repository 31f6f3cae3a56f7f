//! Where a run's figures came from: the commit of the code, whether the code differed from it,
//! the CPU and the day. A report from one run of one tree says so by these; a merge of units
//! from different commits is refused unless asked for.

use serde::{Deserialize, Serialize};
use std::path::Path;
use std::process::Command;

/// The code, machine and day a run's figures came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The checkout's `HEAD` commit; `None` outside a git checkout (a crate built from the
    /// registry, say).
    pub commit: Option<String>,
    /// Whether the code (`src`, `models`, `envs`, `Cargo.toml`, `Cargo.lock`) differed from
    /// `commit` when the run started; `None` when unknown.
    pub dirty: Option<bool>,
    pub cpu: Cpu,
    /// The UTC day and time the run started, `2026-12-25T07:45:14Z`.
    pub date: String,
}

/// The CPU, as precisely as `/proc/cpuinfo` tells it: its model name alone reads "AMD EPYC"
/// for CPUs of different speed, so family, model and AVX-512 are kept beside it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Cpu {
    pub model_name: String,
    pub family: Option<u32>,
    pub model: Option<u32>,
    pub avx512: bool,
    /// The cores this process may use.
    pub cores: usize,
}

impl Cpu {
    /// This machine's CPU (`unknown` fields where `/proc/cpuinfo` is unreadable).
    pub fn detect() -> Self {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let mut cpu = Self::from_cpuinfo(&cpuinfo);
        cpu.cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        cpu
    }

    /// The first processor's entries of a `/proc/cpuinfo` text.
    fn from_cpuinfo(text: &str) -> Self {
        let first = text.split("\n\n").next().unwrap_or_default();
        let field = |name: &str| {
            first.lines().find_map(|line| {
                let (key, value) = line.split_once(':')?;
                (key.trim() == name).then(|| value.trim().to_string())
            })
        };
        Self {
            model_name: field("model name").unwrap_or_else(|| "unknown".into()),
            family: field("cpu family").and_then(|v| v.parse().ok()),
            model: field("model").and_then(|v| v.parse().ok()),
            avx512: field("flags").is_some_and(|flags| flags.split(' ').any(|f| f == "avx512f")),
            cores: 0,
        }
    }

    /// `AMD EPYC (family 26 model 2, AVX-512), 2 cores`.
    pub fn shown(&self) -> String {
        let family = match (self.family, self.model) {
            (Some(family), Some(model)) => format!("family {family} model {model}, "),
            _ => String::new(),
        };
        let avx = if self.avx512 { "AVX-512" } else { "no AVX-512" };
        format!("{} ({family}{avx}), {} cores", self.model_name, self.cores)
    }
}

/// The paths whose difference from the commit makes a run's code another code.
const CODE_PATHS: [&str; 5] = ["src", "models", "envs", "Cargo.toml", "Cargo.lock"];

impl Provenance {
    /// The provenance of a run starting now from the code of the checkout at `root` (the
    /// crate's own directory, where it was built).
    pub fn now(root: &Path) -> Self {
        let git = |args: &[&str]| {
            Command::new("git")
                .arg("-C")
                .arg(root)
                .args(args)
                .output()
                .ok()
                .filter(|out| out.status.success())
                .map(|out| String::from_utf8_lossy(&out.stdout).trim().to_string())
        };
        let commit = git(&["rev-parse", "HEAD"]);
        let dirty = commit.as_ref().and_then(|_| {
            let mut args = vec!["status", "--porcelain", "--untracked-files=no", "--"];
            args.extend(CODE_PATHS);
            git(&args).map(|changes| !changes.is_empty())
        });
        Self {
            commit,
            dirty,
            cpu: Cpu::detect(),
            date: utc_now(),
        }
    }

    /// Of the crate this binary was built from.
    pub fn of_this_build() -> Self {
        Self::now(Path::new(env!("CARGO_MANIFEST_DIR")))
    }

    /// `commit 21f59ff (clean), AMD EPYC (...), 2026-12-25T07:45:14Z`.
    pub fn shown(&self) -> String {
        let commit = match (&self.commit, self.dirty) {
            (Some(commit), Some(false)) => format!("commit {}", short(commit)),
            (Some(commit), Some(true)) => {
                format!("commit {} with uncommitted changes", short(commit))
            }
            (Some(commit), None) => format!("commit {}", short(commit)),
            (None, _) => "no recorded commit".into(),
        };
        format!("{commit}, {}, {}", self.cpu.shown(), self.date)
    }
}

fn short(commit: &str) -> &str {
    &commit[..commit.len().min(10)]
}

/// The UTC day and time now, `2026-12-25T07:45:14Z`.
pub fn utc_now() -> String {
    utc_timestamp(std::time::SystemTime::now())
}

/// `time` as an ISO-8601 UTC timestamp to the second.
fn utc_timestamp(time: std::time::SystemTime) -> String {
    let seconds = time
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rest) = (seconds / 86_400, seconds % 86_400);
    let (year, month, day) = civil_from_days(days as i64);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

/// The proleptic Gregorian date `days` after 1970-01-01 (Howard Hinnant's algorithm).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z.rem_euclid(146_097);
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let shifted_month = (5 * day_of_year + 2) / 153;
    let day = (day_of_year - (153 * shifted_month + 2) / 5 + 1) as u32;
    let month = if shifted_month < 10 {
        shifted_month + 3
    } else {
        shifted_month - 9
    } as u32;
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, UNIX_EPOCH};

    #[test]
    fn timestamps_are_utc_calendar_dates() {
        assert_eq!(utc_timestamp(UNIX_EPOCH), "1970-01-01T00:00:00Z");
        // 2026-12-25T07:45:14Z, and a leap day.
        let christmas = UNIX_EPOCH + Duration::from_secs(1_798_184_714);
        assert_eq!(utc_timestamp(christmas), "2026-12-25T07:45:14Z");
        let leap = UNIX_EPOCH + Duration::from_secs(951_782_400);
        assert_eq!(utc_timestamp(leap), "2000-02-29T00:00:00Z");
    }

    #[test]
    fn the_cpu_is_read_from_the_first_processor() {
        let cpuinfo = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\n\
                       model\t\t: 2\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse avx2 avx512f avx512bw\n\n\
                       processor\t: 1\nmodel name\t: other\n";
        let cpu = Cpu::from_cpuinfo(cpuinfo);
        assert_eq!(cpu.model_name, "AMD EPYC");
        assert_eq!(
            (cpu.family, cpu.model, cpu.avx512),
            (Some(26), Some(2), true)
        );
        let without = Cpu::from_cpuinfo("model name\t: X\nflags\t: sse avx2 avx512_vnni\n");
        assert!(!without.avx512, "avx512_vnni is not avx512f");
    }

    #[test]
    fn this_checkout_has_a_commit() {
        let here = Provenance::of_this_build();
        let commit = here
            .commit
            .clone()
            .expect("the crate is built from a git checkout");
        assert_eq!(commit.len(), 40, "{commit}");
        assert!(here.dirty.is_some());
        assert!(here.shown().contains(&commit[..10]));
    }
}
