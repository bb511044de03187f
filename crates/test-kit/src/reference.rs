//! The reference data of `tests/reference/` (see its README), read at test time: CSV files
//! with one header line.

use std::path::PathBuf;

/// The folder `tests/reference` (see its README): results of PteraSoftware, Theodorsen/Garrick,
/// NeuralFoil/XFOIL and SHARPy that the physics tests compare against.
pub fn reference_dir() -> PathBuf {
    crate::workspace_root().join("tests/reference")
}

/// A CSV file of `tests/reference/`: its column names and its rows as text.
pub struct Table {
    /// Column names of the header line.
    pub head: Vec<String>,
    /// Data rows (blank lines left out), one text per column.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Reads `tests/reference/<rel>`; panics with the file's name if it is missing.
    pub fn read(rel: &str) -> Self {
        let path = reference_dir().join(rel);
        let text =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let head = lines
            .next()
            .unwrap_or_default()
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect();
        Self { head, rows }
    }

    /// Index of column `name`; panics if there is none.
    pub fn index(&self, name: &str) -> usize {
        self.head
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.head))
    }

    /// Column `name` as numbers.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = self.index(name);
        self.rows.iter().map(|r| parse(&r[i], name)).collect()
    }

    /// Column `name` of `row` as a number.
    pub fn value(&self, row: &[String], name: &str) -> f64 {
        parse(&row[self.index(name)], name)
    }

    /// Column `name` of `row` as text.
    pub fn text<'a>(&self, row: &'a [String], name: &str) -> &'a str {
        &row[self.index(name)]
    }
}

fn parse(s: &str, column: &str) -> f64 {
    s.trim()
        .parse()
        .unwrap_or_else(|_| panic!("column {column}: '{s}' is not a number"))
}
