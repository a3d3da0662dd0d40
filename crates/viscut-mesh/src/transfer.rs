//! Carrying a per-vertex attribute from one mesh to points seen from above: each point
//! takes the barycentric interpolation of the triangle under it (projected onto the
//! xz plane), or the nearest vertex's value where no triangle lies under it. This is
//! how a glTF floor's texture or baked colours reach the ground grid that replaces it.
//!
//! Triangles are bucketed on a uniform grid over their xz bounds (about one triangle
//! per cell), so a point tests only the triangles of its cell.

use glam::{Vec2, Vec3};

/// `values` (one per vertex of `mesh`, placed at `offset`) at `points`.
pub fn sample_from_above(
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    values: &[Vec3],
    offset: Vec3,
    points: &[Vec3],
) -> Vec<Vec3> {
    let flat: Vec<Vec2> = positions
        .iter()
        .map(|p| Vec2::new(p.x + offset.x, p.z + offset.z))
        .collect();
    if flat.is_empty() || values.len() != flat.len() {
        return vec![Vec3::ONE; points.len()];
    }
    let (lo, hi) = flat.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let side = ((triangles.len() as f32).sqrt().ceil() as usize).clamp(1, 1024);
    let size = (hi - lo).max(Vec2::splat(1e-12));
    let cell_of = |p: Vec2| {
        let c = ((p - lo) / size * side as f32).floor();
        (
            (c.x.max(0.0) as usize).min(side - 1),
            (c.y.max(0.0) as usize).min(side - 1),
        )
    };
    let mut cells = vec![Vec::<u32>::new(); side * side];
    for (t, tri) in triangles.iter().enumerate() {
        let ps = tri.map(|i| flat[i as usize]);
        let (a, b) = (
            cell_of(ps[0].min(ps[1]).min(ps[2])),
            cell_of(ps[0].max(ps[1]).max(ps[2])),
        );
        for y in a.1..=b.1 {
            for x in a.0..=b.0 {
                cells[y * side + x].push(t as u32);
            }
        }
    }
    points
        .iter()
        .map(|q| {
            let q2 = Vec2::new(q.x, q.z);
            let inside = q2.cmpge(lo).all() && q2.cmple(hi).all();
            let (cx, cy) = cell_of(q2);
            let hit = inside
                .then(|| {
                    cells[cy * side + cx].iter().find_map(|&t| {
                        let tri = triangles[t as usize];
                        barycentric(q2, tri.map(|i| flat[i as usize])).map(|w| {
                            values[tri[0] as usize] * w[0]
                                + values[tri[1] as usize] * w[1]
                                + values[tri[2] as usize] * w[2]
                        })
                    })
                })
                .flatten();
            hit.unwrap_or_else(|| {
                let k = (0..flat.len())
                    .min_by(|&a, &b| {
                        flat[a]
                            .distance_squared(q2)
                            .total_cmp(&flat[b].distance_squared(q2))
                    })
                    .expect("not empty");
                values[k]
            })
        })
        .collect()
}

/// The barycentric weights of `p` in triangle `t`, if it lies inside (edges included,
/// within a relative 10⁻⁵).
fn barycentric(p: Vec2, t: [Vec2; 3]) -> Option<[f32; 3]> {
    let (e1, e2, d) = (t[1] - t[0], t[2] - t[0], p - t[0]);
    let den = e1.perp_dot(e2);
    if den.abs() <= f32::EPSILON * e1.length_squared().max(e2.length_squared()) {
        return None;
    }
    let v = d.perp_dot(e2) / den;
    let w = e1.perp_dot(d) / den;
    let u = 1.0 - v - w;
    let tol = -1e-5;
    (u >= tol && v >= tol && w >= tol).then_some([u, v, w])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_field_is_carried_exactly_and_outside_points_take_the_nearest() {
        // A 2 × 2 square of two triangles holding the value (x, z, 1).
        let p = [
            Vec3::ZERO,
            Vec3::X * 2.0,
            Vec3::new(2.0, 0.0, 2.0),
            Vec3::Z * 2.0,
        ];
        let tris = [[0, 2, 1], [0, 3, 2]];
        let vals: Vec<Vec3> = p.iter().map(|q| Vec3::new(q.x, q.z, 1.0)).collect();
        let offset = Vec3::new(1.0, 5.0, 0.0);
        let pts = [
            Vec3::new(1.5, 0.0, 0.5),
            Vec3::new(2.9, 3.0, 1.9),
            Vec3::new(-4.0, 0.0, 1.0),
        ];
        let got = sample_from_above(&p, &tris, &vals, offset, &pts);
        assert!(
            (got[0] - Vec3::new(0.5, 0.5, 1.0)).length() < 1e-5,
            "{}",
            got[0]
        );
        assert!(
            (got[1] - Vec3::new(1.9, 1.9, 1.0)).length() < 1e-5,
            "{}",
            got[1]
        );
        assert_eq!(got[2], vals[0], "nearest vertex");
    }
}
