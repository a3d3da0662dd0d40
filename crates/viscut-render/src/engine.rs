//! The run-time engine: fields, merged cuts, shading (METHOD.md, "Rendering").
//!
//! For a vertex x of object i at world position X = x + t_i:
//!
//! 1. **Field lookup.** For every other object j with a field whose range (outermost
//!    sphere) contains X, look X − t_j up in j's field: 8 sample points with trilinear
//!    weights ([`viscut_core::field::FieldGeometry::lookup`]) form one weighted group of
//!    VCF cuts. A group whose cuts are all "visible everywhere" (the one-node cut with
//!    value 1) is left out. Every ground j contributes its exact occlusion cut at X
//!    ([`viscut_core::occluder::PlanarOccluder::cut`]).
//!    **Ground receivers.** A vertex of a ground that lies on the plane of j's ground
//!    field ([`viscut_core::field::GroundField`], made for the height at which j stands
//!    on the ground) looks X − t_j up there instead: 4 points with bilinear weights, far
//!    denser than the spheres beside j's base, where j's shadow on the ground changes
//!    fastest. Off that plane (j lifted, or another ground) the spheres serve.
//!    **Points inside the object (choice).** A sample point inside object j sees j in
//!    every direction. The default, as the paper, interpolates all 8 points.
//!    [`Engine::set_skip_inside`] leaves such points (whose cut shows at most 1/1,000 of
//!    the sphere visible) out and renormalises the other weights, which avoids darkening
//!    a vertex next to j with "inside" samples but extrapolates from farther ones; on
//!    the bunny at the paper's resolution it doubles the ground's error
//!    (`docs/BENCHMARKS.md`), so it is off.
//! 2. **Merge.** x's SVC (group 0, alone, with zero skip) times the groups, in one
//!    counter merge; nodes whose value is 0 are dropped. The result is cached per
//!    vertex.
//! 3. **Shade.** Equation (3) over the cached cut, with the light tree and the BRDF of
//!    the object ([`viscut_core::shade::ShadeContext`]).
//!
//! Moving object j invalidates only what it can change: its own vertices, and the
//! vertices of other objects inside its field's range before or after the move (all
//! other vertices, for a ground). BRDF, view and lighting edits re-shade from the cache.
//!
//! The merge can be any of the three traversals ([`MergeMethod`]): ours, the paper's
//! literal counter merge, or the overlap search of [2] on index-coded data; the same
//! engine runs both sides of the benchmark.

use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::brdf::Brdf;
use viscut_core::cut::{
    AnyCutRef, Cut, CutCoding, CutStreams, CutStreamsRef, HeightCutRef, IndexCutRef, ValueCoding,
};
use viscut_core::field::{FieldGeometry, GroundField};
use viscut_core::format::{DataFile, SvcFunction};
use viscut_core::light::{EnvMap, EnvProjector, LightTree};
use viscut_core::merge::{MergeOp, MergedCut, counter_merge, counter_merge_literal, overlap_merge};
use viscut_core::occluder::PlanarOccluder;
use viscut_core::select::{CutSelector, SelectParams};
use viscut_core::shade::ShadeContext;
use viscut_core::tree::{DirectionTree, index_height};
use viscut_mesh::Mesh;

use crate::RenderError;
use crate::camera::Camera;
use crate::raster::{Background, DrawMesh, HdrImage, rasterise};

/// Which traversal merges the cuts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MergeMethod {
    /// Our counter merge (height-coded data).
    #[default]
    Counter,
    /// The paper's counter merge, step by step (height-coded data).
    CounterLiteral,
    /// The overlap-search merge of [2] (index-coded data).
    Overlap,
}

impl MergeMethod {
    /// The cut coding the method reads.
    pub fn coding(self) -> CutCoding {
        match self {
            MergeMethod::Overlap => CutCoding::Index,
            _ => CutCoding::Height,
        }
    }
}

/// Which direction of a node shading uses (see [`viscut_core::light::LightTree`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NodeDirections {
    /// The node's mean direction (METHOD.md).
    Mean,
    /// The centroid of the node's light (default).
    #[default]
    LightWeighted,
}

impl std::str::FromStr for NodeDirections {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "mean" => Ok(NodeDirections::Mean),
            "light" | "light-weighted" => Ok(NodeDirections::LightWeighted),
            _ => Err(format!(
                "unknown node directions {s:?} (expected mean or light-weighted)"
            )),
        }
    }
}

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
}

