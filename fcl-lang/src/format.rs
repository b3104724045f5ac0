//! The canonical layout: `fcl fmt`.
//!
//! One item per line, two-space indentation, upper-case keywords, a blank line between
//! blocks and between the members of a function block, rule tables aligned in columns.
//! Comments are kept: each one is printed before the node that follows it, except a
//! comment on the same line after a node (or inside it), which stays at the end of that
//! node's line. The output parses back to the same tree, and formatting it again changes
//! nothing.

mod expr;
mod table;

use crate::ast::*;
use crate::diagnostic::Diagnostic;

/// Formats source text canonically, keeping its comments.
///
/// Fails only when the source does not parse; the diagnostic is the parser's.
#[allow(
    clippy::result_large_err,
    reason = "the public contract returns a plain Diagnostic"
)]
pub fn format_source(source: &str) -> Result<String, Diagnostic> {
    let file = crate::parse(source)?;
    Ok(Printer::new(&file, Some(source)).file(&file))
}

/// Formats a tree that has no source text (imported from FLL or FIS, or written by the
/// tuner). Comments in `file.comments` are placed by their spans, all before the node that
/// follows them.
pub fn format_file(file: &File) -> String {
    Printer::new(file, None).file(file)
}

/// One rule as `fcl fmt` writes it, without the `;`: `IF e IS ZE AND ec IS NM THEN dKp IS
/// PM` (a label as `RULE 1 : ...`). For showing a rule alone, as `fcl eval --explain` does
/// with the rules a RULETABLE expands into.
pub fn format_rule(r: &Rule) -> String {
    let mut text = String::new();
    if let Some(l) = &r.label {
        text.push_str(&format!("RULE {} : ", l.name));
    }
    text.push_str("IF ");
    text.push_str(&expr::condition(&r.condition));
    text.push_str(" THEN ");
    let concl: Vec<String> = r.conclusions.iter().map(expr::conclusion).collect();
    text.push_str(&concl.join(", "));
    if let Some(w) = &r.weight {
        text.push_str(" WITH ");
        text.push_str(&expr::weight(w));
    }
    text
}

const INDENT: &str = "  ";

/// Builds the output line by line, interleaving comments by their source spans.
struct Printer<'a> {
    out: String,
    depth: usize,
    comments: &'a [Comment],
    next_comment: usize,
    source: Option<&'a str>,
}

impl<'a> Printer<'a> {
    fn new(file: &'a File, source: Option<&'a str>) -> Self {
        Printer {
            out: String::new(),
            depth: 0,
            comments: &file.comments,
            next_comment: 0,
            source,
        }
    }

    fn file(mut self, file: &File) -> String {
        let mut prev_import = false;
        for (i, item) in file.items.iter().enumerate() {
            let is_import = matches!(item, Item::Import(_));
            if i > 0 && !(is_import && prev_import) {
                self.out.push('\n');
            }
            prev_import = is_import;
            match item {
                Item::Import(im) => self.line(
                    im.span.start,
                    im.span.end,
                    format!("IMPORT \"{}\";", im.path),
                ),
                Item::FunctionBlock(fb) => self.function_block(fb),
                Item::Data(d) => self.data_block(d),
            }
        }
        self.leading(usize::MAX);
        self.out
    }

    // ------------------------------------------------------------ comments and lines

    /// Prints, each on its own line, every pending comment that starts before `pos`.
    fn leading(&mut self, pos: usize) {
        while let Some(c) = self.comments.get(self.next_comment) {
            if c.span.start >= pos {
                break;
            }
            self.next_comment += 1;
            self.indent();
            self.out.push_str(&c.text);
            self.out.push('\n');
        }
    }

