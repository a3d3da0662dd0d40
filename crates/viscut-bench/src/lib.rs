//! # viscut-bench
//!
//! `viscut bench`: the paper's Table 1 and Figs. 8 and 9, measured here.
//!
//! For each scene (teapot, bunny; `scenes/*.toml`), on the same precomputed data and the
//! same sequence of edits, three engines run side by side:
//!
//! | method | cuts | merge |
//! |---|---|---|
//! | baseline [2] + [6] | index-coded, f32 values | overlap search |
//! | paper | height-coded, 1-bit values | the counter merge, step by step |
//! | ours | height-coded, 1-bit values | counter merge with runs |
//!
//! The baseline's data is ours re-encoded losslessly (`viscut convert`), so the three
//! shade the same cuts; the bench checks they give the same colours within rounding.
//! Each run times a BRDF edit (the Blinn-Phong exponent), a view change, a lighting
//! rotation and 10 object moves (time from the move to all colours updated, and the
//! merge alone); the engines take turns in a rotating order, and medians over the runs
//! are reported. Errors are against the brute-force reference.

mod figures;
mod plots;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use glam::Vec3;
use serde::Serialize;
use viscut_core::brdf::{BlinnPhong, Brdf};
use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::format::DataFile;
use viscut_render::RenderError;
use viscut_render::camera::Camera;
use viscut_render::compare::{ErrorStats, error_stats};
use viscut_render::contact::{ContactError, contact_errors};
use viscut_render::engine::{Engine, MergeMethod, Object, ObjectKind};
use viscut_render::image_io::to_srgb8;
use viscut_scene::build::{BuildOptions, build_engine, scene_camera};
use viscut_scene::reference::reference_colors;
use viscut_scene::scene::Scene;
use viscut_trace::Backend;

pub use figures::write_figures;
pub use plots::write_plots;

/// Errors of the bench.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// Reading a scene, making its data, building its engine or tracing its reference
    /// failed.
    #[error(transparent)]
    Build(#[from] viscut_scene::BuildError),
    /// The core refused something.
    #[error(transparent)]
    Core(#[from] viscut_core::CoreError),
    /// A plot could not be drawn.
    #[error("plot {0}: {1}")]
    Plot(PathBuf, String),
    /// I/O.
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
}

/// The paper's two scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BenchScene {
    /// Two Utah teapots and a ground (Fig. 8).
    Teapot,
    /// The Stanford bunny and a ground (Fig. 9).
    Bunny,
}

impl BenchScene {
    /// The scene's name.
    pub fn name(self) -> &'static str {
        match self {
            BenchScene::Teapot => "teapot",
            BenchScene::Bunny => "bunny",
        }
    }

    /// The paper's Table 1 row: vertices, objects, data [2]+[6] (MB), times [2]+[6]
    /// (edit, move, s), data of the paper's method (MB), its times (edit, move, s).
    pub fn paper(self) -> PaperRow {
        match self {
            BenchScene::Teapot => PaperRow {
                vertices: 11_565,
                objects: 3,
                base_mb: 266.0,
                base_edit: 0.13,
                base_move: 2.03,
                paper_mb: 97.0,
                paper_edit: 0.13,
                paper_move: 1.79,
            },
            BenchScene::Bunny => PaperRow {
                vertices: 40_172,
                objects: 2,
                base_mb: 251.0,
                base_edit: 0.50,
                base_move: 3.41,
                paper_mb: 117.0,
                paper_edit: 0.50,
                paper_move: 3.36,
            },
        }
    }

    /// The object moved and its 10 translations (the same for every method).
    fn moves(self, scene: &Scene) -> (usize, Vec<Vec3>) {
        let (i, start) = match self {
            BenchScene::Teapot => (1, Vec3::from(scene.file.objects[1].translation)),
            BenchScene::Bunny => (0, Vec3::from(scene.file.objects[0].translation)),
        };
        let path = (1..=10)
            .map(|k| {
                let a = k as f32 * 0.45;
                start + Vec3::new(-0.35 * (1.0 - a.cos()), 0.0, 0.4 * a.sin())
            })
            .collect();
        (i, path)
    }
}

impl std::str::FromStr for BenchScene {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "teapot" => Ok(BenchScene::Teapot),
            "bunny" => Ok(BenchScene::Bunny),
            _ => Err(format!(
                "unknown bench scene {s:?} (expected teapot, bunny or all)"
            )),
        }
    }
}

