//! pest pairs → [`ast`] nodes.
//!
//! The grammar guarantees the shape of every pair, so the builder walks children in a fixed
//! order. Comments appear as `COMMENT` pairs wherever pest skipped them; [`kids`] hides
//! them and [`file`] collects them all into [`ast::File::comments`].
//!
//! Long operator chains (`a + b + ...`, `x IS a OR y IS b OR ...`) are folded iteratively,
//! but they still give deep trees, and every later pass (and `Drop`) walks trees
//! recursively. So the builder tracks each expression's and condition's depth and rejects
//! trees deeper than [`MAX_TREE_DEPTH`]. A chain is not nesting to a reader, so the bound
//! is high enough for any chain a person writes (a flat rule of a thousand AND'd clauses),
//! and the message says that chained operators count.

use pest::iterators::Pair;

use super::Rule;
use crate::ast::*;
use crate::diagnostic::{Code, Diagnostic};

/// The deepest expression or condition tree the parser builds.
pub(crate) const MAX_TREE_DEPTH: usize = 1024;

/// Boxed, because a `Diagnostic` is large and the error path is cold.
type Result<T> = std::result::Result<T, Box<Diagnostic>>;

/// The byte span of a pair, without trailing blanks and comments.
///
/// pest skips blanks and comments before an optional element at the end of a rule (the
/// `;` of a fuzzylite rule, a declaration's `RANGE`) even when the element is absent, so
/// the raw span can run on over them; comments after a node must stay outside it.
fn span(p: &Pair<'_, Rule>) -> Span {
    let s = p.as_span();
    let start = s.start();
    let text = p.as_str();
    let mut len = text.len();
    let mut comments: Vec<(usize, usize)> = p
        .clone()
        .into_inner()
        .filter(|c| c.as_rule() == Rule::COMMENT)
        .map(|c| (c.as_span().start() - start, c.as_span().end() - start))
        .collect();
    loop {
        len = text[..len]
            .trim_end_matches([' ', '\t', '\r', '\n', '\u{FEFF}', '\u{0C}'])
            .len();
        match comments.last() {
            Some(&(c_start, c_end)) if c_end == len => {
                len = c_start;
                comments.pop();
            }
            _ => break,
        }
    }
    Span::new(start, start + len)
}

/// The children of a pair, without comments.
fn kids<'a>(p: Pair<'a, Rule>) -> impl Iterator<Item = Pair<'a, Rule>> {
    p.into_inner().filter(|c| c.as_rule() != Rule::COMMENT)
}

fn ident(p: &Pair<'_, Rule>) -> Ident {
    Ident {
        name: p.as_str().to_string(),
        span: span(p),
    }
}

/// Builds the file from the pair of rule `file`.
pub(crate) fn file(p: Pair<'_, Rule>) -> Result<File> {
    let comments = p
        .clone()
        .into_inner()
        .flatten()
        .filter(|c| c.as_rule() == Rule::COMMENT)
        .map(|c| Comment {
            text: c.as_str().to_string(),
            span: span(&c),
        })
        .collect();
    let mut items = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::import => items.push(Item::Import(import(c))),
            Rule::function_block => items.push(Item::FunctionBlock(function_block(c)?)),
            Rule::data_block => items.push(Item::Data(data_block(c)?)),
            _ => {}
        }
    }
    Ok(File { items, comments })
}

fn import(p: Pair<'_, Rule>) -> Import {
    let sp = span(&p);
    let string = kids(p).find(|c| c.as_rule() == Rule::string);
    let path = string.as_ref().map(string_text).unwrap_or_default();
    // The text between the quotes (the string has no escapes).
    let path_span = string.map_or(sp, |s| {
        Span::new(s.as_span().start() + 1, s.as_span().end() - 1)
    });
    Import {
        path,
        path_span,
        span: sp,
    }
}

fn string_text(p: &Pair<'_, Rule>) -> String {
    let s = p.as_str();
    s[1..s.len() - 1].to_string()
}

