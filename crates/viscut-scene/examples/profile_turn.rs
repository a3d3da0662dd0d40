//! Turns of one object about +Y, timed beside moves of it, for `perf record` (issue 15):
//! 20 turns of 7° each and 20 moves, with the engine's own breakdown per edit.
//!
//! `cargo run --release -p viscut-scene --example profile_turn -- scenes/teapot.toml teapot-left`
use std::time::Instant;

use glam::{Quat, Vec3};
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::scene::Scene;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: profile_turn SCENE OBJECT");
    let name = args.next().expect("usage: profile_turn SCENE OBJECT");
    let folders =
        viscut_scene::folders::Folders::allowing_with_env(viscut_testkit::data_dir::shared_data())
            .expect("the data folder");
    let scene = Scene::load(std::path::Path::new(&path), &folders).expect("a scene");
    let (mut e, _) = build_engine(&scene, &BuildOptions::default()).expect("an engine");
    let i = e
        .objects()
        .iter()
        .position(|o| o.name == name)
        .expect("the object");
    let eye = scene_camera(&scene, &e).position;
    e.update(eye);
    let t0 = e.objects()[i].translation;
    let mut turns = Vec::new();
    let mut moves = Vec::new();
    for k in 1..=20 {
        let t = Instant::now();
        e.turn_object(i, Quat::from_rotation_y((7.0 * k as f32).to_radians()))
            .expect("a turn");
        let u = e.update(eye);
        turns.push(t.elapsed().as_secs_f64());
        if k == 20 {
            println!("turn: {u:?}, leaf maps {:?}", e.leaf_map_footprint());
        }
    }
    for k in 1..=20 {
        let t = Instant::now();
        e.move_object(i, t0 + Vec3::new(0.01 * k as f32, 0.0, 0.005 * k as f32));
        let u = e.update(eye);
        moves.push(t.elapsed().as_secs_f64());
        if k == 20 {
            println!("move: {u:?}");
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "median turn {:.4} s, median move {:.4} s",
        median(&mut turns),
        median(&mut moves)
    );
}
