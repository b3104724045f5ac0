//! The abstract syntax tree of an fcl source file.
//!
//! The tree is deliberately *generic* where the language is open-ended: settings
//! (`RANGE := (0 .. 1);`, `METHOD : COG;`, `SPRUNG_MASS := 770 kg;`) are stored as a key
//! and a [`Value`], and membership-function shapes as a kind name plus arguments. The
//! checker in `fcl-compiler` gives these meaning, so that an unknown key or shape gets a
//! diagnostic with a "did you mean" hint instead of an opaque syntax error, and so that the
//! importers (FLL, FIS) can express every construct of the engines they read.
//!
//! Every node carries a byte [`Span`] into the source text. Line and column numbers are
//! computed only when a diagnostic is rendered. Two trees that differ only in spans are the
//! same program: compare them with [`File::without_spans`].

/// A byte range `start..end` into the source text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    /// Offset of the first byte.
    pub start: usize,
    /// Offset one past the last byte.
    pub end: usize,
}

impl Span {
    /// A span covering `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }

    /// The smallest span covering both `self` and `other`.
    pub fn join(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// The span as a `Range`, as codespan-reporting and slicing want it.
    pub fn range(self) -> std::ops::Range<usize> {
        self.start..self.end
    }
}

/// A name as written, with its span. Keywords are case-insensitive; names are not.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The text of the name.
    pub name: String,
    /// Where it was written.
    pub span: Span,
}

/// A whole source file: blocks in source order, plus the comments, kept so that the
/// formatter can put them back.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// Top-level items in source order.
    pub items: Vec<Item>,
    /// Every comment in the file, in source order, with its delimiters.
    pub comments: Vec<Comment>,
}

impl File {
    /// The function blocks, in source order: what the checker, the lowering and the
    /// exporters walk, without matching on every [`Item`] themselves.
    pub fn function_blocks(&self) -> impl Iterator<Item = &FunctionBlock> {
        self.items.iter().filter_map(|i| match i {
            Item::FunctionBlock(b) => Some(b),
            _ => None,
        })
    }

    /// The data blocks (`VEHICLE`, `ROAD`, ..., `TUNE`), in source order.
    pub fn data_blocks(&self) -> impl Iterator<Item = &DataBlock> {
        self.items.iter().filter_map(|i| match i {
            Item::Data(b) => Some(b),
            _ => None,
        })
    }
}

/// A comment, with its text including the delimiters (`(* *)`, `/* */` or `//`).
#[derive(Clone, Debug, PartialEq)]
pub struct Comment {
    /// The comment text, delimiters included.
    pub text: String,
    /// Where it was written.
    pub span: Span,
}

/// A top-level item.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `IMPORT "file.fcl";`: brings the blocks of another file into scope.
    Import(Import),
    /// A `FUNCTION_BLOCK ... END_FUNCTION_BLOCK`: one fuzzy system.
    FunctionBlock(FunctionBlock),
    /// A data block (`VEHICLE`, `ROAD`, `CONTROLLER`, `SIMULATION`, `EXPERIMENT`, `TUNE`).
    Data(DataBlock),
}

/// `IMPORT "path";`, resolved relative to the importing file.
#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// The path as written, without quotes.
    pub path: String,
    /// Span of the path's text between the quotes, so that a tool moving the file (`fcl
    /// tune -o elsewhere/`) can rewrite the path and keep every other byte.
    pub path_span: Span,
    /// Span of the whole item.
    pub span: Span,
}

/// A fuzzy system: `FUNCTION_BLOCK name ... END_FUNCTION_BLOCK`.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionBlock {
    /// The block's name; fuzzylite writes blocks without one.
    pub name: Option<Ident>,
    /// Members in source order.
    pub members: Vec<FbMember>,
    /// Span of the whole block.
    pub span: Span,
}

/// One member of a function block.
#[derive(Clone, Debug, PartialEq)]
pub enum FbMember {
    /// `VAR_INPUT`, `VAR_OUTPUT` or `VAR` declarations.
    Vars(VarBlock),
    /// `FUZZIFY var ... END_FUZZIFY`.
    Fuzzify(VarSection),
    /// `DEFUZZIFY var ... END_DEFUZZIFY`.
    Defuzzify(VarSection),
    /// `RULEBLOCK name ... END_RULEBLOCK`.
    RuleBlock(RuleBlock),
    /// `OPTION ... END_OPTION`: settings that are not part of IEC 61131-7 proper.
    Options(OptionBlock),
}

