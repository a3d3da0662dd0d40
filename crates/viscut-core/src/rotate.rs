//! Cuts of a rotated frame brought onto the fixed direction tree (issue 15; docs/DESIGN.md,
//! "Rotation").
//!
//! A cut is a piecewise-constant function over the tree's N leaf directions ω_l of one
//! frame. An object turned by a rotation R keeps its precomputed cuts in its own frame:
//! its visibility seen in another frame F is V_F(ω) = V_obj(Q ω) with Q = R⁻¹ R_F (the
//! direction ω of F, taken to the world and then into the object's frame). The leaves of
//! F do not map onto leaves of the object's frame, so V_F is resampled at the leaves:
//!
//! ```text
//!     V_F(ω_l) ≈ V_obj(ω_m(l)),   m(l) = argmax_m  ω_m · (Q ω_l)      (nearest leaf)
//! ```
//!
//! and the zero-threshold cut of those N values is built bottom-up (the largest aligned
//! node of equal values at each position, which is the cut the top-down selection with
//! a zero threshold gives). The map m is a [`LeafMap`], made once per rotation with the
//! nearest-direction grid ([`crate::sphere::NearestDirection`]).
//!
//! **What is exact and what is not.** The gather is a pointwise map of leaf values, so
//! it commutes with products and weighted sums: resampling a merge's inputs one by one
//! or their product once gives the same values. It is exact for a rotation that maps
//! the leaf set onto itself (the identity) and approximate otherwise: a leaf takes the
//! value of the object's leaf nearest its rotated direction, at most the covering
//! radius of the direction set away (about 0.6 of the mean leaf spacing, 0.66° at
//! N = 2^15), so shadow outlines move by at most that angle. The cost is proportional to
//! the leaves whose value differs from the prevailing one ([`Resampler`]), not to N.

use glam::{Quat, Vec3};

use crate::cut::{AnyCutRef, Cut, LeafLookup};
use crate::sphere::NearestDirection;
use crate::tree::DirectionTree;

/// For a rotation Q, the leaf of the source frame nearest to Q ω_l, for every leaf l of
/// the target frame (both over one direction tree's leaves, in leaf order), and the
/// inverse: the target leaves of every source leaf.
#[derive(Clone, Debug)]
pub struct LeafMap {
    map: Vec<u32>,
    /// Target leaves by source leaf: those of source leaf s are
    /// `targets[offsets[s]..offsets[s + 1]]`.
    offsets: Vec<u32>,
    targets: Vec<u32>,
    identity: bool,
}

impl LeafMap {
    /// The map of rotation `q` (target frame → source frame) over `tree`'s leaves;
    /// `nearest` must be built over `tree.leaf_dirs()`.
    pub fn new(tree: &DirectionTree, nearest: &NearestDirection, q: Quat) -> Self {
        let dirs = tree.leaf_dirs();
        let map: Vec<u32> = dirs
            .iter()
            .map(|d| nearest.nearest((q * *d).normalize_or(*d)))
            .collect();
        Self::from_map(map)
    }

    /// A map from its source leaf per target leaf.
    fn from_map(map: Vec<u32>) -> Self {
        let n = map.len();
        let mut offsets = vec![0u32; n + 1];
        for &m in &map {
            offsets[m as usize + 1] += 1;
        }
        for s in 0..n {
            offsets[s + 1] += offsets[s];
        }
        let mut fill = offsets.clone();
        let mut targets = vec![0u32; n];
        for (l, &m) in map.iter().enumerate() {
            targets[fill[m as usize] as usize] = l as u32;
            fill[m as usize] += 1;
        }
        let identity = map.iter().enumerate().all(|(l, &m)| l as u32 == m);
        Self {
            map,
            offsets,
            targets,
            identity,
        }
    }

    /// The source leaf of every target leaf.
    pub fn as_slice(&self) -> &[u32] {
        &self.map
    }

