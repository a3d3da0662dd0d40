//! The field lookup (`../shared/design/METHOD.md`, "Rendering", step 2): for a vertex at
//! world position X and every other object j with a field, the weighted group of VCF
//! cuts that stands for j's visibility from X.
//!
//! If j's range (outermost sphere) contains X, R_j⁻¹ (X − t_j) is looked up in j's field
//! (R_j, t_j its pose): the 8
//! sample points around it (4 on each of the two enclosing spheres) with trilinear
//! weights ([`viscut_core::field::FieldGeometry::lookup`]). A vertex of a ground that
//! lies on the plane of j's ground field ([`viscut_core::field::GroundField`]) looks it
//! up there instead: 4 points with bilinear weights, far denser beside j's base, where
//! j's shadow on the ground changes fastest. A group whose cuts are all "visible
//! everywhere" (the one-node cut with value 1) is left out: it would multiply by 1.
//!
//! **Points inside the object** ([`InsidePoints`]). A sample point inside j sees j in
//! every direction. The default interpolates every point, as the paper; skipping leaves
//! out the points whose cut shows at most 1/1,000 of the sphere visible and renormalises
//! the other weights.

use viscut_core::cut::{AnyCutRef, CutStreamsRef};
use viscut_core::tree::index_height;

use super::object::{Object, ObjectKind, Pose, Receiver};

/// What the field lookup does with sample points inside an object.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum InsidePoints {
    /// Interpolate them like any other (the paper; default).
    #[default]
    Keep,
    /// Leave them out and renormalise the other weights.
    Skip,
}

/// How a group of field cuts is formed.
#[derive(Clone, Copy, Debug)]
pub(super) struct GroupRule {
    /// The tree's height H.
    pub big_h: u32,
    /// Points inside the object.
    pub inside: InsidePoints,
    /// Which sample points of a lookup are merged.
    pub neighbours: Neighbours,
}

/// Which sample points of a field lookup are merged.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Neighbours {
    /// All of them, with their interpolation weights (exact).
    #[default]
    All,
    /// The one of largest weight alone (a drag's preview: one cut instead of 8 or 4).
    Nearest,
}

/// The sample points merged of a lookup's `points` and `weights`, by `n`.
fn chosen<'p>(n: Neighbours, points: &'p [u32], weights: &'p [f32]) -> (&'p [u32], &'p [f32]) {
    match n {
        Neighbours::All => (points, weights),
        Neighbours::Nearest => {
            let k = (0..weights.len())
                .max_by(|&a, &b| weights[a].total_cmp(&weights[b]))
                .unwrap_or(0);
            (&points[k..k + 1], &ONE)
        }
    }
}

/// The weight of a single point.
const ONE: [f32; 1] = [1.0];

/// The sample points of one lookup in a field and their weights.
struct FieldGroup<'a, 'p> {
    /// The field's cuts, by sample point.
    cuts: CutStreamsRef<'a>,
    /// The sample points.
    points: &'p [u32],
    /// Their weights.
    weights: &'p [f32],
}

/// One object's field group at a vertex: the cuts of the sample points merged and
/// their weights, in the object's own frame.
pub(super) struct Group<'a> {
    /// The object.
    pub object: usize,
    /// The cuts.
    pub cuts: Vec<AnyCutRef<'a>>,
    /// Their weights (one group of the merge).
    pub weights: Vec<f32>,
    /// The lookup point's distance from the field's centre over its range: which of
    /// several objects is nearest a ground vertex (`super::frame`).
    pub nearness: f32,
}

/// Which objects' contributions a merge's inputs take (a receiver's own object never
/// contributes): all of them, all but one (a partial product kept while that object is
/// dragged, see `super::partial`), only one, or only the grounds or only the meshes'
/// fields (the dragged object's own products under a preview).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Sources {
    /// Every other object.
    All,
    /// Every other object but this one.
    AllBut(usize),
    /// This object alone.
    Only(usize),
    /// The grounds alone.
    Grounds,
    /// The meshes' fields alone.
    Fields,
}

impl Sources {
    /// Whether object j, a ground or not, contributes.
    pub(super) fn takes(self, j: usize, ground: bool) -> bool {
        match self {
            Sources::All => true,
            Sources::AllBut(k) => j != k,
            Sources::Only(k) => j == k,
            Sources::Grounds => ground,
            Sources::Fields => !ground,
        }
    }
}

/// The field groups at `at` of the objects `sources` takes but `at`'s own: for each, a
/// lookup in its ground field (a ground receiver on that field's plane) or its VCF.
pub(super) fn field_groups<'a>(
    objects: &'a [Object],
    at: &Receiver<'_>,
    how: (Sources, GroupRule),
) -> Vec<Group<'a>> {
    let (sources, rule) = how;
    objects
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != at.object && sources.takes(j, false))
        .filter_map(|(j, oj)| {
            object_group((oj, oj.pose()), at, rule).map(|g| Group { object: j, ..g })
        })
        .collect()
}

