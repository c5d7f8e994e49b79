//! The planar force-and-moment actuators of spec 2.11.6 (figs 2.10 and 2.11).

use faer::Mat;

use super::{Actuator, positive};
use crate::current_selection::CurrentSelection;
use crate::error::{MagneticsError, Result};
use crate::force::ForceComponent;
use crate::network::{AirGap, MagneticNetwork};

/// Parameters of [`planar_five_leg`] and [`planar_six_leg`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlanarParams {
    /// Nominal gap g0 of every leg, m.
    pub gap: f64,
    /// Gap area A_g of the full legs, m^2; the paired x legs have `A_g / 2`.
    pub leg_area: f64,
    /// Turns N on every leg.
    pub turns: f64,
    /// Lateral offset d of the paired x legs from the x axis, m (legs at `y = +-d`), the
    /// lever of the moment about z.
    pub offset: f64,
    /// Distance of the pole faces from the reference point along their normals, m
    /// (>= 0; it changes no gap or moment of these legs and only places the levers).
    pub reach: f64,
}

/// One leg: normal direction, lever (x, y) and area factor.
struct Leg {
    name: &'static str,
    normal: [f64; 3],
    lever: [f64; 2],
    area_factor: f64,
}

fn build(params: &PlanarParams, legs: &[Leg]) -> Result<MagneticNetwork> {
    positive("planar actuator", "gap", params.gap)?;
    positive("planar actuator", "leg area", params.leg_area)?;
    positive("planar actuator", "turns", params.turns)?;
    positive("planar actuator", "offset", params.offset)?;
    if !(params.reach.is_finite() && params.reach >= 0.0) {
        return Err(MagneticsError::InvalidParameter {
            element: "planar actuator".into(),
            quantity: "reach",
            value: params.reach,
            valid: "finite and >= 0 m".into(),
        });
    }
    let mut net = MagneticNetwork::new();
    let rotor = net.add_node("rotor (armature)");
    let stator = net.add_node("stator");
    let mut gaps = Vec::with_capacity(legs.len());
    for leg in legs {
        let gap = AirGap {
            area: params.leg_area * leg.area_factor,
            length: params.gap,
            normal: leg.normal,
            lever: [leg.lever[0], leg.lever[1], 0.0],
        };
        gaps.push(net.add_air_gap(format!("{} gap", leg.name), rotor, stator, gap)?);
    }
    for (leg, id) in legs.iter().zip(gaps) {
        net.add_coil(format!("{} coil", leg.name), params.turns, &[(id, 1.0)])?;
    }
    Ok(net)
}

fn selection(rows: &[[f64; 4]]) -> Result<CurrentSelection> {
    CurrentSelection::new(
        Mat::from_fn(rows.len(), 4, |i, j| rows[i][j]),
        vec!["i_x".into(), "i_y".into(), "i_theta".into(), "I_b".into()],
    )
}

