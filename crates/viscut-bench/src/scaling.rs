//! How the cost of a move grows (`viscut bench --scaling`): one object moved along the
//! bench's 10 translations in scenes of growing size, against the vertices each move
//! merges and shades and against the scene's size.
//!
//! Three series, all on the bench's data (N = 2^15, the paper's fields, whose outermost
//! sphere is 10 bounding radii: about 6 for these objects) and "ours":
//!
//! - **grounds**: the teapot scene (two teapots) on grounds of 65², 129² and 257²
//!   vertices (the same 4 × 4 square);
//! - **spread**: 2, 4, 8, 16 and 32 objects — teapots, spheres and bunnies in turn — on
//!   a grid 13 apart on one 129² ground large enough to hold them: no object's field
//!   reaches another object;
//! - **dense**: 2, 4, 8 and 16 of them 1.6 apart, where every field reaches every
//!   vertex (16 with 3 moves; 32 would take minutes per move and is left out).
//!
//! The moved object is the teapot nearest the centre. A least-squares line through
//! (vertices merged, seconds) and one through (scene vertices, seconds) give the cost
//! per merged vertex and how much of the time the scene's size explains.

use std::path::PathBuf;
use std::time::Instant;

use glam::Vec3;
use serde::Serialize;
use viscut_scene::build::build_engine;
use viscut_scene::object::{ObjectSpec, PrimitiveSpec, SphereSpec};
use viscut_scene::scene::Scene;

use crate::scenes::bench_path;
use crate::stats::median;
use crate::{BenchError, BenchOptions, BenchScene, load_scene};

/// One scene of the study, measured.
#[derive(Clone, Debug, Serialize)]
pub struct ScalingPoint {
    /// Which series: "grounds", "spread" or "dense".
    pub series: String,
    /// Objects other than the ground.
    pub objects: usize,
    /// Ground vertices per side.
    pub ground_resolution: u32,
    /// Vertices of the scene.
    pub vertices: usize,
    /// Vertices merged per move (median).
    pub merged: f64,
    /// Vertices shaded per move (median).
    pub shaded: f64,
    /// Seconds per move (median of 10, or of 3 for the largest dense scene).
    pub move_seconds: f64,
    /// Of which merging (median).
    pub merge_seconds: f64,
    /// Of which shading (median).
    pub shade_seconds: f64,
    /// Seconds of the first full merge and shade.
    pub full_seconds: f64,
}

/// The study: its points and the two fits.
#[derive(Clone, Debug, Serialize)]
pub struct ScalingReport {
    /// Every scene measured.
    pub points: Vec<ScalingPoint>,
    /// Seconds per merged vertex (slope), intercept, and R² of time against merged.
    pub per_merged: (f64, f64, f64),
    /// Seconds per scene vertex (slope), intercept, and R² of time against the size.
    pub per_vertex: (f64, f64, f64),
}

/// A mesh object of the bench scenes, its mesh path made absolute.
fn mesh_object(scene: &Scene, i: usize) -> ObjectSpec {
    let mut o = scene.file.objects[i].clone();
    o.mesh = o.mesh.map(|m| {
        let p = scene.resolve(&m);
        std::path::absolute(&p).unwrap_or(p)
    });
    o
}

/// The objects series' k-th object: teapot, sphere, teapot, bunny, … at `at`.
fn nth_object(k: usize, at: Vec3, shapes: &[ObjectSpec; 3]) -> ObjectSpec {
    let mut o = match k % 4 {
        0 | 2 => shapes[0].clone(),
        1 => shapes[1].clone(),
        _ => shapes[2].clone(),
    };
    o.name = Some(format!("object{k}"));
    o.translation = at.into();
    o
}

/// One scene of the study: `n` objects `spacing` apart on a ground of `resolution`²
/// vertices, or (`n` = 0) the teapot scene on such a ground.
#[derive(Clone, Copy, Debug)]
struct Config {
    series: &'static str,
    n: usize,
    spacing: f32,
    resolution: u32,
    moves: usize,
}

/// The study's scenes, in the order they run.
fn configs() -> Vec<Config> {
    let c = |series, n, spacing, resolution, moves| Config {
        series,
        n,
        spacing,
        resolution,
        moves,
    };
    let mut v: Vec<Config> = [65, 129, 257]
        .into_iter()
        .map(|r| c("grounds", 0, 0.0, r, 10))
        .collect();
    v.extend([2, 4, 8, 16, 32].map(|n| c("spread", n, 13.0, 129, 10)));
    v.extend([2, 4, 8].map(|n| c("dense", n, 1.6, 129, 10)));
    v.push(c("dense", 16, 1.6, 129, 3));
    v
}

