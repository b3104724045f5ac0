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
        let mut zero = |_: &dyn Fn() -> String, span: &mut Span, _: Span| *span = Span::default();
        f.items.visit(Span::default(), &mut zero);
        f
    }

    /// Every place where a node's span is not inside its parent's, or is reversed, as a
    /// readable line; empty for trees built by the parser.
    pub fn span_violations(&self) -> Vec<String> {
        let mut out = Vec::new();
        let mut check = |what: &dyn Fn() -> String, span: &mut Span, parent: Span| {
            if span.start > span.end || span.start < parent.start || span.end > parent.end {
                out.push(format!(
                    "{} at {span:?} is not inside its parent at {parent:?}",
                    what()
                ));
            }
        };
        // The visit takes the tree mutably (one walk serves both erasing and checking);
        // checking leaves the spans as they are, on a copy.
        let mut copy = self.clone();
        let whole = Span::new(0, usize::MAX);
        copy.items.visit(whole, &mut check);
        for c in &mut copy.comments {
            check(&|| "comment".into(), &mut c.span, whole);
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

impl Value {
    /// Where the value was written: for an expression its own span, else the span of the
    /// whole range, list, tagged value, call, alternatives or string.
    pub fn span(&self) -> Span {
        match self {
            Value::Expr(e) => e.span(),
            Value::Range { span, .. }
            | Value::List { span, .. }
            | Value::Tagged { span, .. }
            | Value::Call { span, .. }
            | Value::Alternatives { span, .. }
            | Value::Str { span, .. } => *span,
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

/// What a walk does with each span: called with the node's name (made only when needed),
/// its span and its parent's span, before the node's children are visited.
type SpanVisitor<'a> = dyn FnMut(&dyn Fn() -> String, &mut Span, Span) + 'a;

/// Hands `span` to the visitor as the span of node `what` under `parent`, and returns the
/// span as it was, the parent of the node's children.
fn node(f: &mut SpanVisitor, what: &'static str, span: &mut Span, parent: Span) -> Span {
    let own = *span;
    f(&|| what.to_string(), span, parent);
    own
}

/// A node whose spans can be walked: every span in it, each with its parent's, children
/// after their parent. One walk serves [`File::without_spans`] and [`File::span_violations`],
/// so the two cannot disagree about which spans a node has.
trait Spanned {
    /// Visits every span in the node; `parent` is the span of the node that holds it.
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor);
}

impl<T: Spanned> Spanned for Vec<T> {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        self.iter_mut().for_each(|x| x.visit(parent, f));
    }
}

impl<T: Spanned> Spanned for Option<T> {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        if let Some(x) = self {
            x.visit(parent, f);
        }
    }
}

impl<T: Spanned> Spanned for Box<T> {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        (**self).visit(parent, f);
    }
}

impl Spanned for Ident {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        let name = &self.name;
        f(&|| format!("name `{name}`"), &mut self.span, parent);
    }
}

/// `Spanned` for a struct with a `span` field: the node named `$what`, whose listed
/// fields are its children.
macro_rules! spanned_struct {
    ($($ty:ty: $what:literal => $($field:ident),*;)*) => {$(
        impl Spanned for $ty {
            fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
                let _own = node(f, $what, &mut self.span, parent);
                $(self.$field.visit(_own, f);)*
            }
        }
    )*};
}

spanned_struct! {
    FunctionBlock: "FUNCTION_BLOCK" => name, members;
    VarSection: "FUZZIFY/DEFUZZIFY" => var, items;
    Term: "TERM" => name, shape;
    Point: "point" => x, y;
    Setting: "setting" => key, value;
    Path: "path" => segments;
    RuleBlock: "RULEBLOCK" => name, items;
    Rule: "RULE" => label, condition, conclusions, weight;
    Conclusion: "conclusion" => var, hedges, term, weight;
    RuleTable: "RULETABLE" => outputs, row_var, col_var, columns, rows, weight;
    RuleTableRow: "table row" => term, cells;
    RuleTableCell: "table cell" => terms;
    DataBlock: "data block" => kind, name, items;
}

impl Spanned for Item {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            Item::Import(i) => {
                let own = node(f, "IMPORT", &mut i.span, parent);
                node(f, "IMPORT path", &mut i.path_span, own);
            }
            Item::FunctionBlock(fb) => fb.visit(parent, f),
            Item::Data(d) => d.visit(parent, f),
        }
    }
}

impl Spanned for FbMember {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            FbMember::Vars(v) => {
                let own = node(f, "VAR block", &mut v.span, parent);
                v.decls.visit(own, f);
            }
            FbMember::Fuzzify(s) | FbMember::Defuzzify(s) => s.visit(parent, f),
            FbMember::RuleBlock(rb) => rb.visit(parent, f),
            FbMember::Options(o) => {
                let own = node(f, "OPTION block", &mut o.span, parent);
                o.settings.visit(own, f);
            }
        }
    }
}

impl Spanned for VarDecl {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        let own = node(f, "declaration", &mut self.span, parent);
        self.name.visit(own, f);
        self.ty.visit(own, f);
        if let Some((lo, hi)) = &mut self.range {
            lo.visit(own, f);
            hi.visit(own, f);
        }
    }
}

impl Spanned for VarItem {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            VarItem::Term(t) => t.visit(parent, f),
            VarItem::Setting(s) => s.visit(parent, f),
        }
    }
}

