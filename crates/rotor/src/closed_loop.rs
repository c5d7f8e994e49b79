//! Closed-loop AMB systems (spec 8.4-8.8, 8.13-8.15): the rotor plant with named force
//! inputs and displacement outputs, its assembly with sensors, amplifiers/magnetics and
//! axis controllers into the closed-loop system matrix, and the analyses: the EIGS
//! eigenvalue table with a stability verdict, the actuator-to-sensor poles and zeros
//! with an interlacing check, and the sensitivity per AMB axis with the ISO 14839-3
//! zone.
//!
//! The controller and amplifier states are part of the eigenproblem: nothing is reduced
//! to an equivalent bearing stiffness and damping.
//!
//! Signals of the assembled system ([`assemble`]), for an actuator axis `A.x` and a
//! sensor axis `S.x` (components: [`crate::components`], controllers:
//! [`crate::controller`]):
//!
//! - external inputs: `A.x.f` (disturbance force at the actuator, N), `A.x.u`
//!   (signal injected at the actuator command summing point, V; used for the
//!   sensitivity), `A.x.noise` (V), `S.x.noise` (m);
//! - external outputs: `S.x` (sensor signal, V), `S.x.w` and `A.x.w` (rotor
//!   displacements at the sensor and actuator, m), `A.x.force` (N), `A.x.u_total`
//!   (actuator command after the summing point, V), `<controller>.out` (V).

use std::f64::consts::PI;

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use num_complex::Complex64;

use ambkit_lti::eigen::EigenTable;
use ambkit_lti::freqresp::{
    FrequencyMethod, FrequencyOptions, evaluate, frequency_response, refine_grid,
};
use ambkit_lti::interconnect::interconnect;
use ambkit_lti::zeros::zeros;
use ambkit_lti::{SignalNames, StateSpace, Timebase};

use crate::components::{Actuator, Sensor, axis_suffix};
use crate::controller::AxisController;
use crate::element::{ALPHA, BETA, DOFS_PER_NODE, X, Y};
use crate::error::{Result, RotorError};
use crate::modal::{Plane, generalized_symmetric};
use crate::reduction::ReducedRotor;
use crate::rotor::Rotor;

const PLANES: [Plane; 2] = [Plane::Xz, Plane::Yz];

/// The structural part of the plant: `M q'' + (C + Omega G) q' + K q = T^T f_phys`,
/// physical free-DOF displacements `w = T q`. `T` is the identity for the full model
/// and the modal interpolation matrix for a modally reduced one (spec 8.12).
#[derive(Debug, Clone)]
pub struct StructuralModel {
    /// Spin speed, rad/s.
    pub speed: f64,
    /// Mass matrix in the coordinates `q`.
    pub m: Mat<f64>,
    /// Stiffness matrix.
    pub k: Mat<f64>,
    /// Damping matrix (without gyroscopics).
    pub c: Mat<f64>,
    /// Gyroscopic matrix per unit speed.
    pub g: Mat<f64>,
    /// `T`: free DOFs x coordinates.
    pub interpolation: Mat<f64>,
    /// Global DOF of each row of `interpolation`.
    pub free: Vec<usize>,
    /// Axial node positions, m.
    pub node_positions: Vec<f64>,
    /// Natural frequencies (rad/s) of the coordinates when they are modal.
    pub modal_frequencies: Option<Vec<f64>>,
}

impl StructuralModel {
    /// The full finite-element model of `rotor` at `speed` (rad/s).
    ///
    /// Errors with [`RotorError::TooLarge`] when its dense matrices would exceed
    /// the memory limit ([`Rotor::matrices`]).
    pub fn full(rotor: &Rotor, speed: f64) -> Result<Self> {
        let mat = rotor.matrices(speed)?;
        let n = mat.free.len();
        Ok(Self {
            speed,
            m: mat.m,
            k: mat.k,
            c: mat.c,
            g: mat.g,
            interpolation: Mat::from_fn(n, n, |i, j| f64::from(u8::from(i == j))),
            free: mat.free,
            node_positions: rotor.node_positions().to_vec(),
            modal_frequencies: None,
        })
    }

