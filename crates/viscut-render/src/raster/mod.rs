//! A software rasteriser: perspective camera, z-buffer, Gouraud-shaded triangles (vertex
//! colours interpolated perspective-correctly), the environment as background, s × s
//! supersampling.
//!
//! Triangles are clipped against the near plane in clip space (z ≥ 0, glam's depth
//! range), so a ground plane that passes behind the camera draws correctly. Pixel
//! coverage uses edge functions with the top-left rule, so two triangles sharing an
//! edge cover each pixel once. The image is cut into strips of rows rendered in
//! parallel; each strip rasterises only the triangles whose bounds meet it.

mod detail;
mod draw;
mod samples;
mod triangle;

use glam::{Mat4, Vec3};
use rayon::prelude::*;
use viscut_core::light::EnvMap;

pub use detail::{DetailReport, GroundDetail, draw_detailed};
pub use draw::{draw, draw_colors};
pub use samples::SurfaceSamples;

use crate::camera::Camera;
use triangle::{ScreenTri, Strip, Vert, clip_near, fill, to_screen};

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
            pixels: vec![[0.0; 3]; width as usize * height as usize],
        }
    }
}

/// The size of an image to render: pixels, and s × s supersamples per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ImageSize {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Supersamples per side of a pixel (0 counts as 1).
    pub samples: u32,
}

impl ImageSize {
    /// The largest side accepted, in pixels.
    pub const MAX_SIDE: u32 = 16384;
    /// The most supersamples per side of a pixel.
    pub const MAX_SAMPLES: u32 = 8;
    /// The most supersamples in all (width · samples × height · samples): 2^27, 1.5 GiB
    /// of colour while drawing.
    pub const MAX_SUBSAMPLES: u64 = 1 << 27;

    /// Refuses sizes out of range or too large to draw, naming the limit.
    pub fn check(&self) -> Result<(), String> {
        if !(1..=Self::MAX_SIDE).contains(&self.width)
            || !(1..=Self::MAX_SIDE).contains(&self.height)
        {
            return Err(format!(
                "image sizes must be within 1..={}, got {} × {}",
                Self::MAX_SIDE,
                self.width,
                self.height
            ));
        }
        if !(1..=Self::MAX_SAMPLES).contains(&self.samples) {
            return Err(format!(
                "samples must be within 1..={}, got {}",
                Self::MAX_SAMPLES,
                self.samples
            ));
        }
        let s = self.samples as u64;
        let total = self.width as u64 * s * self.height as u64 * s;
        if total > Self::MAX_SUBSAMPLES {
            return Err(format!(
                "{} × {} pixels at {s} × {s} samples is {total} samples, more than the limit of {}; lower the size or the samples",
                self.width,
                self.height,
                Self::MAX_SUBSAMPLES
            ));
        }
        Ok(())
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

/// Rows per strip.
const STRIP: u32 = 16;

/// Renders the meshes into an image of `size`.
pub fn rasterise(
    camera: &Camera,
    size: ImageSize,
    scene_radius: f32,
    meshes: &[DrawMesh<'_>],
    background: Background<'_>,
) -> HdrImage {
    let s = size.samples.max(1);
    let (w, h) = (size.width * s, size.height * s);
    let vp = camera.projection(w as f32 / h as f32, scene_radius) * camera.view();
    let tris = screen_triangles(vp, meshes, w, h);
    let bins = bin_strips(&tris, h);
    let backdrop = Backdrop {
        background,
        camera,
        w,
        h,
    };
    let mut color = vec![[0.0f32; 3]; w as usize * h as usize];
    color
        .par_chunks_mut((STRIP * w) as usize)
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(si, (rows, bin))| {
            let mut strip = Strip::new(si as u32 * STRIP, w, rows);
            for &ti in bin {
                fill(&tris[ti as usize], &mut strip);
            }
            backdrop.fill_uncovered(&mut strip);
        });
    downsample(&color, size.width, size.height, s)
}

/// The meshes' triangles transformed by `vp`, clipped and set up on a `w` × `h` screen.
fn screen_triangles(vp: Mat4, meshes: &[DrawMesh<'_>], w: u32, h: u32) -> Vec<ScreenTri> {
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
    tris
}

/// Bins triangles into strips of rows of an image `h` rows high: for each strip, the
/// triangles whose bounds meet it.
fn bin_strips(tris: &[ScreenTri], h: u32) -> Vec<Vec<u32>> {
    let strips = h.div_ceil(STRIP) as usize;
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); strips];
    for (i, t) in tris.iter().enumerate() {
        let a = ((t.ymin.max(0.0) as u32) / STRIP) as usize;
        let b = ((t.ymax.min(h as f32 - 1.0).max(0.0) as u32) / STRIP) as usize;
        for bin in bins.iter_mut().take(b.min(strips - 1) + 1).skip(a) {
            bin.push(i as u32);
        }
    }
    bins
}

/// What shows behind the triangles of a `w` × `h` (supersampled) image.
struct Backdrop<'a> {
    background: Background<'a>,
    camera: &'a Camera,
    w: u32,
    h: u32,
}

impl Backdrop<'_> {
    /// Gives the pixels of `strip` that no triangle covers the background.
    fn fill_uncovered(&self, strip: &mut Strip<'_>) {
        let (w, h, y0) = (self.w, self.h, strip.y0);
        for (k, px) in strip.rows.iter_mut().enumerate() {
            if !strip.covered[k] {
                let (x, y) = (
                    (k as u32 % w) as f32 + 0.5,
                    (y0 + k as u32 / w) as f32 + 0.5,
                );
                *px = match self.background {
                    Background::Solid(c) => c,
                    Background::Env(env, rot, scale) => {
                        let r = env.radiance(self.camera.ray_dir(x, y, w as f32, h as f32), rot);
                        [r[0] * scale, r[1] * scale, r[2] * scale]
                    }
                };
            }
        }
    }
}

/// Box-filters s × s supersamples of `color` (row-major, `width` · s across) down to a
/// `width` × `height` image.
pub fn downsample(color: &[[f32; 3]], width: u32, height: u32, s: u32) -> HdrImage {
    let w = width * s;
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
            ImageSize {
                width: 64,
                height: 64,
                samples: 1,
            },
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
            ImageSize {
                width: 32,
                height: 32,
                samples: 1,
            },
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
