//! The per-pixel reference (issue 13, "Crisp shadow edges"): the brute-force sum of
//! the vertex reference (the parent module), evaluated at the surface point of every
//! supersample of the image instead of at the vertices,
//!
//! ```text
//!     B(x, ω_o) = Σ_leaves V(x, ω_k) · l_k · max(0, n·ω_k) · f_r(ω_k, ω_o)
//! ```
//!
//! with x, n and the albedo interpolated over the triangle the rasteriser finds there
//! ([`SurfaceSamples`]), so that it covers exactly the samples the engine's image
//! covers. A vertex colour interpolated across a triangle blurs a shadow outline over
//! the triangle; this resolves it per pixel, as a path tracer would.
//!
//! Every direction is traced, except those that cannot hit anything: a ray misses an
//! object whose bounding sphere (padded by 10⁻³ of its radius and the ray offset times
//! it, and by twice the receiving object's ray offset ε, since rays start up to 2ε off
//! the surface) it misses, and a ground's own plane never occludes a point on it, so from a ground
//! point only the directions into the other objects' spheres are traced (a few
//! percent of the hemisphere beside a small object), the rest counted visible. The
//! result is the same as tracing them all (`culling_changes_nothing` checks it).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::light::LightTree;
use viscut_core::shade::ShadeContext;
use viscut_core::tree::DirectionTree;
use viscut_render::camera::Camera;
use viscut_render::engine::{Engine, off_ground_planes};
use viscut_render::raster::{HdrImage, ImageSize, SurfaceSamples, downsample};

use super::{ReferenceOptions, ReferenceReport, Scratch, TracedObject, Tracing};
use crate::BuildError;

/// A per-pixel reference image and the surfaces it shaded.
pub struct PixelReference {
    /// The image (linear RGB).
    pub image: HdrImage,
    /// What each supersample showed.
    pub surfaces: SurfaceSamples,
    /// What the run did.
    pub report: ReferenceReport,
}

/// Whether a ray from a surface point is traced towards other objects' bounding
/// spheres only (the default), or in every direction (for tests).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Culling {
    /// Directions into no object's bounding sphere are not traced: they hit nothing.
    #[default]
    Spheres,
    /// Every direction above the surface is traced.
    Off,
}

/// The per-pixel reference of the engine's scene as it is now, seen by `camera` in an
/// image of `size` (`view`; every supersample shaded), over the directions of `dirs`
/// (the engine's tree and light tree, or a [`super::FinerDirections`]).
pub fn reference_image(
    engine: &Engine,
    view: (&Camera, ImageSize),
    opts: &ReferenceOptions,
    dirs: (&DirectionTree, &LightTree),
    culling: Culling,
) -> Result<PixelReference, BuildError> {
    let t0 = Instant::now();
    let (camera, size) = view;
    let surfaces = SurfaceSamples::of(engine, camera, size);
    let occ = super::scene_occluder(engine, opts.backend)?;
    let (tree, light) = dirs;
    let ctx = ShadeContext::new(light, tree.node_dirs(), false);
    let covered = surfaces.objects.iter().filter(|o| o.is_some()).count();
    let trace = Tracing {
        tree,
        objects: engine.objects(),
        occ: &*occ,
        planes: super::whole_planes(engine),
        ctx: &ctx,
        eye: camera.position,
        rays: AtomicU64::new(0),
        total: covered,
        done: AtomicU64::new(0),
        progress: false,
    };
    let spheres = bounding_spheres(engine, opts.ray_offset);
    let traced: Vec<TracedObject> = engine
        .objects()
        .iter()
        .enumerate()
        .map(|(i, o)| TracedObject {
            o,
            index: i,
            eps: opts.ray_offset * o.mesh.bounding_sphere().1,
            planar: o.is_ground(),
            shading: o.vertex_shading(),
        })
        .collect();
    let progress = Progress::new(opts.progress, covered, t0);
    let colors: Vec<[f32; 3]> = (0..surfaces.objects.len())
        .into_par_iter()
        .map_init(
            || super::new_scratch(tree),
            |scratch, j| match surfaces.objects[j] {
                None => surfaces.background[j],
                Some(i) => {
                    let point = SurfacePoint {
                        x: surfaces.positions[j],
                        n: surfaces.normals[j],
                        albedo: surfaces.albedo[j],
                    };
                    let cull = (culling == Culling::Spheres).then_some(&spheres[..]);
                    let c = trace.point_color(&traced[i], point, cull, scratch);
                    progress.tick();
                    c.to_array()
                }
            },
        )
        .collect();
    progress.finish();
    let (w, h) = surfaces.image_size();
    let image = downsample(&colors, w, h, surfaces.samples);
    Ok(PixelReference {
        image,
        surfaces,
        report: ReferenceReport {
            rays: trace.rays.load(Ordering::Relaxed),
            seconds: t0.elapsed().as_secs_f64(),
            backend: opts.backend.name().into(),
        },
    })
}

