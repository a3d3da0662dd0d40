//! Block errors of an image against a reference (issue 13, "Crisp shadow edges"): the
//! image is cut into b × b-pixel blocks (b = 8 by default), and every block whose pixels
//! all lie in a mask (for example, pixels that show only the ground) gets its relative
//! RMS error
//!
//! ```text
//!     e_B = sqrt( Σ_{p ∈ B} ‖a_p − r_p‖² / Σ_{p ∈ B} ‖r_p‖² ),
//! ```
//!
//! the measure the rest of viscut reports, taken block by block so that a blurred
//! shadow outline is not averaged away by the large even areas around it. A block lies
//! *at a shadow outline* when the reference over it spans more than
//! [`OUTLINE_CONTRAST`] in some colour channel (its brightest pixel over its darkest):
//! a cast shadow's edge under a sun crosses it, while sky light and shading vary far
//! less within 8 pixels. Channels apart, because a low sun and the sky that fills its
//! shadow differ in colour (under a sunrise the red channel halves across an outline
//! where the luminance does not). Percentiles are nearest-rank.

use crate::raster::HdrImage;

/// A block is at a shadow outline when its reference's brightest pixel is more than
/// this many times its darkest, in some colour channel.
pub const OUTLINE_CONTRAST: f32 = 2.0;

/// One block's error.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BlockError {
    /// Its left column, in pixels.
    pub x: u32,
    /// Its top row, in pixels.
    pub y: u32,
    /// Relative RMS error over its pixels.
    pub error: f32,
    /// Whether a shadow outline crosses it (see [`OUTLINE_CONTRAST`]).
    pub outline: bool,
}

/// Percentiles of a set of block errors.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct BlockStats {
    /// How many blocks.
    pub blocks: usize,
    /// The median error.
    pub median: f32,
    /// The 90th percentile.
    pub p90: f32,
    /// The 99th percentile.
    pub p99: f32,
    /// The largest.
    pub max: f32,
}

impl BlockStats {
    /// The percentiles of `errors` (all zero when there are none).
    pub fn of(errors: impl IntoIterator<Item = f32>) -> Self {
        let mut e: Vec<f32> = errors.into_iter().collect();
        e.sort_by(f32::total_cmp);
        BlockStats {
            blocks: e.len(),
            median: percentile(&e, 0.5),
            p90: percentile(&e, 0.9),
            p99: percentile(&e, 0.99),
            max: e.last().copied().unwrap_or(0.0),
        }
    }
}

/// The nearest-rank `p` quantile of sorted values: the smallest value with at least a
/// fraction `p` of them at or below it (0 for none).
pub fn percentile(sorted: &[f32], p: f64) -> f32 {
    if sorted.is_empty() {
        return 0.0;
    }
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The block errors of a comparison: every block, and the percentiles of all and of
/// those at shadow outlines.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct BlockReport {
    /// The block's side, pixels.
    pub size: u32,
    /// Every block in the mask.
    pub all: BlockStats,
    /// The blocks at shadow outlines.
    pub outline: BlockStats,
    /// Each block.
    pub blocks: Vec<BlockError>,
}

/// Why two images cannot be compared block by block.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BlockIssue {
    /// The images differ in size.
    #[error("the images are {0}×{1} and {2}×{3}")]
    Sizes(u32, u32, u32, u32),
    /// The mask has another number of pixels.
    #[error("the mask has {mask} pixels, the images {pixels}")]
    Mask {
        /// Pixels in the mask.
        mask: usize,
        /// Pixels in the images.
        pixels: usize,
    },
    /// A block side of zero.
    #[error("the block size must be at least 1")]
    ZeroSize,
}

/// The errors of `a` against the reference `r` over the `size` × `size` blocks whose
/// pixels all lie in `mask` (one entry per pixel, row-major); blocks cut by the image's
/// right or bottom edge are left out, as are blocks whose reference is all black.
pub fn block_errors(
    a: &HdrImage,
    r: &HdrImage,
    mask: &[bool],
    size: u32,
) -> Result<BlockReport, BlockIssue> {
    if (a.width, a.height) != (r.width, r.height) {
        return Err(BlockIssue::Sizes(a.width, a.height, r.width, r.height));
    }
    if mask.len() != r.pixels.len() {
        return Err(BlockIssue::Mask {
            mask: mask.len(),
            pixels: r.pixels.len(),
        });
    }
    if size == 0 {
        return Err(BlockIssue::ZeroSize);
    }
    let (w, h) = (r.width, r.height);
    let mut blocks = Vec::new();
    for by in 0..h / size {
        for bx in 0..w / size {
            if let Some(b) = block(a, r, mask, (bx * size, by * size), size) {
                blocks.push(b);
            }
        }
    }
    Ok(BlockReport {
        size,
        all: BlockStats::of(blocks.iter().map(|b| b.error)),
        outline: BlockStats::of(blocks.iter().filter(|b| b.outline).map(|b| b.error)),
        blocks,
    })
}

