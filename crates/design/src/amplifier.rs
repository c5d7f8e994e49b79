//! Power amplifiers and their selection (spec 5.1.4, Table 5.1).

use serde::{Deserialize, Serialize};

use crate::error::{DesignError, Result, check_positive};

/// One power amplifier model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Amplifier {
    /// Model name.
    pub model: String,
    /// Peak current `I_max`, A.
    pub max_current: f64,
    /// Supply voltage `V_max`, V.
    pub max_voltage: f64,
    /// Cost, any currency (US$ in Table 5.1).
    pub cost: f64,
}

impl Amplifier {
    /// Volt-ampere capacity `I_max V_max / 1000`, kVA.
    pub fn kva(&self) -> f64 {
        self.max_current * self.max_voltage / 1000.0
    }
}

/// A list of amplifiers to choose from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AmplifierCatalog {
    /// The amplifiers.
    pub amplifiers: Vec<Amplifier>,
}

impl AmplifierCatalog {
    /// A catalog from a list; errors if empty or if a rating is not positive.
    pub fn new(amplifiers: Vec<Amplifier>) -> Result<Self> {
        if amplifiers.is_empty() {
            return Err(DesignError::EmptyCatalog);
        }
        for a in &amplifiers {
            check_positive("max_current", a.max_current)?;
            check_positive("max_voltage", a.max_voltage)?;
            crate::error::check_non_negative("cost", a.cost)?;
        }
        Ok(Self { amplifiers })
    }

    /// Spec Table 5.1: amplifiers offered by Advanced Motion Controls (the default catalog).
    pub fn advanced_motion_controls() -> Self {
        let rows: [(&str, f64, f64, f64); 13] = [
            ("100A20", 100.0, 200.0, 800.0),
            ("100A8", 100.0, 80.0, 800.0),
            ("50A20", 50.0, 200.0, 520.0),
            ("50A8", 50.0, 80.0, 520.0),
            ("30A20-AC", 30.0, 200.0, 520.0),
            ("30A8", 30.0, 80.0, 390.0),
            ("25A20", 25.0, 200.0, 390.0),
            ("25A8", 25.0, 80.0, 295.0),
            ("20A14", 20.0, 140.0, 335.0),
            ("16A20-AC", 16.0, 200.0, 439.0),
            ("12A8", 12.0, 80.0, 275.0),
            ("10A8", 10.0, 80.0, 295.0),
            ("5A5", 5.0, 50.0, 198.0),
        ];
        Self {
            amplifiers: rows
                .iter()
                .map(|&(m, i, v, c)| Amplifier {
                    model: m.to_string(),
                    max_current: i,
                    max_voltage: v,
                    cost: c,
                })
                .collect(),
        }
    }

    /// Parses `model,max_current,max_voltage,cost` lines (A, V, any currency); blank lines,
    /// `#` comments and a header line starting with `model` are skipped.
    pub fn from_csv(text: &str) -> Result<Self> {
        let mut amplifiers = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty()
                || line.starts_with('#')
                || line.to_ascii_lowercase().starts_with("model")
            {
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != 4 {
                return Err(DesignError::CatalogParse {
                    line: i + 1,
                    message: format!(
                        "expected 4 fields (model,max_current,max_voltage,cost), found {}",
                        cells.len()
                    ),
                });
            }
            let num = |s: &str, what: &str| -> Result<f64> {
                s.parse::<f64>().map_err(|_| DesignError::CatalogParse {
                    line: i + 1,
                    message: format!("{what} `{s}` is not a number"),
                })
            };
            amplifiers.push(Amplifier {
                model: cells[0].to_string(),
                max_current: num(cells[1], "max_current")?,
                max_voltage: num(cells[2], "max_voltage")?,
                cost: num(cells[3], "cost")?,
            });
        }
        Self::new(amplifiers)
    }

    /// Finds a model by name.
    pub fn get(&self, model: &str) -> Result<&Amplifier> {
        self.amplifiers
            .iter()
            .find(|a| a.model == model)
            .ok_or_else(|| DesignError::UnknownAmplifier {
                model: model.to_string(),
            })
    }
}

