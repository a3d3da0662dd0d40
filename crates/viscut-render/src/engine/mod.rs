//! The run-time engine: fields, merged cuts, shading (`../shared/design/METHOD.md`,
//! "Rendering").
//!
//! For a vertex x of object i at world position X = R_i x + t_i (R_i its rotation,
//! issue 15):
//!
//! 1. **Field lookup** (`field_group`, `ground`). For every other object j with a field
//!    whose range (outermost sphere) contains X, look R_j⁻¹ (X − t_j) up in j's field: 8 sample
//!    points with trilinear weights ([`viscut_core::field::FieldGeometry::lookup`]) form
//!    one weighted group of VCF cuts. A group whose cuts are all "visible everywhere" (the one-node cut with
//!    value 1) is left out. Every ground j contributes its exact occlusion cut at X
//!    ([`viscut_core::occluder::PlanarOccluder::cut`]).
//!    **Ground receivers.** A vertex of a ground that lies on the plane of j's ground
//!    field ([`viscut_core::field::GroundField`], made for the height at which j stands
//!    on the ground, j upright) looks R_j⁻¹ (X − t_j) up there instead: 4 points with bilinear weights, far
//!    denser than the spheres beside j's base, where j's shadow on the ground changes
//!    fastest. Off that plane (j lifted, or another ground) the spheres serve.
//!    **Points inside the object (choice).** A sample point inside object j sees j in
//!    every direction. The default, as the paper, interpolates all 8 points.
//!    [`Engine::set_skip_inside`] leaves such points (whose cut shows at most 1/1,000 of
//!    the sphere visible) out and renormalises the other weights, which avoids darkening
//!    a vertex next to j with "inside" samples but extrapolates from farther ones; on
//!    the bunny at the paper's resolution it doubles the ground's error
//!    (`docs/BENCHMARKS.md`), so it is off.
//! 2. **Merge** (`merge`, `cache`). x's SVC (group 0, alone, with zero skip) times the
//!    groups, in one counter merge; nodes whose value is 0 are dropped. The result is
//!    cached per vertex.
//! 3. **Shade** (`shade`). Equation (3) over the cached cut, with the light tree and the
//!    BRDF of the object ([`viscut_core::shade::ShadeContext`]).
//!
//! **Frames** (`frame`). Each vertex is merged and shaded in one frame turned about +Y
//! (its object's, for an upright mesh); inputs of objects turned otherwise are resampled
//! into it ([`viscut_core::rotate`]), and it is shaded with that frame's light tree.
//!
//! Moving or turning object j invalidates only what it can change: its own vertices, and the
//! vertices of other objects inside its field's range before or after the move (all
//! other vertices, for a ground). BRDF, view and lighting edits re-shade from the cache.
//!
//! The merge can be any of the three traversals ([`MergeMethod`]): ours, the paper's
//! literal counter merge, or the overlap search of \[2\] on index-coded data; the same
//! engine runs both sides of the benchmark.
//!
//! The modules, one concept each: `object` (objects and their data), `field_group` (the
//! field lookup: an object's VCF or ground field as a weighted group of cuts for a
//! vertex), `ground` (a ground's analytic SVC and exact occluder cut), `merge` (the
//! per-vertex merge), `cache` (the merged-cut cache and its invalidation rules), `shade`
//! (vertex colours) and `lighting` (the environment and its light tree). Drawing is on
//! the raster side ([`crate::raster::draw`]).

mod albedo;
mod cache;
mod contact;
mod fidelity;
mod field_group;
mod frame;
mod ground;
mod lighting;
mod merge;
mod method;
mod moves;
mod object;
mod parallax;
mod partial;
mod point;
mod shade;

use std::sync::Arc;
use std::time::Instant;

use glam::{Quat, Vec3};
use viscut_core::brdf::Brdf;
use viscut_core::light::{EnvMap, LightTree};
use viscut_core::merge::MergedCut;
use viscut_core::tree::DirectionTree;

