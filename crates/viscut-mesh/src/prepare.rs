//! From what a reader produced to a [`Mesh`]: the checks that refuse a bad mesh
//! (too many vertices, non-finite coordinates, indices out of range, no triangles),
//! the fit (in double precision), the range check (coordinates within
//! ±[`MAX_COORDINATE`], an extent of at least [`MIN_EXTENT`]), then, in this order,
//! welding ([`Weld`]), dropping degenerate triangles, dropping unused vertices, and
//! vertex normals ([`NormalMode`]). Everything skipped or repaired is reported as a
//! warning.
//!
//! The range is what single precision traces and shades without overflow: squared
//! lengths of edge cross products reach (2·10⁸)⁴ ≈ 1.6·10³³ < 3.4·10³⁸, and a mesh
//! 10⁻⁶ across still has triangle areas far above f32's smallest normal number. A mesh
//! outside it is refused with the advice to fit it, which rescales in f64 first.

use glam::Vec3;

use crate::{LoadOptions, Loaded, Mesh, MeshErrorKind, NormalMode, Weld, normals, weld};

/// The largest coordinate magnitude accepted (after the fit, if any).
pub const MAX_COORDINATE: f64 = 1e8;
/// The smallest largest-extent of a mesh accepted (after the fit, if any).
pub const MIN_EXTENT: f64 = 1e-6;

/// Raw geometry as a reader produces it, before checking.
#[derive(Clone, Debug, Default)]
pub(crate) struct Raw {
    /// Vertex positions.
    pub positions: Vec<[f64; 3]>,
    /// The file's vertex normals, if it has them for every vertex.
    pub normals: Option<Vec<[f32; 3]>>,
    /// A linear RGB albedo per vertex (glTF: base-colour texture times `COLOR_0`),
    /// if the file has one for every vertex.
    pub albedo: Option<Vec<[f32; 3]>>,
    /// Triangles, as the file's indices.
    pub triangles: Vec<[u64; 3]>,
    /// What the reader skipped or repaired.
    pub warnings: Vec<String>,
}

/// Geometry being prepared, with the warnings so far.
struct Prepared {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    /// The file's normals, kept only when they are to be used.
    file_normals: Option<Vec<[f32; 3]>>,
    /// The file's per-vertex albedo.
    albedo: Option<Vec<[f32; 3]>>,
    warnings: Vec<String>,
}

/// Checks raw geometry, drops degenerate triangles and unused vertices, welds and
/// computes normals.
pub(crate) fn build(mut raw: Raw, options: &LoadOptions) -> Result<Loaded, MeshErrorKind> {
    check(&raw)?;
    let used = used_vertices(&raw);
    if let Some(size) = options.fit {
        fit(&mut raw, &used, size);
    }
    check_range(&raw, &used)?;
    let mut g = Prepared::new(raw, options.normals);
    if let Weld::Tolerance(tol) = options.weld {
        g.weld(tol);
    }
    g.drop_degenerate()?;
    g.drop_unused();
    Ok(g.finish(options.normals))
}

/// Refuses what cannot be made into a mesh.
fn check(raw: &Raw) -> Result<(), MeshErrorKind> {
    let count = raw.positions.len();
    crate::MeshLimits {
        max_vertices: u32::MAX as u64,
        max_triangles: u64::MAX,
    }
    .check_vertices(count as u64)?;
    if let Some(i) = raw
        .positions
        .iter()
        .position(|p| p.iter().any(|c| !c.is_finite()))
    {
        return Err(MeshErrorKind::NonFinite(i));
    }
    for (t, tri) in raw.triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i >= count as u64) {
            return Err(MeshErrorKind::IndexOutOfRange {
                triangle: t,
                index,
                count,
            });
        }
    }
    if raw.triangles.is_empty() {
        return Err(MeshErrorKind::NoTriangles(""));
    }
    Ok(())
}

