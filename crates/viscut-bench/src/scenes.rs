//! The paper's two scenes as the bench runs them: their Table 1 rows, loading (made small
//! for `--quick`, with the cache under the output folder), and the object moves every
//! method is timed on (`../shared/design/METHOD.md`, "The paper's results").

use glam::Vec3;
use serde::Serialize;
use viscut_core::brdf::{BlinnPhong, Brdf};
use viscut_render::camera::Camera;
use viscut_render::engine::Engine;
use viscut_scene::build::scene_camera;
use viscut_scene::scene::Scene;

use crate::{BenchError, BenchOptions};

/// The paper's two scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BenchScene {
    /// Two Utah teapots and a ground (Fig. 8).
    Teapot,
    /// The Stanford bunny and a ground (Fig. 9).
    Bunny,
}

/// The object a scene's moves translate, and its 10 translations.
#[derive(Clone, Debug, PartialEq)]
pub struct Moves {
    /// Index of the object moved.
    pub object: usize,
    /// Its translations, in order.
    pub path: Vec<Vec3>,
}

impl BenchScene {
    /// The paper's Table 1 row: vertices, objects, data \[2\]+\[6\] (MB), times \[2\]+\[6\]
    /// (edit, move, s), data of the paper's method (MB), its times (edit, move, s).
    pub fn paper(self) -> PaperRow {
        match self {
            BenchScene::Teapot => PaperRow {
                vertices: 11_565,
                objects: 3,
                base_mb: 266.0,
                base_edit: 0.13,
                base_move: 2.03,
                paper_mb: 97.0,
                paper_edit: 0.13,
                paper_move: 1.79,
            },
            BenchScene::Bunny => PaperRow {
                vertices: 40_172,
                objects: 2,
                base_mb: 251.0,
                base_edit: 0.50,
                base_move: 3.41,
                paper_mb: 117.0,
                paper_edit: 0.50,
                paper_move: 3.36,
            },
        }
    }

    /// The object moved and its 10 translations (the same for every method).
    pub fn moves(self, scene: &Scene) -> Moves {
        let (i, start) = match self {
            BenchScene::Teapot => (1, Vec3::from(scene.file.objects[1].translation)),
            BenchScene::Bunny => (0, Vec3::from(scene.file.objects[0].translation)),
        };
        Moves {
            object: i,
            path: bench_path(start, 10),
        }
    }
}

/// The bench's translations from `start`: `count` points along an arc in the
/// horizontal plane, 0.45 rad apart.
pub fn bench_path(start: Vec3, count: usize) -> Vec<Vec3> {
    (1..=count)
        .map(|k| {
            let a = k as f32 * 0.45;
            start + Vec3::new(-0.35 * (1.0 - a.cos()), 0.0, 0.4 * a.sin())
        })
        .collect()
}

viscut_choice::choices! {
    BenchScene, "bench scene", String, |m| m;
    Teapot => "teapot",
    Bunny => "bunny",
}

/// Which scenes `viscut bench --scene` runs: one, or all of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneSelection {
    /// The teapot scene alone.
    Teapot,
    /// The bunny scene alone.
    Bunny,
    /// Every scene, in [`BenchScene::ALL`]'s order.
    All,
    /// No Table 1 scene (only the `--contact-scene` files).
    Nothing,
}

viscut_choice::choices! {
    SceneSelection, "bench scene", String, |m| m;
    Teapot => "teapot",
    Bunny => "bunny",
    All => "all",
    Nothing => "none",
}

impl SceneSelection {
    /// The scenes selected, in the order they run.
    pub fn scenes(self) -> Vec<BenchScene> {
        match self {
            SceneSelection::Teapot => vec![BenchScene::Teapot],
            SceneSelection::Bunny => vec![BenchScene::Bunny],
            SceneSelection::All => BenchScene::ALL.to_vec(),
            SceneSelection::Nothing => Vec::new(),
        }
    }
}

