//! Unit tests of the cut module.

use super::*;
use crate::tree::{index_first_leaf, index_height};

#[test]
fn root_only_at_h16() {
    // N = 65,536: the one-node cut decodes as the root.
    let c = Cut::root(16, 0.75);
    let p = CutStreams::pack(16, CutCoding::Height, ValueCoding::U8, [&c]);
    let r = p.height_cut(0);
    assert_eq!(r.height(0), 16);
    assert!(r.validate().is_ok());
    assert_eq!(p.bytes(), 1 + 1 + 16);
    let q = CutStreams::pack(16, CutCoding::Index, ValueCoding::F32, [&c]);
    assert_eq!(q.index_cut(0).index(0), 0);
    assert_eq!(index_width(16), 4);
    assert_eq!(index_width(15), 2);
}

#[test]
fn validation_catches_misaligned_and_short() {
    assert!(Cut::from_parts(2, vec![1, 1], vec![0.0, 0.0]).is_ok());
    assert!(Cut::from_parts(2, vec![0, 1, 0], vec![0.0; 3]).is_err()); // misaligned
    assert!(Cut::from_parts(2, vec![1, 0], vec![0.0; 2]).is_err()); // short
    assert!(Cut::from_parts(2, vec![2, 0], vec![0.0; 2]).is_err()); // long
    assert!(Cut::from_parts(2, vec![3], vec![0.0]).is_err()); // too high
    assert!(Cut::from_parts(2, vec![], vec![]).is_err());
}

#[test]
fn quantisation_round_trips() {
    let c = Cut::from_parts(3, vec![1, 0, 0, 2], vec![0.2, 1.0, 0.0, 0.5]).unwrap();
    for coding in [ValueCoding::F32, ValueCoding::U8, ValueCoding::Bit] {
        let p = CutStreams::pack(3, CutCoding::Height, coding, [&c]);
        let d = p.height_cut(0).to_cut();
        for (a, b) in c.values().iter().zip(d.values()) {
            assert_eq!(coding.quantise(*a), *b);
        }
    }
}

proptest::proptest! {
    /// A sparse node list (a cut with some nodes dropped) filled back gives a valid cut
    /// that keeps the nodes given and is 0 wherever a node was dropped.
    #[test]
    fn sparse_nodes_fill_to_a_cut(seed in 0u64..1_000_000, keep in 0u32..4) {
        let big_h = 9;
        // A random cut: split nodes at random from the root down.
        let mut state = seed | 1;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut cut = Cut::default();
        let mut stack = vec![(big_h, 0u32)];
        while let Some((h, s)) = stack.pop() {
            if h > 0 && rnd() % 3 != 0 {
                stack.push((h - 1, s + (1 << (h - 1))));
                stack.push((h - 1, s));
            } else {
                cut.push(h as u8, (rnd() % 7) as f32 + 1.0);
            }
        }
        cut.validate(big_h).unwrap();
        let indices = cut.indices(big_h);
        let (mut ki, mut kv) = (Vec::new(), Vec::new());
        for (&i, &v) in indices.iter().zip(cut.values()) {
            if rnd() % 4 < keep as u64 {
                ki.push(i);
                kv.push(v);
            }
        }
        let mut filled = Cut::default();
        filled.fill_from_sparse(big_h, &ki, &kv);
        filled.validate(big_h).unwrap();
        let got = filled.expand(big_h);
        let mut want = vec![0.0f32; 1 << big_h];
        for (&i, &v) in ki.iter().zip(&kv) {
            let (h, s) = (index_height(big_h, i), index_first_leaf(big_h, i));
            want[s as usize..(s + (1 << h)) as usize].fill(v);
        }
        proptest::prop_assert_eq!(got, want);
        let kept = filled.indices(big_h);
        for i in &ki {
            proptest::prop_assert!(kept.contains(i));
        }
    }
}

/// `decode_into` gives what `to_cut` gives, for both node codings, every value coding,
/// a one-node cut and one of many.
#[test]
fn decode_into_equals_to_cut_for_every_coding() {
    let big_h = 8;
    let mut many = Cut::default();
    for (k, h) in [7u8, 6, 5, 4, 3, 2, 1, 0, 0].iter().enumerate() {
        many.push(*h, if k % 3 == 0 { 0.0 } else { 1.0 });
    }
    let mut one = Cut::default();
    one.push(big_h as u8, 1.0);
    assert!(many.validate(big_h).is_ok());
    for cut in [&many, &one] {
        for coding in [CutCoding::Height, CutCoding::Index] {
            for values in [ValueCoding::F32, ValueCoding::U8, ValueCoding::Bit] {
                let packed = CutStreams::pack(big_h, coding, values, [cut]);
                let view = packed.view().cut(0);
                let mut got = Cut::default();
                got.push(3, 0.5); // cleared first
                view.decode_into(big_h, &mut got);
                assert_eq!(got, view.to_cut(big_h).unwrap(), "{coding:?}, {values:?}");
                assert_eq!(got.heights(), cut.heights());
            }
        }
    }
}