/// A surface point to shade.
#[derive(Clone, Copy)]
struct SurfacePoint {
    x: Vec3,
    n: Vec3,
    albedo: Vec3,
}

/// An object's world bounding sphere, padded, and whether it is a ground (which never
/// occludes a point on itself).
#[derive(Clone, Copy)]
struct Bound {
    centre: Vec3,
    radius: f32,
    ground: bool,
}

/// Every object's [`Bound`] where it is now: its mesh's bounding sphere, padded by 10⁻³
/// of its radius and the ray offset.
fn bounding_spheres(engine: &Engine, ray_offset: f32) -> Vec<Bound> {
    engine
        .objects()
        .iter()
        .map(|o| {
            let (c, r) = o.mesh.bounding_sphere();
            Bound {
                centre: o.to_world(c),
                radius: r * (1.0 + 1e-3 + ray_offset),
                ground: o.is_ground(),
            }
        })
        .collect()
}

impl Tracing<'_> {
    /// The reference colour of a surface point of `at`: every leaf direction above it
    /// traced (those that may hit something, with `cull`), the leaves shaded.
    fn point_color(
        &self,
        at: &TracedObject,
        p: SurfacePoint,
        cull: Option<&[Bound]>,
        scratch: &mut Scratch,
    ) -> Vec3 {
        let n = p.n;
        let x = off_ground_planes(self.objects, at.index, p.x);
        // The cones of directions from x into each sphere that may occlude it: (axis,
        // cosine of the half-angle); a sphere holding x takes every direction.
        let cones: Option<Vec<(Vec3, f32)>> = cull.map(|bounds| {
            bounds
                .iter()
                .enumerate()
                .filter(|(k, b)| !(b.ground && *k == at.index))
                .map(|(_, b)| {
                    let d = b.centre - x;
                    let dist = d.length();
                    // The rays start up to 2ε along n from x.
                    let radius = b.radius + 2.0 * at.eps;
                    if dist <= radius {
                        (Vec3::Z, -2.0)
                    } else {
                        let s = radius / dist;
                        (d / dist, (1.0 - s * s).max(0.0).sqrt())
                    }
                })
                .collect()
        });
        self.visible_leaves((x, n), at, cones.as_deref(), scratch);
        let wo = (self.eye - x).normalize_or(n);
        at.shading
            .color_at(p.albedo, |b| self.ctx.shade_leaves(&scratch.3, b, n, wo))
    }
}

/// A count of shaded samples on standard error, with the time left.
struct Progress {
    on: bool,
    total: usize,
    done: AtomicU64,
    start: Instant,
}

impl Progress {
    fn new(on: bool, total: usize, start: Instant) -> Self {
        Self {
            on,
            total,
            done: AtomicU64::new(0),
            start,
        }
    }

    fn tick(&self) {
        let d = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.on && d.is_multiple_of(8192) {
            let t = self.start.elapsed().as_secs_f64();
            let left = t / d as f64 * (self.total as f64 - d as f64);
            eprint!(
                "\rreference: {d}/{} surface samples, {left:.0} s left   ",
                self.total
            );
        }
    }

    fn finish(&self) {
        if self.on {
            eprintln!(
                "\rreference: {0}/{0} surface samples                    ",
                self.total
            );
        }
    }
}
