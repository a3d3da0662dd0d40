//! The report's types: what each method measured on each scene, the threshold sweep,
//! a whole run, and the ratios of ours to the baseline that the report states
//! (`../shared/design/METHOD.md`, "The paper's results").

use serde::Serialize;
use viscut_core::svc::SvcFunction;
use viscut_render::compare::ErrorStats;
use viscut_render::contact::{ContactError, ObjectContact};
use viscut_render::engine::MergeMethod;

use crate::methods::serialize_method_name;
use crate::{BenchScene, PaperRow, PerMethod, Samples};

/// What one method measured on one scene.
#[derive(Clone, Debug, Serialize)]
pub struct MethodResult {
    /// The method (written as its report name, [`crate::method_name`]).
    #[serde(serialize_with = "serialize_method_name")]
    pub method: MergeMethod,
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
    /// Median turn of the moved object about +Y, timed as a move (s).
    pub object_turn: f64,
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
    pub methods: PerMethod<MethodResult>,
    /// Largest colour difference between any two methods, over the reference's RMS.
    pub max_method_difference: f64,
    /// Largest difference between any two methods' final images, in 8-bit sRGB levels
    /// (0 or 1 is rounding).
    pub max_image_difference: u8,
    /// Error of ours near contact (2%, 5%, 10% of the smallest object's extent) against
    /// the mean error, at the starting state.
    pub contact: Vec<ContactError>,
    /// Error of ours near contact (2% of the smallest object's extent), object by
    /// object: the ground's vertices beside the objects apart from the objects' own.
    pub contact_objects: Vec<ObjectContact>,
    /// The paper's figures for this scene.
    pub paper: PaperRow,
    /// A drag's preview on ours (absent in reports of before issue 12).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preview: Option<crate::preview::PreviewResult>,
}

/// Ours (and the paper's method) over the baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ratios {
    /// Data, ours / baseline.
    pub data: f64,
    /// Object move time, ours / baseline.
    pub object_move: f64,
    /// Merge stage time, ours / baseline.
    pub merge: f64,
    /// Merge traversal time, ours / baseline.
    pub traversal: f64,
    /// Merge traversal time, the paper's / baseline.
    pub paper_traversal: f64,
}

impl SceneResult {
    /// Ours (and the paper's traversal) over the baseline.
    pub fn ratios(&self) -> Ratios {
        let m = &self.methods;
        let (b, o) = (&m.baseline, &m.ours);
        Ratios {
            data: o.data_bytes as f64 / b.data_bytes as f64,
            object_move: o.object_move / b.object_move,
            merge: o.merge / b.merge,
            traversal: o.traversal / b.traversal,
            paper_traversal: m.paper.traversal / b.traversal,
        }
    }
}

/// A point of the threshold sweep.
#[derive(Clone, Debug, Serialize)]
pub struct SweepPoint {
    /// What the SVCs hold.
    pub function: SvcFunction,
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
    /// The error near contact of further scenes (`--contact-scene`).
    pub contact_scenes: Vec<crate::ContactScene>,
}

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

#[cfg(test)]
mod tests {
    use crate::fixture::full_report;

    #[test]
    fn ratios_are_ours_and_the_papers_over_the_baseline() {
        let r = full_report();
        let sc = &r.scenes[0];
        let q = sc.ratios();
        let (b, p, o) = (&sc.methods.baseline, &sc.methods.paper, &sc.methods.ours);
        assert_eq!(q.data, o.data_bytes as f64 / b.data_bytes as f64);
        assert_eq!(q.object_move, o.object_move / b.object_move);
        assert_eq!(q.merge, o.merge / b.merge);
        assert_eq!(q.traversal, o.traversal / b.traversal);
        assert_eq!(q.paper_traversal, p.traversal / b.traversal);
        // In the fixture ours is 4 times smaller and faster than the baseline.
        assert!((q.data - 0.25).abs() < 1e-6, "{q:?}");
        assert!((q.object_move - 0.25).abs() < 1e-12, "{q:?}");
    }

    #[test]
    fn the_machine_names_its_cores() {
        assert!(super::machine().ends_with(" cores"));
    }
}