pub use albedo::VertexShading;
pub use contact::ContactShading;
pub use fidelity::Fidelity;
pub use frame::TurnedFrames;
pub use ground::GroundSvcParams;
pub use lighting::Environment;
pub use method::MergeMethod;
pub(crate) use object::world_box;
pub use object::{Object, ObjectKind, Pose, off_ground_planes};
pub use point::{GroundPoint, PointParallax};
pub use shade::NodeDirections;

use crate::RenderError;
use cache::MergedCutCache;
use field_group::{GroupRule, InsidePoints, Neighbours};
use frame::LeafMaps;
use ground::GroundSvc;
use lighting::Lighting;
use merge::MergeConfig;
use partial::PartialProducts;

/// `r` normalised, and a rotation by an angle of rounding (a whole turn gives q ≈ ±1)
/// taken for none, so that the object and the vertices around it are merged and shaded
/// as unturned (in the world frame, `frame`, with the corrections near contact of
/// `contact`), whether it was built so or turned there.
pub fn canonical_rotation(r: Quat) -> Quat {
    let r = r.normalize();
    if r.xyz().length() < 1e-6 {
        Quat::IDENTITY
    } else {
        r
    }
}

/// Times of the last update, seconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct UpdateTimes {
    /// Merging stale vertices (wall clock, field lookups and ground cuts included).
    pub merge: f64,
    /// The merge traversal alone: its summed time over threads ÷ threads.
    pub traversal: f64,
    /// Shading.
    pub shade: f64,
    /// Rebuilding light trees in this update: the environment's, if a lighting edit
    /// came before it, and those of frames first shaded in (turned objects).
    pub light: f64,
    /// Vertices merged.
    pub merged: usize,
    /// Vertices shaded.
    pub shaded: usize,
}

/// The engine: objects, lighting, cached merged cuts and colours.
pub struct Engine {
    /// The direction tree every cut is over.
    tree: Arc<DirectionTree>,
    /// The objects.
    objects: Vec<Object>,
    /// The environment, its light tree and the node directions shading uses.
    lighting: Lighting,
    /// The traversal and the field lookup's rule for inside points.
    config: MergeConfig,
    /// The grounds' analytic SVC.
    ground: GroundSvc,
    /// Merged cuts and colours per vertex, with their validity.
    cache: MergedCutCache,
    /// Partial products of the vertices of other objects while one object is dragged.
    partials: PartialProducts,
    /// Leaf maps that bring cuts of turned objects into a vertex's frame.
    maps: LeafMaps,
    /// Times of the last update.
    last: UpdateTimes,
    /// Seconds of the last relight not yet reported by an update.
    pending_light: f64,
    /// How ground receivers near contact read the objects' ground fields.
    contact: ContactShading,
    /// The inputs of their corrections for the current light, once made (`None`
    /// inside: the light has no leaf to correct).
    contact_cache: Option<Option<Arc<contact::ParallaxInputs>>>,
}

impl Engine {
    /// An engine over `objects` lit by `env`, whose grounds' analytic SVC `ground` says
    /// how to make. Nothing is merged until [`Engine::update`].
    pub fn with_ground_svc(
        tree: Arc<DirectionTree>,
        objects: Vec<Object>,
        env: Environment,
        method: MergeMethod,
        ground: GroundSvcParams,
    ) -> Result<Self, RenderError> {
        for o in &objects {
            o.check_data(&tree, method)?;
        }
        let ground = GroundSvc::new(&tree, method.coding(), &ground);
        let lighting = Lighting::new(env)?;
        let cache = MergedCutCache::new(&objects);
        let partials = PartialProducts::new(&objects);
        let maps = LeafMaps::new(&tree);
        let mut objects = objects;
        for o in &mut objects {
            o.check_rotation()?;
            o.rotation = canonical_rotation(o.rotation);
        }
        Ok(Self {
            tree,
            objects,
            lighting,
            config: MergeConfig {
                method,
                inside: InsidePoints::Keep,
                fidelity: Fidelity::Exact,
                frames: TurnedFrames::default(),
            },
            ground,
            cache,
            partials,
            maps,
            last: UpdateTimes::default(),
            pending_light: 0.0,
            contact: ContactShading::default(),
            contact_cache: None,
        })
    }

