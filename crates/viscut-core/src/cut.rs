//! Cuts of the direction tree and their two encodings (METHOD.md, "Cuts" and "The
//! compact cut").
//!
//! A cut is a set of nodes that meets every root-to-leaf path exactly once: a partition
//! of the N directions into clusters. Kept in leaf order, node j of height h_j covers the
//! leaves [C_j, C_j + 2^h_j) with C_0 = 0 and C_{j+1} = C_j + 2^h_j. A sequence of heights
//! is a cut exactly when every node is aligned (C_j is a multiple of 2^h_j, so the span is
//! a tree node) and the spans end at N. The position of each node thus follows from the
//! heights before it, which is the paper's compact cut:
//!
//! - **height-coded** ([`HeightCutRef`]): 4 bits of height per node plus its value;
//! - **index-coded** ([`IndexCutRef`], the baseline of [1] and [2]): the node's
//!   level-order index (16 bits while 2N − 1 ≤ 65,536) plus its value.
//!
//! The conversion is lossless both ways: index(h, C) = 2^(H−h) − 1 + C/2^h, and back
//! through [`crate::tree::index_height`] / [`crate::tree::index_first_leaf`].
//!
//! # Heights at N = 65,536 (choice)
//!
//! H = 16 gives 17 heights, 0..=16, one more than 4 bits hold. Height 16 is the root,
//! and the root can only appear in the one-node cut {root}: any cut of two or more nodes
//! has every height ≤ H − 1 = 15. So a one-node cut is decoded as the root whatever its
//! nibble says (we write 0), and every other cut stores its heights as they are. The
//! rule is the same for every H and costs no bits.
//!
//! # Index width (choice)
//!
//! Level-order indices run up to 2N − 2: 65,534 for N = 32,768, which fits 16 bits; for
//! N = 65,536 they need 17 bits and the index form stores 32-bit indices.
//!
//! # Values
//!
//! [`ValueCoding`]: 32-bit floats; 8-bit fixed point q = round(255 v) for values in
//! [0, 1]; or 1 bit for binary functions (VCF visibility with a zero error threshold).
//!
//! # Byte accounting
//!
//! A section of cuts stores one global node stream: heights as nibbles (two per byte,
//! low nibble first), or indices as little-endian u16/u32; values as f32, u8 or bits
//! (LSB first). A cut is the node range [offset_i, offset_i+1) of the stream, so cuts
//! are packed back to back with no padding; [`section_bytes`] gives the exact size.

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

/// How node values are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ValueCoding {
    /// 32-bit floats.
    F32,
    /// 8-bit fixed point, q = round(255 v), for values in [0, 1].
    U8,
    /// One bit, for binary functions.
    Bit,
}

impl ValueCoding {
    /// Stable numeric code used in data files.
    pub fn code(self) -> u8 {
        match self {
            ValueCoding::F32 => 0,
            ValueCoding::U8 => 1,
            ValueCoding::Bit => 2,
        }
    }

    /// Inverse of [`ValueCoding::code`].
    pub fn from_code(c: u8) -> Option<Self> {
        match c {
            0 => Some(ValueCoding::F32),
            1 => Some(ValueCoding::U8),
            2 => Some(ValueCoding::Bit),
            _ => None,
        }
    }

    /// Name as used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ValueCoding::F32 => "f32",
            ValueCoding::U8 => "u8",
            ValueCoding::Bit => "bit",
        }
    }

    /// Bytes taken by `n` values (bits rounded up to whole bytes).
    pub fn bytes(self, n: usize) -> usize {
        match self {
            ValueCoding::F32 => 4 * n,
            ValueCoding::U8 => n,
            ValueCoding::Bit => n.div_ceil(8),
        }
    }

    /// The value as it reads back after encoding.
    #[inline]
    pub fn quantise(self, v: f32) -> f32 {
        match self {
            ValueCoding::F32 => v,
            ValueCoding::U8 => (v.clamp(0.0, 1.0) * 255.0).round() / 255.0,
            ValueCoding::Bit => {
                if v >= 0.5 {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }
}

impl std::str::FromStr for ValueCoding {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "f32" => Ok(ValueCoding::F32),
            "u8" => Ok(ValueCoding::U8),
            "bit" | "1bit" => Ok(ValueCoding::Bit),
            _ => Err(CoreError::InvalidParameter(format!(
                "unknown value coding {s:?} (expected f32, u8 or bit)"
            ))),
        }
    }
}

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