/// A row of the paper's Table 1.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PaperRow {
    /// Vertices.
    pub vertices: usize,
    /// Objects.
    pub objects: usize,
    /// Data of \[2\]+\[6\], MB.
    pub base_mb: f64,
    /// BRDF edit / view / lighting time of \[2\]+\[6\], s.
    pub base_edit: f64,
    /// Object move time of \[2\]+\[6\], s.
    pub base_move: f64,
    /// Data of the paper's method, MB.
    pub paper_mb: f64,
    /// Edit time of the paper's method, s.
    pub paper_edit: f64,
    /// Move time of the paper's method, s.
    pub paper_move: f64,
}

/// Loads a bench scene, made small for `quick`, with its cache under `out`.
pub fn load_scene(which: BenchScene, opts: &BenchOptions) -> Result<Scene, BenchError> {
    let path = opts.scenes_dir.join(format!("{}.toml", which.name()));
    let mut s = Scene::load(&path, &opts.folders).map_err(viscut_scene::BuildError::from)?;
    let cache = opts.out.join(format!(
        "cache-{}{}",
        which.name(),
        if opts.quick { "-quick" } else { "" }
    ));
    let cache = std::path::absolute(&cache).map_err(|e| BenchError::Io(cache.clone(), e))?;
    s.file.precompute.data_dir = Some(cache);
    if opts.quick {
        make_quick(&mut s);
    }
    blinn_phong_meshes(&mut s);
    Ok(s)
}

/// The small version: N = 2^10, fields of 4 spheres × 6 × 4 × 4, ground fields of
/// 16 + 8 rings × 32 sectors, 320 × 180 images at one sample.
fn make_quick(s: &mut Scene) {
    let p = &mut s.file.precompute;
    p.log2_n = Some(10);
    p.spheres = Some(4);
    p.grid = Some(4);
    p.ground_rings = Some(16);
    p.ground_far_rings = Some(8);
    p.ground_sectors = Some(32);
    s.file.image.width = 320;
    s.file.image.height = 180;
    s.file.image.samples = 1;
}

/// Table 1 and Fig. 9 time Blinn-Phong edits: mesh objects start at α = 15.
fn blinn_phong_meshes(s: &mut Scene) {
    for o in &mut s.file.objects {
        if o.primitive.is_none() && !matches!(o.material, Brdf::BlinnPhong(_)) {
            o.material = Brdf::BlinnPhong(BlinnPhong {
                diffuse: o.material.diffuse().map(|c| c * 0.85),
                specular: [0.25; 3],
                exponent: 15.0,
                ..Default::default()
            });
        }
    }
}

/// The camera of a bench scene's engine.
pub fn camera_of(scene: &Scene, e: &Engine) -> Camera {
    scene_camera(scene, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_names_parse_back() {
        for s in [BenchScene::Teapot, BenchScene::Bunny] {
            assert_eq!(s.name().parse::<BenchScene>(), Ok(s));
        }
        assert!("all".parse::<BenchScene>().is_err());
        let e = "x".parse::<SceneSelection>().unwrap_err();
        assert!(e.contains("expected teapot, bunny, all or none"), "{e}");
        assert_eq!(
            "all".parse::<SceneSelection>().map(SceneSelection::scenes),
            Ok(vec![BenchScene::Teapot, BenchScene::Bunny])
        );
        assert_eq!(
            "none".parse::<SceneSelection>().map(SceneSelection::scenes),
            Ok(vec![])
        );
    }

    #[test]
    fn the_paper_rows_are_table_1() {
        let t = BenchScene::Teapot.paper();
        assert_eq!((t.vertices, t.objects), (11_565, 3));
        assert_eq!((t.base_mb, t.paper_mb), (266.0, 97.0));
        let b = BenchScene::Bunny.paper();
        assert_eq!((b.vertices, b.objects), (40_172, 2));
        assert_eq!((b.base_move, b.paper_move), (3.41, 3.36));
    }
}