/// A row of the paper's Table 1.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PaperRow {
    /// Vertices.
    pub vertices: usize,
    /// Objects.
    pub objects: usize,
    /// Data of [2]+[6], MB.
    pub base_mb: f64,
    /// BRDF edit / view / lighting time of [2]+[6], s.
    pub base_edit: f64,
    /// Object move time of [2]+[6], s.
    pub base_move: f64,
    /// Data of the paper's method, MB.
    pub paper_mb: f64,
    /// Edit time of the paper's method, s.
    pub paper_edit: f64,
    /// Move time of the paper's method, s.
    pub paper_move: f64,
}

/// Options of a bench run.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    /// Scenes to run.
    pub scenes: Vec<BenchScene>,
    /// Runs per method (at least 5 for the report).
    pub runs: usize,
    /// Small version: N = 2^10, fields of 4 spheres × 6 × 4 × 4 and 24 rings × 32 sectors,
    /// small images.
    pub quick: bool,
    /// Output folder (data cache, figures, plots, JSON).
    pub out: PathBuf,
    /// Folder of the scene files.
    pub scenes_dir: PathBuf,
    /// Ray tracing back end.
    pub backend: Backend,
    /// Render Figs. 8 and 9 and their references.
    pub figures: bool,
    /// Sweep SVC thresholds on the bunny for the error-against-size plot.
    pub sweep: bool,
    /// Progress on standard error.
    pub progress: bool,
}

/// What one method measured on one scene.
#[derive(Clone, Debug, Serialize)]
pub struct MethodResult {
    /// Method name.
    pub method: String,
    /// Cut coding and value codings.
    pub encoding: String,
    /// SVC + VCF bytes (cuts and offsets).
    pub data_bytes: u64,
    /// SVC bytes.
    pub svc_bytes: u64,
    /// VCF bytes.
    pub vcf_bytes: u64,
    /// Median BRDF edit time (s).
    pub brdf_edit: f64,
    /// Median view change time (s).
    pub view_change: f64,
    /// Median lighting rotation time (s).
    pub light_change: f64,
    /// Median object move time: from the move to all colours updated (s).
    pub object_move: f64,
    /// Median merge time of a move, field lookups and ground cuts included (s).
    pub merge: f64,
    /// Median time of the merge traversal alone in a move (s).
    pub traversal: f64,
    /// Median vertices merged per move.
    pub merged_vertices: f64,
    /// Time of the first full merge of every vertex (s).
    pub full_merge: f64,
    /// Mean merged cut size (nodes).
    pub mean_cut: f64,
    /// Error against the brute-force reference.
    pub error: ErrorStats,
    /// Every sample, for the record: (edit, view, light, move, merge) per run and move.
    pub samples: Samples,
}

/// Raw timings.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Samples {
    /// BRDF edits.
    pub brdf_edit: Vec<f64>,
    /// View changes.
    pub view_change: Vec<f64>,
    /// Lighting rotations.
    pub light_change: Vec<f64>,
    /// Object moves.
    pub object_move: Vec<f64>,
    /// Merges of the moves.
    pub merge: Vec<f64>,
    /// The merge traversal alone in the moves.
    pub traversal: Vec<f64>,
    /// Vertices merged per move.
    pub merged: Vec<usize>,
}

/// What one scene measured.
#[derive(Clone, Debug, Serialize)]
pub struct SceneResult {
    /// The scene.
    pub scene: BenchScene,
    /// Vertices.
    pub vertices: usize,
    /// Objects.
    pub objects: usize,
    /// N.
    pub directions: usize,
    /// Seconds to build (precomputation when the cache was empty).
    pub build_seconds: f64,
    /// Seconds of the brute-force reference.
    pub reference_seconds: f64,
    /// The methods: baseline, paper, ours.
    pub methods: Vec<MethodResult>,
    /// Largest colour difference between any two methods, over the reference's RMS.
    pub max_method_difference: f64,
    /// Largest difference between any two methods' final images, in 8-bit sRGB levels
    /// (0 or 1 is rounding).
    pub max_image_difference: u8,
    /// Error of ours near contact (2%, 5%, 10% of the smallest object's extent) against
    /// the mean error, at the starting state.
    pub contact: Vec<ContactError>,
    /// The paper's figures for this scene.
    pub paper: PaperRow,
}

