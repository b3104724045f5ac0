//! Any text read as FLL (fuzzylite 6 or 8, by the first byte), taken through `fcl
//! convert`'s steps (`fcl_compiler::model`: check, export as FLL): what passes the checker
//! and exports must load again (fcl never writes a file it cannot read back), as the
//! written file says with no flag (its `# fcl: compat` line carries the mode), and export
//! again to the same text. Nothing panics on the way.

#![no_main]

use fcl_compiler::model::{self, ModelFormat};
use fcl_lang::interop::fll::Compat;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let Ok(src) = std::str::from_utf8(rest) else {
        return;
    };
    let compat = if mode & 1 == 1 {
        Compat::Fuzzylite8
    } else {
        Compat::Fuzzylite6
    };
    let fll = ModelFormat::Fll(Some(compat));
    let (Some(file), diagnostics) = model::check_model(src, fll) else {
        return;
    };
    if diagnostics.iter().any(|d| d.is_error()) {
        return;
    }
    let compiled = model::load_systems(src, fll).expect("a checked model loads");
    // An export may refuse (a clear error); what it writes must load.
    let Ok(written) = model::export(&file, &compiled, fll) else {
        return;
    };
    // Read back as the file says, as `fcl` reads it without `--compat`.
    let plain = ModelFormat::Fll(None);
    let again = model::load_systems(&written, plain)
        .unwrap_or_else(|e| panic!("the converted file does not load: {e:?}\n{written}"));
    let (Some(reread), _) = model::check_model(&written, plain) else {
        panic!("the converted file does not read back");
    };
    let rewritten = model::export(&reread, &again, plain).expect("a converted file exports");
    assert_eq!(rewritten, written, "the conversion is not stable");
});
