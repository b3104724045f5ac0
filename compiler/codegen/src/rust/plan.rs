//! The specialised program behind a generated module: a fuzzy system reduced to the
//! operations the generated code performs, in the order it performs them.
//!
//! Lowering to a plan is where every unsupported feature is refused, with a message that
//! names it, so that code is never generated for semantics it would get wrong. The plan
//! is generic over the number type: it is built with `f64` constants (the engine's own
//! values, including the sampled membership tables of integral outputs, computed by the
//! runtime's term functions) and then quantised once, so that the emitter prints exactly
//! the constants the in-process model computes with.

pub mod cells;
pub mod fixed_exact;
pub mod sampled;
pub mod unrolled;

use super::arith::ConstantError;
use fcl_runtime::fuzzy::exact::Polyline;
use fcl_runtime::fuzzy::exact_pairwise::{PairwiseTerms, Slot};
use fcl_runtime::fuzzy::{
    Activation, Antecedent, Defuzzifier, FuzzySystem, Hedge, InputVariable, NamedTerm, Rule,
    RuleBlock, SNorm, TNorm, Term, TermContext, VariableRef, WeightedKind,
};

/// A feature the Rust backend does not generate code for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unsupported(pub String);

impl std::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Unsupported {}

fn unsupported<T>(what: impl Into<String>) -> Result<T, Unsupported> {
    Err(Unsupported(what.into()))
}

/// A piecewise-linear membership shape with its constants.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape<T> {
    /// `triangle(x, a, b, c)`.
    Triangle(T, T, T),
    /// `trapezoid(x, a, b, c, d)`.
    Trapezoid(T, T, T, T),
    /// `rectangle(x, start, end)`.
    Rectangle(T, T),
    /// `ramp(x, start, end)`.
    Ramp(T, T),
    /// `discrete(x, points)`.
    Discrete(Vec<(T, T)>),
}

/// An input term: its shape and, when not 1, fuzzylite's height factor.
#[derive(Clone, Debug, PartialEq)]
pub struct InputTerm<T> {
    /// The term's name, for comments.
    pub name: String,
    /// The shape.
    pub shape: Shape<T>,
    /// The height factor, `None` for 1.
    pub height: Option<T>,
}

/// An input variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Input<T> {
    /// Its name.
    pub name: String,
    /// Its range.
    pub min: T,
    /// Its range.
    pub max: T,
    /// Clamp into the range first (`lock_range`).
    pub clamp: bool,
    /// The terms.
    pub terms: Vec<InputTerm<T>>,
}

/// A hedge the generated code applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanHedge {
    /// `1 - x`.
    Not,
    /// `x²`.
    Very,
}

/// A rule's condition over input memberships.
#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    /// Membership of `term` of `input`, hedges applied last to first.
    Is {
        /// The input.
        input: usize,
        /// The term.
        term: usize,
        /// Hedges as written.
        hedges: Vec<PlanHedge>,
    },
    /// Conjunction.
    And(TNorm, Box<Cond>, Box<Cond>),
    /// Disjunction.
    Or(SNorm, Box<Cond>, Box<Cond>),
    /// `1 - a`.
    Not(Box<Cond>),
}

/// How a rule's degree is compared with 0 to decide whether the rule fires: its rule
/// block's activation. The two differ only for degrees in `(0, 1e-6)` (a product of two
/// small memberships, an input just inside a term's support): fuzzylite 6 drops them,
/// pyfuzzylite 8 fires them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FiringTest {
    /// `d > 0` beyond fuzzylite's 1e-6 tolerance (`General`, fuzzylite 6): the prelude's
    /// `fires`.
    Tolerant,
    /// `d > 0` compared exactly (`GeneralExact`, pyfuzzylite 8's `General`): the float
    /// prelude's `fires_exact`; in fixed point the same `fires`, whose `d > 0` on the
    /// integer is already exact (see `prelude_fixed.rs`).
    Exact,
}

impl FiringTest {
    /// The test of a rule block's activation, or `None` for the activations the
    /// backends do not generate.
    fn of(activation: Activation) -> Option<FiringTest> {
        match activation {
            Activation::General => Some(FiringTest::Tolerant),
            Activation::GeneralExact => Some(FiringTest::Exact),
            _ => None,
        }
    }
}

