//! Unit tests of the cut module.

use super::*;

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
