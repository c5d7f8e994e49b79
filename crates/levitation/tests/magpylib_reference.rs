//! Agreement with magpylib 6.3.0 `current.Circle` (Ortner et al. 2023) at fixed
//! points, to 1e-9 relative to |B| at each point.
//!
//! The expected numbers were computed once with magpylib (script in the test
//! docs below) and are written here; no Python runs at test time.
//! magpylib multiplies H by mu0 = 1.25663706127e-6 (CODATA 2022); ambkit uses
//! 4 pi 1e-7. The test rescales ambkit's B by the ratio
//! 1.25663706127e-6 / (4 pi 1e-7) = 1 - 1.35e-10 before comparing.
//!
//! ```text
//! src = magpylib.current.Circle(current=100.0, diameter=0.1); src.getB(points)
//! ring: Circle(current=100*(-1)**k, diameter=0.04, position=0.06*(cos t_k, sin t_k, 0),
//!              orientation=Rotation.from_euler('yz', [90, 45k], degrees=True)), k = 0..7
//! ```
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    clippy::manual_range_contains,
    reason = "tests: failures should panic; index loops mirror the tensor notation"
)]

use ambkit_levitation::{CircularLoop, Coil, CoilArray, MU_0, Pose, Winding};

const MU0_CODATA: f64 = 1.25663706127e-6;

/// (point m, B T) from magpylib, single loop 100 A, radius 0.05 m.
const SINGLE: [([f64; 3], [f64; 3]); 13] = [
    ([0.0, 0.0, 0.0], [0.0, 0.0, 0.00125663706127]),
    ([0.0, 0.0, 0.03], [0.0, 0.0, 0.0007923216104611957]),
    ([0.0, 0.0, -0.2], [0.0, 0.0, 1.792819147640824e-05]),
    (
        [1e-07, 2e-07, 0.01],
        [
            6.835617707168082e-10,
            1.3671235414336163e-09,
            0.0011848404025507151,
        ],
    ),
    (
        [0.02, -0.01, 0.015],
        [
            0.0002433324808926241,
            -0.00012166624044631205,
            0.0011893227285979329,
        ],
    ),
    (
        [0.049, 0.0, 0.001],
        [0.01008667959919161, 0.0, 0.011042022367816746],
    ),
    (
        [0.0, 0.0501, -0.0002],
        [
            -4.893452102925498e-18,
            -0.07991613755627353,
            -0.0386638919209753,
        ],
    ),
    (
        [0.07, 0.03, -0.04],
        [
            -0.00017787956354460812,
            -7.623409866197491e-05,
            4.91332563298703e-06,
        ],
    ),
    (
        [0.1, -0.1, 0.1],
        [
            1.5555750293048366e-05,
            -1.5555750293048362e-05,
            1.5501720677271147e-06,
        ],
    ),
    (
        [3.0, 4.0, 12.0],
        [
            2.28446743687383e-11,
            3.0459565824984395e-11,
            5.5631972424937066e-11,
        ],
    ),
    ([-0.003, 0.002, 0.0], [0.0, 0.0, 0.0012615619590289387]),
    ([0.08, 0.0, 0.0], [0.0, 0.0, -0.0002663085499151627]),
    ([0.035, 0.035, 0.0], [0.0, 0.0, 0.04114378075579764]),
];

/// (point m, B T) from magpylib, the peer-bench ring of 8 loops.
const RING8: [([f64; 3], [f64; 3]); 4] = [
    (
        [0.0, 0.0, 0.0],
        [0.0, 2.710505431213761e-20, -1.3330965243997933e-20],
    ),
    (
        [0.01, -0.02, 0.03],
        [
            -4.7989588935631536e-05,
            -9.32389909709611e-06,
            6.165413623220614e-06,
        ],
    ),
    (
        [-0.035, 0.012, -0.02],
        [
            -0.00023091842007978163,
            -0.0003583418996208817,
            6.672576997903974e-05,
        ],
    ),
    (
        [0.03, 0.03, 0.01],
        [
            -0.0008730901536661257,
            -0.0008730901536661252,
            0.00036523781517002325,
        ],
    ),
];

fn rel_err(ours: [f64; 3], theirs: [f64; 3]) -> f64 {
    let k = MU0_CODATA / MU_0;
    let n = theirs.iter().map(|c| c * c).sum::<f64>().sqrt();
    let d = (0..3)
        .map(|i| (ours[i] * k - theirs[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    d / n
}

#[test]
fn mu0_ratio_is_below_the_tolerance_but_accounted_for() {
    let r = MU0_CODATA / MU_0 - 1.0;
    assert!((r + 1.35e-10).abs() < 1e-11, "{r}");
}

#[test]
fn single_loop_matches_magpylib_circle_to_1e9() {
    let l = CircularLoop::new(0.05).unwrap();
    for (p, want) in SINGLE {
        let b = l.field(p, 100.0).unwrap();
        let e = rel_err(b, want);
        assert!(
            e < 1e-9,
            "point {p:?}: ours {b:?} magpylib {want:?} rel {e:e}"
        );
    }
}

#[test]
fn ring_of_eight_rotated_loops_matches_magpylib_collection_to_1e9() {
    let coils: Vec<Coil> = (0..8)
        .map(|k| {
            let t = (45.0 * k as f64).to_radians();
            let pose = Pose::from_axis(
                [0.06 * t.cos(), 0.06 * t.sin(), 0.0],
                [t.cos(), t.sin(), 0.0],
            )
            .unwrap();
            Coil::new(
                format!("loop {k}"),
                Winding::Filament { radius: 0.02 },
                1,
                1e3,
                pose,
            )
            .unwrap()
        })
        .collect();
    let array = CoilArray::new(coils).unwrap();
    let currents: Vec<f64> = (0..8)
        .map(|k| if k % 2 == 0 { 100.0 } else { -100.0 })
        .collect();
    for (p, want) in RING8 {
        let b = array.field(p, &currents).unwrap();
        let n = want.iter().map(|c| c * c).sum::<f64>().sqrt();
        if n < 1e-15 {
            // the centre: zero by symmetry; magpylib returns rounding noise
            assert!(b.iter().all(|c| c.abs() < 1e-15), "{b:?}");
        } else {
            let e = rel_err(b, want);
            assert!(
                e < 1e-9,
                "point {p:?}: ours {b:?} magpylib {want:?} rel {e:e}"
            );
        }
    }
}