    /// The modally reduced model ([`crate::modal_reduction`] of `rotor`).
    pub fn reduced(rotor: &Rotor, reduced: &ReducedRotor) -> Self {
        Self {
            speed: reduced.speed,
            m: reduced.m.clone(),
            k: reduced.k.clone(),
            c: reduced.c.clone(),
            g: reduced.g.clone(),
            interpolation: reduced.interpolation.clone(),
            free: reduced.free.clone(),
            node_positions: rotor.node_positions().to_vec(),
            modal_frequencies: Some(reduced.frequencies.clone()),
        }
    }

    /// Adds modal damping `2 zeta omega_i` to every retained mode (spec 8.13.1: "0.5
    /// percent damping in each of the flexible modes"; rigid modes, omega = 0, get none).
    /// Errors: the model is not modal, or `zeta` is negative or not finite.
    pub fn with_modal_damping(mut self, zeta: f64) -> Result<Self> {
        let freqs = self
            .modal_frequencies
            .clone()
            .ok_or_else(|| RotorError::Component {
                element: "structural model".into(),
                problem: "modal damping needs a modally reduced model (StructuralModel::reduced)"
                    .into(),
            })?;
        if !(zeta.is_finite() && zeta >= 0.0) {
            return Err(RotorError::InvalidProperty {
                element: "structural model".into(),
                property: "modal damping ratio",
                value: zeta,
                valid: "finite and >= 0",
            });
        }
        for (i, w) in freqs.iter().enumerate() {
            self.c[(i, i)] += 2.0 * zeta * w * self.m[(i, i)];
        }
        Ok(self)
    }

    /// Number of coordinates `q`.
    pub fn order(&self) -> usize {
        self.m.nrows()
    }

    /// The row `r` (over the coordinates) with `w(z) = r q` the displacement at axial
    /// position `z` in `plane`, by the cubic Hermite shape functions of the element
    /// containing `z` (translation and slope of its two nodes). The same row transposed
    /// distributes a point force at `z` consistently. Errors name `element` when `z` is
    /// outside the rotor.
    pub fn location(&self, element: &str, z: f64, plane: Plane) -> Result<Vec<f64>> {
        let pos = &self.node_positions;
        let (first, last) = match (pos.first(), pos.last()) {
            (Some(&f), Some(&l)) => (f, l),
            _ => {
                return Err(RotorError::NoShaft);
            }
        };
        let tol = 1e-9 * (last - first).abs().max(1e-300);
        if !(z.is_finite() && z >= first - tol && z <= last + tol) {
            return Err(RotorError::Component {
                element: element.to_string(),
                problem: format!(
                    "its position z = {z} m is outside the rotor, which spans {first} m to {last} m"
                ),
            });
        }
        let e = pos
            .windows(2)
            .position(|w| z <= w[1] + tol)
            .unwrap_or(pos.len().saturating_sub(2));
        let (z0, z1) = (pos[e], pos[e + 1]);
        let l = z1 - z0;
        let xi = ((z - z0) / l).clamp(0.0, 1.0);
        let (x2, x3) = (xi * xi, xi * xi * xi);
        let n = [
            1.0 - 3.0 * x2 + 2.0 * x3,
            l * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            l * (-x2 + x3),
        ];
        // slope dw/dz in terms of the rotation DOF: x-z: beta = dx/dz; y-z: alpha = -dy/dz.
        let (t, r, sign) = match plane {
            Plane::Xz => (X, BETA, 1.0),
            Plane::Yz => (Y, ALPHA, -1.0),
        };
        let mut weights = vec![0.0; DOFS_PER_NODE * pos.len()];
        weights[DOFS_PER_NODE * e + t] = n[0];
        weights[DOFS_PER_NODE * e + r] = sign * n[1];
        weights[DOFS_PER_NODE * (e + 1) + t] = n[2];
        weights[DOFS_PER_NODE * (e + 1) + r] = sign * n[3];
        let q = self.order();
        Ok((0..q)
            .map(|j| {
                self.free
                    .iter()
                    .enumerate()
                    .map(|(i, &g)| weights[g] * self.interpolation[(i, j)])
                    .sum()
            })
            .collect())
    }

