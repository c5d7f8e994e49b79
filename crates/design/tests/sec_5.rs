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

/// 5.3.6 completed design (the text's breakdown is held out in our copy; its total
/// weight 16.57 kg and volume 1135 cm³ are quoted in issue 12). Densities 8120 kg/m³ iron
/// and journal, 8960 kg/m³ copper, copper factor 0.5, exact square journal
/// f_i = 0.27991, coil sides t = A_c/(r_c − r_p) = 1.9739 cm on each flank of the pole
/// and as end turns beyond each end of the iron.
///
/// Mean turn (issue 12 item 5): the turn through the coil-side centres of a coil of
/// thickness t wrapped round a w × ℓ pole is the rectangle (w + t) × (ℓ + t), so
/// l_turn = 2(ℓ + w + 2t) = 36.422 cm. Before the fix ambkit used 2(ℓ + w + t)
/// = 32.474 cm: coils 2.1150 kg, total 16.091 kg, capacity/weight 41.191. After:
/// coils 2.3720 kg, total 16.348 kg, capacity/weight 40.543. Volume π r_s²(ℓ + 2t)
/// = 4108.3 cm³ and package length 16.792 cm are unchanged. Tolerance 1e-4 relative.
#[test]
fn sec_5_3_6_completed_design_weights() {
    let d = design(&req(), &DesignChoices::section_5_3(), &catalog()).unwrap();
    assert!(close(d.iron_ratio, 0.279908, 1e-6));
    let m = d.mass;
    let rel = |a: f64, b: f64| ((a - b) / b).abs() < 1e-4;
    let (l, w, rp) = (d.pole.axial_length, d.pole.pole_width, d.pole.pole_radius);
    let t = d.coil_area / (d.coil_radius - rp);
    assert!(rel(t, 1.97392e-2), "{t}");
    assert!(rel(m.stator_iron, 8.65378), "{}", m.stator_iron);
    assert!(rel(m.coils, 2.37201), "{}", m.coils);
    assert!(rel(m.journal, 5.32252), "{}", m.journal);
    assert!(rel(m.total, 16.3483), "{}", m.total);
    assert!(
        rel(m.capacity_per_weight, 40.5434),
        "{}",
        m.capacity_per_weight
    );
    assert!(rel(m.volume, 4.10828e-3), "{}", m.volume);
    assert!(rel(m.axial_length, 0.167922), "{}", m.axial_length);
    // Before the fix: the same coil swept along 2(ℓ + w + t) (the old pinned numbers).
    let copper_per_metre = 8.0 * 0.5 * 8960.0 * d.coil_area;
    let old_coils = copper_per_metre * 2.0 * (l + w + t);
    assert!(rel(old_coils, 2.11496), "{old_coils}");
    let old_total = m.stator_iron + old_coils + m.journal;
    assert!(rel(old_total, 16.0912), "{old_total}");
    assert!(rel(6500.0 / (old_total * 9.80665), 41.1911));
    // Second method for the copper: the winding is a rectangular frame of radial
    // height h = r_c − r_p round the pole, outer box (w + 2t) × (ℓ + 2t) less the
    // pole's w × ℓ, so its volume is h((w + 2t)(ℓ + 2t) − w ℓ) = A_c 2(ℓ + w + 2t)
    // exactly; 2(ℓ + w + t) misses 2 h t² per coil (half the four corner blocks).
    let h = d.coil_radius - rp;
    let frame = h * ((w + 2.0 * t) * (l + 2.0 * t) - w * l);
    assert!(close(m.coils, 8.0 * 0.5 * 8960.0 * frame, 1e-12));
    assert!(close(
        m.coils - old_coils,
        8.0 * 0.5 * 8960.0 * 2.0 * h * t * t,
        1e-12
    ));
    // Second method for the stator iron: count the cross-section on a fine grid
    // (back-iron ring r_c..r_s plus 8 rectangular poles w wide from r_p to r_c).
    let (rc, rs) = (d.coil_radius, d.outer_radius);
    let cells = 1600;
    let step = 2.0 * rs / cells as f64;
    let mut inside = 0usize;
    for i in 0..cells {
        for j in 0..cells {
            let (x, y) = (-rs + (i as f64 + 0.5) * step, -rs + (j as f64 + 0.5) * step);
            let r = x.hypot(y);
            let ring = (rc..=rs).contains(&r);
            let pole = (rp..rc).contains(&r)
                && (0..8).any(|k| {
                    let a = k as f64 * PI / 4.0 + PI / 8.0;
                    let along = x * a.cos() + y * a.sin();
                    let across = -x * a.sin() + y * a.cos();
                    along > 0.0 && across.abs() <= w / 2.0
                });
            if ring || pole {
                inside += 1;
            }
        }
    }
    let grid_iron = 8120.0 * inside as f64 * step * step * l;
    assert!(
        (grid_iron / m.stator_iron - 1.0).abs() < 2e-3,
        "grid {grid_iron} vs {}",
        m.stator_iron
    );
}