fn function_block(p: Pair<'_, Rule>) -> Result<FunctionBlock> {
    let sp = span(&p);
    let mut name = None;
    let mut members = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::ident => name = Some(ident(&c)),
            Rule::var_block => members.push(FbMember::Vars(var_block(c)?)),
            Rule::fuzzify => members.push(FbMember::Fuzzify(var_section(c)?)),
            Rule::defuzzify => members.push(FbMember::Defuzzify(var_section(c)?)),
            Rule::rule_block => members.push(FbMember::RuleBlock(rule_block(c)?)),
            Rule::option_block => members.push(FbMember::Options(option_block(c)?)),
            _ => {}
        }
    }
    Ok(FunctionBlock {
        name,
        members,
        span: sp,
    })
}

fn var_block(p: Pair<'_, Rule>) -> Result<VarBlock> {
    let sp = span(&p);
    let mut kind = VarKind::Local;
    let mut decls = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::kw_VAR_INPUT => kind = VarKind::Input,
            Rule::kw_VAR_OUTPUT => kind = VarKind::Output,
            Rule::var_decl => decls.push(var_decl(c)?),
            _ => {}
        }
    }
    Ok(VarBlock {
        kind,
        decls,
        span: sp,
    })
}

fn var_decl(p: Pair<'_, Rule>) -> Result<VarDecl> {
    let sp = span(&p);
    let mut idents = Vec::new();
    let mut range = None;
    for c in kids(p) {
        match c.as_rule() {
            Rule::ident => idents.push(ident(&c)),
            Rule::decl_range => {
                let mut ends = kids(c).filter(|e| e.as_rule() == Rule::expr);
                let lo = expr(ends.next().expect("decl_range has two ends"))?;
                let hi = expr(ends.next().expect("decl_range has two ends"))?;
                range = Some((lo, hi));
            }
            _ => {}
        }
    }
    let mut idents = idents.into_iter();
    let name = idents.next().expect("var_decl has a name");
    let ty = idents.next().expect("var_decl has a type");
    Ok(VarDecl {
        name,
        ty,
        range,
        span: sp,
    })
}

fn var_section(p: Pair<'_, Rule>) -> Result<VarSection> {
    let sp = span(&p);
    let mut var = None;
    let mut items = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::ident => var = Some(ident(&c)),
            Rule::term => items.push(VarItem::Term(term(c)?)),
            Rule::setting => items.push(VarItem::Setting(setting(c)?)),
            _ => {}
        }
    }
    Ok(VarSection {
        var: var.expect("a FUZZIFY/DEFUZZIFY section names its variable"),
        items,
        span: sp,
    })
}

fn term(p: Pair<'_, Rule>) -> Result<Term> {
    let sp = span(&p);
    let mut name = None;
    let mut shape_pair = None;
    for c in kids(p) {
        match c.as_rule() {
            Rule::ident => name = Some(ident(&c)),
            Rule::kw_TERM => {}
            _ => shape_pair = Some(c),
        }
    }
    let shape = shape(shape_pair.expect("a TERM has a shape"))?;
    Ok(Term {
        name: name.expect("a TERM has a name"),
        shape,
        span: sp,
    })
}

fn shape(p: Pair<'_, Rule>) -> Result<Shape> {
    Ok(match p.as_rule() {
        Rule::singletons => Shape::Singletons(points(p)?),
        Rule::points => Shape::Points(points(p)?),
        Rule::function_shape => {
            let e = kids(p)
                .find(|c| c.as_rule() == Rule::expr)
                .expect("FUNCTION has an expression");
            Shape::Function(expr(e)?)
        }
        Rule::named_shape => {
            let mut it = kids(p);
            let kind = ident(&it.next().expect("a named shape has a kind"));
            let args = it.map(atom).collect::<Result<Vec<_>>>()?;
            Shape::Named {
                kind,
                args: args.into_iter().map(|(e, _)| e).collect(),
            }
        }
        _ => {
            let e = kids(p).next().expect("a singleton has an expression");
            Shape::Singleton(expr(e)?)
        }
    })
}

