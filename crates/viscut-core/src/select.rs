//! Choosing a cut for a function known at every leaf (METHOD.md, "Cuts").
//!
//! For the function f (N values in leaf order) every node k gets its mean
//! v_k = (1/Ω_k) ∫_{Ω_k} f dω (every leaf weighs 4π/N, so it is the plain mean of its
//! leaves), its solid angle Ω_k and its error E_k. From the root down, a node whose
//! error or solid angle is over its threshold is replaced by its two children; the
//! nodes that remain form the cut.
//!
//! # Error measure (choice)
//!
//! The paper writes the integral of |v_k − f| over Ω_k; whether it is divided by Ω_k is
//! unreadable. [`ErrorMeasure::MeanAbsolute`] (default) divides:
//! E_k = (1/Ω_k) ∫ |v_k − f| dω, the mean absolute deviation within the node, so that
//! the threshold is a value error that means the same at every node size and a
//! selected cut's expansion is within the threshold of f on average over every node.
//! [`ErrorMeasure::Integrated`] keeps the integral, E_k = ∫ |v_k − f| dω (steradians ×
//! value), which lets large nodes carry more absolute error.
//!
//! # Cost
//!
//! Sums, minima and maxima of every node are built bottom-up in O(N). A node whose
//! leaves are all equal has E = 0. Otherwise the mean absolute deviation of values in
//! [m, M] with mean v is at most 2 (v − m)(M − v)/(M − m) (the two-point distribution
//! at m and M attains it), so a node is accepted without looking at its leaves when that
//! bound is within the threshold; only the rest are scanned.

use crate::cut::Cut;
use crate::error::CoreError;

/// How the error of a cluster is measured.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorMeasure {
    /// (1/Ω_k) ∫ |v_k − f| dω: the mean absolute deviation.
    #[default]
    MeanAbsolute,
    /// ∫ |v_k − f| dω.
    Integrated,
}

viscut_choice::choices! {
    ErrorMeasure, "error measure", CoreError, CoreError::InvalidParameter;
    MeanAbsolute => "mean-absolute" | "mean",
    Integrated => "integrated",
}

viscut_choice::codes! { ErrorMeasure: u8; MeanAbsolute = 0, Integrated = 1 }

/// Thresholds of cut selection.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SelectParams {
    /// A node whose error is over this is split.
    pub max_error: f32,
    /// A node whose solid angle (steradians) is over this is split; `f32::INFINITY`
    /// for none.
    pub max_solid_angle: f32,
    /// How the error is measured.
    pub measure: ErrorMeasure,
}

impl SelectParams {
    /// Checks the thresholds.
    pub fn validate(&self) -> Result<(), CoreError> {
        if !(self.max_error >= 0.0) || self.max_error.is_infinite() {
            return Err(CoreError::InvalidParameter(format!(
                "error threshold must be finite and ≥ 0, got {}",
                self.max_error
            )));
        }
        if !(self.max_solid_angle > 0.0) {
            return Err(CoreError::InvalidParameter(format!(
                "solid-angle threshold must be > 0, got {}",
                self.max_solid_angle
            )));
        }
        Ok(())
    }
}

/// Reusable workspace for cut selection in a tree of height H.
///
/// Typical use: one selector per thread, [`CutSelector::select`] once per vertex or
/// sample point.
#[derive(Clone, Debug)]
pub struct CutSelector {
    big_h: u32,
    sum: Vec<f64>,
    min: Vec<f32>,
    max: Vec<f32>,
    stack: Vec<u32>,
}

impl CutSelector {
    /// A selector for a tree of height `big_h`.
    pub fn new(big_h: u32) -> Self {
        let total = (2usize << big_h) - 1;
        Self {
            big_h,
            sum: vec![0.0; total],
            min: vec![0.0; total],
            max: vec![0.0; total],
            stack: Vec::with_capacity(64),
        }
    }

    /// Selects the cut of `f` (N values in leaf order) under `params`, into `out`.
    pub fn select_into(&mut self, f: &[f32], params: &SelectParams, out: &mut Cut) {
        let big_h = self.big_h;
        let n = 1usize << big_h;
        assert_eq!(f.len(), n, "function must have one value per leaf");
        out.clear();
        for (s, &v) in f.iter().enumerate() {
            self.sum[n - 1 + s] = v as f64;
            self.min[n - 1 + s] = v;
            self.max[n - 1 + s] = v;
        }
        for i in (0..n - 1).rev() {
            let (l, r) = (2 * i + 1, 2 * i + 2);
            self.sum[i] = self.sum[l] + self.sum[r];
            self.min[i] = self.min[l].min(self.min[r]);
            self.max[i] = self.max[l].max(self.max[r]);
        }
        let leaf_sa = 4.0 * std::f64::consts::PI / n as f64;
        self.stack.clear();
        self.stack.push(0);
        while let Some(i) = self.stack.pop() {
            let depth = 31 - (i + 1).leading_zeros();
            let h = big_h - depth;
            let count = 1usize << h;
            let mean = self.sum[i as usize] / count as f64;
            let split = h > 0 && {
                let sa = leaf_sa * count as f64;
                if sa > params.max_solid_angle as f64 {
                    true
                } else {
                    let (lo, hi) = (self.min[i as usize] as f64, self.max[i as usize] as f64);
                    let scale = match params.measure {
                        ErrorMeasure::MeanAbsolute => 1.0,
                        ErrorMeasure::Integrated => sa,
                    };
                    let thr = params.max_error as f64;
                    // Uniform nodes, and nodes whose deviation bound is within the
                    // threshold, stay; only the rest are scanned.
                    let bound_ok =
                        hi <= lo || scale * 2.0 * (mean - lo) * (hi - mean) / (hi - lo) <= thr;
                    !bound_ok && {
                        let s = ((i + 1) as usize - (1usize << depth)) << h;
                        let mad = f[s..s + count]
                            .iter()
                            .map(|&x| (x as f64 - mean).abs())
                            .sum::<f64>()
                            / count as f64;
                        scale * mad > thr
                    }
                }
            };
            if split {
                self.stack.push(2 * i + 2);
                self.stack.push(2 * i + 1);
            } else {
                out.push(h as u8, mean as f32);
            }
        }
    }

