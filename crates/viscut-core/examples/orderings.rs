//! Compares leaf orderings of the direction tree by the cut sizes they give on SVC- and
//! VCF-like functions (the same functions for both orderings).
//!
//! `cargo run --release -p viscut-core --example orderings -- [log2 N] [samples]`
use viscut_core::select::{ErrorMeasure, SelectParams};
use viscut_core::sphere::{RepulsionParams, generate_directions};
use viscut_core::tree::{DirectionTree, LeafOrdering};
use viscut_testkit::synth::Synth;

fn main() {
    let mut args = std::env::args().skip(1);
    let k: u32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(15);
    let samples: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(200);
    let dirs = generate_directions(&RepulsionParams::with_log2_n(k)).expect("valid parameters");
    let n = (1u64 << k) as f32;
    let svc = SelectParams {
        max_error: 0.0,
        max_solid_angle: 0.0125f32.max(4.0 * std::f32::consts::PI / n * 1.01),
        measure: ErrorMeasure::MeanAbsolute,
    };
    let svc_cos = SelectParams {
        max_error: 0.02,
        ..svc
    };
    for ordering in [LeafOrdering::MedianSplit, LeafOrdering::Hilbert] {
        let tree = DirectionTree::build(&dirs, ordering).expect("a tree");
        // The same seeds for both orderings: the functions are the same, only the
        // leaf order (and so the cuts) differs.
        let mut s = Synth::new(&tree, 7);
        let (mut a, mut b, mut c) = (0usize, 0usize, 0usize);
        for _ in 0..samples {
            a += s.svc_visibility(&svc).len();
        }
        let mut s = Synth::new(&tree, 7);
        for _ in 0..samples {
            b += s.svc(&svc_cos).len();
        }
        let mut s = Synth::new(&tree, 11);
        for _ in 0..samples / 8 + 1 {
            c += s.vcf_group().iter().map(|x| x.len()).sum::<usize>();
        }
        println!(
            "N = {}, {:>12}: mean cut size: visibility SVC {:.0}, V·cos SVC (error 0.02) {:.0}, VCF {:.0}; mean cone of 64-leaf nodes {:.4} rad",
            1u64 << k,
            ordering.name(),
            a as f64 / samples as f64,
            b as f64 / samples as f64,
            c as f64 / (8 * (samples / 8 + 1)) as f64,
            tree.mean_cone_angle(6)
        );
    }
}