    /// The target leaves that take source leaf `s`'s value.
    pub fn targets_of(&self, s: u32) -> &[u32] {
        let (a, b) = (self.offsets[s as usize], self.offsets[s as usize + 1]);
        &self.targets[a as usize..b as usize]
    }

    /// Whether every leaf maps onto itself (the cut is unchanged).
    pub fn is_identity(&self) -> bool {
        self.identity
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        (self.map.len() + self.offsets.len() + self.targets.len()) * 4
    }
}

/// Buffers that bring cuts through a [`LeafMap`], reused from cut to cut.
///
/// The work is proportional to the leaves whose value differs from a prevailing one (the
/// largest node's: visible, for a field group), plus N/64 words of a bit set, not to N:
/// those leaves are sent through the map's inverse onto the bit set, read back in leaf
/// order, and the target cut is the prevailing value's largest aligned nodes (no larger
/// than the source's largest) between runs of equal values — the
/// zero-threshold cut of the gathered leaf values ([`Resampler::resample_dense`] makes
/// it from all N values; a test checks that both agree node for node).
#[derive(Clone, Debug, Default)]
pub struct Resampler {
    /// The source's nodes in leaf order, gaps as nodes of value 0, and the height of its
    /// largest node (gaps aside): no node of the result is larger, so that a source made
    /// under a solid-angle threshold (an SVC, whose nodes bound the one-point rule of
    /// shading) keeps it.
    decoded: LeafLookup,
    /// Which target leaves' values are not the prevailing one, one bit each.
    marks: Vec<u64>,
    /// Their values (only marked entries are meaningful).
    values: Vec<f32>,
    /// Dense buffers of [`Resampler::resample_dense`].
    source: Vec<f32>,
    target: Vec<f32>,
    run: Vec<u32>,
}

impl Resampler {
    /// Empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the source to a cut (height- or index-coded).
    pub fn set_source(&mut self, big_h: u32, cut: &AnyCutRef<'_>) {
        self.decoded.set(big_h, cut);
    }

    /// Sets the source to a sparse list of nodes (level-order indices in leaf order, as
    /// a merge that drops zeros leaves them); leaves no node covers are 0.
    pub fn set_sparse_source(&mut self, big_h: u32, indices: &[u32], values: &[f32]) {
        self.decoded.set_sparse(big_h, indices, values);
    }

    /// The source brought through `map` into `out`: the zero-threshold cut of the
    /// gathered leaf values.
    pub fn resample(&mut self, big_h: u32, map: &LeafMap, out: &mut Cut) {
        let n = 1usize << big_h;
        assert_eq!(map.map.len(), n, "a leaf map of this tree");
        let prevailing = self.prevailing();
        let cap = self.decoded.max_height().min(big_h);
        // The changed target leaves as a bit set (in leaf order without sorting) and
        // their values; only marked entries of `values` are read.
        self.marks.clear();
        self.marks.resize(n.div_ceil(64), 0);
        self.values.resize(n, 0.0);
        for &(first, len, v) in self.decoded.nodes() {
            if v.to_bits() == prevailing.to_bits() {
                continue;
            }
            for s in first..first + len {
                for &l in map.targets_of(s) {
                    self.marks[l as usize / 64] |= 1u64 << (l % 64);
                    self.values[l as usize] = v;
                }
            }
        }
        out.clear();
        let mut at = 0u64;
        let mut run: Option<(u64, u64, f32)> = None;
        for (w, &word) in self.marks.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let l = (w * 64) as u64 + u64::from(bits.trailing_zeros());
                bits &= bits - 1;
                let v = self.values[l as usize];
                run = match run {
                    Some((s, e, rv)) if e == l && rv.to_bits() == v.to_bits() => {
                        Some((s, e + 1, rv))
                    }
                    Some((s, e, rv)) => {
                        fill(out, cap, (&mut at, s), prevailing);
                        fill(out, cap, (&mut at, e), rv);
                        Some((l, l + 1, v))
                    }
                    None => Some((l, l + 1, v)),
                };
            }
        }
        if let Some((s, e, rv)) = run {
            fill(out, cap, (&mut at, s), prevailing);
            fill(out, cap, (&mut at, e), rv);
        }
        fill(out, cap, (&mut at, n as u64), prevailing);
    }

    /// A value that covers many leaves: that of the largest node (the first of the
    /// largest). Any value gives the same cut; this one makes the changed leaves few
    /// (for a field group, "visible", which a weighted sum gives as 1 to within rounding
    /// rather than 1.0 itself).
    fn prevailing(&self) -> f32 {
        self.decoded
            .nodes()
            .iter()
            .fold(
                (0u32, 0.0f32),
                |best, x| if x.1 > best.0 { (x.1, x.2) } else { best },
            )
            .1
    }

    /// [`Resampler::resample`] from all N leaf values (O(N); the reference it is tested
    /// against), with the same cap on node heights.
    pub fn resample_dense(&mut self, big_h: u32, map: &LeafMap, out: &mut Cut) {
        let n = 1usize << big_h;
        self.source.clear();
        self.source.resize(n, 0.0);
        for &(first, len, v) in self.decoded.nodes() {
            self.source[first as usize..(first + len) as usize].fill(v);
        }
        self.target.clear();
        self.target
            .extend(map.map.iter().map(|&m| self.source[m as usize]));
        cut_of_leaf_values(big_h, &self.target, &mut self.run, out);
        if self.decoded.max_height() < big_h {
            // The same cap, node by node.
            let mut capped = Cut::default();
            let mut at = 0u64;
            for (h, s, v) in out.iter() {
                debug_assert_eq!(u64::from(s), at);
                fill(
                    &mut capped,
                    self.decoded.max_height(),
                    (&mut at, u64::from(s) + (1u64 << h)),
                    v,
                );
            }
            *out = capped;
        }
    }
}

