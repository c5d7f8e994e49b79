//! Equivalent bearing stiffness and damping of an AMB axis: the ROSS comparison mode.
//!
//! ambkit keeps the controller, amplifier and sensor states in the closed-loop
//! eigenproblem ([`crate::closed_loop`]). ROSS instead reduces each magnetic bearing
//! to a speed-dependent spring and damper: the bearing force transfer function
//! `G(s) = -f(s) / w(s)` of a collocated axis, evaluated on the imaginary axis at the
//! whirl frequency `omega`, gives
//!
//! `k(omega) = Re G(j omega)`, `c(omega) = Im G(j omega) / omega`,
//!
//! and the rotor's damped modes are then computed with these coefficients taken at
//! `omega = spin speed`. With the component models of [`crate::components`] and the
//! controller sign convention of [`crate::controller`] (`c = -H v`),
//!
//! `G(s) = F_a(s) (K_a K_i K_s F_s(s) H(s) - K_x)`,
//!
//! `F_a`, `F_s` the unit-DC-gain amplifier and sensor dynamics. For static
//! components this is ROSS's `k_eq = k_s + k_i k_amp k_sense Re H`,
//! `c_eq = k_i k_amp k_sense Im H / omega` with `k_s = -K_x`.
//!
//! The reduction is exact only for motion at `s = j omega`: a mode with eigenvalue
//! `lambda = sigma + j omega_d` sees `G(lambda)`, not `G(j Omega)`. At the speed where
//! `omega_d = Omega` the bearing terms differ by `sigma (c - G'(j Omega))`, so the
//! equivalent rotor reproduces the closed-loop eigenvalue to about the mode's damping
//! ratio times the relative slope of `G`; elsewhere (and for the controller's own
//! modes, which it drops) it does not.

use num_complex::Complex64;

use ambkit_lti::freqresp::evaluate;

use crate::components::{Actuator, Dynamics, Sensor};
use crate::controller::ControlLaw;
use crate::element::{NodeId, SpeedTable};
use crate::error::{Result, RotorError};
use crate::lumped::Support;
use crate::rotor::Rotor;

/// The magnetic permeability of vacuum as ROSS writes it, `4 pi 1e-7` H/m.
pub const MU0_ROSS: f64 = 4.0 * std::f64::consts::PI * 1e-7;

/// One AMB axis pair (x and y alike) at a rotor node, for the equivalent-bearing
/// reduction. The sensor is taken as collocated with the actuator at `node`.
#[derive(Debug, Clone, PartialEq)]
pub struct EquivalentBearing {
    /// The node where the bearing acts (and the sensor reads).
    pub node: NodeId,
    /// The sensor (its gain and dynamics; the position is not used).
    pub sensor: Sensor,
    /// The amplifier/magnetics (its gains and dynamics; the position is not used).
    pub actuator: Actuator,
    /// The controller law `H(s)` (the axis computes `c = -H v`).
    pub law: ControlLaw,
}

/// Equivalent coefficients at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquivalentCoefficients {
    /// Frequency `omega`, rad/s.
    pub omega: f64,
    /// `k = Re G(j omega)`, N/m.
    pub stiffness: f64,
    /// `c = Im G(j omega) / omega`, N s/m.
    pub damping: f64,
}

/// The unit-DC-gain filter `F(s)` of [`Dynamics`] at `s`.
fn filter(d: &Dynamics, s: Complex64) -> Complex64 {
    match *d {
        Dynamics::Static => Complex64::new(1.0, 0.0),
        Dynamics::FirstOrder { a } => a / (s + a),
        Dynamics::SecondOrder { omega, zeta } => {
            let w2 = omega * omega;
            w2 / (s * s + 2.0 * zeta * omega * s + w2)
        }
    }
}

/// The bearing force transfer function `G(s) = -f / w = F_a(s) (K_a K_i K_s F_s(s)
/// H(s) - K_x)` of a collocated AMB axis at a complex point `s`.
///
/// Errors: invalid sensor or actuator numbers (naming the component), a law that is
/// not SISO, and `s` on a pole of the law.
/// Cost: one O(n^3) solve for a law with n states.
pub fn bearing_transfer(
    sensor: &Sensor,
    actuator: &Actuator,
    law: &ControlLaw,
    s: Complex64,
) -> Result<Complex64> {
    sensor.check()?;
    actuator.check()?;
    let h = law.state_space()?;
    if !h.is_siso() {
        return Err(RotorError::Component {
            element: "controller law".into(),
            problem: format!(
                "must be SISO, got {} inputs and {} outputs",
                h.inputs(),
                h.outputs()
            ),
        });
    }
    let hs = evaluate(&h, s)?[(0, 0)];
    let loop_gain = actuator.k_a * actuator.k_i * sensor.gain;
    Ok(filter(&actuator.dynamics, s)
        * (loop_gain * filter(&sensor.dynamics, s) * hs - actuator.k_x))
}

