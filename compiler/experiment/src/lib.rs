//! Lowering the data blocks (VEHICLE, ROAD, CONTROLLER, SIMULATION, EXPERIMENT) to the
//! runtime's plain configuration types, with diagnostics as precise as the fuzzy blocks'.
//!
//! Every block is lowered (so every error in the file is reported, used or not); then each
//! EXPERIMENT resolves the names it uses. Data-block names share one namespace, so
//! `VEHICLE := c_grade;` where `c_grade` is a ROAD is reported at the use, with the
//! definition as a secondary label. Function blocks are a separate namespace, given by the
//! caller as ready [`Evaluator`]s. Files (CSV profiles) are read through a
//! [`SourceLoader`], so this module does no I/O. The key reference is docs/language.md,
//! whose key table is generated from [`BLOCK_KEYS`].

// Diagnostics are the cold path of lowering and are returned by value everywhere in the
// compiler; boxing them only here would buy nothing measurable.
#![allow(clippy::result_large_err)]

pub mod controller;
pub mod overrides;
pub mod paper;
pub mod program;
pub mod report;
pub mod road;
pub mod run;
pub mod simulation;
pub mod stats;
pub mod vehicle;

pub mod block;
pub mod values;

use std::collections::BTreeMap;

use fcl_lang::ast::{DataBlock, File, Span, Value};
use fcl_lang::diagnostic::{Code, Diagnostic};
use fcl_runtime::control::ControllerSpec;
use fcl_runtime::evaluator::Evaluator;
use fcl_runtime::road::RoadSpec;
use fcl_runtime::sim::{Scenario, SimSettings};
use fcl_runtime::vehicle::VehicleParams;

use block::{Keys, ok};
use fcl_lang::suggest::closest;
use values::{ident, list, positive};

pub use road::RoadKind;

use fcl_compiler::units::Dimension;

/// Reads a file named in the source (a CSV profile), relative to the `.fcl` file.
pub trait SourceLoader {
    /// The file's text, or the I/O error saying why it cannot be read (its message goes
    /// into the diagnostic as it is; a loader without a file system makes one with
    /// `std::io::Error::new`).
    fn load(&self, path: &str) -> std::io::Result<String>;
}

/// A loader for sources that name no files: every load fails.
pub struct NoFiles;

impl SourceLoader for NoFiles {
    fn load(&self, path: &str) -> std::io::Result<String> {
        Err(std::io::Error::new(
            std::io::ErrorKind::Unsupported,
            format!("no file access here (asked for `{path}`)"),
        ))
    }
}

/// A function block a CONTROLLER may use: a ready evaluator (cloned for each controller)
/// and, when it is defined in the same file, where (for "did you mean" labels).
pub struct FunctionBlockRef {
    /// The compiled fuzzy system behind the trait.
    pub evaluator: Box<dyn Evaluator>,
    /// Its definition in this file; `None` when it was imported.
    pub defined_at: Option<Span>,
}

/// The function blocks in scope, by name.
pub type FunctionBlocks = BTreeMap<String, FunctionBlockRef>;

/// The lowered value of a data block, whatever its kind.
#[derive(Clone, Debug)]
pub enum BlockValue {
    /// A VEHICLE.
    Vehicle(VehicleParams),
    /// A ROAD.
    Road(RoadSpec),
    /// A CONTROLLER.
    Controller(ControllerSpec),
    /// A SIMULATION.
    Simulation(SimSettings),
    /// An EXPERIMENT (imported ones are not run, but TUNE blocks may name them).
    Experiment(Box<Experiment>),
}

/// A data block brought in by IMPORT, lowered in its own file.
#[derive(Clone, Debug)]
pub struct ImportedBlock {
    /// Its kind, upper-case (`VEHICLE`).
    pub kind: &'static str,
    /// Where it is defined, `file:line:col`, for diagnostics in the importing file, whose
    /// spans cannot point into another source.
    pub origin: String,
    /// The lowered value.
    pub value: BlockValue,
}

/// The data blocks a file imports, by name (one namespace, like the file's own blocks).
pub type Imports = BTreeMap<String, ImportedBlock>;

