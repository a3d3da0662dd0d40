//! Packed node streams of a set of cuts (METHOD.md, "The compact cut"): one global node
//! stream (positions and values) and the cut offsets into it. [`CutStreamWriter`] packs,
//! [`CutStreams`] owns, [`CutStreamsRef`] borrows (from memory or a mapped file) and
//! hands out each cut in its coding ([`AnyCutRef`]).

use super::height::{HeightCodec, HeightCutRef};
use super::index::{IndexCodec, IndexCutRef};
use super::owned::Cut;
use super::section::CutCoding;
use super::value::{ValueCoding, ValuesRef};
use crate::error::CoreError;
use crate::tree::node_index;

/// Appends cuts to packed node streams (the writer side of [`HeightCutRef`] and
/// [`IndexCutRef`]).
#[derive(Clone, Debug)]
pub struct CutStreamWriter {
    streams: CutStreams,
}

impl CutStreamWriter {
    /// A writer for a tree of height `big_h`.
    pub fn new(big_h: u32, coding: CutCoding, values: ValueCoding) -> Self {
        Self {
            streams: CutStreams {
                big_h,
                coding,
                value_coding: values,
                positions: Vec::new(),
                values: Vec::new(),
                offsets: vec![0],
            },
        }
    }

    /// Appends one cut (already valid for the tree).
    pub fn push(&mut self, cut: &Cut) {
        self.streams.push(cut);
    }

    /// Number of nodes written.
    pub fn nodes(&self) -> usize {
        self.streams.nodes()
    }

    /// Number of cuts written.
    pub fn cuts(&self) -> usize {
        self.streams.len()
    }

    /// The streams.
    pub fn finish(self) -> CutStreams {
        self.streams
    }
}

/// Owned packed streams of a set of cuts: the node stream (positions and values) and
/// the cut offsets into it.
#[derive(Clone, Debug, PartialEq)]
pub struct CutStreams {
    /// Height of the tree.
    pub big_h: u32,
    /// How positions are coded.
    pub coding: CutCoding,
    /// How values are coded.
    pub value_coding: ValueCoding,
    /// Heights (nibbles) or indices (u16/u32 LE).
    pub positions: Vec<u8>,
    /// Values.
    pub values: Vec<u8>,
    /// Cut i is nodes `offsets[i]` up to, not including, `offsets[i + 1]`.
    pub offsets: Vec<u64>,
}

impl CutStreams {
    /// Packs `cuts` (each valid for a tree of height `big_h`).
    pub fn pack<'c>(
        big_h: u32,
        coding: CutCoding,
        value_coding: ValueCoding,
        cuts: impl IntoIterator<Item = &'c Cut>,
    ) -> Self {
        let mut w = CutStreamWriter::new(big_h, coding, value_coding);
        for c in cuts {
            w.push(c);
        }
        w.finish()
    }

    /// Empties the streams, keeping their buffers (to pack other cuts in place).
    pub fn clear(&mut self) {
        self.positions.clear();
        self.values.clear();
        self.offsets.clear();
        self.offsets.push(0);
    }

    /// Appends one cut (already valid for the tree).
    pub fn push(&mut self, cut: &Cut) {
        let len = cut.len();
        let mut j = self.nodes();
        for (h, s, v) in cut.iter() {
            match self.coding {
                CutCoding::Height => {
                    HeightCodec::encode(&mut self.positions, j, HeightCodec::nibble(h, len));
                }
                CutCoding::Index => {
                    IndexCodec::encode(
                        &mut self.positions,
                        self.big_h,
                        node_index(self.big_h, h, s),
                    );
                }
            }
            self.value_coding.encode(&mut self.values, j, v);
            j += 1;
        }
        self.offsets.push(j as u64);
    }

    /// Number of cuts.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Whether there are no cuts.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total nodes.
    pub fn nodes(&self) -> usize {
        *self.offsets.last().unwrap() as usize
    }

    /// Exact bytes (node stream and offsets).
    pub fn bytes(&self) -> usize {
        self.positions.len() + self.values.len() + 8 * self.offsets.len()
    }

    /// A borrowed view.
    pub fn view(&self) -> CutStreamsRef<'_> {
        CutStreamsRef {
            big_h: self.big_h,
            coding: self.coding,
            value_coding: self.value_coding,
            positions: &self.positions,
            values: &self.values,
            offsets: OffsetsRef::Owned(&self.offsets),
        }
    }

    /// Cut i, height-coded (panics if the streams are index-coded).
    pub fn height_cut(&self, i: usize) -> HeightCutRef<'_> {
        self.view().height_cut(i)
    }

    /// Cut i, index-coded (panics if the streams are height-coded).
    pub fn index_cut(&self, i: usize) -> IndexCutRef<'_> {
        self.view().index_cut(i)
    }
}

