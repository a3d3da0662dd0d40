//! Issue 14, item 4: a run estimates its memory and disk before the long work, and
//! refuses — with the estimate and the flag — when there is less; the estimate is
//! close to what the run then writes.

use viscut_mesh::{Mesh, primitives};
use viscut_precompute::estimate::{Resource, ResourceCheck};
use viscut_precompute::{PrecomputeError, PrecomputeParams, Precomputer};
use viscut_trace::Backend;

/// A shape that shadows itself (the Newell teapot, fitted to 1) and one that does not.
fn shapes() -> Vec<(&'static str, Mesh)> {
    let mut teapot = primitives::teapot(4);
    teapot.fit(1.0);
    vec![
        ("teapot", teapot),
        ("sphere", primitives::icosphere(0.5, 2)),
    ]
}

fn params() -> PrecomputeParams {
    let mut p = PrecomputeParams::small(10, 4, 4);
    p.ground_height = Some(0.0);
    p
}

#[test]
fn the_estimate_is_close_to_the_data_written() {
    for (name, mesh) in shapes() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o.vcut");
        let p = params();
        let mut job = Precomputer::new(&mesh, &p);
        job.backend = Backend::Bvh;
        let r = job.run(&out).unwrap();
        let (est, real) = (r.estimate.data_bytes as f64, r.data_bytes as f64);
        assert!(r.estimate.sampled > 0, "{name}");
        // The estimate is an upper one for these smooth shapes, and not far above.
        assert!(
            est >= 0.9 * real && est <= 1.6 * real,
            "{name}: estimated {est} bytes, wrote {real}"
        );
        assert_eq!(r.estimate.disk_bytes, 2 * r.estimate.data_bytes, "{name}");
        assert!(r.estimate.memory_bytes > r.estimate.disk_bytes, "{name}");
    }
}

#[test]
fn a_run_that_does_not_fit_is_refused_before_it_starts() {
    let (_, mesh) = shapes().remove(0);
    let p = params();
    for (memory, disk, lacking) in [
        (1 << 20, u64::MAX, Resource::Memory),
        (u64::MAX, 16 << 10, Resource::Disk),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o.vcut");
        let mut job = Precomputer::new(&mesh, &p);
        job.backend = Backend::Bvh;
        job.resources = ResourceCheck::Limits { memory, disk };
        let e = job.run(&out).unwrap_err();
        let PrecomputeError::Resources {
            resource,
            needed,
            available,
            ..
        } = &e
        else {
            panic!("{e}")
        };
        assert_eq!(*resource, lacking);
        assert!(needed > available);
        let m = e.to_string();
        assert!(
            m.contains(&resource.to_string()) && m.contains("--no-resource-check"),
            "{m}"
        );
        // Nothing was started: no output, no partial folder.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{m}");
        // With the check off, the same run goes through.
        job.resources = ResourceCheck::Off;
        job.run(&out).unwrap();
    }
}
