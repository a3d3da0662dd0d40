//! The brute-force reference: with the objects where they are now, trace all N
//! directions from every vertex against the whole scene and shade every leaf direction
//! with the same BRDF and light tree. It is the method's own discretisation without
//! cuts and without field interpolation, so the difference to the engine's colours is
//! exactly what the cuts and fields cost.
//!
//! Rays leave a vertex as in precomputation: from x + εn with t_near = ε, ε the ray
//! offset times the bounding radius of the vertex's object.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::shade::ShadeContext;
use viscut_trace::Backend;

use crate::RenderError;
use crate::engine::{Engine, ObjectKind};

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

/// Reference vertex colours of every object for a viewer at `eye`.
pub fn reference_colors(
    engine: &Engine,
    eye: Vec3,
    backend: Backend,
    ray_offset: f32,
    progress: bool,
) -> Result<(Vec<Vec<Vec3>>, ReferenceReport), RenderError> {
    let t0 = Instant::now();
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
    let occ = viscut_trace::build(backend, &positions, &triangles)?;
    let tree = engine.tree();
    let ctx = ShadeContext {
        light: engine.light(),
        node_dirs: tree.node_dirs(),
        cosine: false,
    };
    let rays = AtomicU64::new(0);
    let total: usize = engine.vertex_count();
    let done = AtomicU64::new(0);
    let mut out = Vec::new();
    for o in engine.objects() {
        let radius = o.mesh.bounding_sphere().1;
        let eps = ray_offset * radius;
        let is_ground = matches!(o.kind, ObjectKind::Ground { .. });
        let colors: Vec<Vec3> = (0..o.mesh.positions.len())
            .into_par_iter()
            .map_init(
                || {
                    (
                        Vec::<Vec3>::new(),
                        Vec::<u32>::new(),
                        Vec::<bool>::new(),
                        vec![0.0f32; tree.leaf_count()],
                    )
                },
                |(dirs, slots, hits, f), v| {
                    let n = if is_ground {
                        Vec3::Y
                    } else {
                        o.mesh.normals[v]
                    };
                    let x = o.mesh.positions[v] + o.translation;
                    dirs.clear();
                    slots.clear();
                    for (s, d) in tree.leaf_dirs().iter().enumerate() {
                        let c = n.dot(*d);
                        f[s] = c.max(0.0);
                        if c > 0.0 {
                            dirs.push(*d);
                            slots.push(s as u32);
                        }
                    }
                    hits.resize(dirs.len(), false);
                    occ.occluded_from(x + n * eps, dirs, eps, hits);
                    rays.fetch_add(dirs.len() as u64, Ordering::Relaxed);
                    for (&s, &h) in slots.iter().zip(hits.iter()) {
                        if h {
                            f[s as usize] = 0.0;
                        }
                    }
                    let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if progress && d.is_multiple_of(4096) {
                        eprint!("\rreference: {d}/{total} vertices");
                    }
                    let wo = (eye - x).normalize_or(n);
                    ctx.shade_leaves(f, &o.brdf, n, wo)
                },
            )
            .collect();
        out.push(colors);
    }
    if progress {
        eprintln!("\rreference: {total}/{total} vertices");
    }
    Ok((
        out,
        ReferenceReport {
            rays: rays.load(Ordering::Relaxed),
            seconds: t0.elapsed().as_secs_f64(),
            backend: backend.name().into(),
        },
    ))
}
