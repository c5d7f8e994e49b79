//! The ROSS benchmark rotor (peer-bench README section 4, N = 50): global M, K, C, G
//! and the element-0 matrices against ROSS 2.3.0 to 1e-9 relative, and ROSS's first
//! eight lateral whirl frequencies and log decrements at 0 and 1000 rad/s.
//!
//! Reference numbers were produced once with ROSS 2.3.0 (`rotor.M(0)`, `rotor.K(0)`,
//! `rotor.C(0)`, `rotor.G()`, element 0's `M()`, `K()`, `G()`, and
//! `run_modal(speed, num_modes=24)` keeping `mode_type == Lateral`), restricted to the
//! lateral DOFs: ROSS node `[x, y, z, alpha, beta, theta]` -> ours `[x, y, alpha, beta]`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "tests"
)]

use ambkit_rotor::{
    DampedModeOptions, DiskElement, EigenMethod, Material, NodeId, Rotor, ShaftElement, Support,
    Whirl, damped_modes,
};
use faer::Mat;

const ROSS_SHAFT0_M: [[f64; 8]; 8] = [
    [
        0.15744673254507374,
        0.0,
        0.0,
        0.00045179709524171337,
        0.07257675455995392,
        0.0,
        0.0,
        -0.000698320340283425,
    ],
    [
        0.0,
        0.15744673254507374,
        -0.00045179709524171337,
        0.0,
        0.0,
        0.07257675455995392,
        0.000698320340283425,
        0.0,
    ],
    [
        0.0,
        -0.00045179709524171337,
        2.2791291780836016e-05,
        0.0,
        0.0,
        -0.000698320340283425,
        3.91019721429833e-06,
        0.0,
    ],
    [
        0.00045179709524171337,
        0.0,
        0.0,
        2.2791291780836016e-05,
        0.000698320340283425,
        0.0,
        0.0,
        3.91019721429833e-06,
    ],
    [
        0.07257675455995392,
        0.0,
        0.0,
        0.000698320340283425,
        0.15744673254507374,
        0.0,
        0.0,
        -0.00045179709524171337,
    ],
    [
        0.0,
        0.07257675455995392,
        -0.000698320340283425,
        0.0,
        0.0,
        0.15744673254507374,
        0.00045179709524171337,
        0.0,
    ],
    [
        0.0,
        0.000698320340283425,
        3.91019721429833e-06,
        0.0,
        0.0,
        0.00045179709524171337,
        2.2791291780836016e-05,
        0.0,
    ],
    [
        -0.000698320340283425,
        0.0,
        0.0,
        3.91019721429833e-06,
        -0.00045179709524171337,
        0.0,
        0.0,
        2.2791291780836016e-05,
    ],
];
const ROSS_SHAFT0_K: [[f64; 8]; 8] = [
    [
        4047626783.456088,
        0.0,
        0.0,
        60714401.751841314,
        -4047626783.456088,
        0.0,
        0.0,
        60714401.751841314,
    ],
    [
        0.0,
        4047626783.456088,
        -60714401.751841314,
        0.0,
        0.0,
        -4047626783.456088,
        -60714401.751841314,
        0.0,
    ],
    [
        0.0,
        -60714401.751841314,
        3068515.6679034224,
        0.0,
        0.0,
        60714401.751841314,
        -1247083.615348183,
        0.0,
    ],
    [
        60714401.751841314,
        0.0,
        0.0,
        3068515.6679034224,
        -60714401.751841314,
        0.0,
        0.0,
        -1247083.615348183,
    ],
    [
        -4047626783.456088,
        0.0,
        0.0,
        -60714401.751841314,
        4047626783.456088,
        0.0,
        0.0,
        -60714401.751841314,
    ],
    [
        0.0,
        -4047626783.456088,
        60714401.751841314,
        0.0,
        0.0,
        4047626783.456088,
        60714401.751841314,
        0.0,
    ],
    [
        0.0,
        -60714401.751841314,
        -1247083.615348183,
        0.0,
        0.0,
        60714401.751841314,
        3068515.6679034224,
        0.0,
    ],
    [
        60714401.751841314,
        0.0,
        0.0,
        -1247083.615348183,
        -60714401.751841314,
        0.0,
        0.0,
        3068515.6679034224,
    ],
];
const ROSS_SHAFT0_G: [[f64; 8]; 8] = [
    [
        0.0,
        0.0037939547993077684,
        0.00028018509342404266,
        0.0,
        0.0,
        -0.0037939547993077684,
        0.00028018509342404266,
        0.0,
    ],
    [
        -0.0037939547993077684,
        0.0,
        0.0,
        0.00028018509342404266,
        0.0037939547993077684,
        0.0,
        0.0,
        0.00028018509342404266,
    ],
    [
        -0.00028018509342404266,
        0.0,
        0.0,
        3.8662367180981905e-05,
        0.00028018509342404266,
        0.0,
        0.0,
        1.4701587274208192e-05,
    ],
    [
        0.0,
        -0.00028018509342404266,
        -3.8662367180981905e-05,
        0.0,
        0.0,
        0.00028018509342404266,
        -1.4701587274208192e-05,
        0.0,
    ],
    [
        0.0,
        -0.0037939547993077684,
        -0.00028018509342404266,
        0.0,
        0.0,
        0.0037939547993077684,
        -0.00028018509342404266,
        0.0,
    ],
    [
        0.0037939547993077684,
        0.0,
        0.0,
        -0.00028018509342404266,
        -0.0037939547993077684,
        0.0,
        0.0,
        -0.00028018509342404266,
    ],
    [
        -0.00028018509342404266,
        0.0,
        0.0,
        1.4701587274208192e-05,
        0.00028018509342404266,
        0.0,
        0.0,
        3.8662367180981905e-05,
    ],
    [
        0.0,
        -0.00028018509342404266,
        -1.4701587274208192e-05,
        0.0,
        0.0,
        0.00028018509342404266,
        -3.8662367180981905e-05,
        0.0,
    ],
];
// M lateral-to-axial/torsional coupling max 0.0
const ROSS_M_FINGERPRINT: [f64; 3] = [65.88973338654432, 177.36424797412388, 15.082893563369932];
// K: lateral-to-axial/torsional coupling max 0.0
const ROSS_K_FINGERPRINT: [f64; 3] = [98824433475.51814, 1644725309153.837, 12106751636.744463];
// C: lateral-to-axial/torsional coupling max 0.0
const ROSS_C_FINGERPRINT: [f64; 3] = [2000.0, 4000.0, 2015.0141289008818];
// G: lateral-to-axial/torsional coupling max 0.0
const ROSS_G_FINGERPRINT: [f64; 3] = [0.6657808440612304, 2.9608247122966365, -0.07761246664223302];

