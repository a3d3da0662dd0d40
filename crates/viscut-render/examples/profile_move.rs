//! Where an object move's merge time goes, on a scene: ground cuts, field lookups,
//! packing and the merge traversal, each timed alone on one thread.
//!
//! `cargo run --release -p viscut-render --example profile_move -- scenes/bunny.toml`
use std::time::Instant;

use glam::Vec3;
use viscut_core::cut::{Cut, CutCoding, CutStreams, ValueCoding};
use viscut_render::build::{BuildOptions, build_engine};
use viscut_render::engine::ObjectKind;
use viscut_render::scene::Scene;

fn main() {
    let path = std::env::args().nth(1).expect("usage: profile_move SCENE");
    let scene = Scene::load(std::path::Path::new(&path)).expect("a scene");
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
            let t = Instant::now();
            let mut nodes = 0usize;
            for v in 0..n {
                g.cut_above(
                    &tree,
                    o.mesh.positions[v] + o.translation,
                    Some(o.mesh.normals[v]),
                    &mut c,
                );
                nodes += c.len();
            }
            let gc = t.elapsed().as_secs_f64();
            let t = Instant::now();
            for v in 0..n {
                g.cut_above(
                    &tree,
                    o.mesh.positions[v] + o.translation,
                    Some(o.mesh.normals[v]),
                    &mut c,
                );
                let _ = CutStreams::pack(tree.height(), CutCoding::Height, ValueCoding::F32, [&c]);
            }
            let pk = t.elapsed().as_secs_f64() - gc;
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
    let _ = Vec3::ZERO;
}