impl SceneResult {
    fn get(&self, name: &str) -> &MethodResult {
        self.methods
            .iter()
            .find(|m| m.method == name)
            .expect("every method is measured")
    }

    /// Ours over the baseline: (data, move time, merge time, traversal time).
    pub fn ratios(&self) -> (f64, f64, f64, f64) {
        let (b, o) = (self.get(BASELINE), self.get(OURS));
        (
            o.data_bytes as f64 / b.data_bytes as f64,
            o.object_move / b.object_move,
            o.merge / b.merge,
            o.traversal / b.traversal,
        )
    }
}

/// A point of the threshold sweep.
#[derive(Clone, Debug, Serialize)]
pub struct SweepPoint {
    /// What the SVCs hold.
    pub function: String,
    /// SVC error threshold.
    pub svc_error: f32,
    /// SVC solid-angle threshold.
    pub svc_solid_angle: f32,
    /// Data bytes height-coded.
    pub data_bytes: u64,
    /// Data bytes of the baseline encoding.
    pub baseline_bytes: u64,
    /// Error against the reference.
    pub error: ErrorStats,
}

/// A whole bench run.
#[derive(Clone, Debug, Serialize)]
pub struct BenchReport {
    /// The machine, as /proc/cpuinfo names it, and its core count.
    pub machine: String,
    /// Runs per method.
    pub runs: usize,
    /// Whether this was the small version.
    pub quick: bool,
    /// The ray tracing back end.
    pub backend: String,
    /// The scenes.
    pub scenes: Vec<SceneResult>,
    /// The threshold sweep, if run.
    pub sweep: Vec<SweepPoint>,
}

/// Name of the baseline method.
pub const BASELINE: &str = "baseline [2]+[6]";
/// Name of the paper's method.
pub const PAPER: &str = "paper";
/// Name of our method.
pub const OURS: &str = "ours";

/// The machine this runs on.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    format!("{cpu}, {cores} cores")
}

fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// Loads a bench scene, made small for `quick`, with its cache under `out`.
pub fn load_scene(which: BenchScene, opts: &BenchOptions) -> Result<Scene, BenchError> {
    let path = opts.scenes_dir.join(format!("{}.toml", which.name()));
    let mut s = Scene::load(&path).map_err(viscut_scene::BuildError::from)?;
    let cache = opts.out.join(format!(
        "cache-{}{}",
        which.name(),
        if opts.quick { "-quick" } else { "" }
    ));
    let cache = std::path::absolute(&cache).map_err(|e| BenchError::Io(cache.clone(), e))?;
    s.file.precompute.data_dir = Some(cache);
    if opts.quick {
        let p = &mut s.file.precompute;
        p.log2_n = Some(10);
        p.spheres = Some(4);
        p.grid = Some(4);
        p.ground_rings = Some(16);
        p.ground_far_rings = Some(8);
        p.ground_sectors = Some(32);
        s.file.image.width = 320;
        s.file.image.height = 180;
        s.file.image.samples = 1;
    }
    // Table 1 and Fig. 9 time Blinn-Phong edits: mesh objects start at α = 15.
    for o in &mut s.file.objects {
        if o.primitive.is_none() && !matches!(o.material, Brdf::BlinnPhong(_)) {
            o.material = Brdf::BlinnPhong(BlinnPhong {
                diffuse: o.material.diffuse().map(|c| c * 0.85),
                specular: [0.25; 3],
                exponent: 15.0,
            });
        }
    }
    Ok(s)
}

/// Re-encodes an object's data file for the baseline (index coding, f32 values),
/// reusing a current one.
fn baseline_data(d: &DataFile) -> Result<Arc<DataFile>, BenchError> {
    let path = d.path().with_extension("index-f32.vcut");
    if let Ok(f) = DataFile::open(&path, Some(&d.params().source_hash))
        && f.params().coding == CutCoding::Index
        && f.params().svc_values == ValueCoding::F32
    {
        return Ok(Arc::new(f));
    }
    let r = d.reencode(CutCoding::Index, ValueCoding::F32, ValueCoding::F32)?;
    r.write(&path)?;
    Ok(Arc::new(DataFile::open(
        &path,
        Some(&r.params.source_hash),
    )?))
}

