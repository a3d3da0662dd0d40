//! The objects of a scene at run time and their data: a mesh with its precomputed SVCs
//! and VCF (and ground field, if made), or a planar ground with its exact occluder
//! (`../shared/design/METHOD.md`, "Rendering"); the check that an object's data fits the
//! engine's direction tree and merge; the scene's bounds.

use std::sync::Arc;

use glam::Vec3;
use viscut_core::brdf::Brdf;
use viscut_core::field::{FieldGeometry, GroundField};
use viscut_core::format::DataFile;
use viscut_core::occluder::PlanarOccluder;
use viscut_core::tree::DirectionTree;
use viscut_mesh::Mesh;

use super::method::MergeMethod;
use crate::RenderError;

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
            .map(|p| *p + self.translation)
            .collect()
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

/// Centre and radius of a sphere around the non-ground objects (the whole scene if it
/// has only grounds).
pub(super) fn bounds(objects: &[Object]) -> (Vec3, f32) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    let any_mesh = objects
        .iter()
        .any(|o| matches!(o.kind, ObjectKind::Mesh { .. }));
    for o in objects {
        if any_mesh && matches!(o.kind, ObjectKind::Ground { .. }) {
            continue;
        }
        let (a, b) = o.mesh.bounds();
        lo = lo.min(a + o.translation);
        hi = hi.max(b + o.translation);
    }
    ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-3))
}

/// The radius around [`bounds`]'s centre that holds every object, grounds included.
pub(super) fn scene_radius(objects: &[Object]) -> f32 {
    let mut r: f32 = 0.0;
    let (c, _) = bounds(objects);
    for o in objects {
        let (a, b) = o.mesh.bounds();
        r = r
            .max((a + o.translation - c).length())
            .max((b + o.translation - c).length());
    }
    r.max(1e-3)
}

/// The vertex whose cut is merged.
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
        let normal = match obj.kind {
            ObjectKind::Mesh { .. } => Some(obj.mesh.normals[v]),
            ObjectKind::Ground { .. } => Some(Vec3::Y),
        };
        Self {
            object: i,
            vertex: v,
            kind: &obj.kind,
            x: off_ground_planes(objects, i, obj.mesh.positions[v] + obj.translation),
            normal,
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
    let centre = field.centre() + objects[i].translation;
    let mut x = x;
    for g in objects {
        if let ObjectKind::Ground { occluder } = &g.kind {
            // Distances in the ground's frame: its plane does not turn.
            let d = occluder.distance(x - g.translation);
            let c = occluder.distance(centre - g.translation);
            // An object lying in the plane itself (a rug on the floor) has no side.
            if d.abs() <= ON_PLANE && c.abs() > ON_PLANE {
                x += occluder.normal() * (c.signum() * 2.0 * ON_PLANE - d);
            }
        }
    }
    x
}
