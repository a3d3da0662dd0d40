//! An object's footprint on its ground field's plane: where its solid stands on the plane
//! (docs/DESIGN.md, "The footprint").
//!
//! Seen from the plane y = h, visibility is discontinuous across the outline of the
//! region the object covers: a point under a hoof or a leg sees nothing, a point beside
//! it half the sky. A cell of the ground field that this outline crosses has corners of
//! both kinds, and blending them bilinearly lights points under the object from the
//! corners outside and darkens points beside it with the corners under it, whatever the
//! cell's size. The footprint is the cross-section of the mesh at y = h + λ (λ =
//! [`Footprint::LIFT`] · r, just above the plane, so that faces lying on the plane do not
//! count). Each triangle that the plane cuts gives a segment, oriented by the triangle's
//! outward normal n so that it runs along Y × n; a point (x, z) is inside where the
//! segments that a ray from it along +x crosses have a nonzero winding number (parts that
//! overlap stay inside; a face doubled back to back cancels itself).
//!
//! The winding number is only meaningful where the section is closed: every point where it
//! crosses a mesh edge must be met by an even number of its segments. A section that is
//! not closed (a mesh with holes or loose faces there) gives no footprint, and the
//! ground field's lookups blend as before.

use glam::Vec3;

/// The footprint: the oriented segments of the mesh's cross-section, binned by rows of z.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Footprint {
    /// Segments (x₀, z₀, x₁, z₁), from (x₀, z₀) to (x₁, z₁).
    segments: Vec<[f32; 4]>,
    /// Lowest z of the segments and the rows' height.
    z0: f32,
    dz: f32,
    /// Segment indices of row i at `rows[start[i]..start[i + 1]]`.
    start: Vec<usize>,
    rows: Vec<u32>,
    /// Bounds (x_min, x_max, z_min, z_max) of the segments.
    bounds: [f32; 4],
}

impl Footprint {
    /// Height of the section above the plane, in units of the object's radius.
    pub const LIFT: f32 = 5e-3;

    /// The footprint of a mesh (`positions`, `triangles` counter-clockwise seen from
    /// outside, object frame) of radius `radius` on the plane y = `height`; empty where
    /// the mesh does not reach the plane or its section there is not closed.
    pub fn of_mesh(positions: &[Vec3], triangles: &[[u32; 3]], height: f32, radius: f32) -> Self {
        let level = height + Self::LIFT * radius;
        let mut segments = Vec::new();
        let mut ends: std::collections::HashMap<[u32; 2], u32> = Default::default();
        for t in triangles {
            let p = t.map(|i| positions.get(i as usize).copied());
            let [Some(a), Some(b), Some(c)] = p else {
                continue;
            };
            let mut pts = [[0.0f32; 2]; 2];
            let mut k = 0;
            for (u, v) in [(a, b), (b, c), (c, a)] {
                // With the strict split above / not above, a triangle has 0 or 2 such
                // edges.
                if (u.y > level) != (v.y > level) && k < 2 {
                    pts[k] = crossing(u, v, level);
                    k += 1;
                }
            }
            if k == 2 {
                for q in pts {
                    *ends.entry(q.map(f32::to_bits)).or_default() += 1;
                }
                // Along Y × n = (n_z, −n_x) in (x, z).
                let n = (b - a).cross(c - a);
                let along = (pts[1][0] - pts[0][0]) * n.z - (pts[1][1] - pts[0][1]) * n.x;
                if along < 0.0 {
                    pts.swap(0, 1);
                }
                segments.push([pts[0][0], pts[0][1], pts[1][0], pts[1][1]]);
            }
        }
        if segments.is_empty() || ends.values().any(|&n| n % 2 != 0) {
            return Self::default();
        }
        Self::binned(segments)
    }

