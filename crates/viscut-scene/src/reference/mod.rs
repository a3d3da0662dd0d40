//! The brute-force reference: with the objects where they are now, trace all N
//! directions from every vertex against the whole scene and shade every leaf direction
//! with the same BRDF and light tree. It is the method's own discretisation without
//! cuts and without field interpolation, so the difference to the engine's colours is
//! exactly what the cuts and fields cost. [`reference_image`] does the same at the
//! surface seen at every supersample of an image (`pixels.rs`), which also measures what
//! shading per vertex costs.
//!
//! A ground that occludes as its whole plane blocks a ray that points towards that
//! plane, besides its drawn triangles.
//!
//! Rays leave a vertex as in precomputation: from x + εn with t_near = ε, ε the ray
//! offset times the bounding radius of the vertex's object — except where another
//! surface lies within 2ε along n (a vertex just above a ground, facing it), where that
//! origin could start behind the surface and see through it. There the segment
//! x → x + εn is halved until it is clear (one any-hit ray per halving, only for such
//! vertices): clear at length ℓ, the surface lies in (ℓ, 2ℓ], so the origin goes to
//! x + (ℓ/2) n with t_near = ℓ/4, in front of it. Surfaces nearer than ε/100 along n
//! are taken for the vertex's own (its adjacent faces meet it at t = 0). A ground's
//! vertices and points, whose plane is behind every ray leaving its upper side, start
//! their rays ε/100 above it with t_near = ε/100 (per vertex and per pixel), as the
//! precomputation traces its ground fields (docs/DESIGN.md, "Rays that start next to a
//! surface").

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::light::LightTree;
use viscut_core::occluder::PlanarOccluder;
use viscut_core::shade::ShadeContext;
use viscut_core::tree::DirectionTree;
use viscut_render::engine::{Engine, Object, ObjectKind, VertexShading, off_ground_planes};
use viscut_trace::{Backend, Occluder, Ray};

use crate::BuildError;

mod pixels;

pub use pixels::{Culling, PixelReference, reference_image};

/// What a reference run did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ReferenceReport {
    /// Rays traced.
    pub rays: u64,
    /// Seconds.
    pub seconds: f64,
    /// Back end.
    pub backend: String,
}

impl ReferenceReport {
    /// "R Mrays in T s (S Mrays/s, BACKEND)", for messages.
    pub fn summary(&self) -> String {
        format!(
            "{:.0} Mrays in {:.1} s ({:.1} Mrays/s, {})",
            self.rays as f64 / 1e6,
            self.seconds,
            self.rays as f64 / self.seconds.max(1e-9) / 1e6,
            self.backend
        )
    }
}

/// How the reference traces.
#[derive(Clone, Copy, Debug)]
pub struct ReferenceOptions {
    /// The ray tracing back end.
    pub backend: Backend,
    /// Ray origin offset in bounding radii (the precomputation's, so both see the same
    /// geometry).
    pub ray_offset: f32,
    /// A progress bar on standard error.
    pub progress: bool,
}

/// Reference vertex colours of every object for a viewer at `eye`.
pub fn reference_colors(
    engine: &Engine,
    eye: Vec3,
    opts: &ReferenceOptions,
) -> Result<(Vec<Vec<Vec3>>, ReferenceReport), BuildError> {
    reference_colors_over(engine, eye, opts, (engine.tree(), engine.light()))
}

/// A direction set finer than the engine's, and the projection of the engine's map onto
/// it: 2^`log2_n` directions by the same point repulsion and leaf ordering, turned by a
/// generic rotation (1 rad about (0.3, 0.8, 0.5)) so that they share no structure with
/// the engine's set, which the same repulsion from the same start makes. A reference
/// over it ([`reference_colors_over`], with [`FinerDirections::light`]) does not share the
/// engine's quadrature — the visibility sampled at the same N directions — so it also
/// measures what the direction set itself costs (docs/BENCHMARKS.md §21: a turned
/// object is shaded over its own frame's directions, which the engine's reference does
/// not share).
pub struct FinerDirections {
    /// The directions' tree.
    pub tree: DirectionTree,
    projector: viscut_core::light::EnvProjector,
}

impl FinerDirections {
    /// 2^`log2_n` directions for `engine`'s map.
    pub fn new(engine: &Engine, log2_n: u32) -> Result<Self, BuildError> {
        let params = viscut_core::sphere::RepulsionParams {
            log2_n,
            ..Default::default()
        };
        let turn = glam::Quat::from_axis_angle(Vec3::new(0.3, 0.8, 0.5).normalize(), 1.0);
        let dirs: Vec<Vec3> = viscut_core::sphere::generate_directions(&params)
            .map_err(viscut_render::RenderError::from)?
            .into_iter()
            .map(|d| (turn * d).normalize())
            .collect();
        let tree = DirectionTree::build(&dirs, engine.tree().ordering())
            .map_err(viscut_render::RenderError::from)?;
        let map = &engine.environment().map;
        let projector = viscut_core::light::EnvProjector::new(
            &tree,
            map.width(),
            map.height(),
            viscut_core::light::EnvProjector::DEFAULT_SUBSAMPLES,
        )
        .map_err(viscut_render::RenderError::from)?;
        Ok(Self { tree, projector })
    }

