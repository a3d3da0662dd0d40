//! Fuzz target `ply`: see `viscut_fuzz::Target::Ply`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Ply.run(data);
});