/// Which kind of variable block.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarKind {
    /// `VAR_INPUT`.
    Input,
    /// `VAR_OUTPUT`.
    Output,
    /// `VAR` (local variables).
    Local,
}

/// `VAR_INPUT a : REAL; b : REAL; END_VAR`.
#[derive(Clone, Debug, PartialEq)]
pub struct VarBlock {
    /// Input, output or local.
    pub kind: VarKind,
    /// The declarations in source order.
    pub decls: Vec<VarDecl>,
    /// Span of the whole block.
    pub span: Span,
}

/// `name : TYPE;`, optionally with a `RANGE(a .. b)` as some dialects allow.
#[derive(Clone, Debug, PartialEq)]
pub struct VarDecl {
    /// The variable's name.
    pub name: Ident,
    /// The declared type, normally `REAL`.
    pub ty: Ident,
    /// An inline range, when the dialect writes one in the declaration.
    pub range: Option<(Expr, Expr)>,
    /// Span of the declaration.
    pub span: Span,
}

/// The body of a `FUZZIFY` or `DEFUZZIFY` section.
#[derive(Clone, Debug, PartialEq)]
pub struct VarSection {
    /// The variable the section describes.
    pub var: Ident,
    /// Terms and settings in source order.
    pub items: Vec<VarItem>,
    /// Span of the whole section.
    pub span: Span,
}

/// One item of a `FUZZIFY`/`DEFUZZIFY` section.
#[derive(Clone, Debug, PartialEq)]
pub enum VarItem {
    /// `TERM name := shape;`.
    Term(Term),
    /// Any `KEY := value;` or `KEY : value;` (RANGE, METHOD, ACCU, DEFAULT, PARTITION,
    /// RESOLUTION, LOCK, ...). The checker knows which keys are valid where.
    Setting(Setting),
}

/// `TERM name := shape;`.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// The term's name.
    pub name: Ident,
    /// Its membership function.
    pub shape: Shape,
    /// Span of the whole item.
    pub span: Span,
}

/// A membership function as written.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// `(x1, y1) (x2, y2) ...`: a piecewise-linear point list (IEC).
    Points(Vec<Point>),
    /// `value`: a singleton (IEC) or constant consequent (Takagi-Sugeno).
    Singleton(Expr),
    /// `Kind a b c ...`: a named shape (`Triangle 0 1 2`, `trian 0 1 2`, `GBELL 2 4 2`).
    Named {
        /// The shape's kind, case as written.
        kind: Ident,
        /// The arguments in order.
        args: Vec<Expr>,
    },
    /// `SINGLETONS (x1, y1) (x2, y2) ...` (jFuzzyLogic): a set of weighted singletons.
    Singletons(Vec<Point>),
    /// `Function expr` (fuzzylite) or `FUNCTION expr` (jFuzzyLogic).
    Function(Expr),
}

/// One point `(x, y)` of a point list.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Abscissa.
    pub x: Expr,
    /// Membership degree.
    pub y: Expr,
    /// Span of `(x, y)`.
    pub span: Span,
}

/// `KEY := value;` or `KEY : value;`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The key, e.g. `RANGE` or `SPRUNG_MASS` (a dotted path is allowed in data blocks).
    pub key: Path,
    /// Whether it was written with `:` (IEC's `METHOD : COG`) rather than `:=`.
    pub colon: bool,
    /// The value.
    pub value: Value,
    /// Span of the whole item.
    pub span: Span,
}

/// A dotted name, `a.b.c`; most are a single segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The segments in order.
    pub segments: Vec<Ident>,
    /// Span of the whole path.
    pub span: Span,
}

/// The value of a setting or a statement argument.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A numeric or symbolic expression, possibly a quantity with a unit.
    Expr(Expr),
    /// `(a .. b)`.
    Range {
        /// Lower end.
        lo: Expr,
        /// Upper end.
        hi: Expr,
        /// Span including the parentheses.
        span: Span,
    },
    /// `(v1, v2, ...)`.
    List {
        /// The elements.
        items: Vec<Value>,
        /// Span including the parentheses.
        span: Span,
    },
    /// `TAG value`, as inside `(UNSPRUNG 35 kg, SPRING 20.6 kN/m)`.
    Tagged {
        /// The tag.
        tag: Ident,
        /// The tagged value.
        value: Box<Value>,
        /// Span of both.
        span: Span,
    },
    /// `NAME (args)`, e.g. `FILTERED_WHITE_NOISE (GQ 256e-6 m^3, N0 0.1 1/m)`.
    Call {
        /// The constructor's name.
        name: Ident,
        /// Its arguments.
        args: Vec<Value>,
        /// Span of the whole call.
        span: Span,
    },
    /// `a | b`, as in `DEFAULT := nan | NC;`.
    Alternatives {
        /// The alternatives in order.
        items: Vec<Value>,
        /// Span of the whole value.
        span: Span,
    },
    /// A string literal `"..."`, without quotes.
    Str {
        /// The text between the quotes.
        text: String,
        /// Span including the quotes.
        span: Span,
    },
}

