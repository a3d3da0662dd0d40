//! Running a precomputation: chunks, parallelism, progress, resumption, the data file.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use glam::Vec3;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use viscut_core::cut::{Cut, CutCoding, CutStreamWriter, CutStreams, ValueCoding};
use viscut_core::field::FieldGeometry;
use viscut_core::field::GroundFieldParams;
use viscut_core::format::{DataFile, DataParams, FieldHeader, GroundHeader, write_data_file};
use viscut_core::tree::{DirectionTree, build_direction_tree};
use viscut_mesh::Mesh;
use viscut_trace::{Backend, RayOffset};

use crate::chunks::{ChunkKind, ChunkLayout, chunk_path, read_chunk, write_chunk};
use crate::svc::SvcWorker;
use crate::vcf::VcfWorker;
use crate::{PrecomputeError, PrecomputeParams};

/// The hash that identifies an object's data: its geometry and every parameter that
/// decides the cuts. The codings are left out: they decide how the cuts are stored, not
/// what they are, so a file re-encoded losslessly (`viscut convert`) keeps its identity.
pub fn source_hash(mesh: &Mesh, params: &PrecomputeParams) -> [u8; 32] {
    let mut h = blake3::Hasher::new();
    h.update(b"viscut-precompute-v1");
    mesh.hash_into(&mut h);
    let height = params.ground_field_height();
    let canonical = PrecomputeParams {
        coding: PrecomputeParams::default().coding,
        svc_values: PrecomputeParams::default().svc_values,
        vcf_values: PrecomputeParams::default().vcf_values,
        // Without a ground field its parameters decide nothing.
        ground_height: height,
        ground_field: if height.is_some() {
            params.ground_field
        } else {
            GroundFieldParams::default()
        },
        ..params.clone()
    };
    // serde_json writes fields in declaration order and floats exactly.
    h.update(
        serde_json::to_string(&canonical)
            .expect("parameters serialise")
            .as_bytes(),
    );
    *h.finalize().as_bytes()
}

/// The hash of what decides the VCF cuts alone: geometry (positions and triangles,
/// not normals), directions, tree ordering, field and VCF thresholds.
pub fn vcf_hash(mesh: &Mesh, params: &PrecomputeParams) -> [u8; 32] {
    let mut h = blake3::Hasher::new();
    h.update(b"viscut-vcf-v1");
    for p in &mesh.positions {
        for c in p.to_array() {
            h.update(&c.to_le_bytes());
        }
    }
    for t in &mesh.triangles {
        for i in t {
            h.update(&i.to_le_bytes());
        }
    }
    let part = (
        &params.directions,
        &params.ordering,
        &params.field,
        &params.vcf,
    );
    h.update(
        serde_json::to_string(&part)
            .expect("parameters serialise")
            .as_bytes(),
    );
    *h.finalize().as_bytes()
}

/// Finds, among the `.vcut` files of `dir`, one whose VCF cuts this object can take
/// over (same VCF hash), for a run that changes only SVC settings.
pub fn find_vcf_donor(dir: &Path, hash: &[u8; 32], except: &Path) -> Option<DataFile> {
    let entries = std::fs::read_dir(dir).ok()?;
    for e in entries.flatten() {
        let p = e.path();
        if p == except || p.extension().and_then(|x| x.to_str()) != Some("vcut") {
            continue;
        }
        if DataFile::read_params(&p).is_ok_and(|d| d.vcf_hash == *hash)
            && let Ok(f) = DataFile::open(&p, None)
        {
            return Some(f);
        }
    }
    None
}

/// What a run did.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct PrecomputeReport {
    /// The back end used.
    pub backend: String,
    /// Vertices.
    pub vertices: usize,
    /// Field points.
    pub points: usize,
    /// SVC rays traced in this run.
    pub svc_rays: u64,
    /// VCF rays traced in this run.
    pub vcf_rays: u64,
    /// VCF rays culled in this run.
    pub vcf_culled: u64,
    /// Ground-field points.
    pub ground_points: usize,
    /// Ground-field rays traced in this run.
    pub ground_rays: u64,
    /// Seconds spent on ground-field cuts in this run.
    pub ground_seconds: f64,
    /// Seconds spent on SVCs in this run.
    pub svc_seconds: f64,
    /// Seconds spent on VCF cuts in this run.
    pub vcf_seconds: f64,
    /// Seconds for the whole run.
    pub total_seconds: f64,
    /// Chunks found from an earlier run.
    pub chunks_resumed: usize,
    /// Chunks computed in this run.
    pub chunks_computed: usize,
    /// The file whose VCF cuts were taken over, if any.
    pub vcf_from: Option<PathBuf>,
}

