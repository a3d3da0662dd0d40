//! The identity of an object's data: the hashes that say which mesh and parameters a
//! data file was made from, the staleness check built on them, and the search for a
//! file whose VCF cuts another run can take over.
//!
//! - The **source hash** covers the geometry and every parameter that decides the cuts
//!   (METHOD.md "Cuts": directions, tree, thresholds, field), not the codings, which
//!   decide only how the cuts are stored.
//! - The **VCF hash** covers what decides the VCF cuts alone (positions and triangles,
//!   directions, ordering, field, VCF thresholds): two objects that differ only in
//!   normals or SVC settings share VCF cuts.

use std::path::Path;

use viscut_core::field::GroundFieldParams;
use viscut_core::format::DataFile;
use viscut_mesh::Mesh;

use crate::PrecomputeParams;

/// What stands for the ground-field parameters in the identity of an object without a
/// ground field: the defaults until the sectors became 512 (issue 13), kept fixed so
/// that those objects' identities, and their data files, stay as they were.
const GROUNDLESS: GroundFieldParams = GroundFieldParams {
    enabled: true,
    near_rings: 96,
    far_rings: 32,
    sectors: 256,
    near: 2.0,
    contact: 0.03,
    contact_cell: 0.002,
    contact_spread: 0.001,
    contact_budget: 1.0,
};

/// The hash that identifies an object's data: its geometry and every parameter that
/// decides the cuts. The codings are left out: they decide how the cuts are stored, not
/// what they are, so a file re-encoded losslessly (`viscut convert`) keeps its identity.
pub fn source_hash(mesh: &Mesh, params: &PrecomputeParams) -> [u8; 32] {
    let mut h = blake3::Hasher::new();
    h.update(b"viscut-precompute-v1");
    mesh.hash_into(&mut h);
    let height = params.ground_field_height();
    if height.is_some() {
        h.update(crate::tracers::GROUND_LIFT_RULE);
        h.update(&crate::tracers::GROUND_LIFT.to_le_bytes());
    }
    if height.is_some() && params.ground_field.refines() {
        // The refinement's fixed rules decide its points as much as its parameters.
        h.update(crate::contact::RULE);
    }
    let canonical = PrecomputeParams {
        coding: PrecomputeParams::default().coding,
        svc_values: PrecomputeParams::default().svc_values,
        vcf_values: PrecomputeParams::default().vcf_values,
        // Without a ground field its parameters decide nothing: a fixed set stands for
        // them (not the current defaults, so that changing a default recomputes no
        // object without a ground field).
        ground_height: height,
        ground_field: if height.is_some() {
            params.ground_field
        } else {
            GROUNDLESS
        },
        ..params.clone()
    };
    // serde_json writes fields in declaration order and floats exactly.
    h.update(
        serde_json::to_string(&canonical)
            .expect("parameters serialise")
            .as_bytes(),
    );
    *h.finalize().as_bytes()
}

/// The hash of what decides the VCF cuts alone: geometry (positions and triangles,
/// not normals), directions, tree ordering, field and VCF thresholds.
pub fn vcf_hash(mesh: &Mesh, params: &PrecomputeParams) -> [u8; 32] {
    let mut h = blake3::Hasher::new();
    h.update(b"viscut-vcf-v1");
    for p in &mesh.positions {
        for c in p.to_array() {
            h.update(&c.to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        for i in t {
            h.update(&i.to_le_bytes());
        }
    }
    if params.ground_field_height().is_some() {
        // A donor's ground cuts are taken over with its VCF cuts.
        h.update(crate::tracers::GROUND_LIFT_RULE);
        h.update(&crate::tracers::GROUND_LIFT.to_le_bytes());
    }
    let part = (
        &params.directions,
        &params.ordering,
        &params.field,
        &params.vcf,
    );
    h.update(
        serde_json::to_string(&part)
            .expect("parameters serialise")
            .as_bytes(),
    );
    *h.finalize().as_bytes()
}

/// Finds, among the `.vcut` files of `dir`, one whose VCF cuts this object can take
/// over (same VCF hash), for a run that changes only SVC settings.
pub fn find_vcf_donor(dir: &Path, hash: &[u8; 32], except: &Path) -> Option<DataFile> {
    let entries = std::fs::read_dir(dir).ok()?;
    for e in entries.flatten() {
        let p = e.path();
        if p == except || p.extension().and_then(|x| x.to_str()) != Some("vcut") {
            continue;
        }
        if DataFile::read_params(&p).is_ok_and(|d| d.vcf_hash == *hash)
            && let Ok(f) = DataFile::open(&p, None)
        {
            return Some(f);
        }
    }
    None
}

/// Checks a finished file against a mesh and parameters.
pub fn is_current(path: &Path, mesh: &Mesh, params: &PrecomputeParams) -> bool {
    DataFile::open(path, Some(&source_hash(mesh, params))).is_ok()
}

#[cfg(test)]
mod tests {
    use viscut_core::cut::{CutCoding, ValueCoding};
    use viscut_core::svc::SvcFunction;
    use viscut_mesh::primitives;

    use super::*;

    #[test]
    fn codings_do_not_enter_the_source_hash() {
        let m = primitives::icosphere(1.0, 1);
        let p = PrecomputeParams::small(8, 2, 2);
        let mut q = p.clone();
        q.coding = CutCoding::Index;
        q.svc_values = ValueCoding::U8;
        q.vcf_values = ValueCoding::U8;
        assert_eq!(source_hash(&m, &p), source_hash(&m, &q));
        q.svc.max_error = 0.01;
        assert_ne!(source_hash(&m, &p), source_hash(&m, &q));
    }

    #[test]
    fn the_vcf_hash_ignores_svc_settings_and_normals() {
        let m = primitives::icosphere(1.0, 1);
        let p = PrecomputeParams::small(8, 2, 2);
        let mut q = p.clone();
        q.svc_function = SvcFunction::VisibilityCosine;
        q.svc.max_solid_angle = 1.0;
        let mut flipped = m.clone();
        for n in &mut flipped.normals {
            *n = -*n;
        }
        assert_eq!(vcf_hash(&m, &p), vcf_hash(&flipped, &q));
        assert_ne!(source_hash(&m, &p), source_hash(&flipped, &p));
        q.vcf.max_error = 0.1;
        assert_ne!(vcf_hash(&m, &p), vcf_hash(&m, &q));
        let mut moved = m.clone();
        moved.positions[0].x += 0.5;
        assert_ne!(vcf_hash(&m, &p), vcf_hash(&moved, &p));
    }

    #[test]
    fn a_missing_file_is_not_current_and_donates_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let m = primitives::icosphere(1.0, 1);
        let p = PrecomputeParams::small(8, 2, 2);
        assert!(!is_current(&dir.path().join("none.vcut"), &m, &p));
        std::fs::write(dir.path().join("junk.vcut"), b"not a data file").unwrap();
        let hash = vcf_hash(&m, &p);
        assert!(find_vcf_donor(dir.path(), &hash, Path::new("")).is_none());
        assert!(find_vcf_donor(&dir.path().join("absent"), &hash, Path::new("")).is_none());
    }
}
