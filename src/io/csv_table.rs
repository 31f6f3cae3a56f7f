//! CSV tables (metrics, learning curves, episode logs), written atomically through the `csv`
//! crate, which quotes any cell that needs it.

use super::atomic::write_atomic;
use crate::{Error, Result};
use std::path::Path;

/// Writes `header` and then `rows` to `path` as CSV, replacing the file at once.
pub fn write_csv<Row, Cell>(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = Row>,
) -> Result<()>
where
    Row: IntoIterator<Item = Cell>,
    Cell: AsRef<[u8]>,
{
    let failed = |e: csv::Error| Error::io(path, std::io::Error::other(e));
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(header).map_err(failed)?;
    for row in rows {
        writer.write_record(row).map_err(failed)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))?;
    write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_a_header_then_rows_quoting_cells_that_need_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let rows = [
            vec!["1".to_string(), String::new()],
            vec!["a,b".into(), "2.5".into()],
        ];
        write_csv(&path, &["x", "y"], rows).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "x,y\n1,\n\"a,b\",2.5\n");
    }
}
