//! `COMPARE name ... END_COMPARE` → [`CompareSpec`]: several TUNE blocks tuned under one
//! set of rules, so that their optima can be compared fairly.
//!
//! ```text
//! COMPARE equal_effort
//!   TUNES := (pid_tune, fuzzy_pid_tune);   (* each TUNE block holds only its VARY lines *)
//!   EXPERIMENT := tune_runs;  SEEDS := (2018, 2019);
//!   MINIMIZE RMS(vertical) / PASSIVE;
//!   SUBJECT_TO RMS(deflection) <= 1.1 * PASSIVE;
//!   MAX_ITERATIONS := 12;
//!   STARTS := 3;  START_SEED := 7;         (* multi-start: the written start + 2 LHS points *)
//!   START fuzzy_pid_tune FROM pid_tune;    (* also from the PID's optimum *)
//!   VALIDATION_SEEDS := (1, 2, 3, 4);  VALIDATION_DURATION := 120 s;
//! END_COMPARE
//! ```
//!
//! Every TUNE setting and statement but VARY written in the COMPARE block belongs to each
//! TUNE block it lists (the TUNE blocks are lowered with them, [`shared_items`]), so that the
//! scenarios, the objective, the constraints and the solver's budget are the same for every
//! controller by construction; a TUNE block that sets one of them itself is a
//! `duplicate-key` error.

// Diagnostics are the cold path and are returned by value throughout the compiler.
#![allow(clippy::result_large_err)]

mod gains;
pub mod lq_limit;
pub mod run;
pub mod starts;
pub mod validation;

use fcl_compiler::units::Dimension;
use fcl_lang::ast::{DataBlock, DataItem, Expr, File, Ident, Span, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_lang::suggest::closest;

use super::block::{TuneSpec, TunedParameter};
use fcl_experiment::block::{Keys, ok};
use fcl_experiment::values::{ident, list, positive, whole_number};

/// A COMPARE block's own keys (not handed to its TUNE blocks).
const OWN: [&str; 6] = [
    "TUNES",
    "STARTS",
    "START_SEED",
    "START",
    "VALIDATION_SEEDS",
    "VALIDATION_DURATION",
];

/// A COMPARE block's own keys, then every TUNE key but VARY (shared with its TUNE blocks):
/// derived from [`super::block::KEYS`], so a key the TUNE block gains is shared at once.
pub const KEYS: &[&str] = &SHARED_KEYS;

/// [`KEYS`] as an array (its length is fixed at compile time).
const SHARED_KEYS: [&str; OWN.len() + super::block::KEYS.len() - 1] = own_then_tune_keys();

/// [`OWN`], then [`super::block::KEYS`] without `VARY` (a compile error unless the TUNE
/// keys hold `VARY` exactly once).
const fn own_then_tune_keys() -> [&'static str; OWN.len() + super::block::KEYS.len() - 1] {
    let tune = super::block::KEYS;
    let mut out = [""; OWN.len() + super::block::KEYS.len() - 1];
    let mut i = 0;
    while i < OWN.len() {
        out[i] = OWN[i];
        i += 1;
    }
    let (mut j, mut k) = (0, OWN.len());
    while j < tune.len() {
        if !tune[j].eq_ignore_ascii_case("VARY") {
            assert!(k < out.len(), "the TUNE keys hold VARY more than once");
            out[k] = tune[j];
            k += 1;
        }
        j += 1;
    }
    assert!(k == out.len(), "the TUNE keys do not hold VARY");
    out
}

/// The number of validation seeds when `VALIDATION_SEEDS` is not written.
pub const DEFAULT_VALIDATION_SEEDS: u64 = 8;

/// The validation runs' length, as a multiple of the experiment's DURATION, when
/// `VALIDATION_DURATION` is not written.
pub const DEFAULT_VALIDATION_LENGTH: f64 = 4.0;

/// A lowered COMPARE block.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareSpec {
    /// The block's name.
    pub name: String,
    /// The compared TUNE blocks, as indices into the file's lowered TUNE blocks, in
    /// `TUNES` order (the order they are tuned in).
    pub tunes: Vec<usize>,
    /// SQP runs per controller: the written (or nested) start, then Latin-hypercube points.
    pub starts: usize,
    /// The seed of the Latin-hypercube start points.
    pub start_seed: u64,
    /// Per entry of `tunes`: the entry (an earlier one) whose optimum it also starts from.
    pub start_from: Vec<Option<usize>>,
    /// The seeds of the validation runs (none of them a tuning seed).
    pub validation_seeds: Vec<u64>,
    /// The validation runs' DURATION (s); DISCARD stays the experiment's.
    pub validation_duration: f64,
    /// Per entry of `tunes`: for a rule-table search with a nested start, the CONTROLLER
    /// settings of the block it starts from, located in its own controller (the gains the
    /// search runs at, and writes back); empty otherwise.
    pub gains: Vec<Vec<TunedParameter>>,
}

