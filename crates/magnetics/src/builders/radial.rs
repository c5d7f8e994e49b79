//! Radial actuators: heteropolar stators with any number of poles (spec 2.11.2-2.11.5),
//! the three-pole stator with finite iron permeability (2.11.3), and the homopolar
//! permanent-magnet-biased actuator (fig 2.5).

use std::f64::consts::PI;

use faer::Mat;

use super::{Actuator, IronSegment, finite, positive, radial};
use crate::current_selection::CurrentSelection;
use crate::error::{MagneticsError, Result};
use crate::force::ForceComponent;
use crate::material::Material;
use crate::network::{AirGap, MagneticNetwork, NodeId, PermanentMagnet};

/// Parameters of [`heteropolar`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeteropolarParams {
    /// Pole angles from the x axis, rad, in order round the stator (at least 2).
    pub pole_angles: Vec<f64>,
    /// Nominal air gap g0 of every pole, m.
    pub gap: f64,
    /// Pole-face area A of every pole, m^2.
    pub pole_area: f64,
    /// Turns N of the coil on every pole.
    pub turns: f64,
    /// Optional pole legs (pole face to back iron), one per pole; `None`: ideal.
    pub pole_leg: Option<IronSegment>,
    /// Optional stator back iron: a ring of one segment between each pair of adjacent
    /// pole roots, so each pole's flux splits both ways round the ring according to the
    /// segments' reluctances ("flux splitting"). `None`: the pole roots share one node
    /// (ideal back iron, no splitting modelled).
    pub back_iron: Option<IronSegment>,
    /// Optional rotor (journal) iron: a ring of one segment between the points under
    /// adjacent poles. `None`: the rotor surface is one node.
    pub rotor_iron: Option<IronSegment>,
    /// Optional leakage permeance between adjacent pole faces, H (needs `pole_leg`, so the
    /// faces are distinct nodes).
    pub pole_leakage: Option<f64>,
    /// Radius of the rotor surface, m (>= 0), for the gap levers `r = (R cos, R sin, z)`;
    /// radial gaps do not change with a rotation about z.
    pub rotor_radius: f64,
    /// Axial position z of the stator plane from the rotor reference point, m; with it
    /// tilts about x and y move the gaps (for rotor models with two bearings).
    pub axial_position: f64,
}

impl HeteropolarParams {
    /// A symmetric stator of `poles` poles at `first_angle + 2 pi k / poles`, ideal iron.
    pub fn symmetric(poles: usize, first_angle: f64, gap: f64, pole_area: f64, turns: f64) -> Self {
        HeteropolarParams {
            pole_angles: symmetric_angles(poles, first_angle),
            gap,
            pole_area,
            turns,
            pole_leg: None,
            back_iron: None,
            rotor_iron: None,
            pole_leakage: None,
            rotor_radius: 0.0,
            axial_position: 0.0,
        }
    }
}

/// `n` angles `first + 2 pi k / n`, k = 0..n.
pub(crate) fn symmetric_angles(n: usize, first: f64) -> Vec<f64> {
    (0..n)
        .map(|k| first + 2.0 * PI * k as f64 / n as f64)
        .collect()
}

