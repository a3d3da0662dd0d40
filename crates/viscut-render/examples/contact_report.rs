//! The vertices near contact on a scene: how many per object, their error against the
//! brute-force reference, and the worst of them.
//!
//! `cargo run --release -p viscut-render --example contact_report -- SCENE [delta] [skip-inside]`
use viscut_render::build::{BuildOptions, build_engine, scene_camera};
use viscut_render::contact::{contact_distances, contact_errors};
use viscut_render::reference::reference_colors;
use viscut_render::scene::Scene;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: contact_report SCENE [delta]");
    let delta: f32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(0.02);
    let flags: Vec<String> = args.collect();
    let skip_inside = flags.iter().any(|a| a == "skip-inside");

    let scene = Scene::load(std::path::Path::new(&path)).expect("a scene");
    let (mut e, _) = build_engine(&scene, &BuildOptions::default()).expect("an engine");
    e.set_skip_inside(skip_inside);
    let cam = scene_camera(&scene, &e);
    e.update(cam.position);
    let p = scene.precompute_params();
    let (r, _) = reference_colors(
        &e,
        cam.position,
        viscut_trace::Backend::best(),
        p.ray_offset,
        false,
    )
    .expect("a reference");
    let dist = contact_distances(e.objects(), delta);
    let mut all = (0.0f64, 0usize);
    for i in 0..e.objects().len() {
        for (a, b) in e.colors(i).iter().zip(&r[i]) {
            all.0 += (*a - *b).length() as f64;
            all.1 += 1;
        }
    }
    let flat = |c: &[Vec<glam::Vec3>]| c.iter().flatten().copied().collect::<Vec<_>>();
    let ours_all: Vec<Vec<glam::Vec3>> = (0..e.objects().len())
        .map(|i| e.colors(i).to_vec())
        .collect();
    let s = viscut_render::compare::error_stats(&flat(&ours_all), &flat(&r));
    println!("rel RMS error, all vertices: {:.3}%", 100.0 * s.rel_rms);
    for (i, o) in e.objects().iter().enumerate() {
        let s = viscut_render::compare::error_stats(e.colors(i), &r[i]);
        println!("  {}: rel RMS {:.3}%", o.name, 100.0 * s.rel_rms);
    }
    println!("mean abs error, all vertices: {:.5}", all.0 / all.1 as f64);
    let ours: Vec<Vec<glam::Vec3>> = (0..e.objects().len())
        .map(|i| e.colors(i).to_vec())
        .collect();
    for c in contact_errors(e.objects(), &ours, &r, &[delta, 2.5 * delta, 5.0 * delta]) {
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
    for (i, o) in e.objects().iter().enumerate() {
        let c = e.colors(i);
        let mut near: Vec<(f32, usize)> = (0..c.len())
            .filter(|&v| dist[i][v] < delta)
            .map(|v| ((c[v] - r[i][v]).length(), v))
            .collect();
        let n = near.len();
        let mean = near.iter().map(|x| x.0 as f64).sum::<f64>() / n.max(1) as f64;
        println!(
            "{}: {n} vertices near contact, mean abs error {mean:.5}",
            o.name
        );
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
