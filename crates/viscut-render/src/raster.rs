//! A software rasteriser: perspective camera, z-buffer, Gouraud-shaded triangles (vertex
//! colours interpolated perspective-correctly), the environment as background, s × s
//! supersampling.
//!
//! Triangles are clipped against the near plane in clip space (z ≥ 0, glam's depth
//! range), so a ground plane that passes behind the camera draws correctly. Pixel
//! coverage uses edge functions with the top-left rule, so two triangles sharing an
//! edge cover each pixel once. The image is cut into strips of rows rendered in
//! parallel; each strip rasterises only the triangles whose bounds meet it.

use glam::{Vec3, Vec4};
use rayon::prelude::*;
use viscut_core::light::EnvMap;

use crate::camera::Camera;

/// A linear RGB image, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct HdrImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixels.
    pub pixels: Vec<[f32; 3]>,
}

impl HdrImage {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![[0.0; 3]; (width * height) as usize],
        }
    }
}

/// Triangles with world positions and one colour per vertex.
#[derive(Clone, Copy, Debug)]
pub struct DrawMesh<'a> {
    /// World positions.
    pub positions: &'a [Vec3],
    /// Linear RGB per vertex.
    pub colors: &'a [Vec3],
    /// Triangles.
    pub triangles: &'a [[u32; 3]],
}

/// What shows where no triangle is.
#[derive(Clone, Copy, Debug)]
pub enum Background<'a> {
    /// A constant colour.
    Solid([f32; 3]),
    /// The environment map, rotated (radians) and scaled.
    Env(&'a EnvMap, f32, f32),
}

#[derive(Clone, Copy)]
struct Vert {
    clip: Vec4,
    color: Vec3,
}

#[derive(Clone, Copy)]
struct ScreenTri {
    // Screen x, y; depth z/w; 1/w; colour/w.
    p: [[f32; 2]; 3],
    z: [f32; 3],
    iw: [f32; 3],
    c: [Vec3; 3],
    ymin: f32,
    ymax: f32,
}

/// Renders the meshes into a `width` × `height` image.
pub fn rasterise(
    camera: &Camera,
    width: u32,
    height: u32,
    samples: u32,
    scene_radius: f32,
    meshes: &[DrawMesh<'_>],
    background: Background<'_>,
) -> HdrImage {
    let s = samples.max(1);
    let (w, h) = (width * s, height * s);
    let vp = camera.projection(w as f32 / h as f32, scene_radius) * camera.view();
    let mut tris: Vec<ScreenTri> = Vec::new();
    for m in meshes {
        let verts: Vec<Vert> = m
            .positions
            .iter()
            .zip(m.colors)
            .map(|(p, c)| Vert {
                clip: vp * p.extend(1.0),
                color: *c,
            })
            .collect();
        for t in m.triangles {
            let v = [
                verts[t[0] as usize],
                verts[t[1] as usize],
                verts[t[2] as usize],
            ];
            clip_near(v, |a, b, c| {
                if let Some(st) = to_screen([a, b, c], w as f32, h as f32) {
                    tris.push(st);
                }
            });
        }
    }
    // Bin triangles into strips of rows.
    const STRIP: u32 = 16;
    let strips = h.div_ceil(STRIP) as usize;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); strips];
    for (i, t) in tris.iter().enumerate() {
        let a = ((t.ymin.max(0.0) as u32) / STRIP) as usize;
        let b = ((t.ymax.min(h as f32 - 1.0).max(0.0) as u32) / STRIP) as usize;
        for bin in bins.iter_mut().take(b.min(strips - 1) + 1).skip(a) {
            bin.push(i as u32);
        }
    }
    let mut color = vec![[0.0f32; 3]; (w * h) as usize];
    color
        .par_chunks_mut((STRIP * w) as usize)
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(si, (rows, bin))| {
            let y0 = si as u32 * STRIP;
            let nrows = rows.len() as u32 / w;
            let mut depth = vec![f32::INFINITY; rows.len()];
            let mut covered = vec![false; rows.len()];
            for &ti in bin {
                draw(
                    &tris[ti as usize],
                    y0,
                    nrows,
                    w,
                    rows,
                    &mut depth,
                    &mut covered,
                );
            }
            for (k, px) in rows.iter_mut().enumerate() {
                if !covered[k] {
                    let (x, y) = (
                        (k as u32 % w) as f32 + 0.5,
                        (y0 + k as u32 / w) as f32 + 0.5,
                    );
                    *px = match background {
                        Background::Solid(c) => c,
                        Background::Env(env, rot, scale) => {
                            let r = env.radiance(camera.ray_dir(x, y, w as f32, h as f32), rot);
                            [r[0] * scale, r[1] * scale, r[2] * scale]
                        }
                    };
                }
            }
        });
    // Box-filter the supersamples down.
    let mut out = HdrImage::new(width, height);
    out.pixels.par_iter_mut().enumerate().for_each(|(i, px)| {
        let (x, y) = (i as u32 % width, i as u32 / width);
        let mut acc = [0.0f32; 3];
        for dy in 0..s {
            for dx in 0..s {
                let c = color[((y * s + dy) * w + x * s + dx) as usize];
                for k in 0..3 {
                    acc[k] += c[k];
                }
            }
        }
        let n = (s * s) as f32;
        *px = [acc[0] / n, acc[1] / n, acc[2] / n];
    });
    out
}

