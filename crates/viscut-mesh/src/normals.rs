//! Smooth vertex normals from face normals, weighted by corner angle or face area.

use glam::Vec3;

/// How vertex normals are made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NormalMode {
    /// Face normals weighted by the corner angle at the vertex.
    #[default]
    Angle,
    /// Face normals weighted by face area.
    Area,
    /// The file's normals, where every vertex has one.
    File,
}

viscut_choice::choices! {
    NormalMode, "normal mode", String, |m| m;
    Angle => "angle",
    Area => "area",
    File => "file",
}

/// Smooth normals. A vertex whose weighted face normals cancel — their sum is below
/// 10⁻⁶ of the weights, as where two faces of opposite orientation meet — has no
/// defined normal: it gets the normal of its largest face, and one warning names how
/// many vertices did and the first of them.
pub(crate) fn smooth(
    p: &[Vec3],
    tris: &[[u32; 3]],
    mode: NormalMode,
    warnings: &mut Vec<String>,
) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; p.len()];
    let mut weights = vec![0.0f32; p.len()];
    let mut largest = vec![(0.0f32, Vec3::Y); p.len()];
    for t in tris {
        let v = [p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]];
        let cross = (v[1] - v[0]).cross(v[2] - v[0]);
        let area = cross.length();
        if area == 0.0 {
            continue;
        }
        let n = cross / area;
        for k in 0..3 {
            let w = match mode {
                NormalMode::Area => area,
                _ => {
                    let (e1, e2) = (
                        (v[(k + 1) % 3] - v[k]).normalize_or_zero(),
                        (v[(k + 2) % 3] - v[k]).normalize_or_zero(),
                    );
                    e1.dot(e2).clamp(-1.0, 1.0).acos()
                }
            };
            let i = t[k] as usize;
            acc[i] += n * w;
            weights[i] += w;
            if area > largest[i].0 {
                largest[i] = (area, n);
            }
        }
    }
    let mut cancelled = Vec::new();
    let normals = (0..p.len())
        .map(|i| match acc[i].try_normalize() {
            Some(n) if acc[i].length() > 1e-6 * weights[i] => n,
            _ => {
                cancelled.push(i);
                largest[i].1
            }
        })
        .collect();
    if let Some(first) = cancelled.first() {
        warnings.push(format!(
            "{} vertices have face normals that cancel (faces of opposite orientation meet there), vertex {first} the first; each takes the normal of its largest face",
            cancelled.len()
        ));
    }
    normals
}
