//! Sample directions on the unit sphere: point repulsion, neighbour grids and
//! uniformity figures (METHOD.md, "Shading": N directions "spread evenly over the
//! unit sphere by point repulsion \[5\]; each stands for 4π/N steradians").
//!
//! # Generation
//!
//! The N = 2^k points start from a Fibonacci lattice (golden-angle spiral), turned by a
//! random rotation and jittered by a fifth of the mean spacing, both drawn from the seed.
//! They are then relaxed by repulsion. Each pair closer than the cut-off radius
//! `r_c = cutoff · a` (a = √(4π/N), the mean spacing) repels with the potential
//!
//! ```text
//!     φ(d) = r_c/d + d/r_c − 2        (d < r_c),   φ(d) = 0 otherwise,
//! ```
//!
//! which is zero with zero slope at the cut-off, so the truncation adds no
//! discontinuity. The force on p_i is
//!
//! ```text
//!     F_i = Σ_j (r_c/d_ij² − 1/r_c) · (p_i − p_j)/d_ij .
//! ```
//!
//! Each iteration moves every point by `τ · F_i` projected on the tangent plane
//! (τ = η a³ / r_c, the displacement capped at a/4) and renormalises it. The update is a
//! Jacobi step (every point from the previous positions), so the result does not depend
//! on how rayon splits the work: the same seed gives the same bits on every run.
//! Neighbours come from a uniform 3-D grid of cell size r_c ([`SphereGrid`]), so an
//! iteration costs O(N); 65,536 points take about a second on two cores.
//!
//! # Uniformity
//!
//! [`Uniformity`] reports the ratio of the smallest to the mean nearest-neighbour angle
//! and the spread of the exact spherical Voronoi cell areas around 4π/N. The Voronoi
//! cell of p is computed in p's gnomonic (central) projection, where great circles are
//! straight lines: the bisector of p and q, {x : x·(q − p) = 0}, becomes the line
//! a·u + b·v + c = 0 with a = t₁·(q−p), b = t₂·(q−p), c = p·q − 1, and the cell is the
//! intersection of half-planes, clipped exactly. Its area is the sum of the spherical
//! triangles (p, x_i, x_{i+1}), each from Van Oosterom and Strackee's formula
//! tan(E/2) = |a·(b×c)| / (1 + a·b + b·c + c·a).
//!
//! | module | what |
//! |---|---|
//! | `repulsion` | [`RepulsionParams`] and [`generate_directions`] |
//! | `grid` | neighbour grids: [`SphereGrid`], [`NearestDirection`] |
//! | `uniformity` | [`Uniformity`] figures and exact spherical Voronoi areas |

pub mod grid;
pub mod repulsion;
pub mod uniformity;

pub use grid::{NearestDirection, SphereGrid, mean_spacing};
pub use repulsion::{MAX_LOG2_N, MIN_LOG2_N, RepulsionParams, generate_directions};
pub use uniformity::{Uniformity, spherical_triangle_area, uniformity, voronoi_areas};

#[cfg(test)]
mod tests;
