//! SVCs and VCF cuts against closed forms, the culling identity, and whole runs.

use glam::Vec3;
use viscut_core::format::DataFile;
use viscut_core::tree::{DirectionTree, LeafOrdering, build_direction_tree};
use viscut_mesh::{LoadOptions, Mesh, load, primitives};
use viscut_precompute::svc::SvcWorker;
use viscut_precompute::vcf::{Culling, VcfWorker};
use viscut_precompute::{PrecomputeParams, Precomputer, source_hash};
use viscut_trace::{Backend, RayOffset, build};

fn tree(k: u32) -> DirectionTree {
    build_direction_tree(
        &viscut_core::sphere::RepulsionParams::with_log2_n(k),
        LeafOrdering::MedianSplit,
    )
    .unwrap()
}

fn small_bunny() -> Option<Mesh> {
    let p = viscut_testkit::data_dir::shared_file("models/bunny_npm_1839v.ply")?;
    let mut m = load(&p, &LoadOptions::default()).unwrap().mesh;
    m.fit(1.0);
    Some(m)
}

#[test]
fn convex_objects_do_not_shadow_themselves() {
    let t = tree(12);
    let s = primitives::icosphere(1.0, 3);
    for backend in Backend::available() {
        let occ = build(backend, &s.positions, &s.triangles).unwrap();
        let mut w = SvcWorker::new(
            &t,
            occ.as_ref(),
            RayOffset::for_radius(1.0),
            viscut_core::svc::SvcFunction::VisibilityCosine,
        );
        let (mut lit, mut blocked) = (0usize, 0usize);
        for v in (0..s.positions.len()).step_by(7) {
            let n = s.normals[v];
            let f = w.function(s.positions[v], n).to_vec();
            for (d, val) in t.leaf_dirs().iter().zip(&f) {
                let c = n.dot(*d);
                if c > 0.05 {
                    lit += 1;
                    if *val == 0.0 {
                        blocked += 1;
                    }
                } else if c <= 0.0 {
                    assert_eq!(*val, 0.0);
                } else {
                    assert!(*val == 0.0 || *val == c);
                }
            }
        }
        assert_eq!(
            blocked,
            0,
            "{}: {blocked} of {lit} directions blocked on a convex sphere",
            backend.name()
        );
    }
}

#[test]
fn culling_gives_the_cuts_of_tracing_everything() {
    let Some(m) = small_bunny() else { return };
    let t = tree(12);
    let occ = build(Backend::Bvh, &m.positions, &m.triangles).unwrap();
    let (c, r) = m.bounding_sphere();
    let params = PrecomputeParams::small(12, 8, 4);
    let field = viscut_core::field::FieldGeometry::new(params.field, c, r).unwrap();
    let mut culled = VcfWorker::new(&t, occ.as_ref(), c, r, Culling::BoundingSphere);
    let mut full = VcfWorker::new(&t, occ.as_ref(), c, r, Culling::Off);
    let mut positive = params.vcf;
    positive.max_error = 0.1;
    for i in (0..field.point_count()).step_by(3) {
        let p = field.point(i);
        assert_eq!(
            culled.function(p).to_vec(),
            full.function(p).to_vec(),
            "function at point {i}"
        );
        assert_eq!(
            culled.cut(p, &params.vcf),
            full.cut(p, &params.vcf),
            "zero-threshold cut at point {i}"
        );
        assert_eq!(
            culled.cut(p, &positive),
            full.cut(p, &positive),
            "thresholded cut at point {i}"
        );
    }
    assert!(
        culled.rays < full.rays / 2,
        "culling traced {} of {} rays",
        culled.rays,
        full.rays
    );
}

