//! Closed axis-aligned boxes as test meshes: tables on legs, blocks standing on a ground.

use glam::Vec3;

/// The quads of a box over its 8 corners (corner i has x = hi where bit 0 is set, y
/// where bit 1, z where bit 2), counter-clockwise seen from outside.
const QUADS: [[u32; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

/// The boxes [lo, hi] as one mesh: 8 shared corners and 12 outward triangles each.
pub fn boxes(boxes: &[(Vec3, Vec3)]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for &(lo, hi) in boxes {
        let base = p.len() as u32;
        p.extend(
            (0..8).map(|i| {
                Vec3::select(glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0), hi, lo)
            }),
        );
        for q in QUADS {
            t.push([base + q[0], base + q[1], base + q[2]]);
            t.push([base + q[0], base + q[2], base + q[3]]);
        }
    }
    (p, t)
}

/// [`boxes`] as the text of an OBJ file.
pub fn boxes_obj(list: &[(Vec3, Vec3)]) -> String {
    use std::fmt::Write as _;
    let (p, t) = boxes(list);
    let mut s = String::new();
    for v in &p {
        let _ = writeln!(s, "v {} {} {}", v.x, v.y, v.z);
    }
    for f in &t {
        let _ = writeln!(s, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    s
}