    /// The segments binned into rows of z: about √segments rows, fewer where long
    /// segments would list more than [`MAX_LISTED`] times the segments in all.
    fn binned(segments: Vec<[f32; 4]>) -> Self {
        let mut bounds = [
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        for s in &segments {
            bounds[0] = bounds[0].min(s[0].min(s[2]));
            bounds[1] = bounds[1].max(s[0].max(s[2]));
            bounds[2] = bounds[2].min(s[1].min(s[3]));
            bounds[3] = bounds[3].max(s[1].max(s[3]));
        }
        let grid = |n: usize| {
            let dz = ((bounds[3] - bounds[2]) / n as f32).max(f32::MIN_POSITIVE);
            let row = move |z: f32| (((z - bounds[2]) / dz) as usize).min(n - 1);
            (dz, row)
        };
        let span =
            |row: &dyn Fn(f32) -> usize, s: &[f32; 4]| row(s[1].min(s[3]))..=row(s[1].max(s[3]));
        let mut n = ((segments.len() as f32).sqrt().ceil() as usize).clamp(1, 4096);
        while n > 1 {
            let (_, row) = grid(n);
            let listed: usize = segments.iter().map(|s| span(&row, s).count()).sum();
            if listed <= MAX_LISTED * segments.len() {
                break;
            }
            n /= 2;
        }
        let (dz, row) = grid(n);
        let mut lists = vec![Vec::new(); n];
        for (i, s) in segments.iter().enumerate() {
            for list in &mut lists[span(&row, s)] {
                list.push(i as u32);
            }
        }
        let mut start = vec![0];
        let mut rows = Vec::new();
        for list in lists {
            rows.extend(list);
            start.push(rows.len());
        }
        Self {
            segments,
            z0: bounds[2],
            dz,
            start,
            rows,
            bounds,
        }
    }

    /// Whether there is no footprint.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Whether the point (x, z) of the plane lies inside the footprint.
    pub fn contains(&self, x: f32, z: f32) -> bool {
        let [x_min, x_max, z_min, z_max] = self.bounds;
        if self.is_empty() || !(x >= x_min && x <= x_max && z >= z_min && z <= z_max) {
            return false;
        }
        let r = (((z - self.z0) / self.dz) as usize).min(self.start.len() - 2);
        let mut winding = 0i32;
        for &i in &self.rows[self.start[r]..self.start[r + 1]] {
            let [ax, az, bx, bz] = self.segments[i as usize];
            if (az > z) != (bz > z) && ax + (z - az) / (bz - az) * (bx - ax) > x {
                winding += if bz > az { 1 } else { -1 };
            }
        }
        winding != 0
    }
}

/// At most this many row entries per segment (a mesh of long slivers would otherwise
/// list each in every row).
const MAX_LISTED: usize = 8;

/// Where the edge u → v meets the plane y = `level` (u and v on either side), as (x,
/// z). The endpoints are put in one order first (−0 read as +0), so that both triangles
/// of an edge get the same bits.
fn crossing(u: Vec3, v: Vec3, level: f32) -> [f32; 2] {
    let key = |p: Vec3| (p + Vec3::ZERO).to_array().map(f32::to_bits);
    let (u, v) = if key(u) <= key(v) { (u, v) } else { (v, u) };
    let s = (level - u.y) / (v.y - u.y);
    [u.x + s * (v.x - u.x), u.z + s * (v.z - u.z)]
}

/// A closed box [lo, hi] for the tests (the testkit's boxes).
#[cfg(test)]
pub(super) fn cube(lo: Vec3, hi: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    viscut_testkit::boxes::boxes(&[(lo, hi)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_standing_on_the_plane_covers_its_base_and_nothing_else() {
        let (p, t) = cube(Vec3::new(0.1, 0.0, -0.2), Vec3::new(0.12, 0.5, -0.18));
        let f = Footprint::of_mesh(&p, &t, 0.0, 1.0);
        assert!(!f.is_empty());
        let mut rng = 0x2545_f491_u32;
        for _ in 0..20_000 {
            let mut next = || {
                rng ^= rng << 13;
                rng ^= rng >> 17;
                rng ^= rng << 5;
                rng as f32 / u32::MAX as f32
            };
            let (x, z) = (0.09 + 0.04 * next(), -0.21 + 0.04 * next());
            let want = (0.1..0.12).contains(&x) && (-0.2..-0.18).contains(&z);
            // Points within rounding of the faces may go either way.
            let edge = [x - 0.1, x - 0.12, z + 0.2, z + 0.18]
                .iter()
                .any(|d| d.abs() < 1e-6);
            if !edge {
                assert_eq!(f.contains(x, z), want, "({x}, {z})");
            }
        }
    }

    #[test]
    fn a_mesh_above_the_plane_or_with_an_open_section_has_no_footprint() {
        let (p, t) = cube(Vec3::new(0.0, 0.01, 0.0), Vec3::new(0.1, 0.2, 0.1));
        assert!(Footprint::of_mesh(&p, &t, 0.0, 1.0).is_empty());
        let (p, mut t) = cube(Vec3::ZERO, Vec3::splat(0.1));
        assert!(!Footprint::of_mesh(&p, &t, 0.0, 1.0).is_empty());
        // Without its side face z = 0 (the first two triangles) the section is an
        // open path.
        t.drain(..2);
        assert!(Footprint::of_mesh(&p, &t, 0.0, 1.0).is_empty());
    }

    #[test]
    fn two_legs_make_two_regions_and_the_space_between_is_outside() {
        let (mut p, mut t) = cube(Vec3::new(-0.5, 0.0, 0.0), Vec3::new(-0.4, 0.3, 0.1));
        let (p2, t2) = cube(Vec3::new(0.4, 0.0, 0.0), Vec3::new(0.5, 0.3, 0.1));
        t.extend(t2.iter().map(|tri| tri.map(|i| i + 8)));
        p.extend(p2);
        let f = Footprint::of_mesh(&p, &t, 0.0, 1.0);
        assert!(f.contains(-0.45, 0.05) && f.contains(0.45, 0.05));
        assert!(!f.contains(0.0, 0.05) && !f.contains(-0.45, 0.2) && !f.contains(0.6, 0.05));
    }

    #[test]
    fn overlapping_parts_stay_inside_and_a_face_doubled_back_to_back_cancels() {
        // A foot pushed into a leg: the even-odd rule would put their overlap outside.
        let (mut p, mut t) = cube(Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.1, 0.3, 0.1));
        let (p2, t2) = cube(Vec3::new(0.05, 0.0, 0.0), Vec3::new(0.15, 0.1, 0.1));
        t.extend(t2.iter().map(|tri| tri.map(|i| i + 8)));
        p.extend(p2);
        let f = Footprint::of_mesh(&p, &t, 0.0, 1.0);
        for x in [0.02, 0.07, 0.12] {
            assert!(f.contains(x, 0.05), "x = {x}");
        }
        assert!(!f.contains(0.17, 0.05));
        // Every triangle again, turned the other way: a "double-sided" export.
        let (p, mut t) = cube(Vec3::ZERO, Vec3::splat(0.1));
        let back: Vec<[u32; 3]> = t.iter().map(|&[a, b, c]| [a, c, b]).collect();
        t.extend(back);
        let f = Footprint::of_mesh(&p, &t, 0.0, 1.0);
        assert!(!f.contains(0.05, 0.05));
    }
}
