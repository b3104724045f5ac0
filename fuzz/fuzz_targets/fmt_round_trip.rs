//! Valid sources built from the fuzzer's bytes: expressions with prefix chains, powers,
//! signed literals, units and parentheses, named shapes of every spelling the formatter
//! keeps (pyfuzzylite 8's Arc and SemiEllipse included) with expression arguments, and
//! rule conditions with AND, OR, NOT and parentheses, all within the nesting bound. Whatever parses must format to text that
//! parses back to the same tree, stably. Random bytes seldom make such deep valid input;
//! this target does, and found the class where 66 signs became 66 parentheses.

#![no_main]

use libfuzzer_sys::fuzz_target;

/// Reads choices from the fuzzer's bytes; zero once they run out.
struct Bytes<'a>(std::slice::Iter<'a, u8>);

impl Bytes<'_> {
    fn next(&mut self, n: u8) -> u8 {
        self.0.next().map_or(0, |b| b % n)
    }
}

fn expr(b: &mut Bytes<'_>, depth: usize) -> String {
    if depth == 0 {
        return leaf(b);
    }
    match b.next(6) {
        0 => format!("{}{}", "- ".repeat(b.next(80) as usize), expr(b, depth - 1)),
        1 => {
            let op = ["+", "-", "*", "/", "^", "%"][b.next(6) as usize];
            format!("{} {op} {}", expr(b, depth - 1), expr(b, depth - 1))
        }
        2 => format!("({})", expr(b, depth - 1)),
        3 => format!("!{}", expr(b, depth - 1)),
        4 => format!("max({}, {})", expr(b, depth - 1), expr(b, depth - 1)),
        _ => leaf(b),
    }
}

fn leaf(b: &mut Bytes<'_>) -> String {
    [
        "0", "5", "-2.5", "3 kg", "inf", "-inf", "nan", "x", "a.b", "1e300", ".5",
    ][b.next(11) as usize]
        .to_string()
}

fn condition(b: &mut Bytes<'_>, depth: usize) -> String {
    if depth == 0 {
        return ["v IS a", "w IS NOT b", "v IS very a"][b.next(3) as usize].to_string();
    }
    match b.next(5) {
        0 => format!(
            "{} AND {}",
            condition(b, depth - 1),
            condition(b, depth - 1)
        ),
        1 => format!("{} OR {}", condition(b, depth - 1), condition(b, depth - 1)),
        2 => format!("({})", condition(b, depth - 1)),
        3 => format!("NOT ({})", condition(b, depth - 1)),
        _ => format!("NOT {}", condition(b, depth - 1)),
    }
}

/// A named shape with arguments from the bytes: every kind of a fixed number of
/// parameters whose spelling the formatter must keep (pyfuzzylite 8's `ARC` and
/// `SEMI_ELLIPSE` included), and names among the arguments (parameters that follow
/// input variables).
fn shape(b: &mut Bytes<'_>) -> String {
    const KINDS: [&str; 8] = [
        "TRIAN",
        "Trapezoid",
        "ARC",
        "Arc",
        "SEMI_ELLIPSE",
        "SemiEllipse",
        "GAUSS",
        "COSINE",
    ];
    let kind = KINDS[b.next(KINDS.len() as u8) as usize];
    let args: Vec<String> = (0..1 + b.next(5)).map(|_| expr(b, 2)).collect();
    format!("{kind} {}", args.join(" "))
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data.iter());
    let src = format!(
        "VEHICLE v\n  X := {};\nEND_VEHICLE\nFUNCTION_BLOCK f\nFUZZIFY x\n  TERM t := {};\nEND_FUZZIFY\nRULEBLOCK r\n  RULE 1 : IF {} THEN y IS z WITH ({});\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n",
        expr(&mut b, 8),
        shape(&mut b),
        condition(&mut b, 12),
        expr(&mut b, 4)
    );
    // Generated text may pass the nesting bound; what parses must round-trip.
    let Ok(file) = fcl_lang::parse(&src) else {
        return;
    };
    let text = fcl_lang::format_source(&src).expect("what parses formats");
    let again = fcl_lang::parse(&text).expect("formatted text parses");
    // Debug, not PartialEq: `nan` is a valid literal and unequal to itself.
    assert_eq!(
        format!("{:?}", file.without_spans()),
        format!("{:?}", again.without_spans())
    );
    assert_eq!(fcl_lang::format_source(&text).expect("formats"), text);
});
