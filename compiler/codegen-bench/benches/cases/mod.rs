//! The cases of the comparison, shared by the criterion bench (`benches/compare.rs`) and
//! the instruction counter (`examples/instructions.rs`), so that both time the same code:
//! each case is one form of the paper's controller and one pass evaluates it at every
//! one of the seeded [`points`].

use std::hint::black_box;

use fcl_codegen_bench::{Centroid, c, engine, points, points_f32, trajectory};
use fcl_firmware_controller::{
    cog_exact_f64, cog_exact_f64_cells, cog_exact_f64_unrolled, exact_f64, exact_f64_cells,
    exact_f64_unrolled,
};

/// One form of the controller.
pub struct Case {
    /// Its name in the bench's output.
    pub name: &'static str,
    /// Evaluates it at every point once.
    pub pass: Box<dyn FnMut()>,
}

/// A case evaluating `evaluate` at each of `pts` per pass.
fn over<P: 'static, Y>(
    name: &'static str,
    pts: Vec<P>,
    mut evaluate: impl FnMut(&P) -> Y + 'static,
) -> Case {
    Case {
        name,
        pass: Box::new(move || {
            for p in &pts {
                black_box(evaluate(black_box(p)));
            }
        }),
    }
}

/// A case evaluating `evaluate` at each of `pts` per pass into one output buffer, as a
/// controller writes its outputs where its actuators read them, the buffer kept
/// (`black_box` of the reference) after each point: the function's own time, without
/// [`over`]'s opaque copy of every result (which costs every form some nanoseconds per
/// point, and a C form more: its wrapper's copy reads the outputs back right after the C
/// function's stores), and without a buffer per point, whose 24 kB would compete with
/// the points for the level-1 data cache.
fn into<P: 'static, Y: Default + 'static>(
    name: &'static str,
    pts: Vec<P>,
    mut evaluate: impl FnMut(&P, &mut Y) + 'static,
) -> Case {
    let mut out = Y::default();
    Case {
        name,
        pass: Box::new(move || {
            for p in &pts {
                evaluate(black_box(p), &mut out);
                black_box(&mut out);
            }
        }),
    }
}

/// The exact engine of `centroid` as a case, on `pts`.
fn engine_case(centroid: Centroid, pts: Vec<[f64; 2]>) -> Case {
    let mut engine = engine(centroid);
    over("engine", pts, move |p| {
        let mut y = [0.0; 3];
        engine.evaluate(p, &mut y);
        y
    })
}

/// The forms of `centroid`: the engine, the generated Rust, the generated C and, for
/// Centroid 100 when libfuzzylite was found, fuzzylite 6.0 (it has no analytic centroid).
pub fn cases(centroid: Centroid) -> Vec<Case> {
    let pts = points();
    let pts32 = points_f32(&pts);
    let mut cases = vec![engine_case(centroid, pts.clone())];
    match centroid {
        Centroid::Exact => cases.extend([
            over("rust f64", pts.clone(), cog_exact_f64::evaluate),
            over(
                "rust f64 cell plan",
                pts.clone(),
                cog_exact_f64_cells::evaluate,
            ),
            over(
                "rust f64 unrolled",
                pts.clone(),
                cog_exact_f64_unrolled::evaluate,
            ),
            over("c f64", pts.clone(), c::cog_exact_f64::evaluate),
            over(
                "c f64 cell plan",
                pts.clone(),
                c::cog_exact_f64_cells::evaluate,
            ),
            over("c f64 unrolled", pts, c::cog_exact_f64_unrolled::evaluate),
            over("c f32", pts32.clone(), c::cog_exact_f32::evaluate),
            over(
                "c f32 cell plan",
                pts32.clone(),
                c::cog_exact_f32_cells::evaluate,
            ),
            over("c f32 unrolled", pts32, c::cog_exact_f32_unrolled::evaluate),
        ]),
        Centroid::Sampled100 => {
            cases.extend([
                over("rust f64", pts.clone(), exact_f64::evaluate),
                over("rust f64 cell plan", pts.clone(), exact_f64_cells::evaluate),
                over(
                    "rust f64 unrolled",
                    pts.clone(),
                    exact_f64_unrolled::evaluate,
                ),
                over("c f64", pts.clone(), c::cog100_f64::evaluate),
                over(
                    "c f64 cell plan",
                    pts.clone(),
                    c::cog100_f64_cells::evaluate,
                ),
                over(
                    "c f64 unrolled",
                    pts.clone(),
                    c::cog100_f64_unrolled::evaluate,
                ),
                over("c f32", pts32.clone(), c::cog100_f32::evaluate),
                over(
                    "c f32 cell plan",
                    pts32.clone(),
                    c::cog100_f32_cells::evaluate,
                ),
                over("c f32 unrolled", pts32, c::cog100_f32_unrolled::evaluate),
            ]);
            cases.extend(fuzzylite_case(pts));
        }
    }
    cases
}

/// The engine and the unrolled forms of `centroid` in `f64`, each writing into a buffer
/// ([`into`]), on the random points.
pub fn buffer_cases(centroid: Centroid) -> Vec<Case> {
    let pts = points();
    let mut engine = engine(centroid);
    let mut cases = vec![into("engine", pts.clone(), move |p, y: &mut [f64; 3]| {
        engine.evaluate(p, y)
    })];
    cases.extend(match centroid {
        Centroid::Exact => [
            into("rust f64 unrolled", pts.clone(), |p, y: &mut [f64; 3]| {
                *y = cog_exact_f64_unrolled::evaluate(p)
            }),
            into(
                "c f64 unrolled",
                pts,
                c::cog_exact_f64_unrolled::evaluate_into,
            ),
        ],
        Centroid::Sampled100 => [
            into("rust f64 unrolled", pts.clone(), |p, y: &mut [f64; 3]| {
                *y = exact_f64_unrolled::evaluate(p)
            }),
            into("c f64 unrolled", pts, c::cog100_f64_unrolled::evaluate_into),
        ],
    });
    cases
}

/// The engine and the unrolled exact-centroid forms on the slowly varying
/// [`trajectory`] instead of the random points (whose unrolled dispatch is mispredicted).
pub fn trajectory_cases() -> Vec<Case> {
    let pts = trajectory();
    let pts32 = points_f32(&pts);
    vec![
        engine_case(Centroid::Exact, pts.clone()),
        over(
            "rust f64 unrolled",
            pts.clone(),
            cog_exact_f64_unrolled::evaluate,
        ),
        over("c f64 unrolled", pts, c::cog_exact_f64_unrolled::evaluate),
        over("c f32 unrolled", pts32, c::cog_exact_f32_unrolled::evaluate),
    ]
}

/// fuzzylite 6.0 on the FLL of the paper's model (Centroid 100).
#[cfg(fuzzylite)]
fn fuzzylite_case(pts: Vec<[f64; 2]>) -> Option<Case> {
    use fcl_codegen_bench::PAPER_FLL;
    use fcl_codegen_bench::fuzzylite::Fuzzylite;
    let mut fl = Fuzzylite::<2, 3>::load(PAPER_FLL).expect("fuzzylite loads the paper's FLL");
    Some(over("fuzzylite 6.0", pts, move |p| {
        fl.evaluate(p).expect("fuzzylite evaluates")
    }))
}

/// Without libfuzzylite (build.rs warned), the case is left out, saying so.
#[cfg(not(fuzzylite))]
fn fuzzylite_case(_: Vec<[f64; 2]>) -> Option<Case> {
    eprintln!("fuzzylite 6.0: skipped, libfuzzylite was not found when this crate was built");
    None
}