/// Pushes onto `out` the fewest aligned nodes of value `v` and height at most `cap` from
/// leaf `*at` to `end` (greedy: at c the largest 2^h that divides c and fits), and moves
/// `*at` to `end`.
fn fill(out: &mut Cut, cap: u32, span: (&mut u64, u64), v: f32) {
    let (at, end) = span;
    while *at < end {
        let align = if *at == 0 {
            cap
        } else {
            at.trailing_zeros().min(cap)
        };
        let room = 63 - (end - *at).leading_zeros();
        let h = align.min(room);
        out.push(h as u8, v);
        *at += 1u64 << h;
    }
}

/// The zero-threshold cut of N = 2^`big_h` leaf values: at each position, the largest
/// aligned node over which every value is equal. `run` is a buffer.
pub fn cut_of_leaf_values(big_h: u32, values: &[f32], run: &mut Vec<u32>, out: &mut Cut) {
    let n = values.len();
    debug_assert_eq!(n, 1usize << big_h);
    run.clear();
    run.resize(n, n as u32);
    for l in (0..n.saturating_sub(1)).rev() {
        run[l] = if values[l].to_bits() == values[l + 1].to_bits() {
            run[l + 1]
        } else {
            l as u32 + 1
        };
    }
    out.clear();
    let mut at = 0usize;
    while at < n {
        let align = if at == 0 {
            big_h
        } else {
            at.trailing_zeros().min(big_h)
        };
        let len = run[at] as usize - at;
        let fits = usize::BITS - 1 - len.leading_zeros();
        let h = align.min(fits);
        out.push(h as u8, values[at]);
        at += 1usize << h;
    }
}

/// The rotation about +Y by `angle` radians (right-handed: +X towards −Z at 90°).
pub fn yaw(angle: f32) -> Quat {
    Quat::from_rotation_y(angle)
}