fn points(p: Pair<'_, Rule>) -> Result<Vec<Point>> {
    kids(p)
        .filter(|c| c.as_rule() == Rule::point)
        .map(|pt| {
            let sp = span(&pt);
            let mut it = kids(pt);
            let x = expr(it.next().expect("a point has x"))?;
            let y = expr(it.next().expect("a point has y"))?;
            Ok(Point { x, y, span: sp })
        })
        .collect()
}

fn option_block(p: Pair<'_, Rule>) -> Result<OptionBlock> {
    let sp = span(&p);
    let settings = kids(p)
        .filter(|c| c.as_rule() == Rule::setting)
        .map(setting)
        .collect::<Result<Vec<_>>>()?;
    Ok(OptionBlock { settings, span: sp })
}

fn setting(p: Pair<'_, Rule>) -> Result<Setting> {
    let sp = span(&p);
    let mut it = kids(p);
    let key = path(it.next().expect("a setting has a key"));
    let colon = it.next().expect("a setting has `:=` or `:`").as_rule() == Rule::colon;
    let value = value(it.next().expect("a setting has a value"))?;
    Ok(Setting {
        key,
        colon,
        value,
        span: sp,
    })
}

// ------------------------------------------------------------------ rule blocks

fn rule_block(p: Pair<'_, Rule>) -> Result<RuleBlock> {
    let sp = span(&p);
    let mut name = None;
    let mut items = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::ident => name = Some(ident(&c)),
            Rule::rule => items.push(RuleBlockItem::Rule(rule(c)?)),
            Rule::rule_table => items.push(RuleBlockItem::RuleTable(rule_table(c)?)),
            Rule::setting => items.push(RuleBlockItem::Setting(setting(c)?)),
            _ => {}
        }
    }
    Ok(RuleBlock {
        name,
        items,
        span: sp,
    })
}

fn rule(p: Pair<'_, Rule>) -> Result<Rule_> {
    let sp = span(&p);
    let mut label = None;
    let mut cond = None;
    let mut conclusions = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::rule_label => label = Some(ident(&c)),
            Rule::condition => cond = Some(condition(c)?.0),
            Rule::conclusion => conclusions.push(conclusion(c)?),
            _ => {}
        }
    }
    // `WITH w` after the last conclusion weighs the whole rule.
    let weight = conclusions.last_mut().and_then(|c| c.weight.take());
    Ok(Rule_ {
        label,
        condition: cond.expect("a rule has a condition"),
        conclusions,
        weight,
        span: sp,
    })
}

/// `ast::Rule`, renamed here because pest's enum is also called `Rule`.
type Rule_ = crate::ast::Rule;

fn too_deep(sp: Span, what: &str) -> Box<Diagnostic> {
    Box::new(
        Diagnostic::error(
            Code::Syntax,
            format!(
                "this {what} is more than {MAX_TREE_DEPTH} operators deep \
                 (nested and chained operators both count)"
            ),
            sp,
        )
        .with_label("too deep a tree of operators")
        .with_note("split it into several rules or settings"),
    )
}

fn condition(p: Pair<'_, Rule>) -> Result<(Condition, usize)> {
    let sp = span(&p);
    let mut parts = kids(p).filter(|c| c.as_rule() == Rule::cond_and);
    let (mut acc, mut depth) = cond_and(parts.next().expect("a condition has a clause"))?;
    for part in parts {
        let (rhs, d) = cond_and(part)?;
        depth = depth.max(d) + 1;
        if depth > MAX_TREE_DEPTH {
            return Err(too_deep(sp, "condition"));
        }
        let s = Condition::span(&acc).join(Condition::span(&rhs));
        acc = Condition::Or(Box::new(acc), Box::new(rhs), s);
    }
    Ok((acc, depth))
}