#[test]
fn a_run_writes_a_file_that_opens() {
    let Some(m) = small_bunny() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bunny.vcut");
    let params = PrecomputeParams::small(10, 4, 4);
    let mut job = Precomputer::new(&m, &params);
    job.chunk_vertices = 500;
    let report = job.run(&out).unwrap();
    assert_eq!(report.chunks_computed, 4 + 4);
    let f = DataFile::open(&out, Some(&source_hash(&m, &params))).unwrap();
    assert_eq!(f.svc_streams().len(), m.positions.len());
    assert_eq!(f.vcf_streams().unwrap().len(), 4 * 6 * 16);
    assert!(!viscut_precompute::partial::partial_dir(&out).exists());
    // Points deep inside the object see it everywhere, far points see it small.
    let st = f.stats();
    assert!(
        st.svc.mean > 50.0 && st.vcf.as_ref().unwrap().mean > 1.0,
        "{st:?}"
    );
    // Other parameters make the file stale.
    let other = PrecomputeParams::small(10, 4, 8);
    assert!(DataFile::open(&out, Some(&source_hash(&m, &other))).is_err());
    let _ = Vec3::ZERO;
}

#[test]
fn a_ground_field_holds_the_visibility_above_its_plane() {
    // A teapot standing on y = 0; no shared data needed.
    let mut m = primitives::teapot(4);
    m.fit(1.0);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("teapot.vcut");
    let mut params = PrecomputeParams::small(10, 4, 4);
    params.ground_height = Some(0.0);
    params.ground_field = viscut_core::field::GroundFieldParams {
        near_rings: 6,
        far_rings: 3,
        sectors: 12,
        ..Default::default()
    };
    let t = tree(10);
    let mut job = Precomputer::new(&m, &params);
    job.tree = Some(&t);
    // One back end on both sides: batches of other sizes must not change a ray.
    job.backend = Backend::Bvh;
    let report = job.run(&out).unwrap();
    // The base points, then those the refinement near the teapot's foot added.
    assert!(report.contact_points > 0, "{report:?}");
    assert_eq!(report.ground_points, 9 * 12 + report.contact_points);
    let f = DataFile::open(&out, Some(&source_hash(&m, &params))).unwrap();
    let header = f.params().ground.expect("a ground field");
    assert_eq!(header.height, 0.0);
    let ground = f.ground_field().unwrap().expect("a ground field");
    assert_eq!(ground.refinement().point_count(), report.contact_points);
    let cuts = f.ground_streams().unwrap();
    assert_eq!(cuts.len(), ground.point_count());
    // Each cut is the object's visibility from its point (lifted by GROUND_LIFT ray
    // offsets, rounding only) at every leaf above the horizon, traced without any
    // culling.
    let occ = build(Backend::Bvh, &m.positions, &m.triangles).unwrap();
    let (c, r) = m.bounding_sphere();
    let mut full = VcfWorker::new(&t, occ.as_ref(), c, r, Culling::Off);
    let lift = Vec3::Y * viscut_precompute::GROUND_LIFT * params.ray_offset * r;
    let (mut shadowed, mut compared) = (0usize, 0usize);
    for i in 0..ground.point_count() {
        let want = full.function(ground.point(i) + lift).to_vec();
        let got = cuts.cut(i).to_cut(10).unwrap().expand(10);
        for (s, d) in t.leaf_dirs().iter().enumerate() {
            if d.y >= 0.0 {
                assert_eq!(got[s], want[s], "point {i}, leaf {s}");
                compared += 1;
                shadowed += usize::from(want[s] == 0.0);
            } else {
                assert_eq!(got[s], 1.0, "below the horizon: untraced, 1");
            }
        }
    }
    assert!(shadowed > compared / 50, "{shadowed} of {compared}");
    // Switched off, the ground field's settings no longer enter the data's identity.
    params.ground_field.enabled = false;
    let off = source_hash(&m, &params);
    params.ground_height = None;
    assert_eq!(off, source_hash(&m, &params));
    // A plane that misses the field is refused.
    params.ground_field.enabled = true;
    params.ground_height = Some(100.0);
    assert!(Precomputer::new(&m, &params).run(&out).is_err());
}
