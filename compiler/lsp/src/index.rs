//! Every name of a file, where it is defined and where it is used: what go to definition,
//! find references, rename-free navigation and completion read.
//!
//! Names are keyed by what they name ([`Key`]), not by text, so that a term `NB` of `e`
//! and a term `NB` of `dKp` are different symbols. Block names (function blocks and data
//! blocks) share one namespace across a file and its IMPORTs, as the experiment loader
//! resolves them.

use fcl_lang::ast::{
    Condition, DataBlock, DataItem, Expr, FbMember, File, FunctionBlock, Ident, Item, RuleBlock,
    RuleBlockItem, RuleTable, Span, Value, VarItem,
};

/// What a name names.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Key {
    /// A function block or data block, by name (the empty name for an unnamed block).
    Block(String),
    /// A variable of a function block.
    Var {
        /// The function block's name.
        block: String,
        /// The variable's name.
        var: String,
    },
    /// A term of a variable.
    Term {
        /// The function block's name.
        block: String,
        /// The variable's name.
        var: String,
        /// The term's name.
        term: String,
    },
    /// An imported file, by its path as written.
    Import(String),
}

/// One written name: a definition or a use of `key` at `span`.
#[derive(Clone, Debug, PartialEq)]
pub struct Occurrence {
    /// What the name names.
    pub key: Key,
    /// Where it is written.
    pub span: Span,
    /// Whether this is the definition (a declaration, a `TERM`, a `PARTITION` entry, a
    /// block header) rather than a use.
    pub definition: bool,
}

/// The occurrences of one file, in source order.
#[derive(Clone, Debug, Default)]
pub struct Index {
    /// Every occurrence.
    pub occurrences: Vec<Occurrence>,
}

impl Index {
    /// Indexes a parsed file.
    pub fn of(file: &File) -> Index {
        let mut index = Index::default();
        for item in &file.items {
            match item {
                Item::Import(import) => {
                    index.add(Key::Import(import.path.clone()), import.span, false)
                }
                Item::FunctionBlock(block) => index.function_block(block),
                Item::Data(block) => index.data_block(block),
            }
        }
        index.occurrences.sort_by_key(|o| o.span.start);
        index
    }

    /// The innermost occurrence whose span holds byte `offset` (its end included, so that
    /// a cursor just after a name still finds it).
    pub fn at(&self, offset: usize) -> Option<&Occurrence> {
        self.occurrences
            .iter()
            .filter(|o| o.span.start <= offset && offset <= o.span.end)
            .min_by_key(|o| o.span.end - o.span.start)
    }

    /// Every occurrence of `key` in this file, definitions included.
    pub fn uses<'a>(&'a self, key: &'a Key) -> impl Iterator<Item = &'a Occurrence> {
        self.occurrences.iter().filter(move |o| &o.key == key)
    }

    fn add(&mut self, key: Key, span: Span, definition: bool) {
        self.occurrences.push(Occurrence {
            key,
            span,
            definition,
        });
    }

    fn function_block(&mut self, block: &FunctionBlock) {
        let name = block.name.as_ref().map_or("", |n| n.name.as_str());
        if let Some(ident) = &block.name {
            self.add(Key::Block(name.to_string()), ident.span, true);
        }
        let var = |v: &Ident| Key::Var {
            block: name.to_string(),
            var: v.name.clone(),
        };
        for member in &block.members {
            match member {
                FbMember::Vars(vars) => {
                    for decl in &vars.decls {
                        self.add(var(&decl.name), decl.name.span, true);
                    }
                }
                FbMember::Fuzzify(section) | FbMember::Defuzzify(section) => {
                    self.add(var(&section.var), section.var.span, false);
                    for item in &section.items {
                        self.section_item(name, &section.var.name, item);
                    }
                }
                FbMember::RuleBlock(rules) => self.rule_block(name, rules),
                FbMember::Options(_) => {}
            }
        }
    }

    fn section_item(&mut self, block: &str, var: &str, item: &VarItem) {
        let term = |t: &str| Key::Term {
            block: block.to_string(),
            var: var.to_string(),
            term: t.to_string(),
        };
        match item {
            VarItem::Term(t) => self.add(term(&t.name.name), t.name.span, true),
            VarItem::Setting(setting) => {
                let partition = setting.key.segments.len() == 1
                    && setting.key.segments[0]
                        .name
                        .eq_ignore_ascii_case("PARTITION");
                if let (true, Value::List { items, .. }) = (partition, &setting.value) {
                    for item in items {
                        if let Value::Expr(Expr::Path(path)) = item
                            && let [ident] = path.segments.as_slice()
                        {
                            self.add(term(&ident.name), ident.span, true);
                        }
                    }
                }
            }
        }
    }

    fn rule_block(&mut self, block: &str, rules: &RuleBlock) {
        for item in &rules.items {
            match item {
                RuleBlockItem::Setting(_) => {}
                RuleBlockItem::Rule(rule) => {
                    self.condition(block, &rule.condition);
                    for c in &rule.conclusions {
                        self.var_term(block, &c.var, &c.term);
                    }
                }
                RuleBlockItem::RuleTable(table) => self.rule_table(block, table),
            }
        }
    }

