//! The frame a vertex is merged and shaded in (issue 15; docs/DESIGN.md, "Rotation").
//!
//! Every cut an object holds — its SVCs, its VCF and ground field — is over the direction
//! tree in the object's own frame. Turning the object turns those functions, not the
//! tree, so the inputs of one vertex's merge may live in different frames. A vertex is
//! merged in one frame F, always a rotation about +Y:
//!
//! - under [`TurnedFrames::World`], the world frame (a ground's vertices: the ground's
//!   own, turned about +Y at most): a turned object's own cuts are resampled into it,
//!   and the lighting's quadrature is the unturned one;
//! - under [`TurnedFrames::Own`] (the default), a vertex of a mesh turned about +Y (or not at all): its
//!   object's frame, so its SVC is used as stored and the lighting turned into it; a
//!   vertex of a tipped mesh: the world frame; a ground vertex: the frame of the nearest
//!   mesh (lookup distance over its field's range) upright and contributing to it, with
//!   none, the ground's own frame.
//!
//! Inputs of another frame are brought into F through a [`LeafMap`]
//! ([`viscut_core::rotate`]): a field group is merged alone and resampled once, an SVC is
//! resampled. A ground's exact cut is built in F itself (its polygon turned into F) and
//! a ground's analytic SVC, the upper hemisphere, is the same in every frame turned about
//! +Y. Shading in F uses the light tree of F — the map turned by the environment's
//! rotation minus F's angle — with the normal and view direction taken into F, so a
//! vertex whose inputs are all native to F is shaded exactly, whatever F is.

use std::collections::HashMap;
use std::sync::{Arc, RwLock};

use glam::Quat;
use viscut_core::rotate::{LeafMap, yaw_of};
use viscut_core::sphere::NearestDirection;
use viscut_core::tree::DirectionTree;

use super::field_group::Group;
use super::object::Object;

/// Which frame the vertices of turned objects are merged and shaded in (a choice,
/// docs/DESIGN.md "Rotation"; `Engine::set_turned_frames`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurnedFrames {
    /// An upright object's own frame: its own cuts as stored, the lighting turned into
    /// it; ground vertices in the frame of the nearest upright contributor (default:
    /// the closer to an independent reference, docs/BENCHMARKS.md §21).
    #[default]
    Own,
    /// The world frame for every vertex: a turned object's own cuts resampled into it,
    /// the world's light tree, so the direction set's quadrature of the lighting is the
    /// unturned one (the closer to the reference over the engine's own directions).
    World,
}

viscut_choice::choices! {
    TurnedFrames, "turned frames", String, |m| m;
    Own => "own",
    World => "world",
}

/// The frame of object `o`'s own vertices: under [`TurnedFrames::Own`] its rotation if
/// it turns about +Y only, else (and under [`TurnedFrames::World`]) the world frame —
/// or a ground's own, which turns about +Y only and whose analytic SVC is the same in
/// every such frame.
pub(super) fn own_frame(o: &Object, policy: TurnedFrames) -> Quat {
    let upright = yaw_of(o.rotation).is_some();
    match policy {
        TurnedFrames::Own if upright => o.rotation,
        TurnedFrames::World if o.is_ground() => o.rotation,
        _ => Quat::IDENTITY,
    }
}

/// Whether object `o`'s cuts are native to frame `f` (no resampling).
pub(super) fn is_native(o: &Object, f: Quat) -> bool {
    o.rotation == f
}

/// The frame of a ground vertex of object `ground`, given the field groups that reach it:
/// under [`TurnedFrames::Own`] the frame of the nearest upright contributor, else (and
/// under [`TurnedFrames::World`]) the ground's own.
pub(super) fn ground_vertex_frame(
    objects: &[Object],
    ground: usize,
    groups: &[Group<'_>],
    policy: TurnedFrames,
) -> Quat {
    let own = own_frame(&objects[ground], policy);
    if policy == TurnedFrames::World {
        return own;
    }
    groups
        .iter()
        .filter(|g| yaw_of(objects[g.object].rotation).is_some())
        .min_by(|a, b| {
            a.nearness
                .total_cmp(&b.nearness)
                .then(a.object.cmp(&b.object))
        })
        .map_or(own, |g| objects[g.object].rotation)
}

/// The frame every vertex is in, if all are in one to which every object is native
/// (then no vertex needs a lookup to know its frame, and nothing is resampled): under
/// `policy`, each object's own frame is that frame and its rotation.
pub(super) fn common_frame(objects: &[Object], policy: TurnedFrames) -> Option<Quat> {
    let f = objects.first().map_or(Quat::IDENTITY, |o| o.rotation);
    objects
        .iter()
        .all(|o| o.rotation == f && own_frame(o, policy) == f)
        .then_some(f)
}

/// The frames of a scene's vertices can be in: every object's own frame.
pub(super) fn frames_in_use(objects: &[Object], policy: TurnedFrames) -> Vec<Quat> {
    let mut out: Vec<Quat> = vec![Quat::IDENTITY];
    for o in objects {
        let f = own_frame(o, policy);
        if !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

/// Leaf maps between frames, made when first asked for and kept.
pub(super) struct LeafMaps {
    nearest: NearestDirection,
    maps: RwLock<HashMap<[u32; 8], Arc<LeafMap>>>,
}

/// Maps kept at most; past it the kept ones are dropped (a viewer turning an object
/// makes a new pair at every step).
const MAX_MAPS: usize = 64;

impl LeafMaps {
    /// None made yet, over `tree`'s leaves.
    pub(super) fn new(tree: &DirectionTree) -> Self {
        Self {
            nearest: NearestDirection::new(tree.leaf_dirs()),
            maps: RwLock::new(HashMap::new()),
        }
    }

    /// The map that brings cuts of an object turned by `rotation` into frame `frame`:
    /// target leaf ω ↦ the object's leaf nearest R⁻¹ F ω.
    pub(super) fn get(&self, tree: &DirectionTree, frame: Quat, rotation: Quat) -> Arc<LeafMap> {
        let key = key(frame, rotation);
        if let Some(m) = self
            .maps
            .read()
            .expect("no panics under the lock")
            .get(&key)
        {
            return Arc::clone(m);
        }
        let q = (rotation.inverse() * frame).normalize();
        let map = Arc::new(LeafMap::new(tree, &self.nearest, q));
        let mut maps = self.maps.write().expect("no panics under the lock");
        if maps.len() >= MAX_MAPS {
            maps.clear();
        }
        Arc::clone(maps.entry(key).or_insert(map))
    }

    /// Maps kept and their bytes.
    pub(super) fn footprint(&self) -> (usize, usize) {
        let maps = self.maps.read().expect("no panics under the lock");
        (maps.len(), maps.values().map(|m| m.bytes()).sum())
    }
}

/// The bits of two rotations, as a map's key.
fn key(a: Quat, b: Quat) -> [u32; 8] {
    let (a, b) = (a.to_array(), b.to_array());
    [
        a[0].to_bits(),
        a[1].to_bits(),
        a[2].to_bits(),
        a[3].to_bits(),
        b[0].to_bits(),
        b[1].to_bits(),
        b[2].to_bits(),
        b[3].to_bits(),
    ]
}