    /// Appends to the current line the comments inside `start..end` and those that follow
    /// `end` on the same source line with only blanks between.
    fn trailing(&mut self, end: usize) {
        let mut end = end;
        while let Some(c) = self.comments.get(self.next_comment) {
            let same_line = c.span.start < end
                || self.source.is_some_and(|src| {
                    src.get(end..c.span.start)
                        .is_some_and(|gap| gap.chars().all(|ch| ch == ' ' || ch == '\t'))
                });
            if !same_line {
                break;
            }
            self.next_comment += 1;
            self.out.push(' ');
            self.out.push_str(&c.text);
            // A later comment on the same line follows this one, not the node.
            end = end.max(c.span.end);
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.out.push_str(INDENT);
        }
    }

    /// One line for a node spanning `start..end`, with its comments around it.
    fn line(&mut self, start: usize, end: usize, text: String) {
        self.leading(start);
        self.indent();
        self.out.push_str(&text);
        self.trailing(end);
        self.out.push('\n');
    }

    /// A block's opening line, whose own text ends at `header_end`.
    fn open(&mut self, start: usize, header_end: usize, text: String) {
        self.leading(start);
        self.indent();
        self.out.push_str(&text);
        self.trailing_same_line(header_end);
        self.out.push('\n');
        self.depth += 1;
    }

    /// A block's closing line; comments still inside the block come first, indented.
    fn close(&mut self, block_end: usize, text: &str) {
        self.leading(block_end);
        self.depth -= 1;
        self.indent();
        self.out.push_str(text);
        self.trailing_same_line(block_end);
        self.out.push('\n');
    }

    /// A closing line whose block's content is at the same depth as the block itself.
    fn close_unindented(&mut self, block_end: usize, text: &str) {
        self.depth -= 1;
        self.leading(block_end);
        self.depth += 1;
        self.close(block_end, text);
    }

    /// Like [`Self::trailing`], but leaves comments before `end` for the lines that follow.
    fn trailing_same_line(&mut self, end: usize) {
        if self
            .comments
            .get(self.next_comment)
            .is_some_and(|c| c.span.start >= end)
        {
            self.trailing(end);
        }
    }

    // ------------------------------------------------------------ blocks

    fn function_block(&mut self, fb: &FunctionBlock) {
        let (header, header_end) = match &fb.name {
            Some(n) => (format!("FUNCTION_BLOCK {}", n.name), n.span.end),
            None => ("FUNCTION_BLOCK".to_string(), fb.span.start + 14),
        };
        // Members of a function block are not indented, as every FCL tool writes them.
        self.leading(fb.span.start);
        self.indent();
        self.out.push_str(&header);
        self.trailing_same_line(header_end);
        self.out.push('\n');
        for m in &fb.members {
            self.out.push('\n');
            match m {
                FbMember::Vars(v) => self.var_block(v),
                FbMember::Fuzzify(s) => self.var_section("FUZZIFY", s),
                FbMember::Defuzzify(s) => self.var_section("DEFUZZIFY", s),
                FbMember::RuleBlock(rb) => self.rule_block(rb),
                FbMember::Options(o) => self.option_block(o),
            }
        }
        if !fb.members.is_empty() {
            self.out.push('\n');
        }
        self.depth += 1;
        self.close_unindented(fb.span.end, "END_FUNCTION_BLOCK");
    }

    fn var_block(&mut self, v: &VarBlock) {
        let kw = match v.kind {
            VarKind::Input => "VAR_INPUT",
            VarKind::Output => "VAR_OUTPUT",
            VarKind::Local => "VAR",
        };
        self.open(v.span.start, v.span.start + kw.len(), kw.to_string());
        for d in &v.decls {
            let mut text = format!("{} : {};", d.name.name, d.ty.name);
            if let Some((lo, hi)) = &d.range {
                text.push_str(&format!(
                    " RANGE := ({} .. {});",
                    expr::expr(lo),
                    expr::expr(hi)
                ));
            }
            self.line(d.span.start, d.span.end, text);
        }
        self.close(v.span.end, "END_VAR");
    }