    fn condition(&mut self, block: &str, condition: &Condition) {
        match condition {
            Condition::Is { var, term, .. } => self.var_term(block, var, term),
            Condition::And(a, b, _) | Condition::Or(a, b, _) => {
                self.condition(block, a);
                self.condition(block, b);
            }
            Condition::Not(a, _) => self.condition(block, a),
        }
    }

    fn var_term(&mut self, block: &str, var: &Ident, term: &Ident) {
        self.var_use(block, var);
        self.term_use(block, &var.name, term);
    }

    fn var_use(&mut self, block: &str, var: &Ident) {
        let key = Key::Var {
            block: block.to_string(),
            var: var.name.clone(),
        };
        self.add(key, var.span, false);
    }

    fn term_use(&mut self, block: &str, var: &str, term: &Ident) {
        let key = Key::Term {
            block: block.to_string(),
            var: var.to_string(),
            term: term.name.clone(),
        };
        self.add(key, term.span, false);
    }

    fn rule_table(&mut self, block: &str, table: &RuleTable) {
        for output in &table.outputs {
            self.var_use(block, output);
        }
        self.var_use(block, &table.row_var);
        self.var_use(block, &table.col_var);
        for column in &table.columns {
            self.term_use(block, &table.col_var.name, column);
        }
        for row in &table.rows {
            self.term_use(block, &table.row_var.name, &row.term);
            for cell in &row.cells {
                for (output, term) in table.outputs.iter().zip(&cell.terms) {
                    if let Some(term) = term {
                        self.term_use(block, &output.name, term);
                    }
                }
            }
        }
    }

    fn data_block(&mut self, block: &DataBlock) {
        self.add(Key::Block(block.name.name.clone()), block.name.span, true);
        for item in &block.items {
            match item {
                DataItem::Setting(setting) => self.value(&setting.value),
                DataItem::Statement(statement) => statement.args.iter().for_each(|v| self.value(v)),
            }
        }
    }

    /// Names inside a data block's values that may name a block (`USING corner_gains`,
    /// `ROADS := (white_noise)`, `VARY fuzzy_pid.ALPHA.P`): the first segment of every
    /// path. Those naming no block are dropped when a definition is looked up.
    fn value(&mut self, value: &Value) {
        match value {
            Value::Expr(expr) => self.expr(expr),
            Value::Range { lo, hi, .. } => {
                self.expr(lo);
                self.expr(hi);
            }
            Value::List { items, .. } | Value::Alternatives { items, .. } => {
                items.iter().for_each(|v| self.value(v))
            }
            Value::Tagged { value, .. } => self.value(value),
            Value::Call { args, .. } => args.iter().for_each(|v| self.value(v)),
            Value::Str { .. } => {}
        }
    }

    fn expr(&mut self, expr: &Expr) {
        match expr {
            Expr::Path(path) => {
                if let Some(first) = path.segments.first() {
                    self.add(Key::Block(first.name.clone()), first.span, false);
                }
            }
            Expr::Unary { expr, .. } => self.expr(expr),
            Expr::Binary { lhs, rhs, .. } => {
                self.expr(lhs);
                self.expr(rhs);
            }
            Expr::Call { args, .. } => args.iter().for_each(|e| self.expr(e)),
            Expr::Number { .. } => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SOURCE: &str = "FUNCTION_BLOCK fb
VAR_INPUT e : REAL; END_VAR
VAR_OUTPUT u : REAL; END_VAR
FUZZIFY e RANGE := (-1 .. 1); PARTITION := (N, Z, P); END_FUZZIFY
DEFUZZIFY u RANGE := (-1 .. 1); TERM lo := -1; TERM hi := 1; METHOD : COGS; END_DEFUZZIFY
RULEBLOCK r
  RULE 1 : IF e IS N THEN u IS lo;
END_RULEBLOCK
END_FUNCTION_BLOCK
CONTROLLER c FUZZY USING fb; END_CONTROLLER
";

    fn key_at(index: &Index, needle: &str, nth: usize) -> Option<Key> {
        let offset = SOURCE.match_indices(needle).nth(nth)?.0;
        index.at(offset).map(|o| o.key.clone())
    }

    #[test]
    fn names_are_keyed_by_what_they_name() {
        let index = Index::of(&fcl_lang::parse(SOURCE).unwrap());
        let n = Key::Term {
            block: "fb".into(),
            var: "e".into(),
            term: "N".into(),
        };
        assert_eq!(key_at(&index, "N, Z", 0), Some(n.clone()));
        assert_eq!(key_at(&index, "N THEN", 0), Some(n.clone()));
        assert_eq!(index.uses(&n).filter(|o| o.definition).count(), 1);
        assert_eq!(index.uses(&n).count(), 2);
        assert_eq!(key_at(&index, "fb;", 0), Some(Key::Block("fb".into())));
        let e = Key::Var {
            block: "fb".into(),
            var: "e".into(),
        };
        // Declaration, FUZZIFY header and the rule.
        assert_eq!(index.uses(&e).count(), 3);
        assert!(index.uses(&e).next().unwrap().definition);
    }
}