fn cond_and(p: Pair<'_, Rule>) -> Result<(Condition, usize)> {
    let sp = span(&p);
    let mut parts = kids(p).filter(|c| c.as_rule() == Rule::cond_not);
    let (mut acc, mut depth) = cond_not(parts.next().expect("a conjunction has a clause"))?;
    for part in parts {
        let (rhs, d) = cond_not(part)?;
        depth = depth.max(d) + 1;
        if depth > MAX_TREE_DEPTH {
            return Err(too_deep(sp, "condition"));
        }
        let s = Condition::span(&acc).join(Condition::span(&rhs));
        acc = Condition::And(Box::new(acc), Box::new(rhs), s);
    }
    Ok((acc, depth))
}

fn cond_not(p: Pair<'_, Rule>) -> Result<(Condition, usize)> {
    let end = span(&p).end;
    let mut nots = Vec::new();
    let mut inner = None;
    for c in kids(p) {
        match c.as_rule() {
            Rule::kw_NOT => nots.push(span(&c).start),
            Rule::condition => inner = Some(condition(c)?),
            Rule::is_clause => inner = Some((is_clause(c), 1)),
            _ => {}
        }
    }
    let (mut acc, mut depth) = inner.expect("a clause follows its NOTs");
    for start in nots.into_iter().rev() {
        depth += 1;
        if depth > MAX_TREE_DEPTH {
            return Err(too_deep(Span::new(start, end), "condition"));
        }
        acc = Condition::Not(Box::new(acc), Span::new(start, end));
    }
    Ok((acc, depth))
}

fn is_clause(p: Pair<'_, Rule>) -> Condition {
    let sp = span(&p);
    let mut var = None;
    let mut negated = false;
    let mut words = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::kw_NOT => negated = true,
            Rule::rule_name if var.is_none() => var = Some(ident(&c)),
            Rule::rule_name => words.push(ident(&c)),
            _ => {}
        }
    }
    let term = words.pop().expect("an IS clause names a term");
    Condition::Is {
        var: var.expect("an IS clause names a variable"),
        negated,
        hedges: words,
        term,
        span: sp,
    }
}

fn conclusion(p: Pair<'_, Rule>) -> Result<Conclusion> {
    let sp = span(&p);
    let mut var = None;
    let mut words = Vec::new();
    let mut weight = None;
    for c in kids(p) {
        match c.as_rule() {
            Rule::rule_name if var.is_none() => var = Some(ident(&c)),
            Rule::rule_name => words.push(ident(&c)),
            Rule::unary => weight = Some(unary(c)?.0),
            _ => {}
        }
    }
    let term = words.pop().expect("a conclusion names a term");
    Ok(Conclusion {
        var: var.expect("a conclusion names a variable"),
        hedges: words,
        term,
        weight,
        span: sp,
    })
}

fn rule_table(p: Pair<'_, Rule>) -> Result<RuleTable> {
    let sp = span(&p);
    let mut outputs = Vec::new();
    let mut vars = Vec::new();
    let mut columns = Vec::new();
    let mut rows = Vec::new();
    let mut weight = None;
    for c in kids(p) {
        match c.as_rule() {
            Rule::table_outputs => outputs = kids(c).map(|o| ident(&o)).collect(),
            Rule::ident => vars.push(ident(&c)),
            Rule::table_header => columns = kids(c).map(|o| ident(&o)).collect(),
            Rule::table_row => rows.push(table_row(c, outputs.len())),
            Rule::table_weight => {
                let e = kids(c)
                    .find(|e| e.as_rule() == Rule::expr)
                    .expect("WITH has a weight");
                weight = Some(expr(e)?);
            }
            _ => {}
        }
    }
    let mut vars = vars.into_iter();
    Ok(RuleTable {
        outputs,
        row_var: vars.next().expect("a rule table names its row variable"),
        col_var: vars.next().expect("a rule table names its column variable"),
        columns,
        rows,
        weight,
        span: sp,
    })
}

