//! Cube-face grids projected onto a sphere (see [`crate::field`], "Cube faces" and
//! "Lookup"): face f = 2a + (0 for +, 1 for −) has major axis a, and its cell (i, j) is
//! the direction of (±1, u_i, v_j), u_i = −1 + (2i + 1)/G. Off-face neighbours of a
//! bilinear lookup are mapped to the nearest cell centre of the face they project onto.

use glam::Vec3;

/// Unnormalised point (±1, u_i, v_j) of face f's (possibly extended) grid.
fn face_point_raw(f: usize, i: i64, j: i64, g: usize) -> Vec3 {
    let a = f / 2;
    let sign = if f.is_multiple_of(2) { 1.0 } else { -1.0 };
    let u = -1.0 + (2 * i + 1) as f32 / g as f32;
    let v = -1.0 + (2 * j + 1) as f32 / g as f32;
    let mut p = [0.0f32; 3];
    p[a] = sign;
    p[(a + 1) % 3] = u;
    p[(a + 2) % 3] = v;
    Vec3::from(p)
}

pub(super) fn face_point(f: usize, i: i64, j: i64, g: usize) -> Vec3 {
    face_point_raw(f, i, j, g).normalize()
}

/// Face and continuous (u, v) ∈ [−1, 1]² of a direction.
fn face_uv(d: Vec3) -> (usize, f32, f32) {
    let ad = d.abs();
    let a = if ad.x >= ad.y && ad.x >= ad.z {
        0
    } else if ad.y >= ad.z {
        1
    } else {
        2
    };
    let p = d.to_array();
    let m = p[a];
    let f = 2 * a + usize::from(m < 0.0);
    (f, p[(a + 1) % 3] / m.abs(), p[(a + 2) % 3] / m.abs())
}

/// Cell index within a sphere of the cell centre nearest to direction `d`.
fn nearest_cell(d: Vec3, g: usize) -> u32 {
    let (f, u, v) = face_uv(d);
    let to =
        |t: f32| ((((t + 1.0) * 0.5) * g as f32).floor() as i64).clamp(0, g as i64 - 1) as usize;
    ((f * g + to(v)) * g + to(u)) as u32
}

/// The 4 cell centres around direction `d` and their bilinear weights.
pub(super) fn bilinear(d: Vec3, g: usize) -> ([u32; 4], [f32; 4]) {
    let (f, u, v) = face_uv(d);
    let xg = (u + 1.0) * 0.5 * g as f32 - 0.5;
    let yg = (v + 1.0) * 0.5 * g as f32 - 0.5;
    let (x0, y0) = (xg.floor(), yg.floor());
    let (tx, ty) = (xg - x0, yg - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let mut cells = [0u32; 4];
    let mut w = [0.0f32; 4];
    for (k, (dx, dy)) in [(0, 0), (1, 0), (0, 1), (1, 1)].into_iter().enumerate() {
        let (i, j) = (x0 + dx, y0 + dy);
        cells[k] = if (0..g as i64).contains(&i) && (0..g as i64).contains(&j) {
            ((f * g + j as usize) * g + i as usize) as u32
        } else {
            nearest_cell(face_point_raw(f, i, j, g).normalize(), g)
        };
        w[k] = (if dx == 1 { tx } else { 1.0 - tx }) * (if dy == 1 { ty } else { 1.0 - ty });
    }
    (cells, w)
}