/// Cut offsets, owned in memory or little-endian bytes of a mapped file.
#[derive(Clone, Copy, Debug)]
pub enum OffsetsRef<'a> {
    /// In memory.
    Owned(&'a [u64]),
    /// Little-endian u64 bytes.
    Bytes(&'a [u8]),
}

impl OffsetsRef<'_> {
    /// Offset i.
    #[inline(always)]
    pub fn get(&self, i: usize) -> u64 {
        match self {
            OffsetsRef::Owned(o) => o[i],
            OffsetsRef::Bytes(b) => {
                let mut a = [0u8; 8];
                a.copy_from_slice(&b[8 * i..8 * i + 8]);
                u64::from_le_bytes(a)
            }
        }
    }

    /// Number of offsets (cuts + 1).
    pub fn len(&self) -> usize {
        match self {
            OffsetsRef::Owned(o) => o.len(),
            OffsetsRef::Bytes(b) => b.len() / 8,
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Borrowed packed streams (from memory or a mapped file).
#[derive(Clone, Copy, Debug)]
pub struct CutStreamsRef<'a> {
    /// Height of the tree.
    pub big_h: u32,
    /// How positions are coded.
    pub coding: CutCoding,
    /// How values are coded.
    pub value_coding: ValueCoding,
    /// Heights or indices.
    pub positions: &'a [u8],
    /// Values.
    pub values: &'a [u8],
    /// Cut offsets.
    pub offsets: OffsetsRef<'a>,
}

/// A cut in either coding.
#[derive(Clone, Copy, Debug)]
pub enum AnyCutRef<'a> {
    /// Height-coded.
    Height(HeightCutRef<'a>),
    /// Index-coded.
    Index(IndexCutRef<'a>),
}

impl AnyCutRef<'_> {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        match self {
            AnyCutRef::Height(c) => c.len(),
            AnyCutRef::Index(c) => c.len(),
        }
    }

    /// Whether there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Decodes into `out` (cleared first) without checking validity, in a tree of
    /// height `big_h`.
    pub fn decode_into(&self, big_h: u32, out: &mut Cut) {
        match self {
            AnyCutRef::Height(c) => c.decode_into(out),
            AnyCutRef::Index(c) => c.decode_into(big_h, out),
        }
    }

    /// Decodes into an in-memory cut.
    pub fn to_cut(&self, big_h: u32) -> Result<Cut, CoreError> {
        match self {
            AnyCutRef::Height(c) => Ok(c.to_cut()),
            AnyCutRef::Index(c) => c.to_cut(big_h),
        }
    }
}

impl<'a> CutStreamsRef<'a> {
    /// Number of cuts.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no cuts.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total nodes.
    pub fn nodes(&self) -> usize {
        self.offsets.get(self.len()) as usize
    }

    /// Number of nodes of cut i.
    pub fn cut_len(&self, i: usize) -> usize {
        (self.offsets.get(i + 1) - self.offsets.get(i)) as usize
    }

    /// Cut i in its coding.
    pub fn cut(&self, i: usize) -> AnyCutRef<'a> {
        match self.coding {
            CutCoding::Height => AnyCutRef::Height(self.height_cut(i)),
            CutCoding::Index => AnyCutRef::Index(self.index_cut(i)),
        }
    }

    /// First node and node count of cut i.
    fn span(&self, i: usize) -> (usize, usize) {
        let a = self.offsets.get(i) as usize;
        (a, self.offsets.get(i + 1) as usize - a)
    }

    fn values_ref(&self) -> ValuesRef<'a> {
        ValuesRef::new(self.value_coding, self.values)
    }

    /// Cut i, height-coded (panics if the streams are index-coded).
    pub fn height_cut(&self, i: usize) -> HeightCutRef<'a> {
        assert_eq!(self.coding, CutCoding::Height, "streams are index-coded");
        let (a, n) = self.span(i);
        HeightCutRef::new(self.big_h, self.positions, self.values_ref(), a, n)
    }

    /// Cut i, index-coded (panics if the streams are height-coded).
    pub fn index_cut(&self, i: usize) -> IndexCutRef<'a> {
        assert_eq!(self.coding, CutCoding::Index, "streams are height-coded");
        let (a, n) = self.span(i);
        IndexCutRef::new(self.big_h, self.positions, self.values_ref(), a, n)
    }

    /// Re-encodes every cut (lossless when the value coding does not narrow).
    pub fn reencode(
        &self,
        coding: CutCoding,
        value_coding: ValueCoding,
    ) -> Result<CutStreams, CoreError> {
        let mut w = CutStreamWriter::new(self.big_h, coding, value_coding);
        for i in 0..self.len() {
            w.push(&self.cut(i).to_cut(self.big_h)?);
        }
        Ok(w.finish())
    }

    /// Checks that the streams are consistent and every cut tiles the leaves; what a
    /// reader must know before handing cuts to a merge.
    pub fn validate(&self) -> Result<(), CoreError> {
        use rayon::prelude::*;
        let cuts = self.len();
        if self.offsets.is_empty() || self.offsets.get(0) != 0 {
            return Err(CoreError::InvalidCut("offsets must start at 0".into()));
        }
        for i in 0..cuts {
            if self.offsets.get(i + 1) <= self.offsets.get(i) {
                return Err(CoreError::InvalidCut(format!(
                    "cut {i} is empty or offsets decrease"
                )));
            }
        }
        let nodes = self.nodes();
        if self.positions.len() != self.coding.bytes(self.big_h, nodes)
            || self.values.len() != self.value_coding.bytes(nodes)
        {
            return Err(CoreError::InvalidCut(format!(
                "{nodes} nodes need {} position and {} value bytes, found {} and {}",
                self.coding.bytes(self.big_h, nodes),
                self.value_coding.bytes(nodes),
                self.positions.len(),
                self.values.len()
            )));
        }
        if self.value_coding == ValueCoding::F32 {
            for j in 0..nodes {
                let v = ValuesRef::F32(self.values).get(j);
                if !v.is_finite() {
                    return Err(CoreError::InvalidCut(format!(
                        "node {j} has a non-finite value"
                    )));
                }
            }
        }
        (0..cuts)
            .into_par_iter()
            .try_for_each(|i| match self.cut(i) {
                AnyCutRef::Height(c) => c
                    .validate()
                    .map_err(|e| CoreError::InvalidCut(format!("cut {i}: {e}"))),
                AnyCutRef::Index(c) => c
                    .to_cut(self.big_h)
                    .map(|_| ())
                    .map_err(|e| CoreError::InvalidCut(format!("cut {i}: {e}"))),
            })
    }
}
