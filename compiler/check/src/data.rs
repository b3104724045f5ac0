//! Input/output tables: reading and writing `.fld` (fuzzylite data) and `.csv` text.
//!
//! `fcl eval --data` reads a table of inputs and writes one of inputs and outputs; the
//! conformance tests read fuzzylite's `.fld` datasets and jFuzzyLogic's tab-separated
//! tables. All of that is the same shape (a header of names, then rows of numbers), so one
//! [`Table`] type serves them. The functions here work on strings only; the caller does
//! the file I/O.
//!
//! Numbers: `nan`, `inf` and `-inf` (any case, also `+inf`, `infinity`) are read as the
//! IEEE values; anything else that is not a Rust float literal is an error naming the line
//! and column. Written values use fuzzylite's spelling: 9 decimals, `nan`, `inf`, `-inf`.

use std::fmt;

/// A text format for tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// fuzzylite's FLD: whitespace-separated (fuzzylite writes single spaces; tabs, as in
    /// jFuzzyLogic's tables, are accepted too).
    Fld,
    /// Comma-separated values with a header row.
    Csv,
}

impl TableFormat {
    /// The format a file name's extension implies (`.fld`, `.csv`, or `.txt` read as
    /// whitespace-separated), ignoring case; `None` for anything else.
    pub fn from_extension(ext: &str) -> Option<TableFormat> {
        match ext.to_ascii_lowercase().as_str() {
            "fld" | "txt" => Some(TableFormat::Fld),
            "csv" => Some(TableFormat::Csv),
            _ => None,
        }
    }
}

/// A header of column names and rows of numbers, every row as wide as the header.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names in order.
    pub header: Vec<String>,
    /// Data rows in order; `rows[i].len() == header.len()`.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// The index of the column called `name`, compared exactly (names are case-sensitive).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// Why a table could not be read: what and where (1-based line; column 0 when the whole
/// line is at fault).
#[derive(Clone, Debug, PartialEq)]
pub struct DataError {
    /// 1-based line number in the text.
    pub line: usize,
    /// 1-based field number on that line, or 0 when the problem is the whole line.
    pub field: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for DataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field == 0 {
            write!(f, "line {}: {}", self.line, self.message)
        } else {
            write!(
                f,
                "line {}, field {}: {}",
                self.line, self.field, self.message
            )
        }
    }
}

impl std::error::Error for DataError {}

/// Parses one number as the tables write them: a float literal, `nan`, `inf`, `-inf`.
pub fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim();
    match t.to_ascii_lowercase().as_str() {
        "nan" | "+nan" | "-nan" => return Some(f64::NAN),
        "inf" | "+inf" | "infinity" | "+infinity" => return Some(f64::INFINITY),
        "-inf" | "-infinity" => return Some(f64::NEG_INFINITY),
        _ => {}
    }
    // Rust's parser also accepts "nan"/"inf" spellings handled above, and nothing looser.
    t.parse::<f64>().ok()
}

/// Formats one value as fuzzylite's FLD does: 9 decimals, `nan`, `inf`, `-inf`.
pub fn format_fld_number(value: f64) -> String {
    if value.is_nan() {
        "nan".to_string()
    } else if value == f64::INFINITY {
        "inf".to_string()
    } else if value == f64::NEG_INFINITY {
        "-inf".to_string()
    } else {
        let s = format!("{value:.9}");
        // fuzzylite never writes a negative zero ("-0.000000000").
        if s.bytes().all(|b| matches!(b, b'-' | b'0' | b'.')) {
            s.trim_start_matches('-').to_string()
        } else {
            s
        }
    }
}

/// `text` without a leading UTF-8 byte-order mark, which spreadsheet programs write and
/// which would otherwise stick to the first column's name (or make a first numeric row
/// look like a header).
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{FEFF}').unwrap_or(text)
}

/// Reads a table in `format`. A leading byte-order mark and blank lines are skipped; the
/// first non-blank line is the header, whose names must be distinct; a row with a
/// different number of fields than the header is an error.
pub fn parse_table(text: &str, format: TableFormat) -> Result<Table, DataError> {
    let mut header: Option<Vec<String>> = None;
    let mut rows = Vec::new();
    for (index, line) in strip_bom(text).lines().enumerate() {
        let line_no = index + 1;
        let line = line.trim_end_matches('\r');
        if line.trim().is_empty() {
            continue;
        }
        let fields = split_fields(line, format);
        match &header {
            None => {
                if let Some(pos) = fields.iter().position(|f| f.is_empty()) {
                    return Err(DataError {
                        line: line_no,
                        field: pos + 1,
                        message: "empty column name in the header".to_string(),
                    });
                }
                if let Some(e) = duplicate_column(&fields, line_no) {
                    return Err(e);
                }
                header = Some(fields.into_iter().map(str::to_string).collect());
            }
            Some(names) => {
                if fields.len() != names.len() {
                    return Err(DataError {
                        line: line_no,
                        field: 0,
                        message: format!(
                            "{} fields, but the header has {} columns",
                            fields.len(),
                            names.len()
                        ),
                    });
                }
                let mut row = Vec::with_capacity(fields.len());
                for (i, field) in fields.iter().enumerate() {
                    let value = parse_number(field).ok_or_else(|| DataError {
                        line: line_no,
                        field: i + 1,
                        message: format!("`{field}` is not a number (nor nan, inf, -inf)"),
                    })?;
                    row.push(value);
                }
                rows.push(row);
            }
        }
    }
    let header = header.ok_or(DataError {
        line: 1,
        field: 0,
        message: "the table is empty: expected a header of column names".to_string(),
    })?;
    Ok(Table { header, rows })
}

