//! Closed-form checks of every model: reciprocity, energy, normalisation.

use glam::Vec3;

use super::*;

/// ∫ g(ω) dω over the sphere on a (θ', φ') grid around `axis`, with θ' = π t² so that
/// samples crowd the axis, where sharp lobes are.
fn integrate(axis: Vec3, g: impl Fn(Vec3) -> f64) -> f64 {
    let (nt, np) = (1500, 600);
    let helper = if axis.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    let t1 = axis.cross(helper).normalize();
    let t2 = axis.cross(t1);
    let mut sum = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) / nt as f64;
        let theta = std::f64::consts::PI * t * t;
        let dtheta = 2.0 * std::f64::consts::PI * t / nt as f64;
        let (st, ct) = theta.sin_cos();
        for j in 0..np {
            let phi = std::f64::consts::TAU * (j as f64 + 0.5) / np as f64;
            let d =
                (t1 * (st * phi.cos()) as f32 + t2 * (st * phi.sin()) as f32 + axis * ct as f32)
                    .normalize();
            sum += g(d) * st * dtheta * (std::f64::consts::TAU / np as f64);
        }
    }
    sum
}

/// Directional albedo ρ(ω_o) = ∫ f_r(ω_i, ω_o) cos θ_i dω_i (red channel).
fn albedo(b: &Brdf, n: Vec3, wo: Vec3) -> f64 {
    let axis = reflect(wo, n).normalize();
    integrate(axis, |wi| {
        let c = n.dot(wi);
        if c <= 0.0 {
            0.0
        } else {
            b.eval(n, wi, wo).x as f64 * c as f64
        }
    })
}

fn dir(theta_deg: f32, phi_deg: f32) -> Vec3 {
    let (t, p) = (theta_deg.to_radians(), phi_deg.to_radians());
    Vec3::new(t.sin() * p.cos(), t.cos(), t.sin() * p.sin())
}

fn all_models() -> Vec<Brdf> {
    vec![
        Brdf::Lambert(Lambert::default()),
        Brdf::BlinnPhong(BlinnPhong::default()),
        Brdf::BlinnPhong(BlinnPhong {
            exponent: 200.0,
            ..Default::default()
        }),
        Brdf::Phong(Phong::default()),
        Brdf::Ward(Ward::default()),
        Brdf::Ggx(Ggx::default()),
        Brdf::Ggx(Ggx {
            roughness: 0.8,
            f0: [0.9; 3],
            ..Default::default()
        }),
        Brdf::MetallicRoughness(MetallicRoughness::default()),
        Brdf::MetallicRoughness(MetallicRoughness {
            base_color: [0.9, 0.6, 0.2],
            metallic: 1.0,
            roughness: 0.25,
        }),
        Brdf::MetallicRoughness(MetallicRoughness {
            base_color: [0.3, 0.5, 0.7],
            metallic: 0.4,
            roughness: 0.7,
        }),
    ]
}

/// glTF 2.0 appendix B written out in f64, term by term as the specification's
/// pseudo-code does: the reference the metallic-roughness model is checked against.
fn gltf_appendix_b(
    (c, metallic, roughness): ([f64; 3], f64, f64),
    n: Vec3,
    l: Vec3,
    v: Vec3,
) -> [f64; 3] {
    let d3 = |a: Vec3| a.as_dvec3();
    let (n, l, v) = (d3(n), d3(l), d3(v));
    let h = (l + v).normalize();
    let alpha = roughness * roughness;
    let a2 = alpha * alpha;
    let (nl, nv, nh, vh) = (n.dot(l), n.dot(v), n.dot(h), v.dot(h).abs());
    if nl <= 0.0 {
        return [0.0; 3];
    }
    let d = a2 / (std::f64::consts::PI * (nh * nh * (a2 - 1.0) + 1.0).powi(2));
    let vis = 1.0
        / ((nl + (a2 + (1.0 - a2) * nl * nl).sqrt()) * (nv + (a2 + (1.0 - a2) * nv * nv).sqrt()));
    let spec = vis * d;
    let q = (1.0 - vh).powi(5);
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate() {
        let metal = spec * (c[k] + (1.0 - c[k]) * q);
        let f = 0.04 + 0.96 * q;
        let dielectric = (1.0 - f) * c[k] / std::f64::consts::PI + f * spec;
        *o = (1.0 - metallic) * dielectric + metallic * metal;
    }
    out
}

