//! Triangles on the way to pixels: clipping against the near plane in clip space
//! (z ≥ 0), projection to the screen, and scan conversion into a strip of rows with edge
//! functions, the top-left rule, a z-buffer and perspective-correct colours (colour/w
//! and 1/w interpolated with the barycentric weights, then divided).

use glam::{Vec3, Vec4};

/// A vertex in clip space with its colour.
#[derive(Clone, Copy)]
pub(super) struct Vert {
    /// Clip-space position.
    pub clip: Vec4,
    /// Linear RGB.
    pub color: Vec3,
}

/// A triangle set up for scan conversion.
#[derive(Clone, Copy)]
pub(super) struct ScreenTri {
    // Screen x, y; depth z/w; 1/w; colour/w.
    p: [[f32; 2]; 3],
    z: [f32; 3],
    iw: [f32; 3],
    c: [Vec3; 3],
    /// Lowest screen y.
    pub ymin: f32,
    /// Highest screen y.
    pub ymax: f32,
}

/// A strip of rows of the (supersampled) image being rendered, with its depth buffer.
pub(super) struct Strip<'a> {
    /// Its first row.
    pub y0: u32,
    /// Its row count.
    pub nrows: u32,
    /// The image width.
    pub w: u32,
    /// Its pixels.
    pub rows: &'a mut [[f32; 3]],
    /// Depth per pixel.
    pub depth: Vec<f32>,
    /// Whether a triangle covers the pixel.
    pub covered: Vec<bool>,
}

impl<'a> Strip<'a> {
    /// The strip of `rows` (whole rows of width `w`) starting at row `y0`, empty.
    pub(super) fn new(y0: u32, w: u32, rows: &'a mut [[f32; 3]]) -> Self {
        let nrows = rows.len() as u32 / w;
        let depth = vec![f32::INFINITY; rows.len()];
        let covered = vec![false; rows.len()];
        Self {
            y0,
            nrows,
            w,
            rows,
            depth,
            covered,
        }
    }
}

/// Clips a triangle against z ≥ 0 and calls `emit` for the 0, 1 or 2 triangles left.
pub(super) fn clip_near(v: [Vert; 3], mut emit: impl FnMut(Vert, Vert, Vert)) {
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

/// Projects a clipped triangle to the screen of a `w` × `h` image; `None` if it is
/// degenerate or behind the eye.
pub(super) fn to_screen(v: [Vert; 3], w: f32, h: f32) -> Option<ScreenTri> {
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

/// Scan-converts a triangle into a strip: the pixels it covers (top-left rule) and is
/// nearest at take its perspective-correct colour.
pub(super) fn fill(t: &ScreenTri, strip: &mut Strip<'_>) {
    let (y0, nrows, w) = (strip.y0, strip.nrows, strip.w);
    let rows = &mut *strip.rows;
    let depth = &mut strip.depth[..];
    let covered = &mut strip.covered[..];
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
