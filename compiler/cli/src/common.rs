//! What the `fcl` commands share, in one place.
//!
//! Every command module (`check`, `eval`, `simulate`, ...) imports from here and from the
//! libraries, and never from another command module: a command can then be
//! changed, or removed, without reading the others, and what two commands share has a
//! name that says what it is rather than "the part of `simulate` that `reproduce` uses".
//! `tests/src/cli.rs` holds the rule (`no_command_module_imports_another`).
//!
//! - [`stderr`]: the one error style, `fcl <command>: <message>` lines and [`Failure`].
//! - [`diagnostics`]: rendering diagnostics (`error[code]: ...` with file:line:col and a
//!   caret) for stderr, and [`Color`].
//! - [`compat`]: `--compat`, which fuzzylite an `.fll` model is read as.
//! - [`files`]: reading every input (regular files, size-limited), a model's format from
//!   its extension.
//! - [`output`]: every file a command writes: checked against the inputs by identity,
//!   through links, atomically, with the mode kept.
//! - [`loader`]: resolving IMPORTs from disk ([`FsLoader`]).
//! - [`system`]: one fuzzy system from a model file of any format.
//! - [`experiments`]: an experiment file with its imports, choosing experiments, the seed
//!   notice.
//! - [`run_length`]: the step limit of every command that simulates, and its flag.
//! - [`progress`]: progress bars, and running experiment grids under one.
//! - [`failures`]: the failed cells of a run, one line each.
//! - [`lq_limit`]: the LQ ride-comfort limit of every random road and speed, as lines.
//! - [`plot`]: time-history plots as SVG (simulate, reproduce, frontier, tune) and the
//!   embedded font every plot uses.
//!
//! [`Failure`]: stderr::Failure
//! [`Color`]: diagnostics::Color
//! [`FsLoader`]: loader::FsLoader

pub mod compat;
pub mod diagnostics;
pub mod experiments;
pub mod failures;
pub mod files;
pub mod loader;
pub mod lq_limit;
pub mod output;
pub mod plot;
pub mod progress;
pub mod run_length;
pub mod stderr;
pub mod system;
