//! Which of the three traversals of `../shared/design/METHOD.md` ("The cut merge") an
//! engine runs: ours, the paper's literal counter merge, or the overlap search of \[2\],
//! and the cut coding each reads.

use viscut_core::cut::CutCoding;

/// Which traversal merges the cuts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MergeMethod {
    /// Our counter merge (height-coded data).
    #[default]
    Counter,
    /// The paper's counter merge, step by step (height-coded data).
    CounterLiteral,
    /// The overlap-search merge of \[2\] (index-coded data).
    Overlap,
}

impl MergeMethod {
    /// The cut coding the method reads.
    pub fn coding(self) -> CutCoding {
        match self {
            MergeMethod::Overlap => CutCoding::Index,
            _ => CutCoding::Height,
        }
    }
}

viscut_choice::choices! {
    MergeMethod, "merge method", String, |m| m;
    Counter => "counter",
    CounterLiteral => "literal",
    Overlap => "overlap",
}
