//! Node values of a packed stream (METHOD.md, "The compact cut"): [`ValueCoding`] says
//! how they are stored (f32, 8-bit fixed point q = round(255 v), or one bit, LSB first),
//! with the encoder [`ValueCoding::encode`] and the decoder [`ValuesRef`] side by side.

use crate::error::CoreError;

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

viscut_choice::choices! {
    ValueCoding, "value coding", CoreError, CoreError::InvalidParameter;
    F32 => "f32",
    U8 => "u8",
    Bit => "bit" | "1bit",
}

viscut_choice::codes! { ValueCoding: u8; F32 = 0, U8 = 1, Bit = 2 }

impl ValueCoding {
    /// Appends the value of global node `j` (nodes are appended in order) to `bytes`.
    #[inline]
    pub fn encode(self, bytes: &mut Vec<u8>, j: usize, v: f32) {
        match self {
            ValueCoding::F32 => bytes.extend_from_slice(&v.to_le_bytes()),
            ValueCoding::U8 => bytes.push((v.clamp(0.0, 1.0) * 255.0).round() as u8),
            ValueCoding::Bit => {
                if j.is_multiple_of(8) {
                    bytes.push(0);
                }
                if v >= 0.5 {
                    *bytes.last_mut().unwrap() |= 1 << (j % 8);
                }
            }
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

    /// Appends the values of global nodes [first, first + len) to `out`, decoded in one
    /// loop per coding.
    pub fn decode_range(&self, first: usize, len: usize, out: &mut Vec<f32>) {
        match self {
            ValuesRef::F32(b) => out.extend(
                b[4 * first..4 * (first + len)]
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
            ),
            ValuesRef::U8(b) => {
                out.extend(b[first..first + len].iter().map(|&q| U8_TABLE[q as usize]))
            }
            ValuesRef::Bit(b) => {
                out.extend((first..first + len).map(|j| ((b[j >> 3] >> (j & 7)) & 1) as f32))
            }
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
