//! The stages of a run: SVCs, VCF cuts and ground-field cuts (METHOD.md "Cuts"), each
//! one section of the data file, computed the same way.
//!
//! A [`Stage`] names its chunks ([`ChunkKind`]), its items (how many, how many per
//! chunk, how values are coded) and where its cuts come from ([`Source`]): traced by a
//! [`Tracer`], taken over from a donor file, or absent. [`ChunkStore::run`] computes a
//! traced stage chunk by chunk, items in parallel on per-thread workers, each chunk
//! written as soon as it is done and skipped when an earlier run left it whole;
//! [`ChunkStore::cuts`] reads the chunks back in order into the stage's section. Chunks
//! are deterministic and assembled in order, so the section does not depend on the
//! chunk size or on how often the run was interrupted.

use std::path::Path;
use std::time::Instant;

use indicatif::ProgressBar;
use rayon::prelude::*;
use viscut_core::cut::{Cut, CutCoding, CutStreamWriter, CutStreams, CutStreamsRef, ValueCoding};

use crate::PrecomputeError;
use crate::chunks::{ChunkKind, ChunkLayout, ChunkSpan, chunk_path, read_chunk, write_chunk};

/// How a stage traces cuts: a worker per thread, and the cut of one item with it.
pub(crate) trait Tracer: Sync {
    /// The per-thread workspace.
    type Worker;
    /// A fresh workspace.
    fn worker(&self) -> Self::Worker;
    /// The cut of item `item` (a vertex or a point).
    fn cut(&self, worker: &mut Self::Worker, item: usize) -> Cut;
    /// Rays traced and culled since the last call, and the counts reset.
    fn take_rays(&self) -> (u64, u64);
}

/// A stage's items: how many, how many per chunk, how their values are coded.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Items {
    /// Items (vertices or points).
    pub count: usize,
    /// Items per chunk.
    pub per_chunk: usize,
    /// The value coding of the stage's section.
    pub values: ValueCoding,
}

impl Items {
    /// The chunks: (index, first item, end item).
    fn chunks(&self) -> impl Iterator<Item = (usize, usize, usize)> + use<> {
        let (count, size) = (self.count, self.per_chunk);
        (0..count.div_ceil(size)).map(move |c| (c, c * size, ((c + 1) * size).min(count)))
    }
}

/// Where a stage's cuts come from.
pub(crate) enum Source<'a, T> {
    /// Traced, chunk by chunk.
    Traced(T),
    /// Taken over from a donor file, re-encoded.
    Donated(CutStreamsRef<'a>),
    /// The stage has no section (a ground field without a ground plane).
    Absent,
}

/// One stage of a run.
pub(crate) struct Stage<'a, T> {
    /// What its chunks hold.
    pub kind: ChunkKind,
    /// The progress bar's message while it runs.
    pub label: &'static str,
    /// Its items.
    pub items: Items,
    /// Where its cuts come from.
    pub source: Source<'a, T>,
}

/// What a stage did in this run.
#[derive(Clone, Debug, Default)]
pub(crate) struct StageTally {
    /// Rays traced.
    pub rays: u64,
    /// Rays culled.
    pub culled: u64,
    /// Seconds spent.
    pub seconds: f64,
    /// Chunks found from an earlier run.
    pub chunks_resumed: usize,
    /// Chunks computed.
    pub chunks_computed: usize,
}

/// A stage that has run: what it did, and the donated section if it took one over.
pub(crate) struct StageDone {
    /// What it did.
    pub tally: StageTally,
    donated: Option<CutStreams>,
}

/// What the stages of a run share: where the chunks go, whose they are, the progress
/// bar and the coding.
pub(crate) struct ChunkStore<'s> {
    /// The partial folder.
    pub partial: &'s Path,
    /// The source hash the chunks belong to.
    pub hash: &'s [u8; 32],
    /// The run's progress bar.
    pub bar: &'s ProgressBar,
    /// Height of the direction tree.
    pub big_h: u32,
    /// Position coding.
    pub coding: CutCoding,
}