/// An expression: numbers (with optional units), names, arithmetic, comparisons, calls.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A number, possibly with a unit: `770 kg`, `20.6 kN/m`, `0.1 1/m`, `nan`, `inf`.
    Number {
        /// The value as written (before unit conversion).
        value: f64,
        /// The unit, if one was written.
        unit: Option<Unit>,
        /// Span of the number and its unit.
        span: Span,
    },
    /// A (possibly dotted) name.
    Path(Path),
    /// `-e`, `+e` or `NOT e`.
    Unary {
        /// The operator.
        op: UnaryOp,
        /// The operand.
        expr: Box<Expr>,
        /// Span of the whole expression.
        span: Span,
    },
    /// `a op b`.
    Binary {
        /// The operator.
        op: BinaryOp,
        /// Left operand.
        lhs: Box<Expr>,
        /// Right operand.
        rhs: Box<Expr>,
        /// Span of the whole expression.
        span: Span,
    },
    /// `f(a, b)`.
    Call {
        /// The function's name.
        name: Ident,
        /// The arguments.
        args: Vec<Expr>,
        /// Span of the whole call.
        span: Span,
    },
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-`.
    Neg,
    /// `+`.
    Plus,
    /// `not` / `!`.
    Not,
}

/// Binary operators, including the comparisons used by `TUNE` constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
    /// `%`.
    Rem,
    /// `^` or `**`.
    Pow,
    /// `<`.
    Lt,
    /// `<=`.
    Le,
    /// `>`.
    Gt,
    /// `>=`.
    Ge,
    /// `==` or `=`.
    Eq,
    /// `!=` or `<>`.
    Ne,
    /// `and` / `&&`.
    And,
    /// `or` / `||`.
    Or,
}

/// A unit written after a number: a product of factors with integer powers.
/// `kN/m` is `[(kN, 1), (m, -1)]`; `1/m` is `[(m, -1)]`; `kg*m^2` is `[(kg, 1), (m, 2)]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The factors in the order written.
    pub factors: Vec<UnitFactor>,
    /// Span of the unit text.
    pub span: Span,
}

/// One factor of a [`Unit`].
#[derive(Clone, Debug, PartialEq)]
pub struct UnitFactor {
    /// The unit symbol as written (`kg`, `kN`, `m`, `s`, `Hz`, `km`, `h`, ...).
    pub symbol: String,
    /// Its power; negative for factors after `/`.
    pub power: i32,
}

/// `RULEBLOCK name ... END_RULEBLOCK`.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleBlock {
    /// The block's name (optional in fuzzylite's export).
    pub name: Option<Ident>,
    /// Operator settings, rules and rule tables in source order.
    pub items: Vec<RuleBlockItem>,
    /// Span of the whole block.
    pub span: Span,
}

/// One item of a rule block.
#[derive(Clone, Debug, PartialEq)]
pub enum RuleBlockItem {
    /// `AND : MIN;`, `OR : MAX;`, `ACT : MIN;`, `ACCU : MAX;`, ...
    Setting(Setting),
    /// `RULE n : IF ... THEN ... [WITH w];`.
    Rule(Rule),
    /// A 2-D rule matrix that expands to ordinary rules.
    RuleTable(RuleTable),
}

/// `RULE n : IF condition THEN conclusions [WITH weight];`.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// The rule's label as written (`1`, `r1`); `None` for bare rules.
    pub label: Option<Ident>,
    /// The antecedent.
    pub condition: Condition,
    /// The consequents, in order.
    pub conclusions: Vec<Conclusion>,
    /// The rule weight (`WITH w` after all conclusions). The parser reads a `WITH` after
    /// the last conclusion as this, never as that conclusion's own weight.
    pub weight: Option<Expr>,
    /// Span of the whole rule.
    pub span: Span,
}