fn data_bytes(e: &Engine) -> (u64, u64) {
    let mut seen = std::collections::HashSet::new();
    let (mut s, mut v) = (0u64, 0u64);
    for o in e.objects() {
        if let ObjectKind::Mesh { data, .. } = &o.kind
            && seen.insert(data.path().to_path_buf())
        {
            let st = data.stats();
            let p = data.params();
            let bytes = |x: &viscut_core::format::SectionStats| match p.coding {
                CutCoding::Height => x.height_bytes,
                CutCoding::Index => x.index_bytes,
            } as u64;
            s += bytes(&st.svc);
            // The fields: the spheres' VCF cuts and the ground field's.
            v += st.vcf.as_ref().map_or(0, bytes) + st.ground.as_ref().map_or(0, bytes);
        }
    }
    (s, v)
}

/// Every vertex colour of the scene, object after object.
pub(crate) fn colors(e: &Engine) -> Vec<Vec3> {
    e.all_colors().iter().flatten().copied().collect()
}

struct Contender {
    name: &'static str,
    engine: Engine,
    samples: Samples,
    full_merge: f64,
}

/// Runs one scene.
pub fn bench_scene(which: BenchScene, opts: &BenchOptions) -> Result<SceneResult, BenchError> {
    let scene = load_scene(which, opts)?;
    let t = Instant::now();
    let (ours, _) = build_engine(
        &scene,
        &BuildOptions {
            backend: opts.backend,
            progress: opts.progress,
            method: MergeMethod::Counter,
            force: false,
        },
    )?;
    let build_seconds = t.elapsed().as_secs_f64();
    let params = scene.precompute_params();
    let camera = scene_camera(&scene, &ours);
    let eye = camera.position;
    // The baseline: the same cuts, index-coded with f32 values, overlap search.
    let mut base_objects: Vec<Object> = ours.objects().to_vec();
    for o in &mut base_objects {
        if let ObjectKind::Mesh { data, .. } = &mut o.kind {
            *data = baseline_data(data)?;
        }
    }
    let base = Engine::new(
        ours.tree().clone(),
        base_objects,
        ours.environment().clone(),
        MergeMethod::Overlap,
        params.svc,
        params.svc_function,
    )?;
    let paper = Engine::new(
        ours.tree().clone(),
        ours.objects().to_vec(),
        ours.environment().clone(),
        MergeMethod::CounterLiteral,
        params.svc,
        params.svc_function,
    )?;
    let mut cs: Vec<Contender> = [(BASELINE, base), (PAPER, paper), (OURS, ours)]
        .into_iter()
        .map(|(name, engine)| Contender {
            name,
            engine,
            samples: Samples::default(),
            full_merge: 0.0,
        })
        .collect();
    for c in &mut cs {
        c.full_merge = c.engine.update(eye).merge;
    }
    // The reference at the starting state, and each method's error.
    let t = Instant::now();
    let (refc, _) = reference_colors(
        &cs[2].engine,
        eye,
        opts.backend,
        params.ray_offset,
        opts.progress,
    )?;
    let reference_seconds = t.elapsed().as_secs_f64();
    // Error near contact (ours; the methods agree), at δ = 2%, 5% and 10% of the
    // smallest mesh object's extent.
    let contact = {
        let e = &cs[2].engine;
        let extent = e
            .objects()
            .iter()
            .filter(|o| matches!(o.kind, ObjectKind::Mesh { .. }))
            .map(|o| {
                let (lo, hi) = o.mesh.bounds();
                (hi - lo).max_element()
            })
            .fold(f32::INFINITY, f32::min);
        contact_errors(
            e.objects(),
            e.all_colors(),
            &refc,
            &[0.02 * extent, 0.05 * extent, 0.1 * extent],
        )
    };
    let refc: Vec<Vec3> = refc.into_iter().flatten().collect();
    let starts: Vec<Vec<Vec3>> = cs.iter().map(|c| colors(&c.engine)).collect();
    let errors: Vec<ErrorStats> = starts.iter().map(|c| error_stats(c, &refc)).collect();
    let ref_rms = errors[2].reference_rms.max(1e-30);
    let mut max_diff = 0.0f64;
    for (a, ca) in starts.iter().enumerate() {
        for cb in &starts[a + 1..] {
            for (x, y) in ca.iter().zip(cb) {
                max_diff = max_diff.max((*x - *y).length() as f64 / ref_rms);
            }
        }
    }
    let (mover, path) = which.moves(&scene);
    let edit_obj = (0..scene.file.objects.len())
        .find(|&i| scene.file.objects[i].primitive.is_none())
        .unwrap_or(0);
    for run in 0..opts.runs {
        let order: Vec<usize> = (0..cs.len()).map(|k| (k + run) % cs.len()).collect();
        for &ci in &order {
            let c = &mut cs[ci];
            let e = &mut c.engine;
            if opts.progress {
                eprint!(
                    "\r{}: run {}/{} {:<20}",
                    which.name(),
                    run + 1,
                    opts.runs,
                    c.name
                );
            }
            // A BRDF edit: the Blinn-Phong exponent.
            let mut brdf = e.objects()[edit_obj].brdf.clone();
            let alpha = if run % 2 == 0 { 70.0 } else { 15.0 };
            let _ = brdf.set("exponent", viscut_core::brdf::ParamValue::Scalar(alpha));
            let t = Instant::now();
            e.set_brdf(edit_obj, brdf);
            e.update(eye);
            c.samples.brdf_edit.push(t.elapsed().as_secs_f64());
            // A view change, and back (untimed).
            let other = camera.orbit(0.25 + 0.05 * run as f32, 0.05).position;
            let t = Instant::now();
            e.update(other);
            c.samples.view_change.push(t.elapsed().as_secs_f64());
            e.update(eye);
            // A lighting rotation.
            let t = Instant::now();
            e.set_rotation(((run + 1) as f32 * 17.0).to_radians())?;
            e.update(eye);
            c.samples.light_change.push(t.elapsed().as_secs_f64());
            // Ten moves.
            for p in &path {
                let t = Instant::now();
                e.move_object(mover, *p);
                let u = e.update(eye);
                c.samples.object_move.push(t.elapsed().as_secs_f64());
                c.samples.merge.push(u.merge);
                c.samples.traversal.push(u.traversal);
                c.samples.merged.push(u.merged);
            }
        }
    }
    if opts.progress {
        eprintln!();
    }
    // After the same sequence the three must still agree.
    let finals: Vec<Vec<Vec3>> = cs.iter().map(|c| colors(&c.engine)).collect();
    for f in &finals[..2] {
        for (x, y) in f.iter().zip(&finals[2]) {
            max_diff = max_diff.max((*x - *y).length() as f64 / ref_rms);
        }
    }
    // And so must their images.
    let im = &scene.file.image;
    let images: Vec<Vec<u8>> = cs
        .iter()
        .map(|c| {
            let img = c.engine.draw(&camera, im.width, im.height, im.samples);
            to_srgb8(&img, im.exposure, im.tonemap)
        })
        .collect();
    let max_image_difference = images[..2]
        .iter()
        .flat_map(|a| a.iter().zip(&images[2]).map(|(x, y)| x.abs_diff(*y)))
        .max()
        .unwrap_or(0);
    let vertices = cs[0].engine.vertex_count();
    let objects = cs[0].engine.objects().len();
    let directions = cs[0].engine.tree().leaf_count();
    let methods = cs
        .into_iter()
        .zip(errors)
        .map(|(c, error)| {
            let (svc, vcf) = data_bytes(&c.engine);
            let enc = match c.engine.method() {
                MergeMethod::Overlap => "index, f32 values".to_string(),
                _ => format!(
                    "height, {} / {} values",
                    params.svc_values.name(),
                    params.vcf_values.name()
                ),
            };
            let s = &c.samples;
            MethodResult {
                method: c.name.to_string(),
                encoding: enc,
                data_bytes: svc + vcf,
                svc_bytes: svc,
                vcf_bytes: vcf,
                brdf_edit: median(&s.brdf_edit),
                view_change: median(&s.view_change),
                light_change: median(&s.light_change),
                object_move: median(&s.object_move),
                merge: median(&s.merge),
                traversal: median(&s.traversal),
                merged_vertices: median(&s.merged.iter().map(|&m| m as f64).collect::<Vec<_>>()),
                full_merge: c.full_merge,
                mean_cut: c.engine.mean_cut_size(),
                error,
                samples: c.samples,
            }
        })
        .collect();
    Ok(SceneResult {
        scene: which,
        vertices,
        objects,
        directions,
        build_seconds,
        reference_seconds,
        methods,
        max_method_difference: max_diff,
        max_image_difference,
        contact,
        paper: which.paper(),
    })
}

