//! Unit tests of environment maps, the sky, the projection and the light tree.

use super::*;
use crate::sphere::{RepulsionParams, generate_directions};
use crate::tree::DirectionTree;
use crate::tree::LeafOrdering;
use glam::Vec3;

fn tree(k: u32) -> DirectionTree {
    let d = generate_directions(&RepulsionParams::with_log2_n(k)).unwrap();
    DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap()
}

#[test]
fn orientation_matches_the_data_readme() {
    let m = EnvMap::new(4, 2, vec![[0.0; 3]; 8]).unwrap().0;
    // Centre of the image looks along +Z; row 0 is up.
    let centre = spherical_direction(std::f32::consts::FRAC_PI_2, std::f32::consts::PI);
    assert!((centre - Vec3::Z).length() < 1e-6);
    assert!(m.texel_direction(0, 0).y > 0.0);
}

#[test]
fn projection_keeps_energy_and_rotation_too() {
    let t = tree(10);
    let sky = SkyParams {
        width: 256,
        ..SkyParams::default()
    };
    let map = sky.render().unwrap();
    let p = EnvProjector::new(&t, map.width(), map.height(), 4).unwrap();
    let want = map.integral();
    for rot in [0.0f32, 0.3, -2.0, 7.0] {
        let lt = p.project(&map, rot).unwrap();
        let total = lt.total();
        for k in 0..3 {
            let rel = (total[k] as f64 - want[k]).abs() / want[k];
            assert!(rel < 1e-5, "rotation {rot}: {} vs {}", total[k], want[k]);
        }
    }
}

#[test]
fn sun_energy_matches_its_disc() {
    let sky = SkyParams::sun_only(40.0, 10.0, 1.5, 1000.0);
    let map = sky.render().unwrap();
    let e = map.integral()[0];
    let r = 1.5f64.to_radians();
    let disc = std::f64::consts::TAU * (1.0 - r.cos()) * 1000.0;
    assert!((e - disc).abs() / disc < 0.01, "{e} vs {disc}");
}

#[test]
fn rotation_moves_the_sun() {
    let t = tree(10);
    let sky = SkyParams {
        width: 256,
        ..SkyParams::sun_only(30.0, 0.0, 3.0, 100.0)
    };
    let map = sky.render().unwrap();
    let p = EnvProjector::new(&t, 256, 128, 2).unwrap();
    let brightest = |rot: f32| {
        let lt = p.project(&map, rot).unwrap();
        let (i, _) = lt
            .leaves()
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[0].total_cmp(&b.1[0]))
            .unwrap();
        t.leaf_dirs()[i]
    };
    for psi in [1.0f32, 90f32.to_radians(), -2.5] {
        let moved = brightest(psi);
        // Mitsuba 3's `rotate([0, 1, 0], ψ)`: right-handed about +Y (glam's too).
        let want = glam::Mat3::from_rotation_y(psi) * spherical_direction(60f32.to_radians(), 0.0);
        assert!(moved.dot(want) > 0.99, "ψ = {psi}: {moved} vs {want}");
        // The azimuth φ − ψ, and the background agrees: the sun is seen where the
        // projection puts it.
        assert!(want.dot(spherical_direction(60f32.to_radians(), -psi)) > 0.9999);
        assert!(map.radiance(want, psi)[0] > 50.0, "ψ = {psi}");
    }
    // A quarter turn takes +X to −Z, as the right-hand rule says.
    let q = glam::Mat3::from_rotation_y(90f32.to_radians()) * glam::Vec3::X;
    assert!(q.distance(-glam::Vec3::Z) < 1e-6);
}
