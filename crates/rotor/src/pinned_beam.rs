//! The pinned beam of spec 8.13.1/8.15.1 as a fixture: a 60 cm uniform steel beam pinned
//! 10 cm from its left end, an actuator at 45 cm and a sensor at 50 cm (or collocated at
//! 45 cm, or at 40 cm), modal damping in each mode, the plant truncated to the rigid
//! pivot mode plus five flexible modes per plane, and the controllers of 8.15.1-8.15.2.
//!
//! The beam is the book's: Timoshenko elements (Cowper's shear coefficient from
//! Poisson's ratio) of steel with `E = 2.06e11 Pa`, `rho = 7850 kg/m^3`, `nu = 0.3`
//! ([`book_material`]), 60 elements of 1 cm. The text says 1 cm diameter, but its
//! numbers fit a 1 inch (25.4 mm) beam: with 1 inch the second and sixth modes are at
//! about 305 Hz and 3701 Hz, bracketed by the interlacing-repair pairs 280/320 Hz and
//! 3500/3900 Hz; with 1 cm they would be at about 121 Hz and 1531 Hz. The diameter
//! is a parameter ([`DIAMETER_MODELLED`] is the default, [`DIAMETER_PRINTED`] the
//! printed value), and so is the material (ROSS's `steel` preset,
//! `Material::steel()`, was the fixture's material before issue 12).
//!
//! Table 8.3's controller is the printed `H_ir` in series with the PID in series
//! form `9e6 (0.00186 s + 1)(s + 33) / (s (0.000124 s + 1))` ([`table_8_3_pid`]);
//! the text's sum form ([`printed_pid_sum`]) and its rounded expansion
//! ([`printed_pid_expanded`]) are kept for comparison.

use ambkit_lti::TransferFunction;

use crate::closed_loop::{ClosedLoop, StructuralModel, assemble};
use crate::components::{Actuator, Sensor};
use crate::controller::{AxisController, pid_expanded, pid_series, pid_sum, pole_zero_pair};
use crate::element::NodeId;
use crate::error::Result;
use crate::lumped::Constraint;
use crate::material::Material;
use crate::modal::Plane;
use crate::reduction::{ModalReductionOptions, modal_reduction};
use crate::rotor::Rotor;
use crate::shaft::ShaftElement;

/// Beam length, m.
pub const LENGTH: f64 = 0.6;
/// Pin position, m from the left end.
pub const PIN: f64 = 0.1;
/// Actuator position, m.
pub const ACTUATOR: f64 = 0.45;
/// The diameter the text prints (1 cm), which does not fit its frequencies.
pub const DIAMETER_PRINTED: f64 = 0.01;
/// The diameter that fits the text's numbers: 1 inch.
pub const DIAMETER_MODELLED: f64 = 0.0254;

/// The book's beam material: steel with density 7850 kg/m^3, `E = 2.06e11 Pa` and
/// Poisson's ratio 0.3 (`G = E / 2.6 = 7.923e10 Pa`).
pub fn book_material() -> Material {
    Material::from_poisson(7850.0, 2.06e11, 0.3)
}

/// The pinned-beam fixture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinnedBeam {
    /// Outer diameter, m.
    pub diameter: f64,
    /// Modal damping ratio of every mode (0.005 or 0.02 in the text).
    pub damping: f64,
    /// Sensor position, m (0.5, 0.45 collocated, or 0.4).
    pub sensor_position: f64,
    /// Number of shaft elements (1 cm each for 60).
    pub elements: usize,
    /// Retained modes per plane (rigid pivot mode plus five flexible: 6).
    pub modes: usize,
    /// The beam material ([`book_material`] by default).
    pub material: Material,
}

impl PinnedBeam {
    /// The beam of 8.15.1 with the given diameter, damping ratio and sensor position;
    /// the book's material, 60 elements, 6 retained modes per plane.
    pub fn new(diameter: f64, damping: f64, sensor_position: f64) -> Self {
        Self {
            diameter,
            damping,
            sensor_position,
            elements: 60,
            modes: 6,
            material: book_material(),
        }
    }

    /// The same beam of another material.
    pub fn with_material(self, material: Material) -> Self {
        Self { material, ..self }
    }

