//! The exact linear model of issue 6, item 9 (force and torque integrated over
//! the core volume, Jacobians by automatic differentiation) against central
//! finite differences of `volume_wrench`, its equilibrium, its convergence in
//! the quadrature order, and its difference from the paper's model
//! (Groom, NASA TM-112868, eqs. 11-23, 39, 48), which it must approach as the
//! core shrinks.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: failures should panic; index loops mirror the matrix notation"
)]

use ambkit_levitation::{
    CorePose, CurrentWeighting, ExactModel, LevitationError, MagnetCore, Suspension,
    VolumeQuadrature, VolumeSensitivity, euler_321, volume_wrench,
};

fn example() -> Suspension {
    Suspension::lgmss_example(0.10).unwrap()
}

fn exact(s: &Suspension, yaw: f64) -> ExactModel {
    ExactModel::new(
        s,
        yaw,
        &CurrentWeighting::MinimumNorm,
        &VolumeQuadrature::default(),
    )
    .unwrap()
}

/// The example core scaled by `k` in size (same M and density, so the same
/// paper I_o and, up to the exact scaling of the inertias, the same A and B).
fn scaled_core(k: f64) -> Suspension {
    let c = MagnetCore::lgmss_example();
    let core = MagnetCore::new(
        k * c.radius(),
        k * c.length(),
        c.magnetization(),
        c.density(),
    )
    .unwrap();
    example().with_core(core).unwrap()
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// The 3-2-1 angles of `T = R_x R_y R_z` (the inverse of `euler_321`).
fn angles_of(t: &[[f64; 3]; 3]) -> [f64; 3] {
    [
        t[1][2].atan2(t[2][2]),
        (-t[0][2]).clamp(-1.0, 1.0).asin(),
        t[0][1].atan2(t[0][0]),
    ]
}

/// `pose` moved by `d` along pose coordinate `dof` of the Jacobian columns:
/// a rotation about body axis `dof` (`T -> R T`, `R` the exact rotation by
/// `d`), or a translation along body axis `dof - 3`.
fn perturbed(pose: &CorePose, dof: usize, d: f64) -> CorePose {
    let t = euler_321(pose.angles);
    let mut out = *pose;
    if dof < 3 {
        let mut a = [0.0; 3];
        a[dof] = d;
        let r = euler_321(a); // a single-axis rotation: R_k(d) exactly.
        out.angles = angles_of(&mat_mul(&r, &t));
    } else {
        for i in 0..3 {
            out.position[i] += t[dof - 3][i] * d;
        }
    }
    out
}

/// Central differences of `volume_wrench` at steps `h0 * 2^-k`; per column,
/// the largest relative (to the column's scale) error for each step.
fn fd_errors(
    s: &Suspension,
    pose: &CorePose,
    currents: &[f64],
    q: &VolumeQuadrature,
    jac: &[[f64; 6]; 6],
) -> Vec<Vec<f64>> {
    let torque_scale = 0.1; // m: torques per 0.1 m lever arm in one norm.
    (0..6)
        .map(|dof| {
            let h0 = if dof < 3 { 4e-3 } else { 4e-4 };
            let scale = (0..6)
                .map(|i| jac[i][dof].abs() / if i < 3 { torque_scale } else { 1.0 })
                .fold(0.0, f64::max);
            (0..3)
                .map(|k| {
                    let h = h0 / f64::from(1 << k);
                    let wp =
                        volume_wrench(s.array(), s.core(), &perturbed(pose, dof, h), currents, q)
                            .unwrap()
                            .to_array();
                    let wm =
                        volume_wrench(s.array(), s.core(), &perturbed(pose, dof, -h), currents, q)
                            .unwrap()
                            .to_array();
                    (0..6)
                        .map(|i| {
                            let fd = (wp[i] - wm[i]) / (2.0 * h);
                            let l = if i < 3 { torque_scale } else { 1.0 };
                            ((fd - jac[i][dof]) / l).abs() / scale
                        })
                        .fold(0.0, f64::max)
                })
                .collect()
        })
        .collect()
}

/// The exact pose Jacobian (AD) against central differences of
/// `volume_wrench` with the same nodes, at the exact equilibrium (yaw 0 and
/// 30 deg) and at an asymmetric current pattern and a general pose. The
/// difference is the O(h^2) truncation of the differences: it falls about 4x
/// per halving of the step and is below 1e-5 of each column's scale at the
/// smallest step (1 mrad, 0.1 mm).
#[test]
fn exact_pose_jacobian_matches_central_differences() {
    let s = example();
    let q = VolumeQuadrature {
        axial: 4,
        radial: 3,
        azimuthal: 8,
    };
    let m = ExactModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm, &q).unwrap();
    let pattern = [3.0, -1.0, 2.0, 0.5, -4.0, 1.5, 2.5, -2.0];
    let asym: Vec<f64> = m
        .model
        .equilibrium_currents
        .iter()
        .zip(pattern)
        .map(|(i, p)| i + p)
        .collect();
    let cases = [
        (CorePose::default(), m.model.equilibrium_currents.clone()),
        (
            CorePose {
                position: [0.0; 3],
                angles: [0.0, 0.0, 30f64.to_radians()],
            },
            ExactModel::new(&s, 30f64.to_radians(), &CurrentWeighting::MinimumNorm, &q)
                .unwrap()
                .model
                .equilibrium_currents,
        ),
        (
            CorePose {
                position: [2e-3, -1e-3, 3e-3],
                angles: [0.05, -0.03, 0.7],
            },
            asym,
        ),
    ];
    for (case, (pose, currents)) in cases.iter().enumerate() {
        let sens = VolumeSensitivity::new(s.array(), s.core(), pose, &q).unwrap();
        let jac = sens.pose_jacobian(currents).unwrap();
        let errs = fd_errors(&s, pose, currents, &q, &jac);
        for (dof, e) in errs.iter().enumerate() {
            println!("case {case} column {dof}: relative FD differences {e:?}");
            assert!(e[2] < 1e-5, "case {case} column {dof}: {e:?}");
            assert!(
                e[2] < 0.35 * e[0] || e[2] < 1e-9,
                "must shrink as h^2: {e:?}"
            );
        }
    }
}