/// A heteropolar radial stator: one pole per angle, a coil of `turns` turns on each.
///
/// Network: pole `k` is the gap `k` (from the rotor node under it to its pole face,
/// normal `(cos theta_k, sin theta_k, 0)`), then its leg to its root on the back iron
/// when `pole_leg` is given; back-iron segments run from root `k` to root `k+1`, rotor
/// segments from rotor point `k` to `k+1` (ring order), leakage from face `k` to face
/// `k+1`. Coil `k` links the leg of pole `k` (or its gap without legs) with sense +1, so
/// positive currents drive flux from the rotor into the pole.
///
/// Branch order: gaps, then legs, back iron, rotor iron, leakage (each in pole order).
/// Counts: `n` gaps; nodes `2 + (legs ? n : 0) + (back ? n - 1 : 0) + (rotor ? n - 1 : 0)`.
///
/// Selection: the rule of 2.11.5 ([`CurrentSelection::heteropolar`]) for an even number
/// of poles, otherwise the identity. Components: fx, fy.
pub fn heteropolar(params: &HeteropolarParams) -> Result<Actuator> {
    let n = check_radial_poles(
        "heteropolar stator",
        "number of poles",
        &params.pole_angles,
        params.gap,
        params.pole_area,
        params.turns,
    )?;
    finite(
        "heteropolar stator",
        "axial position",
        params.axial_position,
    )?;
    check_rotor_radius("heteropolar stator", params.rotor_radius)?;
    for (name, seg) in [
        ("pole leg", &params.pole_leg),
        ("back iron", &params.back_iron),
        ("rotor iron", &params.rotor_iron),
    ] {
        if let Some(s) = seg {
            s.validate(&format!("heteropolar stator: {name}"))?;
        }
    }
    if let Some(p) = params.pole_leakage {
        positive("heteropolar stator", "pole leakage permeance", p)?;
        if params.pole_leg.is_none() {
            return Err(MagneticsError::InvalidParameter {
                element: "heteropolar stator".into(),
                quantity: "pole leakage permeance",
                value: p,
                valid: "pole-to-pole leakage needs pole legs (pole_leg), so that the pole faces \
                        are distinct nodes"
                    .into(),
            });
        }
    }

    let mut net = MagneticNetwork::new();
    let root: Vec<NodeId> = match params.back_iron {
        Some(_) => (0..n)
            .map(|k| net.add_node(format!("back iron at pole {}", k + 1)))
            .collect(),
        None => vec![net.add_node("stator back iron"); n],
    };
    let face: Vec<NodeId> = match params.pole_leg {
        Some(_) => (0..n)
            .map(|k| net.add_node(format!("pole {} face", k + 1)))
            .collect(),
        None => root.clone(),
    };
    let rotor: Vec<NodeId> = match params.rotor_iron {
        Some(_) => (0..n)
            .map(|k| net.add_node(format!("rotor under pole {}", k + 1)))
            .collect(),
        None => vec![net.add_node("rotor"); n],
    };
    let mut gaps = Vec::with_capacity(n);
    for (k, &theta) in params.pole_angles.iter().enumerate() {
        let normal = radial(theta);
        let gap = AirGap {
            area: params.pole_area,
            length: params.gap,
            normal,
            lever: [
                params.rotor_radius * normal[0],
                params.rotor_radius * normal[1],
                params.axial_position,
            ],
        };
        gaps.push(net.add_air_gap(format!("gap {}", k + 1), rotor[k], face[k], gap)?);
    }
    let mut coil_branch = gaps.clone();
    if let Some(leg) = &params.pole_leg {
        for k in 0..n {
            coil_branch[k] =
                net.add_iron(format!("pole {} leg", k + 1), face[k], root[k], leg.path())?;
        }
    }
    // A two-pole ring has one segment per side; more poles close the ring.
    let ring = if n == 2 { 1 } else { n };
    if let Some(back) = &params.back_iron {
        for k in 0..ring {
            let j = (k + 1) % n;
            net.add_iron(
                format!("back iron {}-{}", k + 1, j + 1),
                root[k],
                root[j],
                back.path(),
            )?;
        }
    }
    if let Some(rot) = &params.rotor_iron {
        for k in 0..ring {
            let j = (k + 1) % n;
            net.add_iron(
                format!("rotor iron {}-{}", k + 1, j + 1),
                rotor[k],
                rotor[j],
                rot.path(),
            )?;
        }
    }
    if let Some(p) = params.pole_leakage {
        for k in 0..ring {
            let j = (k + 1) % n;
            net.add_leakage(
                format!("leakage pole {}-{}", k + 1, j + 1),
                face[k],
                face[j],
                p,
            )?;
        }
    }
    for (k, &b) in coil_branch.iter().enumerate() {
        net.add_coil(format!("pole {} coil", k + 1), params.turns, &[(b, 1.0)])?;
    }
    let selection = if n % 2 == 0 {
        CurrentSelection::heteropolar(&params.pole_angles)?
    } else {
        CurrentSelection::identity(n)?
    };
    Ok(Actuator {
        network: net,
        selection,
        components: vec![ForceComponent::Fx, ForceComponent::Fy],
    })
}

/// Parameters of [`three_pole`] (spec 2.11.3). Iron lengths are per segment.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ThreePoleParams {
    /// Nominal gap g, m.
    pub gap: f64,
    /// Area A of every gap and iron path, m^2 (the text: `A_1 = ... = A_9 = A`).
    pub area: f64,
    /// Turns N of each pole's coil.
    pub turns: f64,
    /// Leg iron length `l_1 = l_2 = l_3`, m (text: 300 g).
    pub leg_length: f64,
    /// Rotor iron length `l_4 = l_5 = l_6`, m (text: 600 g).
    pub rotor_length: f64,
    /// Back iron length `l_7 = l_8 = l_9`, m (text: 900 g).
    pub back_length: f64,
    /// Iron material (text: linear, mu_r = 3000).
    pub material: Material,
}

impl ThreePoleParams {
    /// The text's proportions for gap `g`: legs 300 g, rotor 600 g, back iron 900 g,
    /// linear iron with mu_r = 3000.
    pub fn spec_2_11_3(gap: f64, area: f64, turns: f64) -> Result<Self> {
        Ok(ThreePoleParams {
            gap,
            area,
            turns,
            leg_length: 300.0 * gap,
            rotor_length: 600.0 * gap,
            back_length: 900.0 * gap,
            material: Material::linear(3000.0)?,
        })
    }
}

