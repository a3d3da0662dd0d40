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

/// The projection against its definition, sub-texel by sub-texel: each sub-texel's
/// radiance times its solid angle goes whole to the leaf nearest its centre, the map
/// turned by whole sub-columns. Both the shift path (4 sub-texels per edge) and the
/// division path (3) of the run sums, at rotations that wrap around the seam.
#[test]
fn projection_equals_the_sub_texel_sum() {
    use crate::sphere::NearestDirection;
    let t = tree(9);
    let (w, h) = (48, 24);
    let texels: Vec<[f32; 3]> = (0..w * h)
        .map(|i| {
            let (r, c) = (i / w, i % w);
            let v = 1.0 + ((r * 7 + c * 3) % 11) as f32 * 0.25;
            [v, v * 0.5 + c as f32 * 0.01, 2.0 - r as f32 * 0.03]
        })
        .collect();
    let map = EnvMap::new(w, h, texels).unwrap().0;
    let nearest = NearestDirection::new(t.leaf_dirs());
    for sub in [4usize, 3] {
        let p = EnvProjector::new(&t, w, h, sub).unwrap();
        let (sw, sh) = (w * sub, h * sub);
        for rot in [0.0f32, 0.77, -2.9] {
            let shift = ((-rot / p.rotation_step()).round() as i64).rem_euclid(sw as i64);
            let mut want = vec![[0.0f64; 3]; t.leaf_dirs().len()];
            for sr in 0..sh {
                let theta = std::f32::consts::PI * (sr as f32 + 0.5) / sh as f32;
                let (t0, t1) = (
                    std::f64::consts::PI * sr as f64 / sh as f64,
                    std::f64::consts::PI * (sr + 1) as f64 / sh as f64,
                );
                let band = std::f64::consts::TAU / sw as f64 * (t0.cos() - t1.cos());
                for j in 0..sw {
                    let phi = std::f32::consts::TAU * (j as f32 + 0.5) / sw as f32;
                    let leaf = nearest.nearest(spherical_direction(theta, phi)) as usize;
                    let shown = (j as i64 - shift).rem_euclid(sw as i64) as usize / sub;
                    let tx = map.texel(sr / sub, shown);
                    for k in 0..3 {
                        want[leaf][k] += tx[k] as f64 * band;
                    }
                }
            }
            let got = p.project(&map, rot).unwrap();
            for (s, (g, e)) in got.leaves().iter().zip(&want).enumerate() {
                for k in 0..3 {
                    let err = (g[k] as f64 - e[k]).abs();
                    assert!(
                        err <= 1e-6 * e[k].abs() + 1e-12,
                        "sub {sub}, rotation {rot}, leaf {s}: {} vs {}",
                        g[k],
                        e[k]
                    );
                }
            }
        }
    }
}

/// The light tree against its definition node by node: every inner node the sum of its
/// two children in f64 (bit for bit, the same additions), its direction the normalised
/// luminance-weighted sum of its leaves' directions, or their mean where it has no
/// light; leaves keep their own direction.
#[test]
fn light_tree_nodes_are_their_childrens_sums() {
    let t = tree(13);
    let n = t.leaf_dirs().len();
    let leaves: Vec<[f64; 3]> = (0..n)
        .map(|s| {
            let v = ((s * 37) % 101) as f64 * 0.013;
            // A dark quarter, to reach the fallback to mean directions.
            if s < n / 4 {
                [0.0; 3]
            } else {
                [v, 0.5 * v + 1e-3, 2.0 - v]
            }
        })
        .collect();
    let lt = LightTree::from_leaves(13, &leaves, t.leaf_dirs());
    let total = 2 * n - 1;
    let (mut sums, mut lit, mut mean, mut weight) = (
        vec![[0.0f64; 3]; total],
        vec![glam::DVec3::ZERO; total],
        vec![glam::DVec3::ZERO; total],
        vec![0.0f64; total],
    );
    for s in 0..n {
        let l = leaves[s];
        let y = (0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2]).max(0.0);
        let d = t.leaf_dirs()[s].as_dvec3();
        (
            sums[n - 1 + s],
            lit[n - 1 + s],
            mean[n - 1 + s],
            weight[n - 1 + s],
        ) = (l, d * y, d, y);
    }
    for i in (0..n - 1).rev() {
        let (a, b) = (2 * i + 1, 2 * i + 2);
        sums[i] = std::array::from_fn(|k| sums[a][k] + sums[b][k]);
        (lit[i], mean[i], weight[i]) = (lit[a] + lit[b], mean[a] + mean[b], weight[a] + weight[b]);
    }
    let mut fallbacks = 0;
    for i in 0..total {
        assert_eq!(lt.nodes()[i], sums[i].map(|c| c as f32), "node {i}");
        let want = if i >= n - 1 {
            t.leaf_dirs()[i - (n - 1)]
        } else if weight[i] > 0.0 && lit[i].length() > 1e-6 * weight[i] {
            (lit[i] / lit[i].length()).as_vec3()
        } else {
            fallbacks += 1;
            mean[i].normalize_or(glam::DVec3::Y).as_vec3()
        };
        assert_eq!(lt.dirs()[i], want, "direction of node {i}");
    }
    assert!(fallbacks > 100, "the dark nodes take their mean direction");
}
