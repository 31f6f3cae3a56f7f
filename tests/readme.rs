//! The README's results table is the committed quick run's, as `pgs report readme-table`
//! prints it, and the README stays short.

use perceptual_goals::experiments::readme_table;
use std::path::Path;

const START: &str = "<!-- results table: pgs report readme-table docs/results/quick -->";
const END: &str = "<!-- end of results table -->";

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap()
}

#[test]
fn the_results_table_is_what_the_committed_summary_gives() {
    let readme = readme();
    let start = readme
        .find(START)
        .expect("the README marks its results table")
        + START.len();
    let end = readme.find(END).expect("the README marks its table's end");
    let committed = readme[start..end].trim();
    let generated =
        readme_table(&Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results/quick")).unwrap();
    assert!(
        committed == generated.trim(),
        "README.md's results table differs from `pgs report readme-table docs/results/quick`; \
         paste its output between the markers.\n--- README ---\n{committed}\n--- generated ---\n{generated}"
    );
}

#[test]
fn the_readme_is_at_most_300_lines() {
    let lines = readme().lines().count();
    assert!(lines <= 300, "README.md has {lines} lines");
}