/// The name the FCL `ACTIVATION` setting gives an activation, for messages.
fn activation_name(activation: Activation) -> &'static str {
    match activation {
        Activation::General => "General",
        Activation::GeneralExact => "GeneralExact",
        Activation::Proportional => "Proportional",
        Activation::Threshold { .. } => "Threshold",
        Activation::First { .. } => "First",
        Activation::Last { .. } => "Last",
        Activation::Lowest { .. } => "Lowest",
        Activation::Highest { .. } => "Highest",
    }
}

/// A rule: condition, weight, and the `(output, term)` pairs it concludes.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanRule<T> {
    /// The condition.
    pub cond: Cond,
    /// Whether the degree must exceed 0 beyond the tolerance or exactly to fire (the
    /// rule block's activation; rules of several blocks are merged into one list).
    pub firing: FiringTest,
    /// The weight, `None` for 1.
    pub weight: Option<T>,
    /// The consequents.
    pub consequents: Vec<(usize, usize)>,
    /// The `(input, term)` whose zero membership makes the rule's degree zero, when there
    /// is one (a conjunction under min or product of propositions whose hedges keep 0).
    pub guard: Option<(usize, usize)>,
}

/// A term's sampled memberships over the samples `start..start + values.len()`, the
/// only ones that are not zero.
#[derive(Clone, Debug, PartialEq)]
pub struct Row<T> {
    /// First non-zero sample.
    pub start: usize,
    /// The memberships.
    pub values: Vec<T>,
}

/// A Takagi-Sugeno consequent value.
#[derive(Clone, Debug, PartialEq)]
pub enum TsValue<T> {
    /// A constant.
    Constant(T),
    /// `sum c_i x_i (+ c)`: coefficients zipped with the inputs, then the constant.
    Linear(Vec<T>, Option<T>),
}

/// How an output becomes a number.
#[derive(Clone, Debug, PartialEq)]
pub enum Method<T> {
    /// The engine's sampled centre of gravity under maximum aggregation.
    Centroid {
        /// Minimum clips, product scales.
        implication: TNorm,
        /// The sample points.
        xs: Vec<T>,
        /// Per term, its non-zero samples (`None` when it is zero at every sample).
        rows: Vec<Option<Row<T>>>,
    },
    /// The engine's analytic centre of gravity (`COG_EXACT`) of the piecewise-linear
    /// aggregate under maximum aggregation.
    ExactCentroid {
        /// Minimum clips, product scales.
        implication: TNorm,
        /// Per term, its polyline over the output range (the engine's
        /// `Polyline::of_term`: the support and its bounding zeros), `None` when the term
        /// is zero throughout.
        polylines: Vec<Option<Vec<(T, T)>>>,
        /// The most vertices the implied polylines of all terms can have together: the
        /// size of the generated vertex buffer.
        capacity: usize,
        /// Whether the terms overlap only their neighbours ([`overlaps_only_neighbours`]),
        /// so the generated code integrates the chain of consecutive pairs instead of
        /// sweeping all activated terms at once.
        chain: bool,
        /// Under the minimum, when every term is a trapezoid and neighbours overlap only
        /// on the left one's falling and the right one's rising edge: per term, in order,
        /// the engine's exact_pairwise slot (its trapezoid, and its lens with the previous
        /// term), for the closed-form centroid.
        pairwise: Option<Vec<Slot<T>>>,
    },
    /// The analytic centroid in fixed point: a `COG_EXACT` partition scaled by the range
    /// analysis of [`fixed_exact`] (integer constants, the same in every fixed-point
    /// type, so quantisation copies it).
    FixedExact(fixed_exact::FixedExact),
    /// Weighted average or sum of Takagi-Sugeno values.
    Weighted {
        /// Average (divide by the sum of degrees) or sum.
        average: bool,
        /// Per term, its value.
        values: Vec<TsValue<T>>,
    },
}

