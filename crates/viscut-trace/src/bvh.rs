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
            &tris,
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

    #[inline]
    fn hit(&self, r: ORay) -> bool {
        !self
            .bvh
            .ray_traverse_miss(r, |ray, id| self.tris[id].intersect(ray))
    }
}

impl Occluder for BvhOccluder {
    fn name(&self) -> &'static str {
        "bvh"
    }

    fn occluded_from(&self, origin: Vec3, dirs: &[Vec3], tnear: f32, out: &mut [bool]) {
        let o = Vec3A::from(origin);
        for (d, hit) in dirs.iter().zip(out.iter_mut()) {
            *hit = self.hit(ORay::new(o, Self::sanitise(*d), tnear, f32::INFINITY));
        }
    }

    fn occluded(&self, rays: &[Ray], out: &mut [bool]) {
        for (r, hit) in rays.iter().zip(out.iter_mut()) {
            *hit = self.hit(ORay::new(
                Vec3A::from(r.origin),
                Self::sanitise(r.dir),
                r.tnear,
                r.tfar,
            ));
        }
    }
}