    /// The coordinates that belong to `plane` only (their interpolation column touches
    /// only that plane's DOFs). Errors when the plane is coupled to the other one
    /// through `M`, `K` or `C + Omega G` (e.g. gyroscopics at a nonzero speed).
    pub fn plane_coordinates(&self, plane: Plane) -> Result<Vec<usize>> {
        let local = plane.local_dofs();
        let q = self.order();
        let in_plane: Vec<bool> = (0..q)
            .map(|j| {
                self.free.iter().enumerate().all(|(i, &g)| {
                    self.interpolation[(i, j)] == 0.0 || local.contains(&(g % DOFS_PER_NODE))
                })
            })
            .collect();
        let d = &self.c + &self.g * faer::Scale(self.speed);
        for i in 0..q {
            for j in 0..q {
                if in_plane[i] != in_plane[j] {
                    let scale = (self.k[(i, i)].abs() + self.k[(j, j)].abs()).max(1e-300);
                    let mscale = (self.m[(i, i)].abs() + self.m[(j, j)].abs()).max(1e-300);
                    let coupled = self.k[(i, j)].abs() > 1e-12 * scale
                        || self.m[(i, j)].abs() > 1e-12 * mscale
                        || d[(i, j)].abs() > 1e-12 * (d.norm_max().max(1e-300));
                    if coupled {
                        return Err(RotorError::Component {
                            element: format!("plane {}", axis_suffix(plane)),
                            problem: format!(
                                "it is coupled to the other plane (coordinates {i} and {j}); planar poles and zeros need uncoupled planes (speed 0, isotropic supports)"
                            ),
                        });
                    }
                }
            }
        }
        Ok((0..q).filter(|&j| in_plane[j]).collect())
    }

    /// The plant `x = [q; q']` restricted to `coords`, with force inputs and
    /// displacement outputs given as rows over all coordinates. Cost O(n^3).
    fn plant(
        &self,
        coords: &[usize],
        inputs: &[(String, Vec<f64>)],
        outputs: &[(String, Vec<f64>)],
    ) -> Result<StateSpace> {
        let n = coords.len();
        let sub = |a: &Mat<f64>| Mat::from_fn(n, n, |i, j| a[(coords[i], coords[j])]);
        let m = sub(&self.m);
        let k = sub(&self.k);
        let d = sub(&(&self.c + &self.g * faer::Scale(self.speed)));
        let bq = Mat::from_fn(n, inputs.len(), |i, j| inputs[j].1[coords[i]]);
        let llt = m
            .llt(Side::Lower)
            .map_err(|_| RotorError::MassNotPositiveDefinite { what: "plant" })?;
        let mk = llt.solve(&k);
        let md = llt.solve(&d);
        let mb = llt.solve(&bq);
        let a = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => f64::from(u8::from(j - n == i)),
            (false, true) => -mk[(i - n, j)],
            (false, false) => -md[(i - n, j - n)],
        });
        let b = Mat::from_fn(2 * n, inputs.len(), |i, j| {
            if i < n { 0.0 } else { mb[(i - n, j)] }
        });
        let c = Mat::from_fn(outputs.len(), 2 * n, |i, j| {
            if j < n { outputs[i].1[coords[j]] } else { 0.0 }
        });
        let dd = Mat::zeros(outputs.len(), inputs.len());
        let mut states: Vec<String> = coords.iter().map(|c| format!("rotor.q{c}")).collect();
        states.extend(coords.iter().map(|c| format!("rotor.dq{c}")));
        let names = SignalNames {
            inputs: inputs.iter().map(|(s, _)| s.clone()).collect(),
            outputs: outputs.iter().map(|(s, _)| s.clone()).collect(),
            states,
        };
        Ok(StateSpace::with_names(
            a,
            b,
            c,
            dd,
            names,
            Timebase::Continuous,
        )?)
    }
}

/// An assembled closed-loop system (spec 8.8) with its named signals.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// The closed-loop state space (external inputs and outputs in the module docs).
    pub system: StateSpace,
    /// Sensor axis names, e.g. `S1.x`.
    pub sensor_axes: Vec<String>,
    /// Actuator axis names, e.g. `A1.x`.
    pub actuator_axes: Vec<String>,
}

fn check_unique<'a>(kind: &str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(RotorError::Component {
                element: format!("{kind} {n:?}"),
                problem: format!("two {kind}s have this name; names must be unique"),
            });
        }
    }
    Ok(())
}

