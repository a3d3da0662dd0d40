//! The vertices near contact on a scene: how many per object, their error against the
//! brute-force reference, and the worst of them.
//!
//! `cargo run --release -p viscut-scene --example contact_report -- SCENE [delta] [skip-inside] [vertices|centre|outline] [no-footprints] [contact-blend] [dump=CSV]`
//!
//! `no-footprints` builds the engine with `BuildOptions::footprints` off (ground-field
//! lookups blend across the objects' footprints); `contact-blend` sets
//! `ContactShading::Blend` (ground vertices in refined cells blend their corners as
//! elsewhere); `dump=CSV` writes every vertex near contact (position, distance, ours and
//! the reference) to CSV.
//!
//! With `vertices` (the default) the engine's vertex colours are compared; with `centre`
//! or `outline`, each ground's vertices are coloured as ground points
//! (`Engine::ground_point_colors`) with the parallax correction of their brightest
//! leaves through the centre pivot or the outline's signed distances, and the vertices
//! whose error grew most are listed (docs/BENCHMARKS.md §26).
use viscut_render::contact::{
    contact_by_object, contact_distances, contact_errors_at, near_contact_by_object,
};
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

use glam::Vec3;
use viscut_render::engine::{ContactShading, Engine, GroundPoint, PointParallax};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: contact_report SCENE [delta]");
    let delta: f32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(0.02);
    let flags: Vec<String> = args.collect();
    let (scene, mut e) = build(&path, &flags);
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
    let mode = point_mode(&flags);
    let ours = point_colors(&mut e, cam.position, mode);
    let ours = &ours;
    if mode.is_some() {
        print_worsened(&e, (ours, &r), &dist);
    }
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
    let by_object = contact_by_object(e.objects(), &dist, ours, &r, delta);
    for (i, o) in e.objects().iter().enumerate() {
        let c = &ours[i];
        let (n, mean) = per_object[i];
        let near_rel: Vec<usize> = (0..c.len()).filter(|&v| dist[i][v] < delta).collect();
        let rel = by_object[i].rel_rms;
        println!(
            "{}: {n} vertices near contact, mean abs error {mean:.5}, rel RMS {:.3}%",
            o.name,
            100.0 * rel
        );
        print_bands(&near_rel, &dist[i], c, &r[i], delta);
        print_worst(o, &dist[i], c, &r[i], delta);
    }
    if let Some(path) = flags.iter().find_map(|a| a.strip_prefix("dump=")) {
        dump(path, (&e, &dist, delta), ours, &r);
    }
}

/// Every vertex near contact as one CSV line: object, vertex, position, distance,
/// ours and the reference (red, green, blue).
fn dump(
    path: &str,
    (e, dist, delta): (&Engine, &[Vec<f32>], f32),
    ours: &[Vec<Vec3>],
    r: &[Vec<Vec3>],
) {
    use std::fmt::Write as _;
    let mut s = String::from("object,vertex,x,y,z,dist,our_r,our_g,our_b,ref_r,ref_g,ref_b\n");
    for (i, o) in e.objects().iter().enumerate() {
        let at = o.world_positions();
        for v in (0..at.len()).filter(|&v| dist[i][v] < delta) {
            let (x, c, f) = (at[v], ours[i][v], r[i][v]);
            let _ = writeln!(
                s,
                "{i},{v},{},{},{},{},{},{},{},{},{},{}",
                x.x, x.y, x.z, dist[i][v], c.x, c.y, c.z, f.x, f.y, f.z
            );
        }
    }
    std::fs::write(path, s).expect("the dump file");
}

/// The scene at `path` and its engine as `flags` ask (`skip-inside`, `no-footprints`,
/// `contact-blend`),
/// with what was precomputed printed.
fn build(path: &str, flags: &[String]) -> (Scene, Engine) {
    // The repository's scenes read the shared data folder.
    let folders =
        viscut_scene::folders::Folders::allowing_with_env(viscut_testkit::data_dir::shared_data())
            .expect("the data folder");
    let scene = Scene::load(std::path::Path::new(path), &folders).expect("a scene");
    let opts = BuildOptions {
        footprints: !flags.iter().any(|a| a == "no-footprints"),
        ..BuildOptions::default()
    };
    let (mut e, built) = build_engine(&scene, &opts).expect("an engine");
    print_precomputed(&built);
    e.set_skip_inside(flags.iter().any(|a| a == "skip-inside"));
    if flags.iter().any(|a| a == "contact-blend") {
        e.set_contact_shading(ContactShading::Blend);
    }
    (scene, e)
}

