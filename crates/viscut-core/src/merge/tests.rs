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