/// How to pick the amplifier.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum AmplifierChoice {
    /// The cheapest amplifier whose kVA meets the slew requirement with a biasing ratio no
    /// larger than the allowed maximum (ties: smaller kVA, then catalog order).
    Cheapest,
    /// The smallest-kVA amplifier meeting the requirement at the linearity biasing ratio;
    /// falls back to [`AmplifierChoice::Cheapest`] rules if none does.
    SmallestAtLinearity,
    /// A named model.
    Named(String),
}

/// Outcome of amplifier matching.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AmplifierMatch {
    /// The chosen amplifier.
    pub amplifier: Amplifier,
    /// Biasing ratio `I_b/I_sat` the slew requirement needs with this amplifier:
    /// `kVA_unit / kVA_amplifier`.
    pub slew_bias_ratio: f64,
    /// Biasing ratio finally used: `max(slew, linearity)`.
    pub bias_ratio: f64,
}

/// Picks an amplifier. `kva_unit` is the kVA needed at biasing ratio 1
/// (`0.001 (I_b L / K_i) |df/dt|_max`, so the need at ratio `β` is `kva_unit / β`),
/// `linear_bias_ratio` the ratio the linearity requirement asks for, `max_bias_ratio`
/// the largest allowed ratio (0.5: full linear range).
pub fn select_amplifier(
    catalog: &AmplifierCatalog,
    choice: &AmplifierChoice,
    kva_unit: f64,
    linear_bias_ratio: f64,
    max_bias_ratio: f64,
) -> Result<AmplifierMatch> {
    if catalog.amplifiers.is_empty() {
        return Err(DesignError::EmptyCatalog);
    }
    check_positive("kva_unit", kva_unit)?;
    check_positive("linear_bias_ratio", linear_bias_ratio)?;
    crate::error::check_open(
        "max_bias_ratio",
        max_bias_ratio,
        0.0,
        0.5 + 1e-12,
        "0 < I_b/I_sat <= 0.5",
    )?;
    if linear_bias_ratio > max_bias_ratio {
        return Err(DesignError::InvalidParameter {
            field: "linear_bias_ratio",
            value: linear_bias_ratio,
            valid: "at most max_bias_ratio (the linearity requirement f_lin/f_max <= 1)",
        });
    }
    let make = |a: &Amplifier| {
        let slew = kva_unit / a.kva();
        AmplifierMatch {
            amplifier: a.clone(),
            slew_bias_ratio: slew,
            bias_ratio: slew.max(linear_bias_ratio),
        }
    };
    let cheapest = || -> Result<AmplifierMatch> {
        let mut best: Option<&Amplifier> = None;
        for a in &catalog.amplifiers {
            if kva_unit / a.kva() > max_bias_ratio {
                continue;
            }
            best = match best {
                None => Some(a),
                Some(b) if a.cost < b.cost || (a.cost == b.cost && a.kva() < b.kva()) => Some(a),
                keep => keep,
            };
        }
        match best {
            Some(a) => Ok(make(a)),
            None => Err(DesignError::NoFeasibleAmplifier {
                required_kva_at_max_bias: kva_unit / max_bias_ratio,
                max_bias_ratio,
                largest_kva: catalog
                    .amplifiers
                    .iter()
                    .map(Amplifier::kva)
                    .fold(0.0, f64::max),
            }),
        }
    };
    match choice {
        AmplifierChoice::Cheapest => cheapest(),
        AmplifierChoice::SmallestAtLinearity => {
            let need = kva_unit / linear_bias_ratio;
            let pick = catalog
                .amplifiers
                .iter()
                .filter(|a| a.kva() >= need)
                .min_by(|a, b| a.kva().total_cmp(&b.kva()).then(a.cost.total_cmp(&b.cost)));
            match pick {
                Some(a) => Ok(make(a)),
                None => cheapest(),
            }
        }
        AmplifierChoice::Named(model) => {
            let a = catalog.get(model)?;
            let m = make(a);
            if m.slew_bias_ratio > max_bias_ratio {
                return Err(DesignError::AmplifierTooSmall {
                    model: model.clone(),
                    kva: a.kva(),
                    needed_bias_ratio: m.slew_bias_ratio,
                    max_bias_ratio,
                });
            }
            Ok(m)
        }
    }
}
