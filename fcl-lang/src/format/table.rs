//! Rule-table layout: row labels in one column, every cell column as wide as its widest
//! entry, so that a table reads as the matrix it is.

use crate::ast::RuleTable;

/// The text of every header and row cell, with the column widths.
pub(crate) struct Layout {
    /// Width of the row-label column, `:` included.
    label_width: usize,
    /// Width of each cell column.
    widths: Vec<usize>,
    header: Vec<String>,
    rows: Vec<(String, Vec<String>)>,
}

impl Layout {
    /// Measures a table.
    pub(crate) fn new(t: &RuleTable) -> Self {
        let header: Vec<String> = t.columns.iter().map(|c| c.name.clone()).collect();
        let rows: Vec<(String, Vec<String>)> = t
            .rows
            .iter()
            .map(|r| {
                let cells = r
                    .cells
                    .iter()
                    .map(|c| {
                        if c.terms.iter().all(Option::is_none) {
                            return "-".to_string();
                        }
                        let parts: Vec<&str> = c
                            .terms
                            .iter()
                            .map(|t| t.as_ref().map_or("-", |i| i.name.as_str()))
                            .collect();
                        parts.join("/")
                    })
                    .collect();
                (format!("{}:", r.term.name), cells)
            })
            .collect();
        let ncols = rows
            .iter()
            .map(|(_, c)| c.len())
            .chain([header.len()])
            .max()
            .unwrap_or(0);
        let mut widths = vec![0; ncols];
        for (j, h) in header.iter().enumerate() {
            widths[j] = widths[j].max(h.len());
        }
        for (_, cells) in &rows {
            for (j, c) in cells.iter().enumerate() {
                widths[j] = widths[j].max(c.len());
            }
        }
        let label_width = rows.iter().map(|(l, _)| l.len()).max().unwrap_or(0);
        Layout {
            label_width,
            widths,
            header,
            rows,
        }
    }

    /// The column-header line.
    pub(crate) fn header(&self) -> String {
        let mut out = " ".repeat(self.label_width);
        self.cells_into(&self.header, &mut out);
        out
    }

    /// Row `i`, with its terminating `;`.
    pub(crate) fn row(&self, i: usize) -> String {
        let (label, cells) = &self.rows[i];
        let mut out = format!("{label:<w$}", w = self.label_width);
        self.cells_into(cells, &mut out);
        out.push(';');
        out
    }

    fn cells_into(&self, cells: &[String], out: &mut String) {
        for (j, c) in cells.iter().enumerate() {
            out.push(' ');
            if j + 1 == cells.len() {
                out.push_str(c);
            } else {
                out.push_str(&format!("{c:<w$}", w = self.widths[j]));
            }
        }
    }
}