    /// The finite-element beam (Timoshenko elements with Cowper's shear coefficient)
    /// with the pin.
    pub fn rotor(&self) -> Result<Rotor> {
        let m = self.material;
        let le = LENGTH / self.elements as f64;
        let pin = (PIN / le).round() as usize;
        Rotor::builder()
            .shaft((0..self.elements).map(|_| ShaftElement::new(le, 0.0, self.diameter, m)))
            .constraint(Constraint::pinned(NodeId(pin)))
            .build()
    }

    /// The truncated modal plant with modal damping.
    pub fn model(&self) -> Result<StructuralModel> {
        let rotor = self.rotor()?;
        let red = modal_reduction(
            &rotor,
            0.0,
            &ModalReductionOptions {
                modes: self.modes,
                supported_modes: false,
            },
        )?;
        StructuralModel::reduced(&rotor, &red).with_modal_damping(self.damping)
    }

    /// The sensor `S` at the sensor position (ideal, output in m).
    pub fn sensor(&self) -> Sensor {
        Sensor::ideal("S", self.sensor_position)
    }

    /// The ideal force actuator `A` at 45 cm.
    pub fn actuator(&self) -> Actuator {
        Actuator::ideal_force("A", ACTUATOR)
    }

    /// Axis controllers `C.x` (S.x -> A.x) and `C.y` with the law `factors`.
    pub fn controllers(&self, factors: &[TransferFunction]) -> Vec<AxisController> {
        [Plane::Xz, Plane::Yz]
            .into_iter()
            .map(|p| {
                let s = crate::components::axis_suffix(p);
                AxisController::new(
                    &format!("C{s}"),
                    &format!("S.{s}"),
                    &format!("A.{s}"),
                    factors.to_vec(),
                )
            })
            .collect()
    }

    /// The assembled closed loop with the law `factors` in both planes.
    pub fn closed_loop(&self, factors: &[TransferFunction]) -> Result<ClosedLoop> {
        assemble(
            &self.model()?,
            &[self.sensor()],
            &[self.actuator()],
            &self.controllers(factors),
        )
    }
}

/// The interlacing repair of 8.15.1 built exactly from its stated data: zeros at 280 Hz
/// and poles at 320 Hz, zeros at 3500 Hz and poles at 3900 Hz, all with damping `zeta`.
pub fn interlacing_repair(zeta: f64) -> Result<Vec<TransferFunction>> {
    Ok(vec![
        pole_zero_pair(280.0, zeta, 320.0, zeta)?,
        pole_zero_pair(3500.0, zeta, 3900.0, zeta)?,
    ])
}

/// `H_ir` as printed in 8.15.1 (0.5 % damping stated).
pub fn printed_interlacing_repair_0_5() -> Result<Vec<TransferFunction>> {
    Ok(vec![
        TransferFunction::new(vec![1.3061, 11.489, 4.0426e6], vec![1.0, 10.053, 4.0426e6])?,
        TransferFunction::new(vec![1.2416, 136.53, 6.0047e8], vec![1.0, 122.52, 6.0047e8])?,
    ])
}

/// `H_ir` as printed in 8.15.2 (2 % damping stated).
pub fn printed_interlacing_repair_2_0() -> Result<Vec<TransferFunction>> {
    Ok(vec![
        TransferFunction::new(vec![1.3, 46.0, 4.04e6], vec![1.0, 40.2, 4.04e6])?,
        TransferFunction::new(vec![1.24, 546.0, 6.0e8], vec![1.0, 490.0, 6.0e8])?,
    ])
}

/// `H_PID` of 8.15.1 in its sum form `3e8/s + 9e6 (0.00186 s + 1)/(0.000124 s + 1)`.
pub fn printed_pid_sum() -> Result<TransferFunction> {
    pid_sum(3e8, 9e6, 0.00186, 0.000124)
}

/// `H_PID` of Table 8.3 in series form
/// `9e6 (0.00186 s + 1)(s + 33) / (s (0.000124 s + 1))`: the PD of 8.15.1 (pole-zero
/// ratio 15) times the integrator `(s + 33)/s` with its zero at 33 rad/s (5.25 Hz, the
/// text's "put it at 5 Hz").
pub fn table_8_3_pid() -> Result<TransferFunction> {
    pid_series(9e6, 0.00186, 33.0, 1.0 / 15.0)
}

/// `H_PID` of 8.15.1 in its expanded form
/// `9e6 (0.00186 s^2 + 1.0041 s + 33.3)/(0.000124 s^2 + s)`.
pub fn printed_pid_expanded() -> Result<TransferFunction> {
    pid_expanded(9e6, 0.00186, 1.0041, 33.3, 0.000124)
}