/// Bytes per stored index: 2 while every level-order index fits 16 bits, else 4.
pub fn index_width(big_h: u32) -> usize {
    if (2u64 << big_h) - 1 <= 1 << 16 { 2 } else { 4 }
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

/// Appends cuts to packed node streams (the writer side of [`HeightCutRef`] and
/// [`IndexCutRef`]).
#[derive(Clone, Debug)]
pub struct CutStreamWriter {
    big_h: u32,
    coding: CutCoding,
    values: ValueCoding,
    nodes: usize,
    positions: Vec<u8>,
    value_bytes: Vec<u8>,
    offsets: Vec<u64>,
}

impl CutStreamWriter {
    /// A writer for a tree of height `big_h`.
    pub fn new(big_h: u32, coding: CutCoding, values: ValueCoding) -> Self {
        Self {
            big_h,
            coding,
            values,
            nodes: 0,
            positions: Vec::new(),
            value_bytes: Vec::new(),
            offsets: vec![0],
        }
    }

    /// Appends one cut (already valid for the tree).
    pub fn push(&mut self, cut: &Cut) {
        let single = cut.len() == 1;
        for (h, s, v) in cut.iter() {
            let j = self.nodes;
            match self.coding {
                CutCoding::Height => {
                    let nib = if single { 0 } else { h as u8 };
                    if j.is_multiple_of(2) {
                        self.positions.push(nib);
                    } else {
                        *self.positions.last_mut().unwrap() |= nib << 4;
                    }
                }
                CutCoding::Index => {
                    let i = node_index(self.big_h, h, s);
                    if index_width(self.big_h) == 2 {
                        self.positions.extend_from_slice(&(i as u16).to_le_bytes());
                    } else {
                        self.positions.extend_from_slice(&i.to_le_bytes());
                    }
                }
            }
            match self.values {
                ValueCoding::F32 => self.value_bytes.extend_from_slice(&v.to_le_bytes()),
                ValueCoding::U8 => self
                    .value_bytes
                    .push((v.clamp(0.0, 1.0) * 255.0).round() as u8),
                ValueCoding::Bit => {
                    if j.is_multiple_of(8) {
                        self.value_bytes.push(0);
                    }
                    if v >= 0.5 {
                        *self.value_bytes.last_mut().unwrap() |= 1 << (j % 8);
                    }
                }
            }
            self.nodes += 1;
        }
        self.offsets.push(self.nodes as u64);
    }

    /// Number of nodes written.
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// Number of cuts written.
    pub fn cuts(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The streams.
    pub fn finish(self) -> CutStreams {
        CutStreams {
            big_h: self.big_h,
            coding: self.coding,
            value_coding: self.values,
            positions: self.positions,
            values: self.value_bytes,
            offsets: self.offsets,
        }
    }
}

/// Values of a packed node stream.
#[derive(Clone, Copy, Debug)]
pub enum ValuesRef<'a> {
    /// Little-endian f32, 4 bytes each.
    F32(&'a [u8]),
    /// 8-bit fixed point.
    U8(&'a [u8]),
    /// Bits, LSB first.
    Bit(&'a [u8]),
}

impl<'a> ValuesRef<'a> {
    /// A view of `bytes` with the given coding.
    pub fn new(coding: ValueCoding, bytes: &'a [u8]) -> Self {
        match coding {
            ValueCoding::F32 => ValuesRef::F32(bytes),
            ValueCoding::U8 => ValuesRef::U8(bytes),
            ValueCoding::Bit => ValuesRef::Bit(bytes),
        }
    }

    /// Value of global node j.
    #[inline(always)]
    pub fn get(&self, j: usize) -> f32 {
        match self {
            ValuesRef::F32(b) => {
                let s = &b[4 * j..4 * j + 4];
                f32::from_le_bytes([s[0], s[1], s[2], s[3]])
            }
            ValuesRef::U8(b) => U8_TABLE[b[j] as usize],
            ValuesRef::Bit(b) => ((b[j >> 3] >> (j & 7)) & 1) as f32,
        }
    }
}

/// q / 255 for every byte q, so that decoding is one load.
static U8_TABLE: [f32; 256] = {
    let mut t = [0.0f32; 256];
    let mut i = 0;
    while i < 256 {
        t[i] = i as f32 / 255.0;
        i += 1;
    }
    t
};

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
        if self.len == 1 {
            return self.big_h;
        }
        let j = self.first + i;
        ((self.heights[j >> 1] >> ((j & 1) << 2)) & 15) as u32
    }

    /// Value of node i.
    #[inline(always)]
    pub fn value(&self, i: usize) -> f32 {
        self.values.get(self.first + i)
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

    /// Decodes into an in-memory cut, checking validity.
    pub fn to_cut(&self, big_h: u32) -> Result<Cut, CoreError> {
        let idx: Vec<u32> = (0..self.len).map(|i| self.index(i)).collect();
        let val: Vec<f32> = (0..self.len).map(|i| self.value(i)).collect();
        Cut::from_indices(big_h, &idx, &val)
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
    /// Cut i is nodes [offsets[i], offsets[i + 1]).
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

#[cfg(test)]
mod tests {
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
}
