//! Fuzz target `obj`: see `viscut_fuzz::Target::Obj`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Obj.run(data);
});
