//! Built-in objects, made procedurally so that the program needs no file.
//!
//! - [`teapot`]: the Newell teapot, its 32 bicubic Bézier patches evaluated on an
//!   s × s grid each, welded along shared patch edges, turned Y up.
//! - [`icosphere`]: a sphere from a subdivided icosahedron (even vertex spacing).
//! - [`ground`]: a square grid in the plane y = 0, normals up.

use glam::Vec3;

use crate::teapot_data::{CONTROL_POINTS, PATCHES};
use crate::{LoadOptions, Mesh, Raw, Weld, build};

fn bernstein(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

/// The Newell teapot with `segments` × `segments` quads per patch, Y up, in Newell's
/// units (about 6.4 wide and 3.15 high, base on y = 0).
pub fn teapot(segments: u32) -> Mesh {
    let s = segments.max(1) as usize;
    let mut raw = Raw::default();
    for patch in PATCHES.iter() {
        let first = raw.positions.len() as u64;
        for i in 0..=s {
            let bu = bernstein(i as f32 / s as f32);
            for j in 0..=s {
                let bv = bernstein(j as f32 / s as f32);
                let mut p = Vec3::ZERO;
                for r in 0..4 {
                    for c in 0..4 {
                        p +=
                            Vec3::from(CONTROL_POINTS[patch[r * 4 + c] as usize]) * (bu[r] * bv[c]);
                    }
                }
                // Z up → Y up: (x, y, z) ↦ (x, z, −y), a rotation.
                raw.positions.push([p.x as f64, p.z as f64, -p.y as f64]);
            }
        }
        let at = |i: usize, j: usize| first + (i * (s + 1) + j) as u64;
        for i in 0..s {
            for j in 0..s {
                raw.triangles
                    .push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
                raw.triangles
                    .push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
    }
    let opts = LoadOptions {
        weld: Weld::Tolerance(1e-6),
        ..LoadOptions::default()
    };
    let mut mesh = build(raw, &opts).expect("the teapot data is valid").mesh;
    // Orient outwards: the enclosed signed volume must be positive.
    let vol: f32 = mesh
        .triangles
        .iter()
        .map(|t| {
            let (a, b, c) = (
                mesh.positions[t[0] as usize],
                mesh.positions[t[1] as usize],
                mesh.positions[t[2] as usize],
            );
            a.dot(b.cross(c))
        })
        .sum();
    if vol < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
        for n in &mut mesh.normals {
            *n = -*n;
        }
    }
    mesh
}

/// A sphere of `radius` centred at the origin: an icosahedron subdivided
/// `subdivisions` times (10·4^k + 2 vertices).
pub fn icosphere(radius: f32, subdivisions: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut v: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vec3::from(*p).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::with_capacity(f.len() * 4);
        let mut midpoint = |a: u32, b: u32, v: &mut Vec<Vec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push((v[a as usize] + v[b as usize]).normalize());
                v.len() as u32 - 1
            })
        };
        for [a, b, c] in f {
            let ab = midpoint(a, b, &mut v);
            let bc = midpoint(b, c, &mut v);
            let ca = midpoint(c, a, &mut v);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    let normals = v.clone();
    Mesh {
        positions: v.into_iter().map(|p| p * radius).collect(),
        normals,
        triangles: f,
    }
}

/// A `size` × `size` square grid of `resolution` × `resolution` vertices in the plane
/// y = 0, centred at the origin, normals +Y.
pub fn ground(size: f32, resolution: u32) -> Mesh {
    let r = resolution.max(2) as usize;
    let mut positions = Vec::with_capacity(r * r);
    for i in 0..r {
        for j in 0..r {
            let x = -size / 2.0 + size * i as f32 / (r - 1) as f32;
            let z = -size / 2.0 + size * j as f32 / (r - 1) as f32;
            positions.push(Vec3::new(x, 0.0, z));
        }
    }
    let mut triangles = Vec::with_capacity(2 * (r - 1) * (r - 1));
    let at = |i: usize, j: usize| (i * r + j) as u32;
    for i in 0..r - 1 {
        for j in 0..r - 1 {
            triangles.push([at(i, j), at(i, j + 1), at(i + 1, j)]);
            triangles.push([at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)]);
        }
    }
    Mesh {
        normals: vec![Vec3::Y; positions.len()],
        positions,
        triangles,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn consistent(m: &Mesh) -> usize {
        // Directed edges used twice mean two faces disagree on orientation.
        let mut seen: HashMap<(u32, u32), u32> = HashMap::new();
        for t in &m.triangles {
            for k in 0..3 {
                *seen.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        seen.values().filter(|&&c| c > 1).count()
    }

    #[test]
    fn teapot_is_welded_and_outward() {
        let m = teapot(8);
        assert!(
            m.positions.len() > 1500 && m.positions.len() < 32 * 81,
            "{}",
            m.positions.len()
        );
        assert_eq!(consistent(&m), 0);
        let (lo, hi) = m.bounds();
        assert!(lo.y.abs() < 1e-4 && (hi.y - 3.15).abs() < 1e-3, "{lo} {hi}");
        // The side of the body faces away from the axis.
        let (i, p) = m
            .positions
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.z.total_cmp(&b.1.z))
            .unwrap();
        assert!(m.normals[i].z > 0.5, "{p} {}", m.normals[i]);
    }

    #[test]
    fn ground_faces_up() {
        let g = ground(4.0, 5);
        for t in &g.triangles {
            let (a, b, c) = (
                g.positions[t[0] as usize],
                g.positions[t[1] as usize],
                g.positions[t[2] as usize],
            );
            assert!((b - a).cross(c - a).y > 0.0);
        }
        assert_eq!(g.positions.len(), 25);
    }

    #[test]
    fn icosphere_is_round() {
        let s = icosphere(2.0, 3);
        assert_eq!(s.positions.len(), 642);
        assert!(s.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
        assert_eq!(consistent(&s), 0);
        assert!((s.area() - 16.0 * std::f32::consts::PI).abs() < 1.0);
    }
}
