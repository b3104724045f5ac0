//! `fcl frontier`: the LQ ride-comfort limit of an experiment's car on each random road
//! and speed, and every controller's distance to it.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::common::plot::{Figure, Series, render_svg};
use fcl_experiment::{Experiment, Named};
use fcl_lq::frontier::{
    CellReport, ControllerReport, OwnValues, Source, cell_report, sweep_covering,
};
use fcl_lq::{LoopRms, LqPlant};
use fcl_runtime::analysis::stationary_rms;
use fcl_runtime::metrics::Metrics;
use fcl_runtime::road::{RearModel, RoadSpec};
use serde_json::json;

use crate::common::diagnostics::Color;
use crate::common::experiments::load_selected;
use crate::common::failures::report_failures;
use crate::common::output::Outputs;
use crate::common::progress::{bar, run_with_progress};
use crate::common::run_length::RunLimit;
use crate::common::stderr::Stderr;

/// What `fcl frontier` says on stderr besides the diagnostics.
const STDERR: Stderr = Stderr::of("frontier");

/// Output format of `fcl frontier`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// An aligned table per road and speed.
    Table,
    /// One JSON object per road and speed.
    Json,
    /// One CSV row per road, speed and controller.
    Csv,
}

/// Arguments of `fcl frontier`.
#[derive(clap::Args)]
#[command(after_help = "\
Examples:
  fcl frontier models/paper2018.fcl --experiment table3_white_noise
  fcl frontier models/paper2018.fcl --force-rms 1500 --format json --out results/frontier

