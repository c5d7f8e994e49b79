//! Spec chapter 5: the design sequence (5.2), revisited (5.3), iteration (5.4), 5.5.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests"
)]

use ambkit_design::*;
use std::f64::consts::PI;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn req() -> Requirements {
    Requirements {
        peak_force: 6500.0,
        rms_force: 3500.0,
        slew_rate: 5.0e6,
        gap: 0.6e-3,
        shaft_radius: 0.05,
        max_speed: 8000.0 * 2.0 * PI / 60.0,
    }
}

fn catalog() -> AmplifierCatalog {
    AmplifierCatalog::advanced_motion_controls()
}

/// 5.2 (γ = 0.5, 8 poles, quadrant horseshoes, f_i = 0.35): r_j = 5.803, w = 1.607 cm.
/// The text prints A_g = 1.85e-3 m² but its own formula gives 1.8267e-3 m² (1.848 is the
/// sum Σ cos of 5.3.1, not A_g); so l = 11.369 cm exact (printed 11.514 from 1.85e-3),
/// K_i/(N² I_b) = 2.3564e-2 (printed 2.38e-2), K_x/(N² I_b²) = 36.28 (36.7),
/// L/N² = 7.652 µH (7.75), kVA = 1.6236 x ratio (1.63), N I_sat = 1050.4 A-turns.
/// With the 4 kVA 50A8: N I_b = 426.36 A-turns (printed 427), I_b = 0.406 I_sat (0.41).
/// The exact square journal at γ = 0.5 is f_i = 0.34451. Tolerances as written.
#[test]
fn sec_5_2_eight_pole_first_pass() {
    let mut ch = DesignChoices::section_5_3();
    ch.flux_splitting = 0.5;
    ch.iron_ratio = IronRatioChoice::Fixed(0.35);
    ch.amplifier = AmplifierChoice::Named("50A8".into());
    let d = design(&req(), &ch, &catalog()).unwrap();
    assert!(close(d.stator.gap_area, 1.82668e-3, 1e-8));
    assert!(close(d.pole.journal_radius * 100.0, 5.803, 5e-4));
    assert!(close(d.pole.pole_width * 100.0, 1.607, 5e-4));
    assert!(close(d.pole.axial_length * 100.0, 11.369, 1e-3)); // printed 11.514
    assert!(close(
        d.pole.axial_length * d.pole.pole_width,
        d.stator.gap_area,
        1e-15
    ));
    assert!(close(d.stator.gain, 2.3564e-2, 1e-6)); // printed 2.38e-2
    assert!(close(d.stator.stiffness, 36.284, 1e-3)); // printed 36.7
    assert!(close(d.stator.inductance * 1e6, 7.6516, 1e-4)); // printed 7.75
    assert!(close(d.stator.saturation_ampere_turns, 1050.42, 0.01)); // printed 1050
    assert!(close(d.unit_kva, 1.6236, 1e-4)); // printed 1.63
    assert!(close(d.bias_ampere_turns, 426.36, 0.01)); // printed 427
    assert!(close(d.amplifier.bias_ratio, 0.4059, 1e-4)); // printed 0.41
    ch.iron_ratio = IronRatioChoice::SquareJournal;
    let sq = design(&req(), &ch, &catalog()).unwrap();
    assert!(close(sq.iron_ratio, 0.34451, 1e-5));
    assert!(close(
        sq.pole.axial_length,
        2.0 * sq.pole.journal_radius,
        1e-12
    ));
}

