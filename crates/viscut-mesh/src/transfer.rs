//! Carrying a per-vertex attribute from one mesh to points seen from above: each point
//! takes the barycentric interpolation of the triangle under it (projected onto the
//! xz plane), or the nearest vertex's value where no triangle lies under it. This is
//! how a glTF floor's texture or baked colours reach the ground grid that replaces it.
//!
//! Triangles and vertices are bucketed on a uniform grid over their xz bounds (about
//! one triangle per cell; one cell where large overlapping triangles would fill the
//! buckets), so a point tests only the triangles of its cell, and the nearest vertex
//! is searched ring by ring of cells.

use glam::{Vec2, Vec3};

/// `values` (one per vertex of the mesh of `positions` and `triangles`, placed at
/// `offset`) at `points`.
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
    let grid = Grid::new(flat, triangles);
    points
        .iter()
        .map(|q| {
            let q = Vec2::new(q.x, q.z);
            grid.under(q, triangles, values)
                .unwrap_or_else(|| values[grid.nearest(q)])
        })
        .collect()
}

/// The mesh seen from above, its triangles and vertices bucketed by cell.
struct Grid {
    flat: Vec<Vec2>,
    lo: Vec2,
    hi: Vec2,
    side: usize,
    triangles: Vec<Vec<u32>>,
    vertices: Vec<Vec<u32>>,
}

impl Grid {
    /// About one triangle per cell; a grid whose buckets would hold far more entries
    /// than triangles (many large overlapping triangles) becomes one cell.
    fn new(flat: Vec<Vec2>, triangles: &[[u32; 3]]) -> Self {
        let (lo, hi) = flat.iter().fold(
            (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let mut g = Self {
            flat,
            lo,
            hi,
            side: ((triangles.len() as f32).sqrt().ceil() as usize).clamp(1, 1024),
            triangles: Vec::new(),
            vertices: Vec::new(),
        };
        let area = |(a, b): ((usize, usize), (usize, usize))| (b.0 - a.0 + 1) * (b.1 - a.1 + 1);
        let entries: usize = triangles.iter().map(|t| area(g.span(t))).sum();
        if entries > 64 * (triangles.len() + g.side * g.side) {
            g.side = 1;
        }
        g.triangles = vec![Vec::new(); g.side * g.side];
        for (t, tri) in triangles.iter().enumerate() {
            let (a, b) = g.span(tri);
            for y in a.1..=b.1 {
                for x in a.0..=b.0 {
                    g.triangles[y * g.side + x].push(t as u32);
                }
            }
        }
        g.vertices = vec![Vec::new(); g.side * g.side];
        for (i, p) in g.flat.iter().enumerate() {
            let (x, y) = g.cell_of(*p);
            g.vertices[y * g.side + x].push(i as u32);
        }
        g
    }

    /// The cell holding p (clamped to the grid).
    fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let size = (self.hi - self.lo).max(Vec2::splat(1e-12));
        let c = ((p - self.lo) / size * self.side as f32).floor();
        (
            (c.x.max(0.0) as usize).min(self.side - 1),
            (c.y.max(0.0) as usize).min(self.side - 1),
        )
    }

    /// The cells a triangle's bounds cover (corners).
    fn span(&self, t: &[u32; 3]) -> ((usize, usize), (usize, usize)) {
        let ps = t.map(|i| self.flat[i as usize]);
        (
            self.cell_of(ps[0].min(ps[1]).min(ps[2])),
            self.cell_of(ps[0].max(ps[1]).max(ps[2])),
        )
    }

    /// The value interpolated in the triangle under q, if one is.
    fn under(&self, q: Vec2, triangles: &[[u32; 3]], values: &[Vec3]) -> Option<Vec3> {
        if !(q.cmpge(self.lo).all() && q.cmple(self.hi).all()) {
            return None;
        }
        let (cx, cy) = self.cell_of(q);
        self.triangles[cy * self.side + cx].iter().find_map(|&t| {
            let tri = triangles[t as usize];
            barycentric(q, tri.map(|i| self.flat[i as usize])).map(|w| {
                values[tri[0] as usize] * w[0]
                    + values[tri[1] as usize] * w[1]
                    + values[tri[2] as usize] * w[2]
            })
        })
    }

    /// The vertex nearest q: rings of cells around q's (clamped) cell, until the best
    /// found is nearer than anything a further ring could hold.
    fn nearest(&self, q: Vec2) -> usize {
        let (cx, cy) = self.cell_of(q);
        let cell = ((self.hi - self.lo) / self.side as f32).min_element();
        let mut best: Option<(f32, usize)> = None;
        for r in 0..self.side {
            let (x0, x1) = (cx.saturating_sub(r), (cx + r).min(self.side - 1));
            let (y0, y1) = (cy.saturating_sub(r), (cy + r).min(self.side - 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    if x != x0 && x != x1 && y != y0 && y != y1 {
                        continue;
                    }
                    for &k in &self.vertices[y * self.side + x] {
                        let d = self.flat[k as usize].distance_squared(q);
                        if best.is_none_or(|b| d < b.0) {
                            best = Some((d, k as usize));
                        }
                    }
                }
            }
            if let Some((d, k)) = best
                && d.sqrt() <= r as f32 * cell
            {
                return k;
            }
        }
        best.map_or(0, |b| b.1)
    }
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
            Vec3::new(-4.0, 0.0, 0.5),
            Vec3::new(9.0, 0.0, 9.0),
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
        assert_eq!(got[3], vals[2], "nearest vertex, far away");
    }
}