/// An output variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Output<T> {
    /// Its name.
    pub name: String,
    /// Its range.
    pub min: T,
    /// Its range.
    pub max: T,
    /// Clamp the result into the range (`lock_range`).
    pub clamp: bool,
    /// The value when no rule fired.
    pub default: T,
    /// Its terms' names, for comments.
    pub terms: Vec<String>,
    /// Defuzzification.
    pub method: Method<T>,
}

/// The whole specialised program.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan<T> {
    /// The function block's name.
    pub name: String,
    /// Inputs in order.
    pub inputs: Vec<Input<T>>,
    /// Outputs in order.
    pub outputs: Vec<Output<T>>,
    /// Rules in evaluation order.
    pub rules: Vec<PlanRule<T>>,
    /// The per-cell plan, when the system qualifies ([`cells`]).
    pub cells: Option<Box<cells::CellPlan<T>>>,
}

impl Plan<f64> {
    /// Reduces a validated system to a plan, or names the first feature that the
    /// generated code would not reproduce.
    pub fn lower(system: &FuzzySystem) -> Result<Plan<f64>, Unsupported> {
        system
            .validate()
            .map_err(|e| Unsupported(format!("invalid system: {e}")))?;
        let inputs = system
            .inputs
            .iter()
            .map(input)
            .collect::<Result<Vec<_>, _>>()?;
        let mut rules = Vec::new();
        let mut implication: Vec<Option<TNorm>> = vec![None; system.outputs.len()];
        for block in system.rule_blocks.iter().filter(|b| b.enabled) {
            let Some(firing) = FiringTest::of(block.activation) else {
                return unsupported(format!(
                    "rule block `{}`: activation {} (generated: General, and GeneralExact, \
                     pyfuzzylite 8's General)",
                    block.name,
                    activation_name(block.activation)
                ));
            };
            for rule in block.rules.iter().filter(|r| r.enabled) {
                let cond = cond(block.conjunction, block.disjunction, &rule.antecedent)?;
                let consequents = consequents(system, block, rule, &mut implication)?;
                let guard = guard(&cond);
                rules.push(PlanRule {
                    cond,
                    firing,
                    weight: (rule.weight != 1.0).then_some(rule.weight),
                    consequents,
                    guard,
                });
            }
        }
        let outputs = system
            .outputs
            .iter()
            .zip(&implication)
            .map(|(o, imp)| output(system, o, *imp))
            .collect::<Result<Vec<_>, _>>()?;
        // Maximum aggregation is order-free, so when every output aggregates by maximum
        // the rules may be grouped by their guard; weighted sums keep the source order
        // (floating-point addition is not associative).
        if outputs.iter().all(|o| {
            matches!(
                o.method,
                Method::Centroid { .. } | Method::ExactCentroid { .. } | Method::FixedExact(_)
            )
        }) {
            rules.sort_by_key(|r| r.guard.map_or((usize::MAX, 0), |g| g));
        }
        let cells = cells::CellPlan::build(system, &rules, &outputs, widen).map(Box::new);
        Ok(Plan {
            name: system.name.clone(),
            inputs,
            outputs,
            rules,
            cells,
        })
    }
}

/// An enabled input with its terms.
fn input(v: &InputVariable) -> Result<Input<f64>, Unsupported> {
    if !v.enabled {
        return unsupported(format!("disabled input `{}`", v.name));
    }
    let terms = v
        .terms
        .iter()
        .map(|t| input_term(&v.name, t))
        .collect::<Result<_, _>>()?;
    Ok(Input {
        name: v.name.clone(),
        min: v.min,
        max: v.max,
        clamp: v.lock_range,
        terms,
    })
}

/// A rule's consequents as (output, term), refused for hedges or a disabled output; an
/// integral output records `block`'s implication in `implication`, which every block
/// concluding on it must share.
fn consequents(
    system: &FuzzySystem,
    block: &RuleBlock,
    rule: &Rule,
    implication: &mut [Option<TNorm>],
) -> Result<Vec<(usize, usize)>, Unsupported> {
    let mut out = Vec::new();
    for c in &rule.consequents {
        if !c.hedges.is_empty() {
            return unsupported(format!(
                "rule block `{}`: hedges on a consequent",
                block.name
            ));
        }
        let output = &system.outputs[c.output];
        if !output.enabled {
            return unsupported(format!("disabled output `{}`", output.name));
        }
        if output.defuzzifier.is_integral() {
            let imp = block.implication;
            match implication[c.output] {
                Some(prev) if Some(prev) != imp => {
                    return unsupported(format!(
                        "output `{}`: rule blocks with different implications",
                        output.name
                    ));
                }
                _ => implication[c.output] = imp,
            }
        }
        out.push((c.output, c.term));
    }
    Ok(out)
}

