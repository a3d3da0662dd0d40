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
//! - **index-coded** ([`IndexCutRef`], the baseline of \[1\] and \[2\]): the node's
//!   level-order index (16 bits while 2N − 1 ≤ 65,536) plus its value.
//!
//! The conversion is lossless both ways: index(h, C) = 2^(H−h) − 1 + C/2^h, and back
//! through [`crate::tree::index_height`] / [`crate::tree::index_first_leaf`].
//!
//! | module | what |
//! |---|---|
//! | `owned` | [`Cut`], a cut in memory, and the tiling check [`validate_heights`] |
//! | `height` | the height code ([`HeightCodec`]) and height-coded cuts in a stream |
//! | `index` | the index code ([`IndexCodec`], [`index_width`]) and index-coded cuts |
//! | `value` | node values: [`ValueCoding`] and its decoder [`ValuesRef`] |
//! | `section` | [`CutCoding`] and the byte accounting of a section ([`section_bytes`]) |
//! | `streams` | packed node streams: writer, owned and borrowed streams |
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

pub mod height;
pub mod index;
pub mod lookup;
pub mod owned;
pub mod section;
pub mod streams;
pub mod value;

pub use height::{HeightCodec, HeightCutRef};
pub use index::{IndexCodec, IndexCutRef, IndicesRef, index_width};
pub use lookup::LeafLookup;
pub use owned::{Cut, validate_heights};
pub use section::{CutCoding, section_bytes};
pub use streams::{AnyCutRef, CutStreamWriter, CutStreams, CutStreamsRef, OffsetsRef};
pub use value::{ValueCoding, ValuesRef};

#[cfg(test)]
mod tests;
