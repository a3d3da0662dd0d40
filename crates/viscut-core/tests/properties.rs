//! Property tests of the cut and merge machinery on random cuts (random refinements of
//! the tree): every merge against the leaf-wise operation on expanded inputs, validity
//! of results, zero skip, the two codings, the three merge traversals, and selection
//! within its threshold.

use std::sync::OnceLock;

use glam::Vec3;
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use viscut_core::brdf::{BlinnPhong, Brdf, Lambert};
use viscut_core::cut::{Cut, CutCoding, CutStreams, ValueCoding};
use viscut_core::light::LightTree;
use viscut_core::merge::{MergeOp, MergedCut, counter_merge, counter_merge_literal, overlap_merge};
use viscut_core::select::{CutSelector, ErrorMeasure, NodeClass, SelectParams, classifier_cut};
use viscut_core::shade::ShadeContext;
use viscut_core::sphere::{RepulsionParams, generate_directions};
use viscut_core::tree::{DirectionTree, LeafOrdering, index_first_leaf, index_height};

type Rng = rand_pcg::Pcg64;

/// A random refinement of the tree: split each node with a probability that depends
/// on its height; values from `value(rng, first_leaf, height)`.
fn random_cut(
    rng: &mut Rng,
    big_h: u32,
    split: f64,
    value: &mut impl FnMut(&mut Rng, u32, u32) -> f32,
) -> Cut {
    /// The fixed state of one refinement walk.
    struct Refine<'a, F> {
        rng: &'a mut Rng,
        big_h: u32,
        split: f64,
        value: &'a mut F,
        out: Cut,
    }
    fn go<F: FnMut(&mut Rng, u32, u32) -> f32>(w: &mut Refine<'_, F>, h: u32, s: u32) {
        let p = if h == w.big_h { 0.95 } else { w.split };
        if h > 0 && w.rng.random::<f64>() < p {
            go(w, h - 1, s);
            go(w, h - 1, s + (1 << (h - 1)));
        } else {
            let v = (w.value)(w.rng, s, h);
            w.out.push(h as u8, v);
        }
    }
    let mut walk = Refine {
        rng,
        big_h,
        split,
        value,
        out: Cut::default(),
    };
    go(&mut walk, big_h, 0);
    let c = walk.out;
    c.validate(big_h).unwrap();
    c
}

fn any_value(rng: &mut Rng, _s: u32, _h: u32) -> f32 {
    match rng.random_range(0..5) {
        0 => 0.0,
        1 => 1.0,
        _ => rng.random::<f32>(),
    }
}

/// A random merge: K cuts in random groups with random weights; input 0 alone in
/// group 0 (the SVC) with some zero spans.
fn random_merge(seed: u64, big_h: u32) -> (Vec<Cut>, MergeOp) {
    let mut rng = Rng::seed_from_u64(seed);
    let groups = rng.random_range(1..=4usize);
    let mut op = MergeOp::new();
    let mut cuts = Vec::new();
    // The SVC: fine, with zero spans (a "lower hemisphere" and random shadows).
    let half = 1u32 << (big_h - 1);
    cuts.push(random_cut(
        &mut rng,
        big_h,
        0.8,
        &mut |r: &mut Rng, s: u32, _h: u32| {
            if s >= half || r.random::<f64>() < 0.2 {
                0.0
            } else {
                r.random::<f32>()
            }
        },
    ));
    op.push_group(&[1.0]);
    for _ in 0..groups {
        let k = rng.random_range(1..=8usize);
        let w: Vec<f32> = (0..k).map(|_| rng.random::<f32>()).collect();
        for _ in 0..k {
            let split = rng.random_range(0.3..0.75);
            let binary = rng.random::<bool>();
            cuts.push(random_cut(
                &mut rng,
                big_h,
                split,
                &mut |r: &mut Rng, s, h| {
                    if binary {
                        if r.random::<bool>() { 1.0 } else { 0.0 }
                    } else {
                        any_value(r, s, h)
                    }
                },
            ));
        }
        op.push_group(&w);
    }
    (cuts, op)
}

/// The leaf-wise value of the merge.
fn leafwise(big_h: u32, cuts: &[Cut], group_sizes: &[usize], weights: &[f32]) -> Vec<f32> {
    let ex: Vec<Vec<f32>> = cuts.iter().map(|c| c.expand(big_h)).collect();
    (0..1usize << big_h)
        .map(|s| {
            let mut k = 0;
            let mut p = 1.0f32;
            for &g in group_sizes {
                let mut sum = 0.0;
                for _ in 0..g {
                    sum += weights[k] * ex[k][s];
                    k += 1;
                }
                p *= sum;
            }
            p
        })
        .collect()
}

struct Run {
    counter: MergedCut,
    literal: MergedCut,
    overlap: MergedCut,
}

