//! A convex polygon of a horizontal plane, and the region of the gnomonic projection
//! plane ([`crate::gnomonic`]) through which a point above it sees it (see
//! `projected.rs`): the polygon with corners p_k, seen from x at height h, blocks the
//! directions whose q(ω) lies in the convex polygon with corners (p_k − x)_{xz}/h.

use glam::Vec3;

/// Most corners a horizontal polygon may have to be projected.
pub(super) const MAX_CORNERS: usize = 8;

/// A convex polygon of a horizontal plane, as the projected walk reads it: an
/// axis-aligned rectangle (tested with comparisons alone), or any other (a turned ground,
/// tested against its edges' lines).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct HorizontalPolygon {
    pub(super) shape: Shape,
}

/// The polygon's outline in its plane.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Shape {
    /// [min x, min z, max x, max z].
    Rect([f32; 4]),
    /// Corners (x, z), in order, at most [`MAX_CORNERS`].
    Convex(Vec<[f32; 2]>),
}

impl HorizontalPolygon {
    /// The polygon with these corners (convex, in order), if they lie in one horizontal
    /// plane (to 10⁻⁶ of the polygon's extent, as a ground turned about +Y does) and are
    /// at most [`MAX_CORNERS`]. The plane's height is the occluder's own.
    pub(crate) fn of(corners: &[Vec3]) -> Option<Self> {
        if corners.len() < 3 || corners.len() > MAX_CORNERS {
            return None;
        }
        let (lo, hi) = corners.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), c| (lo.min(*c), hi.max(*c)),
        );
        if hi.y - lo.y > 1e-6 * (hi - lo).max_element() || !(hi.x > lo.x && hi.z > lo.z) {
            return None;
        }
        let is_rect = corners.len() == 4
            && corners
                .iter()
                .all(|c| (c.x == lo.x || c.x == hi.x) && (c.z == lo.z || c.z == hi.z))
            && (0..4).all(|i| {
                (0..i).all(|j| corners[i].x != corners[j].x || corners[i].z != corners[j].z)
            });
        let shape = if is_rect {
            Shape::Rect([lo.x, lo.z, hi.x, hi.z])
        } else {
            Shape::Convex(corners.iter().map(|c| [c.x, c.z]).collect())
        };
        Some(Self { shape })
    }

    /// The polygon in the projection plane of x, at height h above it: the offsets of
    /// its corners from x's foot over h.
    pub(super) fn seen_from(&self, x: Vec3, h: f32) -> Region {
        match &self.shape {
            Shape::Rect(r) => Region::Rect([
                (r[0] - x.x) / h,
                (r[1] - x.z) / h,
                (r[2] - x.x) / h,
                (r[3] - x.z) / h,
            ]),
            Shape::Convex(c) => {
                let mut q = [[0.0f32; 2]; MAX_CORNERS];
                for (q, p) in q.iter_mut().zip(c) {
                    *q = [(p[0] - x.x) / h, (p[1] - x.z) / h];
                }
                Region::convex(&q[..c.len()])
            }
        }
    }
}

/// The blocked region of the projection plane: q blocked iff q lies in it.
#[derive(Clone, Copy, Debug)]
pub(super) enum Region {
    /// [min q_x, min q_z, max q_x, max q_z].
    Rect([f32; 4]),
    /// Inward edge lines e·q ≥ c as (e_x, e_z, c, margin), `count` of them. A box is
    /// taken as inside or outside an edge only beyond `margin`, a small safety gap: the
    /// box's bound and a leaf's test are the same expression, so rounding alone would
    /// not make them disagree.
    Convex {
        edges: [[f32; 4]; MAX_CORNERS],
        count: usize,
    },
}

impl Region {
    /// The convex polygon with corners q (in order, either orientation).
    fn convex(q: &[[f32; 2]]) -> Self {
        let n = q.len();
        let centre = q.iter().fold([0.0f32; 2], |a, p| {
            [a[0] + p[0] / n as f32, a[1] + p[1] / n as f32]
        });
        let mut edges = [[0.0f32; 4]; MAX_CORNERS];
        for k in 0..n {
            let (a, b) = (q[k], q[(k + 1) % n]);
            let (mut ex, mut ez) = (a[1] - b[1], b[0] - a[0]);
            if ex * (centre[0] - a[0]) + ez * (centre[1] - a[1]) < 0.0 {
                (ex, ez) = (-ex, -ez);
            }
            let c = ex * a[0] + ez * a[1];
            let scale =
                ex.abs() * a[0].abs().max(b[0].abs()) + ez.abs() * a[1].abs().max(b[1].abs());
            edges[k] = [ex, ez, c, 1e-5 * scale + f32::MIN_POSITIVE];
        }
        Region::Convex { edges, count: n }
    }

    /// Whether the point q is blocked (in the closed region).
    #[inline]
    pub(super) fn contains(&self, qx: f32, qz: f32) -> bool {
        match self {
            Region::Rect([x0, z0, x1, z1]) => (qx >= *x0) & (qx <= *x1) & (qz >= *z0) & (qz <= *z1),
            Region::Convex { edges, count } => edges[..*count]
                .iter()
                .fold(true, |inside, e| inside & (e[0] * qx + e[1] * qz >= e[2])),
        }
    }

    /// A box [min q_x, min q_z, max q_x, max q_z] against the region: `Some(1.0)` if it
    /// lies outside, `Some(0.0)` inside, `None` if it may hold both.
    #[inline]
    pub(super) fn classify_box(&self, b: [f32; 4]) -> Option<f32> {
        match self {
            Region::Rect([x0, z0, x1, z1]) => {
                if b[2] < *x0 || b[0] > *x1 || b[3] < *z0 || b[1] > *z1 {
                    Some(1.0)
                } else if b[0] >= *x0 && b[2] <= *x1 && b[1] >= *z0 && b[3] <= *z1 {
                    Some(0.0)
                } else {
                    None
                }
            }
            Region::Convex { edges, count } => {
                if b[0] == f32::INFINITY {
                    // Every leaf points up.
                    return Some(1.0);
                }
                let mut inside = true;
                for e in &edges[..*count] {
                    let (lo_x, hi_x) = if e[0] > 0.0 {
                        (b[0], b[2])
                    } else {
                        (b[2], b[0])
                    };
                    let (lo_z, hi_z) = if e[1] > 0.0 {
                        (b[1], b[3])
                    } else {
                        (b[3], b[1])
                    };
                    let max = e[0] * hi_x + e[1] * hi_z;
                    if max < e[2] - e[3] {
                        return Some(1.0);
                    }
                    let min = e[0] * lo_x + e[1] * lo_z;
                    inside &= min >= e[2] + e[3];
                }
                inside.then_some(0.0)
            }
        }
    }
}
