//! A small expression tree for fuzzylite's `Function` terms, evaluated without allocation.
//!
//! Parsing text into an [`Expr`] is the compiler's job; the runtime only evaluates it.
//! Variables are referenced by index, so evaluation needs no name lookup. Semantics are
//! C's (`fmod` for `%`, `pow` for `^`): NaN and infinities propagate as IEEE 754 says.

/// A node of a function expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A literal (`pi` and `e` are lowered to their values).
    Number(f64),
    /// The current value of input variable `i`.
    Input(usize),
    /// The current value of output variable `i` (its last defuzzified value; outputs are
    /// defuzzified in declaration order, so a later output sees an earlier one's new value).
    Output(usize),
    /// The argument of the membership function, fuzzylite's `x` (for a Takagi-Sugeno
    /// consequent: the rule's activation degree).
    X,
    /// `-e`.
    Neg(Box<Expr>),
    /// `a op b`.
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    /// `f(a)`.
    Call1(Function1, Box<Expr>),
    /// `f(a, b)`.
    Call2(Function2, Box<Expr>, Box<Expr>),
}

/// Binary arithmetic operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
    /// `^`: `pow(a, b)`.
    Pow,
    /// `%`: `fmod(a, b)`.
    Rem,
}

/// One-argument functions of fuzzylite's `Function` term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function1 {
    /// `abs` and `fabs`.
    Abs,
    /// `sin`.
    Sin,
    /// `cos`.
    Cos,
    /// `tan`.
    Tan,
    /// `asin`.
    Asin,
    /// `acos`.
    Acos,
    /// `atan`.
    Atan,
    /// `sinh`.
    Sinh,
    /// `cosh`.
    Cosh,
    /// `tanh`.
    Tanh,
    /// `exp`.
    Exp,
    /// `log` (natural).
    Ln,
    /// `log10`.
    Log10,
    /// `sqrt`.
    Sqrt,
    /// `floor`.
    Floor,
    /// `ceil`.
    Ceil,
    /// `round`: half away from zero, as fuzzylite's `Op::round`.
    Round,
}

/// Two-argument functions of fuzzylite's `Function` term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function2 {
    /// `atan2(y, x)`.
    Atan2,
    /// `pow(a, b)`.
    Pow,
    /// `fmod(a, b)`.
    Fmod,
    /// `min(a, b)` (fuzzylite's `Op::min`: a NaN operand is ignored).
    Min,
    /// `max(a, b)` (fuzzylite's `Op::max`: a NaN operand is ignored).
    Max,
}

impl Function1 {
    /// Looks a function up by the name fuzzylite gives it.
    pub fn from_name(name: &str) -> Option<Function1> {
        Some(match name {
            "abs" | "fabs" => Function1::Abs,
            "sin" => Function1::Sin,
            "cos" => Function1::Cos,
            "tan" => Function1::Tan,
            "asin" => Function1::Asin,
            "acos" => Function1::Acos,
            "atan" => Function1::Atan,
            "sinh" => Function1::Sinh,
            "cosh" => Function1::Cosh,
            "tanh" => Function1::Tanh,
            "exp" => Function1::Exp,
            "log" => Function1::Ln,
            "log10" => Function1::Log10,
            "sqrt" => Function1::Sqrt,
            "floor" => Function1::Floor,
            "ceil" => Function1::Ceil,
            "round" => Function1::Round,
            _ => return None,
        })
    }

    /// Applies the function.
    pub fn apply(self, a: f64) -> f64 {
        match self {
            Function1::Abs => a.abs(),
            Function1::Sin => a.sin(),
            Function1::Cos => a.cos(),
            Function1::Tan => a.tan(),
            Function1::Asin => a.asin(),
            Function1::Acos => a.acos(),
            Function1::Atan => a.atan(),
            Function1::Sinh => a.sinh(),
            Function1::Cosh => a.cosh(),
            Function1::Tanh => a.tanh(),
            Function1::Exp => a.exp(),
            Function1::Ln => a.ln(),
            Function1::Log10 => a.log10(),
            Function1::Sqrt => a.sqrt(),
            Function1::Floor => a.floor(),
            Function1::Ceil => a.ceil(),
            Function1::Round => {
                if a > 0.0 {
                    (a + 0.5).floor()
                } else {
                    (a - 0.5).ceil()
                }
            }
        }
    }
}

impl Function2 {
    /// Looks a function up by the name fuzzylite gives it.
    pub fn from_name(name: &str) -> Option<Function2> {
        Some(match name {
            "atan2" => Function2::Atan2,
            "pow" => Function2::Pow,
            "fmod" => Function2::Fmod,
            "min" => Function2::Min,
            "max" => Function2::Max,
            _ => return None,
        })
    }

    /// Applies the function.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Function2::Atan2 => a.atan2(b),
            Function2::Pow => a.powf(b),
            Function2::Fmod => a % b,
            Function2::Min => super::op::min(a, b),
            Function2::Max => super::op::max(a, b),
        }
    }
}

impl BinaryOp {
    /// Applies the operator.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            BinaryOp::Add => a + b,
            BinaryOp::Sub => a - b,
            BinaryOp::Mul => a * b,
            BinaryOp::Div => a / b,
            BinaryOp::Pow => a.powf(b),
            BinaryOp::Rem => a % b,
        }
    }
}

impl Expr {
    /// Evaluates the expression for argument `x` and the current variable values.
    /// An index out of range reads as NaN (validation rejects such trees beforehand).
    pub fn eval(&self, x: f64, inputs: &[f64], outputs: &[f64]) -> f64 {
        match self {
            Expr::Number(v) => *v,
            Expr::Input(i) => inputs.get(*i).copied().unwrap_or(f64::NAN),
            Expr::Output(i) => outputs.get(*i).copied().unwrap_or(f64::NAN),
            Expr::X => x,
            Expr::Neg(e) => -e.eval(x, inputs, outputs),
            Expr::Binary(op, a, b) => {
                op.apply(a.eval(x, inputs, outputs), b.eval(x, inputs, outputs))
            }
            Expr::Call1(f, a) => f.apply(a.eval(x, inputs, outputs)),
            Expr::Call2(f, a, b) => f.apply(a.eval(x, inputs, outputs), b.eval(x, inputs, outputs)),
        }
    }

    /// Calls `visit` on every variable reference, for validation and dependency order.
    pub fn for_each_reference(&self, visit: &mut impl FnMut(&Expr)) {
        match self {
            Expr::Number(_) | Expr::X => {}
            Expr::Input(_) | Expr::Output(_) => visit(self),
            Expr::Neg(e) | Expr::Call1(_, e) => e.for_each_reference(visit),
            Expr::Binary(_, a, b) | Expr::Call2(_, a, b) => {
                a.for_each_reference(visit);
                b.for_each_reference(visit);
            }
        }
    }
}
