//! The merged-cut cache (`../shared/design/METHOD.md`, "Rendering"): for every vertex of
//! every object, its merged cut (step 2) and whether that cut is stale, its colour (step 3)
//! and whether that colour needs shading again.
//!
//! METHOD.md: "Merged cuts are kept once an object has moved: BRDF, view and lighting edits
//! redo only step 3." The invalidation rules follow from what each edit can change:
//!
//! - **A move** of object j changes j's own vertices (their positions in every other
//!   field) and the cuts of the vertices of other objects that j's field reaches: those
//!   inside the field's range (its outermost sphere) before or after the move. Outside
//!   both, j's field contributed nothing and still contributes nothing. A ground has no
//!   range: its occlusion cut reaches every vertex, so moving it makes every other
//!   object's vertices stale.
//! - **A BRDF edit** on object i changes only the shading of i's vertices, never a cut.
//! - **A lighting edit** (map, rotation, intensity), a change of node directions or of
//!   the view re-shades every vertex from the cached cuts.
//! - **A change of the merge itself** (points inside an object skipped or not) makes
//!   every cut stale.
//!
//! A vertex merged again needs shading again.

use glam::{Quat, Vec3};
use rayon::prelude::*;
use viscut_core::cut::CutStreams;
use viscut_core::merge::MergedCut;

use super::fidelity::Fidelity;
use super::object::{Object, ObjectKind, Pose};

/// The per-vertex merged cuts and colours of an engine, with their validity.
pub(crate) struct MergedCutCache {
    /// Merged cut per object and vertex.
    merged: Vec<Vec<MergedCut>>,
    /// The frame each merged cut is in (`super::frame`).
    frames: Vec<Vec<Quat>>,
    /// Whether the merged cut must be merged again.
    stale: Vec<Vec<bool>>,
    /// Whether the merged cut is a preview's (`super::merge::Fidelity`).
    approximate: Vec<Vec<bool>>,
    /// Colour per object and vertex.
    colors: Vec<Vec<Vec3>>,
    /// Whether the colour must be shaded again.
    needs_shade: Vec<Vec<bool>>,
    /// Whether every colour must be shaded again (lighting or view changed).
    shade_all: bool,
    /// The eye the colours were shaded for.
    view: Option<Vec3>,
}

/// One object's part of the cache, as shading reads and writes it.
pub(super) struct ShadeSlot<'a> {
    /// The merged cuts.
    pub merged: &'a [MergedCut],
    /// Their frames.
    pub frames: &'a [Quat],
    /// Whether each cut is a drag's preview (`Fidelity::Preview`).
    pub approximate: &'a [bool],
    /// Whether each vertex needs shading (cleared as it is shaded).
    pub needs: &'a mut [bool],
    /// The colours.
    pub colors: &'a mut [Vec3],
}

/// A vertex taken out of the cache to be merged again.
pub(super) struct MergeWork {
    /// Its object.
    pub object: usize,
    /// Its index in the object's mesh.
    pub vertex: usize,
    /// Its cut: the old one, whose buffers the merge reuses, then the new one.
    pub merged: MergedCut,
    /// Its partial product while another object is dragged (`super::partial`), and
    /// the frame it is in.
    pub partial: Option<(CutStreams, Quat)>,
    /// The frame the new cut is in.
    pub frame: Quat,
}

impl MergedCutCache {
    /// An empty cache for `objects`: every cut stale, every colour to shade.
    pub(super) fn new(objects: &[Object]) -> Self {
        let counts: Vec<usize> = objects.iter().map(|o| o.mesh.positions.len()).collect();
        Self {
            merged: counts
                .iter()
                .map(|&n| vec![MergedCut::default(); n])
                .collect(),
            frames: counts.iter().map(|&n| vec![Quat::IDENTITY; n]).collect(),
            stale: counts.iter().map(|&n| vec![true; n]).collect(),
            approximate: counts.iter().map(|&n| vec![false; n]).collect(),
            colors: counts.iter().map(|&n| vec![Vec3::ZERO; n]).collect(),
            needs_shade: counts.iter().map(|&n| vec![true; n]).collect(),
            shade_all: true,
            view: None,
        }
    }

    /// The cached merged cut of vertex v of object i.
    pub(super) fn merged_cut(&self, i: usize, v: usize) -> &MergedCut {
        &self.merged[i][v]
    }

    /// Vertex colours of object i.
    pub(super) fn colors(&self, i: usize) -> &[Vec3] {
        &self.colors[i]
    }

    /// Vertex colours of every object, one list per object.
    pub(super) fn all_colors(&self) -> &[Vec<Vec3>] {
        &self.colors
    }

    /// Mean nodes per cached merged cut.
    pub(super) fn mean_cut_size(&self) -> f64 {
        let (n, c) = self
            .merged
            .iter()
            .flatten()
            .fold((0usize, 0usize), |(n, c), m| (n + m.len(), c + 1));
        if c == 0 { 0.0 } else { n as f64 / c as f64 }
    }

    /// Whether any merged cut is stale.
    pub(super) fn has_stale(&self) -> bool {
        self.stale.iter().flatten().any(|s| *s)
    }

    /// Marks every merged cut stale (the merge itself changed).
    pub(super) fn invalidate_all(&mut self) {
        for s in self.stale.iter_mut().flatten() {
            *s = true;
        }
    }

