//! Issue 14, 7.: every single-byte change of a small data file is refused when it is
//! opened, or — where no check covers the byte — harmless: the file then serves the
//! same parameters and the same cuts, so every colour made from it is the same.

use std::path::Path;

use viscut_core::cut::Cut;
use viscut_core::format::{DataFile, DataParams};
use viscut_mesh::primitives::icosphere;
use viscut_precompute::{PrecomputeParams, Precomputer};

/// Everything a render takes from a data file: its parameters and every cut.
fn contents(f: &DataFile) -> (DataParams, Vec<Vec<Cut>>) {
    let big_h = f.params().directions.log2_n;
    let mut sets = vec![f.svc_streams()];
    sets.extend(f.vcf_streams());
    sets.extend(f.ground_streams());
    let cuts = sets
        .iter()
        .map(|s| {
            (0..s.len())
                .map(|i| s.cut(i).to_cut(big_h).unwrap())
                .collect()
        })
        .collect();
    (f.params().clone(), cuts)
}

#[test]
fn every_single_byte_change_is_refused_or_harmless() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sphere.vcut");
    let mesh = icosphere(0.5, 1);
    let mut params = PrecomputeParams::small(6, 2, 2);
    params.ground_height = Some(-0.5);
    // A small ground field: every section present, few bytes to flip.
    params.ground_field.near_rings = 2;
    params.ground_field.far_rings = 2;
    params.ground_field.sectors = 8;
    let mut job = Precomputer::new(&mesh, &params);
    job.progress = false;
    job.run(&out).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    let original = contents(&DataFile::open(&out, None).unwrap());
    let name = Path::new("mutated.vcut");
    let (mut refused, mut harmless) = (0usize, 0usize);
    for at in 0..bytes.len() {
        for flip in [0x01u8, 0x80, 0xff] {
            let mut b = bytes.clone();
            b[at] ^= flip;
            match DataFile::from_bytes(name, b, None) {
                Err(e) => {
                    assert!(e.to_string().contains("mutated.vcut"), "{e}");
                    refused += 1;
                }
                Ok(f) => {
                    assert!(
                        contents(&f) == original,
                        "byte {at} ^ {flip:#04x} was accepted and changes the data"
                    );
                    harmless += 1;
                }
            }
        }
    }
    assert!(refused > 0);
    eprintln!(
        "{} bytes: {refused} changes refused, {harmless} accepted and harmless",
        bytes.len()
    );
}
