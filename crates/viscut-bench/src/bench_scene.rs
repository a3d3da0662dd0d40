//! One scene measured: the three engines built on the same data, checked against the
//! brute-force reference and each other at the starting state, timed on the same
//! sequence of edits, checked against each other again, and summarised by medians: one
//! row of Table 1 (`../shared/design/METHOD.md`, "The paper's results").

use std::time::Instant;

use glam::Vec3;
use viscut_precompute::PrecomputeParams;
use viscut_render::camera::Camera;
use viscut_render::compare::{ErrorStats, error_stats};
use viscut_render::contact::{
    ContactError, ObjectContact, contact_by_object, contact_distances, contact_errors,
};
use viscut_render::engine::{Engine, MergeMethod, ObjectKind};
use viscut_render::image_io::to_srgb8;
use viscut_render::raster::draw;
use viscut_scene::build::{build_engine, scene_camera};
use viscut_scene::reference::{ReferenceOptions, reference_colors};
use viscut_scene::scene::Scene;

use crate::engines::{colors, data_bytes, encoding, three_engines};
use crate::preview::measure_preview;
use crate::stats::{
    max_difference_to_ours, max_image_difference, max_pairwise_difference, median, median_count,
};
use crate::timing::{Contender, EditSequence, time_runs};
use crate::{
    BenchError, BenchOptions, BenchScene, MethodResult, PerMethod, SceneResult, load_scene,
};

/// The starting state, against the brute-force reference.
struct StartState {
    /// Seconds of the reference.
    reference_seconds: f64,
    /// Error of ours near contact.
    contact: Vec<ContactError>,
    /// Error of ours near contact (δ = 2%), object by object.
    contact_objects: Vec<ObjectContact>,
    /// Each method's error.
    errors: PerMethod<ErrorStats>,
    /// The scale of colour differences: the reference's RMS (at least 1e-30).
    reference_rms: f64,
    /// Largest colour difference between any two methods, over `reference_rms`.
    max_difference: f64,
}

/// Ours, built (precomputing what the cache lacks), and the seconds it took.
fn build_ours(scene: &Scene, opts: &BenchOptions) -> Result<(Engine, f64), BenchError> {
    let t = Instant::now();
    let (ours, _) = build_engine(scene, &opts.build_options())?;
    Ok((ours, t.elapsed().as_secs_f64()))
}

/// The smallest mesh object's extent, the unit of the near-contact distances.
fn smallest_extent(e: &Engine) -> f32 {
    e.objects()
        .iter()
        .filter(|o| matches!(o.kind, ObjectKind::Mesh { .. }))
        .map(|o| {
            let (lo, hi) = o.mesh.bounds();
            (hi - lo).max_element()
        })
        .fold(f32::INFINITY, f32::min)
}

/// Error near contact at δ = 2% of the smallest mesh object's extent, object by object.
pub(crate) fn contact_objects(e: &Engine, reference: &[Vec<Vec3>]) -> Vec<ObjectContact> {
    let delta = 0.02 * smallest_extent(e);
    let dist = contact_distances(e.objects(), delta);
    contact_by_object(e.objects(), &dist, e.all_colors(), reference, delta)
}

/// Error near contact at δ = 2%, 5% and 10% of the smallest mesh object's extent.
fn contact_error(e: &Engine, reference: &[Vec<Vec3>]) -> Vec<ContactError> {
    let extent = smallest_extent(e);
    contact_errors(
        e.objects(),
        e.all_colors(),
        reference,
        &[0.02 * extent, 0.05 * extent, 0.1 * extent],
    )
}