/// The environment lighting at run time.
#[derive(Debug, Clone)]
pub struct Environment {
    /// The map.
    pub map: Arc<EnvMap>,
    /// Its projection onto the directions.
    pub projector: Arc<EnvProjector>,
    /// Rotation about +Y, radians.
    pub rotation: f32,
    /// Radiance scale.
    pub intensity: f32,
    /// Whether the background shows the map.
    pub background: bool,
    /// A name for messages.
    pub name: String,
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
    /// Rebuilding the light tree.
    pub light: f64,
    /// Vertices merged.
    pub merged: usize,
    /// Vertices shaded.
    pub shaded: usize,
}

/// Per-thread buffers of a merge.
#[derive(Default)]
struct Scratch {
    ground_cut: Cut,
    ground: Vec<CutStreams>,
    op: MergeOp,
}

/// The engine: objects, lighting, cached merged cuts and colours.
pub struct Engine {
    tree: Arc<DirectionTree>,
    objects: Vec<Object>,
    env: Environment,
    light: LightTree,
    method: MergeMethod,
    ground_svc: CutStreams,
    ground_function: SvcFunction,
    node_directions: NodeDirections,
    merged: Vec<Vec<MergedCut>>,
    stale: Vec<Vec<bool>>,
    colors: Vec<Vec<Vec3>>,
    shade_all: bool,
    needs_shade: Vec<Vec<bool>>,
    view: Option<Vec3>,
    last: UpdateTimes,
    skip_inside: bool,
}