/// Assembles rotor, sensors, actuators and axis controllers into the closed-loop system
/// of spec 8.8, both planes, gyroscopics at the model's speed.
///
/// Errors (each naming the component): a sensor or actuator outside the rotor or with
/// invalid numbers; duplicate names; a controller whose input names no sensor axis or
/// whose output names no actuator axis; a controller law that is not continuous SISO.
pub fn assemble(
    model: &StructuralModel,
    sensors: &[Sensor],
    actuators: &[Actuator],
    controllers: &[AxisController],
) -> Result<ClosedLoop> {
    check_unique("sensor", sensors.iter().map(|s| s.name.as_str()))?;
    check_unique("actuator", actuators.iter().map(|s| s.name.as_str()))?;
    check_unique("controller", controllers.iter().map(|s| s.name.as_str()))?;
    let mut plant_in = Vec::new();
    let mut plant_out = Vec::new();
    let mut blocks = Vec::new();
    let mut sensor_axes = Vec::new();
    let mut actuator_axes = Vec::new();
    let mut conn: Vec<(String, String)> = Vec::new();
    let mut ext_in = Vec::new();
    let mut ext_out = Vec::new();
    for s in sensors {
        s.check()?;
        for plane in PLANES {
            let ax = s.axis(plane);
            let row = model.location(&format!("sensor {:?}", s.name), s.position, plane)?;
            plant_out.push((format!("{ax}.w"), row));
            blocks.push(s.block(plane)?);
            conn.push((format!("{ax}.w"), format!("{ax}.in")));
            ext_in.push(format!("{ax}.noise"));
            ext_out.push(ax.clone());
            ext_out.push(format!("{ax}.w"));
            sensor_axes.push(ax);
        }
    }
    for a in actuators {
        a.check()?;
        for plane in PLANES {
            let ax = a.axis(plane);
            let row = model.location(&format!("actuator {:?}", a.name), a.position, plane)?;
            plant_in.push((format!("{ax}.f"), row.clone()));
            plant_out.push((format!("{ax}.w"), row));
            blocks.push(a.block(plane)?);
            let junction = StateSpace::with_names(
                Mat::zeros(0, 0),
                Mat::zeros(0, 1),
                Mat::zeros(1, 0),
                Mat::from_fn(1, 1, |_, _| 1.0),
                SignalNames {
                    inputs: vec![format!("{ax}.u")],
                    outputs: vec![format!("{ax}.u_total")],
                    states: Vec::new(),
                },
                Timebase::Continuous,
            )?;
            blocks.push(junction);
            conn.push((format!("{ax}.w"), format!("{ax}.disp")));
            conn.push((format!("{ax}.force"), format!("{ax}.f")));
            conn.push((format!("{ax}.u_total"), format!("{ax}.cmd")));
            for s in ["f", "u", "noise"] {
                ext_in.push(format!("{ax}.{s}"));
            }
            for s in ["w", "force", "u_total"] {
                ext_out.push(format!("{ax}.{s}"));
            }
            actuator_axes.push(ax);
        }
    }
    for c in controllers {
        let element = format!("controller {:?}", c.name);
        if !sensor_axes.contains(&c.input) {
            return Err(RotorError::Component {
                element,
                problem: format!(
                    "its input {:?} names no sensor axis; sensor axes are {:?}",
                    c.input, sensor_axes
                ),
            });
        }
        if !actuator_axes.contains(&c.output) {
            return Err(RotorError::Component {
                element,
                problem: format!(
                    "its output {:?} names no actuator axis; actuator axes are {:?}",
                    c.output, actuator_axes
                ),
            });
        }
        blocks.push(c.block()?);
        conn.push((c.input.clone(), format!("{}.in", c.name)));
        conn.push((format!("{}.out", c.name), format!("{}.u", c.output)));
        ext_out.push(format!("{}.out", c.name));
    }
    let coords: Vec<usize> = (0..model.order()).collect();
    let plant = model.plant(&coords, &plant_in, &plant_out)?;
    blocks.insert(0, plant);
    let conn_ref: Vec<(&str, &str)> = conn.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    let in_ref: Vec<&str> = ext_in.iter().map(String::as_str).collect();
    let out_ref: Vec<&str> = ext_out.iter().map(String::as_str).collect();
    let system = interconnect(&blocks, &conn_ref, &in_ref, &out_ref)?;
    Ok(ClosedLoop {
        system,
        sensor_axes,
        actuator_axes,
    })
}

