//! The peer-bench ROSS rotor (shared/peer-bench README section 4) and its AMB closed
//! loop, shared by the rotor benches.
#![allow(dead_code, reason = "each bench uses a subset")]

use ambkit_rotor::closed_loop::StructuralModel;
use ambkit_rotor::controller::pd;
use ambkit_rotor::{
    Actuator, AxisController, ClosedLoop, DiskElement, Dynamics, Material, NodeId, RayleighDamping,
    Rotor, Sensor, ShaftElement, Support, assemble,
};

/// The benchmark rotor's shaft (n elements over 1.5 m, 50 mm) with its two disks;
/// `damping` adds stiffness-proportional shaft damping `damping K`.
fn shaft_with_disks(n: usize, damping: f64) -> ambkit_rotor::rotor::RotorBuilder {
    let steel = Material::steel();
    let le = 1.5 / n as f64;
    let disk = |node| DiskElement::from_geometry(NodeId(node), &steel, 0.07, 0.05, 0.28);
    let shaft = (0..n).map(move |_| {
        let e = ShaftElement::new(le, 0.0, 0.05, steel);
        if damping > 0.0 {
            e.with_rayleigh(RayleighDamping {
                mass: 0.0,
                stiffness: damping,
            })
        } else {
            e
        }
    });
    Rotor::builder()
        .shaft(shaft)
        .disk(disk(3 * n / 10))
        .disk(disk(7 * n / 10))
}

/// The benchmark rotor on its two isotropic bearings (1e7 N/m, 1e3 N s/m).
pub fn benchmark_rotor(n: usize) -> Rotor {
    shaft_with_disks(n, 0.0)
        .support(Support::isotropic(NodeId(0), 1e7, 1e3))
        .support(Support::isotropic(NodeId(n), 1e7, 1e3))
        .build()
        .unwrap()
}

/// The same shaft (with `1e-7 K` shaft damping) on two magnetic bearings at the ends:
/// amplifier/magnetics with a 2 kHz bandwidth and negative stiffness, ideal sensors, PD
/// controllers with roll-off, gyroscopics at 1000 rad/s. Returns the structural model
/// and the closed loop (416 states for n = 50).
pub fn amb_closed_loop(n: usize) -> (StructuralModel, ClosedLoop) {
    let rotor = shaft_with_disks(n, 1e-7).build().unwrap();
    let model = StructuralModel::full(&rotor, 1000.0).unwrap();
    let z1 = rotor.node_positions()[n];
    let sensors = [Sensor::ideal("S1", 0.0), Sensor::ideal("S2", z1)];
    let amb =
        |name: &str, z: f64| Actuator::new(name, z, 1.0, 100.0, 1e6, Dynamics::first_order_hz(2e3));
    let actuators = [amb("A1", 0.0), amb("A2", z1)];
    // stiffness 2e5 N/m per volt-metre -> 2e7 N/m, lead for damping, roll-off at 20 kHz
    let law = vec![pd(2e5, 4e-4, 8e-6).unwrap()];
    let ctrl: Vec<AxisController> = ["1", "2"]
        .iter()
        .flat_map(|b| {
            ["x", "y"].map(|ax| {
                AxisController::new(
                    &format!("C{b}{ax}"),
                    &format!("S{b}.{ax}"),
                    &format!("A{b}.{ax}"),
                    law.clone(),
                )
            })
        })
        .collect();
    let cl = assemble(&model, &sensors, &actuators, &ctrl).unwrap();
    (model, cl)
}
