//! Environment lighting: equirectangular maps, their projection onto the N sample
//! directions, and the light tree (METHOD.md, "Rendering", step 1).
//!
//! # Orientation
//!
//! As Mitsuba 3 reads such a map (Y up, `../shared/data/README.md`): texel (row r,
//! column c) of a W × H map is the direction with φ = 2π(c + ½)/W, θ = π(r + ½)/H,
//! d = (sin φ sin θ, cos θ, −cos φ sin θ). Row 0 is straight up; the image centre looks
//! along +Z. Rotating the environment by ψ about the vertical axis turns it by the
//! right-hand rule about +Y — counter-clockwise seen from above, +X towards −Z for
//! ψ = 90° — as Mitsuba 3's `to_world = rotate([0, 1, 0], ψ)` turns an envmap emitter
//! (and as Blender turns a Y-up export's world, measured in issue 13): the map's
//! content at azimuth φ moves to the world azimuth φ − ψ. (Until issue 13 viscut
//! turned the other way; scenes written before it need the sign of `rotation`
//! flipped.)
//!
//! # Projection (energy-preserving)
//!
//! Leaf k of the direction tree holds the lighting integrated over its direction's
//! region, l_k = ∫_{cell_k} L(ω) dω, where cell_k is the direction's spherical Voronoi
//! cell (the directions nearest to it). Each texel is split into s × s sub-texels
//! (default s = 4); each sub-texel goes, whole, to the leaf nearest its centre, weighted
//! by its exact solid angle (2π/(W s)) · (cos θ_top − cos θ_bottom). Since sub-texel
//! areas sum exactly to the sphere's, Σ_k l_k equals the map's integral up to float
//! rounding (sums are kept in f64), and a sun a few texels wide lands, unblurred, in the
//! few leaves whose cells it covers.
//!
//! The assignment of sub-texels to leaves is computed once ([`EnvProjector`]), as runs
//! along each sub-row. A rotation by a whole number of sub-columns (2π/(W s): 0.088° for
//! W = 1024, s = 4) is then a cyclic shift of the map along the rows, and the projection
//! is a sum over runs of per-row prefix sums: milliseconds, not a new nearest-direction
//! search. Rotations are rounded to that step (choice), which keeps energy exact for
//! every angle.
//!
//! # The light tree
//!
//! The leaves hold l_k; every inner node the sum of its two children, so a node's value
//! is the lighting integrated over its solid angle Ω_k, as equation (3) wants. Nodes are
//! stored by level-order index.
//!
//! | module | what |
//! |---|---|
//! | `env_map` | [`EnvMap`], the equirectangular map and its orientation |
//! | `sky` | [`SkyParams`], the built-in procedural sky |
//! | `projector` | [`EnvProjector`], the energy-preserving projection onto the leaves |
//! | `tree` | [`LightTree`], lighting and light-weighted directions per node |
//! | `records` | [`NodeRecords`], each node's direction and lighting side by side, for shading |

pub mod env_map;
pub mod projector;
pub mod records;
pub mod sky;
pub mod tree;

pub use env_map::{EnvMap, Rgb, spherical_direction};
pub use projector::EnvProjector;
pub use records::{NodeRecord, NodeRecords};
pub use sky::SkyParams;
pub use tree::LightTree;

#[cfg(test)]
mod tests;
