//! Span utilities over the whole tree: erase them (to compare programs) and check that every
//! child's span lies inside its parent's (a structural invariant the parser keeps, which
//! diagnostics rely on when they point at a node).

use crate::ast::*;

impl File {
    /// The same program with every span zeroed and the comments dropped: two trees that
    /// are the same program compare equal after this, however they were laid out.
    pub fn without_spans(&self) -> File {
        let mut f = self.clone();
        f.comments.clear();
        for item in &mut f.items {
            item.zero();
        }
        f
    }

    /// Every place where a node's span is not inside its parent's, or is reversed, as a
    /// readable line; empty for trees built by the parser.
    pub fn span_violations(&self) -> Vec<String> {
        let mut out = Vec::new();
        let whole = Span::new(0, usize::MAX);
        for item in &self.items {
            item.check(whole, &mut out);
        }
        for c in &self.comments {
            within("comment", c.span, whole, &mut out);
        }
        out
    }
}

impl Expr {
    /// Where the expression was written.
    pub fn span(&self) -> Span {
        match self {
            Expr::Number { span, .. }
            | Expr::Unary { span, .. }
            | Expr::Binary { span, .. }
            | Expr::Call { span, .. } => *span,
            Expr::Path(p) => p.span,
        }
    }
}

impl Condition {
    /// Where the condition was written.
    pub fn span(&self) -> Span {
        match self {
            Condition::Is { span, .. } => *span,
            Condition::And(_, _, s) | Condition::Or(_, _, s) | Condition::Not(_, s) => *s,
        }
    }
}

/// Records a violation unless `span` is well-formed and inside `parent`.
fn within(what: &str, span: Span, parent: Span, out: &mut Vec<String>) {
    if span.start > span.end || span.start < parent.start || span.end > parent.end {
        out.push(format!(
            "{what} at {span:?} is not inside its parent at {parent:?}"
        ));
    }
}

/// A node whose spans can be erased and checked.
trait Spanned {
    /// Zeroes every span in the node.
    fn zero(&mut self);
    /// Checks the node's spans against its parent's span.
    fn check(&self, parent: Span, out: &mut Vec<String>);
}

impl<T: Spanned> Spanned for Vec<T> {
    fn zero(&mut self) {
        self.iter_mut().for_each(Spanned::zero);
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        self.iter().for_each(|x| x.check(parent, out));
    }
}