impl<T: Copy + std::fmt::Debug> Plan<T> {
    /// A rule as source-like text (`IF e IS NB AND ec IS ZE THEN dKp IS PB`), for the
    /// comment beside the code that evaluates it.
    pub fn rule_text(&self, rule: &PlanRule<T>) -> String {
        let then: Vec<String> = rule
            .consequents
            .iter()
            .map(|&(o, t)| {
                let out = &self.outputs[o];
                format!("{} IS {}", out.name, out.terms[t])
            })
            .collect();
        let weight = rule
            .weight
            .map_or(String::new(), |w| format!(" WITH {w:?}"));
        format!(
            "IF {} THEN {}{weight}",
            self.cond_text(&rule.cond),
            then.join(", ")
        )
    }

    fn cond_text(&self, c: &Cond) -> String {
        match c {
            Cond::Is {
                input,
                term,
                hedges,
            } => {
                let v = &self.inputs[*input];
                let h: String = hedges
                    .iter()
                    .map(|h| match h {
                        PlanHedge::Not => "not ",
                        PlanHedge::Very => "very ",
                    })
                    .collect();
                format!("{} IS {h}{}", v.name, v.terms[*term].name)
            }
            Cond::And(_, l, r) => format!("{} AND {}", self.cond_text(l), self.cond_text(r)),
            Cond::Or(_, l, r) => format!("({} OR {})", self.cond_text(l), self.cond_text(r)),
            Cond::Not(e) => format!("NOT ({})", self.cond_text(e)),
        }
    }
}

/// The quantisation of one constant, naming where it stands when it fails.
type Quantise<'a, U> = dyn Fn(f64, &str) -> Result<U, Unsupported> + 'a;

impl Plan<f64> {
    /// The same plan with every constant mapped by `q` (quantisation to a number type);
    /// `q` fails on a constant the number type cannot represent.
    pub fn map<U>(
        &self,
        q: &impl Fn(f64) -> Result<U, ConstantError>,
    ) -> Result<Plan<U>, Unsupported> {
        let q = |v: f64, what: &str| q(v).map_err(|e| Unsupported(format!("{what}: {e}")));
        let inputs = self
            .inputs
            .iter()
            .map(|v| v.map(&q))
            .collect::<Result<_, Unsupported>>()?;
        let outputs = self
            .outputs
            .iter()
            .map(|o| o.map(&q))
            .collect::<Result<_, Unsupported>>()?;
        let rules = self
            .rules
            .iter()
            .map(|r| {
                Ok(PlanRule {
                    cond: r.cond.clone(),
                    firing: r.firing,
                    weight: r.weight.map(|w| q(w, "rule weight")).transpose()?,
                    consequents: r.consequents.clone(),
                    guard: r.guard,
                })
            })
            .collect::<Result<_, Unsupported>>()?;
        Ok(Plan {
            name: self.name.clone(),
            inputs,
            outputs,
            rules,
            cells: self
                .cells
                .as_ref()
                .and_then(|c| c.map(|v| q(v, "cell break")))
                .map(Box::new),
        })
    }
}

impl Input<f64> {
    /// The input with its range and terms mapped by `q` ([`Plan::map`]).
    fn map<U>(&self, q: &Quantise<'_, U>) -> Result<Input<U>, Unsupported> {
        let at = format!("input `{}`", self.name);
        let terms = self
            .terms
            .iter()
            .map(|t| {
                let at = format!("{at} term `{}`", t.name);
                Ok(InputTerm {
                    name: t.name.clone(),
                    shape: t.shape.map(q, &at)?,
                    height: t.height.map(|h| q(h, &at)).transpose()?,
                })
            })
            .collect::<Result<_, Unsupported>>()?;
        Ok(Input {
            name: self.name.clone(),
            min: q(self.min, &at)?,
            max: q(self.max, &at)?,
            clamp: self.clamp,
            terms,
        })
    }
}