/// The scene of a [`Config`].
fn scaling_scene(base: &Scene, shapes: &[ObjectSpec; 3], cfg: Config) -> Scene {
    let Config {
        n,
        spacing,
        resolution,
        ..
    } = cfg;
    let mut s = base.clone();
    let ground = s
        .file
        .objects
        .iter()
        .position(ObjectSpec::is_ground)
        .expect("the teapot scene has a ground");
    let mut g = s.file.objects[ground].clone();
    let side = if n == 0 {
        4.0
    } else {
        let cols = (n as f32).sqrt().ceil();
        (cols * spacing + 1.6).max(4.0)
    };
    if let Some(PrimitiveSpec::Ground(spec)) = &mut g.primitive {
        spec.size = Some(side);
        spec.resolution = Some(resolution);
    }
    if n > 0 {
        let cols = (n as f32).sqrt().ceil() as usize;
        let centre = (cols as f32 - 1.0) * spacing / 2.0;
        s.file.objects = (0..n)
            .map(|k| {
                let (c, r) = ((k % cols) as f32, (k / cols) as f32);
                let at = Vec3::new(c * spacing - centre, 0.0, r * spacing - centre);
                nth_object(k, at, shapes)
            })
            .collect();
        s.file.objects.push(g);
    } else {
        s.file.objects[ground] = g;
    }
    s
}

/// The teapot nearest the scene's centre (object 0 if none).
fn moved_object(s: &Scene) -> usize {
    let teapot = s.file.objects[0].mesh.clone();
    (0..s.file.objects.len())
        .filter(|&i| s.file.objects[i].mesh == teapot)
        .min_by(|&a, &b| {
            let d = |i: usize| Vec3::from(s.file.objects[i].translation).length();
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(0)
}

/// Builds one scene's engine and times `moves` moves of its central teapot.
fn measure(s: &Scene, cfg: Config, opts: &BenchOptions) -> Result<ScalingPoint, BenchError> {
    let (mut e, _) = build_engine(s, &opts.build_options())?;
    let eye = crate::camera_of(s, &e).position;
    let t = Instant::now();
    e.update(eye);
    let full_seconds = t.elapsed().as_secs_f64();
    let i = moved_object(s);
    let start = Vec3::from(s.file.objects[i].translation);
    let (mut tm, mut mg, mut sh, mut nm, mut ns) = (vec![], vec![], vec![], vec![], vec![]);
    for to in bench_path(start, cfg.moves) {
        let t = Instant::now();
        e.move_object(i, to);
        let u = e.update(eye);
        tm.push(t.elapsed().as_secs_f64());
        mg.push(u.merge);
        sh.push(u.shade);
        nm.push(u.merged as f64);
        ns.push(u.shaded as f64);
    }
    let ground = s.file.objects.iter().find_map(|o| match o.primitive {
        Some(PrimitiveSpec::Ground(g)) => g.resolution,
        _ => None,
    });
    Ok(ScalingPoint {
        series: cfg.series.into(),
        objects: s.file.objects.iter().filter(|o| !o.is_ground()).count(),
        ground_resolution: ground.unwrap_or(0),
        vertices: e.vertex_count(),
        merged: median(&nm),
        shaded: median(&ns),
        move_seconds: median(&tm),
        merge_seconds: median(&mg),
        shade_seconds: median(&sh),
        full_seconds,
    })
}

/// Least squares y = a·x + b: (a, b, R²).
fn fit(points: &[(f64, f64)]) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let syy: f64 = points.iter().map(|(_, y)| (y - my) * (y - my)).sum();
    let a = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if sxx > 0.0 && syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        0.0
    };
    (a, my - a * mx, r2)
}

