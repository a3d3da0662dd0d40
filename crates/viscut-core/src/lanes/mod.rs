//! Fixed-width groups of f32 lanes and the elementary functions shading needs on them,
//! written so that a loop over the lanes compiles to SIMD instructions on stable Rust.
//!
//! A loop `for j in 0..LANES` over [`Lanes`] arrays whose body has no branches, only
//! arithmetic, comparisons feeding selects and bit casts, is vectorised by the compiler
//! (SSE2 on any x86-64, AVX2 when the caller enables it). The functions here are such
//! bodies: `log2`, `exp2`, `pow` and `exp` of one lane, without table look-ups or
//! library calls, `#[inline(always)]` so they are compiled inside the caller's loop and
//! with its target features.
//!
//! # Determinism
//!
//! Every operation is a basic IEEE 754 operation (add, multiply, divide, square root,
//! compare, integer bit arithmetic) in a fixed order; nothing is fused into a
//! multiply-add. So a result is the same bit for bit whatever instruction set runs it.
//!
//! # Accuracy
//!
//! - [`log2`]: x = 2^e · m with m ∈ [√½, √2), t = (m − 1)/(m + 1),
//!   log2 m = (2/ln 2)(t + t³/3 + … + t⁹/9); the truncation is below 3·10⁻¹⁰ of log2 m,
//!   so the error is a few f32 roundings: under 3·10⁻⁷ relative to |log2 x| (and
//!   under 2·10⁻⁷ absolute near x = 1). Denormal x is scaled by 2²³ first, so it is
//!   handled exactly like a normal number.
//! - [`exp2`]: y = k + f, k = round(y), f ∈ [−½, ½], 2^f by its Taylor polynomial of
//!   degree 7 (truncation under 6·10⁻⁹), times 2^k built from the exponent bits (in two
//!   factors, so results down to 2⁻²⁵² stay right): under 3·10⁻⁷ relative. y is
//!   clamped to [−252, 127]: smaller results are 2⁻²⁵² rounded to f32, that is 0.
//! - [`pow`] = exp2(a · log2 x): an absolute error of log2 x, and the rounding of
//!   a · log2 x, become a relative error proportional to |a log2 x|. Measured against
//!   f64 over the tests' grid (bases from denormals to 1 and just above, exponents 1 to
//!   10,000), the relative error stays under 4·10⁻⁷ + 1.2·10⁻⁷ · |a log2 x|: under
//!   4·10⁻⁷ for the large terms near the lobe's peak, and 3.6·10⁻⁶ at worst where
//!   x^a ≥ 10⁻⁸ (|a log2 x| ≤ 26.6), whatever a is. pow(0, a) = 0 for a > 0, x < 0 gives
//!   0 (BRDF lobes are clamped there), denormal x is exact as for normal x.
//! - [`exp`] = exp2(z · log2 e), with the same proportional term.

/// The number of lanes shading works on at once: two AVX2 registers (four SSE2 ones)
/// of f32, so that each step has two independent chains of arithmetic to overlap.
pub const LANES: usize = 16;

/// One f32 per lane.
pub type Lanes = [f32; LANES];

/// 1.5 · 2²³: adding and subtracting it rounds an f32 below 2²² to an integer.
const ROUND: f32 = 12_582_912.0;

/// log2 of x for x > 0 (finite, denormals included).
#[inline(always)]
pub fn log2(x: f32) -> f32 {
    let small = x < f32::MIN_POSITIVE;
    let xs = if small { x * 8_388_608.0 } else { x };
    let bits = xs.to_bits();
    let e = ((bits >> 23) as i32).wrapping_sub(if small { 150 } else { 127 });
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let big = m > std::f32::consts::SQRT_2;
    let m = if big { m * 0.5 } else { m };
    let e = e.wrapping_add(big as i32);
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    let p = t2 * (1.0 / 3.0 + t2 * (1.0 / 5.0 + t2 * (1.0 / 7.0 + t2 * (1.0 / 9.0))));
    e as f32 + (t + t * p) * (2.0 * std::f32::consts::LOG2_E)
}

/// 2^y, with y clamped to [−252, 127].
#[inline(always)]
pub fn exp2(y: f32) -> f32 {
    let y = if y > -252.0 { y } else { -252.0 };
    let y = if y < 127.0 { y } else { 127.0 };
    let r = y + ROUND;
    let kf = r - ROUND;
    let f = y - kf;
    let k = (r.to_bits() as i32).wrapping_sub(0x4b40_0000);
    let k1 = k >> 1;
    let k2 = k.wrapping_sub(k1);
    let s1 = f32::from_bits((k1.wrapping_add(127) << 23) as u32);
    let s2 = f32::from_bits((k2.wrapping_add(127) << 23) as u32);
    // ln2^i / i!, i = 1..7.
    const C: [f32; 7] = [
        std::f32::consts::LN_2,
        0.240_226_5,
        0.055_504_11,
        0.009_618_129,
        0.001_333_355_8,
        0.000_154_035_3,
        0.000_015_252_734,
    ];
    let p = C[5] + f * C[6];
    let p = C[4] + f * p;
    let p = C[3] + f * p;
    let p = C[2] + f * p;
    let p = C[1] + f * p;
    let p = C[0] + f * p;
    let p = 1.0 + f * p;
    p * s1 * s2
}

/// x^a for x ≥ 0 and a > 0 (0 for x ≤ 0); see the module's error bound.
#[inline(always)]
pub fn pow(x: f32, a: f32) -> f32 {
    let pos = x > 0.0;
    let r = exp2(a * log2(if pos { x } else { 1.0 }));
    if pos { r } else { 0.0 }
}

/// e^z, as exp2(z · log2 e); z below −174 gives 0.
#[inline(always)]
pub fn exp(z: f32) -> f32 {
    exp2(z * std::f32::consts::LOG2_E)
}

/// Whether any lane of `x` is above `t`.
#[inline(always)]
pub fn any_above(x: &Lanes, t: f32) -> bool {
    x.iter().fold(false, |a, &x| a | (x > t))
}

/// `x[j]^a` where `x[j] > cutoff` (≥ 0), else 0. Lanes at or below the cut-off never
/// take a power (a small base would underflow, which is slow on x86), and a group with
/// no lane above it is skipped: a sharp lobe covers few of a cut's nodes, and a cut's
/// nearby nodes are next to each other.
#[inline(always)]
pub fn pow_above(x: &Lanes, cutoff: f32, a: f32) -> Lanes {
    let mut out = [0.0; LANES];
    if any_above(x, cutoff) {
        for j in 0..LANES {
            let live = x[j] > cutoff;
            let p = pow(if live { x[j] } else { 1.0 }, a);
            out[j] = if live { p } else { 0.0 };
        }
    }
    out
}

/// `e^z[j]` where `z[j] > floor`, else 0; skipped like [`pow_above`].
#[inline(always)]
pub fn exp_above(z: &Lanes, floor: f32) -> Lanes {
    let mut out = [0.0; LANES];
    if any_above(z, floor) {
        for j in 0..LANES {
            let live = z[j] > floor;
            let p = exp(if live { z[j] } else { 0.0 });
            out[j] = if live { p } else { 0.0 };
        }
    }
    out
}

#[cfg(test)]
mod tests;