impl Shape<f64> {
    /// The shape with its points mapped by `q` ([`Plan::map`]); `at` names the term.
    fn map<U>(&self, q: &Quantise<'_, U>, at: &str) -> Result<Shape<U>, Unsupported> {
        Ok(match self {
            Shape::Triangle(a, b, c) => Shape::Triangle(q(*a, at)?, q(*b, at)?, q(*c, at)?),
            Shape::Trapezoid(a, b, c, d) => {
                Shape::Trapezoid(q(*a, at)?, q(*b, at)?, q(*c, at)?, q(*d, at)?)
            }
            Shape::Rectangle(s, e) => Shape::Rectangle(q(*s, at)?, q(*e, at)?),
            Shape::Ramp(s, e) => Shape::Ramp(q(*s, at)?, q(*e, at)?),
            Shape::Discrete(p) => Shape::Discrete(points(p, q, at)?),
        })
    }
}

/// Points `(x, y)` mapped by `q` ([`Plan::map`]); `at` names where they stand.
fn points<U>(p: &[(f64, f64)], q: &Quantise<'_, U>, at: &str) -> Result<Vec<(U, U)>, Unsupported> {
    p.iter().map(|&(x, y)| Ok((q(x, at)?, q(y, at)?))).collect()
}

impl Output<f64> {
    /// The output with its range, default and method mapped by `q` ([`Plan::map`]).
    fn map<U>(&self, q: &Quantise<'_, U>) -> Result<Output<U>, Unsupported> {
        let at = format!("output `{}`", self.name);
        Ok(Output {
            name: self.name.clone(),
            min: q(self.min, &at)?,
            max: q(self.max, &at)?,
            clamp: self.clamp,
            default: q(self.default, &format!("{at} DEFAULT"))?,
            terms: self.terms.clone(),
            method: self.method.map(q, &at)?,
        })
    }
}

impl Method<f64> {
    /// The defuzzifier with its constants mapped by `q` ([`Plan::map`]); `at` names the
    /// output.
    fn map<U>(&self, q: &Quantise<'_, U>, at: &str) -> Result<Method<U>, Unsupported> {
        Ok(match self {
            Method::Centroid {
                implication,
                xs,
                rows,
            } => Method::Centroid {
                implication: *implication,
                xs: xs.iter().map(|&x| q(x, at)).collect::<Result<_, _>>()?,
                rows: rows
                    .iter()
                    .map(|r| {
                        r.as_ref()
                            .map(|r| {
                                Ok(Row {
                                    start: r.start,
                                    values: r.values.iter().map(|&v| q(v, at)).collect::<Result<
                                        _,
                                        Unsupported,
                                    >>(
                                    )?,
                                })
                            })
                            .transpose()
                    })
                    .collect::<Result<_, Unsupported>>()?,
            },
            Method::ExactCentroid {
                implication,
                polylines,
                capacity,
                chain,
                pairwise,
            } => Method::ExactCentroid {
                chain: *chain,
                pairwise: pairwise
                    .as_ref()
                    .map(|shapes| {
                        shapes
                            .iter()
                            .map(|slot| slot.try_map(|v| q(v, at)))
                            .collect::<Result<Vec<_>, Unsupported>>()
                    })
                    .transpose()?,
                implication: *implication,
                polylines: polylines
                    .iter()
                    .map(|p| p.as_ref().map(|p| points(p, q, at)).transpose())
                    .collect::<Result<_, Unsupported>>()?,
                capacity: *capacity,
            },
            Method::FixedExact(fixed) => Method::FixedExact(fixed.clone()),
            Method::Weighted { average, values } => Method::Weighted {
                average: *average,
                values: values
                    .iter()
                    .map(|v| {
                        Ok(match v {
                            TsValue::Constant(c) => TsValue::Constant(q(*c, at)?),
                            TsValue::Linear(cs, c) => TsValue::Linear(
                                cs.iter().map(|&c| q(c, at)).collect::<Result<_, _>>()?,
                                c.map(|c| q(c, at)).transpose()?,
                            ),
                        })
                    })
                    .collect::<Result<_, Unsupported>>()?,
            },
        })
    }
}

