//! Fuzz target `exr`: see `viscut_fuzz::Target::Exr`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Exr.run(data);
});
