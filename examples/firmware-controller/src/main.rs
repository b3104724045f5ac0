//! Prints the fuzzy-PID rows of Table 3 with the interpreted gain scheduler and with each
//! generated one: `cargo run --release -p fcl-firmware-controller [-- DURATION_S]`.

use fcl_firmware_controller::{Firmware, table3};

fn main() {
    let duration = std::env::args().nth(1).map(|d| {
        d.parse::<f64>()
            .unwrap_or_else(|_| panic!("DURATION_S must be a number of seconds, got `{d}`"))
    });
    let runs = [
        ("interpreted", Firmware::Interpreted),
        ("exact f64", Firmware::ExactF64),
        ("exact q16.16", Firmware::ExactQ16),
        ("table 65 f64", Firmware::Table65),
    ];
    let tables: Vec<_> = runs.iter().map(|&(_, f)| table3(f, duration)).collect();
    println!("input        speed  firmware       vertical   pitch      roll");
    for (k, row) in tables[0].iter().enumerate() {
        for ((name, _), table) in runs.iter().zip(&tables) {
            let r = &table[k];
            println!(
                "{:<12} {:>3} m/s {:<14} {:<10.6} {:<10.6} {:<10.6}",
                row.label.input.name(),
                row.label.speed,
                name,
                r.rms[0],
                r.rms[1],
                r.rms[2]
            );
        }
    }
}