For each random road and speed of the experiment, the smallest body vertical RMS of any
linear full-information state feedback (vehicle and road-filter states) whose pitch and
roll RMS, every corner's suspension travel and dynamic tyre load RMS stay at most the
passive car's and whose every force RMS is at most --force-rms (the \"equal constraints\"
headline); then, for every controller, its own values (Lyapunov for linear laws,
simulation for fuzzy ones), its frontier value (the best LQ controller no worse on any
other metric) and the fraction of the attainable reduction it achieves. Every optimum
is solved by dual ascent on the LQ weights to a relative duality gap and constraint
violation of 1e-6, both printed. Sine, bump and profile roads have no covariance
meaning and are skipped with a notice. --out DIR writes frontier.json, the trade-off
curve frontier_curve.csv (travel 0.6x..1.5x passive; force 250..3000 N, widened to span
every controller's force) and one SVG plot per road and speed: the curve, every controller
at its own force and vertical RMS, and below each its frontier value.")]
pub struct Args {
    /// The .fcl file holding the EXPERIMENT blocks.
    #[arg(value_name = "FILE")]
    file: PathBuf,
    /// Only this EXPERIMENT (repeat for several); default: all.
    #[arg(long, value_name = "NAME")]
    experiment: Vec<String>,
    /// Force RMS allowance per actuator for the headline (N).
    #[arg(long, value_name = "N", default_value_t = 2000.0)]
    force_rms: f64,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Also write frontier.json, frontier_curve.csv and SVG plots into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    color: Color,
    /// The step limit and its flag.
    #[command(flatten)]
    limit: RunLimit,
}

/// One road and speed of one experiment, with its report.
struct Cell {
    experiment: String,
    road: String,
    speed: f64,
    report: CellReport,
}

/// Runs `fcl frontier`.
pub fn run(args: Args) -> ExitCode {
    if !(args.force_rms.is_finite() && args.force_rms > 0.0) {
        STDERR.say(&format!(
            "--force-rms {} must be a positive number of newtons",
            args.force_rms
        ));
        return ExitCode::FAILURE;
    }
    let Some((experiments, inputs)) =
        load_selected(&args.file, &args.experiment, args.color, args.limit, STDERR)
    else {
        return ExitCode::FAILURE;
    };
    let stochastic = stochastic_only(&experiments);
    if stochastic.is_empty() {
        STDERR.say("no random road in the selected experiments; nothing to do");
        return ExitCode::FAILURE;
    }
    let Some(own) = own_values(&stochastic) else {
        return ExitCode::FAILURE;
    };
    let cells = match frontier_cells(&stochastic, own, args.force_rms) {
        Ok(cells) => cells,
        Err(message) => {
            STDERR.say(&message);
            return ExitCode::FAILURE;
        }
    };
    let text = match args.format {
        Format::Table => table(&cells, args.force_rms),
        Format::Json => format!("{:#}\n", to_json(&cells)),
        Format::Csv => csv(&cells),
    };
    print!("{text}");
    if let Some(dir) = &args.out
        && let Err(message) = write_outputs(dir, &inputs, &cells)
    {
        STDERR.say(&message);
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

/// The selected experiments with only their random roads under a rational rear delay,
/// the roads with a stationary covariance and so an LQ meaning; the others are skipped
/// with a notice, and an experiment left without roads is dropped.
fn stochastic_only(experiments: &[Experiment]) -> Vec<Experiment> {
    let mut stochastic = Vec::new();
    for e in experiments {
        let roads: Vec<Named<RoadSpec>> = e
            .roads
            .iter()
            .filter(|r| match &r.value {
                RoadSpec::Random(rr) if rr.rear == RearModel::Pade1 => true,
                RoadSpec::Random(_) => {
                    STDERR.say(&format!(
                        "skipping road `{}` of `{}`: an exact rear delay has no finite state \
                         (use REAR := PADE1)",
                        r.name, e.name
                    ));
                    false
                }
                _ => {
                    STDERR.say(&format!(
                        "skipping road `{}` of `{}`: only random (white-noise) roads have a \
                         covariance, and so an LQ, meaning",
                        r.name, e.name
                    ));
                    false
                }
            })
            .cloned()
            .collect();
        if !roads.is_empty() {
            stochastic.push(Experiment { roads, ..e.clone() });
        }
    }
    stochastic
}

/// The LQ report of every road and speed in `own` (with a progress bar), the force sweep
/// of each widened to span its controllers; `Err` names the first that fails.
fn frontier_cells(
    experiments: &[Experiment],
    own: Vec<OwnCell>,
    force_rms: f64,
) -> Result<Vec<Cell>, String> {
    let bar = bar(
        own.len() as u64,
        "{msg} [{bar:40}] {pos}/{len} {elapsed_precise}",
    );
    bar.set_message("constrained LQ optima");
    let mut cells = Vec::new();
    for OwnCell { at, controllers } in own {
        let e = &experiments[at.experiment];
        let RoadSpec::Random(road) = &e.roads[at.road].value else {
            continue;
        };
        let speed = e.speeds[at.speed];
        // The force sweep reaches below and above every controller's force, so that
        // the plotted curve spans the controllers placed on it.
        let forces: Vec<f64> = controllers
            .iter()
            .map(|c| c.values.force.iter().copied().fold(0.0, f64::max))
            .collect();
        let sweep = sweep_covering(force_rms, &forces);
        let report = LqPlant::on_road(&e.vehicle.value, road, speed)
            .and_then(|plant| cell_report(&plant, force_rms, controllers, &sweep));
        bar.inc(1);
        match report {
            Ok(report) => cells.push(Cell {
                experiment: e.name.clone(),
                road: e.roads[at.road].name.clone(),
                speed,
                report,
            }),
            Err(err) => {
                bar.finish_and_clear();
                return Err(format!(
                    "{} / {} at {speed} m/s: {err}",
                    e.name, e.roads[at.road].name
                ));
            }
        }
    }
    bar.finish_and_clear();
    Ok(cells)
}

/// One random road and speed of one experiment, as indices into its lists.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct RoadSpeed {
    experiment: usize,
    road: usize,
    speed: usize,
}

/// Every controller's own values on one road and speed, in the experiment's order.
struct OwnCell {
    at: RoadSpeed,
    controllers: Vec<OwnValues>,
}

/// Every controller's own values per random road and speed: the Lyapunov analysis for
/// linear laws, a simulation (with a progress bar) for the others.
fn own_values(experiments: &[Experiment]) -> Option<Vec<OwnCell>> {
    // The cells no exact analysis covers, as one batch of simulations.
    let mut need_sim = Vec::new();
    let mut exact = Vec::new();
    for (ei, e) in experiments.iter().enumerate() {
        for cell in e.cells() {
            let scenario = e.scenario(cell);
            let value = match stationary_rms(&scenario) {
                Ok(r) => Some((
                    LoopRms {
                        body: [r.vertical_accel, r.pitch_accel, r.roll_accel],
                        deflection: r.deflection,
                        tyre_load: r.tyre_load,
                        force: r.force,
                    },
                    Source::Lyapunov,
                )),
                Err(_) => {
                    need_sim.push((ei, cell));
                    None
                }
            };
            exact.push(((ei, cell), value));
        }
    }
    let mut simulated = std::collections::BTreeMap::new();
    if !need_sim.is_empty() {
        // One experiment per (experiment, controller) would re-run the linear ones; build
        // single-cell experiments instead.
        let singles: Vec<Experiment> = need_sim
            .iter()
            .map(|&(ei, cell)| {
                let e = &experiments[ei];
                Experiment {
                    roads: vec![e.roads[cell.road].clone()],
                    speeds: vec![e.speeds[cell.speed]],
                    controllers: vec![e.controllers[cell.controller].clone()],
                    ..e.clone()
                }
            })
            .collect();
        let results = run_with_progress(&singles, None);
        if report_failures(&results, STDERR) {
            return None;
        }
        for (&(ei, cell), r) in need_sim.iter().zip(results) {
            if let Ok((m, _)) = r.outcome {
                simulated.insert(
                    (ei, cell.road, cell.speed, cell.controller),
                    from_metrics(&m),
                );
            }
        }
    }
    let mut out: Vec<OwnCell> = Vec::new();
    for ((ei, cell), value) in exact {
        let at = RoadSpeed {
            experiment: ei,
            road: cell.road,
            speed: cell.speed,
        };
        let name = experiments[ei].controllers[cell.controller].name.clone();
        let (values, source) = match value {
            Some(v) => v,
            None => (
                simulated[&(ei, cell.road, cell.speed, cell.controller)],
                Source::Simulation,
            ),
        };
        let own = OwnValues {
            name,
            values,
            source,
        };
        match out.iter_mut().find(|c| c.at == at) {
            Some(c) => c.controllers.push(own),
            None => out.push(OwnCell {
                at,
                controllers: vec![own],
            }),
        }
    }
    Some(out)
}

fn from_metrics(m: &Metrics) -> LoopRms {
    LoopRms {
        body: [m.vertical_accel_rms, m.pitch_accel_rms, m.roll_accel_rms],
        deflection: m.corners.map(|c| c.deflection_rms),
        tyre_load: m.corners.map(|c| c.tyre_load_rms),
        force: m.corners.map(|c| c.force_rms),
    }
}

fn pct(x: f64) -> String {
    format!("{:+.1}%", 100.0 * x)
}

fn opt_num(x: Option<f64>, digits: usize) -> String {
    x.map_or("—".into(), |v| format!("{v:.digits$}"))
}

fn table(cells: &[Cell], force_rms: f64) -> String {
    let mut out = String::new();
    for c in cells {
        let eq = &c.report.equal;
        let o = &eq.optimum;
        let p = &eq.passive;
        out.push_str(&format!(
            "{} / {} at {} m/s\n  LQ limit, equal constraints (pitch, roll, travel, tyre load <= passive; \
             force RMS <= {force_rms} N):\n    vertical {:.4} m/s^2 ({} vs passive {:.4}), pitch {}, roll {}\n    \
             force RMS used (wheels 1-4): {:.0} {:.0} {:.0} {:.0} N\n    tolerance: duality gap {:.1e}, \
             max constraint violation {:+.1e} ({}), certified lower bound {:.4} m/s^2\n",
            c.experiment,
            c.road,
            c.speed,
            o.vertical(),
            pct(o.vertical() / p.body[0] - 1.0),
            p.body[0],
            pct(o.rms.body[1] / p.body[1] - 1.0),
            pct(o.rms.body[2] / p.body[2] - 1.0),
            o.rms.force[0],
            o.rms.force[1],
            o.rms.force[2],
            o.rms.force[3],
            o.duality_gap,
            o.max_violation,
            if o.max_violation <= 0.0 {
                "feasible"
            } else {
                "feasible to this tolerance"
            },
            o.lower_bound,
        ));
        out.push_str(&format!(
            "  {:<12} {:<10} {:>9} {:>9} {:>9} {:>8} {:>8} {:>9} {:>9}\n",
            "controller",
            "source",
            "vertical",
            "pitch",
            "roll",
            "travel/p",
            "tyre/p",
            "frontier",
            "fraction"
        ));
        for r in &c.report.controllers {
            out.push_str(&format!(
                "  {:<12} {:<10} {:>9.4} {:>9.4} {:>9.4} {:>8.3} {:>8.3} {:>9} {:>9}\n",
                r.name,
                r.source.name(),
                r.values.body[0],
                r.values.body[1],
                r.values.body[2],
                r.travel_ratio_max,
                r.tyre_ratio_max,
                opt_num(r.frontier.as_ref().ok().map(|f| f.vertical), 4),
                opt_num(r.fraction_of_attainable(p.body[0]), 3),
            ));
            match &r.frontier {
                Err(e) => out.push_str(&format!("      no frontier value: {e}\n")),
                Ok(f) => {
                    if let Some(o) = &f.optimum
                        && (o.duality_gap > 1e-5 || o.max_violation > 0.0)
                    {
                        out.push_str(&format!(
                            "      frontier value not converged: duality gap {:.1e}, \
                             max violation {:+.1e} (a feasible gain's value is an upper bound)\n",
                            o.duality_gap, o.max_violation
                        ));
                    }
                }
            }
        }
        out.push('\n');
    }
    if !cells.is_empty() {
        out.push_str(TABLE_NOTE);
    }
    out
}

/// What the controller columns of the table mean, printed under it.
const TABLE_NOTE: &str = "\
travel/p, tyre/p: the controller's largest corner suspension travel and dynamic tyre load
RMS over the passive car's. frontier: the smallest body vertical RMS (m/s^2) of any LQ
controller no worse than this one on pitch, roll, every travel, tyre load and force RMS.
fraction: (passive - own) / (passive - frontier), the share of the reduction attainable
under the controller's own constraints that it achieves (1 = on the frontier, 0 = passive).
";

fn controller_json(r: &ControllerReport, passive_vertical: f64) -> serde_json::Value {
    let frontier = r.frontier.as_ref().ok();
    json!({
        "name": r.name,
        "source": r.source.name(),
        "vertical": r.values.body[0],
        "pitch": r.values.body[1],
        "roll": r.values.body[2],
        "travel_ratio_max": r.travel_ratio_max,
        "tyre_ratio_max": r.tyre_ratio_max,
        "force_rms": r.values.force,
        "frontier_vertical": frontier.map(|f| f.vertical),
        "fraction_of_attainable": r.fraction_of_attainable(passive_vertical),
        "frontier_duality_gap": frontier.and_then(|f| f.optimum.as_ref()).map(|o| o.duality_gap),
        "frontier_max_violation": frontier.and_then(|f| f.optimum.as_ref()).map(|o| o.max_violation),
        "frontier_error": r.frontier.as_ref().err().map(|e| e.to_string()),
    })
}

fn to_json(cells: &[Cell]) -> serde_json::Value {
    serde_json::Value::Array(
        cells
            .iter()
            .map(|c| {
                let eq = &c.report.equal;
                let (o, p) = (&eq.optimum, &eq.passive);
                json!({
                    "experiment": c.experiment,
                    "road": c.road,
                    "speed": c.speed,
                    "lq_equal_constraints": {
                        "vertical_reduction": 1.0 - o.vertical() / p.body[0],
                        "pitch_reduction": 1.0 - o.rms.body[1] / p.body[1],
                        "roll_reduction": 1.0 - o.rms.body[2] / p.body[2],
                        "force_rms": o.rms.force,
                        "force_rms_allowance": eq.force_rms,
                        "vertical": o.vertical(),
                        "passive_vertical": p.body[0],
                        "lower_bound": o.lower_bound,
                        "duality_gap": o.duality_gap,
                        "max_violation": o.max_violation,
                    },
                    "controllers": c.report.controllers.iter()
                        .map(|r| controller_json(r, p.body[0]))
                        .collect::<Vec<_>>(),
                })
            })
            .collect(),
    )
}

fn csv(cells: &[Cell]) -> String {
    let mut out = String::from(
        "experiment,road,speed,controller,source,vertical,pitch,roll,travel_ratio_max,\
         tyre_ratio_max,frontier_vertical,fraction_of_attainable,lq_vertical,lq_vertical_reduction\n",
    );
    let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    for c in cells {
        let eq = &c.report.equal;
        for r in &c.report.controllers {
            out.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                c.experiment,
                c.road,
                c.speed,
                r.name,
                r.source.name(),
                r.values.body[0],
                r.values.body[1],
                r.values.body[2],
                r.travel_ratio_max,
                r.tyre_ratio_max,
                num(r.frontier.as_ref().ok().map(|f| f.vertical)),
                num(r.fraction_of_attainable(eq.passive.body[0])),
                eq.optimum.vertical(),
                eq.vertical_reduction(),
            ));
        }
    }
    out
}

