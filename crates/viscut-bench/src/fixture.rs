//! A bench report of made-up figures for the tests of the report's output (Markdown,
//! JSON, plots): `testdata/` holds what the bench wrote for it before the crate was split
//! into modules, and the output must stay that text.

use viscut_core::svc::SvcFunction;
use viscut_render::compare::ErrorStats;
use viscut_render::contact::{ContactError, ObjectContact};
use viscut_render::engine::MergeMethod;

use crate::{BenchReport, BenchScene, MethodResult, PerMethod, Samples, SceneResult, SweepPoint};

fn error(k: f64) -> ErrorStats {
    ErrorStats {
        count: 1000 + k as usize,
        rel_rms: 0.0123456 * k,
        max_rel: 0.98765 * k,
        mean_abs: 0.000321 * k,
        reference_rms: 0.61096 + k,
    }
}

fn method(name: MergeMethod, enc: &str, k: f64) -> MethodResult {
    MethodResult {
        method: name,
        encoding: enc.into(),
        data_bytes: 249_655_170 / (k as u64),
        svc_bytes: 29_844_508 / (k as u64),
        vcf_bytes: 219_810_662 / (k as u64),
        brdf_edit: 0.020292228 * k,
        view_change: 0.051675974 * k,
        light_change: 0.077420608 * k,
        object_move: 0.5682914905 / k,
        object_turn: 0.61 / k,
        merge: 0.519311904 / k,
        traversal: 0.43459436575 / k,
        merged_vertices: 10707.0 + k,
        full_merge: 0.600263713 * k,
        mean_cut: 688.9702064070234 / k,
        error: error(k),
        samples: Samples {
            brdf_edit: vec![0.1 * k, 0.2],
            view_change: vec![0.3],
            light_change: vec![0.4, 0.5, 0.6],
            object_move: vec![0.7 / k],
            object_turn: vec![0.75 / k],
            turn_merged: vec![30],
            merge: vec![0.8],
            traversal: vec![0.9, 1.0 / 3.0],
            merged: vec![10, 20 + k as usize],
        },
    }
}

fn scene(which: BenchScene, k: f64) -> SceneResult {
    SceneResult {
        scene: which,
        vertices: 10707 * k as usize,
        objects: 3,
        directions: 32768,
        build_seconds: 1.338423391 * k,
        reference_seconds: 4.523877463 * k,
        methods: PerMethod {
            baseline: method(MergeMethod::Overlap, "index, f32 values", 1.0),
            paper: method(
                MergeMethod::CounterLiteral,
                "height, bit / u8 values",
                2.0 + k,
            ),
            ours: method(MergeMethod::Counter, "height, bit / u8 values", 3.0 + k),
        },
        max_method_difference: 3.25e-6 * k,
        max_image_difference: k as u8,
        contact: vec![
            ContactError {
                delta: 0.0123 * k as f32,
                vertices: 17,
                mean_abs: 0.00456 * k,
                mean_abs_all: 0.00123,
                ratio: 1.234 * k,
                rel_rms: 0.0345,
            },
            ContactError {
                delta: 0.05,
                vertices: 170,
                mean_abs: 0.00356,
                mean_abs_all: 0.00123 * k,
                ratio: 0.9,
                rel_rms: 0.0245 * k,
            },
        ],
        contact_objects: vec![ObjectContact {
            object: "ground".into(),
            delta: 0.02,
            vertices: 42,
            rel_rms: 0.0123 * k,
        }],
        paper: which.paper(),
        preview: None,
    }
}

/// A report of made-up figures: two scenes, three methods, contact errors and two sweep
/// points.
pub(crate) fn full_report() -> BenchReport {
    let sweep = vec![
        SweepPoint {
            function: SvcFunction::Visibility,
            svc_error: 0.0,
            svc_solid_angle: 0.0125,
            data_bytes: 12_345_678,
            baseline_bytes: 45_678_901,
            error: error(1.5),
        },
        SweepPoint {
            function: SvcFunction::VisibilityCosine,
            svc_error: 0.04,
            svc_solid_angle: 0.00625,
            data_bytes: 2_345_678,
            baseline_bytes: 5_678_901,
            error: error(2.5),
        },
    ];
    BenchReport {
        machine: "Test CPU, 2 cores".into(),
        runs: 5,
        quick: false,
        backend: "bvh".into(),
        scenes: vec![
            scene(BenchScene::Teapot, 1.0),
            scene(BenchScene::Bunny, 2.0),
        ],
        sweep,
        contact_scenes: vec![crate::ContactScene {
            path: "thin/table.toml".into(),
            objects: vec![
                viscut_render::contact::ObjectContact {
                    object: "table".into(),
                    delta: 0.02,
                    vertices: 0,
                    rel_rms: 0.0,
                },
                viscut_render::contact::ObjectContact {
                    object: "ground".into(),
                    delta: 0.02,
                    vertices: 209,
                    rel_rms: 0.01156,
                },
            ],
            data_bytes: 61_244_604,
            precompute_seconds: Some(35.4),
        }],
    }
}

/// The same report as the small version (`--quick`), without the sweep.
pub(crate) fn quick_report() -> BenchReport {
    BenchReport {
        quick: true,
        sweep: Vec::new(),
        contact_scenes: Vec::new(),
        ..full_report()
    }
}