/// TUNE keys a COMPARE block does not share: a rule-table search's budget and seed belong
/// to its own TUNE block (the other blocks, over numbers, have no use for them).
const NOT_SHARED: [&str; 2] = ["EVALUATIONS", "SEARCH_SEED"];

/// The items of each COMPARE block of `file` that its TUNE blocks share, by TUNE name:
/// what [`block::lower`] lowers a listed TUNE block with.
pub fn shared_items(file: &File) -> Vec<(String, Vec<DataItem>)> {
    let mut out = Vec::new();
    for c in compare_blocks(file) {
        let shared: Vec<DataItem> = c
            .items
            .iter()
            .filter(|i| {
                // Only TUNE keys: the COMPARE block's own and unknown keys are reported by
                // its own lowering, as keys of a COMPARE block.
                let key = &item_key(i).name;
                !key.eq_ignore_ascii_case("VARY")
                    && !NOT_SHARED.iter().any(|k| k.eq_ignore_ascii_case(key))
                    && super::block::KEYS
                        .iter()
                        .any(|k| k.eq_ignore_ascii_case(key))
            })
            .cloned()
            .collect();
        let Some(DataItem::Setting(tunes)) = c
            .items
            .iter()
            .find(|i| item_key(i).name.eq_ignore_ascii_case("TUNES"))
        else {
            continue;
        };
        for v in list(&tunes.value) {
            if let Ok(name) = ident(v)
                && !out.iter().any(|(n, _)| n == &name.name)
            {
                out.push((name.name.clone(), shared.clone()));
            }
        }
    }
    out
}

/// The key checks of every COMPARE block of `file` (unknown, duplicate and dotted keys).
pub fn check_keys(file: &File) -> Vec<Diagnostic> {
    let mut diags = Vec::new();
    for c in compare_blocks(file) {
        Keys::new(c, KEYS, &mut diags).report_unknown(&mut diags);
    }
    diags
}

/// The TUNES entries of every COMPARE block of `file` that name no TUNE block of the file:
/// checked also when the TUNE blocks have errors, since a misspelt entry leaves its TUNE
/// block without the shared rules (and so with errors of its own).
pub fn check_names(file: &File) -> Vec<Diagnostic> {
    let mut diags = Vec::new();
    for c in compare_blocks(file) {
        let Some(DataItem::Setting(tunes)) = c
            .items
            .iter()
            .find(|i| item_key(i).name.eq_ignore_ascii_case("TUNES"))
        else {
            continue;
        };
        for name in list(&tunes.value).iter().filter_map(|v| ident(v).ok()) {
            let is_tune = file
                .data_blocks()
                .any(|b| b.kind.name.eq_ignore_ascii_case("TUNE") && b.name.name == name.name);
            if !is_tune {
                diags.push(unknown_tune(name, file));
            }
        }
    }
    diags
}

/// Lowers every COMPARE block of `file` against the file's lowered TUNE blocks `tunes`.
pub fn lower(file: &File, tunes: &[TuneSpec]) -> Result<Vec<CompareSpec>, Vec<Diagnostic>> {
    let mut diags = Vec::new();
    let mut out: Vec<CompareSpec> = Vec::new();
    let mut listed: Vec<(String, Span)> = Vec::new();
    for c in compare_blocks(file) {
        if let Some(spec) = lower_one(c, file, tunes, &mut listed, &mut diags) {
            out.push(spec);
        }
    }
    if diags.iter().any(Diagnostic::is_error) {
        Err(diags)
    } else {
        Ok(out)
    }
}

