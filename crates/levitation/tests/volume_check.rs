//! Independent check of the linear model (eqs. 11-23, 39, 48): the force and
//! torque on the core by volume integration of `(M.grad)B` and
//! `M x B + r x (M.grad)B` over the cylinder (Gauss quadrature, exact coil
//! field) against the model's predictions, for small displacements, rotations
//! and current changes.
//!
//! The paper's model is the leading order in the core size; to test its
//! entries rather than its truncation, the check uses a core scaled down 50
//! times (same M and density, hence the same I_o and the same A and B up to the
//! exact scaling of W2), where the dropped volume terms are ~1e-5 relative. The
//! relative error then shrinks linearly with the displacement (shown below).
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{
    CorePose, CurrentWeighting, LinearModel, MagnetCore, Suspension, VolumeQuadrature, Wrench,
    volume_wrench,
};

const SMALL: VolumeQuadrature = VolumeQuadrature {
    axial: 3,
    radial: 3,
    azimuthal: 6,
};

fn small_core_system() -> Suspension {
    let base = MagnetCore::lgmss_example();
    let core = MagnetCore::new(0.0002, 0.001, base.magnetization(), base.density()).unwrap();
    Suspension::lgmss_example(0.10)
        .unwrap()
        .with_core(core)
        .unwrap()
}

/// The magnetic wrench increment the model predicts from A (rows 1-3 and 7-9
/// times inertia and mass, less the gravity terms of eqs. 26-27).
fn predicted_from_a(m: &LinearModel, col: usize, delta: f64) -> [f64; 6] {
    let mut out = [0.0; 6];
    for i in 0..3 {
        out[i] = m.inertia[i] * m.a[i][col] * delta;
        out[3 + i] = m.mass * m.a[6 + i][col] * delta;
    }
    if col == 4 {
        out[3] -= m.mass * m.gravity * delta;
    }
    if col == 3 {
        out[4] += m.mass * m.gravity * delta;
    }
    out
}

fn pose_for(dof: usize, delta: f64, yaw: f64) -> CorePose {
    let mut p = CorePose {
        position: [0.0; 3],
        angles: [0.0, 0.0, yaw],
    };
    if dof < 3 {
        p.angles[dof] += delta;
    } else {
        // Positions of the yawed model are along the turned axes.
        let (s, c) = yaw.sin_cos();
        let d = [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]][dof - 3];
        p.position = [delta * d[0], delta * d[1], delta * d[2]];
    }
    p
}

fn diff(a: &Wrench, b: &Wrench) -> [f64; 6] {
    let (x, y) = (a.to_array(), b.to_array());
    [0, 1, 2, 3, 4, 5].map(|i| x[i] - y[i])
}

/// Runs the check at operating currents `currents` and yaw `yaw`; returns,
/// per degree of freedom, the errors for the amplitudes `scale * 2^-k`.
fn check(system: &Suspension, yaw: f64, currents: &[f64]) -> Vec<Vec<f64>> {
    let m = LinearModel::with_currents(system, yaw, currents).unwrap();
    let base_pose = CorePose {
        position: [0.0; 3],
        angles: [0.0, 0.0, yaw],
    };
    let w0 = volume_wrench(system.array(), system.core(), &base_pose, currents, &SMALL).unwrap();
    let length = 0.1; // torque scale (m) for a combined norm.
    let scaled = |v: [f64; 6]| {
        [
            v[0] / length,
            v[1] / length,
            v[2] / length,
            v[3],
            v[4],
            v[5],
        ]
    };
    let norm = |v: [f64; 6]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    // Stiffness scale: the largest predicted column (per unit displacement).
    let mut out = Vec::new();
    for dof in 0..6 {
        let col = if dof < 3 { 3 + dof } else { 9 + dof - 3 };
        let amp0 = if dof < 3 { 0.02 } else { 0.002 };
        let unit = norm(scaled(predicted_from_a(&m, col, 1.0)));
        let mut errs = Vec::new();
        for k in 0..4 {
            let d = amp0 / f64::from(1 << k);
            let w = volume_wrench(
                system.array(),
                system.core(),
                &pose_for(dof, d, yaw),
                currents,
                &SMALL,
            )
            .unwrap();
            let got = scaled(diff(&w, &w0));
            let want = scaled(predicted_from_a(&m, col, d));
            let e = [0, 1, 2, 3, 4, 5].map(|i| got[i] - want[i]);
            errs.push(norm(e) / (unit * d));
        }
        out.push(errs);
    }
    out
}

