//! Exact merges or a drag's preview (`../shared/design/METHOD.md`, "Rendering", step 2):
//! what a field lookup merges while the pointer moves an object.

use super::field_group::Neighbours;

/// Whether merges are exact or a drag's preview.
///
/// A **preview** (while the pointer moves an object) merges each field lookup's nearest
/// sample point alone instead of all 8 (or 4, on a ground field) with their weights:
/// one cut in place of a weighted group, so the merge has 2 or 3 inputs where it had 10.
/// The grounds' exact cuts stay exact. Every vertex merged so is marked approximate and
/// merged exactly again when the engine returns to [`Fidelity::Exact`]. Partial products
/// are always made exactly. (Keeping the moved object's own cuts instead was tried: on
/// the teapot scene it left 6.3% relative RMS against the exact colours, where nearest
/// points alone leave 0.23%.)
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
