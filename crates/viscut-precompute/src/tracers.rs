//! The tracers of the three stages ([`crate::stage::Tracer`]): SVCs at the mesh's
//! vertices ([`SvcTracer`], on [`SvcWorker`]s), and VCF cuts at the field's points or at
//! the ground field's ([`VcfTracer`], on [`VcfWorker`]s), each counting its rays.

use std::sync::atomic::{AtomicU64, Ordering};

use glam::Vec3;
use viscut_core::cut::Cut;
use viscut_core::field::{FieldGeometry, GroundField};
use viscut_core::select::SelectParams;
use viscut_core::svc::SvcFunction;
use viscut_core::tree::DirectionTree;
use viscut_mesh::Mesh;
use viscut_trace::{Occluder, RayOffset};

use crate::stage::Tracer;
use crate::svc::SvcWorker;
use crate::vcf::{Culling, VcfWorker};

/// What the tracers of one object share: its directions and its geometry.
#[derive(Clone, Copy)]
pub(crate) struct Scene<'a> {
    /// The direction tree.
    pub tree: &'a DirectionTree,
    /// The object's triangles.
    pub occluder: &'a dyn Occluder,
}

/// The SVCs of a mesh's vertices.
pub(crate) struct SvcTracer<'a> {
    /// Directions and geometry.
    pub scene: Scene<'a>,
    /// The mesh whose vertices are traced.
    pub mesh: &'a Mesh,
    /// How rays leave a vertex.
    pub offset: RayOffset,
    /// What SVCs hold.
    pub function: SvcFunction,
    /// SVC thresholds.
    pub select: &'a SelectParams,
    /// Rays traced.
    pub rays: AtomicU64,
}

impl<'a> Tracer for SvcTracer<'a> {
    type Worker = SvcWorker<'a>;

    fn worker(&self) -> SvcWorker<'a> {
        SvcWorker::new(
            self.scene.tree,
            self.scene.occluder,
            self.offset,
            self.function,
        )
    }

    fn cut(&self, w: &mut SvcWorker<'a>, v: usize) -> Cut {
        let before = w.rays;
        let cut = w.cut(self.mesh.positions[v], self.mesh.normals[v], self.select);
        self.rays.fetch_add(w.rays - before, Ordering::Relaxed);
        cut
    }

    fn take_rays(&self) -> (u64, u64) {
        (self.rays.swap(0, Ordering::Relaxed), 0)
    }
}

/// How far above its plane a ground-field point's rays start, in ray offsets: rounding
/// only. Rays that leave a plane's upper side cannot meet it, so they need no offset
/// against it; and under a rounded rim resting on the plane, a low sun reaches the
/// plane itself through a wedge of air thinner than one offset (BENCHMARKS §29), so a
/// point lifted by a whole offset would be dark where the plane is lit. The
/// reference lifts a ground vertex's rays by the same fraction.
pub const GROUND_LIFT: f32 = 0.01;

/// The rule behind [`GROUND_LIFT`], in the data's identity.
pub(crate) const GROUND_LIFT_RULE: &[u8] =
    b"ground points traced from 0.01 ray offsets above the plane";

/// The lift off the plane of a ground-field point whose object has ray offset `offset`.
pub(crate) fn ground_lift(offset: RayOffset) -> Vec3 {
    Vec3::Y * (GROUND_LIFT * offset.normal)
}

/// Where VCF cuts are taken.
#[derive(Clone, Copy)]
pub(crate) enum SamplePoints<'a> {
    /// The points of the field around the object, every direction looked at.
    Field(&'a FieldGeometry),
    /// The ground field's points, lifted by `lift` ([`ground_lift`]), the
    /// lower hemisphere left untraced ([`VcfWorker::upper_only`]).
    Ground {
        /// The ground field.
        field: &'a GroundField,
        /// The lift off the plane.
        lift: Vec3,
        /// Item i is ground-field point `first + i` (the points a refinement level adds).
        first: usize,
    },
}

/// VCF cuts at a set of points around an object.
pub(crate) struct VcfTracer<'a> {
    /// Directions and geometry.
    pub scene: Scene<'a>,
    /// The field's bounding sphere (centre, radius), for culling.
    pub sphere: (Vec3, f32),
    /// The points.
    pub points: SamplePoints<'a>,
    /// VCF thresholds.
    pub select: &'a SelectParams,
    /// Rays traced.
    pub rays: AtomicU64,
    /// Rays culled.
    pub culled: AtomicU64,
}

impl<'a> Tracer for VcfTracer<'a> {
    type Worker = VcfWorker<'a>;

    fn worker(&self) -> VcfWorker<'a> {
        let (centre, radius) = self.sphere;
        let w = VcfWorker::new(
            self.scene.tree,
            self.scene.occluder,
            centre,
            radius,
            Culling::BoundingSphere,
        );
        match self.points {
            SamplePoints::Field(_) => w,
            SamplePoints::Ground { .. } => w.upper_only(),
        }
    }

    fn cut(&self, w: &mut VcfWorker<'a>, i: usize) -> Cut {
        let p = match self.points {
            SamplePoints::Field(f) => f.point(i),
            SamplePoints::Ground { field, lift, first } => field.point(first + i) + lift,
        };
        let (r0, c0) = (w.rays, w.culled);
        let cut = w.cut(p, self.select);
        self.rays.fetch_add(w.rays - r0, Ordering::Relaxed);
        self.culled.fetch_add(w.culled - c0, Ordering::Relaxed);
        cut
    }

    fn take_rays(&self) -> (u64, u64) {
        (
            self.rays.swap(0, Ordering::Relaxed),
            self.culled.swap(0, Ordering::Relaxed),
        )
    }
}