/// Whether object `oj`, standing at `pose`, adds a field group to the merge at `at` (a
/// lookup that hits its field and is not visible everywhere).
pub(super) fn contributes(oj: &Object, pose: Pose, at: &Receiver<'_>, rule: GroupRule) -> bool {
    object_group((oj, pose), at, rule).is_some()
}

/// Object `oj`'s field group at `at`, `oj` standing at `pose`: a lookup in its ground
/// field (a ground receiver on that field's plane, `oj` turned about +Y at most) or its
/// VCF. `None` for a ground, or when the lookup misses the field or is visible
/// everywhere. The group's `object` is left 0 for the caller.
fn object_group<'a>(
    object: (&'a Object, Pose),
    at: &Receiver<'_>,
    rule: GroupRule,
) -> Option<Group<'a>> {
    let (oj, pose) = object;
    let ObjectKind::Mesh {
        data,
        field,
        ground,
    } = &oj.kind
    else {
        return None;
    };
    let rel = pose.local(at.x);
    let nearness = (rel - field.centre()).length() / field.range().max(f32::MIN_POSITIVE);
    // A ground receiver on the plane of j's ground field looks it up there; the field
    // holds while j turns about +Y only (the plane is then the same plane of its frame).
    let upright = viscut_core::rotate::yaw_of(pose.rotation).is_some();
    if let (ObjectKind::Ground { .. }, Some(g), true) = (at.kind, ground, upright)
        && g.covers_height(rel.y)
    {
        let l = g.lookup(rel)?;
        let cuts = data.ground_streams().expect("data with a ground field");
        let (points, weights) = chosen(rule.neighbours, &l.points, &l.weights);
        let group = FieldGroup {
            cuts,
            points,
            weights,
        };
        let keep = GroupRule {
            inside: InsidePoints::Keep,
            ..rule
        };
        field_group(&group, keep, nearness)
    } else {
        let l = field.lookup(rel)?;
        let vcf = data.vcf_streams().expect("mesh data has a field");
        let (points, weights) = chosen(rule.neighbours, &l.points, &l.weights);
        let group = FieldGroup {
            cuts: vcf,
            points,
            weights,
        };
        field_group(&group, rule, nearness)
    }
}

/// One weighted group of field cuts — the sample points around a vertex with positive
/// weight — as a merge takes it, or `None` for a group visible everywhere. With
/// [`InsidePoints::Skip`], points inside the object are left out and the other weights
/// renormalised; if every point is inside, the vertex is taken to be inside too.
fn field_group<'a>(
    group: &FieldGroup<'a, '_>,
    rule: GroupRule,
    nearness: f32,
) -> Option<Group<'a>> {
    let (big_h, skip_inside) = (rule.big_h, rule.inside == InsidePoints::Skip);
    let (cuts, points, weights) = (group.cuts, group.points, group.weights);
    let mut out = Group {
        object: 0,
        cuts: Vec::with_capacity(points.len()),
        weights: Vec::with_capacity(points.len()),
        nearness,
    };
    let mut all_visible = true;
    let (mut kept, mut inside) = (0.0f32, 0.0f32);
    for (p, &w) in points.iter().zip(weights) {
        if w > 0.0 {
            let c = cuts.cut(*p as usize);
            if skip_inside && is_inside(big_h, &c) {
                inside += w;
                continue;
            }
            all_visible &= is_visible_everywhere(&c);
            out.cuts.push(c);
            out.weights.push(w);
            kept += w;
        }
    }
    if out.cuts.is_empty() && inside > 0.0 {
        // Every neighbour is inside the object: so is x, in effect.
        out.cuts.push(cuts.cut(points[0] as usize));
        out.weights.push(1.0);
        return Some(out);
    }
    if all_visible || out.cuts.is_empty() {
        return None;
    }
    if inside > 0.0 {
        for w in &mut out.weights {
            *w /= kept;
        }
    }
    Some(out)
}

/// Whether a VCF sample point lies inside the object: it sees the object in (almost)
/// every direction — at most 1/1,000 of the sphere visible, which allows for the odd
/// ray that leaks through the mesh at an edge. Only short cuts can be that; longer ones
/// are not looked at.
fn is_inside(big_h: u32, c: &AnyCutRef<'_>) -> bool {
    if c.len() > 64 {
        return false;
    }
    let visible: u64 = match c {
        AnyCutRef::Height(h) => (0..h.len())
            .filter(|&i| h.value(i) > 0.0)
            .map(|i| 1u64 << h.height(i))
            .sum(),
        AnyCutRef::Index(x) => (0..x.len())
            .filter(|&i| x.value(i) > 0.0)
            .map(|i| 1u64 << index_height(big_h, x.index(i)))
            .sum(),
    };
    visible * 1000 <= 1u64 << big_h
}

/// Whether a cut is the one-node cut {root} with value 1.
fn is_visible_everywhere(c: &AnyCutRef<'_>) -> bool {
    match c {
        AnyCutRef::Height(h) => h.len() == 1 && h.value(0) == 1.0,
        AnyCutRef::Index(x) => x.len() == 1 && x.value(0) == 1.0,
    }
}