/// First eight lateral modes at 0 rad/s (ROSS, `mode_type == Lateral`; the torsional
/// mode at 707.055 rad/s is absent from a lateral model).
const ROSS_WD_0: [f64; 8] = [
    125.98478112426763,
    125.98478112627257,
    419.8294483702338,
    419.8294483990313,
    1357.1711837704393,
    1357.171183904112,
    1896.2558956876449,
    1896.255896972978,
];
const ROSS_LOG_DEC_0: [f64; 8] = [
    0.002628310867693241,
    0.0026283108698303653,
    0.018409465546103496,
    0.01840946554578976,
    0.12327610553685234,
    0.12327610533143936,
    0.21501371012763898,
    0.21501370953525134,
];
/// First eight lateral modes at 1000 rad/s.
const ROSS_WD_1000: [f64; 8] = [
    117.91367121706345,
    133.45005388522725,
    409.44768440945796,
    427.9448751318619,
    955.3849045908054,
    1467.925850081808,
    1824.4293482281605,
    2209.7179650236126,
];
const ROSS_LOG_DEC_1000: [f64; 8] = [
    0.0019969729521563512,
    0.003299649567380267,
    0.020315604894474815,
    0.016858423024308098,
    0.07466665673513605,
    0.08992994278158399,
    0.23381551993690822,
    0.39648116820586987,
];

/// The benchmark rotor of peer-bench `workloads/rotor_model.py` with `n` elements.
pub fn benchmark_rotor(n: usize) -> Rotor {
    let steel = Material::steel();
    let le = 1.5 / n as f64;
    let shaft = (0..n).map(|_| ShaftElement::new(le, 0.0, 0.05, steel));
    let disk = |node| DiskElement::from_geometry(NodeId(node), &steel, 0.07, 0.05, 0.28);
    Rotor::builder()
        .shaft(shaft)
        .disk(disk(3 * n / 10))
        .disk(disk(7 * n / 10))
        .support(Support::isotropic(NodeId(0), 1e7, 1e3))
        .support(Support::isotropic(NodeId(n), 1e7, 1e3))
        .build()
        .unwrap()
}

fn fingerprint(a: &Mat<f64>) -> [f64; 3] {
    let (mut fro, mut abs, mut fp) = (0.0, 0.0, 0.0);
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            let v = a[(i, j)];
            fro += v * v;
            abs += v.abs();
            fp += v * (0.37 * i as f64 + 0.11).sin() * (0.23 * j as f64 + 0.7).cos();
        }
    }
    [fro.sqrt(), abs, fp]
}

fn assert_matrix(name: &str, ours: &Mat<f64>, ross: &[[f64; 8]; 8]) {
    let scale = ross.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    for i in 0..8 {
        for j in 0..8 {
            let (a, b) = (ours[(i, j)], ross[i][j]);
            assert!(
                (a - b).abs() <= 1e-9 * b.abs() + 1e-15 * scale,
                "{name}[{i}][{j}]: ours {a:e}, ROSS {b:e}"
            );
        }
    }
}

