//! Free-space invariants at random points (proptest, fixed seed): div B = 0,
//! curl B = 0, `[dB]` symmetric and traceless, `B_(ij)k` fully symmetric and
//! traceless over every index pair (relative 1e-10 of the tensor's size); and
//! the exact gradients equal central finite differences of B (tests only).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::manual_range_contains,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{Coil, FieldExpansion, Pose, Winding};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn coil(thick: bool, centre: [f64; 3], axis: [f64; 3]) -> Coil {
    let w = if thick {
        Winding::Rectangular {
            inner_radius: 0.02,
            outer_radius: 0.065,
            height: 0.07,
        }
    } else {
        Winding::Filament { radius: 0.05 }
    };
    Coil::new(
        "test coil",
        w,
        100,
        30.0,
        Pose::from_axis(centre, axis).unwrap(),
    )
    .unwrap()
}

fn sizes(e: &FieldExpansion) -> (f64, f64) {
    let g = e
        .gradient
        .iter()
        .flatten()
        .map(|c| c * c)
        .sum::<f64>()
        .sqrt();
    let h = e
        .second_gradient
        .iter()
        .flatten()
        .flatten()
        .map(|c| c * c)
        .sum::<f64>()
        .sqrt();
    (g, h)
}

fn check_invariants(e: &FieldExpansion) -> Result<(), TestCaseError> {
    let (gs, hs) = sizes(e);
    prop_assert!(
        e.divergence().abs() <= 1e-10 * gs,
        "div {} vs {gs}",
        e.divergence()
    );
    for c in e.curl() {
        prop_assert!(c.abs() <= 1e-10 * gs, "curl {c} vs {gs}");
    }
    for i in 0..3 {
        for j in 0..3 {
            prop_assert!((e.gradient[i][j] - e.gradient[j][i]).abs() <= 1e-10 * gs);
            let tr: f64 = (0..3).map(|k| e.second_gradient[i][k][k]).sum();
            prop_assert!(
                tr.abs() <= 1e-10 * hs,
                "trace over (j,k) for i={i}: {tr} vs {hs}"
            );
            let tr2: f64 = (0..3).map(|k| e.second_gradient[k][k][j]).sum();
            prop_assert!(tr2.abs() <= 1e-10 * hs, "trace over (i,j): {tr2}");
            for k in 0..3 {
                let v = e.second_gradient[i][j][k];
                for w in [
                    e.second_gradient[i][k][j],
                    e.second_gradient[j][i][k],
                    e.second_gradient[k][j][i],
                ] {
                    prop_assert!((v - w).abs() <= 1e-10 * hs, "B_({i}{j}){k} {v} vs {w}");
                }
            }
        }
    }
    Ok(())
}

fn cfg() -> Config {
    Config {
        cases: 200,
        rng_seed: RngSeed::Fixed(6),
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(cfg())]

    /// Filament loop at a random pose, random point in a 0.3 m cube that is
    /// at least 1e-3 m from the wire.
    #[test]
    fn filament_field_is_divergence_and_curl_free_with_symmetric_traceless_gradients(
        c in prop::array::uniform3(-0.1f64..0.1),
        n in prop::array::uniform3(-1.0f64..1.0),
        p in prop::array::uniform3(-0.15f64..0.15),
    ) {
        prop_assume!(n.iter().map(|v| v * v).sum::<f64>() > 1e-2);
        let k = coil(false, c, n);
        let l = k.pose().to_local(p);
        prop_assume!((l[0].hypot(l[1]) - 0.05).hypot(l[2]) > 1e-3);
        check_invariants(&k.expansion_per_ampere(p).unwrap())?;
    }

    /// Thick coil (section quadrature) at a random pose, points outside it.
    #[test]
    fn thick_coil_field_obeys_the_same_invariants(
        n in prop::array::uniform3(-1.0f64..1.0),
        p in prop::array::uniform3(-0.3f64..0.3),
    ) {
        prop_assume!(n.iter().map(|v| v * v).sum::<f64>() > 1e-2);
        let k = coil(true, [0.0, 0.0, -0.135], n);
        prop_assume!(k.quadrature_nodes(p).is_ok());
        let l = k.pose().to_local(p);
        prop_assume!(l[2].abs() > 0.045 || l[0].hypot(l[1]) > 0.075 || l[0].hypot(l[1]) < 0.01);
        check_invariants(&k.expansion_per_ampere(p).unwrap())?;
    }

    /// `[dB]` and `B_(ij)k` equal central differences of B and of `[dB]`
    /// (step 1e-5 m, relative 1e-6 of the tensor size; the difference error
    /// is O(h^2)).
    #[test]
    fn gradients_equal_central_finite_differences(
        c in prop::array::uniform3(-0.05f64..0.05),
        n in prop::array::uniform3(-1.0f64..1.0),
        p in prop::array::uniform3(-0.15f64..0.15),
        thick in any::<bool>(),
    ) {
        prop_assume!(n.iter().map(|v| v * v).sum::<f64>() > 1e-2);
        let k = coil(thick, c, n);
        let l = k.pose().to_local(p);
        let rho = l[0].hypot(l[1]);
        if thick {
            prop_assume!(l[2].abs() > 0.05 || rho > 0.08 || rho < 0.01);
        } else {
            prop_assume!((rho - 0.05).hypot(l[2]) > 0.01);
        }
        let e = k.expansion_per_ampere(p).unwrap();
        let (gs, hs) = sizes(&e);
        let h = 1e-5;
        for j in 0..3 {
            let mut pp = p;
            let mut pm = p;
            pp[j] += h;
            pm[j] -= h;
            let (bp, bm) = (k.field_per_ampere(pp).unwrap(), k.field_per_ampere(pm).unwrap());
            let (ep, em) = (k.expansion_per_ampere(pp).unwrap(), k.expansion_per_ampere(pm).unwrap());
            for i in 0..3 {
                let fd = (bp[i] - bm[i]) / (2.0 * h);
                prop_assert!((fd - e.gradient[i][j]).abs() <= 1e-6 * gs, "dB{i}/dx{j}: fd {fd} exact {}", e.gradient[i][j]);
                for m in 0..3 {
                    let fd2 = (ep.gradient[i][m] - em.gradient[i][m]) / (2.0 * h);
                    prop_assert!((fd2 - e.second_gradient[i][m][j]).abs() <= 1e-6 * hs, "B_({i}{m}){j}: fd {fd2} exact {}", e.second_gradient[i][m][j]);
                }
            }
            // the f64 and the differentiated evaluations agree on B itself
            let b = k.field_per_ampere(p).unwrap();
            let bs = b.iter().map(|v| v * v).sum::<f64>().sqrt();
            for i in 0..3 {
                prop_assert!((b[i] - e.b[i]).abs() <= 1e-14 * bs);
            }
        }
    }
}

/// The Taylor expansion predicts B at a displaced point with an error of
/// third order: halving the step divides the error by about 8.
#[test]
fn expansion_error_is_third_order_in_the_displacement() {
    let k = coil(true, [0.1, 0.0, -0.135], [0.0, 0.0, 1.0]);
    let e = k.expansion_per_ampere([0.0; 3]).unwrap();
    let d = [0.004, -0.003, 0.002];
    let err = |s: f64| {
        let q = d.map(|c| c * s);
        let b = k.field_per_ampere(q).unwrap();
        let t = e.extrapolate(q);
        (0..3).map(|i| (b[i] - t[i]).powi(2)).sum::<f64>().sqrt()
    };
    let r = err(1.0) / err(0.5);
    assert!((7.0..9.0).contains(&r), "ratio {r}");
}
