//! `fcl`: check, evaluate, format, convert, simulate and reproduce fuzzy-control models.

fn main() {
    println!("fcl");
}