/// A rule antecedent.
#[derive(Clone, Debug, PartialEq)]
pub enum Condition {
    /// `var IS [NOT] [hedges...] term`. A bare `var IS any` has term `any`, which the
    /// checker reads as the `any` hedge unless the variable defines a term of that name.
    Is {
        /// The variable.
        var: Ident,
        /// `IS NOT`.
        negated: bool,
        /// Hedges in the order written (`very`, `somewhat`, ...).
        hedges: Vec<Ident>,
        /// The term.
        term: Ident,
        /// Span of the whole clause.
        span: Span,
    },
    /// `a AND b`.
    And(Box<Condition>, Box<Condition>, Span),
    /// `a OR b`.
    Or(Box<Condition>, Box<Condition>, Span),
    /// `NOT a` or `NOT (a)`.
    Not(Box<Condition>, Span),
}

/// One consequent: `var IS [hedges...] term [WITH w]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Conclusion {
    /// The output variable.
    pub var: Ident,
    /// Hedges in the order written.
    pub hedges: Vec<Ident>,
    /// The term.
    pub term: Ident,
    /// A per-conclusion weight (`WITH w` right after this conclusion), where the dialect
    /// puts one there.
    pub weight: Option<Expr>,
    /// Span of the conclusion.
    pub span: Span,
}

/// A rule table: rows are the terms of one input, columns the terms of another, and each
/// cell holds one term per output (`-` for no rule). It expands to one rule per non-empty
/// cell: `IF row_var IS row_term AND col_var IS col_term THEN out_k IS cell_k`.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleTable {
    /// The outputs the cells assign, in cell order.
    pub outputs: Vec<Ident>,
    /// The input whose terms label the rows.
    pub row_var: Ident,
    /// The input whose terms label the columns.
    pub col_var: Ident,
    /// Column headers.
    pub columns: Vec<Ident>,
    /// The rows.
    pub rows: Vec<RuleTableRow>,
    /// A weight applied to every generated rule.
    pub weight: Option<Expr>,
    /// Span of the whole table.
    pub span: Span,
}

/// One row of a [`RuleTable`].
#[derive(Clone, Debug, PartialEq)]
pub struct RuleTableRow {
    /// The row's term of the row variable.
    pub term: Ident,
    /// The cells, one per column.
    pub cells: Vec<RuleTableCell>,
    /// Span of the row.
    pub span: Span,
}

/// One cell of a [`RuleTable`]: a term per output; `None` where the cell is `-`.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleTableCell {
    /// One entry per output of the table. The parser turns a lone `-` into one `None` per
    /// output.
    pub terms: Vec<Option<Ident>>,
    /// Span of the cell.
    pub span: Span,
}

/// `OPTION ... END_OPTION`.
#[derive(Clone, Debug, PartialEq)]
pub struct OptionBlock {
    /// The settings inside.
    pub settings: Vec<Setting>,
    /// Span of the whole block.
    pub span: Span,
}

/// A data block: `KIND name ... END_KIND`, where KIND is `VEHICLE`, `ROAD`, `CONTROLLER`,
/// `SIMULATION`, `EXPERIMENT` or `TUNE`.
#[derive(Clone, Debug, PartialEq)]
pub struct DataBlock {
    /// The block keyword, upper-cased.
    pub kind: Ident,
    /// The block's name.
    pub name: Ident,
    /// Settings and statements in source order.
    pub items: Vec<DataItem>,
    /// Span of the whole block.
    pub span: Span,
}

/// One item of a data block.
#[derive(Clone, Debug, PartialEq)]
pub enum DataItem {
    /// `KEY := value;`.
    Setting(Setting),
    /// `KEYWORD arg arg ...;`, e.g. `FUZZY_PID USING corner_gains;`,
    /// `VARY fuzzy_pid.ALPHA.P FROM 1000 IN (0 .. 4000);`,
    /// `MINIMIZE RMS(vertical) / PASSIVE;`.
    Statement(Statement),
}

/// `KEYWORD arg arg ...;`.
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    /// The leading keyword. Empty (with an empty span at the statement's start) for a bare
    /// expression statement such as the second constraint in
    /// `SUBJECT_TO a <= b;  c <= d;`; its only argument is then the expression.
    pub keyword: Ident,
    /// The arguments, juxtaposed, in order.
    pub args: Vec<Value>,
    /// Span of the whole statement.
    pub span: Span,
}
