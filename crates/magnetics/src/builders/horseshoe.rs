//! Two opposed horseshoe magnets: the push-pull actuator of spec 2.11.1 (fig 2.6).

use faer::Mat;

use super::{Actuator, IronSegment, positive};
use crate::current_selection::CurrentSelection;
use crate::error::Result;
use crate::force::ForceComponent;
use crate::network::{AirGap, MagneticNetwork};

/// Parameters of [`two_horseshoes`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TwoHorseshoesParams {
    /// Area of one pole face, m^2 (2.11.1: 3.5 cm x 5.0 cm).
    pub pole_area: f64,
    /// Nominal air gap g0 of every pole, m (2.11.1: 0.75 mm).
    pub gap: f64,
    /// Turns N of each horseshoe's coil (2.11.1: 85).
    pub turns: f64,
    /// Optional horseshoe (stator) iron, one path per horseshoe from pole face to pole
    /// face; `None` ignores the stator iron (infinitely permeable).
    pub stator_iron: Option<IronSegment>,
    /// Optional rotor iron under each horseshoe, one path per horseshoe between its two
    /// pole faces; `None` ignores it.
    pub rotor_iron: Option<IronSegment>,
}

impl TwoHorseshoesParams {
    /// The numbers of spec 2.11.1: poles 3.5 cm x 5.0 cm, gap 0.75 mm, 85 turns, ideal iron.
    pub fn spec_2_11_1() -> Self {
        TwoHorseshoesParams {
            pole_area: 0.035 * 0.05,
            gap: 0.75e-3,
            turns: 85.0,
            stator_iron: None,
            rotor_iron: None,
        }
    }
}

/// Two opposed horseshoes (spec 2.11.1): horseshoe 1 on the +x side (both gaps with
/// normal +x, `g = g0 - x`), horseshoe 2 on the -x side (`g = g0 + x`), one coil of
/// `turns` turns each. Separate magnetic circuits, so the network has two components.
///
/// Selection (columns `[i_p, I_b]`): `I_1 = i_p + I_b`, `I_2 = -i_p + I_b`, the text's
/// `C = [1 1; -1 1]`. Component: fx.
///
/// Counts without iron: 4 nodes, 4 branches (gaps), 2 loops, 2 node equations.
pub fn two_horseshoes(params: &TwoHorseshoesParams) -> Result<Actuator> {
    positive("two horseshoes", "pole area", params.pole_area)?;
    positive("two horseshoes", "gap", params.gap)?;
    positive("two horseshoes", "turns", params.turns)?;
    if let Some(iron) = &params.stator_iron {
        iron.validate("two horseshoes: stator iron")?;
    }
    if let Some(iron) = &params.rotor_iron {
        iron.validate("two horseshoes: rotor iron")?;
    }
    let mut net = MagneticNetwork::new();
    for (k, side) in [(1, 1.0), (2, -1.0)] {
        let gap = AirGap {
            area: params.pole_area,
            length: params.gap,
            normal: [side, 0.0, 0.0],
            lever: [0.0; 3],
        };
        // Pole faces a and b of the stator, rotor surface under each pole.
        let sa = net.add_node(format!("horseshoe {k} pole a"));
        let sb = match params.stator_iron {
            Some(_) => net.add_node(format!("horseshoe {k} pole b")),
            None => sa,
        };
        let ra = net.add_node(format!("horseshoe {k} rotor a"));
        let rb = match params.rotor_iron {
            Some(_) => net.add_node(format!("horseshoe {k} rotor b")),
            None => ra,
        };
        // Loop: rotor a -> gap a -> stator -> gap b -> rotor b -> rotor iron -> rotor a.
        let gap_a = net.add_air_gap(format!("horseshoe {k} gap a"), ra, sa, gap.clone())?;
        if let Some(iron) = &params.stator_iron {
            net.add_iron(format!("horseshoe {k} stator iron"), sa, sb, iron.path())?;
        }
        net.add_air_gap(format!("horseshoe {k} gap b"), sb, rb, gap)?;
        if let Some(iron) = &params.rotor_iron {
            net.add_iron(format!("horseshoe {k} rotor iron"), rb, ra, iron.path())?;
        }
        net.add_coil(format!("horseshoe {k} coil"), params.turns, &[(gap_a, 1.0)])?;
    }
    let selection = CurrentSelection::new(
        Mat::from_fn(2, 2, |i, j| [[1.0, 1.0], [-1.0, 1.0]][i][j]),
        vec!["i_p".into(), "I_b".into()],
    )?;
    Ok(Actuator {
        network: net,
        selection,
        components: vec![ForceComponent::Fx],
    })
}
