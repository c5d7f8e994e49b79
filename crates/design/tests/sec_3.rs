//! Spec chapter 3: coil size (3.1-3.2) and the six-pole bearing (3.6).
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

fn six_pole(b_bias: f64) -> (CoilFactors, CoilSizing) {
    let scaling = BiasScaling::from_bias_density(b_bias, 0.2e-3, 0.001, 3.0).unwrap();
    let f = coil_factors(&SelectionLaw::six_pole_example(), &scaling).unwrap();
    let load = LoadCase {
        static_x: 0.0,
        static_y: 200.0,
        sinusoidal_x: 75.0,
        sinusoidal_y: 75.0,
    };
    let s = size_coils(&f, &load, &CoilLimits::default()).unwrap();
    (f, s)
}

/// 3.2 factors: 𝓘_b = 159.15 B_b (±1), 𝓘_x, 𝓘_y = 1/(15.0 B_b) (…); tolerance 0.01 %.
#[test]
fn sec_3_2_factors() {
    for bb in [0.6, 0.3] {
        let (f, _) = six_pole(bb);
        assert!(close(f.bias[0] / bb, 159.15, 0.01), "{}", f.bias[0] / bb);
        assert!(close(f.bias[1] / bb, -159.15, 0.01));
        assert!(close(f.y[0] * 15.0 * bb, 1.0, 1e-12));
        assert!(close(f.x[1] * 15.0 * bb, 0.866, 1e-12));
        assert!(close(f.y[2] * 15.0 * bb, -0.5, 1e-12));
    }
}

/// 3.2 per-coil RMS ampere-turns and areas (Table 3.1 was held out: computed here).
/// Worst coil: about 0.4 cm² at 0.6 T and 0.31 cm² at 0.3 T (printed); exact
/// 0.39284 and 0.30981 cm² (coils 1 and 4 carry the static y load). Tolerance 1e-4 cm².
#[test]
fn sec_3_2_rms_ampere_turns_and_areas() {
    let (_, s6) = six_pole(0.6);
    let (_, s3) = six_pole(0.3);
    assert_eq!(s6.worst_coil, 0);
    assert!(
        close(s6.worst_area * 1e4, 0.39284, 1e-4),
        "{}",
        s6.worst_area * 1e4
    );
    assert!(
        close(s3.worst_area * 1e4, 0.30981, 1e-4),
        "{}",
        s3.worst_area * 1e4
    );
    assert!(close(s6.worst_area * 1e4, 0.4, 0.01) && close(s3.worst_area * 1e4, 0.31, 0.005));
    // coil 1 at 0.6 T: sqrt((95.493 + 200/9)² + ½(75/9)²) = 117.862 A-turns
    assert!(
        close(s6.rms_ampere_turns[0], 117.862, 1e-3),
        "{}",
        s6.rms_ampere_turns[0]
    );
    // every area is the RMS ampere-turns over k_cu J = 0.5 × 600 A/cm²
    for (a, ni) in s6.areas.iter().zip(&s6.rms_ampere_turns) {
        assert!(close(*a, ni / 3.0e6, 1e-15));
    }
    assert_eq!(
        s6.rms_currents(100.0).unwrap()[0],
        s6.rms_ampere_turns[0] / 100.0
    );
}

