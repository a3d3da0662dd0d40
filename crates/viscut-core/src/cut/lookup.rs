//! A cut's value at single leaves. A cut (METHOD.md, "Cuts") lists its nodes in leaf
//! order, each covering a run of 2^h leaves; the value at leaf l is that of the node
//! whose run holds l. [`LeafLookup`] decodes a cut once into the first leaf of each
//! node and answers each query by binary search, for callers that need a few
//! directions of many cuts (the ground's detail points, `viscut_render::raster`)
//! rather than whole products.

use super::AnyCutRef;
use crate::tree::{index_first_leaf, index_height};

/// A decoded cut: its nodes' first leaves, run lengths and values, in leaf order, with
/// the gaps of a sparse cut as nodes of value 0, and the height of its largest node
/// (gaps aside).
#[derive(Clone, Debug, Default)]
pub struct LeafLookup {
    nodes: Vec<(u32, u32, f32)>,
    max_height: u32,
}

impl LeafLookup {
    /// Decodes `cut` (a tree of height `big_h`), keeping the buffer.
    pub fn set(&mut self, big_h: u32, cut: &AnyCutRef<'_>) {
        self.nodes.clear();
        self.max_height = 0;
        match cut {
            AnyCutRef::Height(c) => {
                let mut at = 0u32;
                for i in 0..c.len() {
                    let h = c.height(i);
                    self.max_height = self.max_height.max(h);
                    self.nodes.push((at, 1u32 << h, c.value(i)));
                    at += 1u32 << h;
                }
            }
            AnyCutRef::Index(c) => {
                for i in 0..c.len() {
                    let x = c.index(i);
                    let h = index_height(big_h, x);
                    self.max_height = self.max_height.max(h);
                    self.nodes
                        .push((index_first_leaf(big_h, x), 1u32 << h, c.value(i)));
                }
            }
        }
    }

    /// Decodes a sparse list of nodes (level-order indices in leaf order, as a merge
    /// that drops zeros leaves them); the leaves no node covers are 0.
    pub fn set_sparse(&mut self, big_h: u32, indices: &[u32], values: &[f32]) {
        self.nodes.clear();
        self.max_height = 0;
        let mut at = 0u32;
        for (&i, &v) in indices.iter().zip(values) {
            let first = index_first_leaf(big_h, i);
            if first > at {
                self.nodes.push((at, first - at, 0.0));
            }
            let h = index_height(big_h, i);
            self.max_height = self.max_height.max(h);
            self.nodes.push((first, 1u32 << h, v));
            at = first + (1u32 << h);
        }
        let total = 1u32 << big_h;
        if at < total {
            self.nodes.push((at, total - at, 0.0));
        }
    }

    /// The nodes in leaf order: (first leaf, leaves, value).
    pub fn nodes(&self) -> &[(u32, u32, f32)] {
        &self.nodes
    }

    /// The height of the largest node decoded (the gaps of a sparse cut aside).
    pub fn max_height(&self) -> u32 {
        self.max_height
    }

    /// The value at leaf `leaf` (leaf order): the covering node's, 0 where none covers it.
    pub fn value(&self, leaf: u32) -> f32 {
        let k = self.nodes.partition_point(|&(first, _, _)| first <= leaf);
        match k.checked_sub(1).map(|k| self.nodes[k]) {
            Some((first, n, v)) if leaf - first < n => v,
            _ => 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cut::{Cut, CutCoding, CutStreams, ValueCoding};

    #[test]
    fn every_leaf_reads_its_covering_nodes_value_in_both_codings() {
        let big_h = 4;
        // Heights of a cut over 16 leaves: 2, 0, 0, 1, 3 → runs 4, 1, 1, 2, 8.
        let cut =
            Cut::from_parts(big_h, vec![2, 0, 0, 1, 3], vec![0.5, 1.0, 0.0, 0.25, 1.0]).unwrap();
        let want = |l: u32| match l {
            0..4 => 0.5,
            4 => 1.0,
            5 => 0.0,
            6..8 => 0.25,
            _ => 1.0,
        };
        for coding in [CutCoding::Height, CutCoding::Index] {
            let s = CutStreams::pack(big_h, coding, ValueCoding::F32, [&cut]);
            let mut l = LeafLookup::default();
            l.set(big_h, &s.view().cut(0));
            for leaf in 0..16 {
                assert_eq!(l.value(leaf), want(leaf), "{coding:?} leaf {leaf}");
            }
        }
        // Sparse: nodes of height 1 at leaves 2..4 (index 2^3 − 1 + 1) and the leaf 9
        // (index 2^4 − 1 + 9).
        let mut l = LeafLookup::default();
        l.set_sparse(big_h, &[8, 24], &[0.5, 0.75]);
        let got: Vec<f32> = (0..16).map(|k| l.value(k)).collect();
        assert_eq!(l.max_height(), 1);
        assert_eq!(
            l.nodes().iter().map(|n| n.1).sum::<u32>(),
            16,
            "gaps filled"
        );
        let mut want = vec![0.0; 16];
        want[2] = 0.5;
        want[3] = 0.5;
        want[9] = 0.75;
        assert_eq!(got, want);
    }
}