/// The SVC threshold sweep on the bunny: data size and error for the visibility SVCs
/// under several solid-angle thresholds, and for the paper's V·cos SVCs under several
/// error thresholds.
pub fn sweep(opts: &BenchOptions) -> Result<Vec<SweepPoint>, BenchError> {
    let base = load_scene(BenchScene::Bunny, opts)?;
    let mut points = Vec::new();
    let mut reference: Option<Vec<Vec3>> = None;
    let configs: Vec<(&str, f32, f32)> = vec![
        ("visibility", 0.0, 0.05),
        ("visibility", 0.0, 0.025),
        ("visibility", 0.0, 0.0125),
        ("visibility", 0.0, 0.00625),
        ("visibility-cosine", 0.04, 0.0125),
        ("visibility-cosine", 0.02, 0.0125),
        ("visibility-cosine", 0.01, 0.0125),
        ("visibility-cosine", 0.005, 0.00625),
    ];
    for (function, err, sa) in configs {
        let mut s = base.clone();
        let p = &mut s.file.precompute;
        p.svc_function = Some(function.parse()?);
        p.svc_error = Some(err);
        p.svc_solid_angle = Some(sa);
        p.svc_values = Some(if function == "visibility" {
            ValueCoding::Bit
        } else {
            ValueCoding::U8
        });
        if opts.progress {
            eprintln!("sweep: {function}, error {err}, solid angle {sa}");
        }
        let (mut e, _) = build_engine(
            &s,
            &BuildOptions {
                backend: opts.backend,
                progress: opts.progress,
                method: MergeMethod::Counter,
                force: false,
            },
        )?;
        let cam = scene_camera(&s, &e);
        e.update(cam.position);
        if reference.is_none() {
            let (r, _) = reference_colors(
                &e,
                cam.position,
                opts.backend,
                s.precompute_params().ray_offset,
                opts.progress,
            )?;
            reference = Some(r.into_iter().flatten().collect());
        }
        let error = error_stats(&colors(&e), reference.as_ref().expect("computed above"));
        let (svc, vcf) = data_bytes(&e);
        let mut baseline = 0u64;
        let mut seen = std::collections::HashSet::new();
        for o in e.objects() {
            if let ObjectKind::Mesh { data, .. } = &o.kind
                && seen.insert(data.path().to_path_buf())
            {
                baseline += data.stats().baseline_bytes() as u64;
            }
        }
        points.push(SweepPoint {
            function: function.into(),
            svc_error: err,
            svc_solid_angle: sa,
            data_bytes: svc + vcf,
            baseline_bytes: baseline,
            error,
        });
    }
    Ok(points)
}