/// The per-ampere wrench of `VolumeSensitivity` is `volume_wrench` itself
/// (same nodes): the columns of the exact B (eq. 48's counterpart) times the
/// inertias and the mass, to 1e-12 relative.
#[test]
fn exact_b_is_the_volume_wrench_per_ampere() {
    let s = example();
    let m = exact(&s, 0.0);
    for n in 0..8 {
        let mut i = vec![0.0; 8];
        i[n] = 1.0;
        let w = volume_wrench(
            s.array(),
            s.core(),
            &CorePose::default(),
            &i,
            &VolumeQuadrature::default(),
        )
        .unwrap()
        .to_array();
        let from_b = [
            m.model.inertia[0] * m.model.b[0][n],
            m.model.inertia[1] * m.model.b[1][n],
            m.model.inertia[2] * m.model.b[2][n],
            m.model.mass * m.model.b[6][n],
            m.model.mass * m.model.b[7][n],
            m.model.mass * m.model.b[8][n],
        ];
        let sc = w.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for r in 0..6 {
            assert!(
                (w[r] - from_b[r]).abs() < 1e-12 * sc,
                "coil {n} row {r}: {} vs {}",
                w[r],
                from_b[r]
            );
        }
        for r in [3, 4, 5, 9, 10, 11] {
            assert_eq!(m.model.b[r][n], 0.0);
        }
    }
}

/// Item 9, step 1: at the exact I_o the volume-integrated force balances
/// gravity and the torque vanishes (relative 1e-12 of m_c g and m_c g l),
/// checked independently with `volume_wrench`, at yaw 0 and 30 deg; the
/// paper's I_o leaves a residual that the Newton update removes.
#[test]
fn exact_equilibrium_balances_gravity_by_volume_integration() {
    let s = example();
    let mg = s.core().mass() * s.gravity();
    let l = s.core().length();
    for yaw in [0.0, 30f64.to_radians(), 200f64.to_radians()] {
        let m = exact(&s, yaw);
        let pose = CorePose {
            position: [0.0; 3],
            angles: [0.0, 0.0, yaw],
        };
        let w = volume_wrench(
            s.array(),
            s.core(),
            &pose,
            &m.model.equilibrium_currents,
            &VolumeQuadrature::default(),
        )
        .unwrap();
        println!(
            "yaw {:.0} deg: {} Newton steps, residual {:.2e} (relative), paper I_o residual {:?}, exact I_o {:?}",
            yaw.to_degrees(),
            m.newton_steps,
            m.relative_residual,
            m.difference.paper_currents_residual,
            m.model.equilibrium_currents
        );
        assert!(m.relative_residual < 1e-12);
        assert!((w.force[2] - mg).abs() < 1e-12 * mg);
        for i in 0..2 {
            assert!(w.force[i].abs() < 1e-12 * mg);
        }
        for i in 0..3 {
            assert!(w.torque[i].abs() < 1e-12 * mg * l);
        }
        assert!(m.newton_steps >= 1 && m.newton_steps <= 2);
        let paper_res = m.difference.paper_currents_residual;
        assert!(paper_res[5].abs() > 1e-4 * mg, "{paper_res:?}");
        assert!(m.model.equilibrium_currents.iter().all(|i| i.is_finite()));
    }
}