/// `file:line:col` of byte `offset` of `source` (1-based, columns in characters).
pub fn origin(file: &str, source: &str, offset: usize) -> String {
    let before = &source[..offset.min(source.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("{file}:{line}:{col}")
}

/// A lowered value with the name of the block it came from.
#[derive(Clone, Debug)]
pub struct Named<T> {
    /// The block's name (`passive`, `c_grade`), used in tables and file names.
    pub name: String,
    /// The lowered value.
    pub value: T,
}

/// One EXPERIMENT: a vehicle and settings, and the grid of roads × speeds × controllers.
#[derive(Clone, Debug)]
pub struct Experiment {
    /// The block's name.
    pub name: String,
    /// The car.
    pub vehicle: Named<VehicleParams>,
    /// Run settings.
    pub settings: SimSettings,
    /// Roads, in the order written.
    pub roads: Vec<Named<RoadSpec>>,
    /// Speeds (m/s), in the order written.
    pub speeds: Vec<f64>,
    /// Controllers, in the order written.
    pub controllers: Vec<Named<ControllerSpec>>,
}

/// One cell of an experiment's grid, by index into its lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cell {
    /// Index into [`Experiment::roads`].
    pub road: usize,
    /// Index into [`Experiment::speeds`].
    pub speed: usize,
    /// Index into [`Experiment::controllers`].
    pub controller: usize,
}

impl Experiment {
    /// Every cell, roads outermost and controllers innermost (Table 3's row order).
    pub fn cells(&self) -> Vec<Cell> {
        let mut out = Vec::new();
        for road in 0..self.roads.len() {
            for speed in 0..self.speeds.len() {
                for controller in 0..self.controllers.len() {
                    out.push(Cell {
                        road,
                        speed,
                        controller,
                    });
                }
            }
        }
        out
    }

    /// The runtime scenario of one cell, with its own seed (see [`Experiment::cell_seed`]).
    /// An LQ controller's gain is synthesised here for the cell's car, road and speed
    /// (`fcl_lq::prepare_scenario`).
    pub fn scenario(&self, cell: Cell) -> Scenario {
        let mut scenario = Scenario {
            vehicle: self.vehicle.value.clone(),
            road: self.roads[cell.road].value.clone(),
            speed: self.speeds[cell.speed],
            controller: self.controllers[cell.controller].value.clone(),
            settings: SimSettings {
                seed: self.cell_seed(cell),
                ..self.settings.clone()
            },
        };
        fcl_lq::prepare_scenario(&mut scenario);
        scenario
    }

    /// The seed of one cell: the experiment's seed mixed with the road and speed indices,
    /// so that every controller of a (road, speed) pair drives the same road realisation
    /// (a paired comparison) and different pairs get independent roads.
    pub fn cell_seed(&self, cell: Cell) -> u64 {
        let index = (cell.road * self.speeds.len() + cell.speed) as u64;
        splitmix64(self.settings.seed ^ splitmix64(index.wrapping_add(1)))
    }
}

/// A well-mixing 64-bit hash (SplitMix64's finaliser), for deriving seeds.
fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

/// The data-block kinds, upper-case as the parser gives them.
const KINDS: &[&str] = &[
    "VEHICLE",
    "ROAD",
    "CONTROLLER",
    "SIMULATION",
    "EXPERIMENT",
    "TUNE",
    "COMPARE",
];

/// Keys of an EXPERIMENT: the blocks it names, its grid and the inline simulation keys.
pub const EXPERIMENT_KEYS: &[&str] = &[
    "VEHICLE",
    "SIMULATION",
    "CONTROLLERS",
    "ROADS",
    "SPEEDS",
    "DURATION",
    "STEP",
    "CONTROL_RATE",
    "CONTROL_STEP",
    "DISCARD",
    "SEED",
    "INTEGRATOR",
];

/// The setting keys and statement keywords one kind of data block takes: the list its
/// lowering checks keys against (and suggests from), so that docs/language.md can print
/// it and never drift from it.
#[derive(Debug, Clone, Copy)]
pub struct BlockKeys {
    /// The block kind, as written (`VEHICLE`).
    pub kind: &'static str,
    /// Its keys and statement keywords, in the order the lowering declares them.
    pub keys: &'static [&'static str],
}

/// The keys of every data-block kind lowered here (TUNE blocks are fcl-tune's:
/// `fcl_tune::block::KEYS`).
pub const BLOCK_KEYS: [BlockKeys; 5] = [
    BlockKeys {
        kind: "VEHICLE",
        keys: vehicle::KEYS,
    },
    BlockKeys {
        kind: "ROAD",
        keys: road::KEYS,
    },
    BlockKeys {
        kind: "CONTROLLER",
        keys: controller::KEYS,
    },
    BlockKeys {
        kind: "SIMULATION",
        keys: simulation::KEYS,
    },
    BlockKeys {
        kind: "EXPERIMENT",
        keys: EXPERIMENT_KEYS,
    },
];

