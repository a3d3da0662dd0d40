//! A block of [`LANES`](crate::lanes::LANES) nodes of a merged cut, gathered for the
//! shading kernel (`kernel.rs`) by `gather.rs` on x86-64 and by the kernel's own loop
//! elsewhere.

use crate::lanes::Lanes;

/// [`LANES`](crate::lanes::LANES) nodes, one array per component.
#[derive(Clone, Copy, Default)]
pub(super) struct Block {
    /// ω_k: x, y, z lanes.
    pub w: [Lanes; 3],
    /// l_k: r, g, b lanes.
    pub l: [Lanes; 3],
    /// The cut's values.
    pub v: Lanes,
}
