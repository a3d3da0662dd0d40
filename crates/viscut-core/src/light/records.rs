//! Per-node shading records: a node's direction and lighting side by side, so that
//! shading reads both with one memory access.
//!
//! Equation (3) looks up, for each node k of a merged cut, l_k in the light tree and ω_k
//! in a direction array, both by level-order index. The cut's nodes are scattered over
//! the tree, so each look-up may miss the cache; two arrays cost two. A [`NodeRecords`]
//! interleaves them into one 24-byte record per node (1.5 MiB at H = 15, within a core's
//! L2 cache on the machines we measure), which the shading kernel reads with two loads
//! and transposes into its lanes in registers. It is built from a light tree and the
//! node directions shading uses (the tree's mean directions or the light tree's
//! light-weighted ones), once per lighting or direction change: 2^(H+1) − 1 copies,
//! about a millisecond at H = 15.

use glam::Vec3;

use super::LightTree;

/// One node's direction ω_k and lighting l_k (RGB): 24 bytes, six f32 in a row.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct NodeRecord {
    /// ω_k, unit.
    pub dir: [f32; 3],
    /// l_k, the lighting integrated over the node's solid angle.
    pub rgb: [f32; 3],
}

impl NodeRecord {
    /// The record of direction `dir` and lighting `rgb`.
    pub fn new(dir: Vec3, rgb: [f32; 3]) -> Self {
        Self {
            dir: dir.to_array(),
            rgb,
        }
    }
}

/// Every node's [`NodeRecord`], by level-order index.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NodeRecords {
    records: Vec<NodeRecord>,
}

impl NodeRecords {
    /// The records of `light`'s nodes with directions `dirs` (one per node).
    pub fn new(light: &LightTree, dirs: &[Vec3]) -> Self {
        assert_eq!(
            light.nodes().len(),
            dirs.len(),
            "one direction per light tree node"
        );
        let records = light
            .nodes()
            .iter()
            .zip(dirs)
            .map(|(l, d)| NodeRecord::new(*d, *l))
            .collect();
        Self { records }
    }

    /// The records by level-order index.
    pub fn as_slice(&self) -> &[NodeRecord] {
        &self.records
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Whether these are the records of `light` with directions `dirs`, bit for bit.
    pub fn matches(&self, light: &LightTree, dirs: &[Vec3]) -> bool {
        self.records.len() == dirs.len()
            && self.records.len() == light.nodes().len()
            && self
                .records
                .iter()
                .zip(light.nodes().iter().zip(dirs))
                .all(|(r, (l, d))| {
                    r.rgb.map(f32::to_bits) == l.map(f32::to_bits)
                        && r.dir.map(f32::to_bits) == d.to_array().map(f32::to_bits)
                })
    }
}