/// Item 9, step 3: the exact model approaches the paper's as the core
/// shrinks (the paper's expansion is the small-core limit). The finite-size
/// terms are of relative order `(size / h)^2`: each halving of the core
/// divides the largest stiffness and B differences by about 4 (between 3 and
/// 5), and at 1/64 of the size they are below 1e-4.
#[test]
fn difference_from_the_paper_shrinks_as_the_core_shrinks() {
    let mut prev: Option<(f64, f64, f64)> = None;
    for k in [1.0, 0.5, 0.25, 0.125, 1.0 / 64.0] {
        let s = scaled_core(k);
        let m = exact(&s, 0.0);
        let d = &m.difference;
        println!(
            "core x{k}: stiffness {:.3e}, B {:.3e}, currents {:.3e}",
            d.stiffness_max_relative, d.b_max_relative, d.currents_relative
        );
        if let Some((ps, pb, pc)) = prev
            && k > 0.1
        {
            for (now, before) in [
                (d.stiffness_max_relative, ps),
                (d.b_max_relative, pb),
                (d.currents_relative, pc),
            ] {
                let ratio = before / now;
                assert!(ratio > 3.0 && ratio < 5.0, "ratio {ratio}");
            }
        }
        prev = Some((
            d.stiffness_max_relative,
            d.b_max_relative,
            d.currents_relative,
        ));
        if k < 0.1 {
            assert!(d.stiffness_max_relative < 1e-4);
            assert!(d.b_max_relative < 1e-4);
            assert!(d.currents_relative < 1e-4);
        }
    }
}

/// Item 9, step 3, for the example configuration (examples/lgmss/eight_coil.toml:
/// a = 10 mm, l = 50 mm, h = 0.1 m): the differences of the stiffnesses, the
/// B columns and the eigenvalues from the paper's model, printed; the
/// finite-size terms are of order (l/h)^2 / 4, several percent, and the
/// paper's structural zeros of A (T_z by position) remain zero by the
/// array's symmetry at yaw 0.
#[test]
fn example_configuration_difference_is_reported() {
    let s = example();
    let m = exact(&s, 0.0);
    let d = &m.difference;
    let names = ["theta_x", "theta_y", "theta_z", "x", "y", "z"];
    let rows = ["T_x", "T_y", "T_z", "F_x", "F_y", "F_z"];
    for i in 0..6 {
        println!(
            "d{}/d{}: exact {:.6e}, paper {:.6e}, relative {:?}",
            rows[i],
            names[i],
            m.model.magnetic_jacobian[i][i],
            m.paper.magnetic_jacobian[i][i],
            d.stiffness_relative[i][i]
        );
    }
    println!("B column relative differences {:?}", d.b_column_relative);
    println!("I_o exact {:?}", m.model.equilibrium_currents);
    println!("I_o paper {:?}", m.paper.equilibrium_currents);
    for (e, p) in d.eigenvalues_exact.iter().zip(&d.eigenvalues_paper) {
        println!("eigenvalue exact {e:?}, paper {p:?}");
    }
    assert!(d.stiffness_max_relative > 1e-3 && d.stiffness_max_relative < 1.0);
    assert!(d.b_max_relative > 1e-3 && d.b_max_relative < 1.0);
    // The lateral and vertical stiffnesses differ by more than a percent.
    for i in 3..6 {
        let r = d.stiffness_relative[i][i].unwrap();
        assert!(r.abs() > 1e-2 && r.abs() < 1.0, "{r}");
    }
    for (e, p) in d.eigenvalues_exact.iter().zip(&d.eigenvalues_paper) {
        assert!(e[0].is_finite() && p[0].is_finite());
    }
    assert_eq!(d.eigenvalues_exact.len(), 12);
    assert_eq!(m.model.a.len(), 12);
    assert!(m.model.a.iter().all(|r| r.len() == 12));
    // Same kinematic rows as the paper's A.
    for r in [3, 4, 5, 9, 10, 11] {
        assert_eq!(m.model.a[r], m.paper.a[r]);
    }
}