impl Engine {
    /// An engine over `objects` lit by `env`. `svc` and `svc_function` make the
    /// ground's analytic SVC. Nothing is merged until [`Engine::update`].
    pub fn new(
        tree: Arc<DirectionTree>,
        objects: Vec<Object>,
        env: Environment,
        method: MergeMethod,
        svc: SelectParams,
        svc_function: SvcFunction,
    ) -> Result<Self, RenderError> {
        let big_h = tree.height();
        for o in &objects {
            if let ObjectKind::Mesh { data, .. } = &o.kind {
                let p = data.params();
                if p.directions.log2_n != big_h || p.ordering != tree.ordering() {
                    return Err(RenderError::Other(format!(
                        "{}: data of object {} was made for N = 2^{} ({}), the engine uses N = 2^{big_h} ({})",
                        data.path().display(),
                        o.name,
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
                if data.svc_streams().len() != o.mesh.positions.len() {
                    return Err(RenderError::Other(format!(
                        "{}: the data has {} SVCs for {} vertices",
                        data.path().display(),
                        data.svc_streams().len(),
                        o.mesh.positions.len()
                    )));
                }
            }
        }
        // The ground's SVC: a plane does not shadow itself, so V_s = 1 above it.
        let f: Vec<f32> = tree
            .leaf_dirs()
            .iter()
            .map(|d| match svc_function {
                SvcFunction::VisibilityCosine => d.y.max(0.0),
                SvcFunction::Visibility => f32::from(d.y > 0.0),
            })
            .collect();
        let cos_cut = CutSelector::new(big_h).select(&f, &svc);
        let ground_svc = CutStreams::pack(big_h, method.coding(), ValueCoding::F32, [&cos_cut]);
        let light = Self::project(&env)?;
        let merged = objects
            .iter()
            .map(|o| vec![MergedCut::default(); o.mesh.positions.len()])
            .collect();
        let stale = objects
            .iter()
            .map(|o| vec![true; o.mesh.positions.len()])
            .collect();
        let colors = objects
            .iter()
            .map(|o| vec![Vec3::ZERO; o.mesh.positions.len()])
            .collect();
        let needs_shade = objects
            .iter()
            .map(|o| vec![true; o.mesh.positions.len()])
            .collect();
        Ok(Self {
            tree,
            objects,
            env,
            light,
            method,
            ground_svc,
            ground_function: svc_function,
            node_directions: NodeDirections::default(),
            merged,
            stale,
            colors,
            shade_all: true,
            needs_shade,
            view: None,
            last: UpdateTimes::default(),
            skip_inside: false,
        })
    }

    fn project(env: &Environment) -> Result<LightTree, RenderError> {
        let mut lt = env.projector.project(&env.map, env.rotation)?;
        lt.scale(env.intensity);
        Ok(lt)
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
        &self.env
    }

    /// The light tree.
    pub fn light(&self) -> &LightTree {
        &self.light
    }

    /// Whether field sample points inside an object are left out of the interpolation
    /// (see the module docs); off by default.
    pub fn set_skip_inside(&mut self, on: bool) {
        if self.skip_inside != on {
            self.skip_inside = on;
            self.invalidate_all();
        }
    }

    /// Chooses the node directions shading uses (re-shades at the next update).
    pub fn set_node_directions(&mut self, d: NodeDirections) {
        self.node_directions = d;
        self.shade_all = true;
    }

    /// The merge method.
    pub fn method(&self) -> MergeMethod {
        self.method
    }

    /// Times of the last update.
    pub fn last_times(&self) -> UpdateTimes {
        self.last
    }

    /// Vertex colours of object i (linear RGB, outgoing radiance).
    pub fn colors(&self, i: usize) -> &[Vec3] {
        &self.colors[i]
    }

    /// Vertex colours of every object, one list per object.
    pub fn all_colors(&self) -> &[Vec<Vec3>] {
        &self.colors
    }

    /// The cached merged cut of vertex v of object i.
    pub fn merged_cut(&self, i: usize, v: usize) -> &MergedCut {
        &self.merged[i][v]
    }

    /// Mean nodes per cached merged cut.
    pub fn mean_cut_size(&self) -> f64 {
        let (n, c) = self
            .merged
            .iter()
            .flatten()
            .fold((0usize, 0usize), |(n, c), m| (n + m.len(), c + 1));
        if c == 0 { 0.0 } else { n as f64 / c as f64 }
    }

    /// Number of vertices of all objects.
    pub fn vertex_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.positions.len()).sum()
    }

    /// Whether any merge is stale.
    pub fn has_stale(&self) -> bool {
        self.stale.iter().flatten().any(|s| *s)
    }

    /// Marks every merge stale (a full recompute at the next update).
    pub fn invalidate_all(&mut self) {
        for s in self.stale.iter_mut().flatten() {
            *s = true;
        }
    }

    /// Moves object i to translation `t`, marking stale exactly the merges it changes.
    pub fn move_object(&mut self, i: usize, t: Vec3) {
        let old = self.objects[i].translation;
        if old == t {
            return;
        }
        self.objects[i].translation = t;
        self.stale[i].iter_mut().for_each(|s| *s = true);
        let reach: Option<(Vec3, Vec3, f32)> = match &self.objects[i].kind {
            ObjectKind::Mesh { field, .. } => {
                Some((field.centre() + old, field.centre() + t, field.range()))
            }
            ObjectKind::Ground { .. } => None,
        };
        for j in 0..self.objects.len() {
            if j == i {
                continue;
            }
            let oj = &self.objects[j];
            match reach {
                None => self.stale[j].iter_mut().for_each(|s| *s = true),
                Some((a, b, r)) => {
                    let r2 = r * r * (1.0 + 1e-5);
                    for (v, p) in oj.mesh.positions.iter().enumerate() {
                        let x = *p + oj.translation;
                        if x.distance_squared(a) <= r2 || x.distance_squared(b) <= r2 {
                            self.stale[j][v] = true;
                        }
                    }
                }
            }
        }
    }

    /// Sets object i's material (re-shades at the next update).
    pub fn set_brdf(&mut self, i: usize, brdf: Brdf) {
        self.objects[i].brdf = brdf;
        self.needs_shade[i].iter_mut().for_each(|s| *s = true);
    }

    /// Rotates the environment (radians about +Y).
    pub fn set_rotation(&mut self, rotation: f32) -> Result<(), RenderError> {
        self.env.rotation = rotation;
        self.relight()
    }

    /// Scales the environment.
    pub fn set_intensity(&mut self, intensity: f32) -> Result<(), RenderError> {
        self.env.intensity = intensity;
        self.relight()
    }

    /// Shows or hides the environment behind the objects.
    pub fn set_background(&mut self, on: bool) {
        self.env.background = on;
    }

    /// Replaces the environment map (a new projector if the size differs).
    pub fn set_map(&mut self, map: Arc<EnvMap>, name: String) -> Result<(), RenderError> {
        if map.width() != self.env.map.width() || map.height() != self.env.map.height() {
            self.env.projector = Arc::new(EnvProjector::new(
                &self.tree,
                map.width(),
                map.height(),
                EnvProjector::DEFAULT_SUBSAMPLES,
            )?);
        }
        self.env.map = map;
        self.env.name = name;
        self.relight()
    }

    fn relight(&mut self) -> Result<(), RenderError> {
        let t = Instant::now();
        self.light = Self::project(&self.env)?;
        self.last.light = t.elapsed().as_secs_f64();
        self.shade_all = true;
        Ok(())
    }

    /// Re-merges stale vertices and re-shades what changed, for a viewer at `eye`.
    pub fn update(&mut self, eye: Vec3) -> UpdateTimes {
        let light = self.last.light;
        let t0 = Instant::now();
        let (merged, traversal) = self.merge_stale();
        let t1 = Instant::now();
        if self.view != Some(eye) {
            self.shade_all = true;
            self.view = Some(eye);
        }
        let shaded = self.shade(eye);
        let t2 = Instant::now();
        self.last = UpdateTimes {
            merge: (t1 - t0).as_secs_f64(),
            traversal,
            shade: (t2 - t1).as_secs_f64(),
            light,
            merged,
            shaded,
        };
        self.last
    }

    /// Re-merges the stale vertices; returns how many, and the time spent in the merge
    /// traversal proper (summed over threads, divided by the thread count: its share of
    /// the wall-clock time, without field lookups and ground cuts, which every method
    /// shares).
    fn merge_stale(&mut self) -> (usize, f64) {
        let mut work: Vec<(usize, usize, MergedCut)> = Vec::new();
        for (i, st) in self.stale.iter_mut().enumerate() {
            for (v, s) in st.iter_mut().enumerate() {
                if std::mem::take(s) {
                    work.push((i, v, std::mem::take(&mut self.merged[i][v])));
                }
            }
        }
        let count = work.len();
        let this = &*self;
        // The grounds where they are now, once for all vertices.
        let grounds: Vec<(usize, PlanarOccluder)> = self
            .objects
            .iter()
            .enumerate()
            .filter_map(|(j, o)| match &o.kind {
                ObjectKind::Ground { occluder } => Some((j, occluder.translated(o.translation))),
                ObjectKind::Mesh { .. } => None,
            })
            .collect();
        let grounds = &grounds;
        let nanos = std::sync::atomic::AtomicU64::new(0);
        work.par_iter_mut()
            .for_each_init(Scratch::default, |scratch, (i, v, out)| {
                let t = this.merge_vertex(*i, *v, grounds, scratch, out);
                nanos.fetch_add(t, std::sync::atomic::Ordering::Relaxed);
            });
        for (i, v, m) in work {
            self.merged[i][v] = m;
            self.needs_shade[i][v] = true;
        }
        let threads = rayon::current_num_threads().max(1) as f64;
        (count, nanos.into_inner() as f64 * 1e-9 / threads)
    }

    /// Merges the cut of vertex v of object i into `out` (what the cache holds); returns
    /// the nanoseconds spent in the merge traversal itself.
    fn merge_vertex(
        &self,
        i: usize,
        v: usize,
        grounds: &[(usize, PlanarOccluder)],
        scratch: &mut Scratch,
        out: &mut MergedCut,
    ) -> u64 {
        let big_h = self.tree.height();
        let obj = &self.objects[i];
        let x = obj.mesh.positions[v] + obj.translation;
        let op = &mut scratch.op;
        op.clear();
        op.set_zero_skip(true);
        op.set_drop_zeros(true);
        op.push_group(&[1.0]);
        // Ground cuts first (they must outlive the input list). Only the part above the
        // vertex's tangent plane matters: the SVC is 0 below it.
        scratch.ground.clear();
        let normal = match obj.kind {
            ObjectKind::Mesh { .. } => Some(obj.mesh.normals[v]),
            ObjectKind::Ground { .. } => Some(Vec3::Y),
        };
        for (j, occluder) in grounds {
            if *j == i {
                continue;
            }
            occluder.cut_above(&self.tree, x, normal, &mut scratch.ground_cut);
            let c = &scratch.ground_cut;
            if !(c.len() == 1 && c.values()[0] == 1.0) {
                scratch.ground.push(CutStreams::pack(
                    big_h,
                    self.method.coding(),
                    ValueCoding::F32,
                    [c],
                ));
            }
        }
        let mut inputs: Vec<AnyCutRef<'_>> = Vec::with_capacity(1 + 8 * self.objects.len());
        inputs.push(match &obj.kind {
            ObjectKind::Mesh { data, .. } => data.svc(v),
            ObjectKind::Ground { .. } => self.ground_svc.view().cut(0),
        });
        for (j, oj) in self.objects.iter().enumerate() {
            if j == i {
                continue;
            }
            let ObjectKind::Mesh {
                data,
                field,
                ground,
            } = &oj.kind
            else {
                continue;
            };
            let rel = x - oj.translation;
            // A ground receiver on the plane of j's ground field looks it up there.
            if let (ObjectKind::Ground { .. }, Some(g)) = (&obj.kind, ground)
                && g.covers_height(rel.y)
            {
                if let Some(l) = g.lookup(rel) {
                    let cuts = data.ground_streams().expect("data with a ground field");
                    push_field_group(big_h, cuts, &l.points, &l.weights, false, &mut inputs, op);
                }
            } else if let Some(l) = field.lookup(rel) {
                let vcf = data.vcf_streams().expect("mesh data has a field");
                push_field_group(
                    big_h,
                    vcf,
                    &l.points,
                    &l.weights,
                    self.skip_inside,
                    &mut inputs,
                    op,
                );
            }
        }
        for g in &scratch.ground {
            inputs.push(g.view().cut(0));
            op.push_group(&[1.0]);
        }
        let t = Instant::now();
        match self.method {
            MergeMethod::Counter | MergeMethod::CounterLiteral => {
                let h: Vec<HeightCutRef<'_>> = inputs
                    .iter()
                    .map(|c| match c {
                        AnyCutRef::Height(h) => *h,
                        AnyCutRef::Index(_) => unreachable!("checked at construction"),
                    })
                    .collect();
                if self.method == MergeMethod::Counter {
                    counter_merge(big_h, &h, op, out);
                } else {
                    counter_merge_literal(big_h, &h, op, out);
                }
            }
            MergeMethod::Overlap => {
                let x: Vec<IndexCutRef<'_>> = inputs
                    .iter()
                    .map(|c| match c {
                        AnyCutRef::Index(x) => *x,
                        AnyCutRef::Height(_) => unreachable!("checked at construction"),
                    })
                    .collect();
                overlap_merge(big_h, &x, op, out);
            }
        }
        t.elapsed().as_nanos() as u64
    }

    fn shade(&mut self, eye: Vec3) -> usize {
        let node_dirs = match self.node_directions {
            NodeDirections::Mean => self.tree.node_dirs(),
            NodeDirections::LightWeighted => self.light.dirs(),
        };
        let all = std::mem::take(&mut self.shade_all);
        let mut count = 0;
        for (i, obj) in self.objects.iter().enumerate() {
            let function = match &obj.kind {
                ObjectKind::Mesh { data, .. } => data.params().svc_function,
                ObjectKind::Ground { .. } => self.ground_function,
            };
            let ctx = ShadeContext {
                light: &self.light,
                node_dirs,
                cosine: function == SvcFunction::Visibility,
            };
            let merged = &self.merged[i];
            let needs = &mut self.needs_shade[i];
            let is_ground = matches!(obj.kind, ObjectKind::Ground { .. });
            count += self.colors[i]
                .par_iter_mut()
                .zip(needs.par_iter_mut())
                .enumerate()
                .filter(|(_, (_, need))| all || **need)
                .map(|(v, (c, need))| {
                    *need = false;
                    let x = obj.mesh.positions[v] + obj.translation;
                    let n = if is_ground {
                        Vec3::Y
                    } else {
                        obj.mesh.normals[v]
                    };
                    let wo = (eye - x).normalize_or(n);
                    let m = &merged[v];
                    *c = ctx.shade(m, &obj.brdf, n, wo);
                    1usize
                })
                .sum::<usize>();
        }
        count
    }

    /// Draws the objects with their vertex colours (and the environment behind them).
    pub fn draw(&self, camera: &Camera, width: u32, height: u32, samples: u32) -> HdrImage {
        self.draw_colors(camera, &self.colors, width, height, samples)
    }

    /// Draws the objects with other vertex colours (a reference's, a heat map's), one
    /// list per object.
    pub fn draw_colors(
        &self,
        camera: &Camera,
        colors: &[Vec<Vec3>],
        width: u32,
        height: u32,
        samples: u32,
    ) -> HdrImage {
        let worlds: Vec<Vec<Vec3>> = self.objects.iter().map(|o| o.world_positions()).collect();
        let meshes: Vec<DrawMesh<'_>> = self
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| DrawMesh {
                positions: &worlds[i],
                colors: &colors[i],
                triangles: &o.mesh.triangles,
            })
            .collect();
        let bg = if self.env.background {
            Background::Env(&self.env.map, self.env.rotation, self.env.intensity)
        } else {
            Background::Solid([0.18; 3])
        };
        rasterise(
            camera,
            width,
            height,
            samples,
            self.scene_radius(),
            &meshes,
            bg,
        )
    }

    /// Centre and radius of a sphere around the non-ground objects (the whole scene if
    /// it has only grounds).
    pub fn bounds(&self) -> (Vec3, f32) {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let any_mesh = self
            .objects
            .iter()
            .any(|o| matches!(o.kind, ObjectKind::Mesh { .. }));
        for o in &self.objects {
            if any_mesh && matches!(o.kind, ObjectKind::Ground { .. }) {
                continue;
            }
            let (a, b) = o.mesh.bounds();
            lo = lo.min(a + o.translation);
            hi = hi.max(b + o.translation);
        }
        ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-3))
    }

    fn scene_radius(&self) -> f32 {
        let mut r: f32 = 0.0;
        let (c, _) = self.bounds();
        for o in &self.objects {
            let (a, b) = o.mesh.bounds();
            r = r
                .max((a + o.translation - c).length())
                .max((b + o.translation - c).length());
        }
        r.max(1e-3)
    }
}

