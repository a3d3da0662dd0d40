//! Fuzz target `vcol`: see `viscut_fuzz::Target::Vcol`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Vcol.run(data);
});
