//! Fuzz target `scene`: see `viscut_fuzz::Target::Scene`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Scene.run(data);
});