/// The five-leg planar actuator of spec 2.11.6 (fig 2.10): fx, fy and the moment about z.
///
/// Legs (in the text's order, gap at a pose `g = g0 - n . (t + theta x r)`):
/// 1: normal +x, area A_g (`g_1 = g0 - x`); 2: +y, A_g (`g_2 = g0 - y`);
/// 3: -x at `y = +d`, A_g/2 (`g_3 = g0 + x - d theta`); 4: -x at `y = -d`, A_g/2
/// (`g_4 = g0 + x + d theta`); 5: -y, A_g (`g_5 = g0 + y`). No iron: 2 nodes, 5 gaps,
/// 4 loops, 1 node equation.
///
/// Selection: the text's `C` (columns `i_x, i_y, i_theta, I_b`), *before* the projection
/// of 2.11.6; project it with [`CurrentSelection::project_out_null_currents`] to get the
/// printed `C = [1.2 0 0 0.8; ...]` (the forces are the same). Components: fx, fy, mz.
pub fn planar_five_leg(params: &PlanarParams) -> Result<Actuator> {
    let (r, d) = (params.reach, params.offset);
    let legs = [
        Leg {
            name: "leg 1",
            normal: [1.0, 0.0, 0.0],
            lever: [r, 0.0],
            area_factor: 1.0,
        },
        Leg {
            name: "leg 2",
            normal: [0.0, 1.0, 0.0],
            lever: [0.0, r],
            area_factor: 1.0,
        },
        Leg {
            name: "leg 3",
            normal: [-1.0, 0.0, 0.0],
            lever: [-r, d],
            area_factor: 0.5,
        },
        Leg {
            name: "leg 4",
            normal: [-1.0, 0.0, 0.0],
            lever: [-r, -d],
            area_factor: 0.5,
        },
        Leg {
            name: "leg 5",
            normal: [0.0, -1.0, 0.0],
            lever: [0.0, -r],
            area_factor: 1.0,
        },
    ];
    let network = build(params, &legs)?;
    let selection = selection(&[
        [1.0, 0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0, -1.0],
        [-1.0, 0.0, 1.0, 1.0],
        [-1.0, 0.0, -1.0, 1.0],
        [0.0, 1.0, 0.0, -1.0],
    ])?;
    Ok(Actuator {
        network,
        selection,
        components: vec![ForceComponent::Fx, ForceComponent::Fy, ForceComponent::Mz],
    })
}

/// The six-leg planar actuator of spec 2.11.6 (fig 2.11): the five-leg actuator with a
/// second +x leg, so both sides have a pair of half-area legs at `y = +-d`.
///
/// Legs: 1: +x at `y = +d`, A_g/2; 2: +y, A_g; 3: -x at `y = +d`, A_g/2;
/// 4: -x at `y = -d`, A_g/2; 5: -y, A_g; 6: +x at `y = -d`, A_g/2. No iron: 2 nodes,
/// 6 gaps, 5 loops, 1 node equation.
///
/// Selection: the text's `C = (1/3)[3 0 -3 2; 0 -3 0 -4; -3 0 3 2; -3 0 -3 2; 0 3 0 -4;
/// 3 0 3 2]` (already orthogonal to null(N)). Components: fx, fy, mz.
pub fn planar_six_leg(params: &PlanarParams) -> Result<Actuator> {
    let (r, d) = (params.reach, params.offset);
    let legs = [
        Leg {
            name: "leg 1",
            normal: [1.0, 0.0, 0.0],
            lever: [r, d],
            area_factor: 0.5,
        },
        Leg {
            name: "leg 2",
            normal: [0.0, 1.0, 0.0],
            lever: [0.0, r],
            area_factor: 1.0,
        },
        Leg {
            name: "leg 3",
            normal: [-1.0, 0.0, 0.0],
            lever: [-r, d],
            area_factor: 0.5,
        },
        Leg {
            name: "leg 4",
            normal: [-1.0, 0.0, 0.0],
            lever: [-r, -d],
            area_factor: 0.5,
        },
        Leg {
            name: "leg 5",
            normal: [0.0, -1.0, 0.0],
            lever: [0.0, -r],
            area_factor: 1.0,
        },
        Leg {
            name: "leg 6",
            normal: [1.0, 0.0, 0.0],
            lever: [r, -d],
            area_factor: 0.5,
        },
    ];
    let network = build(params, &legs)?;
    let t = 1.0 / 3.0;
    let selection = selection(&[
        [1.0, 0.0, -1.0, 2.0 * t],
        [0.0, -1.0, 0.0, -4.0 * t],
        [-1.0, 0.0, 1.0, 2.0 * t],
        [-1.0, 0.0, -1.0, 2.0 * t],
        [0.0, 1.0, 0.0, -4.0 * t],
        [1.0, 0.0, 1.0, 2.0 * t],
    ])?;
    Ok(Actuator {
        network,
        selection,
        components: vec![ForceComponent::Fx, ForceComponent::Fy, ForceComponent::Mz],
    })
}
