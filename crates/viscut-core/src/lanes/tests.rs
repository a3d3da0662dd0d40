//! The lane functions against f64's, over grids that include 0, denormals, 1 and large
//! exponents.

use super::*;

/// Relative error of `got` against `want`.
fn rel(got: f32, want: f64) -> f64 {
    if want == 0.0 {
        got.abs() as f64
    } else {
        ((got as f64 - want) / want).abs()
    }
}

/// Bases: 0, denormals, small normals, a log-spaced sweep of (0, 1], and just above 1.
fn bases() -> Vec<f32> {
    let mut x = vec![
        0.0,
        f32::from_bits(1),
        f32::from_bits(0x0000_1234),
        f32::from_bits(0x007f_ffff),
        f32::MIN_POSITIVE,
        1e-30,
        1e-10,
        1.0,
        1.0 - f32::EPSILON / 2.0,
        1.0 + f32::EPSILON,
        1.000_1,
        2.0,
    ];
    let mut v = 1.0f32;
    while v > 1e-38 {
        x.push(v);
        v *= 0.987;
    }
    // Densely near 1, where sharp lobes are evaluated.
    for k in 0..4000 {
        x.push(1.0 - k as f32 * 1e-5);
    }
    x
}

#[test]
fn log2_matches_f64() {
    for x in bases().into_iter().filter(|&x| x > 0.0) {
        let want = (x as f64).log2();
        let got = log2(x);
        let err = (got as f64 - want).abs();
        assert!(
            err <= 3e-7 * want.abs().max(1.0 / 1.5),
            "log2({x:e}) = {got} vs {want}"
        );
    }
}

#[test]
fn exp2_matches_f64() {
    let mut y = -160.0f32;
    while y < 127.0 {
        let want = (y as f64).exp2();
        let got = exp2(y);
        if want >= f32::MIN_POSITIVE as f64 {
            assert!(rel(got, want) <= 3e-7, "exp2({y}) = {got:e} vs {want:e}");
        } else {
            // Denormal results: within one denormal step.
            assert!(
                (got as f64 - want).abs() <= f32::from_bits(1) as f64,
                "exp2({y}) = {got:e} vs {want:e}"
            );
        }
        y += 0.0137;
    }
    assert_eq!(exp2(0.0), 1.0);
    assert_eq!(exp2(-1000.0), 0.0);
    assert_eq!(exp2(-252.0), 0.0);
}

#[test]
fn pow_matches_f64_and_f32_powf() {
    let exponents = [
        1.0f32, 1.5, 2.0, 5.0, 15.0, 70.0, 100.0, 333.3, 1000.0, 4096.0, 10_000.0,
    ];
    let mut worst = 0.0f64;
    let mut slope = 0.0f64;
    for &a in &exponents {
        for &x in &bases() {
            let want = (x as f64).powf(a as f64);
            let got = pow(x, a);
            if x == 0.0 {
                assert_eq!(got, 0.0);
                continue;
            }
            if want > 1e38 {
                continue;
            }
            if want < 1e-37 {
                assert!(got < 1.2e-37, "pow({x:e}, {a}) = {got:e} vs {want:e}");
                continue;
            }
            let bound = 4e-7 + 1.2e-7 * (a as f64 * (x as f64).log2()).abs();
            let e = rel(got, want);
            let y = (a as f64 * (x as f64).log2()).abs();
            slope = slope.max((e - 4e-7) / y.max(1e-9));
            assert!(e <= bound, "pow({x:e}, {a}) = {got:e} vs {want:e}: {e:e}");
            if want >= 1e-8 {
                worst = worst.max(e);
                // And close to what f32::powf gives.
                let p = x.powf(a);
                assert!(rel(got, p as f64) <= 4e-6, "pow({x:e}, {a}) vs powf {p:e}");
            }
        }
    }
    eprintln!("pow: worst relative error {worst:e} where x^a >= 1e-8; slope {slope:e}");
    assert!(worst <= 3.6e-6, "{worst:e}");
    // Denormal bases with a = 1 come back unchanged to within a rounding.
    for b in [1u32, 7, 0x1234, 0x7f_ffff] {
        let x = f32::from_bits(b);
        assert!(rel(pow(x, 1.0), x as f64) <= 1e-6, "{x:e}");
    }
    assert_eq!(pow(-0.5, 3.0), 0.0);
    assert_eq!(pow(1.0, 10_000.0), 1.0);
}

#[test]
fn exp_matches_f64() {
    let mut z = -170.0f32;
    while z < 80.0 {
        let want = (z as f64).exp();
        let got = exp(z);
        if want >= 1e-37 {
            let bound = 3e-7 + 6e-8 * z.abs() as f64 * std::f64::consts::LOG2_E;
            assert!(rel(got, want) <= bound, "exp({z}) = {got:e} vs {want:e}");
        }
        z += 0.01;
    }
}