/// The three-pole stator of spec 2.11.3 (fig 2.8) with finite iron permeability.
///
/// Poles at 90 deg, -30 deg and 210 deg, so that (text step 7) `g_1 = g - y`,
/// `g_2 = g + y sin 30 - x cos 30`, `g_3 = g + y sin 30 + x cos 30`. Each pole is a gap in
/// series with its leg (the text's `B_1..B_3`, one branch each: ambkit keeps the gap and
/// the leg as two branches in series, which carry the same flux); rotor segments join the
/// points under poles 1-2, 2-3, 3-1 (`B_4..B_6`), back-iron segments join the pole roots
/// 1-2, 2-3, 3-1 (`B_7..B_9`).
///
/// Counts: 9 nodes, 12 branches, 4 loops (the text's 4), 8 node equations (the text's 5
/// plus one per gap-leg junction). Selection: identity (text step 6), controls
/// `I_1, I_2, I_3`. Components: fx, fy.
pub fn three_pole(params: &ThreePoleParams) -> Result<Actuator> {
    positive("three-pole stator", "leg length", params.leg_length)?;
    positive("three-pole stator", "rotor length", params.rotor_length)?;
    positive("three-pole stator", "back length", params.back_length)?;
    positive("three-pole stator", "area", params.area)?;
    let segment = |length: f64| IronSegment {
        length,
        area: params.area,
        material: params.material.clone(),
    };
    let deg = PI / 180.0;
    heteropolar(&HeteropolarParams {
        pole_angles: vec![90.0 * deg, -30.0 * deg, 210.0 * deg],
        gap: params.gap,
        pole_area: params.area,
        turns: params.turns,
        pole_leg: Some(segment(params.leg_length)),
        back_iron: Some(segment(params.back_length)),
        rotor_iron: Some(segment(params.rotor_length)),
        pole_leakage: None,
        rotor_radius: 0.0,
        axial_position: 0.0,
    })
}

/// The null-space-free selection of spec 2.11.3: `I_3 = -I_1 - I_2`, columns `I_1, I_2`.
pub fn three_pole_reduced_selection() -> Result<CurrentSelection> {
    CurrentSelection::new(
        Mat::from_fn(3, 2, |i, j| [[1.0, 0.0], [0.0, 1.0], [-1.0, -1.0]][i][j]),
        vec!["I_1".into(), "I_2".into()],
    )
}

/// Parameters of [`homopolar`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HomopolarParams {
    /// Pole angles of each of the two stator planes, rad (the same in both planes; at
    /// least 2; usually 0, 90, 180, 270 deg).
    pub pole_angles: Vec<f64>,
    /// Nominal air gap g0, m.
    pub gap: f64,
    /// Pole-face area of every pole, m^2.
    pub pole_area: f64,
    /// Turns of the control coil on every pole.
    pub turns: f64,
    /// The bias magnet (an axially magnetized ring between the two stator planes).
    pub magnet: PermanentMagnet,
    /// Axial distance between the two stator planes, m (planes at `z = +-s/2`).
    pub plane_separation: f64,
    /// Optional rotor iron between the planes (one axial path); `None`: ideal.
    pub rotor_iron: Option<IronSegment>,
    /// Optional stator iron between the magnet and each plane's poles (one path per
    /// plane); `None`: ideal.
    pub stator_iron: Option<IronSegment>,
    /// Optional leakage permeance across the magnet (stator plane A to plane B), H.
    pub magnet_leakage: Option<f64>,
    /// Rotor surface radius, m (>= 0), for the gap levers.
    pub rotor_radius: f64,
}

