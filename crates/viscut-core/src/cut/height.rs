//! Height-coded cuts (METHOD.md, "The compact cut"): the paper's compact cut stores only
//! each node's height, 4 bits, and its value; a node's position follows from the heights
//! before it (C_{j+1} = C_j + 2^h_j).
//!
//! [`HeightCodec`] holds both directions of the code. Nibbles are packed two per byte,
//! low nibble first: global node j sits in byte j / 2, bits 4 (j mod 2) .. +4. A one-node
//! cut is the root whatever its nibble says (it is written 0), which is how H = 16 fits
//! 4 bits (see the module docs of [`crate::cut`], "Heights at N = 65,536").

use super::owned::{Cut, validate_heights};
use super::value::ValuesRef;
use crate::error::CoreError;

/// The 4-bit height code of a node stream: [`HeightCodec::encode`] and
/// [`HeightCodec::decode`] side by side.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HeightCodec;

impl HeightCodec {
    /// The nibble stored for a node of height `h` in a cut of `cut_len` nodes: the root
    /// of a one-node cut is written 0, every other height as it is.
    #[inline(always)]
    pub fn nibble(h: u32, cut_len: usize) -> u8 {
        if cut_len == 1 { 0 } else { h as u8 }
    }

    /// Appends the nibble of global node `j` (nodes are appended in order) to `stream`.
    #[inline(always)]
    pub fn encode(stream: &mut Vec<u8>, j: usize, nibble: u8) {
        if j.is_multiple_of(2) {
            stream.push(nibble);
        } else {
            *stream.last_mut().unwrap() |= nibble << 4;
        }
    }

    /// Height of global node `j` of `stream`, in a cut of `cut_len` nodes of a tree of
    /// height `big_h`.
    #[inline(always)]
    pub fn decode(stream: &[u8], j: usize, cut_len: usize, big_h: u32) -> u32 {
        if cut_len == 1 {
            return big_h;
        }
        ((stream[j >> 1] >> ((j & 1) << 2)) & 15) as u32
    }
}

/// A height-coded cut inside a packed stream: nodes [first, first + len).
#[derive(Clone, Copy, Debug)]
pub struct HeightCutRef<'a> {
    heights: &'a [u8],
    values: ValuesRef<'a>,
    first: usize,
    len: usize,
    big_h: u32,
}

impl<'a> HeightCutRef<'a> {
    /// The cut of nodes [first, first + len) of the streams. The caller guarantees the
    /// nodes form a valid cut (data files check it when they are opened).
    pub fn new(
        big_h: u32,
        heights: &'a [u8],
        values: ValuesRef<'a>,
        first: usize,
        len: usize,
    ) -> Self {
        Self {
            heights,
            values,
            first,
            len,
            big_h,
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

    /// Height of node i.
    #[inline(always)]
    pub fn height(&self, i: usize) -> u32 {
        HeightCodec::decode(self.heights, self.first + i, self.len, self.big_h)
    }

    /// Value of node i.
    #[inline(always)]
    pub fn value(&self, i: usize) -> f32 {
        self.values.get(self.first + i)
    }

    /// Decodes into `out` (cleared first), in one loop over the heights and one over
    /// the values.
    pub fn decode_into(&self, out: &mut Cut) {
        let (hs, vs) = out.parts_mut();
        hs.clear();
        vs.clear();
        if self.len == 1 {
            hs.push(self.big_h as u8);
        } else {
            let h = self.heights;
            hs.extend(
                (self.first..self.first + self.len).map(|j| (h[j >> 1] >> ((j & 1) << 2)) & 15),
            );
        }
        self.values.decode_range(self.first, self.len, vs);
    }

    /// Decodes into an in-memory cut.
    pub fn to_cut(&self) -> Cut {
        let mut c = Cut::default();
        for i in 0..self.len {
            c.push(self.height(i) as u8, self.value(i));
        }
        c
    }

    /// Checks the heights tile the leaves.
    pub fn validate(&self) -> Result<(), CoreError> {
        validate_heights(self.big_h, (0..self.len).map(|i| self.height(i)), self.len)
    }
}