/// Clips a triangle against z ≥ 0 and calls `emit` for the 0, 1 or 2 triangles left.
fn clip_near(v: [Vert; 3], mut emit: impl FnMut(Vert, Vert, Vert)) {
    let inside = |p: &Vert| p.clip.z >= 0.0 && p.clip.w > 0.0;
    let ins = v.iter().filter(|p| inside(p)).count();
    if ins == 3 {
        emit(v[0], v[1], v[2]);
        return;
    }
    if ins == 0 {
        return;
    }
    let mut poly: Vec<Vert> = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (v[k], v[(k + 1) % 3]);
        if inside(&a) {
            poly.push(a);
        }
        if inside(&a) != inside(&b) {
            let t = a.clip.z / (a.clip.z - b.clip.z);
            poly.push(Vert {
                clip: a.clip + (b.clip - a.clip) * t,
                color: a.color + (b.color - a.color) * t,
            });
        }
    }
    for k in 1..poly.len().saturating_sub(1) {
        emit(poly[0], poly[k], poly[k + 1]);
    }
}

fn to_screen(v: [Vert; 3], w: f32, h: f32) -> Option<ScreenTri> {
    let mut t = ScreenTri {
        p: [[0.0; 2]; 3],
        z: [0.0; 3],
        iw: [0.0; 3],
        c: [Vec3::ZERO; 3],
        ymin: f32::INFINITY,
        ymax: f32::NEG_INFINITY,
    };
    for k in 0..3 {
        let c = v[k].clip;
        if c.w <= 0.0 {
            return None;
        }
        let iw = 1.0 / c.w;
        let (x, y) = ((c.x * iw + 1.0) * 0.5 * w, (1.0 - c.y * iw) * 0.5 * h);
        t.p[k] = [x, y];
        t.z[k] = c.z * iw;
        t.iw[k] = iw;
        t.c[k] = v[k].color * iw;
        t.ymin = t.ymin.min(y);
        t.ymax = t.ymax.max(y);
    }
    let area = edge(t.p[0], t.p[1], t.p[2]);
    if area == 0.0 || !area.is_finite() {
        return None;
    }
    Some(t)
}

#[inline(always)]
fn edge(a: [f32; 2], b: [f32; 2], p: [f32; 2]) -> f32 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// Top-left rule for an edge a → b of a triangle with positive area: a pixel exactly on
/// the edge belongs to the triangle if the edge is a top or a left edge.
#[inline(always)]
fn top_left(a: [f32; 2], b: [f32; 2]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    (dy == 0.0 && dx < 0.0) || dy > 0.0
}

