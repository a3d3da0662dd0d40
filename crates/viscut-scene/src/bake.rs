//! A rendered scene baked into glTF (`viscut render --bake`): every object in world
//! coordinates with its vertices' lit, shadowed colours in `COLOR_0` and an unlit
//! material ([`viscut_mesh::gltf_write`]), and the camera it was rendered with.
//!
//! The colours are what the PNG shows before its sRGB encoding: the engine's radiance
//! ×2^exposure through the image's tone mapping, in [0, 1] and linear, as glTF stores
//! vertex colours; a glTF viewer encodes them for the screen as the PNG does. Opened
//! again in viscut, the unlit scene shows them as they are (an all-unlit glTF scene is
//! tone-mapped by clamping, [`crate::gltf_import`]).

use glam::Vec3;
use viscut_mesh::MeshErrorKind;
use viscut_mesh::gltf_write::{BakedCamera, BakedPart, encode_glb};
use viscut_render::camera::Camera;
use viscut_render::engine::Engine;
use viscut_render::image_io::{Tonemap, tonemap};

/// The bytes of the baked glTF binary of the engine's scene as `camera` sees it in an
/// image of `aspect` (width / height).
pub fn bake_glb(
    e: &Engine,
    camera: &Camera,
    aspect: f32,
    (exposure, op): (f32, Tonemap),
) -> Result<Vec<u8>, MeshErrorKind> {
    let k = exposure.exp2();
    let parts: Vec<(Vec<Vec3>, Vec<Vec3>, Vec<Vec3>)> = e
        .objects()
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let normals = (0..o.mesh.positions.len())
                .map(|v| o.world_normal(v))
                .collect();
            let colors = e
                .colors(i)
                .iter()
                .map(|c| Vec3::from(c.to_array().map(|x| tonemap(x * k, op))))
                .collect();
            (o.world_positions(), normals, colors)
        })
        .collect();
    let baked: Vec<BakedPart<'_>> = parts
        .iter()
        .zip(e.objects())
        .map(|((p, n, c), o)| BakedPart {
            name: &o.name,
            positions: p,
            normals: n,
            colors: c,
            triangles: &o.mesh.triangles,
        })
        .collect();
    let cam = BakedCamera {
        position: camera.position,
        target: camera.target,
        up: camera.up,
        yfov: camera.fov_y,
        aspect,
    };
    encode_glb(&baked, Some(cam))
}
