//! Unit tests of the sphere and ground fields.

use super::*;
use glam::Vec3;

fn geo() -> FieldGeometry {
    FieldGeometry::new(
        FieldParams {
            spheres: 4,
            grid: 8,
            ..Default::default()
        },
        Vec3::new(1.0, 2.0, 3.0),
        0.5,
    )
    .unwrap()
}

#[test]
fn lookup_at_a_sample_point_returns_it() {
    let g = geo();
    for idx in [0usize, 17, 100, 383, 384 + 200, g.point_count() - 1] {
        let p = g.point(idx);
        let l = g.lookup(p).unwrap();
        let (k, w) = l
            .weights
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        assert!(*w > 0.999, "point {idx}: {l:?}");
        assert_eq!(l.points[k] as usize, idx);
    }
}

#[test]
fn weights_sum_to_one_and_interpolate_position() {
    let g = geo();
    let mut rng = 12345u64;
    let mut next = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((rng >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    for _ in 0..5000 {
        let dir = Vec3::new(next(), next(), next()).normalize();
        let d = 0.1 + 5.0 * (next() + 1.0) / 2.0 * 0.95;
        let x = g.centre() + dir * d;
        let l = g.lookup(x).unwrap();
        let sum: f32 = l.weights.iter().sum();
        assert!((sum - 1.0).abs() < 1e-5);
        // The interpolated direction of the sample points is close to x's direction.
        let mut acc = Vec3::ZERO;
        for k in 0..8 {
            acc += (g.point(l.points[k] as usize) - g.centre()).normalize() * l.weights[k];
        }
        assert!(acc.normalize().dot(dir) > 0.99, "{dir} vs {acc}");
    }
    assert!(g.lookup(g.centre() + Vec3::X * 5.01).is_none());
}

#[test]
fn lookup_is_continuous_across_face_edges() {
    let g = geo();
    // Two points on either side of the +X/+Y edge get nearly the same field value
    // for a smooth function of the sample points.
    let f = |l: &FieldLookup| -> f32 {
        (0..8)
            .map(|k| l.weights[k] * (g.point(l.points[k] as usize) - g.centre()).normalize().z)
            .sum()
    };
    let a = g
        .lookup(g.centre() + Vec3::new(1.0, 0.999, 0.3).normalize() * 2.0)
        .unwrap();
    let b = g
        .lookup(g.centre() + Vec3::new(0.999, 1.0, 0.3).normalize() * 2.0)
        .unwrap();
    assert!((f(&a) - f(&b)).abs() < 0.02, "{} vs {}", f(&a), f(&b));
}

fn ground() -> GroundField {
    let f = FieldGeometry::new(FieldParams::default(), Vec3::new(1.0, 0.5, -2.0), 0.5).unwrap();
    GroundField::new(
        GroundFieldParams {
            near_rings: 12,
            far_rings: 6,
            sectors: 16,
            ..Default::default()
        },
        &f,
        0.0,
    )
    .unwrap()
}

#[test]
fn ground_field_rings_reach_the_spheres_range() {
    let g = ground();
    let r = g.radii();
    assert_eq!(r.len(), 18);
    assert!(r.windows(2).all(|w| w[1] > w[0]));
    // Evenly spaced out to 2 r = 1, then geometric to where y = 0 leaves the
    // outermost sphere (radius 5, centre 0.5 above the plane).
    assert!((r[11] - 1.0).abs() < 1e-5 && (r[1] - r[0] - 1.0 / 12.0).abs() < 1e-5);
    assert!((g.range() - (25.0f32 - 0.25).sqrt()).abs() < 1e-4);
    assert_eq!(g.point_count(), 18 * 16);
    assert!(g.covers_height(0.0) && !g.covers_height(0.01));
    let f = FieldGeometry::new(FieldParams::default(), Vec3::ZERO, 0.5).unwrap();
    assert!(GroundField::new(GroundFieldParams::default(), &f, 6.0).is_err());
}

#[test]
fn ground_lookup_returns_sample_points_and_interpolates() {
    let g = ground();
    for idx in [0usize, 5, 15, 16, 100, g.point_count() - 1] {
        let l = g.lookup(g.point(idx)).unwrap();
        let k = (0..4)
            .max_by(|&a, &b| l.weights[a].total_cmp(&l.weights[b]))
            .unwrap();
        assert!(l.weights[k] > 0.999, "point {idx}: {l:?}");
        assert_eq!(l.points[k] as usize, idx);
    }
    let mut rng = 99u64;
    let mut next = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 40) as f32 / (1u64 << 24) as f32
    };
    let c = Vec3::new(1.0, 0.0, -2.0);
    for _ in 0..5000 {
        let phi = next() * std::f32::consts::TAU;
        let rho = g.radii()[0] + next() * (g.range() - g.radii()[0]) * 0.999;
        let x = c + Vec3::new(rho * phi.cos(), 0.0, rho * phi.sin());
        let l = g.lookup(x).unwrap();
        assert!((l.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        // Interpolating the points' positions lands near x (exact in ρ, close in φ).
        let p: Vec3 = (0..4)
            .map(|k| g.point(l.points[k] as usize) * l.weights[k])
            .sum();
        let (rx, rp) = ((x - c).length(), (p - c).length());
        assert!((rx - rp).abs() < 0.03 * rx + 1e-4, "{x} vs {p}");
        assert!((x - c).normalize().dot((p - c).normalize()) > 0.99);
    }
    assert!(g.lookup(c + Vec3::X * (g.range() * 1.001)).is_none());
    // Across φ = 0 (sector M − 1 to sector 0) the lookup is continuous.
    let f = |x: Vec3| -> f32 {
        let l = g.lookup(x).unwrap();
        (0..4)
            .map(|k| l.weights[k] * g.point(l.points[k] as usize).z)
            .sum()
    };
    let a = f(c + Vec3::new(2.0, 0.0, 1e-4));
    let b = f(c + Vec3::new(2.0, 0.0, -1e-4));
    assert!((a - b).abs() < 1e-3, "{a} vs {b}");
}

#[test]
fn radii_follow_the_spacing() {
    let g = FieldGeometry::new(FieldParams::default(), Vec3::ZERO, 1.0).unwrap();
    assert!((g.radii()[0] - 0.2).abs() < 1e-6 && (g.range() - 10.0).abs() < 1e-5);
    assert_eq!(g.point_count(), 196_608);
    let geo = FieldGeometry::new(
        FieldParams {
            spacing: RadiusSpacing::Geometric,
            ..Default::default()
        },
        Vec3::ZERO,
        1.0,
    )
    .unwrap();
    assert!((geo.radii()[1] / geo.radii()[0] - geo.radii()[31] / geo.radii()[30]).abs() < 1e-4);
    assert!(
        FieldGeometry::new(
            FieldParams {
                inner: 2.0,
                outer: 1.0,
                ..Default::default()
            },
            Vec3::ZERO,
            1.0
        )
        .is_err()
    );
}

/// A small ground field, every cell within `cells` of the axis refined `levels` deep in
/// its lower-left quadrant chain.
fn refined(levels: u32, every_other: bool) -> GroundField {
    let base = GroundField::new(
        GroundFieldParams {
            near_rings: 6,
            far_rings: 2,
            sectors: 12,
            ..Default::default()
        },
        &geo(),
        2.0,
    )
    .unwrap();
    let mut b = RefinementBuilder::new(&base);
    b.seed(|l| l.centre().distance(base.centre()) < 0.4);
    for level in 0..levels {
        // Split every other leaf, so that levels of every depth sit side by side.
        let split: Vec<bool> = (0..b.frontier().len())
            .map(|i| !every_other || i % 2 == (level % 2) as usize)
            .collect();
        b.split(&split);
    }
    base.with_refinement(b.finish())
}

#[test]
fn a_refined_ground_field_returns_its_points_and_interpolates_position() {
    let g = refined(3, false);
    let r = g.refinement();
    assert!(
        r.point_count() > 50 && r.cell_count() >= 6,
        "{} points, {} cells",
        r.point_count(),
        r.cell_count()
    );
    // Every base point and every refinement point inside a base cell is found with
    // weight 1 at its own position (a point on a base cell's edge may be a T-junction
    // with an unrefined neighbour, which interpolates across it: see the module docs).
    let mask = (1 << refine::LEVELS) - 1;
    let base = g.base_point_count();
    let inside = |i: usize| {
        let [a, b] = r.lattice(i - base);
        a & mask != 0 && b & mask != 0
    };
    for idx in (0..g.point_count()).filter(|&i| i < base || inside(i)) {
        let p = g.point(idx);
        let l = g.lookup(p).unwrap();
        let got: f32 = (0..4)
            .filter(|&k| g.point(l.points[k] as usize).distance(p) < 1e-5)
            .map(|k| l.weights[k])
            .sum();
        assert!(got > 0.999, "point {idx} at {p}: {l:?}");
    }
    // Anywhere on the plane, with leaves of every depth side by side, the weights sum
    // to 1, and the weighted corners give the position back to within the cell's
    // curvature (the cells are polar).
    let g = refined(4, true);
    let c = g.centre();
    for i in 0..4000 {
        let (a, rho) = (
            i as f32 * 0.61803,
            0.17 + 0.5 * ((i * 7919) % 4000) as f32 / 4000.0,
        );
        let x = c + Vec3::new(rho * a.cos(), 0.0, rho * a.sin());
        let l = g.lookup(x).unwrap();
        assert!((l.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        assert!(l.weights.iter().all(|w| (-1e-6..=1.0 + 1e-6).contains(w)));
        let back: Vec3 = (0..4)
            .map(|k| g.point(l.points[k] as usize) * l.weights[k])
            .sum();
        assert!(back.distance(x) < 0.04 * rho + 1e-4, "{x}: {back}");
    }
}

#[test]
fn a_refinement_survives_its_bytes_and_refuses_damaged_ones() {
    let g = refined(3, true);
    let (rings, sectors) = (8, 12);
    let bytes = g.refinement().to_bytes();
    assert_eq!(
        &Refinement::from_bytes(&bytes, rings, sectors).unwrap(),
        g.refinement()
    );
    // Every word changed, and every truncation, is refused or leaves a refinement whose
    // lookups stay in range (none may panic).
    for w in 0..bytes.len() / 4 {
        for x in [1u32, 0x8000_0000, u32::MAX] {
            let mut b = bytes.clone();
            let v = u32::from_le_bytes(b[4 * w..4 * w + 4].try_into().unwrap()) ^ x;
            b[4 * w..4 * w + 4].copy_from_slice(&v.to_le_bytes());
            if let Ok(r) = Refinement::from_bytes(&b, rings, sectors) {
                let f = g.clone().with_refinement(r);
                for i in 0..200 {
                    let a = i as f32 * 0.7;
                    let x = f.centre()
                        + Vec3::new(0.3 * a.cos(), 0.0, 0.3 * a.sin()) * (i as f32 / 200.0);
                    let l = f.lookup(x).unwrap();
                    assert!(l.points.iter().all(|&p| (p as usize) < f.point_count()));
                }
            }
        }
    }
    for n in 0..bytes.len() {
        assert!(
            Refinement::from_bytes(&bytes[..n], rings, sectors).is_err(),
            "{n} bytes"
        );
    }
}

#[test]
fn spread_matches_a_leaf_by_leaf_sum() {
    use crate::cut::Cut;
    let big_h = 6;
    let dirs: Vec<Vec3> = (0..64)
        .map(|i| {
            let z = 1.0 - (i as f32 + 0.5) / 32.0;
            let a = i as f32 * 2.39996;
            let s = (1.0 - z * z).sqrt();
            Vec3::new(s * a.cos(), z, s * a.sin())
        })
        .collect();
    let prefix = refine::upper_weights(dirs.iter().copied());
    let cuts = [
        Cut::from_parts(big_h, vec![5, 4, 4], vec![1.0, 0.0, 1.0]).unwrap(),
        Cut::from_parts(
            big_h,
            vec![3; 8],
            (0..8).map(|i| (i % 3) as f32 / 2.0).collect(),
        )
        .unwrap(),
        Cut::root(big_h, 0.25),
    ];
    let refs: Vec<&Cut> = cuts.iter().collect();
    let dense: Vec<Vec<f32>> = cuts.iter().map(|c| c.expand(big_h)).collect();
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for (i, d) in dirs.iter().enumerate() {
        let w = f64::from(d.y.max(0.0));
        let vals: Vec<f32> = dense.iter().map(|v| v[i]).collect();
        let spread = vals.iter().copied().fold(f32::NEG_INFINITY, f32::max)
            - vals.iter().copied().fold(f32::INFINITY, f32::min);
        num += w * f64::from(spread);
        den += w;
    }
    assert!((refine::spread(&refs, &prefix) - num / den).abs() < 1e-9);
    assert_eq!(refine::spread(&refs[2..], &prefix), 0.0);
}

/// Lookups of `plain` with the footprint of the box [lo, hi] standing on its plane, at
/// random points of the square of side 0.3 at `corner`: weights only on the point's side
/// where the corners lie on both, unchanged elsewhere.
fn keeps_to_its_side(plain: &GroundField, (lo, hi): (Vec3, Vec3), corner: Vec3) {
    let (p, t) = super::footprint::cube(lo, hi);
    let g =
        plain
            .clone()
            .with_footprint(Footprint::of_mesh(&p, &t, plain.height(), plain.radius()));
    assert!(g.footprint().is_some());
    let inside = |x: Vec3| (lo.x..hi.x).contains(&x.x) && (lo.z..hi.z).contains(&x.z);
    let mut rng = 7u64;
    let mut next = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 40) as f32 / (1u64 << 24) as f32
    };
    let (mut mixed, mut kept) = (0, 0);
    for _ in 0..4000 {
        let x = corner + Vec3::new(0.3 * next(), 0.0, 0.3 * next());
        let (l, l0) = (g.lookup(x).unwrap(), plain.lookup(x).unwrap());
        assert_eq!(l.points, l0.points);
        assert!((l.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5, "{l:?}");
        let side = |k: usize| inside(g.point(l.points[k] as usize));
        let both = (0..4).any(|k| l0.weights[k] > 0.0 && side(k))
            && (0..4).any(|k| l0.weights[k] > 0.0 && !side(k));
        if both {
            mixed += 1;
            for k in 0..4 {
                assert!(l.weights[k] == 0.0 || side(k) == inside(x), "{x}: {l:?}");
            }
        } else {
            kept += 1;
            assert_eq!(l.weights, l0.weights);
        }
    }
    assert!(mixed > 50 && kept > 50, "{mixed} cells crossed, {kept} not");
}

#[test]
fn a_lookup_weights_only_the_corners_on_the_points_side_of_the_footprint() {
    // A leg 0.1 square standing on the plane, off the axis; on the ring grid, and on a
    // refined field (lookups descend into the quadtrees, whose points are classified too).
    let leg = (Vec3::new(1.6, 0.0, -2.05), Vec3::new(1.7, 0.4, -1.95));
    keeps_to_its_side(&ground(), leg, Vec3::new(1.5, 0.0, -2.15));
    let fine = refined(3, false);
    assert!(fine.refinement().point_count() > 0);
    let leg = (Vec3::new(1.1, 2.0, 2.95), Vec3::new(1.2, 2.4, 3.05));
    keeps_to_its_side(&fine, leg, Vec3::new(1.0, 2.0, 2.85));
}
