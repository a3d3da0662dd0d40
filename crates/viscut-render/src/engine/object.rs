//! The objects of a scene at run time and their data: a mesh with its precomputed SVCs
//! and VCF (and ground field, if made), or a planar ground with its exact occluder
//! (`../shared/design/METHOD.md`, "Rendering"); the check that an object's data fits the
//! engine's direction tree and merge; the scene's bounds.

use std::sync::Arc;

use glam::{Quat, Vec3};
use viscut_core::brdf::Brdf;
use viscut_core::field::{FieldGeometry, GroundField};
use viscut_core::format::DataFile;
use viscut_core::occluder::PlanarOccluder;
use viscut_core::tree::DirectionTree;
use viscut_mesh::Mesh;

use super::method::MergeMethod;
use crate::{RenderError, RotationProblem};

/// What an object is, for shadows.
#[derive(Debug, Clone)]
pub enum ObjectKind {
    /// A mesh with precomputed SVCs and a VCF.
    Mesh {
        /// Its data file.
        data: Arc<DataFile>,
        /// Its field's geometry (object frame).
        field: FieldGeometry,
        /// Its ground field's geometry (object frame), if the data has one.
        ground: Option<GroundField>,
    },
    /// A planar ground: exact occlusion, analytic SVC (no self-shadowing).
    Ground {
        /// The ground's rectangle (object frame).
        occluder: PlanarOccluder,
    },
}

/// An object of the scene at run time.
#[derive(Debug, Clone)]
pub struct Object {
    /// Display name.
    pub name: String,
    /// Geometry in the object frame.
    pub mesh: Arc<Mesh>,
    /// Current translation.
    pub translation: Vec3,
    /// Current rotation about the object frame's origin (applied before the
    /// translation: world = R p + t). A ground turns about +Y only.
    pub rotation: Quat,
    /// Material.
    pub brdf: Brdf,
    /// A linear RGB albedo per vertex that multiplies the material's base colour
    /// ([`VertexShading`](super::VertexShading)), or `None`.
    pub albedo: Option<Arc<[Vec3]>>,
    /// Shadowing.
    pub kind: ObjectKind,
}

impl Object {
    /// Current world positions of the vertices.
    pub fn world_positions(&self) -> Vec<Vec3> {
        self.mesh
            .positions
            .iter()
            .map(|p| self.to_world(*p))
            .collect()
    }

    /// A point of the object frame in the world, where the object is now.
    pub fn to_world(&self, p: Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// A world point in the object frame, where the object is now.
    pub fn to_local(&self, x: Vec3) -> Vec3 {
        self.rotation.inverse() * (x - self.translation)
    }

    /// The normal of vertex v in the world (+Y on a ground, turned with it).
    pub fn world_normal(&self, v: usize) -> Vec3 {
        match self.kind {
            ObjectKind::Mesh { .. } => self.rotation * self.mesh.normals[v],
            ObjectKind::Ground { .. } => self.rotation * Vec3::Y,
        }
    }

    /// The object's pose: translation and rotation.
    pub fn pose(&self) -> Pose {
        Pose {
            translation: self.translation,
            rotation: self.rotation,
        }
    }

    /// Whether the object is a ground (a plane: exact occlusion, analytic SVC).
    pub fn is_ground(&self) -> bool {
        matches!(self.kind, ObjectKind::Ground { .. })
    }

    /// The object put at `pose`.
    pub(super) fn at_pose(&self, pose: Pose) -> Self {
        Self {
            translation: pose.translation,
            rotation: pose.rotation,
            ..self.clone()
        }
    }

    /// Refuses a rotation that is not a finite unit quaternion, and a ground turned
    /// about any axis but +Y (its analytic SVC is the upper hemisphere of every frame
    /// turned about +Y, `super::frame`).
    pub(super) fn check_rotation(&self) -> Result<(), RenderError> {
        let q = self.rotation;
        let problem = if !q.is_finite() || (q.length() - 1.0).abs() > 1e-3 {
            RotationProblem::NotUnit
        } else if self.is_ground() && viscut_core::rotate::yaw_of(q).is_none() {
            RotationProblem::GroundOffAxis
        } else {
            return Ok(());
        };
        Err(RenderError::Rotation {
            object: self.name.clone(),
            problem,
        })
    }

    /// Refuses a mesh whose data was made for another direction tree, in another cut
    /// coding than `method` reads, or for another vertex count.
    pub(super) fn check_data(
        &self,
        tree: &DirectionTree,
        method: MergeMethod,
    ) -> Result<(), RenderError> {
        let big_h = tree.height();
        let ObjectKind::Mesh { data, .. } = &self.kind else {
            return Ok(());
        };
        let p = data.params();
        if p.directions.log2_n != big_h || p.ordering != tree.ordering() {
            return Err(RenderError::Other(format!(
                "{}: data of object {} was made for N = 2^{} ({}), the engine uses N = 2^{big_h} ({})",
                data.path().display(),
                self.name,
                p.directions.log2_n,
                p.ordering.name(),
                tree.ordering().name()
            )));
        }
        if p.coding != method.coding() {
            return Err(RenderError::Other(format!(
                "{}: the {:?} merge reads {}-coded data, this file is {}-coded",
                data.path().display(),
                method,
                method.coding().name(),
                p.coding.name()
            )));
        }
        if data.svc_streams().len() != self.mesh.positions.len() {
            return Err(RenderError::Other(format!(
                "{}: the data has {} SVCs for {} vertices",
                data.path().display(),
                data.svc_streams().len(),
                self.mesh.positions.len()
            )));
        }
        Ok(())
    }
}

/// Where an object is: world = `rotation` · p + `translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The translation.
    pub translation: Vec3,
    /// The rotation about the object frame's origin.
    pub rotation: Quat,
}