/// A homopolar permanent-magnet-biased radial actuator (fig 2.5).
///
/// Two stator planes A (`z = +s/2`) and B (`z = -s/2`) with the same poles; an axially
/// magnetized magnet drives the bias flux from plane B's stator to plane A's, across
/// plane A's gaps into the rotor, axially along the rotor and back out through plane B's
/// gaps: every pole of a plane has the same bias polarity (homopolar). Gap branches are
/// oriented along the bias flux (A: stator to rotor; B: rotor to stator) and every pole
/// carries a control coil with sense +1 on its gap, so a positive coil current adds to
/// its pole's bias flux.
///
/// Selection (columns `i_x, i_y`, no bias column: the magnet biases):
/// `I_k = cos theta_k i_x + sin theta_k i_y` in both planes. Components: fx, fy.
pub fn homopolar(params: &HomopolarParams) -> Result<Actuator> {
    let n = check_radial_poles(
        "homopolar actuator",
        "number of poles per plane",
        &params.pole_angles,
        params.gap,
        params.pole_area,
        params.turns,
    )?;
    positive(
        "homopolar actuator",
        "plane separation",
        params.plane_separation,
    )?;
    check_rotor_radius("homopolar actuator", params.rotor_radius)?;
    if let Some(s) = &params.rotor_iron {
        s.validate("homopolar actuator: rotor iron")?;
    }
    if let Some(s) = &params.stator_iron {
        s.validate("homopolar actuator: stator iron")?;
    }
    if let Some(p) = params.magnet_leakage {
        positive("homopolar actuator", "magnet leakage permeance", p)?;
    }

    let mut net = MagneticNetwork::new();
    let magnet_a = net.add_node("magnet, plane A side");
    let magnet_b = net.add_node("magnet, plane B side");
    let poles_a = match params.stator_iron {
        Some(_) => net.add_node("plane A pole roots"),
        None => magnet_a,
    };
    let poles_b = match params.stator_iron {
        Some(_) => net.add_node("plane B pole roots"),
        None => magnet_b,
    };
    let rotor_a = net.add_node("rotor, plane A");
    let rotor_b = match params.rotor_iron {
        Some(_) => net.add_node("rotor, plane B"),
        None => rotor_a,
    };
    let half = 0.5 * params.plane_separation;
    let mut coil_gaps = Vec::with_capacity(2 * n);
    for (plane, z) in [("A", half), ("B", -half)] {
        for (k, &theta) in params.pole_angles.iter().enumerate() {
            let normal = radial(theta);
            let gap = AirGap {
                area: params.pole_area,
                length: params.gap,
                normal,
                lever: [
                    params.rotor_radius * normal[0],
                    params.rotor_radius * normal[1],
                    z,
                ],
            };
            let name = format!("plane {plane} gap {}", k + 1);
            let id = if plane == "A" {
                net.add_air_gap(name, poles_a, rotor_a, gap)?
            } else {
                net.add_air_gap(name, rotor_b, poles_b, gap)?
            };
            coil_gaps.push((format!("plane {plane} pole {} coil", k + 1), id));
        }
    }
    net.add_magnet("bias magnet", magnet_b, magnet_a, params.magnet.clone())?;
    if let Some(s) = &params.stator_iron {
        net.add_iron("plane A stator iron", magnet_a, poles_a, s.path())?;
        net.add_iron("plane B stator iron", poles_b, magnet_b, s.path())?;
    }
    if let Some(s) = &params.rotor_iron {
        net.add_iron("rotor iron A-B", rotor_a, rotor_b, s.path())?;
    }
    if let Some(p) = params.magnet_leakage {
        net.add_leakage("magnet leakage", magnet_a, magnet_b, p)?;
    }
    for (name, id) in coil_gaps {
        net.add_coil(name, params.turns, &[(id, 1.0)])?;
    }
    let selection = CurrentSelection::new(
        Mat::from_fn(2 * n, 2, |i, j| {
            let theta = params.pole_angles[i % n];
            [theta.cos(), theta.sin()][j]
        }),
        vec!["i_x".into(), "i_y".into()],
    )?;
    Ok(Actuator {
        network: net,
        selection,
        components: vec![ForceComponent::Fx, ForceComponent::Fy],
    })
}

/// The checks every radial stator shares: at least two poles at finite angles, and a
/// positive gap, pole area and number of turns. Returns the number of poles.
fn check_radial_poles(
    element: &str,
    count_name: &'static str,
    angles: &[f64],
    gap: f64,
    pole_area: f64,
    turns: f64,
) -> Result<usize> {
    let n = angles.len();
    if n < 2 {
        return Err(MagneticsError::InvalidParameter {
            element: element.into(),
            quantity: count_name,
            value: n as f64,
            valid: "at least 2 poles".into(),
        });
    }
    for (k, &a) in angles.iter().enumerate() {
        finite(&format!("{element}: pole {}", k + 1), "angle", a)?;
    }
    positive(element, "gap", gap)?;
    positive(element, "pole area", pole_area)?;
    positive(element, "turns", turns)?;
    Ok(n)
}

/// The rotor radius sets the gap levers (tilts move the gaps): finite and >= 0.
fn check_rotor_radius(element: &str, rotor_radius: f64) -> Result<()> {
    if rotor_radius.is_finite() && rotor_radius >= 0.0 {
        Ok(())
    } else {
        Err(MagneticsError::InvalidParameter {
            element: element.into(),
            quantity: "rotor radius",
            value: rotor_radius,
            valid: "finite and >= 0 m".into(),
        })
    }
}
