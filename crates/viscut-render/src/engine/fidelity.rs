//! Exact merges or a drag's preview (`../shared/design/METHOD.md`, "Rendering", step 2):
//! what a field lookup merges while the pointer moves an object.

use super::field_group::Neighbours;

/// Whether merges are exact or a drag's preview.
///
/// A **preview** (while the pointer moves an object d) differs from an exact merge in
/// two ways:
///
/// - each field lookup merges its nearest sample point alone instead of all 8 (or 4, on
///   a ground field) with their weights: one cut in place of a weighted group;
/// - d's own vertices keep the product of their SVC and the grounds' exact cuts made at
///   the first preview of the drag (`super::partial`), and merge only the other
///   objects' fields with it: the grounds' outline is not walked again while the
///   pointer moves (on the bunny scene a move then merges no traversal at all).
///
/// Every vertex merged so is marked approximate and merged exactly again when the
/// engine returns to [`Fidelity::Exact`]; the other objects' partial products are
/// always made exactly. Measured against the exact colours at the same position: 0.23%
/// relative RMS (teapot scene), 0.22% (bunny scene). (Keeping d's own whole cuts
/// instead, other objects' fields included, was tried: 6.3% on the teapot scene.)
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Fidelity {
    /// Exact merges (default).
    #[default]
    Exact,
    /// A drag's preview (see above).
    Preview,
}

impl Fidelity {
    /// The field lookup's neighbours under this fidelity.
    pub(super) fn neighbours(self) -> Neighbours {
        match self {
            Fidelity::Exact => Neighbours::All,
            Fidelity::Preview => Neighbours::Nearest,
        }
    }
}