/// Which vertices a triangle uses (indices are checked).
fn used_vertices(raw: &Raw) -> Vec<bool> {
    let mut used = vec![false; raw.positions.len()];
    for t in &raw.triangles {
        for &i in t {
            used[i as usize] = true;
        }
    }
    used
}

/// Bounds (min, max) of the used vertices, halved so that their difference cannot
/// overflow.
fn half_bounds(raw: &Raw, used: &[bool]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (p, _) in raw.positions.iter().zip(used).filter(|(_, u)| **u) {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k] * 0.5);
            hi[k] = hi[k].max(p[k] * 0.5);
        }
    }
    (lo, hi)
}

/// [`Mesh::fit`] in double precision, before anything is rounded to f32: largest
/// extent `size`, lowest point on y = 0, centred in x and z.
fn fit(raw: &mut Raw, used: &[bool], size: f64) {
    let (lo, hi) = half_bounds(raw, used);
    let half_ext = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    // Halves throughout: (p/2 − shift/2) · (size / ext · 2) cannot overflow.
    let s = if half_ext > 0.0 { size / half_ext } else { 2.0 };
    let shift = [(lo[0] + hi[0]) * 0.5, lo[1], (lo[2] + hi[2]) * 0.5];
    for p in &mut raw.positions {
        for k in 0..3 {
            p[k] = (p[k] * 0.5 - shift[k]) * s;
        }
    }
}

