//! The `.fclt` binary table file: a fixed, documented little-endian layout, so that the
//! runtime (which has no serde) and firmware tools can read it without a parser library.
//!
//! | offset | size | content |
//! |---|---|---|
//! | 0 | 4 | magic `FCLT` (`46 43 4C 54`) |
//! | 4 | 4 | version, `u32` = 1 |
//! | 8 | 4 | `n`, number of inputs (`u32`, 1 to [`MAX_INPUTS`]) |
//! | 12 | 4 | `m`, number of outputs (`u32`, at least 1) |
//! | 16 | … | `n` axes, each: name, then `u32` point count `k >= 2`, then `k` `f64` breakpoints (finite, strictly increasing) |
//! | … | … | `m` output names |
//! | … | 8 × nodes × `m` | the values, `f64`, in the [table layout](super) (row-major nodes, input 0 slowest, outputs adjacent) |
//!
//! A name is a `u32` byte length (at most [`MAX_NAME`]) followed by that many bytes of UTF-8. All
//! integers and floats are little-endian; `f64` is IEEE 754 binary64. The file ends right
//! after the last value: trailing bytes are an error. Axes whose breakpoints are exactly
//! `min + (max - min) i / (k - 1)` (last point exactly `max`) are recognised as uniform on
//! load, which is how [`Axis::uniform`] writes them.

use super::{Axis, MAX_INPUTS, MAX_NAME, Table, TableError};

/// The first four bytes of every `.fclt` file.
pub const MAGIC: [u8; 4] = *b"FCLT";
/// The layout version this runtime writes and reads.
pub const VERSION: u32 = 1;

impl Table {
    /// The table as `.fclt` bytes (see [`format`](self)).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.byte_len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(self.axes.len() as u32).to_le_bytes());
        out.extend_from_slice(&(self.output_names.len() as u32).to_le_bytes());
        for (name, axis) in self.input_names.iter().zip(&self.axes) {
            put_name(&mut out, name);
            out.extend_from_slice(&(axis.points().len() as u32).to_le_bytes());
            for p in axis.points() {
                out.extend_from_slice(&p.to_le_bytes());
            }
        }
        for name in &self.output_names {
            put_name(&mut out, name);
        }
        for v in &self.values {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out
    }

    /// Size of [`Table::to_bytes`] in bytes, without building it.
    pub fn byte_len(&self) -> usize {
        let names: usize = self
            .input_names
            .iter()
            .chain(&self.output_names)
            .map(|n| 4 + n.len())
            .sum();
        let axes: usize = self.axes.iter().map(|a| 4 + 8 * a.points().len()).sum();
        16 + names + axes + 8 * self.values.len()
    }

    /// Reads a `.fclt` file.
    ///
    /// # Errors
    /// [`TableError::Format`] with the byte offset for a wrong magic or version, a
    /// truncated file, trailing bytes, bad counts or names; [`TableError::Axis`] or
    /// [`TableError::Shape`] for breakpoints or sizes that [`Table::new`] rejects.
    /// Never panics, whatever the bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<Table, TableError> {
        let mut r = Reader { bytes, at: 0 };
        let magic = r.take(4, "the magic bytes FCLT")?;
        if magic != MAGIC {
            return Err(r.error(
                0,
                format!("expected the magic bytes FCLT, got {magic:02X?}"),
            ));
        }
        let version = r.u32("the version")?;
        if version != VERSION {
            return Err(r.error(
                4,
                format!("unsupported version {version} (this runtime reads {VERSION})"),
            ));
        }
        let n = r.u32("the number of inputs")? as usize;
        if n == 0 || n > MAX_INPUTS {
            return Err(r.error(
                8,
                format!("number of inputs must be 1 to {MAX_INPUTS}, got {n}"),
            ));
        }
        let m = r.u32("the number of outputs")? as usize;
        if m == 0 {
            return Err(r.error(12, "a table needs at least one output".into()));
        }
        let mut input_names = Vec::with_capacity(n);
        let mut axes = Vec::with_capacity(n);
        for k in 0..n {
            input_names.push(r.name(&format!("the name of input {k}"))?);
            let at = r.at;
            let count = r.u32(&format!("the point count of input {k}"))? as usize;
            if count < 2 {
                return Err(r.error(
                    at,
                    format!("input {k} needs at least 2 points, got {count}"),
                ));
            }
            if count > r.remaining() / 8 {
                return Err(r.error(
                    at,
                    format!("input {k} claims {count} points, more than the file holds"),
                ));
            }
            let mut points = Vec::with_capacity(count);
            for _ in 0..count {
                points.push(r.f64("a breakpoint")?);
            }
            axes.push(Axis::new(points).map_err(|e| match e {
                TableError::Axis(m) => r.error(at, format!("input {k}: {m}")),
                other => other,
            })?);
        }
        let output_names = (0..m)
            .map(|o| r.name(&format!("the name of output {o}")))
            .collect::<Result<Vec<_>, _>>()?;
        let count = axes
            .iter()
            .try_fold(m, |c, a| c.checked_mul(a.points().len()))
            .filter(|c| c.checked_mul(8) == Some(r.remaining()))
            .ok_or_else(|| {
                r.error(
                    r.at,
                    format!(
                        "expected the values (8 bytes × nodes × {m} outputs) to fill the rest of the file, {} bytes remain",
                        r.remaining()
                    ),
                )
            })?;
        let mut values = Vec::with_capacity(count);
        for _ in 0..count {
            values.push(r.f64("a value")?);
        }
        Table::new(input_names, output_names, axes, values)
    }
}

fn put_name(out: &mut Vec<u8>, name: &str) {
    out.extend_from_slice(&(name.len() as u32).to_le_bytes());
    out.extend_from_slice(name.as_bytes());
}

/// A cursor over the file that turns running out of bytes into an error.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn error(&self, offset: usize, message: String) -> TableError {
        TableError::Format { offset, message }
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }

    fn take(&mut self, len: usize, what: &str) -> Result<&'a [u8], TableError> {
        match self.bytes.get(self.at..self.at.saturating_add(len)) {
            Some(s) if s.len() == len => {
                self.at += len;
                Ok(s)
            }
            _ => Err(self.error(
                self.at,
                format!(
                    "file ends early: expected {what} ({len} bytes), {} remain",
                    self.remaining()
                ),
            )),
        }
    }

    fn u32(&mut self, what: &str) -> Result<u32, TableError> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn f64(&mut self, what: &str) -> Result<f64, TableError> {
        let b = self.take(8, what)?;
        let mut a = [0; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    fn name(&mut self, what: &str) -> Result<String, TableError> {
        let at = self.at;
        let len = self.u32(what)? as usize;
        if len > MAX_NAME {
            return Err(self.error(
                at,
                format!("{what} is {len} bytes long, more than {MAX_NAME}"),
            ));
        }
        let bytes = self.take(len, what)?;
        String::from_utf8(bytes.to_vec())
            .map_err(|_| self.error(at + 4, format!("{what} is not UTF-8")))
    }
}