#[test]
fn metallic_roughness_is_gltf_appendix_b() {
    let n = Vec3::Y;
    for (c, m, r) in [
        ([0.8, 0.8, 0.8], 0.0, 0.5),
        ([0.9, 0.6, 0.2], 1.0, 0.25),
        ([0.3, 0.5, 0.7], 0.4, 0.7),
        ([1.0, 1.0, 1.0], 0.5, 1.0),
    ] {
        let b = Brdf::MetallicRoughness(MetallicRoughness {
            base_color: c,
            metallic: m,
            roughness: r,
        });
        for (l, v) in [
            (dir(10.0, 0.0), dir(50.0, 170.0)),
            (dir(70.0, 30.0), dir(20.0, 200.0)),
            (dir(30.0, 0.0), dir(30.0, 180.0)),
            (dir(85.0, 10.0), dir(80.0, 190.0)),
        ] {
            let got = b.eval(n, l, v);
            let want = gltf_appendix_b((c.map(f64::from), m as f64, r as f64), n, l, v);
            for k in 0..3 {
                let tol = 2e-4 * want[k].abs().max(1.0);
                assert!(
                    (got[k] as f64 - want[k]).abs() <= tol,
                    "c {c:?} m {m} r {r}: {got} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn every_model_is_affine_in_its_base_colour() {
    let n = Vec3::Y;
    let (l, v) = (dir(35.0, 20.0), dir(25.0, 190.0));
    for b in all_models()
        .into_iter()
        .chain([Brdf::Unlit(Unlit::default())])
    {
        let a = [0.25, 0.5, 0.9];
        let f0 = b.with_base([0.0; 3]).eval(n, l, v);
        let f1 = b.with_base([1.0; 3]).eval(n, l, v);
        let fa = b.with_base(a).eval(n, l, v);
        let affine = f0 + Vec3::from(a) * (f1 - f0);
        assert!(
            (fa - affine).abs().max_element() <= 1e-5 * fa.abs().max_element().max(1.0),
            "{}: {fa} vs {affine}",
            b.name()
        );
        assert_eq!(b.with_base(a).diffuse(), a, "{}", b.name());
    }
}

#[test]
fn white_metal_never_reflects_more_than_it_receives() {
    // A white dielectric does at grazing angles (see the model's docs).
    for (m, r) in [(1.0, 0.15), (1.0, 0.3), (1.0, 1.0)] {
        let b = Brdf::MetallicRoughness(MetallicRoughness {
            base_color: [1.0; 3],
            metallic: m,
            roughness: r,
        });
        for t in [0.0, 45.0, 80.0] {
            let a = albedo(&b, Vec3::Y, dir(t, 20.0));
            assert!(a <= 1.0 + 5e-3, "m {m} r {r} θ {t}: {a}");
        }
    }
}

#[test]
fn reciprocity() {
    let n = Vec3::Y;
    for b in all_models() {
        for (wi, wo) in [
            (dir(10.0, 0.0), dir(50.0, 170.0)),
            (dir(70.0, 30.0), dir(20.0, 200.0)),
            (dir(5.0, 90.0), dir(8.0, 260.0)),
        ] {
            let (a, c) = (b.eval(n, wi, wo), b.eval(n, wo, wi));
            assert!(
                (a - c).abs().max_element() <= 1e-5 * a.abs().max_element().max(1.0),
                "{}: {a} vs {c}",
                b.name()
            );
        }
    }
}

#[test]
fn white_furnace_lambert() {
    let b = Brdf::Lambert(Lambert { albedo: [1.0; 3] });
    for t in [0.0, 45.0, 85.0] {
        let a = albedo(&b, Vec3::Y, dir(t, 20.0));
        assert!((a - 1.0).abs() < 2e-3, "{a}");
    }
}

#[test]
fn blinn_phong_is_exactly_normalised_at_normal_incidence() {
    for alpha in [1.0, 15.0, 70.0, 1000.0] {
        let b = Brdf::BlinnPhong(BlinnPhong {
            diffuse: [0.0; 3],
            specular: [1.0; 3],
            exponent: alpha,
            ..Default::default()
        });
        let a0 = albedo(&b, Vec3::Y, Vec3::Y);
        assert!((a0 - 1.0).abs() < 5e-3, "α = {alpha}: {a0}");
        for t in [30.0, 60.0, 85.0] {
            let a = albedo(&b, Vec3::Y, dir(t, 0.0));
            assert!(a <= 1.0 + 5e-3, "α = {alpha}, θ = {t}: {a}");
        }
    }
}

#[test]
fn the_common_blinn_phong_normalisation_is_the_closed_form_and_overshoots() {
    use super::BlinnPhongNormalisation as N;
    // (α + 8)/(8π) against the exact factor: 2.71 and 2.63 at α = 60.
    assert!((N::Common.factor(60.0) - 68.0 / (8.0 * std::f32::consts::PI)).abs() < 1e-6);
    assert!((N::Common.factor(60.0) - 2.706).abs() < 1e-3);
    assert!((N::Exact.factor(60.0) - 2.631).abs() < 1e-3);
    for alpha in [15.0f32, 70.0, 1000.0] {
        let b = |n| {
            Brdf::BlinnPhong(BlinnPhong {
                diffuse: [0.0; 3],
                specular: [1.0; 3],
                exponent: alpha,
                normalisation: n,
            })
        };
        // The albedo at normal incidence scales with the factor: 1 for the exact one.
        let (exact, common) = (
            albedo(&b(N::Exact), Vec3::Y, Vec3::Y),
            albedo(&b(N::Common), Vec3::Y, Vec3::Y),
        );
        let ratio = f64::from(N::Common.factor(alpha) / N::Exact.factor(alpha));
        assert!(
            (common / exact - ratio).abs() < 1e-3,
            "α = {alpha}: {common} / {exact} vs {ratio}"
        );
        assert!(
            ratio > 1.0 && (ratio - 1.0) < 9.0 / f64::from(alpha),
            "α = {alpha}: {ratio}"
        );
    }
    // The scene key reads and writes as words; the default is not written.
    let m: BlinnPhong = serde_json::from_str(r#"{"normalisation": "common"}"#).unwrap();
    assert_eq!(m.normalisation, N::Common);
    assert!(
        !serde_json::to_string(&BlinnPhong::default())
            .unwrap()
            .contains("normalisation")
    );
}

#[test]
fn phong_is_exactly_normalised_at_normal_incidence() {
    for alpha in [1.0, 30.0, 500.0] {
        let b = Brdf::Phong(Phong {
            diffuse: [0.0; 3],
            specular: [1.0; 3],
            exponent: alpha,
        });
        let a0 = albedo(&b, Vec3::Y, Vec3::Y);
        assert!((a0 - 1.0).abs() < 5e-3, "α = {alpha}: {a0}");
        for t in [40.0, 80.0] {
            assert!(albedo(&b, Vec3::Y, dir(t, 0.0)) <= 1.0 + 5e-3);
        }
    }
}

#[test]
fn ward_albedo_is_bounded() {
    for r in [0.05, 0.15, 0.5] {
        let b = Brdf::Ward(Ward {
            diffuse: [0.0; 3],
            specular: [1.0; 3],
            roughness: r,
        });
        for t in [0.0, 45.0, 80.0, 88.0] {
            let a = albedo(&b, Vec3::Y, dir(t, 0.0));
            assert!(a <= 1.0 + 5e-3 && a > 0.3, "α = {r}, θ = {t}: {a}");
        }
    }
}

#[test]
fn ggx_distribution_is_normalised_and_albedo_bounded() {
    for r in [0.1f32, 0.3, 0.7, 1.0] {
        let alpha = r * r;
        let nd = integrate(Vec3::Y, |h| {
            let c = h.y;
            if c <= 0.0 {
                0.0
            } else {
                (ggx_d(alpha, c) * c) as f64
            }
        });
        assert!((nd - 1.0).abs() < 5e-3, "roughness {r}: ∫D cos = {nd}");
        let b = Brdf::Ggx(Ggx {
            diffuse: [0.0; 3],
            f0: [1.0; 3],
            roughness: r,
        });
        for t in [0.0, 50.0, 85.0] {
            let a = albedo(&b, Vec3::Y, dir(t, 0.0));
            assert!(a <= 1.0 + 5e-3, "roughness {r}, θ = {t}: {a}");
        }
    }
    // Smooth GGX with F = 1 loses almost nothing at normal incidence.
    let b = Brdf::Ggx(Ggx {
        diffuse: [0.0; 3],
        f0: [1.0; 3],
        roughness: 0.2,
    });
    let a = albedo(&b, Vec3::Y, Vec3::Y);
    assert!(a > 0.97, "{a}");
}

#[test]
fn visitor_sets_and_checks_parameters() {
    let mut b = Brdf::by_name("blinn-phong").unwrap();
    assert_eq!(b.param_names(), vec!["diffuse", "specular", "exponent"]);
    b.set("exponent", ParamValue::Scalar(70.0)).unwrap();
    assert!(matches!(&b, Brdf::BlinnPhong(m) if m.exponent == 70.0));
    assert!(b.set("exponent", ParamValue::Scalar(-1.0)).is_err());
    assert!(b.set("roughness", ParamValue::Scalar(0.5)).is_err());
    assert!(
        b.set("diffuse", ParamValue::Color([2.0, 0.0, 0.0]))
            .is_err()
    );
    b.validate().unwrap();
    let bad = Brdf::BlinnPhong(BlinnPhong {
        exponent: f32::NAN,
        ..Default::default()
    });
    assert!(bad.validate().is_err());
    assert!(Brdf::by_name("oren-nayar").is_err());
    let g = b.with_model("ggx").unwrap();
    assert_eq!(g.diffuse(), [0.5; 3]);
}

#[test]
fn serde_names_models() {
    let b: Brdf = toml_like(r#"{"model":"blinn-phong","exponent":70}"#);
    assert!(matches!(b, Brdf::BlinnPhong(ref m) if m.exponent == 70.0 && m.diffuse == [0.5; 3]));
}

fn toml_like(json: &str) -> Brdf {
    serde_json::from_str(json).unwrap()
}