/// ROSS's equivalent coefficients `k(omega) = Re G(j omega)`, `c(omega) = Im G(j
/// omega) / omega` of a collocated AMB axis (see the [module docs](self)).
///
/// Errors: `omega` not finite and > 0 (the damping is `Im G / omega`), and those of
/// [`bearing_transfer`].
pub fn equivalent_coefficients(
    sensor: &Sensor,
    actuator: &Actuator,
    law: &ControlLaw,
    omega: f64,
) -> Result<EquivalentCoefficients> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(RotorError::InvalidOption {
            option: "frequency",
            value: omega,
            valid: "finite and > 0 rad/s".into(),
        });
    }
    let g = bearing_transfer(sensor, actuator, law, Complex64::new(0.0, omega))?;
    Ok(EquivalentCoefficients {
        omega,
        stiffness: g.re,
        damping: g.im / omega,
    })
}

/// The linearized gains of ROSS's `MagneticBearingElement` from its geometry: air
/// gap `g0` (m), bias current `i0` (A), pole area `ag` (m^2), turns `nw` and pole
/// angle `alpha` (rad), with `mu0 = 4 pi 1e-7`:
/// `K_i = mu0 nw^2 ag i0 cos(alpha) / g0^2` (N/A) and the open-loop stiffness
/// `K_x = mu0 nw^2 ag i0^2 cos(alpha) / g0^3` (N/m; ROSS's `ks = -K_x`).
///
/// Errors: a non-finite or non-positive `g0`, `ag` or `nw`, or a non-finite `i0`
/// or `alpha`.
pub fn ross_actuator_gains(g0: f64, i0: f64, ag: f64, nw: f64, alpha: f64) -> Result<(f64, f64)> {
    for (property, value) in [("air gap g0", g0), ("pole area ag", ag), ("turns nw", nw)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(RotorError::InvalidProperty {
                element: "magnetic bearing".into(),
                property,
                value,
                valid: "finite and > 0",
            });
        }
    }
    for (property, value) in [("bias current i0", i0), ("pole angle alpha", alpha)] {
        if !value.is_finite() {
            return Err(RotorError::InvalidProperty {
                element: "magnetic bearing".into(),
                property,
                value,
                valid: "finite",
            });
        }
    }
    let base = MU0_ROSS * nw * nw * ag * alpha.cos();
    Ok((base * i0 / (g0 * g0), base * i0 * i0 / (g0 * g0 * g0)))
}

/// The bare `rotor` plus one isotropic [`Support`] per AMB whose coefficients are
/// the equivalent `k(Omega)`, `c(Omega)` tabulated at `speeds` (rad/s) and
/// interpolated linearly in between ([`SpeedTable`]; end values held outside), so
/// that the damped modes at spin `Omega` use the bearing evaluated at whirl = spin,
/// as ROSS does. Compare its [`crate::damped_modes`] with the closed loop's
/// eigenvalues ([`crate::assemble`]).
///
/// Errors: no speeds, a speed not finite and > 0, speeds not strictly increasing; a
/// rotor with user elements ([`crate::RotorBuilder::element`], which cannot be
/// copied); and those of [`equivalent_coefficients`] and of building the rotor.
/// Cost: one [`equivalent_coefficients`] per speed and bearing.
pub fn equivalent_rotor(
    rotor: &Rotor,
    bearings: &[EquivalentBearing],
    speeds: &[f64],
) -> Result<Rotor> {
    if speeds.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "speeds",
            value: 0.0,
            valid: "at least one speed".into(),
        });
    }
    if let Some(&w) = speeds.iter().find(|w| !w.is_finite() || **w <= 0.0) {
        return Err(RotorError::InvalidOption {
            option: "speeds",
            value: w,
            valid: "finite and > 0 rad/s".into(),
        });
    }
    if let Some(w) = speeds.windows(2).find(|w| w[1] <= w[0]) {
        return Err(RotorError::InvalidOption {
            option: "speeds",
            value: w[1],
            valid: format!("strictly increasing (after {})", w[0]),
        });
    }
    let typed = rotor.shaft().len()
        + rotor.disks().len()
        + rotor.point_masses().len()
        + rotor.supports().len();
    if rotor.elements().count() != typed {
        return Err(RotorError::InvalidOption {
            option: "rotor",
            value: (rotor.elements().count() - typed) as f64,
            valid: "no user elements (they cannot be copied into the equivalent rotor)".into(),
        });
    }
    let mut builder = Rotor::builder().shaft(rotor.shaft().iter().cloned());
    for d in rotor.disks() {
        builder = builder.disk(d.clone());
    }
    for p in rotor.point_masses() {
        builder = builder.point_mass(p.clone());
    }
    for s in rotor.supports() {
        builder = builder.support(s.clone());
    }
    for c in rotor.constraints() {
        builder = builder.constraint(*c);
    }
    for b in bearings {
        let mut k = Vec::with_capacity(speeds.len());
        let mut c = Vec::with_capacity(speeds.len());
        for &w in speeds {
            let e = equivalent_coefficients(&b.sensor, &b.actuator, &b.law, w)?;
            k.push(e.stiffness);
            c.push(e.damping);
        }
        let table = |values: Vec<f64>| SpeedTable::Table {
            speeds: speeds.to_vec(),
            values,
        };
        builder = builder.support(Support {
            node: b.node,
            kxx: table(k.clone()),
            kxy: 0.0.into(),
            kyx: 0.0.into(),
            kyy: table(k),
            cxx: table(c.clone()),
            cxy: 0.0.into(),
            cyx: 0.0.into(),
            cyy: table(c),
        });
    }
    builder.build()
}
