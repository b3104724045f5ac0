//! The source text a diagnostic shows, with over-long lines cut around the caret.
//!
//! A minified or generated file can hold a line of 200 KB; printing it whole under a
//! diagnostic buries the caret. Lines longer than [`MAX_LINE`] bytes are shown as a window
//! around the spans on them, with `…` where text was left out. The header's
//! `file:line:col` still names the position in the real file.

use std::ops::Range;

use codespan_reporting::files::{Error, Files, Location};

/// Lines longer than this many bytes are cut.
pub const MAX_LINE: usize = 240;
/// Bytes kept before the first and after the last span position on a cut line.
const CONTEXT: usize = 80;
/// Marks where a cut line's text was left out.
const ELLIPSIS: &str = "…";

/// One line of the source as shown.
struct Line {
    /// Its bytes in the source, without the newline.
    source: Range<usize>,
    /// Where it starts in the shown text.
    shown_start: usize,
    /// For a cut line: the part of the source kept, and the length of the `…` before it.
    window: Option<(Range<usize>, usize)>,
}

/// The shown text of one file, and the way between its offsets and the source's.
pub struct Excerpt<'a> {
    name: &'a str,
    source: &'a str,
    shown: String,
    lines: Vec<Line>,
}

impl<'a> Excerpt<'a> {
    /// The text to show for `source`, keeping every position in `points` (span ends of
    /// the diagnostics to render) visible.
    pub fn new(name: &'a str, source: &'a str, points: &[usize]) -> Self {
        let mut shown = String::with_capacity(source.len().min(1 << 16));
        let mut lines = Vec::new();
        let mut start = 0;
        loop {
            let end = source[start..]
                .find('\n')
                .map_or(source.len(), |p| start + p);
            let shown_start = shown.len();
            let window = (end - start > MAX_LINE).then(|| window(source, start..end, points));
            match &window {
                Some(w) => {
                    let before = if w.start > start { ELLIPSIS } else { "" };
                    shown.push_str(before);
                    shown.push_str(&source[w.clone()]);
                    if w.end < end {
                        shown.push_str(ELLIPSIS);
                    }
                }
                None => shown.push_str(&source[start..end]),
            }
            let prefix = window
                .as_ref()
                .map_or(0, |w| if w.start > start { ELLIPSIS.len() } else { 0 });
            lines.push(Line {
                source: start..end,
                shown_start,
                window: window.map(|w| (w, prefix)),
            });
            if end == source.len() {
                break;
            }
            shown.push('\n');
            start = end + 1;
        }
        Excerpt {
            name,
            source,
            shown,
            lines,
        }
    }

    /// The shown offset of source offset `at`; positions in a cut-away part go to the `…`.
    pub fn shown_offset(&self, at: usize) -> usize {
        let index = self.lines.partition_point(|l| l.source.end < at);
        let line = &self.lines[index.min(self.lines.len() - 1)];
        match &line.window {
            None => line.shown_start + at.saturating_sub(line.source.start).min(line.source.len()),
            Some((w, _)) if at < w.start => line.shown_start,
            Some((w, prefix)) => line.shown_start + prefix + (at.min(w.end) - w.start),
        }
    }

    /// The source offset of shown offset `at`.
    fn source_offset(&self, at: usize) -> usize {
        let line = &self.lines[self.lines.partition_point(|l| l.shown_start <= at).max(1) - 1];
        let into = at - line.shown_start;
        match &line.window {
            None => line.source.start + into.min(line.source.len()),
            Some((w, prefix)) => (w.start + into.saturating_sub(*prefix)).min(w.end),
        }
    }

    fn shown_end(&self, line: &Line) -> usize {
        let len = match &line.window {
            None => line.source.len(),
            Some((w, prefix)) => {
                let after = if w.end < line.source.end {
                    ELLIPSIS.len()
                } else {
                    0
                };
                prefix + w.len() + after
            }
        };
        line.shown_start + len
    }
}

/// The part of the line `line` to keep: from [`CONTEXT`] bytes before its first point
/// to [`CONTEXT`] after its last (the line's start when no point is on it), on character
/// boundaries.
fn window(source: &str, line: Range<usize>, points: &[usize]) -> Range<usize> {
    let on_line = points
        .iter()
        .copied()
        .filter(|p| line.contains(p) || *p == line.end);
    let (first, last) = on_line.fold(
        (None, None),
        |(lo, hi): (Option<usize>, Option<usize>), p| {
            (
                Some(lo.map_or(p, |l| l.min(p))),
                Some(hi.map_or(p, |h| h.max(p))),
            )
        },
    );
    let first = first.unwrap_or(line.start);
    let last = last.unwrap_or(line.start);
    let mut start = first.saturating_sub(CONTEXT).max(line.start);
    let mut end = (last + CONTEXT).min(line.end);
    while !source.is_char_boundary(start) {
        start -= 1;
    }
    while !source.is_char_boundary(end) {
        end += 1;
    }
    start..end
}

impl<'a> Files<'a> for Excerpt<'a> {
    type FileId = ();
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, (): ()) -> Result<&'a str, Error> {
        Ok(self.name)
    }

    fn source(&'a self, (): ()) -> Result<&'a str, Error> {
        Ok(&self.shown)
    }

    fn line_index(&'a self, (): (), byte_index: usize) -> Result<usize, Error> {
        Ok(self
            .lines
            .partition_point(|l| l.shown_start <= byte_index)
            .max(1)
            - 1)
    }

    fn line_range(&'a self, (): (), line_index: usize) -> Result<Range<usize>, Error> {
        let line = self.lines.get(line_index).ok_or(Error::LineTooLarge {
            given: line_index,
            max: self.lines.len() - 1,
        })?;
        // codespan-reporting's line ranges include the newline.
        let end = self.shown_end(line);
        Ok(line.shown_start..(end + 1).min(self.shown.len()))
    }

    /// The position in the real file, not in the shown text.
    fn location(&'a self, (): (), byte_index: usize) -> Result<Location, Error> {
        let at = self.source_offset(byte_index);
        let line = self.lines.partition_point(|l| l.source.start <= at).max(1) - 1;
        let start = self.lines[line].source.start;
        Ok(Location {
            line_number: line + 1,
            column_number: self.source[start..at].chars().count() + 1,
        })
    }
}