/// Lowers every data block of `file` and returns its experiments in source order, or all
/// the errors found. Warnings are not produced here. TUNE blocks are left to the tuner.
pub fn lower(
    file: &File,
    fuzzy: &FunctionBlocks,
    loader: &dyn SourceLoader,
) -> Result<Vec<Experiment>, Vec<Diagnostic>> {
    lower_in_scope(file, ("", ""), fuzzy, loader, &Imports::new()).map(|(e, _)| e)
}

/// [`lower`] for a file (`name`, `source`) that also sees the data blocks it `imports`:
/// its names resolve to its own blocks first, then to imported ones; a name defined both
/// here and in an import is an error. Returns the file's own experiments and everything
/// it exports to an importer (its imports and its own blocks, with their origins).
pub fn lower_in_scope(
    file: &File,
    (file_name, source): (&str, &str),
    fuzzy: &FunctionBlocks,
    loader: &dyn SourceLoader,
    imports: &Imports,
) -> Result<(Vec<Experiment>, Imports), Vec<Diagnostic>> {
    let mut diags = Vec::new();
    let blocks: Vec<&DataBlock> = file.data_blocks().collect();
    let index = index(&blocks, imports, &mut diags);
    let mut values = Values::own(&index, fuzzy, loader, &mut diags);
    values.add(imports);
    let lowered = Lowered {
        index: &index,
        imports,
        vehicles: &values.vehicles,
        roads: &values.roads,
        controllers: &values.controllers,
        simulations: &values.simulations,
    };
    let mut experiments = Vec::new();
    for b in &blocks {
        if b.kind.name.eq_ignore_ascii_case("EXPERIMENT")
            && index
                .get(b.name.name.as_str())
                .is_some_and(|f| std::ptr::eq(*f, *b))
            && let Some(e) = lowered.experiment(b, &mut diags)
        {
            experiments.push(e);
        }
    }
    if diags.iter().any(Diagnostic::is_error) {
        return Err(diags);
    }
    let mut exported = imports.clone();
    for (name, b) in &index {
        if let (Some(value), Some(kind)) = (
            values.exported(name, b, &experiments),
            KINDS.iter().find(|k| k.eq_ignore_ascii_case(&b.kind.name)),
        ) {
            exported.insert(
                name.to_string(),
                ImportedBlock {
                    kind,
                    origin: origin(file_name, source, b.name.span.start),
                    value,
                },
            );
        }
    }
    Ok((experiments, exported))
}

/// The file's data blocks by name, each name once across the file and its imports; an
/// unknown kind or a name defined twice is reported and left out.
fn index<'f>(
    blocks: &[&'f DataBlock],
    imports: &Imports,
    diags: &mut Vec<Diagnostic>,
) -> BTreeMap<&'f str, &'f DataBlock> {
    let mut index: BTreeMap<&str, &DataBlock> = BTreeMap::new();
    for b in blocks {
        if !KINDS.iter().any(|k| k.eq_ignore_ascii_case(&b.kind.name)) {
            diags.push(
                Diagnostic::error(
                    Code::UnknownBlock,
                    format!("unknown block kind `{}`", b.kind.name),
                    b.kind.span,
                )
                .with_label("not a data block"),
            );
        } else if let Some(first) = index.get(b.name.name.as_str()) {
            diags.push(
                Diagnostic::error(
                    Code::DuplicateDefinition,
                    format!("`{}` is defined twice", b.name.name),
                    b.name.span,
                )
                .with_label("defined again here")
                .with_secondary(first.name.span, "first defined here")
                .with_note("data blocks of all kinds share one namespace"),
            );
        } else if let Some(first) = imports.get(&b.name.name) {
            diags.push(
                Diagnostic::error(
                    Code::DuplicateDefinition,
                    format!("`{}` is defined twice", b.name.name),
                    b.name.span,
                )
                .with_label("defined again here")
                .with_note(format!(
                    "first defined (imported) as a {} at {}",
                    first.kind, first.origin
                ))
                .with_note("data blocks of all kinds share one namespace, imports included"),
            );
        } else {
            index.insert(&b.name.name, b);
        }
    }
    index
}

/// The VEHICLE, ROAD, CONTROLLER and SIMULATION blocks in scope, lowered, by name.
struct Values<'a> {
    vehicles: BTreeMap<&'a str, VehicleParams>,
    roads: BTreeMap<&'a str, RoadSpec>,
    controllers: BTreeMap<&'a str, ControllerSpec>,
    simulations: BTreeMap<&'a str, SimSettings>,
}

