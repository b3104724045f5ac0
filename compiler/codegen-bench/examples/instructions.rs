//! Runs one case of the comparison bench (benches/cases) for a number of passes, for
//! instruction counts that the machine's load does not move:
//!
//! ```text
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!     target/release/examples/instructions GROUP 'c f64' PASSES
//! ```
//!
//! GROUP is `exact`, `cog100` (the random points), `exact-buffer`, `cog100-buffer` (the
//! same, each point's outputs written into a buffer) or `trajectory`. The instructions
//! per evaluation are the difference of the counts at PASSES and at 0 passes (which
//! leaves out loading, lowering and setting up), divided by PASSES × 1024.

use fcl_codegen_bench::Centroid;

#[path = "../benches/cases/mod.rs"]
mod cases;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [group, name, passes] = args.as_slice() else {
        eprintln!("usage: instructions GROUP CASE PASSES");
        std::process::exit(2);
    };
    let Ok(passes) = passes.parse::<usize>() else {
        eprintln!("instructions: PASSES must be a count, not {passes}");
        std::process::exit(2);
    };
    let mut cases = match group.as_str() {
        "exact" => cases::cases(Centroid::Exact),
        "cog100" => cases::cases(Centroid::Sampled100),
        "exact-buffer" => cases::buffer_cases(Centroid::Exact),
        "cog100-buffer" => cases::buffer_cases(Centroid::Sampled100),
        "trajectory" => cases::trajectory_cases(),
        other => {
            eprintln!(
                "instructions: the group is exact, cog100, exact-buffer, cog100-buffer or \
                 trajectory, not {other}"
            );
            std::process::exit(2);
        }
    };
    let names: Vec<&str> = cases.iter().map(|c| c.name).collect();
    let Some(case) = cases.iter_mut().find(|c| c.name == name.as_str()) else {
        eprintln!("instructions: no case {name:?}; the cases are {names:?}");
        std::process::exit(2);
    };
    for _ in 0..passes {
        (case.pass)();
    }
}