/// A row of a table with `outputs` outputs. A lone `-` is an empty cell for every output.
fn table_row(p: Pair<'_, Rule>, outputs: usize) -> RuleTableRow {
    let sp = span(&p);
    let mut term = None;
    let mut cells = Vec::new();
    for c in kids(p) {
        match c.as_rule() {
            Rule::ident => term = Some(ident(&c)),
            Rule::table_cell => {
                let csp = span(&c);
                let mut terms: Vec<Option<Ident>> = kids(c)
                    .map(|entry| {
                        let inner = entry.into_inner().next().expect("an entry has content");
                        (inner.as_rule() == Rule::rule_name).then(|| ident(&inner))
                    })
                    .collect();
                if let [None] = terms.as_slice() {
                    terms = vec![None; outputs.max(1)];
                }
                cells.push(RuleTableCell { terms, span: csp });
            }
            _ => {}
        }
    }
    RuleTableRow {
        term: term.expect("a row names its term"),
        cells,
        span: sp,
    }
}

// ------------------------------------------------------------------ data blocks

fn data_block(p: Pair<'_, Rule>) -> Result<DataBlock> {
    let sp = span(&p);
    let mut it = kids(p);
    let kw = it.next().expect("a data block starts with its keyword");
    let kind = Ident {
        name: kw.as_str().to_ascii_uppercase(),
        span: span(&kw),
    };
    let name = ident(&it.next().expect("a data block has a name"));
    let mut items = Vec::new();
    for c in it {
        match c.as_rule() {
            Rule::setting => items.push(DataItem::Setting(setting(c)?)),
            Rule::statement => items.push(DataItem::Statement(statement(c)?)),
            Rule::expr_statement => items.push(DataItem::Statement(expr_statement(c)?)),
            _ => {}
        }
    }
    Ok(DataBlock {
        kind,
        name,
        items,
        span: sp,
    })
}

fn statement(p: Pair<'_, Rule>) -> Result<Statement> {
    let sp = span(&p);
    let mut it = kids(p);
    let kw = it.next().expect("a statement starts with its keyword");
    let keyword = ident(&kw);
    let args = it.map(value_single).collect::<Result<Vec<_>>>()?;
    Ok(Statement {
        keyword,
        args,
        span: sp,
    })
}

/// A bare expression statement has an empty keyword at its start.
fn expr_statement(p: Pair<'_, Rule>) -> Result<Statement> {
    let sp = span(&p);
    let e = kids(p)
        .next()
        .expect("an expression statement has an expression");
    Ok(Statement {
        keyword: Ident {
            name: String::new(),
            span: Span::new(sp.start, sp.start),
        },
        args: vec![Value::Expr(expr(e)?)],
        span: sp,
    })
}

// ------------------------------------------------------------------ values

fn value(p: Pair<'_, Rule>) -> Result<Value> {
    let sp = span(&p);
    let mut items = kids(p).map(value_single).collect::<Result<Vec<_>>>()?;
    if items.len() == 1 {
        Ok(items.pop().expect("one item"))
    } else {
        Ok(Value::Alternatives { items, span: sp })
    }
}

fn value_single(p: Pair<'_, Rule>) -> Result<Value> {
    let sp = span(&p);
    Ok(match p.as_rule() {
        Rule::string => Value::Str {
            text: string_text(&p),
            span: sp,
        },
        Rule::range => {
            let mut ends = kids(p);
            let lo = expr(ends.next().expect("a range has a low end"))?;
            let hi = expr(ends.next().expect("a range has a high end"))?;
            Value::Range { lo, hi, span: sp }
        }
        Rule::list => Value::List {
            items: kids(p).map(value).collect::<Result<Vec<_>>>()?,
            span: sp,
        },
        Rule::value_call => {
            let mut it = kids(p);
            let name = ident(&it.next().expect("a call has a name"));
            let args = it.map(value).collect::<Result<Vec<_>>>()?;
            Value::Call {
                name,
                args,
                span: sp,
            }
        }
        Rule::tagged => {
            let mut it = kids(p);
            let tag = ident(&it.next().expect("a tagged value has a tag"));
            let inner = value_single(it.next().expect("a tagged value has a value"))?;
            Value::Tagged {
                tag,
                value: Box::new(inner),
                span: sp,
            }
        }
        _ => Value::Expr(expr(p)?),
    })
}