/// ISO 14839-3 evaluation zones by the peak of the sensitivity function.
///
/// Limits as commonly quoted from ISO 14839-3:2006 (Table 1): zone A (newly
/// commissioned machines) peak < 3 (9.5 dB); B (unrestricted long-term operation)
/// 3 <= peak < 4 (12 dB); C (restricted operation) 4 <= peak < 5 (14 dB); D (damage may
/// occur) peak >= 5. Boundary values belong to the worse zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum IsoZone {
    /// Peak sensitivity < 3.
    A,
    /// 3 <= peak < 4.
    B,
    /// 4 <= peak < 5.
    C,
    /// Peak >= 5.
    D,
}

/// The ISO 14839-3 zone of a peak sensitivity (absolute value, not dB).
pub fn iso_14839_zone(peak: f64) -> IsoZone {
    if peak < 3.0 {
        IsoZone::A
    } else if peak < 4.0 {
        IsoZone::B
    } else if peak < 5.0 {
        IsoZone::C
    } else {
        IsoZone::D
    }
}

/// The sensitivity of one AMB axis with all other loops closed.
#[derive(Debug, Clone)]
pub struct AxisSensitivity {
    /// The actuator axis, e.g. `A1.x`.
    pub axis: String,
    /// `S(s)` from `axis.u` to `axis.u_total`: `1 / (1 + L)` with the other loops closed.
    pub system: StateSpace,
    /// Peak `|S(j w)|`.
    pub peak: f64,
    /// Frequency of the peak, Hz.
    pub peak_hz: f64,
    /// ISO 14839-3 zone of the peak.
    pub zone: IsoZone,
}

impl ClosedLoop {
    /// The EIGS table (spec Table 8.3) of the closed-loop system matrix, with its
    /// stability verdict `stable`.
    pub fn eigen_table(&self) -> Result<EigenTable> {
        Ok(EigenTable::from_matrix(self.system.a())?)
    }

    /// The SISO channel from external input `input` to external output `output`.
    /// Errors name the unknown signal.
    pub fn channel(&self, input: &str, output: &str) -> Result<StateSpace> {
        let names = self.system.names();
        let i = names
            .input_index(input)
            .ok_or_else(|| RotorError::Component {
                element: format!("input {input:?}"),
                problem: format!(
                    "the closed loop has no such input; inputs are {:?}",
                    names.inputs
                ),
            })?;
        let o = names
            .output_index(output)
            .ok_or_else(|| RotorError::Component {
                element: format!("output {output:?}"),
                problem: format!(
                    "the closed loop has no such output; outputs are {:?}",
                    names.outputs
                ),
            })?;
        let (a, b, c, d) = (
            self.system.a(),
            self.system.b(),
            self.system.c(),
            self.system.d(),
        );
        let n = a.nrows();
        Ok(StateSpace::with_names(
            a.clone(),
            Mat::from_fn(n, 1, |r, _| b[(r, i)]),
            Mat::from_fn(1, n, |_, s| c[(o, s)]),
            Mat::from_fn(1, 1, |_, _| d[(o, i)]),
            SignalNames {
                inputs: vec![input.to_string()],
                outputs: vec![output.to_string()],
                states: names.states.clone(),
            },
            Timebase::Continuous,
        )?)
    }