/// Runs the bench.
pub fn run(opts: &BenchOptions) -> Result<BenchReport, BenchError> {
    std::fs::create_dir_all(&opts.out).map_err(|e| BenchError::Io(opts.out.clone(), e))?;
    let mut scenes = Vec::new();
    for s in &opts.scenes {
        scenes.push(bench_scene(*s, opts)?);
    }
    let sweep = if opts.sweep { sweep(opts)? } else { Vec::new() };
    Ok(BenchReport {
        machine: machine(),
        runs: opts.runs,
        quick: opts.quick,
        backend: opts.backend.name().into(),
        scenes,
        sweep,
    })
}

/// The report as Markdown: a table laid out like the paper's Table 1 with the paper's
/// figures beside ours, then the breakdown and the ratios.
pub fn markdown(r: &BenchReport) -> String {
    let mb = |b: u64| b as f64 / 1e6;
    let mut s = String::new();
    s += &format!(
        "Machine: {}; ray tracing back end: {}; {} runs per method, medians{}.\n\n",
        r.machine,
        r.backend,
        r.runs,
        if r.quick {
            " (quick version: N = 2^10, small fields)"
        } else {
            ""
        }
    );
    s += "| scene | vertices | objects | data [2]+[6] | time [2]+[6] | data, paper's method | time, paper's method | data, ours | time, ours |\n";
    s += "|---|---|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        let p = sc.paper;
        let (b, pm, o) = (sc.get(BASELINE), sc.get(PAPER), sc.get(OURS));
        s += &format!(
            "| {} (paper) | {} | {} | {:.0} MB | {:.2} / {:.2} s | {:.0} MB | {:.2} / {:.2} s | — | — |\n",
            sc.scene.name(),
            p.vertices,
            p.objects,
            p.base_mb,
            p.base_edit,
            p.base_move,
            p.paper_mb,
            p.paper_edit,
            p.paper_move
        );
        s += &format!(
            "| {} (here) | {} | {} | {:.1} MB | {:.3} / {:.3} s | {:.1} MB | {:.3} / {:.3} s | {:.1} MB | {:.3} / {:.3} s |\n",
            sc.scene.name(),
            sc.vertices,
            sc.objects,
            mb(b.data_bytes),
            b.brdf_edit,
            b.object_move,
            mb(pm.data_bytes),
            pm.brdf_edit,
            pm.object_move,
            mb(o.data_bytes),
            o.brdf_edit,
            o.object_move
        );
    }
    s += "\nTime = BRDF edit / object move, as in the paper. \"Paper's method\" here is height-coded data and the counter merge as METHOD.md writes it; \"ours\" the same data with our counter merge (runs). *Merge proper* is the merge traversal alone (the three algorithms); the *merge stage* adds what every method does alike before it: the field lookups and the ground's exact cuts (see docs/DESIGN.md, \"The ground\").\n\n";
    s += "| scene | method | encoding | SVC MB | VCF MB | BRDF edit s | view s | lighting s | move s | merge stage s | merge proper s | vertices merged / move | full merge s | mean cut | rel. RMS error | max error |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        for m in &sc.methods {
            s += &format!(
                "| {} | {} | {} | {:.2} | {:.2} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.0} | {:.3} | {:.0} | {:.3}% | {:.3} |\n",
                sc.scene.name(),
                m.method,
                m.encoding,
                mb(m.svc_bytes),
                mb(m.vcf_bytes),
                m.brdf_edit,
                m.view_change,
                m.light_change,
                m.object_move,
                m.merge,
                m.traversal,
                m.merged_vertices,
                m.full_merge,
                m.mean_cut,
                100.0 * m.error.rel_rms,
                m.error.max_rel
            );
        }
    }
    s += "\n| scene | data ours / [2]+[6] (paper: teapot 0.36, bunny 0.47; target ≤ 0.30) | move ours / [2]+[6] (paper: 0.88, 0.99) | merge proper ours / [2]+[6] (target ≤ 0.67) | merge proper paper's / [2]+[6] | merge stage ours / [2]+[6] | largest colour difference between methods | largest image difference (8-bit levels) |\n";
    s += "|---|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        let (d, mv, mg, tr) = sc.ratios();
        let pt = sc.get(PAPER).traversal / sc.get(BASELINE).traversal;
        s += &format!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2e} × reference RMS | {} |\n",
            sc.scene.name(),
            d,
            mv,
            tr,
            pt,
            mg,
            sc.max_method_difference,
            sc.max_image_difference
        );
    }
    s += "\nError near contact (ours, starting state): vertices closer than δ to another object's surface, their mean absolute error over all vertices' (the claim: ≤ 2).\n\n| scene | δ | vertices | mean abs. error near contact | mean abs. error, all | ratio | rel. RMS near contact |\n|---|---|---|---|---|---|---|\n";
    for sc in &r.scenes {
        for c in &sc.contact {
            s += &format!(
                "| {} | {:.3} | {} | {:.4} | {:.4} | {:.2} | {:.3}% |\n",
                sc.scene.name(),
                c.delta,
                c.vertices,
                c.mean_abs,
                c.mean_abs_all,
                c.ratio,
                100.0 * c.rel_rms
            );
        }
    }
    if !r.sweep.is_empty() {
        s += "\n| SVC | error threshold | solid-angle threshold (sr) | data (height-coded) MB | data [2]+[6] MB | rel. RMS error |\n|---|---|---|---|---|---|\n";
        for p in &r.sweep {
            s += &format!(
                "| {} | {} | {} | {:.1} | {:.1} | {:.3}% |\n",
                p.function,
                p.svc_error,
                p.svc_solid_angle,
                mb(p.data_bytes),
                mb(p.baseline_bytes),
                100.0 * p.error.rel_rms
            );
        }
    }
    s
}

/// Writes the JSON report atomically.
pub fn write_json(path: &Path, r: &BenchReport) -> Result<(), BenchError> {
    let text = serde_json::to_string_pretty(r).expect("reports serialise");
    viscut_core::format::write_atomic(path, text.as_bytes())
        .map_err(|e| BenchError::Io(path.to_path_buf(), e))
}

/// The camera of a bench scene's engine.
pub fn camera_of(scene: &Scene, e: &Engine) -> Camera {
    scene_camera(scene, e)
}