impl<T: Spanned> Spanned for Option<T> {
    fn zero(&mut self) {
        if let Some(x) = self {
            x.zero();
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        if let Some(x) = self {
            x.check(parent, out);
        }
    }
}

impl<T: Spanned> Spanned for Box<T> {
    fn zero(&mut self) {
        (**self).zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        (**self).check(parent, out);
    }
}

impl Spanned for Ident {
    fn zero(&mut self) {
        self.span = Span::default();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within(&format!("name `{}`", self.name), self.span, parent, out);
    }
}

impl Spanned for Item {
    fn zero(&mut self) {
        match self {
            Item::Import(i) => {
                i.span = Span::default();
                i.path_span = Span::default();
            }
            Item::FunctionBlock(fb) => fb.zero(),
            Item::Data(d) => d.zero(),
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            Item::Import(i) => {
                within("IMPORT", i.span, parent, out);
                within("IMPORT path", i.path_span, i.span, out);
            }
            Item::FunctionBlock(fb) => fb.check(parent, out),
            Item::Data(d) => d.check(parent, out),
        }
    }
}

impl Spanned for FunctionBlock {
    fn zero(&mut self) {
        self.span = Span::default();
        self.name.zero();
        self.members.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("FUNCTION_BLOCK", self.span, parent, out);
        self.name.check(self.span, out);
        self.members.check(self.span, out);
    }
}

impl Spanned for FbMember {
    fn zero(&mut self) {
        match self {
            FbMember::Vars(v) => {
                v.span = Span::default();
                v.decls.zero();
            }
            FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => s.zero(),
            FbMember::RuleBlock(rb) => rb.zero(),
            FbMember::Options(o) => {
                o.span = Span::default();
                o.settings.zero();
            }
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            FbMember::Vars(v) => {
                within("VAR block", v.span, parent, out);
                v.decls.check(v.span, out);
            }
            FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => s.check(parent, out),
            FbMember::RuleBlock(rb) => rb.check(parent, out),
            FbMember::Options(o) => {
                within("OPTION block", o.span, parent, out);
                o.settings.check(o.span, out);
            }
        }
    }
}

impl Spanned for VarDecl {
    fn zero(&mut self) {
        self.span = Span::default();
        self.name.zero();
        self.ty.zero();
        if let Some((lo, hi)) = &mut self.range {
            lo.zero();
            hi.zero();
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("declaration", self.span, parent, out);
        self.name.check(self.span, out);
        self.ty.check(self.span, out);
        if let Some((lo, hi)) = &self.range {
            lo.check(self.span, out);
            hi.check(self.span, out);
        }
    }
}

impl Spanned for VarSection {
    fn zero(&mut self) {
        self.span = Span::default();
        self.var.zero();
        self.items.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("FUZZIFY/DEFUZZIFY", self.span, parent, out);
        self.var.check(self.span, out);
        self.items.check(self.span, out);
    }
}

impl Spanned for VarItem {
    fn zero(&mut self) {
        match self {
            VarItem::Term(t) => t.zero(),
            VarItem::Setting(s) => s.zero(),
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            VarItem::Term(t) => t.check(parent, out),
            VarItem::Setting(s) => s.check(parent, out),
        }
    }
}

impl Spanned for Term {
    fn zero(&mut self) {
        self.span = Span::default();
        self.name.zero();
        self.shape.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("TERM", self.span, parent, out);
        self.name.check(self.span, out);
        self.shape.check(self.span, out);
    }
}

impl Spanned for Shape {
    fn zero(&mut self) {
        match self {
            Shape::Points(p) | Shape::Singletons(p) => p.zero(),
            Shape::Singleton(e) | Shape::Function(e) => e.zero(),
            Shape::Named { kind, args } => {
                kind.zero();
                args.zero();
            }
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            Shape::Points(p) | Shape::Singletons(p) => p.check(parent, out),
            Shape::Singleton(e) | Shape::Function(e) => e.check(parent, out),
            Shape::Named { kind, args } => {
                kind.check(parent, out);
                args.check(parent, out);
            }
        }
    }
}

impl Spanned for Point {
    fn zero(&mut self) {
        self.span = Span::default();
        self.x.zero();
        self.y.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("point", self.span, parent, out);
        self.x.check(self.span, out);
        self.y.check(self.span, out);
    }
}

impl Spanned for Setting {
    fn zero(&mut self) {
        self.span = Span::default();
        self.key.zero();
        self.value.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("setting", self.span, parent, out);
        self.key.check(self.span, out);
        self.value.check(self.span, out);
    }
}

impl Spanned for Path {
    fn zero(&mut self) {
        self.span = Span::default();
        self.segments.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("path", self.span, parent, out);
        self.segments.check(self.span, out);
    }
}

impl Spanned for Value {
    fn zero(&mut self) {
        match self {
            Value::Expr(e) => e.zero(),
            Value::Range { lo, hi, span } => {
                *span = Span::default();
                lo.zero();
                hi.zero();
            }
            Value::List { items, span } | Value::Alternatives { items, span } => {
                *span = Span::default();
                items.zero();
            }
            Value::Tagged { tag, value, span } => {
                *span = Span::default();
                tag.zero();
                value.zero();
            }
            Value::Call { name, args, span } => {
                *span = Span::default();
                name.zero();
                args.zero();
            }
            Value::Str { span, .. } => *span = Span::default(),
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            Value::Expr(e) => e.check(parent, out),
            Value::Range { lo, hi, span } => {
                within("range", *span, parent, out);
                lo.check(*span, out);
                hi.check(*span, out);
            }
            Value::List { items, span } | Value::Alternatives { items, span } => {
                within("list", *span, parent, out);
                items.check(*span, out);
            }
            Value::Tagged { tag, value, span } => {
                within("tagged value", *span, parent, out);
                tag.check(*span, out);
                value.check(*span, out);
            }
            Value::Call { name, args, span } => {
                within("call", *span, parent, out);
                name.check(*span, out);
                args.check(*span, out);
            }
            Value::Str { span, .. } => within("string", *span, parent, out),
        }
    }
}

impl Spanned for Expr {
    fn zero(&mut self) {
        match self {
            Expr::Number { unit, span, .. } => {
                *span = Span::default();
                if let Some(u) = unit {
                    u.span = Span::default();
                }
            }
            Expr::Path(p) => p.zero(),
            Expr::Unary { expr, span, .. } => {
                *span = Span::default();
                expr.zero();
            }
            Expr::Binary { lhs, rhs, span, .. } => {
                *span = Span::default();
                lhs.zero();
                rhs.zero();
            }
            Expr::Call { name, args, span } => {
                *span = Span::default();
                name.zero();
                args.zero();
            }
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            Expr::Number { unit, span, .. } => {
                within("number", *span, parent, out);
                if let Some(u) = unit {
                    within("unit", u.span, *span, out);
                }
            }
            Expr::Path(p) => p.check(parent, out),
            Expr::Unary { expr, span, .. } => {
                within("unary expression", *span, parent, out);
                expr.check(*span, out);
            }
            Expr::Binary { lhs, rhs, span, .. } => {
                within("binary expression", *span, parent, out);
                lhs.check(*span, out);
                rhs.check(*span, out);
            }
            Expr::Call { name, args, span } => {
                within("call", *span, parent, out);
                name.check(*span, out);
                args.check(*span, out);
            }
        }
    }
}

impl Spanned for RuleBlock {
    fn zero(&mut self) {
        self.span = Span::default();
        self.name.zero();
        self.items.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("RULEBLOCK", self.span, parent, out);
        self.name.check(self.span, out);
        self.items.check(self.span, out);
    }
}

impl Spanned for RuleBlockItem {
    fn zero(&mut self) {
        match self {
            RuleBlockItem::Setting(s) => s.zero(),
            RuleBlockItem::Rule(r) => r.zero(),
            RuleBlockItem::RuleTable(t) => t.zero(),
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            RuleBlockItem::Setting(s) => s.check(parent, out),
            RuleBlockItem::Rule(r) => r.check(parent, out),
            RuleBlockItem::RuleTable(t) => t.check(parent, out),
        }
    }
}

impl Spanned for Rule {
    fn zero(&mut self) {
        self.span = Span::default();
        self.label.zero();
        self.condition.zero();
        self.conclusions.zero();
        self.weight.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("RULE", self.span, parent, out);
        self.label.check(self.span, out);
        self.condition.check(self.span, out);
        self.conclusions.check(self.span, out);
        self.weight.check(self.span, out);
    }
}

impl Spanned for Condition {
    fn zero(&mut self) {
        match self {
            Condition::Is {
                var,
                hedges,
                term,
                span,
                ..
            } => {
                *span = Span::default();
                var.zero();
                hedges.zero();
                term.zero();
            }
            Condition::And(a, b, span) | Condition::Or(a, b, span) => {
                *span = Span::default();
                a.zero();
                b.zero();
            }
            Condition::Not(a, span) => {
                *span = Span::default();
                a.zero();
            }
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            Condition::Is {
                var,
                hedges,
                term,
                span,
                ..
            } => {
                within("IS clause", *span, parent, out);
                var.check(*span, out);
                hedges.check(*span, out);
                term.check(*span, out);
            }
            Condition::And(a, b, span) | Condition::Or(a, b, span) => {
                within("AND/OR condition", *span, parent, out);
                a.check(*span, out);
                b.check(*span, out);
            }
            Condition::Not(a, span) => {
                within("NOT condition", *span, parent, out);
                a.check(*span, out);
            }
        }
    }
}

impl Spanned for Conclusion {
    fn zero(&mut self) {
        self.span = Span::default();
        self.var.zero();
        self.hedges.zero();
        self.term.zero();
        self.weight.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("conclusion", self.span, parent, out);
        self.var.check(self.span, out);
        self.hedges.check(self.span, out);
        self.term.check(self.span, out);
        self.weight.check(self.span, out);
    }
}

impl Spanned for RuleTable {
    fn zero(&mut self) {
        self.span = Span::default();
        self.outputs.zero();
        self.row_var.zero();
        self.col_var.zero();
        self.columns.zero();
        self.rows.zero();
        self.weight.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("RULETABLE", self.span, parent, out);
        self.outputs.check(self.span, out);
        self.row_var.check(self.span, out);
        self.col_var.check(self.span, out);
        self.columns.check(self.span, out);
        self.rows.check(self.span, out);
        self.weight.check(self.span, out);
    }
}

impl Spanned for RuleTableRow {
    fn zero(&mut self) {
        self.span = Span::default();
        self.term.zero();
        for cell in &mut self.cells {
            cell.span = Span::default();
            for t in cell.terms.iter_mut().flatten() {
                t.zero();
            }
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("table row", self.span, parent, out);
        self.term.check(self.span, out);
        for cell in &self.cells {
            within("table cell", cell.span, self.span, out);
            for t in cell.terms.iter().flatten() {
                t.check(cell.span, out);
            }
        }
    }
}

impl Spanned for DataBlock {
    fn zero(&mut self) {
        self.span = Span::default();
        self.kind.zero();
        self.name.zero();
        self.items.zero();
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        within("data block", self.span, parent, out);
        self.kind.check(self.span, out);
        self.name.check(self.span, out);
        self.items.check(self.span, out);
    }
}

impl Spanned for DataItem {
    fn zero(&mut self) {
        match self {
            DataItem::Setting(s) => s.zero(),
            DataItem::Statement(st) => {
                st.span = Span::default();
                st.keyword.zero();
                st.args.zero();
            }
        }
    }
    fn check(&self, parent: Span, out: &mut Vec<String>) {
        match self {
            DataItem::Setting(s) => s.check(parent, out),
            DataItem::Statement(st) => {
                within("statement", st.span, parent, out);
                st.keyword.check(st.span, out);
                st.args.check(st.span, out);
            }
        }
    }
}
