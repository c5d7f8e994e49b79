//! Spec 2.11.5: the general symmetric n-pole heteropolar stator with the selection rule
//! `I_i = (-1)^i (cos theta_i i_x + sin theta_i i_y + I_b)`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::builders::{HeteropolarParams, heteropolar};
use ambkit_magnetics::{ForceComponent, MU0, Pose, linearize, wrench};

const G: f64 = 0.6e-3;
const A: f64 = 2.5e-4;
const N: f64 = 90.0;
const IB: f64 = 1.5;

/// `K_i = n mu0 N^2 I_b A / (2 g^2)` and `K_x = -n mu0 N^2 I_b^2 A / (2 g^3)` for
/// n = 4, 6, ..., 24, both diagonal (no x-y coupling), at the centre with zero control.
/// Several first-pole angles, since the result must not depend on the stator's
/// orientation. Relative 1e-9.
#[test]
fn sec_2_11_5_general_n_gain_and_stiffness() {
    for n in (4..=24).step_by(2) {
        for first in [0.0, 0.3, std::f64::consts::PI / n as f64] {
            let act = heteropolar(&HeteropolarParams::symmetric(n, first, G, A, N)).unwrap();
            let lin = linearize(
                &act.network,
                &Pose::CENTRED,
                &act.selection.matrix,
                &[0.0, 0.0, IB],
                &[ForceComponent::Fx, ForceComponent::Fy],
            )
            .unwrap();
            let nf = n as f64;
            let ki = nf * MU0 * N * N * IB * A / (2.0 * G * G);
            let kx = -nf * MU0 * N * N * IB * IB * A / (2.0 * G * G * G);
            for r in 0..2 {
                for c in 0..2 {
                    let (ek, ex) = if r == c { (ki, kx) } else { (0.0, 0.0) };
                    let k = lin.current_gain[(r, c)];
                    let s = lin.stiffness[(r, c)];
                    assert!(
                        (k - ek).abs() <= 1e-9 * ki,
                        "n = {n}: K_i[{r}][{c}] = {k} vs {ek}"
                    );
                    assert!(
                        (s - ex).abs() <= 1e-9 * kx.abs(),
                        "n = {n}: K_x[{r}][{c}] = {s} vs {ex}"
                    );
                }
                // The bias column: no force from bias at the centre.
                assert!(lin.current_gain[(r, 2)].abs() <= 1e-9 * ki);
                assert!(lin.force[r].abs() <= 1e-9 * ki * IB);
            }
        }
    }
}

/// With the rule, the centred force is exactly linear in the controls for every even
/// n: `f = K_i (i_x, i_y)` (relative 1e-10).
#[test]
fn sec_2_11_5_general_n_force_linear_in_control() {
    for n in [4, 8, 10, 16] {
        let act = heteropolar(&HeteropolarParams::symmetric(n, 0.1, G, A, N)).unwrap();
        let ki = n as f64 * MU0 * N * N * IB * A / (2.0 * G * G);
        let (ix, iy) = (0.4, -0.9);
        let i = act.selection.currents(&[ix, iy, IB]).unwrap();
        let w = wrench(&act.network, &Pose::CENTRED, &i).unwrap();
        assert!((w.force[0] - ki * ix).abs() <= 1e-10 * ki, "n = {n}");
        assert!((w.force[1] - ki * iy).abs() <= 1e-10 * ki, "n = {n}");
    }
}