/// Refuses coordinates single precision cannot trace, and meshes too small for it.
fn check_range(raw: &Raw, used: &[bool]) -> Result<(), MeshErrorKind> {
    for (i, p) in raw.positions.iter().enumerate() {
        if used[i]
            && let Some(&value) = p.iter().find(|c| c.abs() > MAX_COORDINATE)
        {
            return Err(MeshErrorKind::CoordinateRange { vertex: i, value });
        }
    }
    let (lo, hi) = half_bounds(raw, used);
    let extent = 2.0 * (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if extent > 0.0 && extent < MIN_EXTENT {
        return Err(MeshErrorKind::TooSmall { extent });
    }
    Ok(())
}

impl Prepared {
    /// Checked raw geometry in f32 and 32-bit indices.
    fn new(raw: Raw, mode: NormalMode) -> Self {
        let count = raw.positions.len();
        let positions: Vec<Vec3> = raw
            .positions
            .iter()
            .map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32))
            .collect();
        let triangles: Vec<[u32; 3]> = raw
            .triangles
            .iter()
            .map(|t| [t[0] as u32, t[1] as u32, t[2] as u32])
            .collect();
        let file_normals = raw
            .normals
            .filter(|n| n.len() == count && mode == NormalMode::File);
        let albedo = raw.albedo.filter(|a| a.len() == count);
        Self {
            positions,
            triangles,
            file_normals,
            albedo,
            warnings: raw.warnings,
        }
    }

    /// Merges vertices closer than `tol` of the bounding-box diagonal.
    fn weld(&mut self, tol: f32) {
        let (lo, hi) = bounds(&self.positions);
        let eps = tol * (hi - lo).length();
        let (map, kept) = weld::weld(&self.positions, eps);
        let merged = self.positions.len() - kept.len();
        if merged > 0 {
            self.warnings
                .push(format!("welded {merged} duplicated vertices"));
        }
        for t in &mut self.triangles {
            for i in t.iter_mut() {
                *i = map[*i as usize];
            }
        }
        self.file_normals = self
            .file_normals
            .take()
            .map(|n| kept.iter().map(|&k| n[k as usize]).collect());
        // A welded vertex takes the mean albedo of the vertices it replaces (a texture
        // seam's copies of a vertex differ only in their texture coordinates).
        self.albedo = self.albedo.take().map(|a| {
            let mut sum = vec![([0.0f64; 3], 0u32); kept.len()];
            for (old, &new) in map.iter().enumerate() {
                let s = &mut sum[new as usize];
                for c in 0..3 {
                    s.0[c] += f64::from(a[old][c]);
                }
                s.1 += 1;
            }
            sum.iter()
                .map(|(s, n)| s.map(|c| (c / f64::from(*n)) as f32))
                .collect()
        });
        self.positions = kept.iter().map(|&k| self.positions[k as usize]).collect();
    }

    /// Drops triangles with a repeated vertex or no area; refuses a mesh left empty.
    fn drop_degenerate(&mut self) -> Result<(), MeshErrorKind> {
        let positions = &self.positions;
        let before = self.triangles.len();
        self.triangles.retain(|t| {
            let (a, b, c) = (
                positions[t[0] as usize],
                positions[t[1] as usize],
                positions[t[2] as usize],
            );
            t[0] != t[1]
                && t[1] != t[2]
                && t[0] != t[2]
                && (b - a).cross(c - a).length_squared() > 0.0
        });
        if self.triangles.len() < before {
            self.warnings.push(format!(
                "skipped {} degenerate triangles",
                before - self.triangles.len()
            ));
        }
        if self.triangles.is_empty() {
            return Err(MeshErrorKind::NoTriangles(" (all are degenerate)"));
        }
        Ok(())
    }

    /// Drops vertices no triangle uses: they would get cuts and no normal.
    fn drop_unused(&mut self) {
        let mut used = vec![false; self.positions.len()];
        for t in &self.triangles {
            for &i in t {
                used[i as usize] = true;
            }
        }
        let order: Vec<u32> = (0..self.positions.len() as u32)
            .filter(|&i| used[i as usize])
            .collect();
        if order.len() < self.positions.len() {
            self.warnings.push(format!(
                "dropped {} unused vertices",
                self.positions.len() - order.len()
            ));
        }
        let mut remap = vec![u32::MAX; self.positions.len()];
        for (new, &old) in order.iter().enumerate() {
            remap[old as usize] = new as u32;
        }
        for t in &mut self.triangles {
            for i in t.iter_mut() {
                *i = remap[*i as usize];
            }
        }
        self.positions = order.iter().map(|&o| self.positions[o as usize]).collect();
        self.file_normals = self
            .file_normals
            .take()
            .map(|n| order.iter().map(|&o| n[o as usize]).collect::<Vec<_>>());
        self.albedo = self
            .albedo
            .take()
            .map(|a| order.iter().map(|&o| a[o as usize]).collect::<Vec<_>>());
    }

    /// The mesh with its vertex normals: the file's when asked for and usable,
    /// smooth ones otherwise.
    fn finish(mut self, mode: NormalMode) -> Loaded {
        let (positions, triangles) = (&self.positions, &self.triangles);
        let normals = match (mode, self.file_normals.take()) {
            (NormalMode::File, Some(n)) => {
                let n: Vec<Vec3> = n
                    .iter()
                    .map(|v| Vec3::from(*v).normalize_or_zero())
                    .collect();
                if n.iter().any(|v| *v == Vec3::ZERO || !v.is_finite()) {
                    self.warnings
                        .push("file normals are degenerate; using angle-weighted normals".into());
                    normals::smooth(positions, triangles, NormalMode::Angle, &mut self.warnings)
                } else {
                    n
                }
            }
            (NormalMode::File, None) => {
                self.warnings.push(
                    "file has no normals for every vertex; using angle-weighted normals".into(),
                );
                normals::smooth(positions, triangles, NormalMode::Angle, &mut self.warnings)
            }
            (mode, _) => normals::smooth(positions, triangles, mode, &mut self.warnings),
        };
        Loaded {
            mesh: Mesh {
                positions: self.positions,
                normals,
                triangles: self.triangles,
            },
            albedo: self.albedo.map(|a| a.into_iter().map(Vec3::from).collect()),
            warnings: self.warnings,
        }
    }
}