impl<'a> Values<'a> {
    /// The file's own blocks; those with errors are reported and left out.
    fn own(
        index: &BTreeMap<&'a str, &DataBlock>,
        fuzzy: &FunctionBlocks,
        loader: &dyn SourceLoader,
        diags: &mut Vec<Diagnostic>,
    ) -> Values<'a> {
        let mut values = Values {
            vehicles: BTreeMap::new(),
            roads: BTreeMap::new(),
            controllers: BTreeMap::new(),
            simulations: BTreeMap::new(),
        };
        for (name, b) in index {
            match b.kind.name.to_ascii_uppercase().as_str() {
                "VEHICLE" => {
                    if let Some(v) = vehicle::lower(b, diags) {
                        values.vehicles.insert(*name, v);
                    }
                }
                "ROAD" => {
                    if let Some(r) = road::lower(b, loader, diags) {
                        values.roads.insert(*name, r);
                    }
                }
                "CONTROLLER" => {
                    if let Some(c) = controller::lower(b, fuzzy, diags) {
                        values.controllers.insert(*name, c);
                    }
                }
                "SIMULATION" => {
                    let keys = Keys::new(b, simulation::KEYS, diags);
                    keys.report_unknown(diags);
                    if let Some(s) = simulation::lower(&keys, b.name.span, diags) {
                        values.simulations.insert(*name, s);
                    }
                }
                _ => {}
            }
        }
        values
    }

    /// The imported blocks (their names do not clash with the file's: [`index`] saw to it).
    fn add(&mut self, imports: &'a Imports) {
        for (name, imported) in imports {
            let name = name.as_str();
            match &imported.value {
                BlockValue::Vehicle(v) => {
                    self.vehicles.insert(name, v.clone());
                }
                BlockValue::Road(r) => {
                    self.roads.insert(name, r.clone());
                }
                BlockValue::Controller(c) => {
                    self.controllers.insert(name, c.clone());
                }
                BlockValue::Simulation(s) => {
                    self.simulations.insert(name, s.clone());
                }
                BlockValue::Experiment(_) => {}
            }
        }
    }

    /// What the file's block `b` named `name` gives an importer, if it lowered.
    fn exported(
        &self,
        name: &str,
        b: &DataBlock,
        experiments: &[Experiment],
    ) -> Option<BlockValue> {
        match b.kind.name.to_ascii_uppercase().as_str() {
            "VEHICLE" => self.vehicles.get(name).cloned().map(BlockValue::Vehicle),
            "ROAD" => self.roads.get(name).cloned().map(BlockValue::Road),
            "CONTROLLER" => self
                .controllers
                .get(name)
                .cloned()
                .map(BlockValue::Controller),
            "SIMULATION" => self
                .simulations
                .get(name)
                .cloned()
                .map(BlockValue::Simulation),
            "EXPERIMENT" => experiments
                .iter()
                .find(|e| e.name == name)
                .map(|e| BlockValue::Experiment(Box::new(e.clone()))),
            _ => None,
        }
    }
}

/// Every block lowered so far, for resolving an EXPERIMENT's names.
struct Lowered<'a> {
    index: &'a BTreeMap<&'a str, &'a DataBlock>,
    imports: &'a Imports,
    vehicles: &'a BTreeMap<&'a str, VehicleParams>,
    roads: &'a BTreeMap<&'a str, RoadSpec>,
    controllers: &'a BTreeMap<&'a str, ControllerSpec>,
    simulations: &'a BTreeMap<&'a str, SimSettings>,
}

