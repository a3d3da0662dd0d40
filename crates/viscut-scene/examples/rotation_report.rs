//! Accuracy and cost of turning one object (issue 15): for the unturned scene and for
//! turns of 7°, 30°, 90° and 137° about +Y and two tipped poses, the relative RMS error
//! against the brute-force reference of the turned scene — all vertices, the turned
//! object's, the ground's, and the ground's near contact (within `delta` of an object)
//! — and the time of the turn against a move of the same object in the same run.
//!
//! `cargo run --release --features embree -p viscut-scene --example rotation_report -- SCENE OBJECT [delta]`
//!
//! A tipped pose is lowered or raised so that the object's lowest vertex is where it was
//! unturned (it rests on the ground as before).

use std::time::Instant;

use glam::{Quat, Vec3};
use viscut_render::compare::error_stats;
use viscut_render::contact::contact_distances;
use viscut_render::engine::{Engine, ObjectKind};
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .expect("usage: rotation_report SCENE OBJECT [delta]");
    let name = args
        .next()
        .expect("usage: rotation_report SCENE OBJECT [delta]");
    let delta: f32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(0.02);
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
    let ray_offset = scene.precompute_params().ray_offset;
    let start = e.objects()[i].translation;
    let low = lowest(&e, i);
    let poses: [(&str, Quat); 7] = [
        ("unturned", Quat::IDENTITY),
        ("7° about +Y", Quat::from_rotation_y(7f32.to_radians())),
        ("30° about +Y", Quat::from_rotation_y(30f32.to_radians())),
        ("90° about +Y", Quat::from_rotation_y(90f32.to_radians())),
        ("137° about +Y", Quat::from_rotation_y(137f32.to_radians())),
        (
            "tipped 90° about X",
            Quat::from_rotation_x(90f32.to_radians()),
        ),
        (
            "leaning 25° about Z, 40° about +Y",
            Quat::from_rotation_y(40f32.to_radians()) * Quat::from_rotation_z(25f32.to_radians()),
        ),
    ];
    println!(
        "| pose | all | {name} | ground | ground near contact (n) | turn s | move s (same run) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (label, q) in poses {
        let t0 = Instant::now();
        e.turn_object(i, q).expect("a turn");
        e.update(eye);
        let turn = t0.elapsed().as_secs_f64();
        // Rest the object on what it stood on.
        let lift = low - lowest(&e, i);
        e.move_object(i, start + Vec3::Y * lift);
        e.update(eye);
        // A move of the same object, there and back, for the time beside the turn's.
        let t1 = Instant::now();
        e.move_object(i, start + Vec3::new(0.03, lift, 0.02));
        e.update(eye);
        let moved = t1.elapsed().as_secs_f64();
        e.move_object(i, start + Vec3::Y * lift);
        e.update(eye);
        let opts = ReferenceOptions {
            backend: viscut_trace::Backend::best(),
            ray_offset,
            progress: false,
        };
        let (r, _) = reference_colors(&e, eye, &opts).expect("a reference");
        let row = errors(&e, &r, i, delta);
        println!(
            "| {label} | {:.3}% | {:.3}% | {:.3}% | {:.3}% ({}) | {turn:.3} | {moved:.3} |",
            row[0], row[1], row[2], row[3], row[4] as usize
        );
    }
}

/// The object's lowest world y.
fn lowest(e: &Engine, i: usize) -> f32 {
    e.objects()[i]
        .world_positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::INFINITY, f32::min)
}

/// Relative RMS error (%) of all vertices, object i's, the grounds', the grounds' within
/// `delta` of an object, and that last count.
fn errors(e: &Engine, r: &[Vec<Vec3>], i: usize, delta: f32) -> [f64; 5] {
    let ours = e.all_colors();
    let pick = |keep: &dyn Fn(usize, usize) -> bool| {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (k, (c, rr)) in ours.iter().zip(r).enumerate() {
            for (v, (x, y)) in c.iter().zip(rr).enumerate() {
                if keep(k, v) {
                    a.push(*x);
                    b.push(*y);
                }
            }
        }
        (a.len(), 100.0 * error_stats(&a, &b).rel_rms)
    };
    let ground = |k: usize| matches!(e.objects()[k].kind, ObjectKind::Ground { .. });
    let dist = contact_distances(e.objects(), delta);
    let (_, all) = pick(&|_, _| true);
    let (_, obj) = pick(&|k, _| k == i);
    let (_, gr) = pick(&|k, _| ground(k));
    let (n, near) = pick(&|k, v| ground(k) && dist[k][v] < delta);
    [all, obj, gr, near, n as f64]
}