    /// Marks stale what moving object i from `old` to where `objects[i]` is now changes
    /// (`super::moves`): those of i's own vertices, and of the vertices of other objects
    /// within i's field's range before or after the move (every other vertex, if i is a
    /// ground), for which `changes(j, v)` says the merge's inputs differ. Every vertex of
    /// i is shaded again: it moved.
    pub(super) fn invalidate_move(
        &mut self,
        objects: &[Object],
        moved: (usize, Pose),
        changes: impl Fn(usize, usize) -> bool + Sync,
    ) {
        let (i, old) = moved;
        let now = objects[i].pose();
        self.stale[i]
            .par_iter_mut()
            .enumerate()
            .for_each(|(v, s)| *s = *s || changes(i, v));
        self.needs_shade[i].iter_mut().for_each(|s| *s = true);
        let reach: Option<(Vec3, Vec3, f32)> = match &objects[i].kind {
            ObjectKind::Mesh { field, .. } => Some((
                old.apply(field.centre()),
                now.apply(field.centre()),
                field.range(),
            )),
            ObjectKind::Ground { .. } => None,
        };
        for (j, oj) in objects.iter().enumerate() {
            if j == i {
                continue;
            }
            let Some((a, b, r)) = reach else {
                self.stale[j]
                    .par_iter_mut()
                    .enumerate()
                    .for_each(|(v, s)| *s = *s || changes(j, v));
                continue;
            };
            let r2 = r * r * (1.0 + 1e-5);
            self.stale[j]
                .par_iter_mut()
                .zip(oj.mesh.positions.par_iter())
                .enumerate()
                .for_each(|(v, (s, p))| {
                    let x = oj.to_world(*p);
                    let near = x.distance_squared(a) <= r2 || x.distance_squared(b) <= r2;
                    if near && !*s && changes(j, v) {
                        *s = true;
                    }
                });
        }
    }

    /// Marks object i's colours for shading again (its BRDF changed; its cuts stand).
    pub(super) fn invalidate_shading(&mut self, i: usize) {
        self.needs_shade[i].iter_mut().for_each(|s| *s = true);
    }

    /// Marks every colour for shading again (lighting or node directions changed).
    pub(super) fn invalidate_all_shading(&mut self) {
        self.shade_all = true;
    }

    /// Records the eye shading is for; a new eye re-shades every colour.
    pub(super) fn set_view(&mut self, eye: Vec3) {
        if self.view != Some(eye) {
            self.shade_all = true;
            self.view = Some(eye);
        }
    }

    /// Takes the stale vertices out of the cache (no longer stale), each with its old
    /// merged cut.
    pub(super) fn take_stale(&mut self) -> Vec<MergeWork> {
        let mut work: Vec<MergeWork> = Vec::new();
        for (i, st) in self.stale.iter_mut().enumerate() {
            for (v, s) in st.iter_mut().enumerate() {
                if std::mem::take(s) {
                    work.push(MergeWork {
                        object: i,
                        vertex: v,
                        merged: std::mem::take(&mut self.merged[i][v]),
                        partial: None,
                        frame: Quat::IDENTITY,
                    });
                }
            }
        }
        work
    }

    /// Puts freshly merged cuts back, merged with `fidelity`; their vertices need
    /// shading.
    pub(super) fn store_merged(&mut self, work: Vec<MergeWork>, fidelity: Fidelity) {
        for w in work {
            self.merged[w.object][w.vertex] = w.merged;
            self.frames[w.object][w.vertex] = w.frame;
            self.needs_shade[w.object][w.vertex] = true;
            self.approximate[w.object][w.vertex] = fidelity == Fidelity::Preview;
        }
    }

    /// Marks every approximate cut stale, to be merged exactly.
    pub(super) fn refine(&mut self) {
        for (st, ap) in self.stale.iter_mut().zip(&mut self.approximate) {
            for (s, a) in st.iter_mut().zip(ap.iter_mut()) {
                *s |= std::mem::take(a);
            }
        }
    }

    /// Whether any cached cut is a preview's.
    pub(super) fn has_approximate(&self) -> bool {
        self.approximate.iter().flatten().any(|a| *a)
    }

    /// The frames of the cuts of the vertices to shade at this pass (every vertex if
    /// `all`).
    pub(super) fn frames_to_shade(&self, all: bool) -> Vec<Quat> {
        let mut out: Vec<Quat> = Vec::new();
        for (fr, needs) in self.frames.iter().zip(&self.needs_shade) {
            for (f, n) in fr.iter().zip(needs) {
                if (all || *n) && !out.contains(f) {
                    out.push(*f);
                }
            }
        }
        out
    }

    /// Whether every colour is to be shaded at this pass; clears the flag.
    pub(super) fn take_shade_all(&mut self) -> bool {
        std::mem::take(&mut self.shade_all)
    }

    /// Object i's cuts, shading flags and colours.
    pub(super) fn shade_slot(&mut self, i: usize) -> ShadeSlot<'_> {
        ShadeSlot {
            merged: &self.merged[i],
            frames: &self.frames[i],
            approximate: &self.approximate[i],
            needs: &mut self.needs_shade[i],
            colors: &mut self.colors[i],
        }
    }
}