    /// The light tree of `engine`'s environment as it is now (map, rotation, intensity).
    pub fn light(&self, engine: &Engine) -> Result<LightTree, BuildError> {
        let env = engine.environment();
        let mut light = self
            .projector
            .project(&env.map, env.rotation)
            .map_err(viscut_render::RenderError::from)?;
        light.scale(env.intensity);
        Ok(light)
    }
}

/// Reference vertex colours over the directions of `dirs` (a tree and its light tree:
/// the engine's, or [`FinerDirections`]).
pub fn reference_colors_over(
    engine: &Engine,
    eye: Vec3,
    opts: &ReferenceOptions,
    dirs: (&DirectionTree, &LightTree),
) -> Result<(Vec<Vec<Vec3>>, ReferenceReport), BuildError> {
    let ReferenceOptions {
        backend,
        ray_offset,
        progress,
    } = *opts;
    let t0 = Instant::now();
    let occ = scene_occluder(engine, backend)?;
    let (tree, light) = dirs;
    let ctx = ShadeContext::new(light, tree.node_dirs(), false);
    let planes = whole_planes(engine);
    let trace = Tracing {
        tree,
        objects: engine.objects(),
        occ: &*occ,
        planes,
        ctx: &ctx,
        eye,
        rays: AtomicU64::new(0),
        total: engine.vertex_count(),
        done: AtomicU64::new(0),
        progress,
    };
    let mut out = Vec::new();
    for i in 0..engine.objects().len() {
        out.push(trace.object_colors(i, ray_offset));
    }
    if progress {
        let total = trace.total;
        eprintln!("\rreference: {total}/{total} vertices");
    }
    Ok((
        out,
        ReferenceReport {
            rays: trace.rays.load(Ordering::Relaxed),
            seconds: t0.elapsed().as_secs_f64(),
            backend: backend.name().into(),
        },
    ))
}

/// The grounds that occlude as whole planes (`occludes = "plane"`), where they are now.
fn whole_planes(engine: &Engine) -> Vec<PlanarOccluder> {
    engine
        .objects()
        .iter()
        .filter_map(|o| match &o.kind {
            ObjectKind::Ground { occluder } if occluder.is_unbounded() => {
                Some(occluder.rotated(o.rotation).translated(o.translation))
            }
            _ => None,
        })
        .collect()
}

/// All objects' triangles where they are now, in one occluder.
fn scene_occluder(engine: &Engine, backend: Backend) -> Result<Box<dyn Occluder>, BuildError> {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for o in engine.objects() {
        let base = positions.len() as u32;
        positions.extend(o.world_positions());
        triangles.extend(
            o.mesh
                .triangles
                .iter()
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    Ok(viscut_trace::build(backend, &positions, &triangles)?)
}

/// One reference run: what every vertex is traced and shaded with, and the counts.
struct Tracing<'a> {
    tree: &'a DirectionTree,
    /// Every object where it is now.
    objects: &'a [Object],
    occ: &'a dyn Occluder,
    /// Grounds that occlude as whole planes (`occludes = "plane"`), where they are now:
    /// the traced triangles hold only their drawn squares.
    planes: Vec<PlanarOccluder>,
    ctx: &'a ShadeContext<'a>,
    eye: Vec3,
    rays: AtomicU64,
    total: usize,
    done: AtomicU64,
    progress: bool,
}

/// The object whose vertices are traced, and the ray offset ε of its size.
struct TracedObject<'a> {
    o: &'a Object,
    /// Its index in the scene.
    index: usize,
    eps: f32,
    /// Whether it is a ground: a plane, which rays leaving its upper side cannot meet,
    /// so that they need no t_near beyond rounding.
    planar: bool,
    /// Its material and per-vertex albedo.
    shading: VertexShading<'a>,
}

/// Per-thread buffers of [`Tracing::vertex_color`]: the directions traced, their leaf
/// slots, their hits, and the visibility-cosine of every leaf.
type Scratch = (Vec<Vec3>, Vec<u32>, Vec<bool>, Vec<f32>);

/// Empty buffers for `tree`'s leaves.
fn new_scratch(tree: &DirectionTree) -> Scratch {
    (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        vec![0.0; tree.leaf_count()],
    )
}

