//! Error figures between a result and a reference, and heat maps.
//!
//! For values a (result) and b (reference), RGB, over n vertices or pixels:
//!
//! - relative RMS error = √(Σ‖a − b‖² / Σ‖b‖²);
//! - maximum error = max ‖a − b‖ / rms(b), with rms(b) = √(Σ‖b‖²/n): the worst single
//!   error in units of the reference's typical value (dividing by each value's own
//!   magnitude would make every dark shadow pixel look infinitely wrong);
//! - mean absolute error = Σ‖a − b‖ / n.
//!
//! Vertex colours are kept in `.vcol` files: "VCVCOL01", the object count (u32), then per
//! object its name (u32 length, UTF-8), its vertex count (u64) and f32 RGB triples, all
//! little-endian.

use std::path::{Path, PathBuf};

use glam::Vec3;

use crate::raster::HdrImage;

/// An error about a colour or image file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct CompareError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub message: String,
}

/// Error figures.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct ErrorStats {
    /// Values compared.
    pub count: usize,
    /// Relative RMS error.
    pub rel_rms: f64,
    /// Largest error over the reference's RMS.
    pub max_rel: f64,
    /// Mean absolute error.
    pub mean_abs: f64,
    /// RMS of the reference.
    pub reference_rms: f64,
}

/// Error figures of `a` against the reference `b`.
pub fn error_stats(a: &[Vec3], b: &[Vec3]) -> ErrorStats {
    let n = a.len().min(b.len());
    let (mut e2, mut r2, mut emax, mut eabs) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (x, y) in a.iter().zip(b) {
        let d = (*x - *y).as_dvec3().length();
        e2 += d * d;
        r2 += y.as_dvec3().length_squared();
        emax = emax.max(d);
        eabs += d;
    }
    let rms = (r2 / n.max(1) as f64).sqrt();
    ErrorStats {
        count: n,
        rel_rms: if r2 > 0.0 { (e2 / r2).sqrt() } else { 0.0 },
        max_rel: if rms > 0.0 { emax / rms } else { 0.0 },
        mean_abs: eabs / n.max(1) as f64,
        reference_rms: rms,
    }
}

/// Why two sets of values cannot be compared.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareIssue {
    /// Different numbers of values.
    #[error("{result} values in the result, {reference} in the reference")]
    Count {
        /// Values in the result.
        result: usize,
        /// Values in the reference.
        reference: usize,
    },
    /// A NaN or infinite value.
    #[error("the {which} has a non-finite value ({value:?}) at element {index}")]
    NonFinite {
        /// "result" or "reference".
        which: &'static str,
        /// The element.
        index: usize,
        /// Its value.
        value: [f32; 3],
    },
    /// A reference of zeros only: no relative error exists.
    #[error(
        "the reference is zero everywhere, so a relative error is undefined (mean absolute error {mean_abs:.4e})"
    )]
    ZeroReference {
        /// The mean absolute error, which still exists.
        mean_abs: f64,
    },
}

/// [`error_stats`], refusing what would make its figures meaningless: unequal counts,
/// non-finite values (which would make every sum NaN and print as 0%), and an all-zero
/// reference.
pub fn checked_error_stats(a: &[Vec3], b: &[Vec3]) -> Result<ErrorStats, CompareIssue> {
    if a.len() != b.len() {
        return Err(CompareIssue::Count {
            result: a.len(),
            reference: b.len(),
        });
    }
    for (which, v) in [("result", a), ("reference", b)] {
        if let Some(index) = v.iter().position(|x| !x.is_finite()) {
            return Err(CompareIssue::NonFinite {
                which,
                index,
                value: v[index].to_array(),
            });
        }
    }
    let s = error_stats(a, b);
    if s.reference_rms == 0.0 && !a.is_empty() {
        return Err(CompareIssue::ZeroReference {
            mean_abs: s.mean_abs,
        });
    }
    Ok(s)
}

/// Per-element errors ‖a − b‖ / rms(b).
pub fn relative_errors(a: &[Vec3], b: &[Vec3]) -> Vec<f32> {
    let s = error_stats(a, b);
    let rms = s.reference_rms.max(1e-30) as f32;
    a.iter()
        .zip(b)
        .map(|(x, y)| (*x - *y).length() / rms)
        .collect()
}

/// A colour ramp for a heat map: black → blue → red → yellow → white over t ∈ [0, 1].
pub fn heat(t: f32) -> Vec3 {
    let stops = [
        Vec3::ZERO,
        Vec3::new(0.1, 0.2, 0.9),
        Vec3::new(0.9, 0.1, 0.1),
        Vec3::new(1.0, 0.9, 0.1),
        Vec3::ONE,
    ];
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f32;
    let k = (t.floor() as usize).min(stops.len() - 2);
    stops[k].lerp(stops[k + 1], t - k as f32)
}

/// A heat-map image of two images' per-pixel errors, full scale at `scale` (in units of
/// the reference's RMS).
pub fn image_heatmap(a: &HdrImage, b: &HdrImage, scale: f32) -> HdrImage {
    let av: Vec<Vec3> = a.pixels.iter().map(|p| Vec3::from(*p)).collect();
    let bv: Vec<Vec3> = b.pixels.iter().map(|p| Vec3::from(*p)).collect();
    let e = relative_errors(&av, &bv);
    HdrImage {
        width: a.width,
        height: a.height,
        pixels: e.iter().map(|x| heat(x / scale).to_array()).collect(),
    }
}

