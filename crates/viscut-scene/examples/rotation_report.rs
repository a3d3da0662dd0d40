//! Accuracy and cost of turning one object (issue 15): for the unturned scene and for
//! turns of 7°, 30°, 90° and 137° about +Y and two tipped poses, the relative RMS error
//! against the brute-force reference of the turned scene — all vertices, the turned
//! object's, the ground's, and the ground's near contact (within `delta` of an object)
//! — and the time of the turn against a move of the same object in the same run.
//!
//! Each pose is measured against two references: the brute-force reference over the
//! engine's own N directions (the issue's), and one over 4N directions (at most 2^16)
//! ([`viscut_scene::reference::FinerDirections`]), which does not share the engine's
//! quadrature (docs/BENCHMARKS.md §21 says why that matters for a turned object). For a
//! turn by φ about +Y, a last row gives the unturned scene under the lighting turned by
//! −φ against the finer reference: the object meets the light at the same angles, over the
//! same directions of its frame, as turned.
//!
//! `cargo run --release --features embree -p viscut-scene --example rotation_report -- SCENE OBJECT [delta] [world|own]`
//!
//! A tipped pose is lowered or raised so that the object's lowest vertex is where it was
//! unturned (it rests on the ground as before).

use std::time::Instant;

use glam::{Quat, Vec3};
use viscut_render::compare::error_stats;
use viscut_render::contact::contact_distances;
use viscut_render::engine::{Engine, TurnedFrames};
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::reference::{
    FinerDirections, ReferenceOptions, reference_colors, reference_colors_over,
};
use viscut_scene::scene::Scene;

/// The command line: scene, object, δ, turned frames.
fn args() -> (String, String, f32, TurnedFrames) {
    let usage = "usage: rotation_report SCENE OBJECT [delta] [own|world]";
    let mut args = std::env::args().skip(1);
    let path = args.next().expect(usage);
    let name = args.next().expect(usage);
    let delta: f32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(0.02);
    let frames: TurnedFrames = args
        .next()
        .map_or(Ok(TurnedFrames::default()), |a| a.parse())
        .expect(usage);
    (path, name, delta, frames)
}

fn main() {
    let (path, name, delta, frames) = args();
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
    e.set_turned_frames(frames);
    e.update(eye);
    println!("turned frames: {frames:?}");
    let ray_offset = scene.precompute_params().ray_offset;
    let start = e.objects()[i].translation;
    let low = lowest(&e, i);
    let poses = poses();
    let big_h = e.tree().height();
    let fine_h = (big_h + 2).min(viscut_core::sphere::MAX_LOG2_N);
    let fine = FinerDirections::new(&e, fine_h).expect("a finer direction set");
    let opts = ReferenceOptions {
        backend: viscut_trace::Backend::best(),
        ray_offset,
        progress: false,
    };
    let fine_reference = |e: &Engine| {
        let light = fine.light(e).expect("the light");
        reference_colors_over(e, eye, &opts, (&fine.tree, &light))
            .expect("a reference")
            .0
    };
    println!(
        "| pose | reference | all | {name} | ground | ground near contact (n) | turn s | move s (same run) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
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
        let (r, _) = reference_colors(&e, eye, &opts).expect("a reference");
        let rf = fine_reference(&e);
        for (which, r) in [
            (format!("2^{big_h} (the engine's)"), &r),
            (format!("2^{fine_h}"), &rf),
        ] {
            let row = errors(&e, r, i, delta);
            println!(
                "| {label} | {which} | {:.3}% | {:.3}% | {:.3}% | {:.3}% ({}) | {turn:.3} | {moved:.3} |",
                row[0], row[1], row[2], row[3], row[4] as usize
            );
        }
        if let Some(phi) = viscut_core::rotate::yaw_of(q).filter(|p| p.abs() > 1e-6) {
            equivalent_row(
                &mut e,
                (i, start, phi, eye),
                (delta, fine_h),
                &fine_reference,
            );
        }
    }
}

/// The unturned scene under the lighting turned by −φ, against the finer reference; the
/// engine is left as it was (object `i` turned by φ at `start`).
fn equivalent_row(
    e: &mut Engine,
    what: (usize, Vec3, f32, Vec3),
    how: (f32, u32),
    fine_reference: &dyn Fn(&Engine) -> Vec<Vec<Vec3>>,
) {
    let (i, start, phi, eye) = what;
    let (delta, fine_h) = how;
    let (q, rho) = (e.objects()[i].rotation, e.environment().rotation);
    e.turn_object(i, Quat::IDENTITY).expect("a turn");
    e.move_object(i, start);
    e.set_rotation(rho - phi).expect("the lighting");
    e.update(eye);
    let rf = fine_reference(e);
    let row = errors(e, &rf, i, delta);
    println!(
        "| unturned, lighting turned by −{:.0}° | 2^{fine_h} | {:.3}% | {:.3}% | {:.3}% | {:.3}% ({}) | | |",
        phi.to_degrees(),
        row[0],
        row[1],
        row[2],
        row[3],
        row[4] as usize
    );
    e.set_rotation(rho).expect("the lighting");
    e.turn_object(i, q).expect("a turn");
    e.update(eye);
}

/// The poses measured: the unturned one, four turns about +Y and two tipped poses.
fn poses() -> [(&'static str, Quat); 7] {
    let deg = f32::to_radians;
    [
        ("unturned", Quat::IDENTITY),
        ("7° about +Y", Quat::from_rotation_y(deg(7.0))),
        ("30° about +Y", Quat::from_rotation_y(deg(30.0))),
        ("90° about +Y", Quat::from_rotation_y(deg(90.0))),
        ("137° about +Y", Quat::from_rotation_y(deg(137.0))),
        ("tipped 90° about X", Quat::from_rotation_x(deg(90.0))),
        (
            "leaning 25° about Z, 40° about +Y",
            Quat::from_rotation_y(deg(40.0)) * Quat::from_rotation_z(deg(25.0)),
        ),
    ]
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
    let ground = |k: usize| e.objects()[k].is_ground();
    let dist = contact_distances(e.objects(), delta);
    let (_, all) = pick(&|_, _| true);
    let (_, obj) = pick(&|k, _| k == i);
    let (_, gr) = pick(&|k, _| ground(k));
    let (n, near) = pick(&|k, v| ground(k) && dist[k][v] < delta);
    [all, obj, gr, near, n as f64]
}