/// Adds one weighted group of field cuts — the sample points around a vertex with
/// positive weight — to a merge's inputs. A group visible everywhere is left out. With
/// `skip_inside`, points inside the object are left out and the other weights
/// renormalised; if every point is inside, the vertex is taken to be inside too.
fn push_field_group<'a>(
    big_h: u32,
    cuts: CutStreamsRef<'a>,
    points: &[u32],
    weights: &[f32],
    skip_inside: bool,
    inputs: &mut Vec<AnyCutRef<'a>>,
    op: &mut MergeOp,
) {
    let mut kept_weights = [0.0f32; 8];
    let start = inputs.len();
    let mut k = 0;
    let mut all_visible = true;
    let (mut kept, mut inside) = (0.0f32, 0.0f32);
    for (p, &w) in points.iter().zip(weights) {
        if w > 0.0 {
            let c = cuts.cut(*p as usize);
            if skip_inside && is_inside(big_h, &c) {
                inside += w;
                continue;
            }
            all_visible &= is_visible_everywhere(&c);
            inputs.push(c);
            kept_weights[k] = w;
            kept += w;
            k += 1;
        }
    }
    if k == 0 && inside > 0.0 {
        // Every neighbour is inside the object: so is x, in effect.
        inputs.push(cuts.cut(points[0] as usize));
        op.push_group(&[1.0]);
    } else if all_visible || k == 0 {
        inputs.truncate(start);
    } else {
        if inside > 0.0 {
            for w in &mut kept_weights[..k] {
                *w /= kept;
            }
        }
        op.push_group(&kept_weights[..k]);
    }
}

/// Whether a VCF sample point lies inside the object: it sees the object in (almost)
/// every direction — at most 1/1,000 of the sphere visible, which allows for the odd
/// ray that leaks through the mesh at an edge. Only short cuts can be that; longer ones
/// are not looked at.
fn is_inside(big_h: u32, c: &AnyCutRef<'_>) -> bool {
    if c.len() > 64 {
        return false;
    }
    let visible: u64 = match c {
        AnyCutRef::Height(h) => (0..h.len())
            .filter(|&i| h.value(i) > 0.0)
            .map(|i| 1u64 << h.height(i))
            .sum(),
        AnyCutRef::Index(x) => (0..x.len())
            .filter(|&i| x.value(i) > 0.0)
            .map(|i| 1u64 << index_height(big_h, x.index(i)))
            .sum(),
    };
    visible * 1000 <= 1u64 << big_h
}

/// Whether a cut is the one-node cut {root} with value 1.
fn is_visible_everywhere(c: &AnyCutRef<'_>) -> bool {
    match c {
        AnyCutRef::Height(h) => h.len() == 1 && h.value(0) == 1.0,
        AnyCutRef::Index(x) => x.len() == 1 && x.value(0) == 1.0,
    }
}
