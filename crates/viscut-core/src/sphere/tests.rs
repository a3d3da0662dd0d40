//! Unit tests of direction generation, neighbour queries and uniformity.

use super::*;
use glam::Vec3;
use rand::{RngExt, SeedableRng};

#[test]
fn deterministic_for_a_seed() {
    let p = RepulsionParams {
        log2_n: 10,
        iterations: 20,
        ..Default::default()
    };
    let a = generate_directions(&p).unwrap();
    let b = generate_directions(&p).unwrap();
    assert_eq!(a, b);
    let c = generate_directions(&RepulsionParams { seed: 2, ..p }).unwrap();
    assert_ne!(a, c);
}

#[test]
fn repulsion_improves_uniformity() {
    let base = RepulsionParams {
        log2_n: 11,
        iterations: 0,
        ..Default::default()
    };
    let before = uniformity(&generate_directions(&base).unwrap());
    let after = uniformity(
        &generate_directions(&RepulsionParams {
            iterations: 60,
            ..base
        })
        .unwrap(),
    );
    assert!(after.nn_ratio > before.nn_ratio, "{before:?} -> {after:?}");
    assert!(after.nn_ratio > 0.75, "{after:?}");
    assert!(after.area_std < 0.05, "{after:?}");
}

#[test]
fn voronoi_areas_tile_the_sphere() {
    let d = generate_directions(&RepulsionParams::with_log2_n(9)).unwrap();
    let total: f64 = voronoi_areas(&d).iter().sum();
    assert!((total - 4.0 * std::f64::consts::PI).abs() < 1e-9, "{total}");
    // Octahedron: six equal cells of 4π/6.
    let oct = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
    for a in voronoi_areas(&oct) {
        assert!((a - 4.0 * std::f64::consts::PI / 6.0).abs() < 1e-9, "{a}");
    }
}

#[test]
fn nearest_matches_brute_force() {
    let d = generate_directions(&RepulsionParams {
        log2_n: 10,
        iterations: 10,
        ..Default::default()
    })
    .unwrap();
    let nd = NearestDirection::new(&d);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    for _ in 0..2000 {
        let q = Vec3::new(
            rng.random::<f32>() - 0.5,
            rng.random::<f32>() - 0.5,
            rng.random::<f32>() - 0.5,
        )
        .normalize();
        let brute = d
            .iter()
            .enumerate()
            .fold((f32::NEG_INFINITY, 0u32), |acc, (i, v)| {
                let dot = v.dot(q);
                if dot > acc.0 { (dot, i as u32) } else { acc }
            })
            .1;
        let got = nd.nearest(q);
        assert_eq!(d[got as usize].dot(q), d[brute as usize].dot(q));
    }
}

#[test]
fn rejects_bad_parameters() {
    assert!(generate_directions(&RepulsionParams::with_log2_n(3)).is_err());
    assert!(generate_directions(&RepulsionParams::with_log2_n(17)).is_err());
}