/// Vertex colours of a scene's objects, by object.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VertexColors {
    /// (object name, colours).
    pub objects: Vec<(String, Vec<Vec3>)>,
}

impl VertexColors {
    /// All colours, object after object.
    pub fn flat(&self) -> Vec<Vec3> {
        self.objects
            .iter()
            .flat_map(|o| o.1.iter().copied())
            .collect()
    }

    /// Writes a `.vcol` file atomically.
    pub fn write(&self, path: &Path) -> Result<(), CompareError> {
        let err = |m: String| CompareError {
            path: path.to_path_buf(),
            message: m,
        };
        let mut b = Vec::new();
        b.extend_from_slice(b"VCVCOL01");
        b.extend_from_slice(&(self.objects.len() as u32).to_le_bytes());
        for (name, c) in &self.objects {
            b.extend_from_slice(&(name.len() as u32).to_le_bytes());
            b.extend_from_slice(name.as_bytes());
            b.extend_from_slice(&(c.len() as u64).to_le_bytes());
            for v in c {
                for x in v.to_array() {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        viscut_core::atomic::write_atomic(path, &b).map_err(|e| err(e.to_string()))
    }

    /// Reads a `.vcol` file.
    pub fn read(path: &Path) -> Result<Self, CompareError> {
        let b = std::fs::read(path).map_err(|e| CompareError {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_bytes(path, &b)
    }

    /// Reads a `.vcol` file's bytes; `path` names it in errors.
    pub fn from_bytes(path: &Path, b: &[u8]) -> Result<Self, CompareError> {
        let err = |m: &str| CompareError {
            path: path.to_path_buf(),
            message: m.to_string(),
        };
        let mut at = 0usize;
        let mut take = |n: usize| -> Result<&[u8], CompareError> {
            let s = b
                .get(at..at.saturating_add(n))
                .ok_or_else(|| err("truncated vertex colour file"))?;
            at += n;
            Ok(s)
        };
        if take(8)? != b"VCVCOL01" {
            return Err(err("not a viscut vertex colour file"));
        }
        let count = u32::from_le_bytes(take(4)?.try_into().unwrap()) as usize;
        // Each object takes at least 12 bytes (name length and vertex count).
        if count > (b.len() - 12) / 12 {
            return Err(err(&format!(
                "declares {count} objects, more than its {} bytes can hold",
                b.len()
            )));
        }
        let mut objects = Vec::with_capacity(count);
        for _ in 0..count {
            let len = u32::from_le_bytes(take(4)?.try_into().unwrap()) as usize;
            let name = String::from_utf8(take(len)?.to_vec())
                .map_err(|_| err("object name is not UTF-8"))?;
            let n = u64::from_le_bytes(take(8)?.try_into().unwrap()) as usize;
            let bytes = take(
                n.checked_mul(12)
                    .ok_or_else(|| err("vertex count overflows"))?,
            )?;
            let c = bytes
                .chunks_exact(12)
                .map(|q| {
                    let f = |k: usize| f32::from_le_bytes(q[k..k + 4].try_into().unwrap());
                    Vec3::new(f(0), f(4), f(8))
                })
                .collect();
            objects.push((name, c));
        }
        if at != b.len() {
            return Err(err(&format!(
                "{} bytes after the last object",
                b.len() - at
            )));
        }
        Ok(Self { objects })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_errors() {
        let b = vec![Vec3::ONE; 4];
        let mut a = b.clone();
        a[0] = Vec3::new(1.3, 1.0, 1.0);
        let s = error_stats(&a, &b);
        assert!((s.rel_rms - (0.09f64 / 12.0).sqrt()).abs() < 1e-6);
        assert!((s.max_rel - 0.3 / 3f64.sqrt()).abs() < 1e-6);
        assert_eq!(error_stats(&b, &b).rel_rms, 0.0);
    }

    #[test]
    fn meaningless_comparisons_are_refused() {
        let b = vec![Vec3::ONE; 3];
        let mut nan = b.clone();
        nan[1].y = f32::NAN;
        assert!(matches!(
            checked_error_stats(&b, &nan),
            Err(CompareIssue::NonFinite {
                which: "reference",
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            checked_error_stats(&nan, &b),
            Err(CompareIssue::NonFinite {
                which: "result",
                ..
            })
        ));
        let zero = vec![Vec3::ZERO; 3];
        let e = checked_error_stats(&b, &zero).unwrap_err();
        assert!(
            e.to_string().contains("mean absolute error 1.7321e0"),
            "{e}"
        );
        assert!(matches!(
            checked_error_stats(&b[..2], &b),
            Err(CompareIssue::Count {
                result: 2,
                reference: 3
            })
        ));
        assert_eq!(checked_error_stats(&b, &b).unwrap().rel_rms, 0.0);
    }

    #[test]
    fn vcol_round_trip_and_refusals() {
        let d = tempfile::tempdir().unwrap();
        let v = VertexColors {
            objects: vec![
                ("a".into(), vec![Vec3::X, Vec3::Y]),
                ("b".into(), vec![Vec3::Z]),
            ],
        };
        let p = d.path().join("x.vcol");
        v.write(&p).unwrap();
        assert_eq!(VertexColors::read(&p).unwrap(), v);
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() - 3]).unwrap();
        assert!(VertexColors::read(&p).is_err());
        std::fs::write(&p, b"garbage!").unwrap();
        assert!(VertexColors::read(&p).is_err());
    }
}