/// A precomputation job for one object.
///
/// Typical use: `Precomputer::new(&mesh, &params).run(path)`.
pub struct Precomputer<'a> {
    mesh: &'a Mesh,
    params: &'a PrecomputeParams,
    /// Ray tracing back end.
    pub backend: Backend,
    /// Vertices per SVC chunk.
    pub chunk_vertices: usize,
    /// Points per VCF chunk (default: one sphere of the field).
    pub chunk_points: Option<usize>,
    /// Show a progress bar on standard error.
    pub progress: bool,
    /// A tree already built for these parameters, to skip rebuilding it.
    pub tree: Option<&'a DirectionTree>,
    /// A data file with the same VCF hash whose VCF cuts are taken over instead of
    /// traced again (see [`find_vcf_donor`]).
    pub vcf_donor: Option<&'a DataFile>,
}

impl<'a> Precomputer<'a> {
    /// A job with the default settings: the best back end, 2,048 vertices or one field
    /// sphere per chunk, no progress bar.
    pub fn new(mesh: &'a Mesh, params: &'a PrecomputeParams) -> Self {
        Self {
            mesh,
            params,
            backend: Backend::best(),
            chunk_vertices: 2048,
            chunk_points: None,
            progress: false,
            tree: None,
            vcf_donor: None,
        }
    }

    /// The data parameters the file will record.
    pub fn data_params(&self) -> Result<DataParams, PrecomputeError> {
        let (centre, radius) = self.mesh.bounding_sphere();
        let p = self.params;
        let field = FieldHeader {
            params: p.field,
            centre: centre.to_array(),
            radius,
        };
        let ground = match p.ground_field_height() {
            Some(height) => {
                let h = GroundHeader {
                    params: GroundFieldParams {
                        enabled: true,
                        ..p.ground_field
                    },
                    height,
                };
                h.geometry(&field.geometry()?)?;
                Some(h)
            }
            None => None,
        };
        Ok(DataParams {
            directions: p.directions,
            ordering: p.ordering,
            coding: p.coding,
            svc_values: p.svc_values,
            vcf_values: p.vcf_values,
            svc_function: p.svc_function,
            svc: p.svc,
            vcf: p.vcf,
            field: Some(field),
            ground,
            vertex_count: self.mesh.positions.len() as u64,
            source_hash: source_hash(self.mesh, p),
            vcf_hash: vcf_hash(self.mesh, p),
        })
    }