/// 5.3.6 against the print (errata 37 and 38). The text prints a total weight of
/// 16.57 kg and a total volume of 1135 cm³ (issue 12; the breakdown is held out).
///
/// Weight: ambkit's 16.348 kg is 1.3 % lower. The print states neither its densities
/// nor its turn model; with ambkit's iron and journal its total needs a copper mean
/// turn of 39.83 cm, inside the coil's own bounds (inner turn 2(ℓ + w) = 28.53 cm,
/// outer turn 2(ℓ + w + 4t) = 44.32 cm) but 9 % beyond the centre line: a model
/// difference, not an arithmetic one. Asserted: both totals, the implied turn and
/// the bounds (1e-4 relative).
///
/// Volume: 1135 cm³ cannot be the bearing's volume. From printed numbers alone, the
/// envelope holds the stator over its iron length, π r_s² ℓ = π 8.828² 12.841 =
/// 3143.9 cm³, and 16.57 kg of material no denser than copper (8960 kg/m³) fills at
/// least 1849.3 cm³: both exceed 1135. ambkit's envelope π r_s²(ℓ + 2t) = 4108.3 cm³,
/// and no sum of the bearing's parts (stator iron 1065.7, journal 655.5, copper
/// 264.7, winding 529.5 cm³) comes within 4 % of 1135 (brute force over the subsets).
#[test]
fn sec_5_3_6_print_weight_and_volume_differences() {
    let d = design(&req(), &DesignChoices::section_5_3(), &catalog()).unwrap();
    let m = d.mass;
    let rel = |a: f64, b: f64, tol: f64| ((a - b) / b).abs() < tol;
    let (printed_total, printed_volume) = (16.57, 1135e-6);
    assert!(rel(m.total, 16.3483, 1e-4));
    assert!(rel(printed_total / m.total - 1.0, 0.013563, 1e-2));
    let (l, w, rp) = (d.pole.axial_length, d.pole.pole_width, d.pole.pole_radius);
    let t = d.coil_area / (d.coil_radius - rp);
    let copper_per_metre = 8.0 * 0.5 * 8960.0 * d.coil_area;
    let implied_turn = (printed_total - m.stator_iron - m.journal) / copper_per_metre;
    assert!(rel(implied_turn, 0.398333, 1e-4), "{implied_turn}");
    let (inner, centre, outer) = (
        2.0 * (l + w),
        2.0 * (l + w + 2.0 * t),
        2.0 * (l + w + 4.0 * t),
    );
    assert!(rel(inner, 0.285330, 1e-4) && rel(outer, 0.443243, 1e-4));
    assert!(inner < implied_turn && implied_turn < outer);
    assert!(rel(implied_turn / centre - 1.0, 0.0937, 1e-2));
    // Volume: bounds from printed numbers only.
    let cylinder = PI * 0.08828f64.powi(2) * 0.12841;
    assert!(rel(cylinder, 3.14390e-3, 1e-4), "{cylinder}");
    let densest = printed_total / 8960.0;
    assert!(rel(densest, 1.84933e-3, 1e-4));
    assert!(printed_volume < densest && printed_volume < cylinder);
    assert!(rel(m.volume, 4.10828e-3, 1e-4));
    // ambkit's parts, and no sum of them near the printed number.
    let parts = [
        m.stator_iron / 8120.0,
        m.journal / 8120.0,
        m.coils / 8960.0,
        m.coils / 8960.0 / 0.5,
    ];
    for (v, want) in parts
        .iter()
        .zip([1.06574e-3, 6.55482e-4, 2.64734e-4, 5.29467e-4])
    {
        assert!(rel(*v, want, 1e-4), "{v} vs {want}");
    }
    for mask in 1u32..16 {
        let sum: f64 = (0..4)
            .filter(|k| mask & (1 << k) != 0)
            .map(|k| parts[k])
            .sum();
        assert!(
            (sum / printed_volume - 1.0).abs() > 0.04,
            "parts {mask:04b} sum to {sum}"
        );
    }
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

/// Issue 12 item 1: a 12-pole horseshoe variant of the 5.4 design. The sized stator's
/// worst-direction limiting capacity (its own network, horseshoe pairs, the design's
/// saturation) meets the 6500 N peak force: the gap area comes from the horseshoe α, not
/// the independent-coil value (with which it delivered about 5830 N).
#[test]
fn sec_5_4_twelve_pole_horseshoe_variant_meets_the_peak_force() {
    use ambkit_magnetics::builders::{HeteropolarParams, heteropolar};
    use ambkit_magnetics::capacity::{
        CapacityMode, CapacityOptions, CapacityProblem, horseshoe_pairs,
    };
    let mut ch = DesignChoices::section_5_3();
    ch.n_poles = 12;
    ch.arrangement = CoilArrangement::HorseshoePaired;
    ch.flux_splitting = 0.5;
    let d = design(&req(), &ch, &catalog()).unwrap();
    let stator = heteropolar(&HeteropolarParams::symmetric(
        12,
        0.0,
        req().gap,
        d.stator.gap_area,
        d.turns,
    ))
    .unwrap();
    let mut opts = CapacityOptions::new(CapacityMode::Limiting, ch.saturation);
    opts.coil_coupling = Some(horseshoe_pairs(12).unwrap());
    let polar = CapacityProblem::new(&stator.network, None, &opts)
        .unwrap()
        .polar(72)
        .unwrap();
    assert_eq!(polar.unproven, 0);
    assert!(
        close(polar.min_capacity, 6500.0, 1e-6 * 6500.0),
        "worst-direction capacity {} N",
        polar.min_capacity
    );
    // With the independent-coil α (1.8660) the same stator would have 11.5 % less area.
    let independent = capacity_factor(12, CoilArrangement::Independent)
        .unwrap()
        .alpha;
    let short = 6500.0 * d.capacity.alpha / independent;
    assert!(close(short, 5827.7, 1.0), "{short}");
}

/// Issue 11 (fuzz 5d7716eb91b8fc2b): a finite but absurd speed (1.8e308 rpm) whose DN
/// overflows is refused, not reported as an infinite DN; the worked 5.3 journal is fine.
#[test]
fn sec_5_2_journal_speed_that_overflows_is_refused() {
    let rpm = f64::MAX;
    let omega = rpm / 60.0 * 2.0 * PI;
    let e = journal_speed(0.05, omega, 200.0, 2e6).unwrap_err();
    assert!(e.to_string().contains("DN"), "{e}");
    let ok = journal_speed(0.05, 8000.0 * 2.0 * PI / 60.0, 200.0, 2e6).unwrap();
    assert!(ok.dn.is_finite() && ok.surface_speed.is_finite());
}