/// Axis-aligned bounds (min, max) of points.
pub(crate) fn bounds(p: &[Vec3]) -> (Vec3, Vec3) {
    p.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles of a unit square, a repeated corner, a degenerate triangle and an
    /// unused vertex.
    fn square() -> Raw {
        Raw {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 0.0, 1.0],
                [0.0, 0.0, 1.0],
                [1.0, 0.0, 1.0],
                [5.0, 5.0, 5.0],
            ],
            normals: None,
            albedo: None,
            triangles: vec![[0, 2, 1], [0, 3, 4], [0, 1, 1]],
            warnings: Vec::new(),
        }
    }

    #[test]
    fn preparation_repairs_and_reports() {
        let options = LoadOptions {
            weld: Weld::Tolerance(1e-6),
            ..LoadOptions::default()
        };
        let l = build(square(), &options).unwrap();
        assert_eq!(l.mesh.positions.len(), 4);
        assert_eq!(l.mesh.triangles, [[0, 2, 1], [0, 3, 2]]);
        assert!(l.mesh.normals.iter().all(|n| *n == Vec3::Y));
        assert_eq!(
            l.warnings,
            [
                "welded 1 duplicated vertices",
                "skipped 1 degenerate triangles",
                "dropped 1 unused vertices"
            ]
        );
        // Without welding the repeated corner stays, and so does its triangle.
        let l = build(square(), &LoadOptions::default()).unwrap();
        assert_eq!(l.mesh.positions.len(), 5);
        assert_eq!(l.warnings.len(), 2);
    }

    #[test]
    fn bad_geometry_is_refused_in_order() {
        let mut r = square();
        r.triangles.push([0, 1, 6]);
        assert!(matches!(
            build(r.clone(), &LoadOptions::default()),
            Err(MeshErrorKind::IndexOutOfRange {
                triangle: 3,
                index: 6,
                count: 6
            })
        ));
        r.positions[4][1] = f64::NAN;
        assert!(matches!(
            build(r, &LoadOptions::default()),
            Err(MeshErrorKind::NonFinite(4))
        ));
        let r = Raw {
            triangles: vec![[0, 1, 1]],
            ..square()
        };
        let e = build(r, &LoadOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the mesh has no triangles (all are degenerate)"
        );
        let e = build(Raw::default(), &LoadOptions::default()).unwrap_err();
        assert_eq!(e.to_string(), "the mesh has no triangles");
    }

    #[test]
    fn cancelling_face_normals_are_named_and_replaced() {
        // Vertex 2 lies only on a face and its reverse: its normals cancel.
        let r = Raw {
            positions: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [0.0, 1.0, 0.0],
            ],
            normals: None,
            albedo: None,
            triangles: vec![[0, 2, 1], [0, 1, 2], [0, 1, 3]],
            warnings: Vec::new(),
        };
        let l = build(r, &LoadOptions::default()).unwrap();
        assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
        assert!(
            l.warnings[0].starts_with("1 vertices have face normals that cancel")
                && l.warnings[0].contains("vertex 2 the first"),
            "{:?}",
            l.warnings
        );
        assert!(l.mesh.normals[2].is_normalized());
        assert!(l.mesh.normals[2].y.abs() > 0.99, "a face's normal");
    }

    #[test]
    fn file_normals_are_used_only_when_asked_for_and_whole() {
        let mut r = square();
        r.normals = Some(vec![[0.0, -2.0, 0.0]; 6]);
        let file = LoadOptions {
            normals: NormalMode::File,
            ..LoadOptions::default()
        };
        let l = build(r.clone(), &file).unwrap();
        assert!(
            l.mesh.normals.iter().all(|n| *n == Vec3::NEG_Y),
            "normalised"
        );
        let l = build(r.clone(), &LoadOptions::default()).unwrap();
        assert!(l.mesh.normals.iter().all(|n| *n == Vec3::Y), "smooth");
        r.normals = Some(vec![[0.0, 0.0, 0.0]; 6]);
        let l = build(r.clone(), &file).unwrap();
        assert!(
            l.warnings
                .iter()
                .any(|w| w.starts_with("file normals are degenerate"))
        );
        r.normals = None;
        let l = build(r, &file).unwrap();
        assert!(
            l.warnings
                .iter()
                .any(|w| w.starts_with("file has no normals"))
        );
    }
}
