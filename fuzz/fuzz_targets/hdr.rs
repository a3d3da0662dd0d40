//! Fuzz target `hdr`: see `viscut_fuzz::Target::Hdr`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Hdr.run(data);
});
