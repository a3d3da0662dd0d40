//! The three methods the bench compares, and bookkeeping of one value per method.
//!
//! | method | [`MergeMethod`] | cuts | merge |
//! |---|---|---|---|
//! | baseline \[2\] + \[6\] | `Overlap` | index-coded, f32 values | overlap search |
//! | paper | `CounterLiteral` | height-coded | the counter merge, step by step |
//! | ours | `Counter` | height-coded | counter merge with runs |
//!
//! (`../shared/design/METHOD.md`, "The compact cut" and "The cut merge".) Results are
//! kept in a [`PerMethod`], one field per method, so nothing depends on positions; it
//! serialises as a list in the report's order, [`METHODS`].

use serde::{Serialize, Serializer};
use viscut_render::engine::MergeMethod;

/// Name of the baseline method.
pub const BASELINE: &str = "baseline [2]+[6]";
/// Name of the paper's method.
pub const PAPER: &str = "paper";
/// Name of our method.
pub const OURS: &str = "ours";

/// The methods in the report's order: the baseline, the paper's, ours.
pub const METHODS: [MergeMethod; 3] = [
    MergeMethod::Overlap,
    MergeMethod::CounterLiteral,
    MergeMethod::Counter,
];

/// The name the report gives a method.
pub fn method_name(m: MergeMethod) -> &'static str {
    match m {
        MergeMethod::Overlap => BASELINE,
        MergeMethod::CounterLiteral => PAPER,
        MergeMethod::Counter => OURS,
    }
}

/// Serialises a method as its report name ([`method_name`]).
pub(crate) fn serialize_method_name<S: Serializer>(
    m: &MergeMethod,
    s: S,
) -> Result<S::Ok, S::Error> {
    s.serialize_str(method_name(*m))
}

/// One value per method.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PerMethod<T> {
    /// The baseline \[2\]+\[6\] ([`MergeMethod::Overlap`]).
    pub baseline: T,
    /// The paper's method ([`MergeMethod::CounterLiteral`]).
    pub paper: T,
    /// Ours ([`MergeMethod::Counter`]).
    pub ours: T,
}

impl<T> PerMethod<T> {
    /// The value of method `m`.
    pub fn get(&self, m: MergeMethod) -> &T {
        match m {
            MergeMethod::Overlap => &self.baseline,
            MergeMethod::CounterLiteral => &self.paper,
            MergeMethod::Counter => &self.ours,
        }
    }

    /// The value of method `m`, to change.
    pub fn get_mut(&mut self, m: MergeMethod) -> &mut T {
        match m {
            MergeMethod::Overlap => &mut self.baseline,
            MergeMethod::CounterLiteral => &mut self.paper,
            MergeMethod::Counter => &mut self.ours,
        }
    }

    /// The values with their methods, in the report's order.
    pub fn iter(&self) -> impl Iterator<Item = (MergeMethod, &T)> {
        METHODS.into_iter().map(|m| (m, self.get(m)))
    }

    /// The values in the report's order.
    pub fn values(&self) -> impl Iterator<Item = &T> {
        [&self.baseline, &self.paper, &self.ours].into_iter()
    }

    /// `f` of every value (called in the report's order).
    pub fn map<U>(self, mut f: impl FnMut(MergeMethod, T) -> U) -> PerMethod<U> {
        let PerMethod {
            baseline,
            paper,
            ours,
        } = self;
        PerMethod {
            baseline: f(MergeMethod::Overlap, baseline),
            paper: f(MergeMethod::CounterLiteral, paper),
            ours: f(MergeMethod::Counter, ours),
        }
    }

    /// `f` of every value by reference (called in the report's order).
    pub fn map_ref<U>(&self, mut f: impl FnMut(MergeMethod, &T) -> U) -> PerMethod<U> {
        PerMethod {
            baseline: f(MergeMethod::Overlap, &self.baseline),
            paper: f(MergeMethod::CounterLiteral, &self.paper),
            ours: f(MergeMethod::Counter, &self.ours),
        }
    }
}

impl<T: Serialize> Serialize for PerMethod<T> {
    /// A list in the report's order, as the report has always written `methods`.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.values())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbered() -> PerMethod<u32> {
        PerMethod {
            baseline: 1,
            paper: 2,
            ours: 3,
        }
    }

    #[test]
    fn values_are_found_by_method_not_position() {
        let p = numbered();
        assert_eq!(*p.get(MergeMethod::Overlap), 1);
        assert_eq!(*p.get(MergeMethod::CounterLiteral), 2);
        assert_eq!(*p.get(MergeMethod::Counter), 3);
        let mut q = p.clone();
        *q.get_mut(MergeMethod::Counter) = 30;
        assert_eq!((q.baseline, q.paper, q.ours), (1, 2, 30));
    }

    #[test]
    fn the_report_order_is_baseline_paper_ours() {
        let names: Vec<&str> = numbered().iter().map(|(m, _)| method_name(m)).collect();
        assert_eq!(names, [BASELINE, PAPER, OURS]);
        let values: Vec<u32> = numbered().values().copied().collect();
        assert_eq!(values, [1, 2, 3]);
        let mut order = Vec::new();
        let doubled = numbered().map(|m, v| {
            order.push(m);
            2 * v
        });
        assert_eq!(order, METHODS);
        assert_eq!(
            doubled.map_ref(|_, v| v + 1),
            PerMethod {
                baseline: 3,
                paper: 5,
                ours: 7
            }
        );
    }

    #[test]
    fn per_method_serialises_as_a_list() {
        assert_eq!(serde_json::to_string(&numbered()).unwrap(), "[1,2,3]");
    }

    #[test]
    fn every_method_has_its_own_name() {
        for (i, a) in METHODS.iter().enumerate() {
            for b in &METHODS[i + 1..] {
                assert_ne!(method_name(*a), method_name(*b));
            }
        }
    }
}
