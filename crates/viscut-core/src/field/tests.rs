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