    fn var_section(&mut self, kw: &str, s: &VarSection) {
        self.open(s.span.start, s.var.span.end, format!("{kw} {}", s.var.name));
        for item in &s.items {
            match item {
                VarItem::Term(t) => self.line(
                    t.span.start,
                    t.span.end,
                    format!("TERM {} := {};", t.name.name, expr::shape(&t.shape)),
                ),
                VarItem::Setting(st) => self.setting(st),
            }
        }
        self.close(s.span.end, &format!("END_{kw}"));
    }

    fn setting(&mut self, s: &Setting) {
        let op = if s.colon { ":" } else { ":=" };
        let text = format!("{} {op} {};", expr::path(&s.key), expr::value(&s.value));
        self.line(s.span.start, s.span.end, text);
    }

    fn option_block(&mut self, o: &OptionBlock) {
        self.open(o.span.start, o.span.start + 6, "OPTION".to_string());
        for s in &o.settings {
            self.setting(s);
        }
        self.close(o.span.end, "END_OPTION");
    }

    fn rule_block(&mut self, rb: &RuleBlock) {
        let (header, header_end) = match &rb.name {
            Some(n) => (format!("RULEBLOCK {}", n.name), n.span.end),
            None => ("RULEBLOCK".to_string(), rb.span.start + 9),
        };
        self.open(rb.span.start, header_end, header);
        for item in &rb.items {
            match item {
                RuleBlockItem::Setting(s) => self.setting(s),
                RuleBlockItem::Rule(r) => self.rule(r),
                RuleBlockItem::RuleTable(t) => self.rule_table(t),
            }
        }
        self.close(rb.span.end, "END_RULEBLOCK");
    }

    fn rule(&mut self, r: &crate::ast::Rule) {
        let mut text = format_rule(r);
        text.push(';');
        self.line(r.span.start, r.span.end, text);
    }

    fn rule_table(&mut self, t: &RuleTable) {
        let outputs = match t.outputs.as_slice() {
            [one] => one.name.clone(),
            many => {
                let names: Vec<&str> = many.iter().map(|o| o.name.as_str()).collect();
                format!("({})", names.join(", "))
            }
        };
        self.open(
            t.span.start,
            t.col_var.span.end + 1,
            format!(
                "RULETABLE {outputs} ({} \\ {})",
                t.row_var.name, t.col_var.name
            ),
        );
        let layout = table::Layout::new(t);
        if let (Some(first), Some(last)) = (t.columns.first(), t.columns.last()) {
            self.line(first.span.start, last.span.end, layout.header());
        }
        for (i, row) in t.rows.iter().enumerate() {
            self.line(row.span.start, row.span.end, layout.row(i));
        }
        if let Some(w) = &t.weight {
            let start = t.rows.last().map_or(t.span.start, |r| r.span.end);
            self.line(start, w.span().end, format!("WITH {};", expr::expr(w)));
        }
        self.close(t.span.end, "END_RULETABLE");
    }

    fn data_block(&mut self, d: &DataBlock) {
        self.open(
            d.span.start,
            d.name.span.end,
            format!("{} {}", d.kind.name, d.name.name),
        );
        for item in &d.items {
            match item {
                DataItem::Setting(s) => self.setting(s),
                DataItem::Statement(st) => {
                    let mut parts: Vec<String> = Vec::new();
                    if !st.keyword.name.is_empty() {
                        parts.push(st.keyword.name.clone());
                    }
                    let mut prev_is_expr = false;
                    for arg in &st.args {
                        let mut text = expr::value(arg);
                        let is_expr = matches!(arg, Value::Expr(_));
                        let prev = parts.last().map_or("", String::as_str);
                        // `1 -5` would read as one subtraction, `1000 kg` as one quantity.
                        let joins = prev_is_expr && text.starts_with(['-', '+']);
                        if is_expr && (joins || expr::would_read_as_unit(prev, &text)) {
                            text = format!("({text})");
                        }
                        parts.push(text);
                        prev_is_expr = is_expr;
                    }
                    self.line(st.span.start, st.span.end, format!("{};", parts.join(" ")));
                }
            }
        }
        self.close(d.span.end, &format!("END_{}", d.kind.name));
    }
}
