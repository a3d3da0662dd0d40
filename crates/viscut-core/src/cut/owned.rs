//! A cut held in memory ([`Cut`]): node heights and values in leaf order, and the check
//! that a height sequence tiles the leaves (METHOD.md, "Cuts"): node j of height h_j
//! covers [C_j, C_j + 2^h_j), C_0 = 0, and the heights form a cut exactly when every C_j
//! is a multiple of 2^h_j and the spans end at N = 2^H.

use crate::error::CoreError;
use crate::tree::{index_first_leaf, index_height, node_index};

/// A cut held in memory: heights and values of its nodes in leaf order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cut {
    heights: Vec<u8>,
    values: Vec<f32>,
}

impl Cut {
    /// The one-node cut {root} of a tree of height `big_h`.
    pub fn root(big_h: u32, value: f32) -> Self {
        Self {
            heights: vec![big_h as u8],
            values: vec![value],
        }
    }

    /// A cut from heights and values, checked against a tree of height `big_h`.
    pub fn from_parts(big_h: u32, heights: Vec<u8>, values: Vec<f32>) -> Result<Self, CoreError> {
        let cut = Self { heights, values };
        cut.validate(big_h)?;
        Ok(cut)
    }

    /// A cut from heights and values without checking; call [`Cut::validate`] before use
    /// if they were not produced by this crate.
    pub fn from_parts_unchecked(heights: Vec<u8>, values: Vec<f32>) -> Self {
        Self { heights, values }
    }

    /// Empties the cut, keeping its buffers.
    pub fn clear(&mut self) {
        self.heights.clear();
        self.values.clear();
    }

    /// Shortens the cut to its first `len` nodes (used by builders).
    pub(crate) fn truncate(&mut self, len: usize) {
        self.heights.truncate(len);
        self.values.truncate(len);
    }

    /// Splits into (heights, values).
    pub fn into_parts(self) -> (Vec<u8>, Vec<f32>) {
        (self.heights, self.values)
    }

    /// Appends a node (in leaf order).
    #[inline]
    pub fn push(&mut self, height: u8, value: f32) {
        self.heights.push(height);
        self.values.push(value);
    }

    /// Number of nodes.
    #[inline]
    pub fn len(&self) -> usize {
        self.heights.len()
    }

    /// Whether the cut has no nodes (not a valid cut).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.heights.is_empty()
    }

    /// Node heights in leaf order.
    pub fn heights(&self) -> &[u8] {
        &self.heights
    }

    /// Node values in leaf order.
    pub fn values(&self) -> &[f32] {
        &self.values
    }

    /// Mutable node values (the structure stays fixed).
    pub fn values_mut(&mut self) -> &mut [f32] {
        &mut self.values
    }

    /// Both streams, to be filled in place by a decoder; they must stay equally long.
    pub(crate) fn parts_mut(&mut self) -> (&mut Vec<u8>, &mut Vec<f32>) {
        (&mut self.heights, &mut self.values)
    }

    /// Iterates over (height, first leaf, value).
    pub fn iter(&self) -> impl Iterator<Item = (u32, u32, f32)> + '_ {
        let mut c = 0u32;
        self.heights.iter().zip(&self.values).map(move |(&h, &v)| {
            let s = c;
            c = c.wrapping_add(1u32 << h);
            (h as u32, s, v)
        })
    }

    /// Checks that the nodes tile the N = 2^big_h leaves exactly once.
    pub fn validate(&self, big_h: u32) -> Result<(), CoreError> {
        validate_heights(big_h, self.heights.iter().map(|&h| h as u32), self.len())?;
        if self.values.len() != self.heights.len() {
            return Err(CoreError::InvalidCut(format!(
                "{} heights but {} values",
                self.heights.len(),
                self.values.len()
            )));
        }
        Ok(())
    }

    /// The function the cut stands for, at every leaf.
    pub fn expand(&self, big_h: u32) -> Vec<f32> {
        let mut out = vec![0.0; 1usize << big_h];
        for (h, s, v) in self.iter() {
            out[s as usize..(s as usize + (1usize << h))].fill(v);
        }
        out
    }

    /// Level-order indices of the nodes.
    pub fn indices(&self, big_h: u32) -> Vec<u32> {
        self.iter()
            .map(|(h, s, _)| node_index(big_h, h, s))
            .collect()
    }

    /// Converts index-coded nodes (in leaf order) back to a cut, checking validity.
    pub fn from_indices(big_h: u32, indices: &[u32], values: &[f32]) -> Result<Self, CoreError> {
        let max = (2u64 << big_h) - 2;
        if indices.iter().any(|&i| i as u64 > max) {
            return Err(CoreError::InvalidCut("node index beyond the tree".into()));
        }
        let heights: Vec<u8> = indices
            .iter()
            .map(|&i| index_height(big_h, i) as u8)
            .collect();
        let cut = Self::from_parts(big_h, heights, values.to_vec())?;
        for ((_, s, _), &i) in cut.iter().zip(indices) {
            if index_first_leaf(big_h, i) != s {
                return Err(CoreError::InvalidCut(
                    "indices are not in leaf order".into(),
                ));
            }
        }
        Ok(cut)
    }
}

impl Cut {
    /// Makes this the cut of a sparse node list — index-coded nodes in leaf order that
    /// need not cover every leaf, as a merge that drops zeros leaves them — with every
    /// gap filled by value 0 in the fewest aligned nodes (greedy: at position c the
    /// largest 2^h that divides c and fits before the next node). The nodes given are
    /// kept as they are; an empty list gives the one-node cut {root} with value 0.
    pub fn fill_from_sparse(&mut self, big_h: u32, indices: &[u32], values: &[f32]) {
        self.clear();
        let mut c = 0u64;
        let fill_to = |cut: &mut Cut, c: &mut u64, end: u64| {
            while *c < end {
                let align = if *c == 0 { big_h } else { c.trailing_zeros() };
                let room = 63 - (end - *c).leading_zeros();
                let h = align.min(room).min(big_h);
                cut.push(h as u8, 0.0);
                *c += 1u64 << h;
            }
        };
        for (&i, &v) in indices.iter().zip(values) {
            let h = index_height(big_h, i);
            fill_to(self, &mut c, index_first_leaf(big_h, i) as u64);
            self.push(h as u8, v);
            c += 1u64 << h;
        }
        fill_to(self, &mut c, 1u64 << big_h);
    }
}

/// Checks that a height sequence tiles 2^big_h leaves with aligned nodes.
pub fn validate_heights(
    big_h: u32,
    heights: impl Iterator<Item = u32>,
    len: usize,
) -> Result<(), CoreError> {
    let n = 1u64 << big_h;
    if len == 0 {
        return Err(CoreError::InvalidCut("a cut has at least one node".into()));
    }
    let mut c = 0u64;
    for (j, h) in heights.enumerate() {
        if h > big_h {
            return Err(CoreError::InvalidCut(format!(
                "node {j} has height {h} above the root's {big_h}"
            )));
        }
        if c >= n {
            return Err(CoreError::InvalidCut(format!(
                "node {j} lies beyond the last leaf"
            )));
        }
        if !c.is_multiple_of(1u64 << h) {
            return Err(CoreError::InvalidCut(format!(
                "node {j} of height {h} starts at leaf {c}, not a tree node"
            )));
        }
        c += 1u64 << h;
    }
    if c != n {
        return Err(CoreError::InvalidCut(format!(
            "the nodes cover {c} leaves, not {n}"
        )));
    }
    Ok(())
}
