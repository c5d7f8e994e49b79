//! The double-sided thrust actuator of fig 2.4 ("typical 4-pole thrust actuator").

use faer::Mat;

use super::{Actuator, IronSegment, positive};
use crate::current_selection::CurrentSelection;
use crate::error::Result;
use crate::force::ForceComponent;
use crate::network::{AirGap, MagneticNetwork};

/// Parameters of [`thrust`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ThrustParams {
    /// Area of each stator's inner annular pole, m^2.
    pub inner_pole_area: f64,
    /// Area of each stator's outer annular pole, m^2 (equal to the inner area for equal
    /// flux density in both poles).
    pub outer_pole_area: f64,
    /// Nominal axial gap g0 on each side of the thrust disk, m.
    pub gap: f64,
    /// Turns N of each stator's coil (wound in the slot between its two poles).
    pub turns: f64,
    /// Optional stator iron (inner pole to outer pole through the stator back), one path
    /// per stator; `None`: ideal.
    pub stator_iron: Option<IronSegment>,
    /// Optional thrust-disk iron (radially between the two poles), one path per side;
    /// `None`: ideal.
    pub disk_iron: Option<IronSegment>,
}

/// A double-sided thrust actuator (fig 2.4): two annular stators facing a thrust disk,
/// each with an inner and an outer pole (four poles in all) and one coil. Stator 1 sits
/// at +z (gaps with normal +z, `g = g0 - z`), stator 2 at -z. The two stators are
/// separate magnetic circuits unless the disk iron is shared (it is not: one path per
/// side). Gap levers are zero: annular poles are axially symmetric, so a tilt changes
/// no lumped gap.
///
/// Selection (columns `[i_z, I_b]`): `I_1 = i_z + I_b`, `I_2 = -i_z + I_b`
/// (push-pull, as 2.11.1). Component: fz.
///
/// Counts without iron: 4 nodes, 4 gaps, 2 loops, 2 node equations.
pub fn thrust(params: &ThrustParams) -> Result<Actuator> {
    positive("thrust actuator", "inner pole area", params.inner_pole_area)?;
    positive("thrust actuator", "outer pole area", params.outer_pole_area)?;
    positive("thrust actuator", "gap", params.gap)?;
    positive("thrust actuator", "turns", params.turns)?;
    if let Some(s) = &params.stator_iron {
        s.validate("thrust actuator: stator iron")?;
    }
    if let Some(s) = &params.disk_iron {
        s.validate("thrust actuator: disk iron")?;
    }
    let mut net = MagneticNetwork::new();
    for (k, side) in [(1, 1.0), (2, -1.0)] {
        let gap = |area: f64| AirGap {
            area,
            length: params.gap,
            normal: [0.0, 0.0, side],
            lever: [0.0; 3],
        };
        let inner = net.add_node(format!("stator {k} inner pole"));
        let outer = match params.stator_iron {
            Some(_) => net.add_node(format!("stator {k} outer pole")),
            None => inner,
        };
        let disk_in = net.add_node(format!("disk under stator {k} inner pole"));
        let disk_out = match params.disk_iron {
            Some(_) => net.add_node(format!("disk under stator {k} outer pole")),
            None => disk_in,
        };
        let g_in = net.add_air_gap(
            format!("stator {k} inner gap"),
            disk_in,
            inner,
            gap(params.inner_pole_area),
        )?;
        if let Some(s) = &params.stator_iron {
            net.add_iron(format!("stator {k} iron"), inner, outer, s.path())?;
        }
        net.add_air_gap(
            format!("stator {k} outer gap"),
            outer,
            disk_out,
            gap(params.outer_pole_area),
        )?;
        if let Some(s) = &params.disk_iron {
            net.add_iron(format!("disk iron side {k}"), disk_out, disk_in, s.path())?;
        }
        net.add_coil(format!("stator {k} coil"), params.turns, &[(g_in, 1.0)])?;
    }
    let selection = CurrentSelection::new(
        Mat::from_fn(2, 2, |i, j| [[1.0, 1.0], [-1.0, 1.0]][i][j]),
        vec!["i_z".into(), "I_b".into()],
    )?;
    Ok(Actuator {
        network: net,
        selection,
        components: vec![ForceComponent::Fz],
    })
}
