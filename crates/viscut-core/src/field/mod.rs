//! Visibility cuts fields: where the sample points are and how a point is looked up
//! (METHOD.md, "Cuts" (VCF sampling) and "Rendering", step 2).
//!
//! Around an object with bounding sphere (centre c, radius r), S concentric spheres
//! (default 32) with radii from r_in = 0.2 r to r_out = 10 r; each holds 6 × G × G points
//! (default G = 32): a G × G grid of cell centres on each face of a cube, projected onto
//! the sphere.
//!
//! # Radii (choice)
//!
//! [`RadiusSpacing::Linear`] (default, the paper's likely reading): r_i = r_in + i (r_out −
//! r_in)/(S − 1). [`RadiusSpacing::Geometric`]: r_i = r_in (r_out/r_in)^(i/(S−1)), denser
//! near the object, where occlusion changes fastest.
//!
//! # Cube faces
//!
//! Face f = 2a + (0 for +, 1 for −) has major axis a; with (b, c) = (a + 1, a + 2) mod 3,
//! its point of grid cell (i, j) is the direction of (p_a, p_b, p_c) = (±1, u_i, v_j),
//! u_i = −1 + (2i + 1)/G. The index of point (sphere s, face f, j, i) is
//! ((s · 6 + f) · G + j) · G + i.
//!
//! # Lookup
//!
//! For a point x relative to c, at distance d = |x|:
//!
//! - d > r_out: outside the field, object j occludes nothing (METHOD.md);
//! - r_i ≤ d ≤ r_{i+1}: the two enclosing spheres, radial weight t = (d − r_i)/(r_{i+1} − r_i);
//! - d < r_in (choice): clamped to the innermost sphere, t = 0 (such points are inside or
//!   right against the object, where its field says "occluded" almost everywhere).
//!
//! On each sphere, x's direction falls on one face at continuous grid coordinates
//! (x_g, y_g) = ((u + 1) G/2 − ½, (v + 1) G/2 − ½); the 4 surrounding cell centres get
//! bilinear weights. Near a face edge some of them lie off the face: such a neighbour is
//! the point (±1, u_i, v_j) on the face's extended plane, which is mapped to the nearest
//! cell centre of the face it projects onto. So the 8 points and trilinear weights are
//! always defined and continuous across face edges, and the weights sum to 1.
//!
//! # Ground fields
//!
//! A receiver on the ground plane under an object sits where the spheres are coarsest
//! for what it needs: right beside the object's base, where its shadow changes fastest
//! (METHOD.md, "Rendering": the ground is an object too). Since objects move along the
//! ground, such receivers always lie on one plane y = h of the object's frame, so the
//! object also keeps a 2-D field there: a [`GroundField`]. Its points lie on rings
//! around the axis through the centre c: `near_rings` rings evenly spaced,
//! ρ_k = (k + 1) Δ with Δ = ρ_near / `near_rings`, out to ρ_near = min(`near` · r,
//! ρ_max / 2), then `far_rings` rings geometrically spaced out to ρ_max =
//! sqrt(r_out² − (h − c_y)²), where the plane leaves the outermost sphere (so both fields
//! end at the same place). Each ring holds `sectors` points at φ_m = 2π m / M. The
//! index of point (ring k, sector m) is k · M + m.
//!
//! Lookup of a point x on the plane (|x_y − h| ≤ 10⁻³ r): ρ and φ of x about the axis;
//! ρ > ρ_max: no occlusion; ρ < ρ_0: clamped to the first ring (choice: that disc is
//! Δ wide and lies under the object); otherwise the two enclosing rings and the two
//! enclosing sectors (wrapping at 2π) with bilinear weights, which sum to 1. Off the
//! plane the spheres are used.
//!
//! # Refinement near contact
//!
//! Where the object's surface comes within `contact` · r of the plane, visibility
//! seen from the plane changes across a ring cell far faster than bilinearly (a point at
//! distance d from a surface sees its outline move by about δ/d radians when it moves
//! by δ). There the precomputation splits cells into quadtrees over the cell's (t, u)
//! (`refine`, [`Refinement`]): a cell whose 4 corner cuts differ ([`refine::spread`]
//! above `contact_spread`) and whose centre lies within `contact` · r of the surface is
//! split, level by level, until its edges are under `contact_cell` · r (the
//! precomputation's further rules — distance, a budget — are in
//! docs/DESIGN.md, "Ground fields near contact"). A lookup
//! in a refined cell descends to the leaf holding the point and interpolates that leaf's
//! 4 corners bilinearly, so the weights still sum to 1.
//!
//! | module | what |
//! |---|---|
//! | `params` | sampling parameters: [`RadiusSpacing`], [`FieldParams`], [`GroundFieldParams`] |
//! | `spheres` | the sphere field: [`FieldGeometry`] and its trilinear [`FieldLookup`] |
//! | `cube` | cube-face grids on a sphere: points, nearest cell, bilinear corners |
//! | `ground` | the ground field: [`GroundField`] and its bilinear [`GroundLookup`] |
//! | `refine` | the ground field's quadtrees near contact: [`Refinement`], [`RefinementBuilder`] |
//! | `footprint` | where the object stands on the ground field's plane: [`Footprint`] |

pub mod cube;
pub mod footprint;
pub mod ground;
pub mod params;
pub mod refine;
pub mod spheres;

pub use footprint::Footprint;
pub use ground::{GroundField, GroundLookup};
pub use params::{FieldParams, GroundFieldParams, RadiusSpacing};
pub use refine::{RefineLeaf, RefinedNode, Refinement, RefinementBuilder};
pub use spheres::{FieldGeometry, FieldLookup};

#[cfg(test)]
mod tests;