/// Item 9, step 5: the quadrature converges exponentially. A and B for
/// 2x2x4, 4x3x8, 8x5x12 (the default) and 12x8x16 nodes against 16x10x24:
/// the largest difference relative to each block's scale falls with the
/// order, and the default is within 1e-9 of the finest.
#[test]
fn exact_model_converges_with_the_quadrature_order() {
    let s = example();
    let model = |a, r, p| {
        ExactModel::new(
            &s,
            0.0,
            &CurrentWeighting::MinimumNorm,
            &VolumeQuadrature {
                axial: a,
                radial: r,
                azimuthal: p,
            },
        )
        .unwrap()
    };
    let reference = model(16, 10, 24);
    let diff = |m: &ExactModel| {
        let mut worst = 0.0_f64;
        for (ra, rr) in m.model.a.iter().zip(&reference.model.a) {
            let sc = rr.iter().map(|x| x.abs()).fold(0.0, f64::max);
            for (x, y) in ra.iter().zip(rr) {
                if sc > 0.0 {
                    worst = worst.max((x - y).abs() / sc);
                }
            }
        }
        for (ra, rr) in m.model.b.iter().zip(&reference.model.b) {
            let sc = rr.iter().map(|x| x.abs()).fold(0.0, f64::max);
            for (x, y) in ra.iter().zip(rr) {
                if sc > 0.0 {
                    worst = worst.max((x - y).abs() / sc);
                }
            }
        }
        worst
    };
    let mut errs = Vec::new();
    for (a, r, p) in [(2, 2, 4), (4, 3, 8), (8, 5, 12), (12, 8, 16)] {
        let e = diff(&model(a, r, p));
        println!("{a}x{r}x{p}: largest relative difference from 16x10x24 {e:.3e}");
        errs.push(e);
    }
    for w in errs.windows(2) {
        assert!(w[1] < w[0] || w[1] < 1e-13, "{errs:?}");
    }
    assert!(errs[2] < 1e-9, "{errs:?}");
}

/// The exact model shares the paper's layout: at a core 1/100 of the example
/// size its A and B equal the paper's to 1e-4 of the scale of their rows'
/// group (rotational rows 1-3, translational rows 7-9, kinematic rows; the
/// finite-size terms are about 0.3 (size/size_example)^2 = 3e-5 there): the
/// volume check of eqs. 39 and 48 without finite differences.
#[test]
fn eq_39_48_small_core_exact_model_equals_the_paper() {
    let s = scaled_core(0.01);
    for yaw in [0.0, 0.4] {
        let m = exact(&s, yaw);
        for (name, x, y) in [("A", &m.model.a, &m.paper.a), ("B", &m.model.b, &m.paper.b)] {
            let group_scale = |rows: std::ops::Range<usize>| {
                y[rows]
                    .iter()
                    .flatten()
                    .map(|v| v.abs())
                    .fold(0.0, f64::max)
            };
            for (r, (rx, ry)) in x.iter().zip(y).enumerate() {
                let group = 3 * (r / 3)..3 * (r / 3) + 3;
                let sc = group_scale(group);
                for (c, (a, b)) in rx.iter().zip(ry).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-4 * sc,
                        "yaw {yaw} {name}[{r}][{c}]: {a} vs {b}"
                    );
                }
            }
        }
    }
}

/// Bad inputs: zero or excessive quadrature nodes, a wrong current count, a
/// non-finite pose or current name the parameter; zero gravity is valid.
#[test]
fn exact_model_rejects_bad_inputs() {
    let s = example();
    let zero = VolumeQuadrature {
        axial: 0,
        radial: 3,
        azimuthal: 8,
    };
    let e = ExactModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm, &zero).unwrap_err();
    assert!(matches!(e, LevitationError::InvalidParameter { .. }), "{e}");
    let huge = VolumeQuadrature {
        axial: 1000,
        radial: 1000,
        azimuthal: 1000,
    };
    let e = ExactModel::new(&s, 0.0, &CurrentWeighting::MinimumNorm, &huge).unwrap_err();
    assert!(e.to_string().contains("at most 1e6"), "{e}");
    let q = VolumeQuadrature::default();
    let bad_pose = CorePose {
        position: [f64::NAN, 0.0, 0.0],
        angles: [0.0; 3],
    };
    let e = VolumeSensitivity::new(s.array(), s.core(), &bad_pose, &q).unwrap_err();
    assert!(e.to_string().contains("finite"), "{e}");
    let sens = VolumeSensitivity::new(s.array(), s.core(), &CorePose::default(), &q).unwrap();
    assert!(matches!(
        sens.wrench(&[1.0; 3]),
        Err(LevitationError::CurrentCountMismatch {
            expected: 8,
            got: 3
        })
    ));
    let mut i = vec![0.0; 8];
    i[4] = f64::INFINITY;
    let e = sens.pose_jacobian(&i).unwrap_err();
    assert!(e.to_string().contains("coil #5"), "{e}");
    // Without gravity the equilibrium currents are zero and the model finite.
    let free = Suspension::new(s.array().clone(), *s.core(), 0.0).unwrap();
    let m = exact(&free, 0.0);
    assert!(m.model.equilibrium_currents.iter().all(|&i| i == 0.0));
    assert_eq!(m.relative_residual, 0.0);
    assert!(m.model.a.iter().flatten().all(|x| x.is_finite()));
}
