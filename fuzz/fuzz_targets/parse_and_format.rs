//! Any text: `parse` and `format_source` must not panic, must agree on success, and
//! whatever parses must format to text that parses back to the same tree, stably.

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let parsed = fcl_lang::parse(src);
    let formatted = fcl_lang::format_source(src);
    match (parsed, formatted) {
        (Ok(file), Ok(text)) => {
            let again = fcl_lang::parse(&text).expect("formatted text parses");
            // Debug, not PartialEq: `nan` is a valid literal and unequal to itself.
            assert_eq!(
                format!("{:?}", file.without_spans()),
                format!("{:?}", again.without_spans())
            );
            assert!(file.span_violations().is_empty());
            assert_eq!(fcl_lang::format_source(&text).expect("formats"), text);
        }
        (Err(a), Err(b)) => assert_eq!(a, b),
        _ => panic!("parse and format_source disagree"),
    }
});