fn draw(
    t: &ScreenTri,
    y0: u32,
    nrows: u32,
    w: u32,
    rows: &mut [[f32; 3]],
    depth: &mut [f32],
    covered: &mut [bool],
) {
    // Orient counter-clockwise in screen space (y down): positive area.
    let (mut p, mut z, mut iw, mut c) = (t.p, t.z, t.iw, t.c);
    if edge(p[0], p[1], p[2]) < 0.0 {
        p.swap(1, 2);
        z.swap(1, 2);
        iw.swap(1, 2);
        c.swap(1, 2);
    }
    let area = edge(p[0], p[1], p[2]);
    let xmin = p
        .iter()
        .map(|q| q[0])
        .fold(f32::INFINITY, f32::min)
        .max(0.0)
        .floor() as u32;
    let xmax = (p
        .iter()
        .map(|q| q[0])
        .fold(f32::NEG_INFINITY, f32::max)
        .min(w as f32 - 1.0))
    .max(-1.0)
    .ceil() as i64;
    let ya = (t.ymin.max(y0 as f32).floor() as u32).max(y0);
    let yb = (t.ymax.min((y0 + nrows) as f32 - 1.0)).ceil() as i64;
    if xmax < 0 || yb < ya as i64 {
        return;
    }
    let tl = [
        top_left(p[1], p[2]),
        top_left(p[2], p[0]),
        top_left(p[0], p[1]),
    ];
    for y in ya..=(yb as u32).min(y0 + nrows - 1) {
        let py = y as f32 + 0.5;
        for x in xmin..=(xmax as u32).min(w - 1) {
            let q = [x as f32 + 0.5, py];
            let e = [
                edge(p[1], p[2], q),
                edge(p[2], p[0], q),
                edge(p[0], p[1], q),
            ];
            if (0..3).any(|k| e[k] < 0.0 || (e[k] == 0.0 && !tl[k])) {
                continue;
            }
            let b = [e[0] / area, e[1] / area, e[2] / area];
            let zz = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
            let k = ((y - y0) * w + x) as usize;
            if zz < depth[k] {
                depth[k] = zz;
                covered[k] = true;
                let inv = b[0] * iw[0] + b[1] * iw[1] + b[2] * iw[2];
                let col = (c[0] * b[0] + c[1] * b[1] + c[2] * b[2]) / inv;
                rows[k] = col.to_array();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam() -> Camera {
        Camera {
            position: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y: 60f32.to_radians(),
        }
    }

    #[test]
    fn a_quad_covers_its_pixels_once_and_interpolates() {
        let p = [
            Vec3::new(-1.0, -1.0, 0.0),
            Vec3::new(1.0, -1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(-1.0, 1.0, 0.0),
        ];
        let c = [Vec3::ZERO, Vec3::X, Vec3::ONE, Vec3::Y];
        let tris = [[0u32, 1, 2], [0, 2, 3]];
        let img = rasterise(
            &cam(),
            64,
            64,
            1,
            2.0,
            &[DrawMesh {
                positions: &p,
                colors: &c,
                triangles: &tris,
            }],
            Background::Solid([0.0, 0.0, 9.0]),
        );
        // Centre pixel: the average colour, and no background.
        let mid = img.pixels[32 * 64 + 32];
        assert!(
            mid[2] < 1.0 && (mid[0] - 0.5).abs() < 0.06 && (mid[1] - 0.5).abs() < 0.06,
            "{mid:?}"
        );
        // Corner pixel: background.
        assert_eq!(img.pixels[0], [0.0, 0.0, 9.0]);
    }

    #[test]
    fn near_plane_clipping_keeps_the_visible_part() {
        // A floor that passes under and behind the camera.
        let p = [
            Vec3::new(-50.0, -1.0, 50.0),
            Vec3::new(50.0, -1.0, 50.0),
            Vec3::new(50.0, -1.0, -50.0),
            Vec3::new(-50.0, -1.0, -50.0),
        ];
        let c = [Vec3::ONE; 4];
        let tris = [[0u32, 1, 2], [0, 2, 3]];
        let img = rasterise(
            &cam(),
            32,
            32,
            1,
            2.0,
            &[DrawMesh {
                positions: &p,
                colors: &c,
                triangles: &tris,
            }],
            Background::Solid([0.0; 3]),
        );
        // The bottom row sees the floor, the top row the background.
        assert_eq!(img.pixels[31 * 32 + 16], [1.0; 3]);
        assert_eq!(img.pixels[16], [0.0; 3]);
    }
}