/// Spec Table 3.1 (held out in our copy: derived here) through the general
/// [`coil_sizing_table`]: per-coil RMS ampere-turns and areas of the six-pole example
/// at B_b = 0.6 T and 0.3 T. Second method: each coil by hand from 3.2's closed forms
/// `𝓘_b = ±B_b g0/μ0`, `𝓘_x, 𝓘_y = C/(15 B_b)` (N/K_i = g0/(3 A_g B_b)). The text
/// gives no number of turns, so the RMS-current column exists only with `turns`
/// (here 100, to show it is `|N I|/N`). Tolerance 1e-4 A-turns and 1e-6 cm².
///
/// | coil | 0.6 T: A-turns | cm² | 0.3 T: A-turns | cm² |
/// |---|---|---|---|---|
/// | 1 | 117.8626 | 0.392875 | 92.9411 | 0.309804 |
/// | 2 | 106.7668 | 0.355889 | 70.9542 | 0.236514 |
/// | 3 | 84.5873 | 0.281958 | 28.1135 | 0.093712 |
/// | 4 | 73.5073 | 0.245024 | 12.2390 | 0.040797 |
/// | 5 | 84.5873 | 0.281958 | 28.1135 | 0.093712 |
/// | 6 | 106.7668 | 0.355889 | 70.9542 | 0.236514 |
#[test]
fn sec_3_2_table_3_1_coil_sizing_table() {
    let case = CoilSizingCase::section_3_2();
    let table = coil_sizing_table(&case, &[0.6, 0.3]).unwrap();
    let want = [
        (
            0.6,
            [117.8626, 106.7668, 84.5873, 73.5073, 84.5873, 106.7668],
            [0.392875, 0.355889, 0.281958, 0.245024, 0.281958, 0.355889],
        ),
        (
            0.3,
            [92.9411, 70.9542, 28.1135, 12.2390, 28.1135, 70.9542],
            [0.309804, 0.236514, 0.093712, 0.040797, 0.093712, 0.236514],
        ),
    ];
    assert_eq!(table.len(), 2);
    for (col, (bb, ni, area)) in table.iter().zip(want) {
        assert_eq!(col.bias_density, bb);
        assert!(col.rms_currents.is_none());
        for j in 0..6 {
            assert!(
                close(col.sizing.rms_ampere_turns[j], ni[j], 1e-4),
                "{bb} T coil {}: {}",
                j + 1,
                col.sizing.rms_ampere_turns[j]
            );
            assert!(close(col.sizing.areas[j] * 1e4, area[j], 1e-6));
            // by hand: mean = 𝓘_b + 𝓘_y f_y0, ripple ½(𝓘_x f_xs)² + ½(𝓘_y f_ys)²
            let [cx, cy, cb] = SelectionLaw::six_pole_example().rows[j];
            let ib = cb * bb * 0.2e-3 / MU0;
            let (ix, iy) = (cx / (15.0 * bb), cy / (15.0 * bb));
            let mean = ib + iy * 200.0;
            let hand = (mean * mean + 0.5 * (ix * 75.0).powi(2) + 0.5 * (iy * 75.0).powi(2)).sqrt();
            assert!(close(col.sizing.rms_ampere_turns[j], hand, 1e-9));
        }
        assert_eq!(col.sizing.worst_coil, 0);
    }
    // the text: "about 0.4 cm²" at 0.6 T and "about 0.31 cm²" at 0.3 T
    assert!(close(table[0].sizing.worst_area * 1e4, 0.4, 0.01));
    assert!(close(table[1].sizing.worst_area * 1e4, 0.31, 0.005));
    let with_turns = CoilSizingCase {
        turns: Some(100.0),
        ..case.clone()
    };
    let col = size_coils_at_bias(&with_turns, 0.6).unwrap();
    let amps = col.rms_currents.unwrap();
    assert!(close(amps[0], 1.178626, 1e-6));
    assert!(coil_sizing_table(&case, &[]).is_err());
    assert!(size_coils_at_bias(&case, 0.0).is_err());
}

fn sec_3_6_params() -> StatorParams {
    let ag = required_gap_area(
        500.0,
        (60f64.to_radians().sin() + 120f64.to_radians().sin()) / 2.0,
        1.2,
    )
    .unwrap();
    StatorParams {
        n_poles: 6,
        iron_ratio: 0.6,
        gap: 0.2e-3,
        shaft_radius: 0.02,
        flux_splitting: 0.5,
        gap_area: ag,
    }
}

/// 3.6: A_g = 0.000504 m², r_j >= 2.9 cm, w = 1.87 cm, l = 2.70 cm (r_j = 3.0 cm chosen).
/// Exact: A_g = 5.0383e-4 m², r_j,min = 2.9034 cm, w = 1.8665 cm, l = 2.6994 cm.
#[test]
fn sec_3_6_gap_area_journal_pole() {
    let p = sec_3_6_params();
    assert!(close(p.gap_area, 0.000504, 1e-6));
    // the worst direction of the six-pole stator is the bisector: α = sin 60° = 0.866
    let alpha = capacity_factor(6, CoilArrangement::Independent)
        .unwrap()
        .alpha;
    assert!(close(
        required_gap_area(500.0, alpha, 1.2).unwrap(),
        p.gap_area,
        1e-12
    ));
    assert!(close(min_journal_radius(&p).unwrap() * 100.0, 2.9034, 1e-4));
    let g = pole_geometry(&p, Some(0.03)).unwrap();
    assert!(close(g.pole_width * 100.0, 1.87, 0.005));
    assert!(close(g.axial_length * 100.0, 2.70, 0.005));
    assert!(pole_geometry(&p, Some(0.028)).is_err());
}

