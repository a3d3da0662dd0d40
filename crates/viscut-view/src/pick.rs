//! Picking: the nearest object a view ray hits (Möller–Trumbore against every triangle
//! of every draggable object; a few milliseconds for the bunny, once per click).

use glam::Vec3;

use crate::worker::ObjectInfo;

/// Distance along the ray to the nearest hit of triangle (a, b, c), if any.
pub fn ray_triangle(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let e1 = b - a;
    let e2 = c - a;
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0).then_some(t)
}

/// The nearest non-ground object hit by the ray o + t d, with t.
pub fn pick(
    objects: &[ObjectInfo],
    poses: (&[Vec3], &[glam::Quat]),
    o: Vec3,
    d: Vec3,
) -> Option<(usize, f32)> {
    let (translations, rotations) = poses;
    let mut best: Option<(usize, f32)> = None;
    for (i, obj) in objects.iter().enumerate() {
        if obj.is_ground {
            continue;
        }
        let tr = translations.get(i).copied().unwrap_or(obj.translation);
        // The ray in the object frame (a rotation keeps t).
        let inv = rotations.get(i).copied().unwrap_or(obj.rotation).inverse();
        let (ol, dl) = (inv * (o - tr), inv * d);
        let (lo, hi) = obj.mesh.bounds();
        if !ray_box(ol, dl, lo, hi) {
            continue;
        }
        let p = &obj.mesh.positions;
        for t in &obj.mesh.triangles {
            if let Some(h) =
                ray_triangle(ol, dl, p[t[0] as usize], p[t[1] as usize], p[t[2] as usize])
                && best.is_none_or(|b| h < b.1)
            {
                best = Some((i, h));
            }
        }
    }
    best
}

fn ray_box(o: Vec3, d: Vec3, lo: Vec3, hi: Vec3) -> bool {
    let inv = d.recip();
    let (t0, t1) = ((lo - o) * inv, (hi - o) * inv);
    let tmin = t0.min(t1).max_element();
    let tmax = t0.max(t1).min_element();
    tmax >= tmin.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_and_misses() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        assert!(
            (ray_triangle(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z, a, b, c).unwrap() - 1.0).abs() < 1e-6
        );
        assert!(ray_triangle(Vec3::new(0.8, 0.8, 1.0), -Vec3::Z, a, b, c).is_none());
        assert!(ray_triangle(Vec3::new(0.2, 0.2, 1.0), Vec3::Z, a, b, c).is_none());
    }
}
