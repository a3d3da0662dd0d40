//! Parallax-corrected visibility of the brightest directions at a point of a ground
//! (issue 13, "Crisp shadow edges"; docs/DESIGN.md, "Shadow outlines per pixel").
//!
//! A ground point x between the sample points p_i of an object's ground field takes
//! the bilinear blend of their cuts (METHOD.md, "Rendering", step 2):
//!
//! ```text
//!     V(x, ω) ≈ Σ_i w_i V(p_i, ω).
//! ```
//!
//! Where the object's outline crosses the cell, the corners disagree about ω and the
//! blend is a ramp across the cell: a sharp shadow outline is smeared over a cell
//! (0.1–0.2 of the object's radius in the far rings). But seen from p_i the object has
//! only shifted. The part of the object x sees along ω lies near s = x + t ω, the point
//! of that ray nearest the object's centre c (t = (c − x)·ω), and p_i sees it along
//! ω_i = (s − p_i)/|s − p_i|. So
//!
//! ```text
//!     V(x, ω) ≈ Σ_i w_i V(p_i, ω_i),
//! ```
//!
//! in which the corners agree and the outline stays sharp where it belongs; what is
//! left is the parallax of the outline's depth about s, δ · Δ / D² for a cell of size
//! δ, a depth spread Δ and a distance D. A ray that heads away from the object (t ≤ 0)
//! or passes outside its bounding sphere cannot meet it and keeps the blend. It is
//! evaluated for a few directions only — the brightest leaves of the light
//! ([`BrightLeaves`]: the sun, whose outline is the one seen), each corner's cut read
//! at the leaf nearest ω_i — and enters the
//! colour as a correction of the merged cut's value m_k at leaf k: with lin_k and
//! warp_k the products over the objects of the two blends,
//!
//! ```text
//!     Δ_k = (warp_k − lin_k) · m_k / lin_k        (· 1 for m_k / lin_k when lin_k ≈ 0),
//! ```
//!
//! m_k / lin_k being what the other inputs (the ground's SVC, other grounds, other
//! objects' spheres) contribute there; where lin_k ≈ 0 that is unknown and the ground's
//! SVC unoccluded stands for it (1, or max(0, n·ω_k) for an SVC of V · cos). Only points merged in the world frame are
//! corrected (an upright turned object's vertices around it are merged in its frame,
//! `super::frame`); directions are taken into each object's frame by its rotation.
//!
//! That is [`Pivot::Centre`]. [`Pivot::Outline`] needs no pivot: each corner's
//! signed angular distance to its outline at leaf k (half the angle to the nearest
//! leaf of the other value, positive where k is visible) is close to linear across a
//! cell where the outline's depth is large next to the cell, so its blend Σ w_i s_i(k)
//! places the outline inside the cell; a ramp of it is the visibility (docs/DESIGN.md,
//! "Signed distances to the outline").

use glam::{Quat, Vec3};
use viscut_core::cut::LeafLookup;
use viscut_core::light::LightTree;
use viscut_core::merge::MergedCut;
use viscut_core::sphere::NearestDirection;
use viscut_core::tree::DirectionTree;

use super::object::{Object, ObjectKind};

/// The leaves whose parallax is corrected: the brightest, by luminance.
#[derive(Clone, Debug, Default)]
pub(super) struct BrightLeaves {
    /// Leaf indices (leaf order).
    pub leaves: Vec<u32>,
}

