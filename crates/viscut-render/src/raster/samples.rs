//! The surface seen at every supersample of an image: which object, where, with what
//! normal and albedo — what a per-pixel reference shades (issue 13, "Crisp shadow
//! edges"). It is drawn by the same rasteriser as the image itself ([`super::draw`]), one
//! pass per attribute with the attribute as the vertex colour, so a reference shaded at
//! these points covers exactly the samples the engine's image covers: positions and
//! normals interpolated perspective-correctly across each triangle (a position so
//! interpolated lies on the triangle), the background where no triangle is.

use glam::Vec3;

use super::draw::draw_with;
use super::{Background, HdrImage, ImageSize};
use crate::camera::Camera;
use crate::engine::Engine;

/// The surface at each supersample of an image, row-major, row 0 at the top.
#[derive(Clone, Debug)]
pub struct SurfaceSamples {
    /// Supersamples across (the image's width times its samples per side).
    pub width: u32,
    /// Supersamples down.
    pub height: u32,
    /// Supersamples per side of a pixel.
    pub samples: u32,
    /// The object seen at each supersample, by index; `None` for the background.
    pub objects: Vec<Option<usize>>,
    /// World position of the surface seen (unspecified for the background).
    pub positions: Vec<Vec3>,
    /// Its shading normal: the vertex normals interpolated, unit (unspecified for the
    /// background).
    pub normals: Vec<Vec3>,
    /// Its albedo factor: the object's per-vertex albedo interpolated, or 1 where the
    /// object has none.
    pub albedo: Vec<Vec3>,
    /// What the image shows where no object is (the environment or a grey).
    pub background: Vec<[f32; 3]>,
}

impl SurfaceSamples {
    /// The surfaces an image of `size` of the engine's scene seen by `camera` shows.
    pub fn of(engine: &Engine, camera: &Camera, size: ImageSize) -> Self {
        let s = size.samples.max(1);
        let fine = ImageSize {
            width: size.width * s,
            height: size.height * s,
            samples: 1,
        };
        let objects = engine.objects();
        let worlds: Vec<Vec<Vec3>> = objects.iter().map(|o| o.world_positions()).collect();
        let pass = |attr: &dyn Fn(usize) -> Vec<Vec3>, bg: Background<'_>| -> HdrImage {
            let attrs: Vec<Vec<Vec3>> = (0..objects.len()).map(attr).collect();
            draw_with(engine, camera, &attrs, fine, bg)
        };
        let none = Background::Solid([0.0; 3]);
        // Object i + 1 as a constant colour: interpolated, it rounds back to itself.
        let ids = pass(
            &|i| vec![Vec3::splat((i + 1) as f32); worlds[i].len()],
            none,
        );
        let positions = pass(&|i| worlds[i].clone(), none);
        let normals = pass(
            &|i| {
                (0..worlds[i].len())
                    .map(|v| objects[i].world_normal(v))
                    .collect()
            },
            none,
        );
        let albedo = pass(
            &|i| match objects[i].albedo.as_deref() {
                Some(a) => a.to_vec(),
                None => vec![Vec3::ONE; worlds[i].len()],
            },
            none,
        );
        let background = pass(
            &|i| vec![Vec3::ZERO; worlds[i].len()],
            super::draw::background(engine),
        );
        let count = objects.len();
        SurfaceSamples {
            width: fine.width,
            height: fine.height,
            samples: s,
            objects: ids
                .pixels
                .iter()
                .map(|p| {
                    let k = p[0].round();
                    (k >= 1.0 && (k as usize) <= count).then(|| k as usize - 1)
                })
                .collect(),
            positions: positions.pixels.iter().map(|p| Vec3::from(*p)).collect(),
            normals: normals
                .pixels
                .iter()
                .map(|p| Vec3::from(*p).normalize_or(Vec3::Y))
                .collect(),
            albedo: albedo.pixels.iter().map(|p| Vec3::from(*p)).collect(),
            background: background.pixels,
        }
    }

    /// Pixels of the image (width, height).
    pub fn image_size(&self) -> (u32, u32) {
        (self.width / self.samples, self.height / self.samples)
    }

    /// Per pixel of the image: whether every one of its supersamples shows an object
    /// for which `keep` holds.
    pub fn pixel_mask(&self, keep: impl Fn(usize) -> bool) -> Vec<bool> {
        let (w, h) = self.image_size();
        let s = self.samples;
        (0..w as usize * h as usize)
            .map(|i| {
                let (x, y) = (i as u32 % w, i as u32 / w);
                (0..s * s).all(|k| {
                    let (dx, dy) = (k % s, k / s);
                    let j = ((y * s + dy) * self.width + x * s + dx) as usize;
                    self.objects[j].is_some_and(&keep)
                })
            })
            .collect()
    }
}
