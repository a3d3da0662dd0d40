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
    /// Level-order indices (the baseline of [1], [2]).
    Index,
}

impl CutCoding {
    /// Stable numeric code used in data files.
    pub fn code(self) -> u8 {
        match self {
            CutCoding::Height => 0,
            CutCoding::Index => 1,
        }
    }

    /// Inverse of [`CutCoding::code`].
    pub fn from_code(c: u8) -> Option<Self> {
        match c {
            0 => Some(CutCoding::Height),
            1 => Some(CutCoding::Index),
            _ => None,
        }
    }

    /// Name as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            CutCoding::Height => "height",
            CutCoding::Index => "index",
        }
    }

    /// Bytes taken by the positions of `n` nodes in a tree of height `big_h`.
    pub fn bytes(self, big_h: u32, n: usize) -> usize {
        match self {
            CutCoding::Height => n.div_ceil(2),
            CutCoding::Index => n * index_width(big_h),
        }
    }
}

impl std::str::FromStr for CutCoding {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "height" => Ok(CutCoding::Height),
            "index" => Ok(CutCoding::Index),
            _ => Err(CoreError::InvalidParameter(format!(
                "unknown cut coding {s:?} (expected height or index)"
            ))),
        }
    }
}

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
