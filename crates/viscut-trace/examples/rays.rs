//! Rays per second of each back end and how often they disagree, on a mesh.
//!
//! `cargo run --release -p viscut-trace --features embree --example rays -- MESH [vertices]`
//!
//! Coherent: from each of `vertices` sampled vertices, the N = 32,768 directions above its
//! tangent plane, in the tree's leaf order (what SVCs trace). Incoherent: as many rays with random origins in the
//! bounding box and random directions. Both back ends trace the same rays; every
//! disagreement is counted.

use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use viscut_core::sphere::{RepulsionParams, generate_directions};
use viscut_mesh::{LoadOptions, Mesh, load};
use viscut_trace::{Backend, Occluder, Ray, RayOffset, build};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: rays MESH [vertices]");
    let sample: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(4000);
    let mut m = load(std::path::Path::new(&path), &LoadOptions::default())
        .expect("a mesh")
        .mesh;
    m.fit(1.0);
    let dirs = leaf_directions();
    let (_, r) = m.bounding_sphere();
    let off = RayOffset::for_radius(r);
    let step = (m.positions.len() / sample).max(1);
    let verts: Vec<usize> = (0..m.positions.len()).step_by(step).collect();
    let backends = Backend::available();
    let mut results: Vec<Vec<bool>> = Vec::new();
    println!(
        "{}: {} triangles, {} vertices sampled, {} threads",
        path,
        m.triangles.len(),
        verts.len(),
        rayon::current_num_threads()
    );
    let coherent = Coherent {
        mesh: &m,
        dirs: &dirs,
        verts: &verts,
        offset: off,
    };
    for b in &backends {
        let occ = build(*b, &m.positions, &m.triangles).unwrap();
        let t = Instant::now();
        let hits = coherent.trace(occ.as_ref());
        let s = t.elapsed().as_secs_f64();
        let flat: Vec<bool> = hits.into_iter().flatten().collect();
        println!(
            "  {:6} coherent:   {:.1} Mrays/s ({} rays, {:.2} s)",
            b.name(),
            flat.len() as f64 / s / 1e6,
            flat.len(),
            s
        );
        results.push(flat);
        let rays = incoherent_rays(&m);
        let s = trace_incoherent(occ.as_ref(), &rays);
        println!(
            "  {:6} incoherent: {:.1} Mrays/s ({} rays)",
            b.name(),
            rays.len() as f64 / s / 1e6,
            rays.len()
        );
    }
    if results.len() == 2 {
        let diff = results[0]
            .iter()
            .zip(&results[1])
            .filter(|(a, b)| a != b)
            .count();
        println!(
            "  disagreement: {diff} of {} rays ({:.2e})",
            results[0].len(),
            diff as f64 / results[0].len() as f64
        );
    }
}

/// The N = 32,768 directions in the direction tree's leaf order, as precomputation
/// traces them: consecutive directions are neighbours on the sphere, so Embree's
/// 16-ray packets are coherent.
fn leaf_directions() -> Vec<Vec3> {
    viscut_core::tree::DirectionTree::build(
        &generate_directions(&RepulsionParams::with_log2_n(15)).unwrap(),
        viscut_core::tree::LeafOrdering::MedianSplit,
    )
    .unwrap()
    .leaf_dirs()
    .to_vec()
}

/// Coherent rays: from each sampled vertex, the directions above its tangent plane.
struct Coherent<'a> {
    mesh: &'a Mesh,
    dirs: &'a [Vec3],
    verts: &'a [usize],
    offset: RayOffset,
}

impl Coherent<'_> {
    /// The hits of every sampled vertex's rays, in parallel over vertices.
    fn trace(&self, occ: &dyn Occluder) -> Vec<Vec<bool>> {
        let (m, off) = (self.mesh, self.offset);
        self.verts
            .par_iter()
            .map(|&v| {
                let n = m.normals[v];
                let d: Vec<Vec3> = self
                    .dirs
                    .iter()
                    .copied()
                    .filter(|d| n.dot(*d) > 0.0)
                    .collect();
                let mut h = vec![false; d.len()];
                occ.occluded_from(m.positions[v] + n * off.normal, &d, off.tnear, &mut h);
                h
            })
            .collect()
    }
}

/// 2,000,000 rays with random origins in the mesh's bounding box and random directions
/// (a fixed xorshift sequence).
fn incoherent_rays(m: &Mesh) -> Vec<Ray> {
    let (lo, hi) = m.bounds();
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..2_000_000)
        .map(|_| {
            let o = lo + (hi - lo) * Vec3::new(rnd(), rnd(), rnd());
            let d = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5).normalize_or(Vec3::Y);
            Ray {
                origin: o,
                dir: d,
                tnear: 0.0,
                tfar: f32::INFINITY,
            }
        })
        .collect()
}

/// Seconds to trace `rays` in parallel batches of 4,096.
fn trace_incoherent(occ: &dyn Occluder, rays: &[Ray]) -> f64 {
    let mut out = vec![false; rays.len()];
    let t = Instant::now();
    rays.par_chunks(4096)
        .zip(out.par_chunks_mut(4096))
        .for_each(|(r, o)| occ.occluded(r, o));
    t.elapsed().as_secs_f64()
}