/// Runs the study (see the module docs); data is found or made in `<out>/cache-scaling`.
pub fn scaling(opts: &BenchOptions) -> Result<ScalingReport, BenchError> {
    let mut base = load_scene(BenchScene::Teapot, opts)?;
    let bunny = load_scene(BenchScene::Bunny, opts)?;
    base.file.precompute.data_dir = Some(
        std::path::absolute(opts.out.join("cache-scaling"))
            .map_err(|e| BenchError::Io(opts.out.clone(), e))?,
    );
    let mut sphere = base.file.objects[0].clone();
    sphere.mesh = None;
    sphere.weld = None;
    sphere.fit = None;
    sphere.primitive = Some(PrimitiveSpec::Sphere(SphereSpec {
        diameter: Some(0.8),
        subdivisions: Some(3),
    }));
    let shapes = [mesh_object(&base, 0), sphere, mesh_object(&bunny, 0)];
    let mut points = Vec::new();
    for cfg in configs() {
        let s = scaling_scene(&base, &shapes, cfg);
        let p = measure(&s, cfg, opts)?;
        if opts.progress {
            eprintln!(
                "scaling: {} {} objects, {}² ground: {} vertices, move {:.3} s ({} merged)",
                cfg.series, p.objects, p.ground_resolution, p.vertices, p.move_seconds, p.merged
            );
        }
        points.push(p);
    }
    let xy = |f: fn(&ScalingPoint) -> f64| -> Vec<(f64, f64)> {
        points.iter().map(|p| (f(p), p.move_seconds)).collect()
    };
    Ok(ScalingReport {
        per_merged: fit(&xy(|p| p.merged)),
        per_vertex: fit(&xy(|p| p.vertices as f64)),
        points,
    })
}

/// The study as a markdown table, with the two fits.
pub fn scaling_markdown(r: &ScalingReport) -> String {
    let mut s = String::from(
        "| series | objects | ground | vertices | merged / move | shaded / move | move (s) | merge (s) | shade (s) | full merge + shade (s) |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for p in &r.points {
        s += &format!(
            "| {} | {} | {}² | {} | {:.0} | {:.0} | {:.4} | {:.4} | {:.4} | {:.3} |\n",
            p.series,
            p.objects,
            p.ground_resolution,
            p.vertices,
            p.merged,
            p.shaded,
            p.move_seconds,
            p.merge_seconds,
            p.shade_seconds,
            p.full_seconds
        );
    }
    let (a, b, r2) = r.per_merged;
    let (c, d, q2) = r.per_vertex;
    s += &format!(
        "\nmove ≈ {:.2} µs × merged + {:.4} s (R² = {r2:.3}); against the scene's vertices: {:.3} µs × vertices + {:.4} s (R² = {q2:.3})\n",
        a * 1e6,
        b,
        c * 1e6,
        d
    );
    s
}

/// Where the study's files go under `out`.
pub fn scaling_paths(out: &std::path::Path) -> (PathBuf, PathBuf, PathBuf) {
    (
        out.join("scaling.json"),
        out.join("scaling.md"),
        out.join("plots").join("scaling.svg"),
    )
}

/// The study's plot: seconds per move against the vertices it merges (one colour per
/// series) and the least-squares line.
pub fn scaling_plot(r: &ScalingReport, path: &std::path::Path) -> Result<(), BenchError> {
    use plotters::prelude::*;
    let e = |x: String| BenchError::Plot(path.to_path_buf(), x);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|x| BenchError::Io(dir.to_path_buf(), x))?;
    }
    let root = SVGBackend::new(path, (720, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let xmax = r.points.iter().map(|p| p.merged).fold(1.0, f64::max) * 1.1;
    let ymax = r.points.iter().map(|p| p.move_seconds).fold(1e-3, f64::max) * 1.15;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "One move: time against the vertices it merges",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..xmax, 0.0..ymax)
        .map_err(|x| e(x.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("vertices merged per move")
        .y_desc("seconds per move (median of 10)")
        .draw()
        .map_err(|x| e(x.to_string()))?;
    let (a, b, _) = r.per_merged;
    chart
        .draw_series(LineSeries::new(
            [(0.0, b), (xmax, a * xmax + b)],
            RGBColor(120, 120, 120).stroke_width(1),
        ))
        .map_err(|x| e(x.to_string()))?
        .label("least squares")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], RGBColor(120, 120, 120)));
    for (series, c, label) in [
        (
            "grounds",
            RGBColor(60, 110, 200),
            "teapot scene, ground 65² / 129² / 257²",
        ),
        (
            "spread",
            RGBColor(40, 160, 80),
            "2–32 objects 13 apart on a 129² ground",
        ),
        (
            "dense",
            RGBColor(220, 90, 40),
            "2–16 objects 1.6 apart on a 129² ground",
        ),
    ] {
        let pts: Vec<(f64, f64)> = r
            .points
            .iter()
            .filter(|p| p.series == series)
            .map(|p| (p.merged, p.move_seconds))
            .collect();
        chart
            .draw_series(pts.iter().map(|p| Circle::new(*p, 5, c.filled())))
            .map_err(|x| e(x.to_string()))?
            .label(label)
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|x| e(x.to_string()))?;
    root.present().map_err(|x| e(x.to_string()))
}