    /// The direction tree.
    pub fn tree(&self) -> &Arc<DirectionTree> {
        &self.tree
    }

    /// The objects.
    pub fn objects(&self) -> &[Object] {
        &self.objects
    }

    /// The environment.
    pub fn environment(&self) -> &Environment {
        &self.lighting.env
    }

    /// The light tree.
    pub fn light(&self) -> &LightTree {
        &self.lighting.light
    }

    /// Whether field sample points inside an object are left out of the interpolation
    /// (see the module docs); off by default.
    pub fn set_skip_inside(&mut self, on: bool) {
        let inside = if on {
            InsidePoints::Skip
        } else {
            InsidePoints::Keep
        };
        if self.config.inside != inside {
            self.config.inside = inside;
            self.invalidate_all();
        }
    }

    /// Exact merges, or a drag's preview ([`Fidelity`]). Back to exact, every vertex
    /// merged or kept under the preview is merged again at the next update.
    pub fn set_fidelity(&mut self, f: Fidelity) {
        if self.config.fidelity != f {
            self.config.fidelity = f;
            if f == Fidelity::Exact {
                self.cache.refine();
            }
        }
    }

    /// The frame turned objects' vertices are merged and shaded in ([`TurnedFrames`]);
    /// a change merges every vertex again.
    pub fn set_turned_frames(&mut self, frames: TurnedFrames) {
        if self.config.frames != frames {
            self.config.frames = frames;
            self.invalidate_all();
        }
    }

    /// Whether every cached cut is exact (no preview's left).
    pub fn is_exact(&self) -> bool {
        !self.cache.has_approximate()
    }

    /// Chooses the node directions shading uses (re-shades at the next update).
    pub fn set_node_directions(&mut self, d: NodeDirections) {
        self.lighting.node_directions = d;
        self.cache.invalidate_all_shading();
    }

    /// The merge method.
    pub fn method(&self) -> MergeMethod {
        self.config.method
    }

    /// Times of the last update.
    pub fn last_times(&self) -> UpdateTimes {
        self.last
    }

    /// Vertex colours of object i (linear RGB, outgoing radiance).
    pub fn colors(&self, i: usize) -> &[Vec3] {
        self.cache.colors(i)
    }

    /// Vertex colours of every object, one list per object.
    pub fn all_colors(&self) -> &[Vec<Vec3>] {
        self.cache.all_colors()
    }

    /// The cached merged cut of vertex v of object i.
    pub fn merged_cut(&self, i: usize, v: usize) -> &MergedCut {
        self.cache.merged_cut(i, v)
    }

    /// Mean nodes per cached merged cut.
    pub fn mean_cut_size(&self) -> f64 {
        self.cache.mean_cut_size()
    }