/// The error for the first header name that repeats an earlier one: a lookup by name
/// would silently use only the first of the two columns.
fn duplicate_column(names: &[&str], line: usize) -> Option<DataError> {
    names.iter().enumerate().find_map(|(i, name)| {
        let first = names[..i].iter().position(|n| n == name)?;
        Some(DataError {
            line,
            field: i + 1,
            message: format!(
                "column `{name}` appears twice in the header (columns {} and {})",
                first + 1,
                i + 1
            ),
        })
    })
}

fn split_fields(line: &str, format: TableFormat) -> Vec<&str> {
    match format {
        TableFormat::Fld => line.split_whitespace().collect(),
        TableFormat::Csv => line.split(',').map(str::trim).collect(),
    }
}

/// Writes `table` in `format`, one row per line, with a trailing newline. FLD separates
/// fields with one space, CSV with a comma; both write numbers as [`format_fld_number`].
pub fn write_table(table: &Table, format: TableFormat) -> String {
    let sep = match format {
        TableFormat::Fld => " ",
        TableFormat::Csv => ",",
    };
    let mut out = table.header.join(sep);
    out.push('\n');
    for row in &table.rows {
        let mut first = true;
        for &value in row {
            if !first {
                out.push_str(sep);
            }
            first = false;
            out.push_str(&format_fld_number(value));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_fld_with_nan_and_inf() {
        let t = parse_table(
            "X Y Z\n0.000000000 nan inf\n\n1.5\t-inf 2\n",
            TableFormat::Fld,
        )
        .unwrap();
        assert_eq!(t.header, ["X", "Y", "Z"]);
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.rows[0][0], 0.0);
        assert!(t.rows[0][1].is_nan());
        assert_eq!(t.rows[0][2], f64::INFINITY);
        assert_eq!(t.rows[1], [1.5, f64::NEG_INFINITY, 2.0]);
        assert_eq!(t.column("Z"), Some(2));
        assert_eq!(t.column("z"), None);
    }

    #[test]
    fn reads_csv() {
        let t = parse_table("a, b\r\n1,2\r\n", TableFormat::Csv).unwrap();
        assert_eq!(t.header, ["a", "b"]);
        assert_eq!(t.rows, [[1.0, 2.0]]);
    }

    #[test]
    fn reports_bad_rows_with_position() {
        let e = parse_table("a b\n1 2\n3\n", TableFormat::Fld).unwrap_err();
        assert_eq!((e.line, e.field), (3, 0));
        let e = parse_table("a b\n1 x2\n", TableFormat::Fld).unwrap_err();
        assert_eq!((e.line, e.field), (2, 2));
        assert_eq!(
            e.to_string(),
            "line 2, field 2: `x2` is not a number (nor nan, inf, -inf)"
        );
        assert!(parse_table("\n\n", TableFormat::Csv).is_err());
        assert!(parse_table("a,,b\n", TableFormat::Csv).is_err());
    }

    #[test]
    fn a_byte_order_mark_is_not_part_of_the_first_column() {
        let t = parse_table("\u{FEFF}speed,error\n1,2\n", TableFormat::Csv).unwrap();
        assert_eq!(t.column("speed"), Some(0));
        let t = parse_table("\u{FEFF}X Y\n1 2\n", TableFormat::Fld).unwrap();
        assert_eq!(t.header, ["X", "Y"]);
    }

    #[test]
    fn a_repeated_column_name_is_an_error() {
        let e = parse_table("a b a\n1 2 3\n", TableFormat::Fld).unwrap_err();
        assert_eq!((e.line, e.field), (1, 3));
        assert_eq!(
            e.to_string(),
            "line 1, field 3: column `a` appears twice in the header (columns 1 and 3)"
        );
    }

    #[test]
    fn writes_fuzzylite_spelling() {
        assert_eq!(format_fld_number(0.0009775171065), "0.000977517");
        assert_eq!(format_fld_number(-1e-12), "0.000000000");
        assert_eq!(format_fld_number(-0.5), "-0.500000000");
        assert_eq!(format_fld_number(f64::NAN), "nan");
        assert_eq!(format_fld_number(f64::NEG_INFINITY), "-inf");
        let t = Table {
            header: vec!["a".into(), "b".into()],
            rows: vec![vec![1.0, f64::NAN]],
        };
        assert_eq!(write_table(&t, TableFormat::Fld), "a b\n1.000000000 nan\n");
        assert_eq!(write_table(&t, TableFormat::Csv), "a,b\n1.000000000,nan\n");
        let back = parse_table(&write_table(&t, TableFormat::Csv), TableFormat::Csv).unwrap();
        assert_eq!(back.header, t.header);
        assert_eq!(back.rows[0][0], 1.0);
        assert!(back.rows[0][1].is_nan());
    }
}