/// 5.3 (γ = 1, 8 poles, quadrant horseshoes) at the printed f_i = 0.28:
/// r_j = 6.4228 cm, w = 1.4228 cm, l = 12.838 cm (printed 12.841), K_i/(N²I_b) = 2.356e-2,
/// K_x/(N²I_b²) = 36.28 (36.3), L/N² = 7.652 µH (7.65), 1050.4 A-turns, kVA 1.6236 x ratio
/// (1.62), I_b = 0.36690 I_sat (0.367), 4.4252 kVA (4.42), 25A20 (cheapest feasible),
/// N = 42.017 -> 42, I_b = 9.1762 A (printed 9.175 = 0.367 x 25), I_p,RMS = 9.1762 A (9.179;
/// at the linearity bias I_p,RMS = I_b exactly), 545.04 A-turns (545), A_c = 1.8168 cm² (1.82),
/// r_c = 7.4032 cm (printed 7.405, from A_c rounded to 1.82), r_s = 8.8260 cm (8.828).
#[test]
fn sec_5_3_revisited_eight_pole() {
    let mut ch = DesignChoices::section_5_3();
    ch.iron_ratio = IronRatioChoice::Fixed(0.28);
    let d = design(&req(), &ch, &catalog()).unwrap();
    assert!(close(d.pole.journal_radius * 100.0, 6.4228, 1e-4));
    assert!(close(d.pole.pole_width * 100.0, 1.4228, 1e-4));
    assert!(
        close(d.pole.axial_length * 100.0, 12.838, 1e-3),
        "{}",
        d.pole.axial_length
    );
    assert!(close(d.stator.gain, 2.356e-2, 1e-5));
    assert!(close(d.stator.stiffness, 36.3, 0.05));
    assert!(close(d.stator.inductance * 1e6, 7.65, 0.005));
    assert!(close(d.unit_kva, 1.62, 0.005));
    assert!(close(d.linear_bias_ratio, 0.367, 5e-4));
    assert!(close(d.required_kva, 4.4252, 1e-4)); // printed 4.42
    assert_eq!(d.amplifier.amplifier.model, "25A20");
    assert!(close(d.amplifier.slew_bias_ratio, 0.3247, 1e-4)); // printed 0.324
    assert!(close(d.turns_exact, 42.017, 1e-3));
    assert_eq!(d.turns, 42.0);
    assert!(close(d.bias_current, 9.1762, 1e-4)); // printed 9.175
    assert!(close(d.rms_perturbation_current, d.bias_current, 1e-9)); // printed 9.179
    assert!(close(d.rms_ampere_turns, 545.04, 0.01));
    assert!(close(d.coil_area * 1e4, 1.8168, 1e-4));
    // printed 7.405 / 8.828 come from the rounded A_c = 1.82 cm²; exact A_c gives:
    assert!(
        close(d.coil_radius * 100.0, 7.4032, 1e-4),
        "{}",
        d.coil_radius * 100.0
    );
    assert!(
        close(d.outer_radius * 100.0, 8.8260, 1e-4),
        "{}",
        d.outer_radius * 100.0
    );
    let rounded = coil_space_radius(CoilPacking::Removable, 8, &d.pole, 1.82e-4).unwrap();
    assert!(close(rounded * 100.0, 7.405, 5e-4));
    assert!(close(
        outer_radius(rounded, 1.0, d.pole.pole_width).unwrap() * 100.0,
        8.828,
        5e-4
    ));
    // hoop stress / DN: far inside limits (surface speed Ω r_j = 53.8 m/s)
    assert!(d.journal_speed.within_limits);
    assert!(close(d.journal_speed.surface_speed, 53.81, 0.01));
}

/// 5.3.6 completed design (held out in the text; computed with densities 8120 kg/m³
/// iron and journal, 8960 kg/m³ copper, copper factor 0.5, turn length 2(l + w + t),
/// end turns t = A_c/(r_c − r_p) on each side). Exact square journal f_i = 0.27991.
/// Tolerance 1e-3 relative.
#[test]
fn sec_5_3_completed_design_weights() {
    let d = design(&req(), &DesignChoices::section_5_3(), &catalog()).unwrap();
    assert!(close(d.iron_ratio, 0.279908, 1e-6));
    let m = d.mass;
    let rel = |a: f64, b: f64| ((a - b) / b).abs() < 1e-3;
    assert!(rel(m.stator_iron, 8.6538), "{}", m.stator_iron);
    assert!(rel(m.coils, 2.1150), "{}", m.coils);
    assert!(rel(m.journal, 5.3225), "{}", m.journal);
    assert!(rel(m.total, 16.091), "{}", m.total);
    assert!(
        rel(m.capacity_per_weight, 41.191),
        "{}",
        m.capacity_per_weight
    );
    assert!(rel(m.volume, 4.1083e-3), "{}", m.volume);
    assert!(rel(m.axial_length, 0.16792), "{}", m.axial_length);
}