impl BrightLeaves {
    /// At most `count` leaves of `light`, the brightest first, each at least `fraction`
    /// of the brightest leaf's luminance.
    pub fn of(light: &LightTree, count: usize, fraction: f32) -> Self {
        let nodes = light.nodes();
        let first = nodes.len() / 2;
        let lum = |c: &[f32; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut order: Vec<u32> = (0..(nodes.len() - first) as u32).collect();
        order.sort_by(|&a, &b| {
            lum(&nodes[first + b as usize]).total_cmp(&lum(&nodes[first + a as usize]))
        });
        let top = order
            .first()
            .map_or(0.0, |&k| lum(&nodes[first + k as usize]));
        order.truncate(count);
        order.retain(|&k| top > 0.0 && lum(&nodes[first + k as usize]) >= fraction * top);
        BrightLeaves { leaves: order }
    }
}

/// The width of the ramp that makes an interpolated signed distance a visibility, as
/// a fraction of the corners' spread of distances: a sharp step where the corners see
/// the outline at nearly the same place, a soft one where they disagree, so that a
/// wrong guess costs part of the leaf rather than all of it (BENCHMARKS §26).
const OUTLINE_SOFTNESS: f32 = 0.5;

/// How far from a bright leaf its outline is looked for, in mean leaf spacings: the
/// signed distance saturates there.
const OUTLINE_REACH: f64 = 6.0;

/// The leaves around each bright leaf, for the signed angular distance of a corner's
/// outline (`Pivot::Outline`): their union (`ring`), each bright leaf's slot in it
/// (`own`), and for each bright leaf the others within reach of it, nearest first, as
/// (slot in `ring`, half the angle).
#[derive(Clone, Debug)]
pub(super) struct Outline {
    ring: Vec<u32>,
    own: Vec<u32>,
    near: Vec<Vec<(u32, f32)>>,
    /// Half the reach: the distance a corner with no outline within reach is given.
    half_reach: f32,
}

impl Outline {
    /// The neighbourhoods of `bright`'s leaves in `tree`.
    pub fn of(tree: &DirectionTree, bright: &BrightLeaves) -> Self {
        let dirs = tree.leaf_dirs();
        let reach = OUTLINE_REACH * viscut_core::sphere::mean_spacing(dirs.len());
        let grid = viscut_core::sphere::SphereGrid::new(dirs, 2.0 * (reach / 2.0).sin());
        let cos_reach = reach.cos() as f32;
        let mut ring: Vec<u32> = Vec::new();
        let mut slot_of = std::collections::HashMap::new();
        let mut slot = |l: u32, ring: &mut Vec<u32>| {
            *slot_of.entry(l).or_insert_with(|| {
                ring.push(l);
                ring.len() as u32 - 1
            })
        };
        let mut own = Vec::new();
        let mut near = Vec::new();
        for &k in &bright.leaves {
            let d = dirs[k as usize];
            own.push(slot(k, &mut ring));
            let mut list = Vec::new();
            grid.for_each_near(d, |j| {
                let c = d.dot(dirs[j as usize]);
                if j != k && c >= cos_reach {
                    list.push((j, 0.5 * c.clamp(-1.0, 1.0).acos()));
                }
            });
            list.sort_by(|a, b| a.1.total_cmp(&b.1));
            near.push(
                list.into_iter()
                    .map(|(j, a)| (slot(j, &mut ring), a))
                    .collect(),
            );
        }
        Self {
            ring,
            own,
            near,
            half_reach: 0.5 * reach as f32,
        }
    }

    /// Bright leaf `slot`'s signed distance to the outline in a corner whose values over
    /// the ring are `vals`: half the angle to the nearest leaf of the other value,
    /// positive where the leaf is visible (saturated at the reach).
    fn signed(&self, slot: usize, vals: &[f32]) -> f32 {
        let lit = vals[self.own[slot] as usize] >= 0.5;
        let d = self.near[slot]
            .iter()
            .find(|(u, _)| (vals[*u as usize] >= 0.5) != lit)
            .map_or(self.half_reach, |(_, a)| *a);
        if lit { d } else { -d }
    }
}

/// Where a corner's view is taken to the point's.
#[derive(Clone, Copy, Debug)]
pub(super) enum Pivot<'a> {
    /// Through the point of the ray nearest the object's centre.
    Centre,
    /// By interpolating the corners' signed angular distances to the outline.
    Outline(&'a Outline),
}

/// What the corrections read, shared by every point.
pub(super) struct Parallax<'a> {
    /// The direction tree.
    pub tree: &'a DirectionTree,
    /// The nearest leaf of a direction.
    pub nearest: &'a NearestDirection,
    /// The objects where they are now.
    pub objects: &'a [Object],
    /// The leaves corrected.
    pub bright: &'a BrightLeaves,
    /// Each object's bounding sphere (object frame).
    pub spheres: &'a [(Vec3, f32)],
    /// Where the ground's SVC holds V · max(0, n·ω) (`SvcFunction::VisibilityCosine`),
    /// its normal n: what an unoccluded leaf's value is then; `None` where it holds
    /// visibility alone (1 unoccluded, the cosine applied at shading).
    pub cosine_in_cut: Option<Vec3>,
    /// How a corner's view is taken to the point's where the lookup lands in a cell of
    /// the field's base grid; `None`: the blend stays there.
    pub pivot: Option<Pivot<'a>>,
    /// Where the lookup lands in a cell the field's refinement split (near contact,
    /// docs/DESIGN.md "Ground vertices near contact"): the outline's signed distances
    /// through these neighbourhoods, whatever `pivot` says; `None`: as `pivot` says.
    pub contact: Option<&'a Outline>,
}