/// The reference at the starting state, each method's error, and how far they differ.
fn measure_start(
    cs: &PerMethod<Contender>,
    eye: Vec3,
    params: &PrecomputeParams,
    opts: &BenchOptions,
) -> Result<StartState, BenchError> {
    let t = Instant::now();
    let (refc, _) = reference_colors(
        &cs.ours.engine,
        eye,
        &ReferenceOptions {
            backend: opts.backend,
            ray_offset: params.ray_offset,
            progress: opts.progress,
        },
    )?;
    let reference_seconds = t.elapsed().as_secs_f64();
    // Error near contact: ours (the methods agree).
    let contact = contact_error(&cs.ours.engine, &refc);
    let contact_objects = contact_objects(&cs.ours.engine, &refc);
    let refc: Vec<Vec3> = refc.into_iter().flatten().collect();
    let starts = cs.map_ref(|_, c| colors(&c.engine));
    let errors = starts.map_ref(|_, c| error_stats(c, &refc));
    let reference_rms = errors.ours.reference_rms.max(1e-30);
    Ok(StartState {
        reference_seconds,
        contact,
        contact_objects,
        max_difference: max_pairwise_difference(&starts, reference_rms),
        errors,
        reference_rms,
    })
}

/// The object whose BRDF is edited: the first mesh object (else the first).
fn edit_object(scene: &Scene) -> usize {
    (0..scene.file.objects.len())
        .find(|&i| scene.file.objects[i].primitive.is_none())
        .unwrap_or(0)
}

/// Every method's final image, in 8-bit sRGB.
fn final_images(cs: &PerMethod<Contender>, scene: &Scene, camera: &Camera) -> PerMethod<Vec<u8>> {
    let im = &scene.file.image;
    cs.map_ref(|_, c| {
        let img = draw(&c.engine, camera, im.size());
        to_srgb8(&img, im.exposure, im.tonemap)
    })
}

/// What method `m` measured: its data, the medians of its timings, its error.
fn method_result(
    m: MergeMethod,
    c: Contender,
    error: ErrorStats,
    params: &PrecomputeParams,
) -> MethodResult {
    let (svc, vcf) = data_bytes(&c.engine);
    let s = &c.samples;
    MethodResult {
        method: m,
        encoding: encoding(c.engine.method(), params),
        data_bytes: svc + vcf,
        svc_bytes: svc,
        vcf_bytes: vcf,
        brdf_edit: median(&s.brdf_edit),
        view_change: median(&s.view_change),
        light_change: median(&s.light_change),
        object_move: median(&s.object_move),
        object_turn: median(&s.object_turn),
        merge: median(&s.merge),
        traversal: median(&s.traversal),
        merged_vertices: median_count(&s.merged),
        full_merge: c.full_merge,
        mean_cut: c.engine.mean_cut_size(),
        error,
        samples: c.samples,
    }
}

/// Runs one scene.
pub fn bench_scene(which: BenchScene, opts: &BenchOptions) -> Result<SceneResult, BenchError> {
    let scene = load_scene(which, opts)?;
    let (ours, build_seconds) = build_ours(&scene, opts)?;
    let params = scene.precompute_params();
    let camera = scene_camera(&scene, &ours);
    let eye = camera.position;
    let engines = three_engines(ours, &params)?;
    let mut cs = engines.map(|_, e| Contender::new(e, eye));
    let start = measure_start(&cs, eye, &params, opts)?;
    let moves = which.moves(&scene);
    let seq = EditSequence {
        camera: &camera,
        eye,
        edit_object: edit_object(&scene),
        moves: &moves,
    };
    time_runs(&mut cs, &seq, which, opts)?;
    // After the same sequence the three must still agree, and so must their images.
    let finals = cs.map_ref(|_, c| colors(&c.engine));
    let max_diff = max_difference_to_ours(start.max_difference, &finals, start.reference_rms);
    let max_image_difference = max_image_difference(&final_images(&cs, &scene, &camera));
    let preview = measure_preview(&mut cs.ours.engine, (&moves, eye), &params, opts)?;
    let e = &cs.baseline.engine;
    let (vertices, objects, directions) =
        (e.vertex_count(), e.objects().len(), e.tree().leaf_count());
    let errors = start.errors;
    let methods = cs.map(|m, c| method_result(m, c, *errors.get(m), &params));
    Ok(SceneResult {
        scene: which,
        vertices,
        objects,
        directions,
        build_seconds,
        reference_seconds: start.reference_seconds,
        methods,
        max_method_difference: max_diff,
        max_image_difference,
        contact: start.contact,
        contact_objects: start.contact_objects,
        paper: which.paper(),
        preview: Some(preview),
    })
}