/// The angle of a rotation about +Y, or `None` if `q` turns +Y away (a tipped pose).
pub fn yaw_of(q: Quat) -> Option<f32> {
    let up = q * Vec3::Y;
    if (up - Vec3::Y).length() > 1e-5 {
        return None;
    }
    let x = q * Vec3::X;
    Some((-x.z).atan2(x.x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere::RepulsionParams;
    use crate::tree::{LeafOrdering, build_direction_tree};

    fn tree(log2_n: u32) -> DirectionTree {
        let params = RepulsionParams {
            log2_n,
            iterations: 20,
            ..Default::default()
        };
        build_direction_tree(&params, LeafOrdering::default()).expect("tree")
    }

    /// A binary function of direction with a sharp outline: a disc of 0.4 rad around a
    /// tilted axis, and a band.
    fn shadow(d: Vec3) -> f32 {
        let axis = Vec3::new(0.6, 0.5, -0.3).normalize();
        let disc = d.dot(axis) > 0.4f32.cos();
        let band = d.y.abs() < 0.1;
        if disc || band { 0.0 } else { 1.0 }
    }

    #[test]
    fn leaf_values_give_the_zero_threshold_cut() {
        let t = tree(10);
        let f: Vec<f32> = t.leaf_dirs().iter().map(|d| shadow(*d)).collect();
        let mut run = Vec::new();
        let mut ours = Cut::default();
        cut_of_leaf_values(t.height(), &f, &mut run, &mut ours);
        let params = crate::select::SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: crate::select::ErrorMeasure::default(),
        };
        let reference = crate::select::CutSelector::new(t.height()).select(&f, &params);
        assert_eq!(ours.heights(), reference.heights());
        assert_eq!(ours.values(), reference.values());
    }

    #[test]
    fn the_identity_keeps_every_cut_and_a_rotation_moves_the_outline_by_under_a_leaf() {
        let t = tree(12);
        let big_h = t.height();
        let nearest = NearestDirection::new(t.leaf_dirs());
        let f: Vec<f32> = t.leaf_dirs().iter().map(|d| shadow(*d)).collect();
        let mut run = Vec::new();
        let mut src = Cut::default();
        cut_of_leaf_values(big_h, &f, &mut run, &mut src);
        let streams = crate::cut::CutStreams::pack(
            big_h,
            crate::cut::CutCoding::Height,
            crate::cut::ValueCoding::F32,
            [&src],
        );
        let mut r = Resampler::new();
        r.set_source(big_h, &streams.view().cut(0));
        let id = LeafMap::new(&t, &nearest, Quat::IDENTITY);
        assert!(id.is_identity());
        let mut out = Cut::default();
        r.resample(big_h, &id, &mut out);
        assert_eq!(out, src);
        // Turned: each leaf takes the function at its rotated direction, give or take
        // the covering radius; compare against the function evaluated exactly there.
        let q = Quat::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), 0.7);
        let map = LeafMap::new(&t, &nearest, q);
        r.resample(big_h, &map, &mut out);
        let got = out.expand(big_h);
        let spacing = crate::sphere::mean_spacing(t.leaf_count()) as f32;
        let mut wrong = 0;
        for (l, d) in t.leaf_dirs().iter().enumerate() {
            let exact = shadow(q * *d);
            if got[l] != exact {
                wrong += 1;
                // Only next to the outline: some point within a leaf spacing differs.
                let near_edge = [Vec3::X, Vec3::Y, Vec3::Z]
                    .iter()
                    .flat_map(|a| [1.0f32, -1.0].map(|s| *a * s))
                    .any(|a| {
                        let p = (q * *d + a * spacing).normalize();
                        shadow(p) != exact
                    });
                assert!(near_edge, "leaf {l} wrong away from an outline");
            }
        }
        assert!(wrong * 20 < t.leaf_count(), "{wrong} leaves wrong");
    }

    #[test]
    fn the_sparse_resample_equals_the_dense_one() {
        let t = tree(11);
        let big_h = t.height();
        let nearest = NearestDirection::new(t.leaf_dirs());
        let mut run = Vec::new();
        let mut r = Resampler::new();
        let (mut a, mut b, mut src) = (Cut::default(), Cut::default(), Cut::default());
        // Mostly visible with a shadow; mostly dark with a lit patch; fractional values.
        let fs: [&dyn Fn(Vec3) -> f32; 3] = [&shadow, &|d| 1.0 - shadow(d), &|d| {
            if d.x > 0.3 {
                0.25
            } else if d.z > 0.5 {
                0.75
            } else {
                1.0
            }
        }];
        for (k, f) in fs.iter().enumerate() {
            let vals: Vec<f32> = t.leaf_dirs().iter().map(|d| f(*d)).collect();
            cut_of_leaf_values(big_h, &vals, &mut run, &mut src);
            let q = Quat::from_axis_angle(Vec3::new(0.2, 1.0, -0.4).normalize(), 0.4 + k as f32);
            let map = LeafMap::new(&t, &nearest, q);
            // Through a sparse list (zeros dropped) and through a whole cut.
            let nz: Vec<(u32, f32)> = src
                .iter()
                .filter(|x| x.2 != 0.0)
                .map(|(h, s, v)| (crate::tree::node_index(big_h, h, s), v))
                .collect();
            let (idx, val): (Vec<u32>, Vec<f32>) = nz.into_iter().unzip();
            r.set_sparse_source(big_h, &idx, &val);
            r.resample(big_h, &map, &mut a);
            r.resample_dense(big_h, &map, &mut b);
            assert_eq!(a, b, "function {k}, sparse source");
            let streams = crate::cut::CutStreams::pack(
                big_h,
                crate::cut::CutCoding::Index,
                crate::cut::ValueCoding::F32,
                [&src],
            );
            r.set_source(big_h, &streams.view().cut(0));
            r.resample(big_h, &map, &mut a);
            r.resample_dense(big_h, &map, &mut b);
            assert_eq!(a, b, "function {k}, whole cut");
        }
    }

    #[test]
    fn no_node_is_larger_than_the_sources_largest() {
        // An SVC made under a solid-angle threshold keeps it when turned.
        let t = tree(10);
        let big_h = t.height();
        let nearest = NearestDirection::new(t.leaf_dirs());
        let mut src = Cut::default();
        let mut at = 0u32;
        while at < 1 << big_h {
            src.push(3, if at < 512 { 1.0 } else { 0.0 });
            at += 8;
        }
        let streams = crate::cut::CutStreams::pack(
            big_h,
            crate::cut::CutCoding::Height,
            crate::cut::ValueCoding::F32,
            [&src],
        );
        let mut r = Resampler::new();
        r.set_source(big_h, &streams.view().cut(0));
        let map = LeafMap::new(&t, &nearest, Quat::from_rotation_x(0.3));
        let mut out = Cut::default();
        r.resample(big_h, &map, &mut out);
        assert!(out.heights().iter().all(|&h| h <= 3), "{:?}", out.heights());
        assert!(out.len() >= (1 << big_h) / 8);
    }

    #[test]
    fn sparse_sources_fill_gaps_with_zero() {
        let big_h = 4;
        let mut r = Resampler::new();
        // Node of height 2 covering leaves 4..8 (level-order index of (h=2, s=1)).
        let i = crate::tree::node_index(big_h, 2, 4);
        r.set_sparse_source(big_h, &[i], &[0.5]);
        let map = LeafMap::from_map((0..16).collect());
        let mut out = Cut::default();
        r.resample(big_h, &map, &mut out);
        let v = out.expand(big_h);
        assert_eq!(&v[4..8], &[0.5; 4]);
        assert!(v[..4].iter().chain(&v[8..]).all(|x| *x == 0.0));
    }

    #[test]
    fn yaw_is_read_back_and_tipped_poses_have_none() {
        for a in [0.0f32, 0.3, -2.0, 3.0] {
            let got = yaw_of(yaw(a)).expect("a yaw");
            assert!((got - a).abs() < 1e-5, "{a} → {got}");
        }
        assert!(yaw_of(Quat::from_rotation_x(0.3)).is_none());
        // +X to −Z at 90°.
        assert!((yaw(std::f32::consts::FRAC_PI_2) * Vec3::X - Vec3::NEG_Z).length() < 1e-6);
    }
}
