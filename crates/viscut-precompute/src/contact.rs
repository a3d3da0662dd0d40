//! The ground field's refinement near contact (viscut_core::field, "Refinement near
//! contact"; docs/DESIGN.md, "Ground fields near contact"), level by level.
//!
//! Level 0 is the base ring grid, traced by the ground stage. At each level a frontier
//! cell scores how much splitting it may change ([`score`]), and is split when:
//!
//! - its centre lies within `contact` · r (plus half the cell) of the object's surface,
//!   where visibility from the plane changes fastest;
//! - it is larger than `contact_cell` · r and than [`ANGULAR_STEP`] times its distance
//!   to the surface;
//! - interpolation fails there: for a base cell its 4 corner cuts differ ([`spread`]),
//!   for a cell split from a parent the parent's centre was off the parent's bilinear
//!   interpolant ([`nonlinearity`]), by more than `contact_spread`;
//! - it fits the budget of `contact_budget` points per base point, the highest scores
//!   first.
//!
//! The points a level adds are traced as one stage of their own
//! (`ChunkKind::Contact(level)`), so a resumed run recomputes the decisions from the
//! same cuts, finds the same points and takes its chunks over.

use std::collections::HashMap;
use std::ops::Range;

use glam::Vec3;
use indicatif::ProgressBar;
use rayon::prelude::*;
use viscut_core::cut::{Cut, CutStreamWriter, CutStreams, CutStreamsRef};
use viscut_core::field::refine::{LEVELS, nonlinearity, spread, upper_weights};
use viscut_core::field::{GroundField, RefineLeaf, Refinement, RefinementBuilder};
use viscut_mesh::distance::PlaneNeighbourhood;

use crate::PrecomputeError;

/// Points per chunk of a refinement level.
pub(crate) const CHUNK_POINTS: usize = 2048;

/// The angle (radians) by which a cell's corners may see the surface's outline apart:
/// a cell at distance d from the surface is split only while it is larger than this
/// times d (a point that moves by δ at distance d sees the outline move by δ/d).
const ANGULAR_STEP: f32 = 0.1;

/// The fixed rules of the refinement, in the data's identity: a change to them is new
/// data.
pub(crate) const RULE: &[u8] =
    b"refinement: spread then parent nonlinearity; angular step 0.1; over budget, highest first";

/// What the refinement is made from.
pub(crate) struct ContactInputs<'a> {
    /// The base ground field.
    pub field: &'a GroundField,
    /// The base points' cuts.
    pub base: CutStreams,
    /// The surface near the plane.
    pub near: PlaneNeighbourhood,
    /// The direction tree's leaf directions, for the spread's weights.
    pub directions: &'a [Vec3],
    /// Height of the direction tree.
    pub big_h: u32,
}

/// The refined ground field's cuts (base points, then the refinement's) and the
/// refinement. `trace(level, field, points)` traces the cuts of `points` of `field`
/// (the points level `level` added), as a stage of its own.
pub(crate) fn refine(
    inputs: ContactInputs<'_>,
    bar: &ProgressBar,
    mut trace: impl FnMut(u8, &GroundField, Range<usize>) -> Result<CutStreams, PrecomputeError>,
) -> Result<(CutStreams, Refinement), PrecomputeError> {
    let gp = *inputs.field.params();
    let r = inputs.field.radius();
    let (zone, smallest) = (gp.contact * r, gp.contact_cell * r);
    let prefix = upper_weights(inputs.directions.iter().copied());
    let mut cuts = Decoded::new(inputs.base.view(), inputs.big_h);
    // A cell is worth splitting while it is larger than the smallest cell and than
    // ANGULAR_STEP times its distance to the surface (its corners then see the
    // surface's outline more than that many radians apart), within the zone.
    let near = |leaf: &RefineLeaf| {
        let size = leaf.size();
        size > smallest
            && inputs.near.distance(leaf.centre()).is_some_and(|d| {
                let gap = (d - 0.5 * size).max(0.0);
                d < zone + 0.5 * size && size > ANGULAR_STEP * gap
            })
    };
    let mut builder = RefinementBuilder::new(inputs.field);
    builder.seed(near);
    let mut levels: Vec<CutStreams> = Vec::new();
    for level in 1..=LEVELS {
        bar.set_message("contact");
        let budget = ((f64::from(gp.contact_budget) * inputs.base.len() as f64) as usize)
            .saturating_sub(builder.refinement().point_count());
        let frontier = builder.frontier().to_vec();
        cuts.load(frontier.iter().flat_map(|l| {
            let p = l.parent.unwrap_or([l.corners[0]; 5]);
            l.corners.into_iter().chain(p)
        }))?;
        let scores: Vec<f64> = frontier
            .par_iter()
            .map(|l| score(l, &cuts, &prefix, &near))
            .collect();
        let split = within_budget(&scores, f64::from(gp.contact_spread), budget);
        let added = builder.split(&split);
        if added.is_empty() {
            break;
        }
        bar.inc_length(added.len() as u64);
        let field = inputs
            .field
            .clone()
            .with_refinement(builder.refinement().clone());
        let traced = trace(level as u8, &field, added.clone())?;
        cuts.extend(added.start, traced.view())?;
        levels.push(traced);
    }
    let refinement = builder.finish();
    let mut all = CutStreamWriter::new(inputs.big_h, inputs.base.coding, inputs.base.value_coding);
    for s in std::iter::once(&inputs.base).chain(&levels) {
        let v = s.view();
        for i in 0..v.len() {
            all.push(&v.cut(i).to_cut(inputs.big_h)?);
        }
    }
    Ok((all.finish(), refinement))
}

