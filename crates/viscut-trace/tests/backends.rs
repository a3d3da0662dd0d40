//! Both back ends against closed forms and against each other.

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::sphere::{RepulsionParams, generate_directions};
use viscut_mesh::{LoadOptions, load, primitives};
use viscut_trace::{Backend, Occluder, Ray, RayOffset, build};

fn backends(p: &[Vec3], t: &[[u32; 3]]) -> Vec<Box<dyn Occluder>> {
    Backend::available()
        .into_iter()
        .map(|b| build(b, p, t).unwrap())
        .collect()
}

#[test]
fn a_sphere_blocks_exactly_its_cap() {
    let s = primitives::icosphere(1.0, 5);
    let dirs = generate_directions(&RepulsionParams::with_log2_n(12)).unwrap();
    let origin = Vec3::new(0.0, 0.0, 3.0);
    for occ in backends(&s.positions, &s.triangles) {
        let mut out = vec![false; dirs.len()];
        occ.occluded_from(origin, &dirs, 0.0, &mut out);
        // Rays towards the sphere within its angular radius asin(1/3) hit; well outside miss.
        let cos_cap = (1.0f32 - 1.0 / 9.0).sqrt();
        for (d, hit) in dirs.iter().zip(&out) {
            let c = d.dot(-origin.normalize());
            if c > cos_cap + 0.01 {
                assert!(*hit, "{}: {d} should hit", occ.name());
            } else if c < cos_cap - 0.01 {
                assert!(!*hit, "{}: {d} should miss", occ.name());
            }
        }
        // tfar bounds the segment (off the z axis, which runs along an edge).
        let mut one = [true];
        let o = Vec3::new(0.013, 0.021, 3.0);
        occ.occluded(
            &[Ray {
                origin: o,
                dir: -Vec3::Z,
                tnear: 0.0,
                tfar: 1.5,
            }],
            &mut one,
        );
        assert!(!one[0], "{}", occ.name());
        occ.occluded(
            &[Ray {
                origin: o,
                dir: -Vec3::Z,
                tnear: 0.0,
                tfar: 2.5,
            }],
            &mut one,
        );
        assert!(one[0], "{}", occ.name());
        occ.occluded(
            &[Ray {
                origin: o,
                dir: -Vec3::Z,
                tnear: 2.5,
                tfar: 10.0,
            }],
            &mut one,
        );
        assert!(one[0], "{}: the far side", occ.name());
    }
}

#[test]
fn back_ends_agree_on_the_bunny() {
    let Some(path) = viscut_testkit::data_dir::shared_file("models/bunny_npm_1839v.ply") else {
        return;
    };
    let m = load(&path, &LoadOptions::default()).unwrap().mesh;
    let occ = backends(&m.positions, &m.triangles);
    if occ.len() < 2 {
        eprintln!("skipped: only the bvh back end is compiled in (build with --features embree)");
        return;
    }
    let dirs = generate_directions(&RepulsionParams::with_log2_n(12)).unwrap();
    let (_, r) = m.bounding_sphere();
    let off = RayOffset::for_radius(r);
    let (rays, disagree): (usize, usize) = (0..m.positions.len())
        .into_par_iter()
        .map(|v| {
            let o = m.positions[v] + m.normals[v] * off.normal;
            let mut a = vec![false; dirs.len()];
            let mut b = vec![false; dirs.len()];
            occ[0].occluded_from(o, &dirs, off.tnear, &mut a);
            occ[1].occluded_from(o, &dirs, off.tnear, &mut b);
            (dirs.len(), a.iter().zip(&b).filter(|(x, y)| x != y).count())
        })
        .reduce(|| (0, 0), |x, y| (x.0 + y.0, x.1 + y.1));
    let rate = disagree as f64 / rays as f64;
    eprintln!("bvh vs embree: {disagree} of {rays} rays disagree ({rate:.2e})");
    assert!(rate < 1e-5, "{rate}");
}

#[test]
fn negative_zero_directions_hit() {
    let s = primitives::icosphere(1.0, 3);
    for occ in backends(&s.positions, &s.triangles) {
        let mut out = [false; 2];
        occ.occluded_from(
            Vec3::new(0.013, 0.021, 3.0),
            &[-Vec3::Z, Vec3::new(-0.0, 0.0, -1.0)],
            0.0,
            &mut out,
        );
        assert_eq!(out, [true, true], "{}", occ.name());
    }
}

/// Issue 13: a ray that starts just above a flat ground and points at it hits it, at
/// every height down to 10⁻⁶, and only within its [t_near, t_far].
#[test]
fn rays_from_just_above_a_surface_hit_it() {
    let g = primitives::ground(4.0, 9);
    let down = Vec3::new(0.1, -1.0, 0.2).normalize();
    for occ in backends(&g.positions, &g.triangles) {
        for y in [1e-1f32, 1e-3, 1e-4, 3e-5, 1e-5, 1e-6] {
            let o = Vec3::new(0.01, y, 0.013);
            let mut hit = [false];
            occ.occluded_from(o, &[down], 0.0, &mut hit);
            assert!(
                hit[0],
                "{}: a ray from {y} above the ground missed it",
                occ.name()
            );
            // The hit lies at t = y / cos: a segment that ends before it misses.
            let t = y / -down.y;
            let mut seg = [false; 2];
            occ.occluded(
                &[
                    Ray {
                        origin: o,
                        dir: down,
                        tnear: 0.0,
                        tfar: 0.5 * t,
                    },
                    Ray {
                        origin: o,
                        dir: down,
                        tnear: 0.0,
                        tfar: 2.0 * t,
                    },
                ],
                &mut seg,
            );
            assert_eq!(seg, [false, true], "{} at {y}", occ.name());
        }
    }
}

#[test]
fn refuses_bad_geometry() {
    assert!(build(Backend::Bvh, &[Vec3::ZERO], &[]).is_err());
    assert!(build(Backend::Bvh, &[Vec3::ZERO], &[[0, 1, 2]]).is_err());
    if !cfg!(feature = "embree") {
        assert!(build(Backend::Embree, &[Vec3::ZERO; 3], &[[0, 1, 2]]).is_err());
    }
}

/// Issue 13: from just above a vertex of a ground grid (where rays meet shared edges and
/// flat boxes meet) and above a triangle's inside, every downward ray hits the ground.
#[test]
fn no_ray_slips_through_a_ground_grid() {
    let g = primitives::ground(4.0, 9);
    let dirs = generate_directions(&RepulsionParams::with_log2_n(10)).unwrap();
    let down: Vec<Vec3> = dirs.iter().copied().filter(|d| d.y < 0.0).collect();
    for occ in backends(&g.positions, &g.triangles) {
        for (x, z) in [(0.0f32, 0.0f32), (0.5, -1.0), (0.123, 0.0738)] {
            for y in [1e-3f32, 1e-5, 3.75e-6, 1e-6] {
                let mut hit = vec![false; down.len()];
                occ.occluded_from(Vec3::new(x, y, z), &down, 0.25 * y, &mut hit);
                let missed = hit.iter().filter(|h| !**h).count();
                assert_eq!(
                    missed,
                    0,
                    "{}: {missed} of {} rays from ({x}, {y}, {z})",
                    occ.name(),
                    down.len()
                );
            }
        }
    }
}