/// A zero interval's end moved outward (`upper`: up) by a millionth of its magnitude,
/// far more than `f32` rounding moves it (and than the rounding of `x - a` in `f32`
/// against the terms' 1e-6 tolerance), so that the per-cell listing of terms that can be
/// non-zero stays true for the quantised terms; infinite and zero ends stay.
fn widen(v: f64, upper: bool) -> f64 {
    let m = 1e-6 * v.abs();
    if upper { v + m } else { v - m }
}

fn input_term(var: &str, t: &NamedTerm) -> Result<InputTerm<f64>, Unsupported> {
    if t.has_variable_parameters() {
        return unsupported(format!(
            "input `{var}` term `{}`: its parameters follow input variables (jFuzzyLogic's \
             on-line parameters); the Rust and C backends generate terms of constant \
             parameters (the table backend samples such systems)",
            t.name
        ));
    }
    let shape = match &t.term {
        Term::Triangle { a, b, c } => Shape::Triangle(*a, *b, *c),
        Term::Trapezoid { a, b, c, d } => Shape::Trapezoid(*a, *b, *c, *d),
        Term::Rectangle { start, end } => Shape::Rectangle(*start, *end),
        Term::Ramp { start, end } => Shape::Ramp(*start, *end),
        Term::Discrete { points } => Shape::Discrete(points.clone()),
        other => {
            return unsupported(format!(
                "input `{var}` term `{}`: {} terms (the Rust backend generates \
                 piecewise-linear input terms: Triangle, Trapezoid, Rectangle, Ramp, Discrete)",
                t.name,
                other.kind_name()
            ));
        }
    };
    Ok(InputTerm {
        name: t.name.clone(),
        shape,
        height: (t.height != 1.0).then_some(t.height),
    })
}

fn cond(and: Option<TNorm>, or: Option<SNorm>, a: &Antecedent) -> Result<Cond, Unsupported> {
    Ok(match a {
        Antecedent::Proposition(p) => {
            let VariableRef::Input(input) = p.variable else {
                return unsupported("a proposition about an output variable (chained blocks)");
            };
            let Some(term) = p.term else {
                return unsupported("the `any` hedge");
            };
            let hedges = p
                .hedges
                .iter()
                .map(|h| match h {
                    Hedge::Not => Ok(PlanHedge::Not),
                    Hedge::Very => Ok(PlanHedge::Very),
                    other => unsupported(format!("the `{other:?}` hedge (generated: not, very)")),
                })
                .collect::<Result<_, _>>()?;
            Cond::Is {
                input,
                term,
                hedges,
            }
        }
        Antecedent::And(l, r) => {
            let norm = and.expect("validated: `and` has a conjunction");
            if !matches!(norm, TNorm::Minimum | TNorm::AlgebraicProduct) {
                return unsupported(format!(
                    "conjunction {norm:?} (generated: Minimum, AlgebraicProduct)"
                ));
            }
            Cond::And(
                norm,
                Box::new(cond(and, or, l)?),
                Box::new(cond(and, or, r)?),
            )
        }
        Antecedent::Or(l, r) => {
            let norm = or.expect("validated: `or` has a disjunction");
            if !matches!(norm, SNorm::Maximum | SNorm::AlgebraicSum) {
                return unsupported(format!(
                    "disjunction {norm:?} (generated: Maximum, AlgebraicSum)"
                ));
            }
            Cond::Or(
                norm,
                Box::new(cond(and, or, l)?),
                Box::new(cond(and, or, r)?),
            )
        }
        Antecedent::Not(e) => Cond::Not(Box::new(cond(and, or, e)?)),
    })
}