/// The block at `(x0, y0)`, if it lies wholly in the mask and its reference is not all
/// black.
fn block(
    a: &HdrImage,
    r: &HdrImage,
    mask: &[bool],
    (x0, y0): (u32, u32),
    size: u32,
) -> Option<BlockError> {
    let (mut diff, mut norm) = (0.0f64, 0.0f64);
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [0.0f32; 3]);
    for y in y0..y0 + size {
        for x in x0..x0 + size {
            let i = (y * r.width + x) as usize;
            if !mask[i] {
                return None;
            }
            let (p, q) = (a.pixels[i], r.pixels[i]);
            for k in 0..3 {
                diff += ((p[k] - q[k]) as f64).powi(2);
                norm += (q[k] as f64).powi(2);
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
    }
    (norm > 0.0).then(|| BlockError {
        x: x0,
        y: y0,
        error: (diff / norm).sqrt() as f32,
        outline: (0..3).any(|k| hi[k] > OUTLINE_CONTRAST * lo[k]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> HdrImage {
        let mut im = HdrImage::new(w, h);
        for (i, p) in im.pixels.iter_mut().enumerate() {
            *p = [f(i as u32 % w, i as u32 / w); 3];
        }
        im
    }

    #[test]
    fn a_blurred_edge_shows_in_the_outline_blocks_only() {
        // The reference: lit (1) left of column 12, shadow (0.1) right of it. The
        // result blurs the edge over columns 8..16.
        let r = image(32, 16, |x, _| if x < 12 { 1.0 } else { 0.1 });
        let a = image(32, 16, |x, _| match x {
            0..8 => 1.0,
            8..16 => 1.0 - 0.9 * (x - 7) as f32 / 9.0,
            _ => 0.1,
        });
        let rep = block_errors(&a, &r, &vec![true; 32 * 16], 8).unwrap();
        assert_eq!(rep.all.blocks, 8);
        assert_eq!(rep.outline.blocks, 2, "{:?}", rep.blocks);
        for b in &rep.blocks {
            assert_eq!(b.outline, b.x == 8, "{b:?}");
            assert_eq!(b.error > 0.0, b.x == 8, "{b:?}");
        }
        // The block's error by hand: Σ (a − r)² / Σ r² over its 8 columns.
        let (mut d, mut n) = (0.0f64, 0.0f64);
        for x in 8..16u32 {
            let rv = if x < 12 { 1.0 } else { 0.1 };
            let av = 1.0 - 0.9 * (x - 7) as f64 / 9.0;
            d += (av - rv) * (av - rv);
            n += rv * rv;
        }
        let want = (d / n).sqrt() as f32;
        assert!(
            (rep.outline.p99 - want).abs() < 1e-6,
            "{} {want}",
            rep.outline.p99
        );
        assert_eq!(rep.all.median, 0.0);
    }

    #[test]
    fn an_outline_in_one_channel_counts() {
        // A reddish sun's shadow filled by bluish sky: red halves, blue doubles, the
        // luminance barely moves.
        let mut r = HdrImage::new(8, 8);
        for (i, p) in r.pixels.iter_mut().enumerate() {
            *p = if i % 8 < 4 {
                [0.4, 0.2, 0.1]
            } else {
                [0.15, 0.22, 0.25]
            };
        }
        let rep = block_errors(&r, &r, &[true; 64], 8).unwrap();
        assert_eq!(rep.outline.blocks, 1);
        let flat = image(8, 8, |x, _| 1.0 + 0.1 * x as f32);
        assert_eq!(
            block_errors(&flat, &flat, &[true; 64], 8)
                .unwrap()
                .outline
                .blocks,
            0
        );
    }

    #[test]
    fn the_mask_keeps_whole_blocks_only() {
        let r = image(16, 8, |_, _| 1.0);
        let a = image(16, 8, |x, _| if x < 8 { 1.1 } else { 1.0 });
        let mut mask = vec![true; 16 * 8];
        mask[3] = false; // one pixel of the left block
        let rep = block_errors(&a, &r, &mask, 8).unwrap();
        assert_eq!(rep.all.blocks, 1);
        assert_eq!(rep.blocks[0].x, 8);
        assert!(matches!(
            block_errors(&a, &r, &mask[1..], 8),
            Err(BlockIssue::Mask { .. })
        ));
        assert!(block_errors(&a, &image(8, 8, |_, _| 1.0), &mask, 8).is_err());
    }

    #[test]
    fn percentiles_are_nearest_rank() {
        let v: Vec<f32> = (1..=100).map(|k| k as f32).collect();
        assert_eq!(percentile(&v, 0.99), 99.0);
        assert_eq!(percentile(&v, 0.5), 50.0);
        assert_eq!(percentile(&v[..3], 0.99), 3.0);
        assert_eq!(percentile(&[], 0.5), 0.0);
        let s = BlockStats::of([3.0, 1.0, 2.0]);
        assert_eq!((s.blocks, s.median, s.max), (3, 2.0, 3.0));
    }
}