fn asymmetric_currents(system: &Suspension) -> Vec<f64> {
    let m = LinearModel::new(system, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let pattern = [3.0, -1.0, 2.0, 0.5, -4.0, 1.5, 2.5, -2.0];
    m.equilibrium_currents
        .iter()
        .zip(pattern)
        .map(|(i, p)| i + p)
        .collect()
}

/// Eqs. 15-17, 21-23, 39: every column of A against volume integration, at an
/// asymmetric operating point (all entries of eq. 39 non-zero) and at a yaw
/// angle. The relative error falls ~2x per halving of the displacement; at the
/// smallest step (0.25 mm, 2.5 mrad) it is below 1e-2.
#[test]
fn eq_39_matrix_a_equals_volume_integration_small_displacements() {
    let s = small_core_system();
    let currents = asymmetric_currents(&s);
    for yaw in [0.0, 0.4] {
        let errs = check(&s, yaw, &currents);
        for (dof, e) in errs.iter().enumerate() {
            println!("yaw {yaw} dof {dof}: relative errors {e:?}");
            assert!(e[3] < 1e-2, "dof {dof}: {e:?}");
            assert!(e[3] < 0.3 * e[0] || e[0] < 1e-4, "error must shrink: {e:?}");
        }
    }
}

/// Eq. 17 / row 3 of eq. 39: the yaw torque's rotation terms
/// `c_z (theta_x (B_(xz)z - B_(xy)y) + theta_y (B_(xx)y - B_(yz)z) + theta_z
/// (B_(yy)z - B_(xx)z))` against volume integration (relative 1e-2 at
/// 2.5 mrad, shrinking with the angle); eq. 17's printed `B_(xz)y` and
/// `B_(xz)z` would give different values.
#[test]
fn eq_17_yaw_torque_rotation_terms_volume_check() {
    let s = small_core_system();
    let currents = asymmetric_currents(&s);
    let m = LinearModel::with_currents(&s, 0.0, &currents).unwrap();
    let w0 = volume_wrench(s.array(), s.core(), &CorePose::default(), &currents, &SMALL).unwrap();
    let h = &m.equilibrium_field.second_gradient;
    let printed_eq17 = [
        h[0][2][2] - h[0][1][1],
        h[0][2][1] - h[1][2][2],
        h[1][1][2] - h[0][2][2],
    ];
    for dof in 0..3 {
        let mut errs = Vec::new();
        for k in 0..4 {
            let d = 0.02 / f64::from(1 << k);
            let w = volume_wrench(
                s.array(),
                s.core(),
                &pose_for(dof, d, 0.0),
                &currents,
                &SMALL,
            )
            .unwrap();
            let got = w.torque[2] - w0.torque[2];
            let want = m.inertia[2] * m.a[2][3 + dof] * d;
            errs.push(((got - want) / want).abs());
            if k == 3 {
                let eq17 = m.moment * m.c_z * printed_eq17[dof] * d;
                println!("theta {dof}: volume {got:e}, model {want:e}, printed eq. 17 {eq17:e}");
                if dof > 0 {
                    assert!(
                        ((got - eq17) / got).abs() > 0.05,
                        "eq. 17 as printed is off"
                    );
                }
            }
        }
        println!("T_z, rotation {dof}: relative errors {errs:?}");
        assert!(errs[3] < 1e-2 && errs[3] < 0.3 * errs[0], "{errs:?}");
    }
}

/// Eq. 48 and eq. 13: each column of B against volume integration of a 1 A
/// change in one coil, including `T_z = v M c_z B_(xy)z` (relative 1e-3; the
/// wrench is linear in the current, so only the 1e-5 size terms remain).
#[test]
fn eq_48_matrix_b_and_t_z_equal_volume_integration() {
    let s = small_core_system();
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let i0 = m.equilibrium_currents.clone();
    let w0 = volume_wrench(s.array(), s.core(), &CorePose::default(), &i0, &SMALL).unwrap();
    let tz_scale =
        m.k.bxyz
            .iter()
            .map(|x| (m.moment * m.c_z * x).abs())
            .fold(0.0, f64::max);
    for n in 0..8 {
        let mut i1 = i0.clone();
        i1[n] += 1.0;
        let w = volume_wrench(s.array(), s.core(), &CorePose::default(), &i1, &SMALL).unwrap();
        let got = diff(&w, &w0);
        let want = [
            m.inertia[0] * m.b[0][n],
            m.inertia[1] * m.b[1][n],
            m.inertia[2] * m.b[2][n],
            m.mass * m.b[6][n],
            m.mass * m.b[7][n],
            m.mass * m.b[8][n],
        ];
        let tscale = want[..2].iter().map(|x| x.abs()).fold(0.0, f64::max);
        let fscale = want[3..].iter().map(|x| x.abs()).fold(0.0, f64::max);
        for i in 0..6 {
            let sc = if i < 2 {
                tscale
            } else if i == 2 {
                tz_scale
            } else {
                fscale
            };
            if sc == 0.0 {
                continue;
            }
            assert!(
                (got[i] - want[i]).abs() < 1e-3 * sc,
                "coil {n} row {i}: {} vs {}",
                got[i],
                want[i]
            );
        }
        let tz_paper = m.moment * m.c_z * m.k.bxyz[n];
        println!(
            "coil {n}: T_z volume {:e}, v M c_z K_(xy)z {tz_paper:e}",
            got[2]
        );
        if n >= 4 {
            assert!(tz_paper.abs() > 0.0);
            assert!((got[2] - tz_paper).abs() < 1e-3 * tz_paper.abs());
        }
    }
}

/// At I_o the volume-integrated wrench of the small core is the paper's:
/// T = 0, F = (0, 0, m_c g) (relative 1e-4 of m_c g and m_c g h).
#[test]
fn eq_49_50_volume_wrench_at_equilibrium() {
    let s = small_core_system();
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let w = volume_wrench(
        s.array(),
        s.core(),
        &CorePose::default(),
        &m.equilibrium_currents,
        &SMALL,
    )
    .unwrap();
    let mg = m.mass * m.gravity;
    assert!((w.force[2] - mg).abs() < 1e-4 * mg);
    for i in 0..2 {
        assert!(w.force[i].abs() < 1e-4 * mg);
        assert!(w.torque[i].abs() < 1e-4 * mg * 0.1);
    }
}

/// Item 9 information: for the real core (a = 10 mm, l = 50 mm) the dropped
/// volume terms change the stiffnesses; shown, not asserted beyond sanity.
#[test]
fn real_core_finite_size_difference_shown() {
    let s = Suspension::lgmss_example(0.10).unwrap();
    let m = LinearModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm).unwrap();
    let q = VolumeQuadrature::default();
    let i0 = &m.equilibrium_currents;
    let w0 = volume_wrench(s.array(), s.core(), &CorePose::default(), i0, &q).unwrap();
    println!(
        "real core at I_o: volume wrench {:?}, paper F_z = m_c g = {}",
        w0,
        m.mass * m.gravity
    );
    let d = 1e-4;
    for (dof, name) in [(3, "x"), (4, "y"), (5, "z")] {
        let wp = volume_wrench(s.array(), s.core(), &pose_for(dof, d, 0.0), i0, &q).unwrap();
        let wm = volume_wrench(s.array(), s.core(), &pose_for(dof, -d, 0.0), i0, &q).unwrap();
        let k_vol = (wp.force[dof - 3] - wm.force[dof - 3]) / (2.0 * d);
        let k_model = m.magnetic_jacobian[dof][dof];
        println!(
            "stiffness dF_{name}/d{name}: volume {k_vol:.4} N/m, paper {k_model:.4} N/m, ratio {:.4}",
            k_vol / k_model
        );
        assert!(k_vol.is_finite() && (k_vol / k_model) > 0.0);
    }
}

