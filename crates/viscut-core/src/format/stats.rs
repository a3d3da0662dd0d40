//! Size figures of a data file (for `viscut info` and the benchmarks): per set of cuts,
//! the cut-size distribution and the bytes it takes height-coded, index-coded and in
//! the baseline's coding (METHOD.md, "The compact cut").

use super::DataFile;
use crate::cut::{CutCoding, CutStreamsRef, ValueCoding, section_bytes};

/// Cut-size statistics and byte counts of one set of cuts.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SectionStats {
    /// Number of cuts.
    pub cuts: usize,
    /// Nodes in all.
    pub nodes: usize,
    /// Smallest cut.
    pub min: u32,
    /// Median cut.
    pub median: u32,
    /// Mean nodes per cut.
    pub mean: f64,
    /// 95th percentile.
    pub p95: u32,
    /// Largest cut.
    pub max: u32,
    /// Histogram over power-of-two buckets: `histogram[b]` counts cuts of 2^b ..
    /// 2^(b+1) − 1 nodes.
    pub histogram: Vec<usize>,
    /// Histogram over 10 equal buckets from `min` to `max`: bucket b counts cuts of
    /// `min + b·w` .. `min + (b+1)·w − 1` nodes, w = [`SectionStats::linear_width`].
    pub linear_histogram: Vec<usize>,
    /// Bytes height-coded with the stored value coding.
    pub height_bytes: usize,
    /// Bytes index-coded with the stored value coding.
    pub index_bytes: usize,
    /// Bytes index-coded with f32 values: the baseline of \[2\] + \[6\].
    pub baseline_bytes: usize,
}

impl SectionStats {
    fn bucket_width(min: u32, max: u32) -> u32 {
        (max - min) / 10 + 1
    }

    /// Width in nodes of the buckets of [`SectionStats::linear_histogram`].
    pub fn linear_width(&self) -> u32 {
        Self::bucket_width(self.min, self.max)
    }

    fn new(
        sorted: &[u32],
        bytes: impl Fn(CutCoding, ValueCoding) -> usize,
        values: ValueCoding,
    ) -> Self {
        let cuts = sorted.len();
        let pick = |q: f64| {
            sorted
                .get(((cuts as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(0)
        };
        let nodes: usize = sorted.iter().map(|&s| s as usize).sum();
        let mut histogram = vec![0usize; 18];
        for &s in sorted {
            histogram[(31 - s.max(1).leading_zeros()) as usize] += 1;
        }
        while histogram.len() > 1 && *histogram.last().unwrap() == 0 {
            histogram.pop();
        }
        let (lo, hi) = (
            sorted.first().copied().unwrap_or(0),
            sorted.last().copied().unwrap_or(0),
        );
        let width = Self::bucket_width(lo, hi);
        let mut linear_histogram = vec![0usize; 10];
        for &s in sorted {
            linear_histogram[((s - lo) / width) as usize] += 1;
        }
        Self {
            linear_histogram,
            cuts,
            nodes,
            min: lo,
            median: pick(0.5),
            mean: if cuts > 0 {
                nodes as f64 / cuts as f64
            } else {
                0.0
            },
            p95: pick(0.95),
            max: hi,
            histogram,
            height_bytes: bytes(CutCoding::Height, values),
            index_bytes: bytes(CutCoding::Index, values),
            baseline_bytes: bytes(CutCoding::Index, ValueCoding::F32),
        }
    }
}

/// Size figures of a data file.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DataStats {
    /// The SVCs.
    pub svc: SectionStats,
    /// The VCF cuts, if any.
    pub vcf: Option<SectionStats>,
    /// The ground-field cuts, if any.
    pub ground: Option<SectionStats>,
}

impl DataStats {
    fn sets(&self) -> impl Iterator<Item = &SectionStats> {
        std::iter::once(&self.svc)
            .chain(self.vcf.as_ref())
            .chain(self.ground.as_ref())
    }

    /// Bytes of all cuts height-coded.
    pub fn height_bytes(&self) -> usize {
        self.sets().map(|s| s.height_bytes).sum()
    }

    /// Bytes of all cuts in the baseline's coding (index-coded, f32 values).
    pub fn baseline_bytes(&self) -> usize {
        self.sets().map(|s| s.baseline_bytes).sum()
    }
}

impl DataFile {
    /// Size figures of every set of cuts in both codings.
    pub fn stats(&self) -> DataStats {
        let big_h = self.big_h();
        let sec = |s: CutStreamsRef<'_>, values: ValueCoding| {
            let mut sizes: Vec<u32> = (0..s.len()).map(|i| s.cut_len(i) as u32).collect();
            sizes.sort_unstable();
            let nodes = s.nodes();
            SectionStats::new(
                &sizes,
                |c, v| section_bytes(c, v, big_h, s.len(), nodes),
                values,
            )
        };
        let params = self.params();
        DataStats {
            svc: sec(self.svc_streams(), params.svc_values),
            vcf: self.vcf_streams().map(|v| sec(v, params.vcf_values)),
            ground: self.ground_streams().map(|g| sec(g, params.vcf_values)),
        }
    }
}
