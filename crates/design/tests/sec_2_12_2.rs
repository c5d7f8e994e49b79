//! Spec 2.12.2: specific load capacity, Table 2.3.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests"
)]

use ambkit_design::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// α of the stators worked in 2.12.1, tolerance 1e-9 (closed forms).
#[test]
fn sec_2_12_2_alpha_matches_2_12_1_closed_forms() {
    let s = 3f64.sqrt() / 2.0;
    let c = (22.5f64).to_radians().cos();
    let cases = [
        (6, CoilArrangement::Independent, s),
        (8, CoilArrangement::Independent, 0.5 + 2f64.sqrt() / 2.0),
        (8, CoilArrangement::HorseshoePaired, c),
        (
            12,
            CoilArrangement::Independent,
            (1.0 + 3f64.sqrt() + 1.0) / 2.0,
        ),
    ];
    for (n, arr, want) in cases {
        let f = capacity_factor(n, arr).unwrap();
        assert!(
            close(f.alpha, want, 1e-9),
            "{n} {arr:?}: {} vs {want}",
            f.alpha
        );
        assert!(
            f.alignment_residual < 1e-9,
            "pattern must be aligned: {}",
            f.alignment_residual
        );
    }
}

/// The 12-leg, f_i = 0.75 example: f_c = 0.364 (printed, 3 digits), d_j l_j = 26.97 cm²,
/// 5.19 cm square journal, 0.74 MPa. Exact: f_c = 1.8660 sin(π 0.75/12) = 0.364035.
#[test]
fn sec_2_12_2_twelve_leg_example() {
    let fc = specific_capacity(12, 0.75, CoilArrangement::Independent).unwrap();
    assert!(close(fc, 0.364, 5e-4), "{fc}");
    assert!(close(
        fc,
        1.866_025_403_784_438_6 * (std::f64::consts::PI * 0.75 / 12.0).sin(),
        1e-9
    ));
    let area = required_journal_area(2000.0, fc, 1.6).unwrap();
    assert!(close(area * 1e4, 26.97, 0.01), "{}", area * 1e4); // exact 26.968 cm²
    assert!(close(area.sqrt() * 100.0, 5.19, 0.005));
    assert!(close(2000.0 / area / 1e6, 0.74, 0.005)); // 0.7416 MPa
}

/// A_g is the projected pole face d_j l_j sin(π f_i/n), not the printed cos(π f_i/n):
/// only sin reproduces f_c = 0.364, and only sin keeps f_c below the pressure bound
/// f_i/2 (as n → ∞ the printed cos would give f_c = α(n) → ∞).
#[test]
fn sec_2_12_2_pole_area_uses_sin_not_cos() {
    let alpha = capacity_factor(12, CoilArrangement::Independent)
        .unwrap()
        .alpha;
    let with_cos = alpha * (std::f64::consts::PI * 0.75 / 12.0).cos();
    assert!(
        close(with_cos, 1.8302, 1e-4),
        "printed formula would give {with_cos}, not 0.364"
    );
    for n in [8, 12, 16, 20, 40] {
        let fc = specific_capacity(n, 0.75, CoilArrangement::Independent).unwrap();
        assert!(fc < 0.375 && fc > 0.34, "{n}: {fc}");
    }
    let fc40 = specific_capacity(40, 0.5, CoilArrangement::Independent).unwrap();
    assert!(close(fc40, specific_capacity_limit(0.5).unwrap(), 2e-3));
}

/// Table 2.3 regenerated (values were held out; computed, 4 digits shown in the report).
#[test]
fn sec_2_12_2_table_2_3_generated() {
    let t = table_2_3().unwrap();
    assert_eq!(t.rows.len(), 12);
    assert_eq!(t.columns.len(), 4);
    let row = |n: usize| t.rows.iter().find(|r| r.n_poles == Some(n)).unwrap();
    assert!(close(row(3).values[0].unwrap(), 0.1875, 1e-6)); // 0.375 sin(π/6)
    assert!(row(3).values[2].is_none() && row(7).values[3].is_none());
    assert!(close(row(12).values[1].unwrap(), 0.364035, 1e-5));
    assert!(close(
        row(8).values[2].unwrap(),
        (22.5f64).to_radians().cos() * (std::f64::consts::PI / 16.0).sin(),
        1e-9
    ));
    let inf = t.rows.last().unwrap();
    assert_eq!(inf.n_poles, None);
    assert_eq!(
        inf.values,
        vec![Some(0.25), Some(0.375), Some(0.25), Some(0.375)]
    );
}