    /// Number of vertices of all objects.
    pub fn vertex_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.positions.len()).sum()
    }

    /// Whether any merge is stale.
    pub fn has_stale(&self) -> bool {
        self.cache.has_stale()
    }

    /// Marks every merge stale (a full recompute at the next update).
    pub fn invalidate_all(&mut self) {
        self.cache.invalidate_all();
        self.partials.clear();
    }

    /// Moves object i to translation `t`, marking stale exactly the merges it changes.
    pub fn move_object(&mut self, i: usize, t: Vec3) {
        let pose = Pose {
            translation: t,
            ..self.objects[i].pose()
        };
        // A finite translation of a valid pose: no error to report.
        let _ = self.set_pose(i, pose);
    }

    /// Turns object i to rotation `r` (about its frame's origin), marking stale exactly
    /// the merges it changes. A ground turns about +Y only.
    pub fn turn_object(&mut self, i: usize, r: Quat) -> Result<(), RenderError> {
        let pose = Pose {
            rotation: r,
            ..self.objects[i].pose()
        };
        self.set_pose(i, pose)
    }

    /// Puts object i at `pose` (a move, a turn or both), marking stale exactly the
    /// merges it changes; a move and a turn cost the same rule (`moves`). A rotation
    /// by an angle of rounding is taken for none ([`canonical_rotation`]).
    pub fn set_pose(&mut self, i: usize, pose: Pose) -> Result<(), RenderError> {
        let old = self.objects[i].pose();
        let pose = Pose {
            rotation: canonical_rotation(pose.rotation),
            ..pose
        };
        if old == pose {
            return Ok(());
        }
        self.objects[i].at_pose(pose).check_rotation()?;
        self.objects[i].translation = pose.translation;
        self.objects[i].rotation = pose.rotation;
        self.partials.begin_move(i);
        let rule = GroupRule {
            big_h: self.tree.height(),
            inside: self.config.inside,
            neighbours: Neighbours::All,
        };
        let changes = moves::MoveChanges::new(&self.objects, i, old, rule);
        self.cache
            .invalidate_move(&self.objects, (i, old), |j, v| changes.changes(j, v));
        Ok(())
    }

    /// Leaf maps kept for turned objects, and their bytes.
    pub fn leaf_map_footprint(&self) -> (usize, usize) {
        self.maps.footprint()
    }

    /// Number of partial products kept for the dragged object's moves, and their bytes.
    pub fn partial_footprint(&self) -> (usize, usize) {
        self.partials.footprint()
    }

    /// Sets object i's material (re-shades at the next update).
    pub fn set_brdf(&mut self, i: usize, brdf: Brdf) {
        self.objects[i].brdf = brdf;
        self.cache.invalidate_shading(i);
    }

    /// Rotates the environment (radians about +Y).
    pub fn set_rotation(&mut self, rotation: f32) -> Result<(), RenderError> {
        self.lighting.env.rotation = rotation;
        self.relight()
    }

    /// Scales the environment.
    pub fn set_intensity(&mut self, intensity: f32) -> Result<(), RenderError> {
        self.lighting.env.intensity = intensity;
        self.relight()
    }

    /// Shows or hides the environment behind the objects.
    pub fn set_background(&mut self, on: bool) {
        self.lighting.env.background = on;
    }

    /// Replaces the environment map (a new projector if the size differs).
    pub fn set_map(&mut self, map: Arc<EnvMap>, name: String) -> Result<(), RenderError> {
        self.lighting.replace_map(&self.tree, map, name)?;
        self.relight()
    }

    /// Rebuilds the light tree; every colour is shaded again at the next update.
    fn relight(&mut self) -> Result<(), RenderError> {
        self.pending_light = self.lighting.relight()?;
        self.contact_cache = None;
        self.cache.invalidate_all_shading();
        Ok(())
    }

    /// Re-merges stale vertices and re-shades what changed, for a viewer at `eye`.
    pub fn update(&mut self, eye: Vec3) -> UpdateTimes {
        let light = std::mem::take(&mut self.pending_light);
        let t0 = Instant::now();
        let (merged, traversal) = self.merge_stale();
        let t1 = Instant::now();
        self.cache.set_view(eye);
        let (shaded, frame_light) = self.shade(eye);
        let t2 = Instant::now();
        self.last = UpdateTimes {
            merge: (t1 - t0).as_secs_f64(),
            traversal,
            shade: (t2 - t1).as_secs_f64() - frame_light,
            light: light + frame_light,
            merged,
            shaded,
        };
        self.last
    }

    /// Centre and radius of a sphere around the non-ground objects (the whole scene if
    /// it has only grounds).
    pub fn bounds(&self) -> (Vec3, f32) {
        object::bounds(&self.objects)
    }

    /// The radius around [`Engine::bounds`]'s centre that holds every object, grounds
    /// included (the rasteriser fits its near and far planes to it).
    pub(crate) fn scene_radius(&self) -> f32 {
        object::scene_radius(&self.objects)
    }
}