fn run_all(big_h: u32, cuts: &[Cut], op: &MergeOp, values: ValueCoding) -> Run {
    let h = CutStreams::pack(big_h, CutCoding::Height, values, cuts);
    let i = CutStreams::pack(big_h, CutCoding::Index, values, cuts);
    let hr: Vec<_> = (0..cuts.len()).map(|k| h.height_cut(k)).collect();
    let ir: Vec<_> = (0..cuts.len()).map(|k| i.index_cut(k)).collect();
    let mut r = Run {
        counter: MergedCut::default(),
        literal: MergedCut::default(),
        overlap: MergedCut::default(),
    };
    counter_merge(big_h, &hr, op, &mut r.counter);
    counter_merge_literal(big_h, &hr, op, &mut r.literal);
    overlap_merge(big_h, &ir, op, &mut r.overlap);
    r
}

fn assert_close(a: &[f32], b: &[f32], tol: f32, what: &str) {
    assert_eq!(a.len(), b.len());
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * (1.0 + y.abs()),
            "{what}: leaf {k}: {x} vs {y}"
        );
    }
}

fn tree() -> &'static DirectionTree {
    static T: OnceLock<DirectionTree> = OnceLock::new();
    T.get_or_init(|| {
        let d = generate_directions(&RepulsionParams::with_log2_n(8)).unwrap();
        DirectionTree::build(&d, LeafOrdering::MedianSplit).unwrap()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]

    #[test]
    fn merges_equal_the_leafwise_operation(seed in any::<u64>(), big_h in 6u32..=10) {
        let (cuts, op, sizes, weights) = random_merge_with_layout(seed, big_h);
        let want = leafwise(big_h, &cuts, &sizes, &weights);
        let r = run_all(big_h, &cuts, &op, ValueCoding::F32);
        // Without zero skip the result is a valid cut: the common refinement.
        let c = r.counter.to_cut(big_h).expect("counter merge result tiles the leaves");
        assert_close(&c.expand(big_h), &want, 1e-5, "counter");
        assert_close(&r.literal.to_cut(big_h).unwrap().expand(big_h), &want, 1e-5, "literal");
        prop_assert_eq!(&r.literal, &r.overlap);
        prop_assert_eq!(&r.counter.indices, &r.literal.indices);
        assert_close(&r.counter.values, &r.literal.values, 1e-6, "counter vs literal");
        // Every result node is the lowest input node over its first leaf.
        let inputs: Vec<Vec<u8>> = cuts.iter().map(|c| {
            let mut hs = vec![0u8; 1 << big_h];
            for (h, s, _) in c.iter() { hs[s as usize..(s as usize + (1 << h))].fill(h as u8); }
            hs
        }).collect();
        for &i in &r.counter.indices {
            let (h, s) = (index_height(big_h, i), index_first_leaf(big_h, i));
            let lowest = inputs.iter().map(|hs| hs[s as usize]).min().unwrap();
            prop_assert_eq!(h as u8, lowest);
        }
    }

    #[test]
    fn zero_skip_never_changes_a_shaded_sum(seed in any::<u64>()) {
        let big_h = 8;
        let (cuts, op, _, _) = random_merge_with_layout(seed, big_h);
        let plain = run_all(big_h, &cuts, &op, ValueCoding::F32);
        let skip_op = op.clone().with_zero_skip(true);
        let skip = run_all(big_h, &cuts, &skip_op, ValueCoding::F32);
        let dropped = run_all(big_h, &cuts, &skip_op.clone().with_drop_zeros(true), ValueCoding::F32);
        prop_assert_eq!(&skip.literal, &skip.overlap);
        prop_assert_eq!(&skip.counter.indices, &skip.literal.indices);
        // The skipped merge equals the plain one with the SVC's zero nodes left out.
        let t = tree();
        let mut rng = Rng::seed_from_u64(seed ^ 0x5eed);
        let leaves: Vec<[f64; 3]> = (0..256).map(|_| [rng.random::<f64>() * 10.0, rng.random::<f64>(), 0.5]).collect();
        let lt = LightTree::from_leaves(big_h, &leaves, t.leaf_dirs());
        let ctx = ShadeContext::new(&lt, t.node_dirs(), false);
        let n = Vec3::new(0.2, 0.9, -0.3).normalize();
        let wo = Vec3::new(-0.5, 0.7, 0.2).normalize();
        for brdf in [Brdf::Lambert(Lambert::default()), Brdf::BlinnPhong(BlinnPhong { exponent: 40.0, ..Default::default() })] {
            let a = ctx.shade(&plain.counter, &brdf, n, wo);
            for m in [&skip.counter, &skip.literal, &skip.overlap, &dropped.counter, &dropped.overlap] {
                let b = ctx.shade(m, &brdf, n, wo);
                prop_assert!((a - b).abs().max_element() <= 1e-4 * (1.0 + a.abs().max_element()), "{} vs {}", a, b);
            }
        }
        prop_assert!(dropped.counter.values.iter().all(|v| *v != 0.0));
        prop_assert!(skip.counter.len() <= plain.counter.len());
    }

    #[test]
    fn codings_round_trip(seed in any::<u64>(), big_h in 6u32..=16) {
        let mut rng = Rng::seed_from_u64(seed);
        let split = if big_h > 12 { 0.6 } else { 0.7 };
        let cuts: Vec<Cut> = (0..4).map(|_| random_cut(&mut rng, big_h, split, &mut any_value)).collect();
        for values in [ValueCoding::F32, ValueCoding::U8, ValueCoding::Bit] {
            let h = CutStreams::pack(big_h, CutCoding::Height, values, &cuts);
            let i = CutStreams::pack(big_h, CutCoding::Index, values, &cuts);
            h.view().validate().unwrap();
            i.view().validate().unwrap();
            for (k, c) in cuts.iter().enumerate() {
                let a = h.height_cut(k).to_cut();
                let b = i.index_cut(k).to_cut(big_h).unwrap();
                prop_assert_eq!(&a, &b);
                prop_assert_eq!(a.heights(), c.heights());
                for (x, y) in a.values().iter().zip(c.values()) {
                    prop_assert_eq!(*x, values.quantise(*y));
                }
                let back = Cut::from_indices(big_h, &c.indices(big_h), c.values()).unwrap();
                prop_assert_eq!(&back, c);
            }
            // Lossless conversion both ways.
            let hi = h.view().reencode(CutCoding::Index, values).unwrap();
            prop_assert_eq!(&hi, &i);
            let ih = i.view().reencode(CutCoding::Height, values).unwrap();
            prop_assert_eq!(&ih, &h);
        }
    }

    #[test]
    fn selection_stays_within_its_threshold(seed in any::<u64>(), big_h in 6u32..=11, thr in 0.0f32..0.3, sa_leaves in 1u32..64) {
        let mut rng = Rng::seed_from_u64(seed);
        // A piecewise-smooth function: a random cut's values plus noise on some nodes.
        let base = random_cut(&mut rng, big_h, 0.75, &mut any_value).expand(big_h);
        let f: Vec<f32> = base.iter().map(|v| if rng.random::<f64>() < 0.3 { (v + 0.1 * rng.random::<f32>()).min(1.0) } else { *v }).collect();
        let n = 1usize << big_h;
        let max_sa = 4.0 * std::f32::consts::PI * sa_leaves as f32 / n as f32;
        for measure in [ErrorMeasure::MeanAbsolute, ErrorMeasure::Integrated] {
            let p = SelectParams { max_error: thr, max_solid_angle: max_sa, measure };
            let c = CutSelector::new(big_h).select(&f, &p);
            c.validate(big_h).unwrap();
            for (h, s, v) in c.iter() {
                let leaves = &f[s as usize..s as usize + (1 << h)];
                let mad = leaves.iter().map(|x| (x - v).abs() as f64).sum::<f64>() / leaves.len() as f64;
                let sa = 4.0 * std::f64::consts::PI * leaves.len() as f64 / n as f64;
                let e = match measure { ErrorMeasure::MeanAbsolute => mad, ErrorMeasure::Integrated => mad * sa };
                prop_assert!(h == 0 || e <= thr as f64 + 1e-6, "node ({h}, {s}) error {e} > {thr}");
                prop_assert!(h == 0 || sa <= max_sa as f64 * (1.0 + 1e-6));
                let mean = leaves.iter().map(|x| *x as f64).sum::<f64>() / leaves.len() as f64;
                prop_assert!((mean - v as f64).abs() < 1e-5);
            }
        }
        // Threshold 0 reproduces the function exactly.
        let exact = CutSelector::new(big_h).select(&f, &SelectParams { max_error: 0.0, max_solid_angle: f32::INFINITY, measure: ErrorMeasure::MeanAbsolute });
        prop_assert_eq!(exact.expand(big_h), f);
    }

    #[test]
    fn classifier_cut_equals_zero_threshold_selection(seed in any::<u64>(), big_h in 6u32..=11) {
        let mut rng = Rng::seed_from_u64(seed);
        let f = random_cut(&mut rng, big_h, 0.7, &mut |r: &mut Rng, _, _| if r.random::<bool>() { 1.0 } else { 0.0 }).expand(big_h);
        let want = CutSelector::new(big_h).select(&f, &SelectParams { max_error: 0.0, max_solid_angle: f32::INFINITY, measure: ErrorMeasure::MeanAbsolute });
        let mut got = Cut::default();
        // A conservative classifier: knows uniform nodes, but only some of the time.
        classifier_cut(big_h, |i| {
            let (h, s) = (index_height(big_h, i), index_first_leaf(big_h, i) as usize);
            let span = &f[s..s + (1 << h)];
            if span.iter().all(|v| *v == span[0]) && rng.random::<f64>() < 0.7 { NodeClass::Uniform(span[0]) } else { NodeClass::Mixed }
        }, |s| f[s as usize], &mut got);
        prop_assert_eq!(got, want);
    }
}

/// `random_merge` plus the group sizes and weights it drew.
fn random_merge_with_layout(seed: u64, big_h: u32) -> (Vec<Cut>, MergeOp, Vec<usize>, Vec<f32>) {
    let (cuts, op) = random_merge(seed, big_h);
    let (sizes, weights) = layout_of(&op);
    (cuts, op, sizes, weights)
}

fn layout_of(op: &MergeOp) -> (Vec<usize>, Vec<f32>) {
    (op.group_sizes(), op.weights().to_vec())
}