/// The COMPARE blocks of `file`.
fn compare_blocks(file: &File) -> impl Iterator<Item = &DataBlock> {
    file.data_blocks()
        .filter(|b| b.kind.name.eq_ignore_ascii_case("COMPARE"))
}

/// The key or keyword of a data item.
fn item_key(item: &DataItem) -> &Ident {
    match item {
        DataItem::Setting(s) => &s.key.segments[0],
        DataItem::Statement(s) => &s.keyword,
    }
}

/// Lowers one COMPARE block; `listed` collects the TUNE names of the blocks so far (a TUNE
/// block belongs to one comparison).
fn lower_one(
    c: &DataBlock,
    file: &File,
    tunes: &[TuneSpec],
    listed: &mut Vec<(String, Span)>,
    diags: &mut Vec<Diagnostic>,
) -> Option<CompareSpec> {
    let before = diags.len();
    let keys = Keys::new(c, KEYS, diags);
    keys.report_unknown(diags);
    let names = keys
        .require("TUNES", "the TUNE blocks to compare", diags)
        .and_then(|v| tune_names(v, file, tunes, listed, diags));
    let starts = keys.get("STARTS").map_or(Some(1), |v| {
        ok(whole_number(v), diags).and_then(|n| at_least_one(n, v, diags))
    });
    let start_seed = keys
        .get("START_SEED")
        .map_or(Some(1), |v| ok(whole_number(v), diags));
    let duration = keys
        .get("VALIDATION_DURATION")
        .map(|v| ok(positive(v, Dimension::TIME), diags));
    let validation_seeds = keys.get("VALIDATION_SEEDS").map(|v| {
        list(v)
            .iter()
            .map(|s| ok(whole_number(s), diags))
            .collect::<Option<Vec<u64>>>()
    });
    not_shared(&keys, diags);
    let names = names?;
    let start_from = start_from(&keys, &names, diags);
    if diags[before..].iter().any(Diagnostic::is_error) {
        return None;
    }
    let indices: Vec<usize> = names.iter().map(|(i, _)| *i).collect();
    let spans: Vec<Span> = names.iter().map(|(_, s)| *s).collect();
    let start_from = start_from?;
    let gains = gains::table_gains(file, tunes, &indices, &start_from, &spans, diags)?;
    let first = &tunes[indices[0]];
    let validation_seeds = match validation_seeds {
        Some(s) => validation_seeds_apart(s?, first, keys.get("VALIDATION_SEEDS"), diags)?,
        None => {
            let after = first
                .seeds
                .iter()
                .max()
                .copied()
                .unwrap_or(0)
                .saturating_add(1);
            (0..DEFAULT_VALIDATION_SEEDS)
                .map(|i| after.saturating_add(i))
                .collect()
        }
    };
    let validation_duration = match duration {
        Some(d) => d?,
        None => DEFAULT_VALIDATION_LENGTH * first.experiment.settings.duration,
    };
    Some(CompareSpec {
        name: c.name.name.clone(),
        tunes: indices,
        starts: starts? as usize,
        start_seed: start_seed?,
        start_from,
        validation_seeds,
        validation_duration,
        gains,
    })
}

/// `EVALUATIONS` or `SEARCH_SEED` written in a COMPARE block: an error (they go in the
/// rule-table TUNE block they bound and seed).
fn not_shared(keys: &Keys<'_>, diags: &mut Vec<Diagnostic>) {
    for key in NOT_SHARED {
        if let Some(s) = keys.setting(key) {
            diags.push(
                Diagnostic::error(
                    Code::ConflictingKeys,
                    format!("`{key}` belongs in the rule-table TUNE block"),
                    s.span,
                )
                .with_label("not shared by a COMPARE block")
                .with_note(
                    "a rule-table search's `EVALUATIONS` and `SEARCH_SEED` are set in its own \
                     TUNE block, next to its `VARY fb.output.TABLE`; the COMPARE block shares \
                     the SQP's `MAX_ITERATIONS` with the blocks over numbers",
                ),
            );
        }
    }
}