/// 3.6 coil space: printed r_c = 4.21 cm, r_s = 5.14 cm for a fully packed coil of
/// A_v = 0.4 cm². The printed A_v formula gives r_c = 3.7813 cm (and r_s = 4.7146 cm)
/// for 0.4 cm²; r_c = 4.21 cm holds 0.8968 cm² (2.24 A_c). Exact values asserted (1e-4 cm).
#[test]
fn sec_3_6_coil_space_and_outer_radius() {
    let p = sec_3_6_params();
    let g = pole_geometry(&p, Some(0.03)).unwrap();
    let rc = coil_space_radius(CoilPacking::FullyPacked, 6, &g, 0.4e-4).unwrap();
    assert!(close(rc * 100.0, 3.7813, 1e-4), "{}", rc * 100.0);
    assert!(close(
        available_coil_area(CoilPacking::FullyPacked, 6, &g, rc).unwrap(),
        0.4e-4,
        1e-12
    ));
    let rs = outer_radius(rc, 0.5, g.pole_width).unwrap();
    assert!(close(rs * 100.0, 4.7146, 1e-4), "{}", rs * 100.0);
    // the printed 4.21 cm: area it actually holds, and r_s = r_c + γw = 5.14 cm
    let a421 = available_coil_area(CoilPacking::FullyPacked, 6, &g, 0.0421).unwrap();
    assert!(close(a421 * 1e4, 0.8968, 1e-4), "{}", a421 * 1e4);
    assert!(close(
        outer_radius(0.0421, 0.5, g.pole_width).unwrap() * 100.0,
        5.14,
        0.005
    ));
}

/// Table 3.3 leakage rule 2π(r_j + g)(1 − f_i) > 3g: f_i = 0.6 is far inside it at 3.6.
#[test]
fn sec_3_4_leakage_rule() {
    let lim = leakage_iron_ratio_limit(0.03, 0.2e-3).unwrap();
    assert!(close(
        lim,
        1.0 - 0.6e-3 / (2.0 * std::f64::consts::PI * 0.0302),
        1e-15
    ));
    assert!(0.6 < lim);
}

#[test]
fn sec_3_4_bad_geometry_inputs() {
    let mut p = sec_3_6_params();
    p.iron_ratio = 1.0;
    assert!(
        min_journal_radius(&p)
            .unwrap_err()
            .to_string()
            .contains("iron_ratio")
    );
    p.iron_ratio = 0.6;
    p.flux_splitting = 0.0;
    assert!(
        min_journal_radius(&p)
            .unwrap_err()
            .to_string()
            .contains("flux_splitting")
    );
}

/// 3.6 as one call of the chapter-3 sequence (`size_stator`): six independent poles,
/// f_i = 0.6, γ = 0.5, B_sat = 1.2 T, g = 0.2 mm, r_r = 2 cm, r_j chosen 3.0 cm, a fully
/// packed coil of A_c = 0.4 cm². Same exact values as the step-by-step tests above
/// (A_g 5.0383e-4 m², w 1.8665 cm, l 2.6994 cm, r_c 3.7813 cm, r_s 4.7146 cm; printed
/// 0.000504, 1.87, 2.70, 4.21, 5.14: errata 22). Tolerance 1e-4 cm.
#[test]
fn sec_3_6_size_stator_sequence() {
    use ambkit_design::{DesignChoices, IronRatioChoice, StatorRequirements, size_stator};
    let mut c = DesignChoices::section_5_3();
    c.n_poles = 6;
    c.arrangement = CoilArrangement::Independent;
    c.saturation = 1.2;
    c.flux_splitting = 0.5;
    c.iron_ratio = IronRatioChoice::Fixed(0.6);
    c.journal_radius = Some(0.03);
    c.coil_packing = CoilPacking::FullyPacked;
    let req = StatorRequirements {
        peak_force: 500.0,
        gap: 0.2e-3,
        shaft_radius: 0.02,
        max_speed: 0.0,
        coil_area: 0.4e-4,
    };
    let s = size_stator(&req, &c).unwrap();
    assert!(close(s.gap_area * 1e4, 5.0383, 1e-4), "{}", s.gap_area);
    assert!(close(s.pole.journal_radius, 0.03, 1e-15));
    assert!(
        close(s.pole.pole_width * 100.0, 1.8665, 1e-4),
        "{:?}",
        s.pole
    );
    assert!(
        close(s.pole.axial_length * 100.0, 2.6994, 1e-4),
        "{:?}",
        s.pole
    );
    assert!(close(s.coil_radius * 100.0, 3.7813, 1e-4));
    assert!(close(s.outer_radius * 100.0, 4.7146, 1e-4));
    assert!(s.iron_ratio < s.leakage_iron_ratio_limit);
    // A journal below the back-iron minimum (2.9034 cm) is refused.
    c.journal_radius = Some(0.028);
    assert!(size_stator(&req, &c).is_err());
}