#[test]
fn sec_2_12_2_bad_iron_ratio_is_an_error() {
    for f in [0.0, 1.0, -0.2, 1.5, f64::NAN] {
        let e = specific_capacity(8, f, CoilArrangement::Independent).unwrap_err();
        assert!(e.to_string().contains("iron_ratio"), "{e}");
    }
    assert!(capacity_factor(7, CoilArrangement::HorseshoePaired).is_err());
    assert!(capacity_factor(2, CoilArrangement::Independent).is_err());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    /// f_c never exceeds the pressure bound f_i/2 … and grows with the iron ratio.
    #[test]
    fn specific_capacity_bounded(n in 3usize..=16, f in 0.05f64..0.95) {
        let fc = specific_capacity(n, f, CoilArrangement::Independent).unwrap();
        proptest::prop_assert!(fc > 0.0 && fc <= f / 2.0 + 1e-12);
    }
}

/// The capacity of the symmetric stator from the general solver of `ambkit-magnetics`,
/// round the full circle (72 directions, refined worst direction), in units of
/// `A_g B_sat² / μ0`.
fn actuator_alpha(n: usize, arr: CoilArrangement) -> (f64, bool) {
    use ambkit_magnetics::builders::{HeteropolarParams, heteropolar};
    use ambkit_magnetics::capacity::{
        CapacityMode, CapacityOptions, CapacityProblem, horseshoe_pairs,
    };
    let stator = heteropolar(&HeteropolarParams::symmetric(n, 0.0, 5e-4, 2e-4, 50.0)).unwrap();
    let mut opts = CapacityOptions::new(CapacityMode::Limiting, 1.5);
    if arr == CoilArrangement::HorseshoePaired {
        opts.coil_coupling = Some(horseshoe_pairs(n).unwrap());
    }
    let polar = CapacityProblem::new(&stator.network, None, &opts)
        .unwrap()
        .polar(72)
        .unwrap();
    (polar.alpha.unwrap(), polar.unproven == 0)
}

/// Acceptance (issue 12 items 1, 2): `capacity table` (the symmetry-domain search of
/// `capacity_factor`) equals `actuator capacity` (the full circle, another stator size,
/// saturation and turns) on the symmetric stators of 3 to 20 poles, independent and
/// horseshoe coils, to 1e-8 (each value is certified to 1e-9 of n times the largest
/// pole force, which is ~1e-8 of α for 20 poles); both proven. Among them the 5-pole stator, where the
/// separable dual is not tight (the old table printed that bound, 0.6545), and the 12- and
/// 20-pole horseshoe stators (the old search missed their worst direction).
#[test]
fn sec_2_12_2_table_equals_actuator_capacity_for_3_to_20_poles() {
    for n in 3..=20 {
        for arr in [
            CoilArrangement::Independent,
            CoilArrangement::HorseshoePaired,
        ] {
            if arr == CoilArrangement::HorseshoePaired && n % 2 == 1 {
                continue;
            }
            let f = capacity_factor(n, arr).unwrap();
            let (alpha, proven) = actuator_alpha(n, arr);
            assert!(f.proven && proven, "{n} {arr:?}");
            assert!(
                (f.alpha - alpha).abs() <= 1e-8 * alpha.max(1.0),
                "{n} {arr:?}: table {} vs actuator {alpha}",
                f.alpha
            );
            assert!(f.bound - f.alpha <= 1e-8 * f.alpha.max(1.0));
            assert!(f.alignment_residual < 1e-9);
        }
    }
    // The 5-pole value: 5/8 at a pole, the symmetric pattern b = (1, -0.809, 0.309,
    // 0.309, -0.809) (closed form: the pair densities solve conservation and
    // stationarity); the support-function bound the old table printed is 0.6545.
    let f5 = capacity_factor(5, CoilArrangement::Independent).unwrap();
    assert!(close(f5.alpha, 0.625, 1e-12), "{}", f5.alpha);
}