    /// The sensitivity of actuator axis `axis` (e.g. `A1.x`) with the other loops closed,
    /// from the closed-loop model (`S = u_total / u`), its peak over a logarithmic grid
    /// (0.1 Hz to 3 x the largest closed-loop pole magnitude, 200 points a decade, plus
    /// points around each lightly damped closed-loop pole as
    /// [`refine_grid`](ambkit_lti::freqresp::refine_grid) places them, then refined by
    /// golden section) and its ISO 14839-3 zone. Errors: unknown axis; an
    /// unstable closed loop (the peak of S is then meaningless).
    pub fn sensitivity(&self, axis: &str) -> Result<AxisSensitivity> {
        let s = self.channel(&format!("{axis}.u"), &format!("{axis}.u_total"))?;
        let table = self.eigen_table()?;
        if !table.stable {
            return Err(RotorError::Component {
                element: format!("actuator axis {axis:?}"),
                problem: "the closed loop is unstable, so its sensitivity peak is meaningless"
                    .into(),
            });
        }
        let eig = ambkit_lti::eigen::eigenvalues(self.system.a())?;
        let wmax = eig.iter().map(|l| l.norm()).fold(1.0_f64, f64::max) * 3.0;
        let wmin = 2.0 * PI * 0.1;
        let decades = (wmax / wmin).log10().max(1.0);
        let npts = (200.0 * decades).ceil() as usize + 1;
        let even: Vec<f64> = (0..npts)
            .map(|k| wmin * 10f64.powf(decades * k as f64 / (npts - 1) as f64))
            .collect();
        // Extra points at the lightly damped closed-loop poles, so that a narrow
        // resonance peak is bracketed before the golden-section refinement.
        let omega = refine_grid(&even, &eig);
        let resp = frequency_response(
            &s,
            &omega,
            &FrequencyOptions {
                method: FrequencyMethod::Hessenberg,
            },
        )?;
        let mags: Vec<f64> = resp.channel(0, 0).iter().map(|v| v.norm()).collect();
        let (kmax, _) = mags
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (k, &m)| if m > acc.1 { (k, m) } else { acc },
            );
        let mag =
            |w: f64| -> Result<f64> { Ok(evaluate(&s, Complex64::new(0.0, w))?[(0, 0)].norm()) };
        let (mut lo, mut hi) = (
            omega[kmax.saturating_sub(1)].ln(),
            omega[(kmax + 1).min(omega.len() - 1)].ln(),
        );
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let a = hi - g * (hi - lo);
            let b = lo + g * (hi - lo);
            if mag(a.exp())? > mag(b.exp())? {
                hi = b;
            } else {
                lo = a;
            }
        }
        let wpk = (0.5 * (lo + hi)).exp();
        let refined = mag(wpk)?;
        let (peak, w) = if refined >= mags[kmax] {
            (refined, wpk)
        } else {
            (mags[kmax], omega[kmax])
        };
        Ok(AxisSensitivity {
            axis: axis.to_string(),
            system: s,
            peak,
            peak_hz: w / (2.0 * PI),
            zone: iso_14839_zone(peak),
        })
    }
}

/// Pole or zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum PoleZeroKind {
    /// A pole of the transfer function.
    Pole,
    /// A zero of the transfer function.
    Zero,
}

/// One row of the poles and zeros table (spec Tables 8.1/8.2): one per real root or
/// complex pair.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PoleZeroRow {
    /// Natural frequency `|lambda| / 2 pi`, Hz.
    pub hz: f64,
    /// Damping ratio `-Re lambda / |lambda|`, percent; `None` (JSON `null`) for a
    /// root at the origin, whose damping is undefined.
    pub damping_percent: Option<f64>,
    /// Pole or zero.
    pub kind: PoleZeroKind,
    /// Real part of the root, rad/s.
    pub re: f64,
    /// Imaginary part of the root (upper half plane for a pair), rad/s.
    pub im: f64,
}

/// A mode whose actuator and sensor displacements have opposite signs: a node between
/// the two devices, a non-collocated pole/zero pair (spec 8.14.2-8.14.3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InterlacingViolation {
    /// Mode number, 1-based, ascending frequency (mode 1: the lowest, e.g. rigid).
    pub mode: usize,
    /// Undamped natural frequency, Hz.
    pub hz: f64,
    /// Modal residue `phi(sensor) phi(actuator)` (mass-normalized); negative here.
    pub residue: f64,
}

/// The actuator-to-sensor poles and zeros of one plane with the interlacing check.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PoleZeroTable {
    /// Poles and zeros sorted by frequency.
    pub rows: Vec<PoleZeroRow>,
    /// Modal residues `phi_i(sensor) phi_i(actuator)` of every mode, ascending frequency.
    pub residues: Vec<f64>,
    /// Modes whose residue is negative (relative to 1e-9 of the largest).
    pub violations: Vec<InterlacingViolation>,
}