/// Text uses |df/dt| = 5e6 N/s, though 5.3 says the slew is f_max Ω_max = 5.445e6 N/s.
/// With the latter: 1.7682 x ratio, 4.8194 kVA: the pick is still 25A20.
#[test]
fn sec_5_3_full_capacity_slew_variant() {
    let mut r = req();
    r.slew_rate = r.full_capacity_slew_rate();
    assert!(close(r.slew_rate, 5.4454e6, 100.0));
    let d = design(&r, &DesignChoices::section_5_3(), &catalog()).unwrap();
    assert!(close(d.unit_kva, 1.7682, 1e-4));
    assert!(close(d.required_kva, 4.8194, 1e-3));
    assert_eq!(d.amplifier.amplifier.model, "25A20");
}

/// 5.4: twelve independent poles, γ = 0.5, square journal: f_i = 0.29134 (printed 0.29),
/// r_j = 5.4174 cm (5.417), w = 0.8347 cm (0.835), l = 10.835 cm (10.836),
/// A_g = 0.9044e-3 m², K_i/(N²I_b) = 2.356e-2 (the printed formula's "2 sin² 30°" must
/// read 2 cos 60° to give it), K_x/(N²I_b²) = 31.57, L/N² = 1.894 µH (1.89),
/// kVA 0.40192 x ratio (0.4011), 1.0955 kVA (1.09), 12A8 (cheapest feasible: its 0.96 kVA
/// needs bias 0.4187 <= 0.5), N = 87.535 -> 88, N I_b = 439.78 A-t (438.7 with 1050 and
/// 0.4011), I_b = 4.9975 A (4.99), I_p,RMS = 3.8380 A (3.84), 554.51 A-t (554),
/// A_c = 1.8484 cm² (1.85), r_c = 7.2372 cm (7.239), r_s = 7.6546 cm (7.656).
#[test]
fn sec_5_4_twelve_pole_iteration() {
    let mut ch = DesignChoices::section_5_3();
    ch.n_poles = 12;
    ch.arrangement = CoilArrangement::Independent;
    ch.flux_splitting = 0.5;
    let d = design(&req(), &ch, &catalog()).unwrap();
    assert!(close(d.iron_ratio, 0.29134, 1e-5));
    assert!(close(d.stator.gap_area * 1e3, 0.9044, 1e-4));
    assert!(close(d.pole.journal_radius * 100.0, 5.4174, 1e-4));
    assert!(close(d.pole.pole_width * 100.0, 0.8347, 1e-4));
    assert!(close(d.pole.axial_length * 100.0, 10.835, 1e-3));
    assert!(close(d.stator.gain, 2.356e-2, 1e-5));
    assert!(close(d.stator.stiffness, 31.57, 0.005));
    assert!(close(d.stator.inductance * 1e6, 1.8942, 1e-4));
    assert!(close(d.unit_kva, 0.40192, 1e-5));
    assert!(close(d.required_kva, 1.0955, 1e-4));
    assert_eq!(d.amplifier.amplifier.model, "12A8");
    assert!(close(d.turns_exact, 87.535, 1e-3));
    assert_eq!(d.turns, 88.0);
    assert!(close(d.bias_ampere_turns, 439.78, 0.01));
    assert!(close(d.bias_current, 4.9975, 1e-4));
    assert!(close(d.rms_perturbation_current, 3.8380, 1e-4));
    assert!(close(d.rms_ampere_turns, 554.51, 0.01));
    assert!(close(d.coil_area * 1e4, 1.8484, 1e-4));
    assert!(close(d.coil_radius * 100.0, 7.2372, 1e-4));
    assert!(close(d.outer_radius * 100.0, 7.6546, 1e-4));
    // 5.4.2 total kVA: 4 x 4.4252 = 17.70 (printed 17.68) vs 12 x 1.0955 = 13.15 (13.12)
    assert!(close(12.0 * d.required_kva, 13.145, 1e-3));
}

