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

/// Smooth normals; a vertex whose faces cancel gets the normal of its largest face.
pub(crate) fn smooth(p: &[Vec3], tris: &[[u32; 3]], mode: NormalMode) -> Vec<Vec3> {
    let mut acc = vec![Vec3::ZERO; p.len()];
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
            if area > largest[i].0 {
                largest[i] = (area, n);
            }
        }
    }
    acc.iter()
        .zip(&largest)
        .map(|(a, l)| a.try_normalize().unwrap_or(l.1))
        .collect()
}
