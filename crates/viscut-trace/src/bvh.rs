//! The pure-Rust back end: `obvhs`'s compressed wide BVH (CWBVH, 8-wide nodes with
//! quantised bounds) built with its medium-quality preset, triangles stored in BVH leaf
//! order in the `RtTriangle` layout, and its early-out miss traversal for any-hit rays.

use glam::{Vec3, Vec3A};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::Ray as ORay;
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;

use crate::{Occluder, Ray};

/// How far behind its origin every ray starts. obvhs's CWBVH traversal clamps each
/// box's entry distance to at least 10⁻⁴ (`cwbvh::node::EPSILON`, absolute, whatever the
/// ray's t_min), so a thin box — a flat ground's, zero high — that the ray leaves within
/// 10⁻⁴ is skipped with all it holds: a ray from 3·10⁻⁵ above a ground, pointing at it,
/// missed it (issue 13; test `rays_from_just_above_a_surface_hit_it`). Started twice that
/// far behind, with t_near and t_far moved by as much, the rays meet the same triangles
/// in the same interval and no box the ray needs is nearer than the clamp. (In f32 the
/// shift costs nothing at the coordinates viscut allows: its rounding is below 10⁻¹¹ at
/// unit scale and below the coordinates' own ulp everywhere.)
const SHIFT: f32 = 2e-4;

/// Occlusion queries through a CWBVH.
pub struct BvhOccluder {
    bvh: CwBvh,
    tris: Vec<RtTriangle>,
}

impl BvhOccluder {
    /// Builds the BVH over the triangles.
    pub fn new(positions: &[Vec3], triangles: &[[u32; 3]]) -> Self {
        let tris: Vec<Triangle> = triangles
            .iter()
            .map(|t| Triangle {
                v0: Vec3A::from(positions[t[0] as usize]),
                v1: Vec3A::from(positions[t[1] as usize]),
                v2: Vec3A::from(positions[t[2] as usize]),
            })
            .collect();
        let bvh = build_cwbvh_from_tris(
            &padded_boxes(&tris),
            BvhBuildParams::medium_build(),
            &mut std::time::Duration::default(),
        );
        let ordered = bvh
            .primitive_indices
            .iter()
            .map(|&i| RtTriangle::from(&tris[i as usize]))
            .collect();
        Self { bvh, tris: ordered }
    }

    /// Directions go through `+ 0.0`, which turns −0.0 into +0.0: obvhs takes a ray's
    /// octant from the sign bits of its direction but its inverse from the value, so a
    /// component of −0.0 sent rays such as −Z straight through the sphere (see the test
    /// `negative_zero_directions_hit`).
    #[inline(always)]
    fn sanitise(d: Vec3) -> Vec3A {
        Vec3A::from(d) + Vec3A::ZERO
    }

    /// A ray for obvhs: started [`SHIFT`] behind `origin`, its interval moved by as much.
    #[inline(always)]
    fn ray(origin: Vec3A, dir: Vec3A, tnear: f32, tfar: f32) -> ORay {
        ORay::new(origin - dir * SHIFT, dir, tnear + SHIFT, tfar + SHIFT)
    }

    #[inline]
    fn hit(&self, r: ORay) -> bool {
        !self
            .bvh
            .ray_traverse_miss(r, |ray, id| closed_intersect(&self.tris[id], ray))
    }
}

/// For building the BVH only: each triangle replaced by one whose box is its own box
/// padded on every side (by 10⁻⁶ of the scene's extent and 10⁻⁷ of its largest
/// coordinate), with the same centre. The leaves still test the real triangles. A flat
/// mesh — a ground — has boxes of zero height, and the slab test of a ray meeting such
/// a box where it meets a neighbour's (a ray through a shared vertex or edge of the
/// grid) rounds the box's entry past its exit in both: 1–4% of the downward rays from
/// just above a ground vertex went through the ground (issue 13, test
/// `rays_from_just_above_a_surface_hit_it`). Padded, every box holds its triangle with
/// room to spare.
fn padded_boxes(tris: &[Triangle]) -> Vec<Triangle> {
    let (mut lo, mut hi) = (Vec3A::splat(f32::MAX), Vec3A::splat(f32::MIN));
    for t in tris {
        lo = lo.min(t.v0.min(t.v1).min(t.v2));
        hi = hi.max(t.v0.max(t.v1).max(t.v2));
    }
    let pad = 1e-6 * (hi - lo).length() + 1e-7 * lo.abs().max(hi.abs()).max_element();
    tris.iter()
        .map(|t| {
            let a = t.v0.min(t.v1).min(t.v2) - Vec3A::splat(pad);
            let b = t.v0.max(t.v1).max(t.v2) + Vec3A::splat(pad);
            Triangle {
                v0: a,
                v1: b,
                v2: 0.5 * (a + b),
            }
        })
        .collect()
}

/// How far outside a triangle, in barycentric units, a ray still hits it.
const BARY_TOLERANCE: f32 = 1e-6;

/// Möller–Trumbore on obvhs's triangle layout (its `RtTriangle::intersect`, same
/// arithmetic), with the triangle closed and widened by [`BARY_TOLERANCE`]: obvhs's test
/// is not watertight (as its own comment says), and a ray meeting a mesh at a shared
/// vertex or edge could slip between the triangles — from 10⁻⁵ above a vertex of a
/// ground grid, 2.5% of the downward rays did (issue 13). The padded boxes
/// ([`padded_boxes`]) and this closed test are both needed: with either alone, the test
/// `no_ray_slips_through_a_ground_grid` still finds rays through. Widened, neighbours
/// overlap along every shared edge; a ray grazing a silhouette edge counts as a hit up to 10⁻⁶
/// of the triangle's size beyond it, far below the ray offset. The distance of a hit,
/// or infinity.
#[inline(always)]
fn closed_intersect(t: &RtTriangle, ray: &ORay) -> f32 {
    let c = t.v0 - ray.origin;
    let r = ray.direction.cross(c);
    let inv_det = 1.0 / t.ng.dot(ray.direction);
    let u = r.dot(t.e2) * inv_det;
    let v = r.dot(t.e1) * inv_det;
    let w = 1.0 - u - v;
    // NaN (a ray in the triangle's plane) fails every comparison: a miss.
    if u >= -BARY_TOLERANCE && v >= -BARY_TOLERANCE && w >= -BARY_TOLERANCE {
        let d = t.ng.dot(c) * inv_det;
        if d >= ray.tmin && d <= ray.tmax {
            return d;
        }
    }
    f32::INFINITY
}

impl Occluder for BvhOccluder {
    fn name(&self) -> &'static str {
        "bvh"
    }

    fn occluded_from(&self, origin: Vec3, dirs: &[Vec3], tnear: f32, out: &mut [bool]) {
        let o = Vec3A::from(origin);
        for (d, hit) in dirs.iter().zip(out.iter_mut()) {
            *hit = self.hit(Self::ray(o, Self::sanitise(*d), tnear, f32::INFINITY));
        }
    }

    fn occluded(&self, rays: &[Ray], out: &mut [bool]) {
        for (r, hit) in rays.iter().zip(out.iter_mut()) {
            *hit = self.hit(Self::ray(
                Vec3A::from(r.origin),
                Self::sanitise(r.dir),
                r.tnear,
                r.tfar,
            ));
        }
    }
}
