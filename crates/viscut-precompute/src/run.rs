//! Running a precomputation: the job ([`Precomputer`]), its three stages one after the
//! other — SVCs, VCF cuts, ground-field cuts (module `stage`) — and the data file
//! assembled from their chunks.
//!
//! A run checks its parameters, builds the direction tree (METHOD.md "The direction
//! tree") and the object's occluder, prepares the partial folder ([`crate::partial`]),
//! runs each stage, then writes the data file, reads it back once and removes the
//! partial folder.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use viscut_core::cut::CutStreams;
use viscut_core::field::Refinement;
use viscut_core::field::{FieldGeometry, GroundField, GroundFieldParams};
use viscut_core::format::{
    DataFile, DataParams, FieldHeader, GroundData, GroundHeader, write_data_file,
};
use viscut_core::tree::{DirectionTree, build_direction_tree};
use viscut_mesh::Mesh;
use viscut_trace::{Backend, RayOffset};

use crate::chunks::ChunkKind;
use crate::estimate::{self, ResourceCheck, ResourceEstimate};
use crate::identity::{source_hash, vcf_hash};
use crate::partial::partial_dir;
use crate::partial::prepare_partial;
use crate::stage::{ChunkStore, Items, Source, Stage};
use crate::tracers::{SamplePoints, Scene, SvcTracer, VcfTracer};
use crate::{PrecomputeError, PrecomputeParams, PrecomputeReport};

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
    /// traced again (see [`crate::find_vcf_donor`]).
    pub vcf_donor: Option<&'a DataFile>,
    /// Whether to refuse a run whose estimated memory or disk exceeds what there is
    /// ([`crate::estimate`]); by default, what the machine has.
    pub resources: ResourceCheck,
}

/// What the stages of one run are made from.
struct RunInputs<'r> {
    /// Directions and geometry.
    scene: Scene<'r>,
    /// What the data file will record.
    data: &'r DataParams,
    /// The field's points.
    field: &'r FieldGeometry,
    /// The ground field's points, with a ground plane.
    ground: Option<&'r GroundField>,
    /// How rays leave a surface point.
    offset: RayOffset,
    /// A file whose VCF (and ground-field) cuts are taken over.
    donor: Option<&'r DataFile>,
}

