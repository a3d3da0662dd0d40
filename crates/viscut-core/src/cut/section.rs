//! How node positions are stored ([`CutCoding`]: 4-bit heights or level-order indices)
//! and the exact byte size of a section of cuts (METHOD.md, "The compact cut"): the node
//! stream (positions and values) plus (cuts + 1) 64-bit offsets.

use super::index::index_width;
use super::value::ValueCoding;
use crate::error::CoreError;

/// How node positions are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CutCoding {
    /// 4-bit heights (the paper).
    Height,
    /// Level-order indices (the baseline of \[1\], \[2\]).
    Index,
}

impl CutCoding {
    /// Bytes taken by the positions of `n` nodes in a tree of height `big_h`.
    pub fn bytes(self, big_h: u32, n: usize) -> usize {
        match self {
            CutCoding::Height => n.div_ceil(2),
            CutCoding::Index => n * index_width(big_h),
        }
    }
}

viscut_choice::choices! {
    CutCoding, "cut coding", CoreError, CoreError::InvalidParameter;
    Height => "height",
    Index => "index",
}

viscut_choice::codes! { CutCoding: u8; Height = 0, Index = 1 }

/// Exact bytes of a section of `cuts` cuts with `nodes` nodes in all: the node stream
/// plus the (cuts + 1) 64-bit offsets.
pub fn section_bytes(
    coding: CutCoding,
    values: ValueCoding,
    big_h: u32,
    cuts: usize,
    nodes: usize,
) -> usize {
    coding.bytes(big_h, nodes) + values.bytes(nodes) + 8 * (cuts + 1)
}