// ------------------------------------------------------------------ expressions

/// Builds an expression from a pair of rule `expr`.
fn expr(p: Pair<'_, Rule>) -> Result<Expr> {
    Ok(expr_d(p)?.0)
}

fn binary(op: BinaryOp, lhs: (Expr, usize), rhs: (Expr, usize)) -> Result<(Expr, usize)> {
    let depth = lhs.1.max(rhs.1) + 1;
    let sp = Expr::span(&lhs.0).join(Expr::span(&rhs.0));
    if depth > MAX_TREE_DEPTH {
        return Err(too_deep(sp, "expression"));
    }
    Ok((
        Expr::Binary {
            op,
            lhs: Box::new(lhs.0),
            rhs: Box::new(rhs.0),
            span: sp,
        },
        depth,
    ))
}

fn expr_d(p: Pair<'_, Rule>) -> Result<(Expr, usize)> {
    let mut it = kids(p);
    let lhs = sum(it.next().expect("an expression has a sum"))?;
    match (it.next(), it.next()) {
        (Some(op), Some(rhs)) => {
            let op = match op.as_str() {
                "<" => BinaryOp::Lt,
                "<=" => BinaryOp::Le,
                ">" => BinaryOp::Gt,
                ">=" => BinaryOp::Ge,
                "==" | "=" => BinaryOp::Eq,
                _ => BinaryOp::Ne,
            };
            binary(op, lhs, sum(rhs)?)
        }
        _ => Ok(lhs),
    }
}

fn sum(p: Pair<'_, Rule>) -> Result<(Expr, usize)> {
    let mut it = kids(p);
    let mut acc = product(it.next().expect("a sum has a term"))?;
    while let (Some(op), Some(rhs)) = (it.next(), it.next()) {
        let op = if op.as_str() == "+" {
            BinaryOp::Add
        } else {
            BinaryOp::Sub
        };
        acc = binary(op, acc, product(rhs)?)?;
    }
    Ok(acc)
}

fn product(p: Pair<'_, Rule>) -> Result<(Expr, usize)> {
    let mut it = kids(p);
    let mut acc = unary(it.next().expect("a product has a factor"))?;
    while let (Some(op), Some(rhs)) = (it.next(), it.next()) {
        let op = match op.as_str() {
            "*" => BinaryOp::Mul,
            "/" => BinaryOp::Div,
            _ => BinaryOp::Rem,
        };
        acc = binary(op, acc, unary(rhs)?)?;
    }
    Ok(acc)
}

/// A prefix operator with the offset where it was written (where its expression's
/// span starts).
struct Prefix {
    op: UnaryOp,
    start: usize,
}

fn prefix(op: &Pair<'_, Rule>) -> Prefix {
    Prefix {
        op: match op.as_str() {
            "-" => UnaryOp::Neg,
            "+" => UnaryOp::Plus,
            _ => UnaryOp::Not,
        },
        start: span(op).start,
    }
}

/// Applies prefix operators (written left to right) to an operand, innermost last.
fn apply_prefixes(ops: Vec<Prefix>, operand: (Expr, usize)) -> Result<(Expr, usize)> {
    let (mut acc, mut depth) = operand;
    let end = Expr::span(&acc).end;
    for Prefix { op, start } in ops.into_iter().rev() {
        depth += 1;
        let sp = Span::new(start, end);
        if depth > MAX_TREE_DEPTH {
            return Err(too_deep(sp, "expression"));
        }
        acc = Expr::Unary {
            op,
            expr: Box::new(acc),
            span: sp,
        };
    }
    Ok((acc, depth))
}

fn unary(p: Pair<'_, Rule>) -> Result<(Expr, usize)> {
    let mut ops = Vec::new();
    let mut operand = None;
    for c in kids(p) {
        match c.as_rule() {
            Rule::prefix_op => ops.push(prefix(&c)),
            _ => operand = Some(power(c)?),
        }
    }
    apply_prefixes(ops, operand.expect("a unary expression has an operand"))
}

