//! The studies' tables: named columns, one row of cells per item, written as Markdown (the
//! tables the reports print) or as CSV through `output::csv::write_table`.

use crate::output::csv::write_table;
use crate::output::OutputError;
use std::fmt;
use std::path::Path;

/// A column: its name, and its cell for one item.
pub type Column<T> = (&'static str, fn(&T) -> String);

/// A header of column names and rows of cells, one per name.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    names: Vec<&'static str>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// One row per item, the columns' cells of it.
    pub fn of<'a, T: ?Sized + 'a>(
        columns: &[Column<T>],
        items: impl IntoIterator<Item = &'a T>,
    ) -> Table {
        Table {
            names: columns.iter().map(|c| c.0).collect(),
            rows: items
                .into_iter()
                .map(|item| columns.iter().map(|c| (c.1)(item)).collect())
                .collect(),
        }
    }

    /// The table as a CSV file: the names as its header, the cells as they are (so numbers
    /// through `csv::number`, text through `csv::text`).
    pub fn write_csv(&self, path: &Path) -> Result<(), OutputError> {
        write_table(path, &self.names.join(","), self.rows.iter().cloned())
    }
}

/// Markdown: the names, the rule, one line per row.
impl fmt::Display for Table {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        writeln!(f, "| {} |", self.names.join(" | "))?;
        writeln!(f, "|{}", "---|".repeat(self.names.len()))?;
        for row in &self.rows {
            writeln!(f, "| {} |", row.join(" | "))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::csv::{number, text, CsvTable};
    use crate::output::scratch::Scratch;

    const COLUMNS: [Column<(&str, f64)>; 2] = [("name", |r| text(r.0)), ("value", |r| number(r.1))];

    #[test]
    fn a_table_is_written_as_markdown_and_as_csv() {
        let items = [("a", 0.5), ("b, c", 1e-9)];
        let table = Table::of(&COLUMNS, &items);
        assert_eq!(
            table.to_string(),
            "| name | value |\n|---|---|\n| a | 0.5 |\n| \"b, c\" | 1e-9 |\n"
        );
        let scratch = Scratch::new("table");
        let path = scratch.path().join("t.csv");
        table.write_csv(&path).unwrap();
        let csv = CsvTable::read(&path).unwrap();
        assert_eq!(csv.header, ["name", "value"]);
        assert_eq!(csv.rows[1][0], "b, c");
        assert_eq!(csv.numbers("value").unwrap(), [0.5, 1e-9]);
    }
}