#[test]
fn shaft_element_0_matrices_match_ross_entry_by_entry_1e_9() {
    use ambkit_rotor::RotorElement;
    let rotor = benchmark_rotor(50);
    let e = &rotor.shaft()[0];
    assert!((e.phi() - 6.10803).abs() < 1e-5, "phi = {}", e.phi());
    assert!((e.kappa() - 0.886_306_356_762_811_6).abs() < 1e-15);
    assert_matrix("M", &e.mass(), &ROSS_SHAFT0_M);
    assert_matrix("K", &e.stiffness(0.0), &ROSS_SHAFT0_K);
    assert_matrix("G", &e.gyroscopic(), &ROSS_SHAFT0_G);
}

#[test]
fn global_m_k_c_g_match_ross_fingerprints_1e_9() {
    // Frobenius norm, sum of |entries| and a position-weighted sum (which catches any
    // misplaced entry) of the 204x204 lateral restriction of ROSS's 306x306 matrices.
    let rotor = benchmark_rotor(50);
    for (name, ours, ross) in [
        ("M", rotor.mass().unwrap(), ROSS_M_FINGERPRINT),
        ("K", rotor.stiffness(0.0).unwrap(), ROSS_K_FINGERPRINT),
        ("C", rotor.damping(0.0).unwrap(), ROSS_C_FINGERPRINT),
        ("G", rotor.gyroscopic().unwrap(), ROSS_G_FINGERPRINT),
    ] {
        assert_eq!(ours.nrows(), 204);
        let f = fingerprint(&ours);
        for k in 0..3 {
            // the weighted sum cancels, so it is compared relative to the |entries| sum
            let scale = if k == 2 { ross[1] } else { ross[k].abs() };
            assert!(
                (f[k] - ross[k]).abs() <= 1e-9 * scale,
                "{name} fingerprint {k}: ours {:e}, ROSS {:e}",
                f[k],
                ross[k]
            );
        }
    }
}

#[test]
fn total_mass_and_disk_properties_match_ross() {
    let rotor = benchmark_rotor(50);
    assert!((rotor.total_mass() - 88.181_804_016_583_43).abs() < 1e-9 * 88.18);
    let d = &rotor.disks()[0];
    assert!((d.mass - 32.589_727_653_040_33).abs() < 1e-12 * 32.6);
    assert!((d.polar_inertia - 0.329_563_620_891_370_37).abs() < 1e-14);
    assert!((d.diametral_inertia - 0.178_089_282_570_676_66).abs() < 1e-14);
}

fn check_modes(speed: f64, wd: &[f64; 8], log_dec: &[f64; 8], method: EigenMethod) {
    let rotor = benchmark_rotor(50);
    let opts = DampedModeOptions {
        count: 8,
        method,
        ..Default::default()
    };
    let modes = damped_modes(&rotor, speed, &opts).unwrap();
    assert_eq!(modes.modes.len(), 8);
    for (k, m) in modes.modes.iter().enumerate() {
        // ROSS's ARPACK results vary by ~1e-10 (wd) and ~2e-7 (log dec) between runs.
        assert!(
            (m.wd - wd[k]).abs() <= 1e-8 * wd[k],
            "speed {speed} mode {k}: wd {} vs ROSS {}",
            m.wd,
            wd[k]
        );
        assert!(
            (m.log_dec - log_dec[k]).abs() <= 1e-5 * log_dec[k],
            "speed {speed} mode {k}: log dec {} vs ROSS {}",
            m.log_dec,
            log_dec[k]
        );
    }
}

#[test]
fn first_eight_lateral_modes_at_0_rad_s_match_ross_shift_invert() {
    check_modes(
        0.0,
        &ROSS_WD_0,
        &ROSS_LOG_DEC_0,
        EigenMethod::ShiftInvert { shift: 1.0 },
    );
}

#[test]
fn first_eight_lateral_modes_at_1000_rad_s_match_ross_shift_invert() {
    check_modes(
        1000.0,
        &ROSS_WD_1000,
        &ROSS_LOG_DEC_1000,
        EigenMethod::ShiftInvert { shift: 1.0 },
    );
}

#[test]
fn first_eight_lateral_modes_match_ross_dense_state_matrix() {
    check_modes(0.0, &ROSS_WD_0, &ROSS_LOG_DEC_0, EigenMethod::Dense);
    check_modes(
        1000.0,
        &ROSS_WD_1000,
        &ROSS_LOG_DEC_1000,
        EigenMethod::Dense,
    );
}

#[test]
fn whirl_directions_at_1000_rad_s_match_ross_where_ross_is_unambiguous() {
    // ROSS labels modes 1, 2, 5 and 7 the same in every run (B, F, B, F); its labels
    // of the near-planar modes 3, 4, 6 and 8 flip between runs (eigenvector noise at
    // nodes with straight-line orbits), so those are not compared.
    let rotor = benchmark_rotor(50);
    let modes = damped_modes(&rotor, 1000.0, &DampedModeOptions::default()).unwrap();
    let w: Vec<Whirl> = modes.modes.iter().map(|m| m.whirl).collect();
    assert_eq!(
        [w[0], w[1], w[4], w[6]],
        [
            Whirl::Backward,
            Whirl::Forward,
            Whirl::Backward,
            Whirl::Forward
        ],
        "{w:?}"
    );
}
