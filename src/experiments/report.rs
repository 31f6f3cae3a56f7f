//! The Markdown report `pgs reproduce` writes beside its figures.

use crate::Result;
use crate::io::atomic::write_atomic;
use std::path::Path;

/// A Markdown document built section by section.
#[derive(Default)]
pub struct Report {
    text: String,
}

impl Report {
    /// A report holding `text` (a section written before, read back).
    pub fn from_text(text: String) -> Self {
        Self { text }
    }

    /// Adds `section`'s text after this report's (a part built on another thread).
    pub fn append(&mut self, section: Report) {
        self.text.push_str(&section.text);
    }

    pub fn heading(&mut self, level: usize, title: &str) {
        self.text
            .push_str(&format!("{} {title}\n\n", "#".repeat(level)));
    }

    pub fn paragraph(&mut self, text: &str) {
        self.text.push_str(text);
        self.text.push_str("\n\n");
    }

    /// A table; `None` cells print as "not reached".
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        self.text.push_str(&format!("| {} |\n", header.join(" | ")));
        self.text
            .push_str(&format!("|{}\n", "---|".repeat(header.len())));
        for row in rows {
            self.text.push_str(&format!("| {} |\n", row.join(" | ")));
        }
        self.text.push('\n');
    }

    /// An image, by its path relative to the report.
    pub fn figure(&mut self, caption: &str, relative_path: &str) {
        self.text
            .push_str(&format!("![{caption}]({relative_path})\n\n"));
    }

    /// The Markdown so far.
    pub fn text(&self) -> &str {
        &self.text
    }

    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, self.text.as_bytes())
    }
}

/// A number for a table cell, or "not reached".
pub fn cell(value: Option<f64>) -> String {
    value.map_or("not reached".into(), |v| format!("{v:.1}"))
}
