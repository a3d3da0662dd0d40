//! Unit tests of the merges.

use super::*;
use crate::cut::{Cut, CutCoding, CutStreams, ValueCoding};

#[test]
fn product_of_two_small_cuts() {
    // METHOD.md's figure: a product is the lowest cut through both.
    let a = Cut::from_parts(3, vec![2, 1, 0, 0], vec![1.0, 0.5, 0.25, 1.0]).unwrap();
    let b = Cut::from_parts(3, vec![1, 1, 2], vec![0.5, 1.0, 2.0]).unwrap();
    let ph = CutStreams::pack(3, CutCoding::Height, ValueCoding::F32, [&a, &b]);
    let pi = CutStreams::pack(3, CutCoding::Index, ValueCoding::F32, [&a, &b]);
    let op = MergeOp::product(2);
    let mut o1 = MergedCut::default();
    let mut o2 = MergedCut::default();
    let mut o3 = MergedCut::default();
    counter_merge(3, &[ph.height_cut(0), ph.height_cut(1)], &op, &mut o1);
    counter_merge_literal(3, &[ph.height_cut(0), ph.height_cut(1)], &op, &mut o2);
    overlap_merge(3, &[pi.index_cut(0), pi.index_cut(1)], &op, &mut o3);
    let want = Cut::from_parts(3, vec![1, 1, 1, 0, 0], vec![0.5, 1.0, 1.0, 0.5, 2.0]).unwrap();
    assert_eq!(o1.to_cut(3).unwrap(), want);
    assert_eq!(o2, o1);
    assert_eq!(o3, o1);
}

/// A random refinement of the tree of height `big_h`, with values from `value`.
fn random_cut(rng: &mut u64, big_h: u32, value: &mut impl FnMut(&mut u64) -> f32) -> Cut {
    fn next(rng: &mut u64) -> u64 {
        // SplitMix64: a small deterministic generator for the test's own shapes.
        *rng = rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn go(rng: &mut u64, h: u32, out: &mut Cut, value: &mut impl FnMut(&mut u64) -> f32) {
        if h > 0 && !next(rng).is_multiple_of(3) {
            go(rng, h - 1, out, value);
            go(rng, h - 1, out, value);
        } else {
            let v = value(rng);
            out.push(h as u8, v);
        }
    }
    let mut out = Cut::default();
    go(rng, big_h, &mut out, value);
    let _ = next(rng);
    out
}

#[test]
fn merges_of_any_size_equal_the_leafwise_operation() {
    let big_h = 7;
    for seed in 0..6u64 {
        let mut rng = seed * 7919 + 1;
        // An SVC with zero spans, then 45 groups of 1 to 8 inputs: 1 + 45 groups and
        // well over 64 inputs, as at a vertex inside the fields of 20 objects.
        let mut zeros = |r: &mut u64| {
            *r = r.wrapping_mul(6364136223846793005).wrapping_add(1);
            if (*r >> 33).is_multiple_of(4) {
                0.0
            } else {
                1.0
            }
        };
        let mut any = |r: &mut u64| {
            *r = r.wrapping_mul(6364136223846793005).wrapping_add(1);
            0.5 + ((*r >> 40) as f32) / (1u64 << 24) as f32 * 0.5
        };
        let mut cuts = vec![random_cut(&mut rng, big_h, &mut zeros)];
        let mut op = MergeOp::new().with_zero_skip(true).with_drop_zeros(true);
        op.push_group(&[1.0]);
        for g in 0..45usize {
            let k = 1 + (g * 5 + seed as usize) % 8;
            let w: Vec<f32> = (0..k).map(|i| 1.0 / (k as f32) + 0.01 * i as f32).collect();
            for _ in 0..k {
                cuts.push(random_cut(&mut rng, big_h, &mut any));
            }
            op.push_group(&w);
        }
        assert!(!op.fits_one_traversal());
        let leaves = 1usize << big_h;
        let expanded: Vec<Vec<f32>> = cuts.iter().map(|c| c.expand(big_h)).collect();
        let want: Vec<f32> = (0..leaves)
            .map(|l| {
                let mut k = 0;
                op.group_sizes()
                    .iter()
                    .map(|&n| {
                        let s: f32 = (k..k + n).map(|j| op.weights()[j] * expanded[j][l]).sum();
                        k += n;
                        s
                    })
                    .product()
            })
            .collect();
        for coding in [CutCoding::Height, CutCoding::Index] {
            let packed = CutStreams::pack(big_h, coding, ValueCoding::F32, &cuts);
            let view = packed.view();
            let inputs: Vec<_> = (0..cuts.len()).map(|i| view.cut(i)).collect();
            let traversals: &[fn(&[crate::cut::AnyCutRef<'_>], &MergeOp, &mut MergedCut)] =
                match coding {
                    CutCoding::Height => &[
                        |i, op, out| counter_merge(7, &heights(i), op, out),
                        |i, op, out| counter_merge_literal(7, &heights(i), op, out),
                    ],
                    CutCoding::Index => &[|i, op, out| overlap_merge(7, &indices(i), op, out)],
                };
            for traverse in traversals {
                let mut out = MergedCut::default();
                StagedMerge { big_h, coding }.run(&inputs, &op, &mut out, traverse);
                let got = out.expand(big_h);
                for l in 0..leaves {
                    assert!(
                        (got[l] - want[l]).abs() <= 1e-5 * want[l].abs().max(1e-3),
                        "seed {seed} {coding:?} leaf {l}: {} against {}",
                        got[l],
                        want[l]
                    );
                }
                assert!(out.values.iter().all(|&v| v != 0.0), "zeros are dropped");
            }
        }
    }
}

fn heights<'a>(inputs: &[crate::cut::AnyCutRef<'a>]) -> Vec<crate::cut::HeightCutRef<'a>> {
    inputs
        .iter()
        .map(|c| match c {
            crate::cut::AnyCutRef::Height(h) => *h,
            crate::cut::AnyCutRef::Index(_) => unreachable!(),
        })
        .collect()
}

fn indices<'a>(inputs: &[crate::cut::AnyCutRef<'a>]) -> Vec<crate::cut::IndexCutRef<'a>> {
    inputs
        .iter()
        .map(|c| match c {
            crate::cut::AnyCutRef::Index(x) => *x,
            crate::cut::AnyCutRef::Height(_) => unreachable!(),
        })
        .collect()
}