impl Lowered<'_> {
    fn experiment(&self, b: &DataBlock, diags: &mut Vec<Diagnostic>) -> Option<Experiment> {
        let before = diags.len();
        let keys = Keys::new(b, EXPERIMENT_KEYS, diags);
        keys.report_unknown(diags);
        let vehicle = keys
            .require("VEHICLE", "the car", diags)
            .and_then(|v| self.resolve(v, "VEHICLE", self.vehicles, diags));
        let inline: Vec<&str> = simulation::KEYS
            .iter()
            .copied()
            .filter(|k| keys.get(k).is_some())
            .collect();
        let settings = match keys.setting("SIMULATION") {
            Some(s) => {
                if let Some(k) = inline.first() {
                    diags.push(
                        Diagnostic::error(
                            Code::ConflictingKeys,
                            format!("`{k}` is set both inline and by the SIMULATION block"),
                            keys.setting(k).map_or(b.name.span, |s| s.key.span),
                        )
                        .with_label("inline setting")
                        .with_secondary(s.key.span, "simulation block named here"),
                    );
                }
                self.resolve(&s.value, "SIMULATION", self.simulations, diags)
                    .map(|n| n.value)
            }
            None => simulation::lower(&keys, b.name.span, diags),
        };
        let roads = self.resolve_list(&keys, "ROADS", "ROAD", self.roads, diags);
        let controllers =
            self.resolve_list(&keys, "CONTROLLERS", "CONTROLLER", self.controllers, diags);
        let speeds = keys
            .require("SPEEDS", "a list of speeds", diags)
            .filter(|v| non_empty(v, "SPEEDS", "speed", diags))
            .and_then(|v| {
                let items = list(v);
                let speeds: Vec<f64> = items
                    .iter()
                    .filter_map(|s| ok(positive(s, Dimension::VELOCITY), diags))
                    .collect();
                (speeds.len() == items.len()).then_some(speeds)
            });
        if diags[before..].iter().any(Diagnostic::is_error) {
            return None;
        }
        Some(Experiment {
            name: b.name.name.clone(),
            vehicle: vehicle?,
            settings: settings?,
            roads: roads?,
            speeds: speeds?,
            controllers: controllers?,
        })
    }

    fn resolve_list<T: Clone>(
        &self,
        keys: &Keys<'_>,
        key: &str,
        kind: &str,
        lowered: &BTreeMap<&str, T>,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<Vec<Named<T>>> {
        let v = keys.require(key, &format!("a list of {kind} names"), diags)?;
        let items = list(v);
        let out: Vec<Named<T>> = items
            .iter()
            .filter_map(|item| self.resolve(item, kind, lowered, diags))
            .collect();
        if !non_empty(v, key, kind, diags) {
            return None;
        }
        (out.len() == items.len()).then_some(out)
    }

    /// Resolves a name to a lowered block of `kind`. A name that exists but failed to
    /// lower was already reported, so it fails silently here.
    fn resolve<T: Clone>(
        &self,
        value: &Value,
        kind: &str,
        lowered: &BTreeMap<&str, T>,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<Named<T>> {
        let name = ok(ident(value), diags)?;
        match self.index.get(name.name.as_str()) {
            Some(b) if b.kind.name.eq_ignore_ascii_case(kind) => {
                lowered.get(name.name.as_str()).map(|v| Named {
                    name: name.name.clone(),
                    value: v.clone(),
                })
            }
            Some(b) => {
                diags.push(
                    Diagnostic::error(
                        Code::WrongKind,
                        format!("`{}` is a {}, not a {kind}", name.name, b.kind.name),
                        name.span,
                    )
                    .with_label(format!("expected a {kind}"))
                    .with_secondary(b.name.span, format!("`{}` is defined here", name.name)),
                );
                None
            }
            None if self.imports.contains_key(name.name.as_str()) => {
                let imported = &self.imports[name.name.as_str()];
                if imported.kind.eq_ignore_ascii_case(kind) {
                    return lowered.get(name.name.as_str()).map(|v| Named {
                        name: name.name.clone(),
                        value: v.clone(),
                    });
                }
                diags.push(
                    Diagnostic::error(
                        Code::WrongKind,
                        format!("`{}` is a {}, not a {kind}", name.name, imported.kind),
                        name.span,
                    )
                    .with_label(format!("expected a {kind}"))
                    .with_note(format!(
                        "`{}` is defined (imported) at {}",
                        name.name, imported.origin
                    )),
                );
                None
            }
            None => {
                let same_kind = self
                    .index
                    .values()
                    .filter(|b| b.kind.name.eq_ignore_ascii_case(kind))
                    .map(|b| b.name.name.as_str())
                    .chain(
                        self.imports
                            .iter()
                            .filter(|(_, b)| b.kind.eq_ignore_ascii_case(kind))
                            .map(|(n, _)| n.as_str()),
                    );
                let d = Diagnostic::error(
                    Code::UnresolvedName,
                    format!("no {kind} named `{}`", name.name),
                    name.span,
                )
                .with_label(format!("no such {kind}"));
                diags.push(match closest(&name.name, same_kind) {
                    Some(s) => match self.index.get(s) {
                        Some(b) => d
                            .with_note(format!("did you mean `{s}`?"))
                            .with_secondary(b.name.span, format!("`{s}` is defined here")),
                        None => d.with_note(format!(
                            "did you mean `{s}` (imported from {})?",
                            self.imports[s].origin
                        )),
                    },
                    None => d,
                });
                None
            }
        }
    }
}

/// Whether the list `v` of `key` has an item; an empty one (`SPEEDS := ();`) is an
/// error, since an experiment over no speed or no road would run nothing and succeed.
fn non_empty(v: &Value, key: &str, what: &str, diags: &mut Vec<Diagnostic>) -> bool {
    let empty = list(v).is_empty();
    if empty {
        diags.push(
            Diagnostic::error(Code::MissingKey, format!("`{key}` is empty"), v.span())
                .with_label(format!("give at least one {what}")),
        );
    }
    !empty
}