impl Tracing<'_> {
    /// The reference colours of object `i`'s vertices.
    fn object_colors(&self, i: usize, ray_offset: f32) -> Vec<Vec3> {
        let o = &self.objects[i];
        let radius = o.mesh.bounding_sphere().1;
        let at = TracedObject {
            o,
            index: i,
            eps: ray_offset * radius,
            planar: o.is_ground(),
            shading: o.vertex_shading(),
        };
        (0..o.mesh.positions.len())
            .into_par_iter()
            .map_init(
                || new_scratch(self.tree),
                |scratch, v| self.vertex_color(&at, scratch, v),
            )
            .collect()
    }

    /// The origin's offset along `n` and the t_near of the rays from `x` (see the
    /// module docs): (ε, ε) where the segment x → x + 2εn is clear of triangles, else
    /// half and a quarter of the longest clear segment found by halving. Grounds that
    /// occlude as planes test their plane from `x` itself and need no offset.
    fn offset_at(&self, x: Vec3, n: Vec3, eps: f32) -> (f32, f32) {
        let own = 0.01 * eps;
        let clear = |len: f32| {
            let mut hit = [false];
            let ray = Ray {
                origin: x,
                dir: n,
                tnear: own,
                tfar: len,
            };
            self.occ.occluded(&[ray], &mut hit);
            self.rays.fetch_add(1, Ordering::Relaxed);
            !hit[0]
        };
        // Clear for twice the offset: the origin then keeps at least ε from what lies
        // beyond, so that no hit falls inside t_near.
        if clear(2.0 * eps) {
            return (eps, eps);
        }
        let mut len = eps;
        while len > 2.0 * own {
            len *= 0.5;
            if clear(len) {
                return (0.5 * len, 0.25 * len);
            }
        }
        (0.5 * own, 0.25 * own)
    }

    /// Traces all leaf directions above vertex `v` and shades the leaves.
    #[inline]
    fn vertex_color(&self, at: &TracedObject, scratch: &mut Scratch, v: usize) -> Vec3 {
        let o = at.o;
        let n = o.world_normal(v);
        // A vertex on a ground's plane is taken on its object's side of it, as the
        // engine takes it (`off_ground_planes`).
        let x = off_ground_planes(self.objects, at.index, o.to_world(o.mesh.positions[v]));
        self.visible_leaves((x, n), at, None, scratch);
        let d = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.progress && d.is_multiple_of(4096) {
            eprint!("\rreference: {d}/{total} vertices", total = self.total);
        }
        let wo = (self.eye - x).normalize_or(n);
        at.shading
            .color(v, |b| self.ctx.shade_leaves(&scratch.3, b, n, wo))
    }

    /// Fills the leaf values of `scratch` with Ṽ = V · max(0, n·ω) at every leaf for the
    /// point x with normal n (`at`): each direction above x is traced from the offset
    /// origin (`offset_at`, with `at`'s ray offset; ε/100 above a ground's point, with
    /// t_near ε/100), or only those within one of `cones`
    /// ((axis, cosine of the half-angle): the directions that may hit something) when
    /// given, the others counted visible; grounds that occlude as planes test their
    /// plane.
    fn visible_leaves(
        &self,
        (x, n): (Vec3, Vec3),
        at: &TracedObject,
        cones: Option<&[(Vec3, f32)]>,
        scratch: &mut Scratch,
    ) {
        let (dirs, slots, hits, f) = scratch;
        dirs.clear();
        slots.clear();
        for (s, d) in self.tree.leaf_dirs().iter().enumerate() {
            let c = n.dot(*d);
            f[s] = c.max(0.0);
            if c <= 0.0 {
                continue;
            }
            if self.planes.iter().any(|pl| pl.blocks(x, *d)) {
                f[s] = 0.0;
            } else if cones.is_none_or(|cs| cs.iter().any(|(a, cm)| a.dot(*d) >= *cm)) {
                dirs.push(*d);
                slots.push(s as u32);
            }
        }
        if dirs.is_empty() {
            return;
        }
        hits.resize(dirs.len(), false);
        // A ground's own triangles lie in its plane, out of reach of rays that leave its
        // upper side, so its rays need an offset and a t_near of rounding only. One as
        // long as ε would skip any surface the origin lies inside of or next to (a leg
        // standing on the ground, whose faces pass within ε of a ground vertex), and
        // lift the origin out of the thin wedge of air under a rounded rim resting on
        // the ground, through which a low sun reaches points of the plane itself.
        let (offset, tnear) = if at.planar {
            (0.01 * at.eps, 0.01 * at.eps)
        } else {
            self.offset_at(x, n, at.eps)
        };
        self.occ.occluded_from(x + n * offset, dirs, tnear, hits);
        self.rays.fetch_add(dirs.len() as u64, Ordering::Relaxed);
        for (&s, &h) in slots.iter().zip(hits.iter()) {
            if h {
                f[s as usize] = 0.0;
            }
        }
    }
}