fn curve_csv(cells: &[Cell]) -> String {
    let mut out = String::from(
        "experiment,road,speed,sweep,travel_factor,force_rms_allowance,vertical,\
         vertical_reduction,duality_gap,max_violation,error\n",
    );
    for c in cells {
        let passive = c.report.equal.passive.body[0];
        for p in &c.report.curve {
            let (v, red, gap, viol, err) = match &p.optimum {
                Ok(o) => (
                    format!("{}", o.vertical()),
                    format!("{}", 1.0 - o.vertical() / passive),
                    format!("{:e}", o.duality_gap),
                    format!("{:e}", o.max_violation),
                    String::new(),
                ),
                Err(e) => (
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    e.to_string(),
                ),
            };
            out.push_str(&format!(
                "{},{},{},{},{},{},{v},{red},{gap},{viol},{err}\n",
                c.experiment,
                c.road,
                c.speed,
                p.sweep.name(),
                p.travel_factor,
                p.force_rms,
            ));
        }
    }
    out
}

/// The SVG of one road and speed: the force sweep (vertical RMS against the force RMS
/// allowance, travel at passive) with every controller as a marker at its largest force
/// RMS and its vertical RMS.
fn plot(c: &Cell) -> Result<String, String> {
    let curve: Vec<(f64, f64)> = c
        .report
        .curve
        .iter()
        .filter(|p| p.sweep == fcl_lq::frontier::Sweep::Force)
        .filter_map(|p| p.optimum.as_ref().ok().map(|o| (p.force_rms, o.vertical())))
        .collect();
    let largest_force = |r: &ControllerReport| r.values.force.iter().copied().fold(0.0, f64::max);
    let own: Vec<(String, [(f64, f64); 1])> = c
        .report
        .controllers
        .iter()
        .map(|r| (r.name.clone(), [(largest_force(r), r.values.body[0])]))
        .collect();
    let frontier: Vec<(f64, f64)> = c
        .report
        .controllers
        .iter()
        .filter_map(|r| Some((largest_force(r), r.frontier.as_ref().ok()?.vertical)))
        .collect();
    let title = format!(
        "{} at {} m/s: body vertical RMS against force RMS",
        c.road, c.speed
    );
    let mut series = vec![
        Series::line("LQ, travel+tyre <= passive", &curve),
        Series::points("LQ no worse on any metric", &frontier),
    ];
    for (name, points) in &own {
        series.push(Series::points(name, points));
    }
    let figure = Figure {
        title: &title,
        x_label: "largest force RMS of the four actuators (N)",
        y_label: "body vertical RMS (m/s^2)",
        series,
        difference_from: None,
    };
    render_svg(&figure, 900, 500).map_err(|e| e.to_string())
}

fn write_outputs(dir: &Path, inputs: &[PathBuf], cells: &[Cell]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut files = vec![
        (
            dir.join("frontier.json"),
            format!("{:#}\n", to_json(cells)).into_bytes(),
        ),
        (
            dir.join("frontier_curve.csv"),
            curve_csv(cells).into_bytes(),
        ),
    ];
    for c in cells {
        let name = format!("frontier_{}_{}_{}.svg", c.experiment, c.road, c.speed);
        files.push((dir.join(name), plot(c)?.into_bytes()));
    }
    let mut outputs = Outputs::reading(inputs);
    let planned = files
        .iter()
        .map(|(path, _)| outputs.plan(path))
        .collect::<Result<Vec<_>, String>>()?;
    for (destination, (_, bytes)) in planned.iter().zip(&files) {
        destination.write(bytes)?;
    }
    Ok(())
}