/// The first proposition of a conjunction whose zero forces the whole degree to zero.
fn guard(c: &Cond) -> Option<(usize, usize)> {
    match c {
        Cond::Is {
            input,
            term,
            hedges,
        } if hedges.iter().all(|h| *h == PlanHedge::Very) => Some((*input, *term)),
        Cond::And(_, l, _) => guard(l),
        _ => None,
    }
}

fn output(
    system: &FuzzySystem,
    o: &fcl_runtime::fuzzy::OutputVariable,
    implication: Option<TNorm>,
) -> Result<Output<f64>, Unsupported> {
    let at = format!("output `{}`", o.name);
    if !o.enabled {
        return unsupported(format!("disabled {at}"));
    }
    if o.lock_previous {
        return unsupported(format!(
            "{at}: lock-previous (the generated `evaluate` keeps no state)"
        ));
    }
    let method = match o.defuzzifier {
        Defuzzifier::Centroid { resolution } => sampled_centroid(o, implication, resolution, &at)?,
        Defuzzifier::ExactCentroid => exact_centroid(o, implication)?,
        Defuzzifier::WeightedAverage { kind } | Defuzzifier::WeightedSum { kind } => {
            weighted(system, o, kind, &at)?
        }
        other => {
            return unsupported(format!(
                "{at}: the {other:?} defuzzifier (generated: sampled Centroid, \
                 WeightedAverage, WeightedSum)"
            ));
        }
    };
    Ok(Output {
        name: o.name.clone(),
        min: o.min,
        max: o.max,
        clamp: o.lock_range,
        default: o.default,
        terms: o.terms.iter().map(|t| t.name.clone()).collect(),
        method,
    })
}

/// The sampled centroid of output `o` (`at` names it): its samples' positions and, per
/// term, the row of its non-zero memberships there; refused for what the generated sums
/// do not do (another aggregation, an infinite range, another implication, more than
/// 16 384 samples, a term that is not a membership function).
fn sampled_centroid(
    o: &fcl_runtime::fuzzy::OutputVariable,
    implication: Option<TNorm>,
    resolution: usize,
    at: &str,
) -> Result<Method<f64>, Unsupported> {
    if o.aggregation != Some(SNorm::Maximum) {
        return unsupported(format!(
            "{at}: aggregation {:?} under the centroid (generated: Maximum)",
            o.aggregation
        ));
    }
    if !(o.min.is_finite() && o.max.is_finite()) {
        return unsupported(format!("{at}: an infinite range under the centroid"));
    }
    let implication = implication.unwrap_or(TNorm::Minimum);
    if !matches!(implication, TNorm::Minimum | TNorm::AlgebraicProduct) {
        return unsupported(format!(
            "{at}: implication {implication:?} (generated: Minimum, AlgebraicProduct)"
        ));
    }
    if resolution > 1 << 14 {
        return unsupported(format!(
            "{at}: centroid resolution {resolution} above 16384"
        ));
    }
    let dx = (o.max - o.min) / resolution as f64;
    let xs: Vec<f64> = (0..resolution)
        .map(|i| o.min + (i as f64 + 0.5) * dx)
        .collect();
    let mut rows = Vec::new();
    for t in &o.terms {
        if matches!(
            t.term,
            Term::Constant { .. } | Term::Linear { .. } | Term::Function { .. }
        ) {
            return unsupported(format!(
                "{at} term `{}`: a {} term under the centroid",
                t.name,
                t.term.kind_name()
            ));
        }
        let values: Vec<f64> = xs
            .iter()
            .map(|&x| t.membership(x, TermContext::EMPTY))
            .collect();
        let first = values.iter().position(|&m| m != 0.0);
        let last = values.iter().rposition(|&m| m != 0.0);
        rows.push(match (first, last) {
            (Some(f), Some(l)) => Some(Row {
                start: f,
                values: values[f..=l].to_vec(),
            }),
            _ => None,
        });
    }
    Ok(Method::Centroid {
        implication,
        xs,
        rows,
    })
}