/// `n` when it is at least 1.
fn at_least_one(n: u64, v: &Value, diags: &mut Vec<Diagnostic>) -> Option<u64> {
    if n >= 1 {
        return Some(n);
    }
    diags.push(
        Diagnostic::error(Code::OutOfRange, "`STARTS` must be at least 1", v.span())
            .with_label("the number of SQP runs per controller"),
    );
    None
}

/// The validation seeds, none of which may be a tuning seed (validation is on fresh roads).
fn validation_seeds_apart(
    seeds: Vec<u64>,
    tune: &TuneSpec,
    at: Option<&Value>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<u64>> {
    let span = at.map_or_else(Span::default, Value::span);
    if seeds.len() < 2 {
        diags.push(
            Diagnostic::error(
                Code::OutOfRange,
                "validation needs at least two seeds",
                span,
            )
            .with_label("its errors are estimated across seeds"),
        );
        return None;
    }
    if let Some(s) = seeds.iter().find(|s| tune.seeds.contains(s)) {
        diags.push(
            Diagnostic::error(
                Code::CompareTunes,
                format!("validation seed {s} is also a tuning seed"),
                span,
            )
            .with_label("validation runs on roads not used for tuning")
            .with_note(format!("the tuning SEEDS are {:?}", tune.seeds)),
        );
        return None;
    }
    Some(seeds)
}

/// The TUNE blocks `TUNES := (...)` names, with each name's span: each defined once in
/// this file, listed once, in no other COMPARE block, and tuning its own controller.
fn tune_names(
    v: &Value,
    file: &File,
    tunes: &[TuneSpec],
    listed: &mut Vec<(String, Span)>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<(usize, Span)>> {
    let mut out: Vec<(usize, Span)> = Vec::new();
    let before = diags.len();
    for item in list(v) {
        let Some(name) = ok(ident(item), diags) else {
            continue;
        };
        let Some(i) = tunes.iter().position(|t| t.name == name.name) else {
            diags.push(unknown_tune(name, file));
            continue;
        };
        if let Some((_, first)) = listed.iter().find(|(n, _)| n == &name.name) {
            diags.push(
                Diagnostic::error(
                    Code::CompareTunes,
                    format!("TUNE `{}` is compared twice", name.name),
                    name.span,
                )
                .with_label("listed again here")
                .with_secondary(*first, "first listed here")
                .with_note("a TUNE block belongs to one comparison, whose rules it is tuned under"),
            );
            continue;
        }
        if let Some((j, at)) = out
            .iter()
            .find(|(j, _)| tuned(&tunes[*j]) == tuned(&tunes[i]))
        {
            diags.push(
                Diagnostic::error(
                    Code::CompareTunes,
                    format!(
                        "`{}` and `{}` tune the same controller `{}`",
                        tunes[*j].name,
                        name.name,
                        tuned(&tunes[i])
                    ),
                    name.span,
                )
                .with_label("tunes it again")
                .with_secondary(*at, "first tuned here")
                .with_note("each compared TUNE block varies a controller of its own"),
            );
            continue;
        }
        listed.push((name.name.clone(), name.span));
        out.push((i, name.span));
    }
    if out.is_empty() && diags.len() == before {
        diags.push(
            Diagnostic::error(Code::CompareTunes, "nothing to compare", v.span())
                .with_label("name the TUNE blocks: `TUNES := (pid_tune, fuzzy_tune);`"),
        );
    }
    (diags.len() == before).then_some(out)
}

/// The name of the controller a TUNE block tunes.
fn tuned(t: &TuneSpec) -> &str {
    &t.experiment.controllers[t.controller].name
}

/// A TUNES entry that names no TUNE block (of this file, or lowered without errors).
fn unknown_tune(name: &Ident, file: &File) -> Diagnostic {
    let blocks: Vec<&DataBlock> = file.data_blocks().collect();
    if let Some(b) = blocks.iter().find(|b| b.name.name == name.name) {
        return Diagnostic::error(
            Code::WrongKind,
            format!("`{}` is a {}, not a TUNE block", name.name, b.kind.name),
            name.span,
        )
        .with_label("expected a TUNE block")
        .with_secondary(b.name.span, format!("`{}` is defined here", name.name));
    }
    let d = Diagnostic::error(
        Code::UnresolvedName,
        format!("no TUNE block named `{}`", name.name),
        name.span,
    )
    .with_label("no such TUNE block");
    let candidates = blocks
        .iter()
        .filter(|b| b.kind.name.eq_ignore_ascii_case("TUNE"))
        .map(|b| b.name.name.as_str());
    match closest(&name.name, candidates) {
        Some(s) => d.with_note(format!("did you mean `{s}`?")),
        None => d,
    }
}

/// `START a FROM b;` statements: per TUNES entry, the earlier entry whose optimum it also
/// starts from.
fn start_from(
    keys: &Keys<'_>,
    names: &[(usize, Span)],
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<Option<usize>>> {
    let mut out = vec![None; names.len()];
    let before = diags.len();
    let starts = keys
        .statements()
        .iter()
        .filter(|s| s.keyword.name.eq_ignore_ascii_case("START"));
    for s in starts {
        let words: Vec<Option<&Ident>> = s.args.iter().map(arg_ident).collect();
        let (Some(Some(a)), Some(Some(from)), Some(Some(b)), 3) =
            (words.first(), words.get(1), words.get(2), words.len())
        else {
            diags.push(
                Diagnostic::error(
                    Code::CompareStart,
                    "expected `START tune FROM other;`",
                    s.span,
                )
                .with_label("a nested start names two compared TUNE blocks"),
            );
            continue;
        };
        if !from.name.eq_ignore_ascii_case("FROM") {
            diags.push(
                Diagnostic::error(Code::CompareStart, "expected `FROM`", from.span)
                    .with_label("write `START tune FROM other;`"),
            );
            continue;
        }
        let (Some(ia), Some(ib)) = (
            position(names, keys, a, diags),
            position(names, keys, b, diags),
        ) else {
            continue;
        };
        if ib >= ia {
            diags.push(
                Diagnostic::error(
                    Code::CompareStart,
                    format!("`{}` is not tuned before `{}`", b.name, a.name),
                    b.span,
                )
                .with_label("must come earlier in TUNES")
                .with_secondary(names[ia].1, format!("`{}` is listed here", a.name))
                .with_note("TUNE blocks are tuned in TUNES order; list the one started from first"),
            );
            continue;
        }
        if out[ia].is_some() {
            diags.push(
                Diagnostic::error(
                    Code::CompareStart,
                    format!("`{}` has two nested starts", a.name),
                    a.span,
                )
                .with_label("a second START for it"),
            );
            continue;
        }
        out[ia] = Some(ib);
    }
    (diags.len() == before).then_some(out)
}

/// The argument as a bare name, if it is one.
fn arg_ident(v: &Value) -> Option<&Ident> {
    match v {
        Value::Expr(Expr::Path(p)) if p.segments.len() == 1 => Some(&p.segments[0]),
        _ => None,
    }
}

/// The TUNES entry `name` names.
fn position(
    names: &[(usize, Span)],
    keys: &Keys<'_>,
    name: &Ident,
    diags: &mut Vec<Diagnostic>,
) -> Option<usize> {
    let tunes = keys.get("TUNES").map(list).unwrap_or_default();
    let found = tunes
        .iter()
        .position(|v| ident(v).is_ok_and(|i| i.name == name.name));
    if found.is_none() {
        let listed = tunes
            .iter()
            .filter_map(|v| ident(v).ok())
            .map(|i| i.name.as_str());
        let d = Diagnostic::error(
            Code::CompareStart,
            format!("`{}` is not among the compared TUNES", name.name),
            name.span,
        )
        .with_label("not in TUNES");
        diags.push(match closest(&name.name, listed) {
            Some(s) => d.with_note(format!("did you mean `{s}`?")),
            None => d,
        });
    }
    found.filter(|i| *i < names.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_compare_block_takes_every_tune_key_but_vary() {
        for k in crate::block::KEYS.iter().filter(|k| **k != "VARY") {
            assert!(KEYS.contains(k), "{k}");
        }
        assert!(!KEYS.contains(&"VARY"));
        for k in &OWN {
            assert!(KEYS.contains(k) && !crate::block::KEYS.contains(k), "{k}");
        }
    }
}