/// `a ^ b ^ -c` is `a ^ (b ^ (-c))`: powers associate to the right, and prefix operators
/// on an exponent bind looser than the powers after it.
fn power(p: Pair<'_, Rule>) -> Result<(Expr, usize)> {
    let mut it = kids(p).peekable();
    let head = atom(it.next().expect("a power has a base"))?;
    let mut exponents: Vec<(Vec<Prefix>, (Expr, usize))> = Vec::new();
    while let Some(c) = it.next() {
        if c.as_rule() == Rule::pow_op {
            let mut ops = Vec::new();
            while let Some(op) = it.next_if(|n| n.as_rule() == Rule::prefix_op) {
                ops.push(prefix(&op));
            }
            let operand = atom(it.next().expect("`^` has an exponent"))?;
            exponents.push((ops, operand));
        }
    }
    let Some((ops, last)) = exponents.pop() else {
        return Ok(head);
    };
    let mut acc = apply_prefixes(ops, last)?;
    while let Some((ops, base)) = exponents.pop() {
        let pow = binary(BinaryOp::Pow, base, acc)?;
        acc = apply_prefixes(ops, pow)?;
    }
    binary(BinaryOp::Pow, head, acc)
}

fn atom(p: Pair<'_, Rule>) -> Result<(Expr, usize)> {
    match p.as_rule() {
        Rule::quantity => Ok((quantity(p)?, 1)),
        Rule::path => Ok((Expr::Path(path(p)), 1)),
        Rule::call => {
            let sp = span(&p);
            let mut it = kids(p);
            let name = ident(&it.next().expect("a call has a name"));
            let mut depth = 1;
            let mut args = Vec::new();
            for a in it {
                let (e, d) = expr_d(a)?;
                depth = depth.max(d + 1);
                args.push(e);
            }
            if depth > MAX_TREE_DEPTH {
                return Err(too_deep(sp, "expression"));
            }
            Ok((
                Expr::Call {
                    name,
                    args,
                    span: sp,
                },
                depth,
            ))
        }
        _ => expr_d(p),
    }
}

fn path(p: Pair<'_, Rule>) -> Path {
    let sp = span(&p);
    Path {
        segments: kids(p).map(|s| ident(&s)).collect(),
        span: sp,
    }
}

fn quantity(p: Pair<'_, Rule>) -> Result<Expr> {
    let sp = span(&p);
    let mut it = kids(p);
    let num = it.next().expect("a quantity has a number");
    let value = num
        .as_str()
        .to_ascii_lowercase()
        .parse::<f64>()
        .map_err(|_| {
            Box::new(
                Diagnostic::error(Code::Syntax, "this number cannot be read", span(&num))
                    .with_label("not a number"),
            )
        })?;
    let unit = it.next().map(unit).transpose()?;
    Ok(Expr::Number {
        value,
        unit,
        span: sp,
    })
}

fn unit(p: Pair<'_, Rule>) -> Result<Unit> {
    let sp = span(&p);
    let mut factors = Vec::new();
    let mut divide = false;
    for c in kids(p) {
        match c.as_rule() {
            Rule::unit_op => divide = c.as_str() == "/",
            Rule::unit_factor => {
                let mut it = kids(c);
                let symbol = it.next().expect("a unit factor has a symbol");
                let power = match it.next() {
                    Some(pw) => pw.as_str().parse::<i32>().map_err(|_| {
                        Box::new(
                            Diagnostic::error(
                                Code::Syntax,
                                "this unit power is too large",
                                span(&pw),
                            )
                            .with_label("not a small integer"),
                        )
                    })?,
                    None => 1,
                };
                factors.push(UnitFactor {
                    symbol: symbol.as_str().to_string(),
                    power: if divide { -power } else { power },
                });
            }
            _ => {}
        }
    }
    Ok(Unit { factors, span: sp })
}