/// The relative RMS error of the vertices `near` in bands of distance (fractions of
/// `delta`).
fn print_bands(near: &[usize], dist: &[f32], c: &[glam::Vec3], r: &[glam::Vec3], delta: f32) {
    for (lo, hi) in [(0.0, 0.1), (0.1, 0.25), (0.25, 0.5), (0.5, 1.0)] {
        let band: Vec<usize> = near
            .iter()
            .copied()
            .filter(|&v| (lo * delta..hi * delta).contains(&dist[v]))
            .collect();
        let pick = |x: &[glam::Vec3]| band.iter().map(|&v| x[v]).collect::<Vec<_>>();
        if !band.is_empty() {
            let e = viscut_render::compare::error_stats(&pick(c), &pick(r));
            println!(
                "  distance {:.4}..{:.4}: {} vertices, rel RMS {:.3}%",
                lo * delta,
                hi * delta,
                band.len(),
                100.0 * e.rel_rms
            );
        }
    }
}

/// What the build precomputed: bytes, seconds and the ground field's points.
fn print_precomputed(built: &viscut_scene::build::BuildReport) {
    for p in &built.precomputed {
        println!(
            "precomputed: {} bytes in {:.1} s ({} ground-field points, {} of them near contact in {} cells, {:.1} s)",
            p.data_bytes,
            p.total_seconds,
            p.ground_points,
            p.contact_points,
            p.contact_cells,
            p.contact_seconds
        );
    }
}

/// The 8 vertices of `o` near contact with the largest errors.
fn print_worst(
    o: &viscut_render::engine::Object,
    dist: &[f32],
    c: &[glam::Vec3],
    r: &[glam::Vec3],
    delta: f32,
) {
    let mut near: Vec<(f32, usize)> = (0..c.len())
        .filter(|&v| dist[v] < delta)
        .map(|v| ((c[v] - r[v]).length(), v))
        .collect();
    near.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (err, v) in near.iter().take(8) {
        let x = o.mesh.positions[*v] + o.translation;
        println!(
            "  v{v}: error {err:.4} at {x:.3} normal {:.2} dist {:.4}; ours {:.3} reference {:.3}",
            o.mesh.normals[*v], dist[*v], c[*v], r[*v]
        );
    }
}

/// Which point colouring the flags ask for: `outline` (the outline's signed
/// distances), `centre` (the centre pivot), or none (the engine's vertex colours).
fn point_mode(flags: &[String]) -> Option<PointParallax> {
    if flags.iter().any(|a| a == "outline") {
        Some(PointParallax::outline())
    } else if flags.iter().any(|a| a == "centre") {
        Some(PointParallax::default())
    } else {
        None
    }
}

/// The engine's colours, each ground's vertices coloured instead as ground points
/// with their brightest leaves corrected as `mode` says (`Engine::ground_point_colors`).
fn point_colors(e: &mut Engine, eye: Vec3, mode: Option<PointParallax>) -> Vec<Vec<Vec3>> {
    let mut ours = e.all_colors().to_vec();
    let Some(mode) = mode else {
        return ours;
    };
    for g in 0..e.objects().len() {
        let pts: Vec<GroundPoint> = e.objects()[g]
            .world_positions()
            .into_iter()
            .map(|x| GroundPoint {
                x,
                albedo: Vec3::ONE,
            })
            .collect();
        if let Ok(c) = e.ground_point_colors(g, &pts, eye, mode) {
            ours[g] = c;
        }
    }
    ours
}

/// The vertices whose error grew most from the engine's vertex colours to `ours`.
fn print_worsened(e: &Engine, (ours, r): (&[Vec<Vec3>], &[Vec<Vec3>]), dist: &[Vec<f32>]) {
    let plain = e.all_colors();
    for g in 0..ours.len() {
        let mut worse: Vec<(f32, usize)> = (0..ours[g].len())
            .map(|v| {
                let d = (ours[g][v] - r[g][v]).length() - (plain[g][v] - r[g][v]).length();
                (d, v)
            })
            .collect();
        worse.sort_by(|a, b| b.0.total_cmp(&a.0));
        let at = e.objects()[g].world_positions();
        for &(d, v) in worse.iter().take(6).filter(|w| w.0 > 0.0) {
            println!(
                "worse {g} v{v} by {d:.4}: at {:.3} dist {:.4} ours {:.3} plain {:.3} ref {:.3}",
                at[v], dist[g][v], ours[g][v], plain[g][v], r[g][v]
            );
        }
    }
}
