//! Drives one merge method through the bench's 10 translations (repeated) on the bench's
//! scene set-up (Blinn-Phong meshes, the bench camera, data from `<out>/cache-<scene>`),
//! then through the bench's BRDF, view and lighting edits, and prints medians: the
//! driver of `docs/scripts/move-breakdown.sh` (docs/BENCHMARKS.md, sections 15 and 16).
//!
//! Usage: `move_driver teapot|bunny OUT MOVES EDITS [ours|paper|overlap] [plane]
//! [no-footprints]` (`plane`: the ground occludes as its whole plane; `no-footprints`:
//! ground-field lookups blend across the objects' footprints, `BuildOptions::footprints`
//! off). With
//! `PERF_CTL=fifo` (and optionally `PERF_ACK`), perf record is enabled only around the
//! timed moves (`perf record --control=fifo:ctl,ack -D -1`).

use std::io::{Read, Write};
use std::time::Instant;

use viscut_bench::{BenchOptions, BenchScene, camera_of, load_scene};
use viscut_core::brdf::ParamValue;
use viscut_render::compare::error_stats;
use viscut_render::engine::{Engine, Fidelity, MergeMethod};
use viscut_scene::build::{BuildOptions, build_engine};
use viscut_scene::object::{GroundOcclusion, PrimitiveSpec};
use viscut_trace::Backend;