/// How much splitting leaf `l` may change: 0 when it is not near the surface, else, for
/// a base cell, how far its corner cuts spread and, for a cell split from a parent, how
/// far the parent's centre was from the parent's bilinear interpolant. Cells whose
/// corners see little of the sky are split as any other (until BENCHMARKS §29 those
/// under 2% were left alone): a low sun reaches under a rim or an overhang through
/// that little, and is then most of the light.
fn score(
    l: &RefineLeaf,
    cuts: &Decoded<'_>,
    prefix: &[f64],
    near: &impl Fn(&RefineLeaf) -> bool,
) -> f64 {
    if !near(l) {
        return 0.0;
    }
    match l.parent {
        None => spread(&l.corners.map(|i| cuts.get(i)), prefix),
        Some([a, b, c, d, m]) => {
            nonlinearity([a, b, c, d].map(|i| cuts.get(i)), cuts.get(m), prefix)
        }
    }
}

/// The leaves to split: those scoring over `threshold`, the highest first while each
/// split's 5 new points fit in `budget` (ties broken by position, so the choice is
/// deterministic).
fn within_budget(scores: &[f64], threshold: f64, budget: usize) -> Vec<bool> {
    let mut order: Vec<usize> = (0..scores.len())
        .filter(|&i| scores[i] > threshold)
        .collect();
    let room = budget / 5;
    if order.len() > room {
        order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]).then(a.cmp(&b)));
        order.truncate(room);
    }
    let mut split = vec![false; scores.len()];
    for i in order {
        split[i] = true;
    }
    split
}

/// The cuts the decisions read, decoded once: base points on demand, each level's
/// points as they are traced.
struct Decoded<'a> {
    base: CutStreamsRef<'a>,
    big_h: u32,
    cuts: HashMap<u32, Cut>,
}

impl<'a> Decoded<'a> {
    fn new(base: CutStreamsRef<'a>, big_h: u32) -> Self {
        Self {
            base,
            big_h,
            cuts: HashMap::new(),
        }
    }

    /// Keeps the cuts of `points` alone, decoding the base points among them not
    /// decoded yet.
    fn load(&mut self, points: impl Iterator<Item = u32>) -> Result<(), PrecomputeError> {
        let mut needed: Vec<u32> = points.collect();
        needed.sort_unstable();
        needed.dedup();
        self.cuts.retain(|p, _| needed.binary_search(p).is_ok());
        let missing: Vec<u32> = needed
            .into_iter()
            .filter(|&p| (p as usize) < self.base.len() && !self.cuts.contains_key(&p))
            .collect();
        let decoded: Vec<(u32, Cut)> = missing
            .par_iter()
            .map(|&p| Ok((p, self.base.cut(p as usize).to_cut(self.big_h)?)))
            .collect::<Result<_, viscut_core::error::CoreError>>()?;
        self.cuts.extend(decoded);
        Ok(())
    }

    /// Adds the cuts of points `first..` from `s`.
    fn extend(&mut self, first: usize, s: CutStreamsRef<'_>) -> Result<(), PrecomputeError> {
        for i in 0..s.len() {
            self.cuts
                .insert((first + i) as u32, s.cut(i).to_cut(self.big_h)?);
        }
        Ok(())
    }

    fn get(&self, p: u32) -> &Cut {
        &self.cuts[&p]
    }
}