    /// Selects the cut of `f` under `params`.
    pub fn select(&mut self, f: &[f32], params: &SelectParams) -> Cut {
        let mut c = Cut::default();
        self.select_into(f, params, &mut c);
        c
    }
}

/// What a classifier knows of a node without looking at its leaves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NodeClass {
    /// The function is this value on the whole node.
    Uniform(f32),
    /// Unknown: look at the children.
    Mixed,
}

/// Builds the zero-threshold cut of a function given by a conservative node classifier
/// and an exact leaf evaluator, without evaluating the leaves of uniform nodes.
///
/// The result equals `CutSelector::select(f, max_error = 0)` on the expanded function
/// whenever the classifier is right: siblings that come out uniform with the same value
/// are merged into their parent, bottom-up, as a zero-threshold selection would.
///
/// `classify(i)` gets a level-order index; `leaf(s)` a leaf offset.
pub fn classifier_cut(
    big_h: u32,
    mut classify: impl FnMut(u32) -> NodeClass,
    mut leaf: impl FnMut(u32) -> f32,
    out: &mut Cut,
) {
    classifier_subtree(big_h, 0, &mut classify, &mut leaf, out);
}

/// The same for the subtree of node `i` (level-order index) alone: the cut of that
/// node's span that [`classifier_cut`] would make there, were every ancestor of `i`
/// mixed.
pub(crate) fn classifier_subtree(
    big_h: u32,
    i: u32,
    mut classify: impl FnMut(u32) -> NodeClass,
    mut leaf: impl FnMut(u32) -> f32,
    out: &mut Cut,
) {
    out.clear();
    visit(big_h, i, &mut classify, &mut leaf, out);
}

fn visit(
    big_h: u32,
    i: u32,
    classify: &mut impl FnMut(u32) -> NodeClass,
    leaf: &mut impl FnMut(u32) -> f32,
    out: &mut Cut,
) {
    let depth = 31 - (i + 1).leading_zeros();
    let h = big_h - depth;
    if h == 0 {
        let s = (i + 1) - (1u32 << depth);
        out.push(0, leaf(s));
        return;
    }
    if let NodeClass::Uniform(v) = classify(i) {
        out.push(h as u8, v);
        return;
    }
    let before = out.len();
    visit(big_h, 2 * i + 1, classify, leaf, out);
    visit(big_h, 2 * i + 2, classify, leaf, out);
    // Both children came out as single equal nodes: merge them.
    if out.len() == before + 2 {
        let hs = out.heights();
        let vs = out.values();
        if hs[before] as u32 == h - 1
            && hs[before + 1] as u32 == h - 1
            && vs[before] == vs[before + 1]
        {
            let v = vs[before];
            out.truncate(before);
            out.push(h as u8, v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_threshold_merges_only_equal_regions() {
        let f = [1.0, 1.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0];
        let p = SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let c = CutSelector::new(3).select(&f, &p);
        assert_eq!(c.heights(), &[2, 0, 0, 1]);
        assert_eq!(c.values(), &[1.0, 0.0, 1.0, 0.0]);
        assert_eq!(c.expand(3), f);
    }

    #[test]
    fn solid_angle_threshold_bounds_node_size() {
        let f = vec![0.5f32; 256];
        let sa = 4.0 * std::f32::consts::PI * 16.0 / 256.0;
        let p = SelectParams {
            max_error: 1.0,
            max_solid_angle: sa,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let c = CutSelector::new(8).select(&f, &p);
        assert!(c.heights().iter().all(|&h| h == 4));
        assert_eq!(c.len(), 16);
    }

    #[test]
    fn classifier_cut_equals_zero_threshold_selection() {
        let big_h = 8;
        let f: Vec<f32> = (0..256)
            .map(|s| if (40..170).contains(&s) { 0.0 } else { 1.0 })
            .collect();
        let p = SelectParams {
            max_error: 0.0,
            max_solid_angle: f32::INFINITY,
            measure: ErrorMeasure::MeanAbsolute,
        };
        let want = CutSelector::new(big_h).select(&f, &p);
        let mut got = Cut::default();
        // A classifier that knows nothing.
        classifier_cut(big_h, |_| NodeClass::Mixed, |s| f[s as usize], &mut got);
        assert_eq!(got, want);
    }
}