impl Pose {
    /// A point of the object frame in the world.
    pub fn apply(&self, p: Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// A world point in the object frame.
    pub fn local(&self, x: Vec3) -> Vec3 {
        self.rotation.inverse() * (x - self.translation)
    }
}

/// Centre and radius of a sphere around the non-ground objects (the whole scene if it
/// has only grounds).
pub(super) fn bounds(objects: &[Object]) -> (Vec3, f32) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    let any_mesh = objects
        .iter()
        .any(|o| matches!(o.kind, ObjectKind::Mesh { .. }));
    for o in objects {
        if any_mesh && o.is_ground() {
            continue;
        }
        let (a, b) = world_box(o);
        lo = lo.min(a);
        hi = hi.max(b);
    }
    ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-3))
}

/// The radius around [`bounds`]'s centre that holds every object, grounds included.
pub(super) fn scene_radius(objects: &[Object]) -> f32 {
    let mut r: f32 = 0.0;
    let (c, _) = bounds(objects);
    for o in objects {
        let (a, b) = world_box(o);
        r = r.max((a - c).length()).max((b - c).length());
    }
    r.max(1e-3)
}

/// The world box around an object's box turned and moved where it is now.
pub(crate) fn world_box(o: &Object) -> (Vec3, Vec3) {
    let (a, b) = o.mesh.bounds();
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for k in 0..8 {
        let p = Vec3::new(
            if k & 1 == 0 { a.x } else { b.x },
            if k & 2 == 0 { a.y } else { b.y },
            if k & 4 == 0 { a.z } else { b.z },
        );
        let w = o.to_world(p);
        lo = lo.min(w);
        hi = hi.max(w);
    }
    (lo, hi)
}

/// The vertex whose cut is merged.
#[derive(Clone, Copy)]
pub(super) struct Receiver<'a> {
    /// Its object's index.
    pub object: usize,
    /// Its index in its object's mesh.
    pub vertex: usize,
    /// Its object's kind.
    pub kind: &'a ObjectKind,
    /// Its world position.
    pub x: Vec3,
    /// Its normal (the ground's +Y on a ground).
    pub normal: Option<Vec3>,
}

impl<'a> Receiver<'a> {
    /// Vertex v of object i, where it is now.
    pub(super) fn of(objects: &'a [Object], i: usize, v: usize) -> Self {
        let obj = &objects[i];
        // Only the part above the vertex's tangent plane matters: the SVC is 0 below it.
        Self {
            object: i,
            vertex: v,
            kind: &obj.kind,
            x: off_ground_planes(objects, i, obj.to_world(obj.mesh.positions[v])),
            normal: Some(obj.world_normal(v)),
        }
    }
}

/// Where a vertex of object `i` at `x` is seen from by the grounds: a mesh vertex lying
/// on a ground's plane (within [`viscut_core::occluder::ON_PLANE`], as the base of an
/// object resting on the floor does) is put 2 · `ON_PLANE` off it, on the side of its
/// object's centre, so that the ground blocks what lies behind it as it does for the
/// vertices beside it; on the plane itself a ground blocks nothing (which is right only
/// for the ground's own vertices, and is kept for an object whose centre lies in the
/// plane too). The brute-force reference places such vertices the same way.
pub fn off_ground_planes(objects: &[Object], i: usize, x: Vec3) -> Vec3 {
    use viscut_core::occluder::ON_PLANE;
    let ObjectKind::Mesh { field, .. } = &objects[i].kind else {
        return x;
    };
    let centre = objects[i].to_world(field.centre());
    let mut x = x;
    for g in objects {
        if let ObjectKind::Ground { occluder } = &g.kind {
            // Distances in the ground's frame.
            let d = occluder.distance(g.to_local(x));
            let c = occluder.distance(g.to_local(centre));
            // An object lying in the plane itself (a rug on the floor) has no side.
            if d.abs() <= ON_PLANE && c.abs() > ON_PLANE {
                x += g.rotation * occluder.normal() * (c.signum() * 2.0 * ON_PLANE - d);
            }
        }
    }
    x
}