impl ChunkStore<'_> {
    /// The chunk at `path` holding items [a, b) of `kind`, if it is whole and of this run.
    fn read(
        &self,
        path: &Path,
        kind: ChunkKind,
        (a, b): (usize, usize),
        values: ValueCoding,
    ) -> Option<CutStreams> {
        let span = ChunkSpan {
            kind,
            first: a as u64,
            count: b - a,
        };
        let layout = ChunkLayout {
            big_h: self.big_h,
            coding: self.coding,
            values,
        };
        read_chunk(path, self.hash, span, layout)
    }

    /// Runs a stage: traces its missing chunks, or re-encodes its donated cuts.
    pub fn run<T: Tracer>(&self, stage: &Stage<'_, T>) -> Result<StageDone, PrecomputeError> {
        self.bar.set_message(stage.label);
        let start = Instant::now();
        let mut tally = StageTally::default();
        let donated = match &stage.source {
            Source::Traced(tracer) => {
                self.compute(stage.kind, stage.items, tracer, &mut tally)?;
                (tally.rays, tally.culled) = tracer.take_rays();
                None
            }
            Source::Donated(streams) => {
                let s = streams.reencode(self.coding, stage.items.values)?;
                self.bar.inc(stage.items.count as u64);
                Some(s)
            }
            Source::Absent => None,
        };
        tally.seconds = start.elapsed().as_secs_f64();
        Ok(StageDone { tally, donated })
    }

    /// The section of a stage that has run: its chunks read back in order, or its
    /// donated cuts; `None` for an absent stage.
    pub fn cuts<T>(
        &self,
        stage: &Stage<'_, T>,
        done: StageDone,
    ) -> Result<Option<CutStreams>, PrecomputeError> {
        match (&stage.source, done.donated) {
            (_, Some(s)) => Ok(Some(s)),
            (Source::Traced(_), None) => self.assemble(stage.kind, stage.items).map(Some),
            _ => Ok(None),
        }
    }

    /// Computes the cuts of items [0, count) chunk by chunk, on per-thread workers of
    /// `tracer`, skipping the chunks an earlier run left whole.
    fn compute<T: Tracer>(
        &self,
        kind: ChunkKind,
        items: Items,
        tracer: &T,
        tally: &mut StageTally,
    ) -> Result<(), PrecomputeError> {
        for (c, a, b) in items.chunks() {
            let path = chunk_path(self.partial, kind, c);
            if self.read(&path, kind, (a, b), items.values).is_some() {
                tally.chunks_resumed += 1;
                self.bar.inc((b - a) as u64);
                continue;
            }
            let cuts: Vec<Cut> = (a..b)
                .into_par_iter()
                .map_init(
                    || tracer.worker(),
                    |w, i| {
                        let c = tracer.cut(w, i);
                        self.bar.inc(1);
                        c
                    },
                )
                .collect();
            let streams = CutStreams::pack(self.big_h, self.coding, items.values, &cuts);
            write_chunk(&path, self.hash, kind, a as u64, &streams)?;
            tally.chunks_computed += 1;
        }
        Ok(())
    }

    /// The chunks of a stage, read back in order into one set of cuts.
    fn assemble(&self, kind: ChunkKind, items: Items) -> Result<CutStreams, PrecomputeError> {
        let mut w = CutStreamWriter::new(self.big_h, self.coding, items.values);
        for (c, a, b) in items.chunks() {
            let path = chunk_path(self.partial, kind, c);
            let s = self
                .read(&path, kind, (a, b), items.values)
                .ok_or_else(|| {
                    PrecomputeError::Params(format!(
                        "chunk {c} of {kind:?} vanished or changed while the run was assembling it"
                    ))
                })?;
            let v = s.view();
            for i in 0..v.len() {
                w.push(&v.cut(i).to_cut(self.big_h)?);
            }
        }
        Ok(w.finish())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::atomic::{AtomicU64, Ordering};

    use viscut_core::select::{CutSelector, ErrorMeasure, SelectParams};

    use super::*;

    const BIG_H: u32 = 6;

    /// Cuts of a made-up binary function of the item: no rays, only counts.
    struct Stripes {
        rays: AtomicU64,
    }

    impl Stripes {
        fn function(item: usize) -> Vec<f32> {
            (0..1usize << BIG_H)
                .map(|s| f32::from((s / 4 + item).is_multiple_of(3)))
                .collect()
        }
    }

    impl Tracer for Stripes {
        type Worker = CutSelector;
        fn worker(&self) -> CutSelector {
            CutSelector::new(BIG_H)
        }
        fn cut(&self, worker: &mut CutSelector, item: usize) -> Cut {
            let params = SelectParams {
                max_error: 0.0,
                max_solid_angle: f32::INFINITY,
                measure: ErrorMeasure::MeanAbsolute,
            };
            let mut c = Cut::default();
            worker.select_into(&Self::function(item), &params, &mut c);
            self.rays.fetch_add(1 << BIG_H, Ordering::Relaxed);
            c
        }
        fn take_rays(&self) -> (u64, u64) {
            (self.rays.swap(0, Ordering::Relaxed), 0)
        }
    }

    fn stage(count: usize, per_chunk: usize) -> Stage<'static, Stripes> {
        Stage {
            kind: ChunkKind::Vcf,
            label: "test",
            items: Items {
                count,
                per_chunk,
                values: ValueCoding::Bit,
            },
            source: Source::Traced(Stripes {
                rays: AtomicU64::new(0),
            }),
        }
    }

    /// Every cut packed at once, as an uninterrupted run without chunks would.
    fn whole(count: usize) -> CutStreams {
        let t = Stripes {
            rays: AtomicU64::new(0),
        };
        let mut w = t.worker();
        let cuts: Vec<Cut> = (0..count).map(|i| t.cut(&mut w, i)).collect();
        CutStreams::pack(BIG_H, CutCoding::Height, ValueCoding::Bit, &cuts)
    }

    fn store<'s>(dir: &'s Path, bar: &'s ProgressBar) -> ChunkStore<'s> {
        ChunkStore {
            partial: dir,
            hash: &[3; 32],
            bar,
            big_h: BIG_H,
            coding: CutCoding::Height,
        }
    }

    #[test]
    fn items_split_into_chunks_with_a_short_last_one() {
        let items = stage(10, 4).items;
        assert_eq!(
            items.chunks().collect::<Vec<_>>(),
            [(0, 0, 4), (1, 4, 8), (2, 8, 10)]
        );
        assert_eq!(stage(0, 4).items.chunks().count(), 0);
    }

    #[test]
    fn a_resumed_stage_computes_only_the_chunks_it_misses() {
        let dir = tempfile::tempdir().unwrap();
        let bar = ProgressBar::hidden();
        let store = store(dir.path(), &bar);
        let s = stage(10, 4);
        let first = store.run(&s).unwrap();
        assert_eq!(first.tally.chunks_computed, 3);
        assert_eq!(first.tally.chunks_resumed, 0);
        assert_eq!(first.tally.rays, 10 << BIG_H);
        assert_eq!(bar.position(), 10);
        assert_eq!(store.cuts(&s, first).unwrap(), Some(whole(10)));
        // Everything is there: nothing is traced again.
        let again = store.run(&s).unwrap();
        assert_eq!(
            (again.tally.chunks_computed, again.tally.chunks_resumed),
            (0, 3)
        );
        assert_eq!(again.tally.rays, 0);
        // A damaged chunk is computed again, alone.
        let path = chunk_path(dir.path(), ChunkKind::Vcf, 1);
        let mut bytes = std::fs::read(&path).unwrap();
        bytes[90] ^= 1;
        std::fs::write(&path, bytes).unwrap();
        let repaired = store.run(&s).unwrap();
        assert_eq!(
            (
                repaired.tally.chunks_computed,
                repaired.tally.chunks_resumed
            ),
            (1, 2)
        );
        assert_eq!(repaired.tally.rays, 4 << BIG_H);
        assert_eq!(store.cuts(&s, repaired).unwrap(), Some(whole(10)));
    }

    #[test]
    fn the_section_does_not_depend_on_the_chunk_size() {
        for per_chunk in [1, 3, 7, 100] {
            let dir = tempfile::tempdir().unwrap();
            let bar = ProgressBar::hidden();
            let store = store(dir.path(), &bar);
            let s = stage(7, per_chunk);
            let done = store.run(&s).unwrap();
            assert_eq!(done.tally.chunks_computed, 7usize.div_ceil(per_chunk));
            assert_eq!(store.cuts(&s, done).unwrap(), Some(whole(7)));
        }
    }

    #[test]
    fn a_chunk_that_vanishes_before_assembly_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let bar = ProgressBar::hidden();
        let store = store(dir.path(), &bar);
        let s = stage(10, 4);
        let done = store.run(&s).unwrap();
        std::fs::remove_file(chunk_path(dir.path(), ChunkKind::Vcf, 2)).unwrap();
        let e = store.cuts(&s, done).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid precomputation parameters: chunk 2 of Vcf vanished or changed while the run was assembling it"
        );
    }

    #[test]
    fn donated_cuts_are_re_encoded_and_absent_stages_have_no_section() {
        let dir = tempfile::tempdir().unwrap();
        let bar = ProgressBar::hidden();
        let store = store(dir.path(), &bar);
        let donor = CutStreams::pack(
            BIG_H,
            CutCoding::Index,
            ValueCoding::F32,
            &(0..5)
                .map(|i| {
                    let t = Stripes {
                        rays: AtomicU64::new(0),
                    };
                    t.cut(&mut t.worker(), i)
                })
                .collect::<Vec<_>>(),
        );
        let s: Stage<'_, Stripes> = Stage {
            kind: ChunkKind::Vcf,
            label: "donated",
            items: stage(5, 2).items,
            source: Source::Donated(donor.view()),
        };
        let done = store.run(&s).unwrap();
        assert_eq!(done.tally.chunks_computed + done.tally.rays as usize, 0);
        assert_eq!(bar.position(), 5);
        assert_eq!(store.cuts(&s, done).unwrap(), Some(whole(5)));
        assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
        let absent: Stage<'_, Stripes> = Stage {
            source: Source::Absent,
            ..stage(0, 1)
        };
        let done = store.run(&absent).unwrap();
        assert_eq!(store.cuts(&absent, done).unwrap(), None);
    }
}