fn med(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// Sends a command to perf's control fifo, if one is given.
fn ctl(cmd: &str) {
    let Ok(p) = std::env::var("PERF_CTL") else {
        return;
    };
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .open(&p)
        .expect("ctl fifo");
    f.write_all(cmd.as_bytes()).expect("ctl write");
    if let Ok(a) = std::env::var("PERF_ACK") {
        let mut buf = [0u8; 5];
        let _ = std::fs::File::open(a).expect("ack fifo").read(&mut buf);
    }
}

/// utime + stime of this process, seconds.
fn cpu_time() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").expect("/proc/self/stat");
    let rest = &s[s.rfind(')').expect("stat format") + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    (f[11].parse::<f64>().unwrap_or(0.0) + f[12].parse::<f64>().unwrap_or(0.0)) / 100.0
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 5 {
        eprintln!("usage: move_driver teapot|bunny OUT MOVES EDITS [ours|paper|overlap] [plane]");
        std::process::exit(2);
    }
    let which: BenchScene = a[1].parse().expect("scene");
    let method = match a.get(5).map(String::as_str) {
        Some("paper") => MergeMethod::CounterLiteral,
        Some("overlap") => MergeMethod::Overlap,
        _ => MergeMethod::Counter,
    };
    let opts = BenchOptions {
        scenes: vec![which],
        runs: 1,
        quick: false,
        out: a[2].clone().into(),
        scenes_dir: "scenes".into(),
        // The repository's scenes read ../shared/data.
        folders: viscut_scene::folders::Folders::allowing_with_env(["../shared/data"])
            .expect("../shared/data"),
        backend: Backend::best(),
        figures: false,
        sweep: false,
        progress: false,
        contact_scenes: Vec::new(),
    };
    let mut scene = load_scene(which, &opts).expect("scene");
    if a.get(6).map(String::as_str) == Some("plane") {
        // The scene's grounds occlude as whole planes (`occludes = "plane"`).
        for o in &mut scene.file.objects {
            if let Some(PrimitiveSpec::Ground(g)) = &mut o.primitive {
                g.occludes = Some(GroundOcclusion::Plane);
            }
        }
    }
    let build = BuildOptions {
        backend: Backend::best(),
        progress: false,
        method,
        force: false,
        footprints: !a.iter().any(|x| x == "no-footprints"),
        ..BuildOptions::default()
    };
    let (mut e, _) = build_engine(&scene, &build).expect("engine");
    let eye = camera_of(&scene, &e).position;
    let full = e.update(eye);
    println!(
        "{method:?}: full merge {:.3} s, shade {:.3} s, vertices {}, mean cut {:.0} nodes",
        full.merge,
        full.shade,
        e.vertex_count(),
        e.mean_cut_size()
    );
    let moves: usize = a[3].parse().expect("moves");
    let edits: usize = a[4].parse().expect("edits");
    run_moves(&mut e, which.moves(&scene), eye, moves);
    run_preview(&mut e, which.moves(&scene), eye, moves);
    run_edits(&mut e, &scene, which.moves(&scene).object, edits);
}

/// Times `count` moves along the bench's path.
fn run_moves(e: &mut Engine, mv: viscut_bench::scenes::Moves, eye: glam::Vec3, count: usize) {
    let (mut tm, mut mg, mut tr, mut sh) = (vec![], vec![], vec![], vec![]);
    let (mut merged, mut shaded) = (vec![], vec![]);
    ctl("enable\n");
    let (cpu0, w0) = (cpu_time(), Instant::now());
    for k in 0..count {
        let t = Instant::now();
        e.move_object(mv.object, mv.path[k % mv.path.len()]);
        let u = e.update(eye);
        tm.push(t.elapsed().as_secs_f64());
        mg.push(u.merge);
        tr.push(u.traversal);
        sh.push(u.shade);
        merged.push(u.merged as f64);
        shaded.push(u.shaded as f64);
    }
    let (wall, cpu) = (w0.elapsed().as_secs_f64(), cpu_time() - cpu0);
    ctl("disable\n");
    println!(
        "moves {count}: wall {wall:.3} s, CPU {cpu:.3} s, CPU/wall {:.2}",
        cpu / wall.max(1e-9)
    );
    println!(
        "median move {:.4} merge {:.4} traversal {:.4} shade {:.4} merged {:.0} shaded {:.0}",
        med(tm.clone()),
        med(mg),
        med(tr),
        med(sh),
        med(merged),
        med(shaded)
    );
    let samples: Vec<f64> = tm.iter().map(|x| (x * 1e4).round() / 1e4).collect();
    println!("move samples {samples:?}");
}

/// Times `count` moves under the preview, the release to exact, and the preview's
/// relative RMS difference to the exact colours at the final position.
fn run_preview(e: &mut Engine, mv: viscut_bench::scenes::Moves, eye: glam::Vec3, count: usize) {
    e.set_fidelity(Fidelity::Preview);
    let mut tm = vec![];
    for k in 0..count {
        let t = Instant::now();
        e.move_object(mv.object, mv.path[(k + 3) % mv.path.len()]);
        e.update(eye);
        tm.push(t.elapsed().as_secs_f64());
    }
    let preview = e.all_colors().to_vec();
    let t = Instant::now();
    e.set_fidelity(Fidelity::Exact);
    let u = e.update(eye);
    let release = t.elapsed().as_secs_f64();
    let flat = |c: &[Vec<glam::Vec3>]| c.iter().flatten().copied().collect::<Vec<_>>();
    let diff = error_stats(&flat(&preview), &flat(e.all_colors())).rel_rms;
    println!(
        "preview: median move {:.4}, release {release:.4} ({} merged), preview vs exact {:.3}% rel. RMS",
        med(tm),
        u.merged,
        100.0 * diff
    );
}

/// Times the bench's edits: BRDF exponent 70/15 on the moved object, a view orbit, a
/// lighting rotation.
fn run_edits(e: &mut Engine, scene: &viscut_scene::scene::Scene, obj: usize, count: usize) {
    if count == 0 {
        return;
    }
    let cam = camera_of(scene, e);
    let eye = cam.position;
    e.update(eye);
    let (mut be, mut ve, mut le, mut lt) = (vec![], vec![], vec![], vec![]);
    let (mut vs, mut ls) = (vec![], vec![]);
    for run in 0..count {
        let mut brdf = e.objects()[obj].brdf.clone();
        let exponent = if run % 2 == 0 { 70.0 } else { 15.0 };
        brdf.set("exponent", ParamValue::Scalar(exponent))
            .expect("a Blinn-Phong object");
        let t = Instant::now();
        e.set_brdf(obj, brdf);
        e.update(eye);
        be.push(t.elapsed().as_secs_f64());
        let other = cam.orbit(0.25 + 0.05 * run as f32, 0.05).position;
        let t = Instant::now();
        vs.push(e.update(other).shade);
        ve.push(t.elapsed().as_secs_f64());
        e.update(eye);
        let t = Instant::now();
        e.set_rotation(((run + 1) as f32 * 17.0).to_radians())
            .expect("rotation");
        let u = e.update(eye);
        le.push(t.elapsed().as_secs_f64());
        lt.push(u.light);
        ls.push(u.shade);
    }
    println!(
        "median BRDF edit {:.4} view {:.4} (shading {:.4}) lighting {:.4} (light tree {:.4}, shading {:.4})",
        med(be),
        med(ve),
        med(vs),
        med(le),
        med(lt),
        med(ls)
    );
}