    /// Computes the object's data into `out` (resuming from `<out>.partial/` if an
    /// earlier run left chunks there).
    pub fn run(&self, out: &Path) -> Result<PrecomputeReport, PrecomputeError> {
        let t0 = Instant::now();
        self.params.validate()?;
        if self.chunk_vertices == 0 || self.chunk_points == Some(0) {
            return Err(PrecomputeError::Params(
                "chunk sizes must be positive".into(),
            ));
        }
        let dp = self.data_params()?;
        let hash = dp.source_hash;
        let field = dp.field.as_ref().expect("meshes have fields").geometry()?;
        let owned_tree;
        let tree = match self.tree {
            Some(t) => t,
            None => {
                owned_tree = build_direction_tree(&self.params.directions, self.params.ordering)?;
                &owned_tree
            }
        };
        let partial = partial_dir(out);
        let layout = format!(
            "{} {} {} {}",
            self.backend.name(),
            self.params.coding.name(),
            self.params.svc_values.name(),
            self.params.vcf_values.name()
        );
        prepare_partial(&partial, &hash, &layout)?;

        let verts = self.mesh.positions.len();
        let points = field.point_count();
        let ground = dp.ground.as_ref().map(|g| g.geometry(&field)).transpose()?;
        let ground_points = ground.as_ref().map_or(0, |g| g.point_count());
        let chunk_points = self
            .chunk_points
            .unwrap_or(field.params().points_per_sphere());
        let bar = if self.progress {
            ProgressBar::with_draw_target(
                Some((verts + points + ground_points) as u64),
                ProgressDrawTarget::stderr_with_hz(4),
            )
        } else {
            ProgressBar::hidden()
        };
        bar.set_style(
            ProgressStyle::with_template("{spinner} {msg:12} [{bar:36}] {percent:>3}% {human_pos}/{human_len} ({per_sec}, ETA {eta})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        let occluder =
            viscut_trace::build(self.backend, &self.mesh.positions, &self.mesh.triangles)?;
        let (_, radius) = self.mesh.bounding_sphere();
        let offset = RayOffset {
            normal: self.params.ray_offset * radius,
            tnear: self.params.ray_offset * radius,
        };
        let mut report = PrecomputeReport {
            backend: self.backend.name().into(),
            vertices: verts,
            points,
            ground_points,
            ..Default::default()
        };
        let rays = AtomicU64::new(0);
        let culled = AtomicU64::new(0);
        let big_h = tree.height();
        let (sv, vv) = (self.params.svc_values, self.params.vcf_values);
        let stages = Stages {
            partial: &partial,
            hash: &hash,
            bar: &bar,
            big_h,
            coding: self.params.coding,
        };

        // SVCs.
        bar.set_message("SVC");
        let ts = Instant::now();
        let svc_size = self.chunk_vertices;
        stages.compute(
            ChunkKind::Svc,
            (verts, svc_size, sv),
            || SvcWorker::new(tree, occluder.as_ref(), offset, self.params.svc_function),
            |w, v| {
                let before = w.rays;
                let cut = w.cut(
                    self.mesh.positions[v],
                    self.mesh.normals[v],
                    &self.params.svc,
                );
                rays.fetch_add(w.rays - before, Ordering::Relaxed);
                cut
            },
            &mut report,
        )?;
        report.svc_rays = rays.swap(0, Ordering::Relaxed);
        report.svc_seconds = ts.elapsed().as_secs_f64();

        // VCF cuts, then ground-field cuts: points traced in chunks (a VCF sphere, 8
        // ground-field rings), resumable, or taken over from a donor with the same VCF
        // hash.
        let (centre, radius) = (field.centre(), field.radius());
        let donor = self
            .vcf_donor
            .filter(|d| d.params().vcf_hash == dp.vcf_hash && d.vcf_streams().is_some());
        let vcf_worker = |upper: bool| {
            let w = VcfWorker::new(tree, occluder.as_ref(), centre, radius, true);
            if upper { w.upper_only() } else { w }
        };
        let vcf_cut = |w: &mut VcfWorker<'_>, p: Vec3| {
            let (r0, c0) = (w.rays, w.culled);
            let cut = w.cut(p, &self.params.vcf);
            rays.fetch_add(w.rays - r0, Ordering::Relaxed);
            culled.fetch_add(w.culled - c0, Ordering::Relaxed);
            cut
        };

        bar.set_message("VCF");
        let tv = Instant::now();
        let vcf_size = chunk_points;
        let donated = match donor {
            Some(d) => {
                report.vcf_from = Some(d.path().to_path_buf());
                bar.inc(points as u64);
                Some(
                    d.vcf_streams()
                        .expect("checked")
                        .reencode(stages.coding, vv)?,
                )
            }
            None => {
                stages.compute(
                    ChunkKind::Vcf,
                    (points, vcf_size, vv),
                    || vcf_worker(false),
                    |w, i| vcf_cut(w, field.point(i)),
                    &mut report,
                )?;
                None
            }
        };
        report.vcf_rays = rays.swap(0, Ordering::Relaxed);
        report.vcf_culled = culled.swap(0, Ordering::Relaxed);
        report.vcf_seconds = tv.elapsed().as_secs_f64();

        bar.set_message("ground field");
        let tg = Instant::now();
        let ground_size = ground
            .as_ref()
            .map_or(1, |g| g.params().sectors as usize * 8);
        let ground_donated = match (&ground, donor) {
            (Some(_), Some(d)) if d.params().ground == dp.ground => d
                .ground_streams()
                .map(|g| g.reencode(stages.coding, vv))
                .transpose()?,
            _ => None,
        };
        if let Some(g) = &ground {
            if ground_donated.is_some() {
                bar.inc(ground_points as u64);
            } else {
                // Lifted off the plane as a ground vertex's rays are.
                let lift = Vec3::Y * offset.normal;
                stages.compute(
                    ChunkKind::Ground,
                    (ground_points, ground_size, vv),
                    || vcf_worker(true),
                    |w, i| vcf_cut(w, g.point(i) + lift),
                    &mut report,
                )?;
            }
        }
        report.ground_rays = rays.swap(0, Ordering::Relaxed);
        report.ground_seconds = tg.elapsed().as_secs_f64();

        // Assemble the chunks in order into the data file.
        bar.set_message("assembling");
        let svc = stages.assemble(ChunkKind::Svc, (verts, svc_size, sv))?;
        let vcf = match donated {
            Some(v) => v,
            None => stages.assemble(ChunkKind::Vcf, (points, vcf_size, vv))?,
        };
        let ground_cuts = match (&ground, ground_donated) {
            (_, Some(g)) => Some(g),
            (Some(_), None) => {
                Some(stages.assemble(ChunkKind::Ground, (ground_points, ground_size, vv))?)
            }
            (None, None) => None,
        };
        if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| PrecomputeError::Io {
                path: parent.to_path_buf(),
                source: e,
            })?;
        }
        write_data_file(out, &dp, &svc, Some(&vcf), ground_cuts.as_ref())?;
        // Read it back once: what we hand over must open.
        DataFile::open(out, Some(&hash))?;
        std::fs::remove_dir_all(&partial).map_err(|e| PrecomputeError::Io {
            path: partial.clone(),
            source: e,
        })?;
        bar.finish_and_clear();
        report.total_seconds = t0.elapsed().as_secs_f64();
        Ok(report)
    }
}

