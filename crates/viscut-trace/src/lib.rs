//! # viscut-trace
//!
//! Occlusion (any-hit) ray casting behind one trait, [`Occluder`], for batches of rays:
//! all the directions of a vertex or a field point at once, which is how viscut's
//! precomputation and brute-force reference use it.
//!
//! Two back ends:
//!
//! - [`BvhOccluder`] (always built): a compressed wide BVH (CWBVH) from the pure-Rust
//!   `obvhs` crate, so a plain `cargo build` works on a machine with no system library.
//! - `EmbreeOccluder` (cargo feature `embree`): Intel Embree 3, the industry's CPU ray
//!   tracer, through the `embree3` crate and Debian's `libembree-dev`; rays from one
//!   origin go in packets of 16.
//!
//! Both test the same triangles in f32 and agree ray for ray except for rays that graze
//! an edge or a vertex, where the two intersection tests round differently
//! (`docs/BENCHMARKS.md` reports the rate on the bunny).
//!
//! # Self-hits (choice)
//!
//! Rays leaving a surface point start at `x + ε n` (n the vertex normal) and ignore hits
//! closer than ε ([`RayOffset`]); ε defaults to 10⁻⁴ of the object's bounding radius.
//! The normal offset lifts the origin off the vertex's own triangles, which would
//! otherwise be hit at t ≈ 0 by rounding; the t_near guard handles rays that start inside
//! a thin sliver. Real occlusion at concave vertices (neighbouring faces rising above the
//! tangent plane) is farther than ε and is kept.

mod bvh;
#[cfg(feature = "embree")]
mod embree;

use glam::Vec3;

pub use bvh::BvhOccluder;
#[cfg(feature = "embree")]
pub use embree::EmbreeOccluder;

/// Errors of the ray tracing back ends.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TraceError {
    /// The back end was not compiled in.
    #[error("the {0} back end is not compiled in (rebuild with --features embree)")]
    Unavailable(&'static str),
    /// The back end failed.
    #[error("{backend}: {message}")]
    Backend {
        /// The back end.
        backend: &'static str,
        /// What it said.
        message: String,
    },
    /// The geometry is unusable.
    #[error("invalid geometry: {0}")]
    Geometry(String),
}

/// A ray segment: origin + t · dir for t in [tnear, tfar].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// Nearest t counted.
    pub tnear: f32,
    /// Farthest t counted.
    pub tfar: f32,
}

/// How rays leave a surface point (see the crate docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayOffset {
    /// Offset along the normal.
    pub normal: f32,
    /// Hits nearer than this are ignored.
    pub tnear: f32,
}

impl RayOffset {
    /// The default offset for an object of bounding radius `r`: 10⁻⁴ r.
    pub fn for_radius(r: f32) -> Self {
        Self {
            normal: 1e-4 * r,
            tnear: 1e-4 * r,
        }
    }
}

/// Batched any-hit queries against a fixed set of triangles.
pub trait Occluder: Send + Sync {
    /// The back end's name.
    fn name(&self) -> &'static str;

    /// `out[i]` = whether the ray from `origin` along `dirs[i]` hits a triangle at a
    /// distance in [tnear, ∞).
    fn occluded_from(&self, origin: Vec3, dirs: &[Vec3], tnear: f32, out: &mut [bool]);

    /// `out[i]` = whether `rays[i]` hits a triangle.
    fn occluded(&self, rays: &[Ray], out: &mut [bool]);
}

/// The ray tracing back ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    /// The pure-Rust CWBVH.
    Bvh,
    /// Intel Embree 3.
    Embree,
}

impl Backend {
    /// Back ends compiled into this build.
    pub fn available() -> Vec<Backend> {
        let mut v = vec![Backend::Bvh];
        if cfg!(feature = "embree") {
            v.push(Backend::Embree);
        }
        v
    }

    /// The fastest back end compiled in.
    pub fn best() -> Backend {
        if cfg!(feature = "embree") {
            Backend::Embree
        } else {
            Backend::Bvh
        }
    }
}

viscut_choice::choices! {
    Backend, "ray tracing back end", String, |m| m;
    Bvh => "bvh",
    Embree => "embree",
}

/// Builds an occluder over triangles with the given back end.
pub fn build(
    backend: Backend,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
) -> Result<Box<dyn Occluder>, TraceError> {
    if triangles.is_empty() {
        return Err(TraceError::Geometry("no triangles".into()));
    }
    if let Some(t) = triangles
        .iter()
        .find(|t| t.iter().any(|&i| i as usize >= positions.len()))
    {
        return Err(TraceError::Geometry(format!(
            "triangle {t:?} refers to a missing vertex"
        )));
    }
    match backend {
        Backend::Bvh => Ok(Box::new(BvhOccluder::new(positions, triangles))),
        #[cfg(feature = "embree")]
        Backend::Embree => Ok(Box::new(EmbreeOccluder::new(positions, triangles)?)),
        #[cfg(not(feature = "embree"))]
        Backend::Embree => Err(TraceError::Unavailable("embree")),
    }
}