/// The weighted average or sum of output `o` (`at` names it): each term's constant or
/// linear value over the `system`'s inputs; refused for another weighting or term kind.
fn weighted(
    system: &FuzzySystem,
    o: &fcl_runtime::fuzzy::OutputVariable,
    kind: WeightedKind,
    at: &str,
) -> Result<Method<f64>, Unsupported> {
    if !matches!(kind, WeightedKind::Automatic | WeightedKind::TakagiSugeno) {
        return unsupported(format!(
            "{at}: {kind:?} weighting (generated: Takagi-Sugeno)"
        ));
    }
    let values = o
        .terms
        .iter()
        .map(|t| match &t.term {
            Term::Constant { value } => Ok(TsValue::Constant(*value)),
            Term::Linear { coefficients } => {
                let n = system.inputs.len();
                let zipped = coefficients.iter().take(n).copied().collect();
                let constant =
                    (coefficients.len() > n).then(|| coefficients[coefficients.len() - 1]);
                Ok(TsValue::Linear(zipped, constant))
            }
            other => unsupported(format!(
                "{at} term `{}`: a {} term under a weighted defuzzifier \
                 (generated: Constant, Linear)",
                t.name,
                other.kind_name()
            )),
        })
        .collect::<Result<_, _>>()?;
    Ok(Method::Weighted {
        average: matches!(o.defuzzifier, Defuzzifier::WeightedAverage { .. }),
        values,
    })
}

/// The analytic centroid of an output: its terms' polylines, computed by the engine's
/// own `Polyline::of_term`, so that the generated code integrates the same vertices.
fn exact_centroid(
    o: &fcl_runtime::fuzzy::OutputVariable,
    implication: Option<TNorm>,
) -> Result<Method<f64>, Unsupported> {
    let at = format!("output `{}`", o.name);
    if o.aggregation != Some(SNorm::Maximum) {
        return unsupported(format!(
            "{at}: aggregation {:?} under COG_EXACT (generated: Maximum)",
            o.aggregation
        ));
    }
    if !(o.min.is_finite() && o.max.is_finite()) {
        return unsupported(format!("{at}: an infinite range under COG_EXACT"));
    }
    let implication = implication.unwrap_or(TNorm::Minimum);
    if !matches!(implication, TNorm::Minimum | TNorm::AlgebraicProduct) {
        return unsupported(format!(
            "{at}: implication {implication:?} under COG_EXACT (generated: Minimum, \
             AlgebraicProduct)"
        ));
    }
    let mut polylines = Vec::new();
    let mut term_polylines = Vec::new();
    let mut capacity = 0;
    for t in &o.terms {
        let Some(p) = Polyline::of_term(t, o.min, o.max) else {
            return unsupported(format!(
                "{at} term `{}`: a {} term under COG_EXACT (piecewise-linear terms only)",
                t.name,
                t.term.kind_name()
            ));
        };
        // The minimum adds at most one crossing of the cap per segment.
        capacity += 2 * p.points.len();
        polylines.push((!p.points.is_empty()).then(|| p.points.clone()));
        term_polylines.push(p);
    }
    let chain = overlaps_only_neighbours(&polylines);
    // In chain order the engine's position order is the term order.
    let pairwise = if chain && implication == TNorm::Minimum {
        PairwiseTerms::build(&term_polylines)
            .and_then(|pw| pw.in_term_order().map(<[Slot]>::to_vec))
    } else {
        None
    };
    Ok(Method::ExactCentroid {
        pairwise,
        implication,
        polylines,
        capacity,
        chain,
    })
}

/// Whether, in term order, the terms' supports (first to last vertex) start and end no
/// earlier than the previous term's, and each ends where the term after next starts or
/// before: then any two activated terms that are consecutive among the activated ones
/// overlap at most with each other, which the chain centroid relies on. A term zero
/// throughout has no support and does not take part. Rounding to `f32` keeps the
/// comparisons (it is monotonic).
fn overlaps_only_neighbours(polylines: &[Option<Vec<(f64, f64)>>]) -> bool {
    let supports: Vec<(f64, f64)> = polylines
        .iter()
        .flatten()
        .filter_map(|p| Some((p.first()?.0, p.last()?.0)))
        .collect();
    let ordered = supports
        .windows(2)
        .all(|w| w[0].0 <= w[1].0 && w[0].1 <= w[1].1);
    ordered && supports.windows(3).all(|w| w[0].1 <= w[2].0)
}
