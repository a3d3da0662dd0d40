//! Fuzz target `gltf`: see `viscut_fuzz::Target::Gltf`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    viscut_fuzz::Target::Gltf.run(data);
});