/// Per-thread buffers.
#[derive(Default)]
pub(super) struct ParallaxScratch {
    corners: [LeafLookup; 4],
    merged: LeafLookup,
    lin: Vec<f32>,
    warp: Vec<f32>,
    vals: [Vec<f32>; 4],
}

/// One object's ground-field lookup at a point: its corners' positions and weights
/// (object frame), the object's bounding sphere and rotation.
struct Lookup {
    corners: [(Vec3, f32); 4],
    centre: Vec3,
    radius: f32,
    at: Vec3,
    rotation: Quat,
}

impl Parallax<'_> {
    /// The corrections (leaf, Δ_k) at point `x` of ground `g` (`at`), whose merged cut in the
    /// world frame is `merged`, into `out` (empty where nothing is corrected).
    pub fn corrections(
        &self,
        (g, x): (usize, Vec3),
        merged: &MergedCut,
        scratch: &mut ParallaxScratch,
        out: &mut Vec<(u32, f32)>,
    ) {
        out.clear();
        let big_h = self.tree.height();
        let k_n = self.bright.leaves.len();
        let ParallaxScratch {
            corners,
            merged: m,
            lin,
            warp,
            vals,
        } = scratch;
        lin.clear();
        lin.resize(k_n, 1.0);
        warp.clear();
        warp.resize(k_n, 1.0);
        let dirs = self.tree.leaf_dirs();
        let mut any = false;
        for (j, oj) in self.objects.iter().enumerate() {
            if j == g {
                continue;
            }
            let Some((l, pivot)) = self.lookup((oj, self.spheres[j]), x, corners) else {
                continue;
            };
            any = true;
            match pivot {
                Pivot::Outline(o) => self.outline(o, (&l, corners), vals, (lin, warp)),
                Pivot::Centre => self.centre((&l, corners), (lin, warp)),
            }
        }
        if !any {
            return;
        }
        m.set_sparse(big_h, &merged.indices, &merged.values);
        for (slot, &k) in self.bright.leaves.iter().enumerate() {
            let (a, b) = (lin[slot], warp[slot]);
            if a == b {
                continue;
            }
            let rest = if a > 1e-3 {
                (m.value(k) / a).max(0.0)
            } else {
                // Unknown where the blend is 0: the ground's own SVC, unoccluded.
                self.cosine_in_cut
                    .map_or(1.0, |n| n.dot(dirs[k as usize]).max(0.0))
            };
            out.push((k, (b - a) * rest));
        }
    }

    /// The leaf of an object turned by `rotation` that stands for world leaf `k`, whose
    /// direction turned into the object's frame is `d`: `k` itself for an unturned
    /// object, else the leaf nearest `d`.
    fn own_leaf(&self, rotation: Quat, k: u32, d: Vec3) -> u32 {
        if rotation == Quat::IDENTITY {
            k
        } else {
            self.nearest.nearest(d)
        }
    }

    /// One object's factor of `lin` and `warp` at the bright leaves through
    /// [`Pivot::Centre`]: each corner's cut read at the leaf itself and at the direction
    /// towards the pivot.
    fn centre(
        &self,
        (l, corners): (&Lookup, &[LeafLookup; 4]),
        (lin, warp): (&mut [f32], &mut [f32]),
    ) {
        let dirs = self.tree.leaf_dirs();
        let inv = l.rotation.inverse();
        for (slot, &k) in self.bright.leaves.iter().enumerate() {
            let d = inv * dirs[k as usize];
            let own = self.own_leaf(l.rotation, k, d);
            // The pivot: where the ray from x along d passes nearest the centre; a
            // ray that heads away from the object or passes outside its bounding
            // sphere cannot meet it, and keeps the blend.
            let t = (l.centre - l.at).dot(d);
            let s = l.at + d * t;
            let warped = t > 0.0 && (s - l.centre).length() <= l.radius;
            let (mut a, mut b) = (0.0f32, 0.0f32);
            for (i, (p, w)) in l.corners.iter().enumerate() {
                if *w > 0.0 {
                    let v = corners[i].value(own);
                    a += w * v;
                    b += w * if warped {
                        corners[i].value(self.nearest.nearest((s - *p).normalize_or(d)))
                    } else {
                        v
                    };
                }
            }
            lin[slot] *= a;
            warp[slot] *= b;
        }
    }

    /// One object's factor of `lin` and `warp` at the bright leaves through
    /// [`Pivot::Outline`]: the blend of the corners' values, and the blend of their
    /// signed distances to the outline made a visibility by a ramp as wide as
    /// [`OUTLINE_SOFTNESS`] times the corners' spread.
    fn outline(
        &self,
        o: &Outline,
        (l, corners): (&Lookup, &[LeafLookup; 4]),
        vals: &mut [Vec<f32>; 4],
        (lin, warp): (&mut [f32], &mut [f32]),
    ) {
        // The ring's leaves in the object's frame: themselves, or the nearest leaf of
        // the direction turned into it.
        let dirs = self.tree.leaf_dirs();
        let inv = l.rotation.inverse();
        let own = |r: u32| self.own_leaf(l.rotation, r, inv * dirs[r as usize]);
        for (i, (_, w)) in l.corners.iter().enumerate() {
            vals[i].clear();
            if *w > 0.0 {
                vals[i].extend(o.ring.iter().map(|&r| corners[i].value(own(r))));
            }
        }
        for slot in 0..o.own.len() {
            let (mut a, mut sd, mut wsum) = (0.0f32, 0.0f32, 0.0f32);
            let mut saturated = false;
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for (i, (_, w)) in l.corners.iter().enumerate() {
                if *w > 0.0 {
                    a += w * vals[i][o.own[slot] as usize];
                    let d = o.signed(slot, &vals[i]);
                    saturated |= d.abs() >= o.half_reach;
                    lo = lo.min(d);
                    hi = hi.max(d);
                    sd += w * d;
                    wsum += w;
                }
            }
            lin[slot] *= a;
            // Where the corners agree (their distances have one sign), or a corner sees
            // no outline within reach while another does (the outline is then not the
            // smooth edge the interpolation assumes: a contact, an enclosure), the
            // blend stays. Otherwise lo < 0 < hi, so the ramp has a width.
            let mixed = lo < 0.0 && hi > 0.0;
            warp[slot] *= if !mixed || saturated {
                a
            } else {
                let width = OUTLINE_SOFTNESS * (hi - lo);
                wsum * (0.5 + sd / wsum / width).clamp(0.0, 1.0)
            };
        }
    }

    /// Object `oj`'s ground-field lookup at world point `x`, its corner cuts decoded into
    /// `corners`, and the pivot it is corrected through; `None` where it has none there
    /// (as `super::field_group` decides) or nothing corrects it.
    fn lookup(
        &self,
        object: (&Object, (Vec3, f32)),
        x: Vec3,
        corners: &mut [LeafLookup; 4],
    ) -> Option<(Lookup, Pivot<'_>)> {
        let (oj, (centre, radius)) = object;
        let ObjectKind::Mesh {
            data,
            ground: Some(gf),
            ..
        } = &oj.kind
        else {
            return None;
        };
        let pose = oj.pose();
        viscut_core::rotate::yaw_of(pose.rotation)?;
        let rel = pose.local(x);
        if !gf.covers_height(rel.y) {
            return None;
        }
        let l = gf.lookup(rel)?;
        // A refined cell has a refinement point among its corners (its centre or an edge
        // midpoint of the cell it was split from).
        // Looked for only where an outline would be used.
        let refined = |l: &viscut_core::field::GroundLookup| {
            (0..4).any(|i| l.weights[i] > 0.0 && gf.is_refinement_point(l.points[i]))
        };
        let pivot = match self.contact.filter(|_| refined(&l)) {
            Some(o) => Pivot::Outline(o),
            None => self.pivot?,
        };
        let cuts = data.ground_streams()?;
        let big_h = self.tree.height();
        let mut out = [(Vec3::ZERO, 0.0); 4];
        for i in 0..4 {
            out[i] = (gf.point(l.points[i] as usize), l.weights[i]);
            if l.weights[i] > 0.0 {
                corners[i].set(big_h, &cuts.cut(l.points[i] as usize));
            }
        }
        let l = Lookup {
            corners: out,
            centre,
            radius,
            at: rel,
            rotation: pose.rotation,
        };
        Some((l, pivot))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_brightest_leaves_come_first_and_dim_ones_are_left_out() {
        // 8 leaves (H = 3) of luminances 0.5, 9, 0, 3, 100, 0.05, 2, 7 (grey).
        let lum = [0.5, 9.0, 0.0, 3.0, 100.0, 0.05, 2.0, 7.0];
        let leaves: Vec<[f64; 3]> = lum.iter().map(|&l| [l; 3]).collect();
        let dirs: Vec<Vec3> = (0..8)
            .map(|k| Vec3::new((k as f32).cos(), 0.0, (k as f32).sin()))
            .collect();
        let light = LightTree::from_leaves(3, &leaves, &dirs);
        let b = BrightLeaves::of(&light, 4, 0.01);
        assert_eq!(b.leaves, vec![4, 1, 7, 3]);
        // At least 5% of the brightest: 100, 9, 7.
        assert_eq!(BrightLeaves::of(&light, 8, 0.05).leaves, vec![4, 1, 7]);
        let dark = LightTree::from_leaves(3, &[[0.0; 3]; 8], &dirs);
        assert!(BrightLeaves::of(&dark, 8, 0.01).leaves.is_empty());
    }

    /// A direction tree of 2^10 leaves.
    fn tree_of_1024() -> DirectionTree {
        use viscut_core::sphere::{RepulsionParams, generate_directions};
        use viscut_core::tree::LeafOrdering;
        let dirs = generate_directions(&RepulsionParams::with_log2_n(10)).unwrap();
        DirectionTree::build(&dirs, LeafOrdering::MedianSplit).unwrap()
    }

    /// The signed distance of a bright leaf to a corner's outline is half the angle to
    /// the nearest leaf of the other value within reach (brute force over every leaf),
    /// positive on the visible side, and saturates at half the reach.
    #[test]
    fn signed_distances_to_the_outline_match_a_search_over_every_leaf() {
        let tree = tree_of_1024();
        let leaf = tree.leaf_dirs();
        let bright = BrightLeaves {
            leaves: vec![3, 100, 517, 900, 1023],
        };
        let o = Outline::of(&tree, &bright);
        let reach = (OUTLINE_REACH * viscut_core::sphere::mean_spacing(leaf.len())) as f32;
        for (edge, offset) in [
            (Vec3::X, 0.0),
            (Vec3::new(0.3, 0.8, -0.5), 0.2),
            (Vec3::Y, -2.0),
        ] {
            let edge = edge.normalize();
            let f = |j: usize| if edge.dot(leaf[j]) > offset { 1.0 } else { 0.0 };
            let vals: Vec<f32> = o.ring.iter().map(|&j| f(j as usize)).collect();
            for (slot, &k) in bright.leaves.iter().enumerate() {
                let lit = f(k as usize) >= 0.5;
                let want = (0..leaf.len())
                    .filter(|&j| j != k as usize && (f(j) >= 0.5) != lit)
                    .map(|j| leaf[k as usize].dot(leaf[j]))
                    .filter(|&c| c >= reach.cos())
                    .map(|c| 0.5 * c.clamp(-1.0, 1.0).acos())
                    .fold(f32::INFINITY, f32::min);
                let want = if want.is_finite() { want } else { o.half_reach };
                let want = if lit { want } else { -want };
                let got = o.signed(slot, &vals);
                assert!(
                    (got - want).abs() <= 1e-6,
                    "leaf {k}, edge {edge}: {got} against {want}"
                );
            }
        }
    }

    /// Across a cell that a straight outline crosses, the blend of the corners' signed
    /// distances puts the outline nearer where it is than the blend of their values
    /// does; corners that agree, and a corner that sees no outline within reach, keep
    /// the blend.
    #[test]
    fn the_outline_pivot_moves_the_blend_towards_the_outline_and_keeps_it_elsewhere() {
        let tree = tree_of_1024();
        let leaf = tree.leaf_dirs();
        let n = leaf.len();
        let e = Vec3::new(1.0, 0.3, 0.2).normalize();
        // The leaves nearest e·ω = 0.05 and 0.15: dark and lit where the outline is at
        // 0.1, the corners' mean offset.
        let near = |t: f32| {
            (0..n as u32)
                .min_by(|&a, &b| {
                    let (da, db) = (e.dot(leaf[a as usize]) - t, e.dot(leaf[b as usize]) - t);
                    da.abs().total_cmp(&db.abs())
                })
                .unwrap()
        };
        let (dark, lit) = (near(0.05), near(0.15));
        let bright = BrightLeaves {
            leaves: vec![dark, lit],
        };
        let o = Outline::of(&tree, &bright);
        let nearest = NearestDirection::new(leaf);
        let par = Parallax {
            tree: &tree,
            nearest: &nearest,
            objects: &[],
            bright: &bright,
            spheres: &[],
            cosine_in_cut: None,
            pivot: Some(Pivot::Outline(&o)),
            contact: None,
        };
        let run = |offsets: [f32; 4]| {
            let mut corners: [LeafLookup; 4] = Default::default();
            let indices: Vec<u32> = (0..n as u32).map(|s| (n as u32 - 1) + s).collect();
            for (c, off) in corners.iter_mut().zip(offsets) {
                let v: Vec<f32> = leaf
                    .iter()
                    .map(|w| if e.dot(*w) > off { 1.0 } else { 0.0 })
                    .collect();
                c.set_sparse(tree.height(), &indices, &v);
            }
            let l = Lookup {
                corners: [(Vec3::ZERO, 0.25); 4],
                centre: Vec3::ZERO,
                radius: 1.0,
                at: Vec3::ZERO,
                rotation: Quat::IDENTITY,
            };
            let (mut lin, mut warp) = (vec![1.0; 2], vec![1.0; 2]);
            let mut vals: [Vec<f32>; 4] = Default::default();
            par.outline(&o, (&l, &corners), &mut vals, (&mut lin, &mut warp));
            (lin, warp)
        };
        // The outline at 0, 0.1, 0.1 and 0.2 in the corners; at 0.1 at the point.
        let (lin, warp) = run([0.0, 0.1, 0.1, 0.2]);
        assert_eq!(lin, vec![0.25, 0.75]);
        assert!(
            warp[0] < lin[0],
            "the dark leaf: {} against {}",
            warp[0],
            lin[0]
        );
        assert!(
            warp[1] > lin[1],
            "the lit leaf: {} against {}",
            warp[1],
            lin[1]
        );
        // Corners that agree keep the blend.
        let (lin, warp) = run([0.1; 4]);
        assert_eq!(warp, lin);
        // A corner that sees no outline within reach (the next lit leaf is over a
        // radian away) keeps the blend where the corners disagree.
        let (lin, warp) = run([-0.5, 0.9, 0.9, 0.9]);
        assert_eq!(lin[0], 0.25);
        assert_eq!(warp, lin);
    }
}