/// What the chunked stages of a run share: where the chunks go, whose they are, the
/// progress bar and the coding.
struct Stages<'s> {
    partial: &'s Path,
    hash: &'s [u8; 32],
    bar: &'s ProgressBar,
    big_h: u32,
    coding: CutCoding,
}

/// A stage's items: (count, items per chunk, value coding).
type Items = (usize, usize, ValueCoding);

impl Stages<'_> {
    fn layout(&self, values: ValueCoding) -> ChunkLayout {
        ChunkLayout {
            big_h: self.big_h,
            coding: self.coding,
            values,
        }
    }

    /// Computes the cuts of items [0, count) chunk by chunk, on per-thread workers made
    /// by `init`, skipping the chunks an earlier run left whole.
    fn compute<W>(
        &self,
        kind: ChunkKind,
        (count, size, values): Items,
        init: impl Fn() -> W + Sync + Send,
        cut: impl Fn(&mut W, usize) -> Cut + Sync + Send,
        report: &mut PrecomputeReport,
    ) -> Result<(), PrecomputeError> {
        for c in 0..count.div_ceil(size) {
            let (a, b) = (c * size, ((c + 1) * size).min(count));
            let path = chunk_path(self.partial, kind, c);
            let layout = self.layout(values);
            if read_chunk(&path, self.hash, kind, a as u64, b - a, layout).is_some() {
                report.chunks_resumed += 1;
                self.bar.inc((b - a) as u64);
                continue;
            }
            let cuts: Vec<Cut> = (a..b)
                .into_par_iter()
                .map_init(&init, |w, i| {
                    let c = cut(w, i);
                    self.bar.inc(1);
                    c
                })
                .collect();
            let streams = CutStreams::pack(self.big_h, self.coding, values, &cuts);
            write_chunk(&path, self.hash, kind, a as u64, &streams)?;
            report.chunks_computed += 1;
        }
        Ok(())
    }

    /// The chunks of a stage, read back in order into one set of cuts.
    fn assemble(
        &self,
        kind: ChunkKind,
        (count, size, values): Items,
    ) -> Result<CutStreams, PrecomputeError> {
        let mut w = CutStreamWriter::new(self.big_h, self.coding, values);
        for c in 0..count.div_ceil(size) {
            let (a, b) = (c * size, ((c + 1) * size).min(count));
            let path = chunk_path(self.partial, kind, c);
            let s = read_chunk(&path, self.hash, kind, a as u64, b - a, self.layout(values))
                .ok_or_else(|| {
                    PrecomputeError::Params(format!(
                        "chunk {c} of {kind:?} vanished or changed while the run was assembling it"
                    ))
                })?;
            let v = s.view();
            for i in 0..v.len() {
                w.push(&v.cut(i).to_cut(self.big_h)?);
            }
        }
        Ok(w.finish())
    }
}

/// `<out>.partial`, where chunks of a run are kept until it finishes.
pub fn partial_dir(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Makes sure the partial folder belongs to this data, back end and coding; starts it
/// afresh otherwise.
fn prepare_partial(dir: &Path, hash: &[u8; 32], layout: &str) -> Result<(), PrecomputeError> {
    let io = |e: std::io::Error| PrecomputeError::Io {
        path: dir.to_path_buf(),
        source: e,
    };
    let manifest = dir.join("manifest");
    let want = format!(
        "{}\n{layout}\n",
        hash.iter().map(|b| format!("{b:02x}")).collect::<String>()
    );
    match std::fs::read_to_string(&manifest) {
        Ok(m) if m == want => return Ok(()),
        Ok(_) => std::fs::remove_dir_all(dir).map_err(io)?,
        Err(_) if dir.exists() => std::fs::remove_dir_all(dir).map_err(io)?,
        Err(_) => {}
    }
    std::fs::create_dir_all(dir).map_err(io)?;
    viscut_core::format::write_atomic(&manifest, want.as_bytes()).map_err(io)?;
    Ok(())
}

/// Checks a finished file against a mesh and parameters.
pub fn is_current(path: &Path, mesh: &Mesh, params: &PrecomputeParams) -> bool {
    DataFile::open(path, Some(&source_hash(mesh, params))).is_ok()
}

/// The field geometry the data file of `mesh` will record.
pub fn field_geometry(
    mesh: &Mesh,
    params: &PrecomputeParams,
) -> Result<FieldGeometry, PrecomputeError> {
    let (c, r) = mesh.bounding_sphere();
    Ok(FieldGeometry::new(params.field, c, r)?)
}
