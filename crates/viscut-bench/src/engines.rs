//! The three engines on the same precomputed data: ours as built, the paper's literal
//! counter merge on the same objects, and the baseline on the same cuts re-encoded
//! losslessly (index coding, f32 values; `viscut convert`), so that all three shade the
//! same cuts (`../shared/design/METHOD.md`, "The compact cut"). Also what their data
//! weighs and the colours they give.

use std::collections::HashSet;
use std::sync::Arc;

use glam::Vec3;
use viscut_core::cut::{CutCoding, ValueCoding};
use viscut_core::format::{DataFile, SectionStats};
use viscut_precompute::PrecomputeParams;
use viscut_render::engine::{Engine, GroundSvcParams, MergeMethod, Object, ObjectKind};

use crate::{BenchError, BenchOptions, PerMethod};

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

/// The three engines from ours: the baseline (built first: it may write the re-encoded
/// files), then the paper's on the same objects as ours.
pub(crate) fn three_engines(
    ours: Engine,
    params: &PrecomputeParams,
) -> Result<PerMethod<Engine>, BenchError> {
    // The baseline: the same cuts, index-coded with f32 values, overlap search.
    let mut base_objects: Vec<Object> = ours.objects().to_vec();
    for o in &mut base_objects {
        if let ObjectKind::Mesh { data, .. } = &mut o.kind {
            *data = baseline_data(data)?;
        }
    }
    let ground = GroundSvcParams {
        select: params.svc,
        function: params.svc_function,
    };
    let baseline = Engine::with_ground_svc(
        ours.tree().clone(),
        base_objects,
        ours.environment().clone(),
        MergeMethod::Overlap,
        ground,
    )?;
    let paper = Engine::with_ground_svc(
        ours.tree().clone(),
        ours.objects().to_vec(),
        ours.environment().clone(),
        MergeMethod::CounterLiteral,
        ground,
    )?;
    Ok(PerMethod {
        baseline,
        paper,
        ours,
    })
}

/// Every data file of the engine's mesh objects, each once.
fn data_files(e: &Engine) -> impl Iterator<Item = &DataFile> {
    let mut seen = HashSet::new();
    e.objects().iter().filter_map(move |o| match &o.kind {
        ObjectKind::Mesh { data, .. } if seen.insert(data.path().to_path_buf()) => Some(&**data),
        _ => None,
    })
}

/// Bytes of the engine's data in its own coding: (SVCs, VCF cuts of the spheres and
/// the ground field).
pub(crate) fn data_bytes(e: &Engine) -> (u64, u64) {
    let (mut s, mut v) = (0u64, 0u64);
    for data in data_files(e) {
        let st = data.stats();
        let p = data.params();
        let bytes = |x: &SectionStats| match p.coding {
            CutCoding::Height => x.height_bytes,
            CutCoding::Index => x.index_bytes,
        } as u64;
        s += bytes(&st.svc);
        // The fields: the spheres' VCF cuts and the ground field's.
        v += st.vcf.as_ref().map_or(0, bytes) + st.ground.as_ref().map_or(0, bytes);
    }
    (s, v)
}

/// Bytes of the engine's data in the baseline's encoding (index coding, f32 values).
pub(crate) fn baseline_bytes(e: &Engine) -> u64 {
    let mut baseline = 0u64;
    for data in data_files(e) {
        baseline += data.stats().baseline_bytes() as u64;
    }
    baseline
}

/// How the method's data is encoded, for the report.
pub(crate) fn encoding(method: MergeMethod, params: &PrecomputeParams) -> String {
    match method {
        MergeMethod::Overlap => "index, f32 values".to_string(),
        _ => format!(
            "height, {} / {} values",
            params.svc_values.name(),
            params.vcf_values.name()
        ),
    }
}

/// Every vertex colour of the scene, object after object.
pub(crate) fn colors(e: &Engine) -> Vec<Vec3> {
    e.all_colors().iter().flatten().copied().collect()
}

/// The brute-force reference colours of `e` seen from `eye`, every object's in one list,
/// rays leaving a vertex `ray_offset` bounding radii off it (the precomputation's).
pub(crate) fn reference(
    e: &Engine,
    eye: Vec3,
    ray_offset: f32,
    opts: &BenchOptions,
) -> Result<Vec<Vec3>, BenchError> {
    let (r, _) = viscut_scene::reference::reference_colors(
        e,
        eye,
        &viscut_scene::reference::ReferenceOptions {
            backend: opts.backend,
            ray_offset,
            progress: opts.progress,
        },
    )?;
    Ok(r.into_iter().flatten().collect())
}