impl Spanned for Shape {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            Shape::Points(p) | Shape::Singletons(p) => p.visit(parent, f),
            Shape::Singleton(e) | Shape::Function(e) => e.visit(parent, f),
            Shape::Named { kind, args } => {
                kind.visit(parent, f);
                args.visit(parent, f);
            }
        }
    }
}

impl Spanned for Value {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            Value::Expr(e) => e.visit(parent, f),
            Value::Range { lo, hi, span } => {
                let own = node(f, "range", span, parent);
                lo.visit(own, f);
                hi.visit(own, f);
            }
            Value::List { items, span } | Value::Alternatives { items, span } => {
                let own = node(f, "list", span, parent);
                items.visit(own, f);
            }
            Value::Tagged { tag, value, span } => {
                let own = node(f, "tagged value", span, parent);
                tag.visit(own, f);
                value.visit(own, f);
            }
            Value::Call { name, args, span } => {
                let own = node(f, "call", span, parent);
                name.visit(own, f);
                args.visit(own, f);
            }
            Value::Str { span, .. } => {
                node(f, "string", span, parent);
            }
        }
    }
}

impl Spanned for Expr {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            Expr::Number { unit, span, .. } => {
                let own = node(f, "number", span, parent);
                if let Some(u) = unit {
                    node(f, "unit", &mut u.span, own);
                }
            }
            Expr::Path(p) => p.visit(parent, f),
            Expr::Unary { expr, span, .. } => {
                let own = node(f, "unary expression", span, parent);
                expr.visit(own, f);
            }
            Expr::Binary { lhs, rhs, span, .. } => {
                let own = node(f, "binary expression", span, parent);
                lhs.visit(own, f);
                rhs.visit(own, f);
            }
            Expr::Call { name, args, span } => {
                let own = node(f, "call", span, parent);
                name.visit(own, f);
                args.visit(own, f);
            }
        }
    }
}

impl Spanned for RuleBlockItem {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            RuleBlockItem::Setting(s) => s.visit(parent, f),
            RuleBlockItem::Rule(r) => r.visit(parent, f),
            RuleBlockItem::RuleTable(t) => t.visit(parent, f),
        }
    }
}

impl Spanned for Condition {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            Condition::Is {
                var,
                hedges,
                term,
                span,
                ..
            } => {
                let own = node(f, "IS clause", span, parent);
                var.visit(own, f);
                hedges.visit(own, f);
                term.visit(own, f);
            }
            Condition::And(a, b, span) | Condition::Or(a, b, span) => {
                let own = node(f, "AND/OR condition", span, parent);
                a.visit(own, f);
                b.visit(own, f);
            }
            Condition::Not(a, span) => {
                let own = node(f, "NOT condition", span, parent);
                a.visit(own, f);
            }
        }
    }
}

impl Spanned for DataItem {
    fn visit(&mut self, parent: Span, f: &mut SpanVisitor) {
        match self {
            DataItem::Setting(s) => s.visit(parent, f),
            DataItem::Statement(st) => {
                let own = node(f, "statement", &mut st.span, parent);
                st.keyword.visit(own, f);
                st.args.visit(own, f);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::ast::{FbMember, Item, Span, VarItem};

    const SOURCE: &str = "FUNCTION_BLOCK t\nVAR_INPUT x : REAL; END_VAR\nFUZZIFY x\n  TERM low := (0, 1) (1, 0);\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n";

    /// The first term of the first FUZZIFY block, to move its span.
    fn first_term(file: &mut crate::ast::File) -> &mut crate::ast::Term {
        let Item::FunctionBlock(fb) = &mut file.items[0] else {
            panic!("a function block");
        };
        fb.members
            .iter_mut()
            .find_map(|m| match m {
                FbMember::Fuzzify(v) => v.items.iter_mut().find_map(|i| match i {
                    VarItem::Term(t) => Some(t),
                    VarItem::Setting(_) => None,
                }),
                _ => None,
            })
            .expect("a term")
    }

    #[test]
    fn a_parsed_tree_has_no_violation_and_a_moved_span_is_reported_by_name() {
        let mut file = crate::parse(SOURCE).expect("parses");
        assert_eq!(file.span_violations(), Vec::<String>::new());
        let term = first_term(&mut file);
        term.name.span = Span::new(term.span.end, term.span.end + 3);
        let violations = file.span_violations();
        assert_eq!(violations.len(), 1, "{violations:?}");
        assert!(
            violations[0].starts_with("name `low` at "),
            "{violations:?}"
        );
    }

    #[test]
    fn without_spans_zeroes_every_span_and_keeps_the_program() {
        let file = crate::parse(SOURCE).expect("parses");
        let bare = file.without_spans();
        let moved = crate::parse(&SOURCE.replace("  TERM", "      TERM")).expect("parses");
        assert_ne!(format!("{file:?}"), format!("{moved:?}"));
        assert_eq!(format!("{bare:?}"), format!("{:?}", moved.without_spans()));
        let mut bare = bare;
        let mut seen = 0;
        let mut count = |_: &dyn Fn() -> String, span: &mut Span, _: Span| {
            assert_eq!(*span, Span::default());
            seen += 1;
        };
        super::Spanned::visit(&mut bare.items, Span::default(), &mut count);
        assert!(seen > 10, "the walk reached {seen} spans");
    }
}