/// Issue 12 item 1: the horseshoe 12- and 20-leg capacity factors equal the support
/// function of the horseshoe force set at the between-pairs direction 3π/n (closed form:
/// pairs act as single poles at their centres with weight ½ (cos(θ_2m − ψ) +
/// cos(θ_2m+1 − ψ)), and by symmetry the perpendicular multiplier vanishes there, so the
/// capacity is the sum of the positive weights), and that direction is the worst. The old
/// search over [0, 2π/n] from pole 0 missed it and printed the independent-coil value
/// (12 legs: 1.8660, 11.5 % optimistic).
#[test]
fn sec_2_12_2_horseshoe_twelve_and_twenty_legs_at_three_pi_over_n() {
    for n in [12usize, 20] {
        let psi = 3.0 * std::f64::consts::PI / n as f64;
        let th = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / n as f64;
        let support: f64 = (0..n / 2)
            .map(|m| 0.5 * ((th(2 * m) - psi).cos() + (th(2 * m + 1) - psi).cos()))
            .filter(|w| *w > 0.0)
            .sum();
        let f = capacity_factor(n, CoilArrangement::HorseshoePaired).unwrap();
        assert!(f.proven);
        assert!(
            close(f.alpha, support, 1e-9),
            "{n}: {} vs {support}",
            f.alpha
        );
        // The worst direction is 3π/n up to the pairs' symmetry (rotations by 4π/n,
        // reflections through the pair bisectors).
        let period = 4.0 * std::f64::consts::PI / n as f64;
        let r = (f.worst_direction - psi).rem_euclid(period);
        assert!(
            r.min(period - r) < 1e-6,
            "{n}: worst at {}",
            f.worst_direction
        );
        let independent = capacity_factor(n, CoilArrangement::Independent).unwrap();
        assert!(
            independent.alpha > f.alpha * 1.03,
            "{n}: horseshoe is lower"
        );
    }
    let f12 = capacity_factor(12, CoilArrangement::HorseshoePaired).unwrap();
    assert!(close(f12.alpha, 1.673032607, 1e-8));
    assert!(close(1.866025404 / f12.alpha, 1.1154, 1e-4));
}

/// Erratum 39: the Table 2.3 cells the print is reported to get wrong (independent coils,
/// 3, 4, 5, 10 and 16 legs; the printed digits are held out in our copy), each computed
/// twice: by the certified general solver (`capacity_factor`) and by its closed form,
/// `f_c = α sin(π f_i / n)` with
/// - `α(3) = 3/8`: poles at 0 and ±120°, worst on a pole: `b = (1, −½, −½)` conserves flux
///   and pulls `1 + 2·¼·cos 120° = 3/4` of `A B²/(2μ0)`, i.e. `3/8` of `A B²/μ0`;
/// - `α(5) = 5/8` on a pole (the pattern `b = (1, −0.809, 0.309, 0.309, −0.809)`);
/// - `α(4m) = ½ Σ_{|θ_k| < 90°} cos θ_k` (4 legs: ½; 16 legs: 2.5136697);
/// - `α(10) = cos 18° + cos 54°` between poles (1.5388418).
#[test]
fn errata_39_table_2_3_cells_closed_forms() {
    let cos = |deg: f64| deg.to_radians().cos();
    let four_m = |n: usize| {
        0.5 * (0..n)
            .map(|k| 360.0 * k as f64 / n as f64)
            .map(|t| if t > 180.0 { t - 360.0 } else { t })
            .filter(|t| t.abs() < 90.0 - 1e-9)
            .map(cos)
            .sum::<f64>()
    };
    let cases = [
        (3usize, 3.0 / 8.0),
        (4, four_m(4)),
        (5, 5.0 / 8.0),
        (10, cos(18.0) + cos(54.0)),
        (16, four_m(16)),
    ];
    assert!(close(four_m(4), 0.5, 1e-15));
    assert!(close(four_m(16), 2.513669746, 1e-9));
    for (n, alpha) in cases {
        let f = capacity_factor(n, CoilArrangement::Independent).unwrap();
        assert!(f.proven, "{n}");
        assert!(close(f.alpha, alpha, 1e-9), "{n}: {} vs {alpha}", f.alpha);
        for fi in [0.5, 0.75] {
            let fc = specific_capacity(n, fi, CoilArrangement::Independent).unwrap();
            let want = alpha * (std::f64::consts::PI * fi / n as f64).sin();
            assert!(close(fc, want, 1e-9), "{n} {fi}: {fc} vs {want}");
        }
    }
}
