//! Where an object move's merge time goes, on a scene: ground cuts, field lookups,
//! packing and the merge traversal, each timed alone on one thread.
//!
//! `cargo run --release -p viscut-scene --example profile_move -- scenes/bunny.toml`
use std::time::Instant;

use viscut_core::cut::{Cut, CutCoding, CutStreams, ValueCoding};
use viscut_render::engine::ObjectKind;
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::scene::Scene;

fn main() {
    let path = std::env::args().nth(1).expect("usage: profile_move SCENE");
    // The repository's scenes read the shared data folder.
    let folders =
        viscut_scene::folders::Folders::allowing_with_env(viscut_testkit::data_dir::shared_data())
            .expect("the data folder");
    let scene = Scene::load(std::path::Path::new(&path), &folders).expect("a scene");
    let (e, _) = build_engine(&scene, &BuildOptions::default()).expect("an engine");
    let tree = e.tree().clone();
    let objs = e.objects();
    let ground = objs.iter().find_map(|o| match &o.kind {
        ObjectKind::Ground { occluder } => Some(occluder.translated(o.translation)),
        _ => None,
    });
    for (i, o) in objs.iter().enumerate() {
        let ObjectKind::Mesh { .. } = &o.kind else {
            continue;
        };
        let n = o.mesh.positions.len();
        if let Some(g) = &ground {
            let mut c = Cut::default();
            let (mut nodes, mut gc, mut pk) = (0usize, 0.0f64, 0.0f64);
            for v in 0..n {
                let t = Instant::now();
                g.cut_above(
                    &tree,
                    o.mesh.positions[v] + o.translation,
                    Some(o.mesh.normals[v]),
                    &mut c,
                );
                let t1 = Instant::now();
                let _ = CutStreams::pack(tree.height(), CutCoding::Height, ValueCoding::F32, [&c]);
                pk += t1.elapsed().as_secs_f64();
                gc += (t1 - t).as_secs_f64();
                nodes += c.len();
            }
            println!(
                "object {i} ({}): {n} vertices; ground cuts {:.3} s on one thread (mean {:.0} nodes), packing them {:.3} s",
                o.name,
                gc,
                nodes as f64 / n as f64,
                pk
            );
        }
        // Field lookups of the other objects at this object's vertices.
        let t = Instant::now();
        let mut found = 0usize;
        for (j, oj) in objs.iter().enumerate() {
            if j == i {
                continue;
            }
            if let ObjectKind::Mesh { field, .. } = &oj.kind {
                for v in 0..n {
                    if field
                        .lookup(o.mesh.positions[v] + o.translation - oj.translation)
                        .is_some()
                    {
                        found += 1;
                    }
                }
            }
        }
        println!(
            "  field lookups {:.3} s ({found} in range)",
            t.elapsed().as_secs_f64()
        );
    }
}
