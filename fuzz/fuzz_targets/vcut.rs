//! Fuzz target `vcut`: see `viscut_fuzz::Target::Vcut`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Vcut.run(data);
});