/// The surface-charge form of the volume integral (`F = sum sigma B dS`,
/// `T = sum sigma r x B dS`, `sigma = M . n` on the curved face) equals the
/// direct volume quadrature for the full-size example core at a general
/// pose and asymmetric currents: 8 x 12 surface nodes against the
/// converged 16 x 10 x 24 volume rule to 1e-10 of the largest wrench entry
/// (measured 2.5e-12), the simulation's 6 x 10 to 1e-8 (3.4e-10), with the
/// error falling geometrically in the azimuthal count.
#[test]
fn surface_charges_equal_the_volume_integral() {
    use ambkit_levitation::{ChargeQuadrature, charge_wrench};
    let system = Suspension::lgmss_example(0.10).unwrap();
    let currents = asymmetric_currents(&system);
    let pose = CorePose {
        position: [0.002, -0.0015, 0.003],
        angles: [0.08, -0.05, 0.7],
    };
    let fine = VolumeQuadrature {
        axial: 16,
        radial: 10,
        azimuthal: 24,
    };
    let want = volume_wrench(system.array(), system.core(), &pose, &currents, &fine)
        .unwrap()
        .to_array();
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let error = |axial: usize, azimuthal: usize| {
        let q = ChargeQuadrature { axial, azimuthal };
        let got = charge_wrench(system.array(), system.core(), &pose, &currents, &q)
            .unwrap()
            .to_array();
        (0..6).map(|k| (got[k] - want[k]).abs()).fold(0.0, f64::max) / scale
    };
    let default = error(8, 12);
    println!("surface charges, default 8 x 12: {default:.2e}");
    assert!(default < 1e-10, "{default:e}");
    let simulation = error(6, 10);
    println!("6 x 10 (the simulation's exact model): {simulation:.2e}");
    assert!(simulation < 1e-8, "{simulation:e}");
    let coarse: Vec<f64> = [4, 6, 8].iter().map(|&n| error(8, n)).collect();
    println!("azimuthal 4, 6, 8: {coarse:?}");
    assert!(
        coarse[0] > 10.0 * coarse[1] && coarse[1] > 10.0 * coarse[2],
        "{coarse:?}"
    );
}
