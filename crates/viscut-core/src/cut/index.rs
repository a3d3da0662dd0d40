//! Index-coded cuts, the baseline of \[1\] and \[2\] (METHOD.md, "The compact cut"): every
//! node stores its level-order index index(h, C) = 2^(H−h) − 1 + C/2^h, as little-endian
//! u16 while 2N − 1 ≤ 65,536 ([`index_width`] 2), else u32. [`IndexCodec::encode`]
//! writes an index, [`IndicesRef`] reads it back.

use super::owned::Cut;
use super::value::ValuesRef;
use crate::error::CoreError;

/// Bytes per stored index: 2 while every level-order index fits 16 bits, else 4.
pub fn index_width(big_h: u32) -> usize {
    if (2u64 << big_h) - 1 <= 1 << 16 { 2 } else { 4 }
}

/// The level-order index code of a node stream; the reader is [`IndicesRef`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IndexCodec;

impl IndexCodec {
    /// Appends index `i` of a node of a tree of height `big_h` to `stream`.
    #[inline(always)]
    pub fn encode(stream: &mut Vec<u8>, big_h: u32, i: u32) {
        if index_width(big_h) == 2 {
            stream.extend_from_slice(&(i as u16).to_le_bytes());
        } else {
            stream.extend_from_slice(&i.to_le_bytes());
        }
    }
}

/// Indices of a packed node stream.
#[derive(Clone, Copy, Debug)]
pub enum IndicesRef<'a> {
    /// Little-endian u16.
    U16(&'a [u8]),
    /// Little-endian u32.
    U32(&'a [u8]),
}

impl IndicesRef<'_> {
    #[inline(always)]
    fn get(&self, j: usize) -> u32 {
        match self {
            IndicesRef::U16(b) => u16::from_le_bytes([b[2 * j], b[2 * j + 1]]) as u32,
            IndicesRef::U32(b) => {
                let s = &b[4 * j..4 * j + 4];
                u32::from_le_bytes([s[0], s[1], s[2], s[3]])
            }
        }
    }
}

/// An index-coded cut inside a packed stream: nodes [first, first + len).
#[derive(Clone, Copy, Debug)]
pub struct IndexCutRef<'a> {
    indices: IndicesRef<'a>,
    values: ValuesRef<'a>,
    first: usize,
    len: usize,
}

impl<'a> IndexCutRef<'a> {
    /// The cut of nodes [first, first + len) of the streams; `index_bytes` holds u16
    /// indices when [`index_width`] is 2, else u32. The caller guarantees validity.
    pub fn new(
        big_h: u32,
        index_bytes: &'a [u8],
        values: ValuesRef<'a>,
        first: usize,
        len: usize,
    ) -> Self {
        let indices = if index_width(big_h) == 2 {
            IndicesRef::U16(index_bytes)
        } else {
            IndicesRef::U32(index_bytes)
        };
        Self {
            indices,
            values,
            first,
            len,
        }
    }

    /// Number of nodes.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the cut has no nodes.
    #[inline(always)]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Level-order index of node i.
    #[inline(always)]
    pub fn index(&self, i: usize) -> u32 {
        self.indices.get(self.first + i)
    }

    /// Value of node i.
    #[inline(always)]
    pub fn value(&self, i: usize) -> f32 {
        self.values.get(self.first + i)
    }

    /// Decodes into `out` (cleared first) without checking validity: heights from the
    /// indices of a tree of height `big_h`.
    pub fn decode_into(&self, big_h: u32, out: &mut Cut) {
        let (hs, vs) = out.parts_mut();
        hs.clear();
        vs.clear();
        hs.extend((0..self.len).map(|i| crate::tree::index_height(big_h, self.index(i)) as u8));
        self.values.decode_range(self.first, self.len, vs);
    }

    /// Decodes into an in-memory cut, checking validity.
    pub fn to_cut(&self, big_h: u32) -> Result<Cut, CoreError> {
        let idx: Vec<u32> = (0..self.len).map(|i| self.index(i)).collect();
        let val: Vec<f32> = (0..self.len).map(|i| self.value(i)).collect();
        Cut::from_indices(big_h, &idx, &val)
    }
}
