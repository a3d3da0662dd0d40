//! Drawing an engine's scene (`../shared/design/METHOD.md`, "Rendering", step 4): the
//! objects' polygons at their current positions with one colour per vertex (the engine's
//! own, or others: a reference's, a heat map's), the environment map or a grey behind
//! them.

use glam::Vec3;

use super::{Background, DrawMesh, HdrImage, ImageSize, rasterise};
use crate::camera::Camera;
use crate::engine::Engine;

/// Draws the engine's objects with their vertex colours (and the environment behind
/// them).
pub fn draw(engine: &Engine, camera: &Camera, size: ImageSize) -> HdrImage {
    draw_colors(engine, camera, engine.all_colors(), size)
}

/// Draws the engine's objects with other vertex colours (a reference's, a heat map's),
/// one list per object.
pub fn draw_colors(
    engine: &Engine,
    camera: &Camera,
    colors: &[Vec<Vec3>],
    size: ImageSize,
) -> HdrImage {
    draw_with(engine, camera, colors, size, background(engine))
}

/// Draws the engine's objects with `colors` (one list per object, any per-vertex
/// attribute) over `bg`.
pub(super) fn draw_with(
    engine: &Engine,
    camera: &Camera,
    colors: &[Vec<Vec3>],
    size: ImageSize,
    bg: Background<'_>,
) -> HdrImage {
    let objects = engine.objects();
    let worlds: Vec<Vec<Vec3>> = objects.iter().map(|o| o.world_positions()).collect();
    let meshes: Vec<DrawMesh<'_>> = objects
        .iter()
        .enumerate()
        .map(|(i, o)| DrawMesh {
            positions: &worlds[i],
            colors: &colors[i],
            triangles: &o.mesh.triangles,
        })
        .collect();
    rasterise(camera, size, engine.scene_radius(), &meshes, bg)
}

/// What shows behind the engine's objects: its environment map, or a grey.
pub(super) fn background(engine: &Engine) -> Background<'_> {
    let env = engine.environment();
    if env.background {
        Background::Env(&env.map, env.rotation, env.intensity)
    } else {
        Background::Solid([0.18; 3])
    }
}