/// 5.5: r_j/r_r = (1 + 2γ (g/r_r) s)/(1 − 2γ s) is what [`min_journal_radius`] computes.
#[test]
fn sec_5_5_iron_ratio_effect_on_journal_radius() {
    for (n, gamma, gr, fi) in [
        (8, 1.0, 0.01, 0.3),
        (12, 0.5, 0.1, 0.7),
        (4, 0.5, 0.001, 0.5),
    ] {
        let p = StatorParams {
            n_poles: n,
            iron_ratio: fi,
            gap: gr * 0.05,
            shaft_radius: 0.05,
            flux_splitting: gamma,
            gap_area: 1e-3,
        };
        let s = (PI * fi / n as f64).sin();
        let want = (1.0 + 2.0 * gamma * gr * s) / (1.0 - 2.0 * gamma * s);
        assert!(close(min_journal_radius(&p).unwrap() / 0.05, want, 1e-12));
    }
}

#[test]
fn sec_5_1_bad_catalogs_and_requirements() {
    assert_eq!(
        AmplifierCatalog::new(vec![]).unwrap_err(),
        DesignError::EmptyCatalog
    );
    let empty = AmplifierCatalog { amplifiers: vec![] };
    assert_eq!(
        design(&req(), &DesignChoices::section_5_3(), &empty).unwrap_err(),
        DesignError::EmptyCatalog
    );
    let small =
        AmplifierCatalog::from_csv("model,I,V,cost\n5A5, 5, 50, 198\n10A8,10,80,295\n").unwrap();
    let e = design(&req(), &DesignChoices::section_5_3(), &small).unwrap_err();
    match &e {
        DesignError::NoFeasibleAmplifier {
            required_kva_at_max_bias,
            largest_kva,
            ..
        } => {
            assert!(close(*required_kva_at_max_bias, 3.2472, 1e-4));
            assert!(close(*largest_kva, 0.8, 1e-12));
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("biasing ratio"), "{e}");
    let mut ch = DesignChoices::section_5_3();
    ch.amplifier = AmplifierChoice::Named("10A8".into());
    assert!(matches!(
        design(&req(), &ch, &catalog()).unwrap_err(),
        DesignError::AmplifierTooSmall { .. }
    ));
    ch.amplifier = AmplifierChoice::Named("nope".into());
    assert!(matches!(
        design(&req(), &ch, &catalog()).unwrap_err(),
        DesignError::UnknownAmplifier { .. }
    ));
    assert!(AmplifierCatalog::from_csv("x,1,2\n").is_err());
    let mut ch = DesignChoices::section_5_3();
    ch.iron_ratio = IronRatioChoice::Fixed(1.2);
    assert!(
        design(&req(), &ch, &catalog())
            .unwrap_err()
            .to_string()
            .contains("iron_ratio")
    );
}

/// Biasing ratio from linearity: f_lin/f_max = (2 I_b/I_sat)², 0.538 -> 0.367.
#[test]
fn sec_5_3_3_linearity_bias_ratio() {
    assert!(close(
        linear_bias_ratio(3500.0 / 6500.0).unwrap(),
        0.36690,
        1e-5
    ));
    assert!(close(linear_bias_ratio(1.0).unwrap(), 0.5, 1e-15));
    assert!(linear_bias_ratio(0.0).is_err());
}
