//! The vertices near contact on a scene: how many per object, their error against the
//! brute-force reference, and the worst of them.
//!
//! `cargo run --release -p viscut-scene --example contact_report -- SCENE [delta] [skip-inside]`
use viscut_render::contact::{contact_distances, contact_errors_at, near_contact_by_object};
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: contact_report SCENE [delta]");
    let delta: f32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(0.02);
    let flags: Vec<String> = args.collect();
    let skip_inside = flags.iter().any(|a| a == "skip-inside");

    // The repository's scenes read the shared data folder.
    let folders =
        viscut_scene::folders::Folders::allowing_with_env(viscut_testkit::data_dir::shared_data())
            .expect("the data folder");
    let scene = Scene::load(std::path::Path::new(&path), &folders).expect("a scene");
    let (mut e, _) = build_engine(&scene, &BuildOptions::default()).expect("an engine");
    e.set_skip_inside(skip_inside);
    let cam = scene_camera(&scene, &e);
    e.update(cam.position);
    let p = scene.precompute_params();
    let (r, _) = reference_colors(
        &e,
        cam.position,
        &ReferenceOptions {
            backend: viscut_trace::Backend::best(),
            ray_offset: p.ray_offset,
            progress: false,
        },
    )
    .expect("a reference");
    let deltas = [delta, 2.5 * delta, 5.0 * delta];
    let dist = contact_distances(e.objects(), deltas[2]);
    let ours = e.all_colors();
    let flat = |c: &[Vec<glam::Vec3>]| c.iter().flatten().copied().collect::<Vec<_>>();
    let s = viscut_render::compare::error_stats(&flat(ours), &flat(&r));
    println!("rel RMS error, all vertices: {:.3}%", 100.0 * s.rel_rms);
    for (i, o) in e.objects().iter().enumerate() {
        let s = viscut_render::compare::error_stats(&ours[i], &r[i]);
        println!("  {}: rel RMS {:.3}%", o.name, 100.0 * s.rel_rms);
    }
    let errors = contact_errors_at(&dist, ours, &r, &deltas);
    println!(
        "mean abs error, all vertices: {:.5}",
        errors[0].mean_abs_all
    );
    for c in &errors {
        println!(
            "delta {:.3}: {} vertices, mean abs error {:.5} (all {:.5}), ratio {:.2}, rel RMS {:.3}%",
            c.delta,
            c.vertices,
            c.mean_abs,
            c.mean_abs_all,
            c.ratio,
            100.0 * c.rel_rms
        );
    }
    let per_object = near_contact_by_object(&dist, ours, &r, delta);
    for (i, o) in e.objects().iter().enumerate() {
        let c = &ours[i];
        let (n, mean) = per_object[i];
        println!(
            "{}: {n} vertices near contact, mean abs error {mean:.5}",
            o.name
        );
        let mut near: Vec<(f32, usize)> = (0..c.len())
            .filter(|&v| dist[i][v] < delta)
            .map(|v| ((c[v] - r[i][v]).length(), v))
            .collect();
        near.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (err, v) in near.iter().take(8) {
            let x = o.mesh.positions[*v] + o.translation;
            println!(
                "  v{v}: error {err:.4} at {x:.3} normal {:.2} dist {:.4}; ours {:.3} reference {:.3}",
                o.mesh.normals[*v], dist[i][*v], c[*v], r[i][*v]
            );
        }
    }
}