/// The sections of the data file.
struct Sections {
    svc: CutStreams,
    vcf: CutStreams,
    ground: Option<CutStreams>,
    refinement: Refinement,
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
            resources: ResourceCheck::Machine,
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
        self.check()?;
        viscut_core::atomic::check_writable(out).map_err(PrecomputeError::Output)?;
        let dp = self.data_params()?;
        let field = dp.field.as_ref().expect("meshes have fields").geometry()?;
        let owned_tree;
        let tree = match self.tree {
            Some(t) => t,
            None => {
                owned_tree = build_direction_tree(&self.params.directions, self.params.ordering)?;
                &owned_tree
            }
        };
        let ground = dp.ground.as_ref().map(|g| g.geometry(&field)).transpose()?;
        let mut report = PrecomputeReport {
            backend: self.backend.name().into(),
            vertices: self.mesh.positions.len(),
            points: field.point_count(),
            ground_points: ground.as_ref().map_or(0, |g| g.point_count()),
            ..Default::default()
        };
        let fixed =
            estimate::fixed_memory(self.mesh, tree.leaf_count(), rayon::current_num_threads());
        // The occluder alone must fit before it is built.
        self.check_estimate(out, &estimate::estimate(fixed, &[]))?;
        let bar = self.progress_bar(&report);
        let occluder =
            viscut_trace::build(self.backend, &self.mesh.positions, &self.mesh.triangles)?;
        let scene = Scene {
            tree,
            occluder: occluder.as_ref(),
        };
        let inputs = self.inputs(scene, &dp, &field, ground.as_ref());
        report.vcf_from = inputs.donor.map(|d| d.path().to_path_buf());
        bar.set_message("estimating");
        report.estimate = self.estimate(&inputs, fixed);
        self.check_estimate(out, &report.estimate)?;
        let partial = partial_dir(out);
        prepare_partial(&partial, &dp.source_hash, &self.manifest_layout())?;
        let store = ChunkStore {
            partial: &partial,
            hash: &dp.source_hash,
            bar: &bar,
            big_h: tree.height(),
            coding: self.params.coding,
        };
        let sections = self.run_stages(&inputs, &store, &mut report)?;
        report.data_bytes = write_output(out, &dp, &sections)?;
        std::fs::remove_dir_all(&partial).map_err(|e| PrecomputeError::Io {
            path: partial.clone(),
            source: e,
        })?;
        bar.finish_and_clear();
        report.total_seconds = t0.elapsed().as_secs_f64();
        Ok(report)
    }

    /// What the stages are made from: the scene, the data's parameters and fields, the
    /// ray offset (`ray_offset` bounding radii) and the donor, if its VCF hash matches.
    fn inputs<'r>(
        &'r self,
        scene: Scene<'r>,
        dp: &'r DataParams,
        field: &'r FieldGeometry,
        ground: Option<&'r GroundField>,
    ) -> RunInputs<'r> {
        let (_, radius) = self.mesh.bounding_sphere();
        RunInputs {
            scene,
            data: dp,
            field,
            ground,
            offset: RayOffset {
                normal: self.params.ray_offset * radius,
                tnear: self.params.ray_offset * radius,
            },
            donor: self
                .vcf_donor
                .filter(|d| d.params().vcf_hash == dp.vcf_hash && d.vcf_streams().is_some()),
        }
    }

    /// The run's needs, from a sample of each stage's cuts ([`crate::estimate`]).
    fn estimate(&self, inputs: &RunInputs<'_>, fixed: u64) -> ResourceEstimate {
        let (h, c) = (inputs.scene.tree.height(), self.params.coding);
        let ground = estimate::stage_bytes(&self.ground_stage(inputs), h, c);
        let refinement = match inputs.ground {
            Some(g) if g.params().refines() => estimate::refinement_bytes(&ground, g.params()),
            _ => Default::default(),
        };
        let stages = [
            estimate::stage_bytes(&self.svc_stage(inputs), h, c),
            estimate::stage_bytes(&self.vcf_stage(inputs), h, c),
            ground,
            refinement,
        ];
        estimate::estimate(fixed, &stages)
    }

    /// Refuses `e` when there is less than it needs (unless the check is off).
    fn check_estimate(&self, out: &Path, e: &ResourceEstimate) -> Result<(), PrecomputeError> {
        let (memory, disk) = match self.resources {
            ResourceCheck::Off => return Ok(()),
            ResourceCheck::Machine => estimate::available(out),
            ResourceCheck::Limits { memory, disk } => (Some(memory), Some(disk)),
        };
        estimate::check(e, memory, disk)
    }

    /// Runs the three stages in order, then reads their sections back.
    fn run_stages(
        &self,
        inputs: &RunInputs<'_>,
        store: &ChunkStore<'_>,
        report: &mut PrecomputeReport,
    ) -> Result<Sections, PrecomputeError> {
        let svc = self.svc_stage(inputs);
        let vcf = self.vcf_stage(inputs);
        let ground = self.ground_stage(inputs);
        let svc_done = store.run(&svc)?;
        report.record(svc.kind, &svc_done.tally);
        let vcf_done = store.run(&vcf)?;
        report.record(vcf.kind, &vcf_done.tally);
        let ground_done = store.run(&ground)?;
        report.record(ground.kind, &ground_done.tally);
        let donated = matches!(ground.source, Source::Donated(_));
        let base = store.cuts(&ground, ground_done)?;
        let (ground, refinement) = match (base, inputs.ground) {
            (Some(base), Some(field)) if !donated && field.params().refines() => {
                let (cuts, r) = self.refine_ground(inputs, store, report, base)?;
                (Some(cuts), r)
            }
            (base, _) => {
                let r = inputs
                    .donor
                    .filter(|_| donated)
                    .map(|d| d.ground_refinement().clone());
                (base, r.unwrap_or_default())
            }
        };
        store.bar.set_message("assembling");
        Ok(Sections {
            svc: store.cuts(&svc, svc_done)?.expect("SVCs are traced"),
            vcf: store
                .cuts(&vcf, vcf_done)?
                .expect("VCF cuts are traced or donated"),
            ground,
            refinement,
        })
    }

    /// The ground field refined near contact ([`crate::contact`]): its cuts, base
    /// points first, and the refinement.
    fn refine_ground(
        &self,
        inputs: &RunInputs<'_>,
        store: &ChunkStore<'_>,
        report: &mut PrecomputeReport,
        base: CutStreams,
    ) -> Result<(CutStreams, Refinement), PrecomputeError> {
        let field = inputs.ground.expect("a refinement needs a ground field");
        let gp = field.params();
        // Cells reach at most a base cell (well under 0.1 r) beyond the zone.
        let reach = (gp.contact + 0.1) * field.radius();
        let near = viscut_mesh::distance::PlaneNeighbourhood::new(self.mesh, field.height(), reach);
        let lift = crate::tracers::ground_lift(inputs.offset);
        let contact = crate::contact::ContactInputs {
            field,
            base,
            near,
            directions: inputs.scene.tree.leaf_dirs(),
            big_h: inputs.scene.tree.height(),
        };
        let start = std::time::Instant::now();
        let (cuts, refinement) =
            crate::contact::refine(contact, store.bar, |level, field, added| {
                let stage = Stage {
                    kind: ChunkKind::Contact(level),
                    label: "contact",
                    items: Items {
                        count: added.len(),
                        per_chunk: crate::contact::CHUNK_POINTS,
                        values: self.params.vcf_values,
                    },
                    source: Source::Traced(self.vcf_tracer(
                        inputs,
                        SamplePoints::Ground {
                            field,
                            lift,
                            first: added.start,
                        },
                    )),
                };
                let done = store.run(&stage)?;
                report.record(stage.kind, &done.tally);
                Ok(store.cuts(&stage, done)?.expect("a traced stage has cuts"))
            })?;
        report.contact_points = refinement.point_count();
        report.contact_cells = refinement.cell_count();
        report.ground_points += refinement.point_count();
        report.contact_seconds = start.elapsed().as_secs_f64();
        Ok((cuts, refinement))
    }

    /// The SVCs: every vertex, `chunk_vertices` per chunk.
    fn svc_stage<'r>(&'r self, inputs: &RunInputs<'r>) -> Stage<'r, SvcTracer<'r>> {
        Stage {
            kind: ChunkKind::Svc,
            label: "SVC",
            items: Items {
                count: self.mesh.positions.len(),
                per_chunk: self.chunk_vertices,
                values: self.params.svc_values,
            },
            source: Source::Traced(SvcTracer {
                scene: inputs.scene,
                mesh: self.mesh,
                offset: inputs.offset,
                function: self.params.svc_function,
                select: &self.params.svc,
                rays: Default::default(),
            }),
        }
    }

    /// The VCF cuts: every field point, one sphere (or `chunk_points`) per chunk, or
    /// the donor's.
    fn vcf_stage<'r>(&'r self, inputs: &RunInputs<'r>) -> Stage<'r, VcfTracer<'r>> {
        let field = inputs.field;
        Stage {
            kind: ChunkKind::Vcf,
            label: "VCF",
            items: Items {
                count: field.point_count(),
                per_chunk: self
                    .chunk_points
                    .unwrap_or(field.params().points_per_sphere()),
                values: self.params.vcf_values,
            },
            source: match inputs.donor {
                Some(d) => Source::Donated(d.vcf_streams().expect("checked")),
                None => Source::Traced(self.vcf_tracer(inputs, SamplePoints::Field(field))),
            },
        }
    }

    /// The ground-field cuts: every ground-field point, 8 rings per chunk, or the
    /// donor's when its ground field is the same and unrefined; absent without a
    /// ground plane.
    fn ground_stage<'r>(&'r self, inputs: &RunInputs<'r>) -> Stage<'r, VcfTracer<'r>> {
        let ground = inputs.ground;
        let donated = match (ground, inputs.donor) {
            // A refinement's fixed rules are not in the parameters compared here, so a
            // refined ground field is traced again rather than taken over.
            (Some(g), Some(d))
                if d.params().ground == inputs.data.ground && !g.params().refines() =>
            {
                d.ground_streams()
            }
            _ => None,
        };
        let source = match (ground, donated) {
            (None, _) => Source::Absent,
            (Some(_), Some(s)) => Source::Donated(s),
            (Some(field), None) => {
                // Lifted off the plane as a ground vertex's rays are.
                let lift = crate::tracers::ground_lift(inputs.offset);
                Source::Traced(self.vcf_tracer(
                    inputs,
                    SamplePoints::Ground {
                        field,
                        lift,
                        first: 0,
                    },
                ))
            }
        };
        Stage {
            kind: ChunkKind::Ground,
            label: "ground field",
            items: Items {
                count: ground.map_or(0, |g| g.point_count()),
                per_chunk: ground.map_or(1, |g| g.params().sectors as usize * 8),
                values: self.params.vcf_values,
            },
            source,
        }
    }

    /// A VCF tracer at `points`, culling against the field's bounding sphere.
    fn vcf_tracer<'r>(&'r self, inputs: &RunInputs<'r>, points: SamplePoints<'r>) -> VcfTracer<'r> {
        VcfTracer {
            scene: inputs.scene,
            sphere: (inputs.field.centre(), inputs.field.radius()),
            points,
            select: &self.params.vcf,
            rays: Default::default(),
            culled: Default::default(),
        }
    }

    /// Checks the parameters and the chunk sizes.
    fn check(&self) -> Result<(), PrecomputeError> {
        self.params.validate()?;
        if self.chunk_vertices == 0 || self.chunk_points == Some(0) {
            return Err(PrecomputeError::Params(
                "chunk sizes must be positive".into(),
            ));
        }
        Ok(())
    }

    /// The back end and codings, as the partial folder's manifest records them: chunks
    /// made with others are not taken over.
    fn manifest_layout(&self) -> String {
        format!(
            "{} {} {} {}",
            self.backend.name(),
            self.params.coding.name(),
            self.params.svc_values.name(),
            self.params.vcf_values.name()
        )
    }

    /// The run's progress bar over every vertex and point (hidden unless `progress`).
    fn progress_bar(&self, report: &PrecomputeReport) -> ProgressBar {
        let bar = if self.progress {
            ProgressBar::with_draw_target(
                Some((report.vertices + report.points + report.ground_points) as u64),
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
        bar
    }
}

/// Writes the data file (into a folder that exists: [`Precomputer::run`] checked) and
/// reads it back once: what we hand over must open. Returns its bytes.
fn write_output(out: &Path, dp: &DataParams, sections: &Sections) -> Result<u64, PrecomputeError> {
    write_data_file(
        out,
        dp,
        &sections.svc,
        Some(&sections.vcf),
        sections.ground.as_ref().map(|cuts| GroundData {
            cuts,
            refinement: &sections.refinement,
        }),
    )?;
    let file = DataFile::open(out, Some(&dp.source_hash))?;
    Ok(file.file_bytes() as u64)
}

/// The field geometry the data file of `mesh` will record.
pub fn field_geometry(
    mesh: &Mesh,
    params: &PrecomputeParams,
) -> Result<FieldGeometry, PrecomputeError> {
    let (c, r) = mesh.bounding_sphere();
    Ok(FieldGeometry::new(params.field, c, r)?)
}