/// The rows of the roots in the upper half plane (one per conjugate pair). A root
/// within the cluster tolerance of [`ambkit_lti::stability`] of the origin
/// (`|lambda| <= sqrt(1000 eps)` times the largest `|lambda|`, the splitting of a
/// double zero: rigid-body modes) is reported at the origin, 0 Hz with undefined
/// damping, one row per two such roots (a double root is one pair), rounded up.
fn rows_of(roots: &[Complex64], kind: PoleZeroKind) -> Vec<PoleZeroRow> {
    let scale = roots
        .iter()
        .map(|r| r.norm())
        .fold(0.0_f64, f64::max)
        .max(1e-300);
    let origin = ambkit_lti::stability::StabilityTolerance::from_scale(scale).cluster;
    let at_origin = roots.iter().filter(|r| r.norm() <= origin).count();
    let zero = PoleZeroRow {
        hz: 0.0,
        damping_percent: None,
        kind,
        re: 0.0,
        im: 0.0,
    };
    let mut rows = vec![zero; at_origin.div_ceil(2)];
    rows.extend(
        roots
            .iter()
            .filter(|r| r.norm() > origin)
            .filter(|r| r.im >= -1e-12 * scale - 1e-12)
            .filter(|r| !(r.im.abs() > 1e-12 * scale && r.im < 0.0))
            .map(|&root| {
                let w = root.norm();
                PoleZeroRow {
                    hz: w / (2.0 * PI),
                    damping_percent: Some(-100.0 * root.re / w),
                    kind,
                    re: root.re,
                    im: root.im,
                }
            }),
    );
    rows
}

/// The plant transfer function of one plane from the actuator's force to the sensor's
/// displacement (open loop, structural model only), its poles, zeros and the interlacing
/// check by modal residues: for each undamped planar mode `phi_i`, the residue
/// `phi_i(sensor) phi_i(actuator)` is positive for every mode when the devices are
/// collocated; a negative one marks a non-collocated pole/zero pair.
///
/// Errors: the device positions outside the rotor; a plane coupled to the other.
pub fn pole_zero_table(
    model: &StructuralModel,
    actuator: &Actuator,
    sensor: &Sensor,
    plane: Plane,
) -> Result<PoleZeroTable> {
    let coords = model.plane_coordinates(plane)?;
    let ra = model.location(
        &format!("actuator {:?}", actuator.name),
        actuator.position,
        plane,
    )?;
    let rs = model.location(&format!("sensor {:?}", sensor.name), sensor.position, plane)?;
    let plant = model.plant(
        &coords,
        &[("f".to_string(), ra.clone())],
        &[("w".to_string(), rs.clone())],
    )?;
    let poles = ambkit_lti::eigen::eigenvalues(plant.a())?;
    let zs = zeros(&plant)?;
    let mut rows = rows_of(&poles, PoleZeroKind::Pole);
    rows.extend(rows_of(&zs, PoleZeroKind::Zero));
    rows.sort_by(|a, b| a.hz.total_cmp(&b.hz));
    let n = coords.len();
    let sub = |a: &Mat<f64>| Mat::from_fn(n, n, |i, j| a[(coords[i], coords[j])]);
    let (vals, phi) = generalized_symmetric(&sub(&model.m), &sub(&model.k), n, "plant plane")?;
    let residues: Vec<f64> = (0..phi.ncols())
        .map(|i| {
            let b: f64 = (0..n).map(|r| ra[coords[r]] * phi[(r, i)]).sum();
            let c: f64 = (0..n).map(|r| rs[coords[r]] * phi[(r, i)]).sum();
            b * c
        })
        .collect();
    let big = residues.iter().map(|r| r.abs()).fold(0.0_f64, f64::max);
    let violations = residues
        .iter()
        .enumerate()
        .filter(|(_, r)| **r < -1e-9 * big)
        .map(|(i, &r)| InterlacingViolation {
            mode: i + 1,
            hz: vals[i].max(0.0).sqrt() / (2.0 * PI),
            residue: r,
        })
        .collect();
    Ok(PoleZeroTable {
        rows,
        residues,
        violations,
    })
}
