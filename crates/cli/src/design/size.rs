//! `ambkit design size`: the design sequence of spec chapter 5 (or the chapter-3 stator
//! sizing of 3.6) for the spec's choices.

use ambkit_design::{
    Design, DesignChoices, DesignMetrics, IronRatioChoice, StatorSizing, design, size_stator,
};
use ambkit_model::{DesignSpec, Sizing};
use ambkit_report::{Cell, Column, NumberFormat, Table};
use serde::Serialize;

use super::{DesignSizeArgs, coil_word, load};
use crate::error::CliError;
use crate::output::{print, print_json};

/// Weights in the JSON contract.
#[derive(Serialize)]
pub struct Weights {
    stator: f64,
    coils: f64,
    journal: f64,
    total: f64,
}

/// The `design size --json` document (contract keys first).
#[derive(Serialize)]
pub struct SizeJson {
    gap_area_m2: f64,
    journal_radius_m: f64,
    pole_width_m: f64,
    axial_length_m: f64,
    coil_area_m2: f64,
    coil_space_radius_m: f64,
    stator_radius_m: f64,
    turns: Option<f64>,
    #[serde(rename = "bias_current_A")]
    bias_current_a: Option<f64>,
    amplifier: Option<String>,
    kva: Option<f64>,
    weights_kg: Weights,
    sequence: &'static str,
    poles: usize,
    coils: &'static str,
    material: String,
    #[serde(rename = "saturation_T")]
    saturation_t: f64,
    alpha: f64,
    iron_ratio: f64,
    leakage_iron_ratio_limit: f64,
    package_axial_length_m: f64,
    volume_m3: f64,
    capacity_per_weight: f64,
    journal_surface_speed_m_per_s: f64,
    journal_dn: f64,
    journal_speed_within_limits: bool,
    metrics: Option<DesignMetrics>,
    /// Limits the design breaks (journal speed, leakage rule); empty when it meets all.
    violations: Vec<String>,
    design: Option<Design>,
}

/// The limits a sized stator breaks, in words.
fn violations(
    iron_ratio: f64,
    leakage_limit: f64,
    speed: &ambkit_design::JournalSpeed,
    choices: &DesignChoices,
) -> Vec<String> {
    let mut v = Vec::new();
    if iron_ratio >= leakage_limit {
        v.push(format!(
            "leakage rule: f_i = {iron_ratio:.4} is not below 2 pi (r_j + g)(1 - f_i) > 3 g's limit {leakage_limit:.4}"
        ));
    }
    if speed.surface_speed > choices.max_surface_speed {
        v.push(format!(
            "journal surface speed {} m/s above the limit {} m/s",
            ambkit_report::NumberFormat::significant(5).format(speed.surface_speed),
            choices.max_surface_speed
        ));
    }
    if speed.dn > choices.max_dn {
        v.push(format!(
            "journal DN {:.5e} mm rpm above the limit {:.5e}",
            speed.dn, choices.max_dn
        ));
    }
    v
}

/// The JSON document of a chapter-5 design.
pub fn design_json(
    spec_material: &str,
    choices: &DesignChoices,
    d: &Design,
    metrics: DesignMetrics,
) -> SizeJson {
    SizeJson {
        gap_area_m2: d.stator.gap_area,
        journal_radius_m: d.pole.journal_radius,
        pole_width_m: d.pole.pole_width,
        axial_length_m: d.pole.axial_length,
        coil_area_m2: d.coil_area,
        coil_space_radius_m: d.coil_radius,
        stator_radius_m: d.outer_radius,
        turns: Some(d.turns),
        bias_current_a: Some(d.bias_current),
        amplifier: Some(d.amplifier.amplifier.model.clone()),
        kva: Some(d.required_kva),
        weights_kg: Weights {
            stator: d.mass.stator_iron,
            coils: d.mass.coils,
            journal: d.mass.journal,
            total: d.mass.total,
        },
        sequence: "chapter-5",
        poles: choices.n_poles,
        coils: coil_word(choices.arrangement),
        material: spec_material.to_string(),
        saturation_t: choices.saturation,
        alpha: d.capacity.alpha,
        iron_ratio: d.iron_ratio,
        leakage_iron_ratio_limit: d.leakage_iron_ratio_limit,
        package_axial_length_m: d.mass.axial_length,
        volume_m3: d.mass.volume,
        capacity_per_weight: d.mass.capacity_per_weight,
        journal_surface_speed_m_per_s: d.journal_speed.surface_speed,
        journal_dn: d.journal_speed.dn,
        journal_speed_within_limits: d.journal_speed.within_limits,
        metrics: Some(metrics),
        violations: violations(
            d.iron_ratio,
            d.leakage_iron_ratio_limit,
            &d.journal_speed,
            choices,
        ),
        design: Some(d.clone()),
    }
}

fn stator_json(spec: &DesignSpec, s: &StatorSizing) -> SizeJson {
    let c = &spec.choices;
    SizeJson {
        gap_area_m2: s.gap_area,
        journal_radius_m: s.pole.journal_radius,
        pole_width_m: s.pole.pole_width,
        axial_length_m: s.pole.axial_length,
        coil_area_m2: s.coil_area,
        coil_space_radius_m: s.coil_radius,
        stator_radius_m: s.outer_radius,
        turns: None,
        bias_current_a: None,
        amplifier: None,
        kva: None,
        weights_kg: Weights {
            stator: s.mass.stator_iron,
            coils: s.mass.coils,
            journal: s.mass.journal,
            total: s.mass.total,
        },
        sequence: "chapter-3",
        poles: c.n_poles,
        coils: coil_word(c.arrangement),
        material: spec.material.clone(),
        saturation_t: c.saturation,
        alpha: s.capacity.alpha,
        iron_ratio: s.iron_ratio,
        leakage_iron_ratio_limit: s.leakage_iron_ratio_limit,
        package_axial_length_m: s.mass.axial_length,
        volume_m3: s.mass.volume,
        capacity_per_weight: s.mass.capacity_per_weight,
        journal_surface_speed_m_per_s: s.journal_speed.surface_speed,
        journal_dn: s.journal_speed.dn,
        journal_speed_within_limits: s.journal_speed.within_limits,
        metrics: None,
        violations: violations(
            s.iron_ratio,
            s.leakage_iron_ratio_limit,
            &s.journal_speed,
            c,
        ),
        design: None,
    }
}

/// A three-column table of named quantities.
pub struct Quantities {
    rows: Vec<(String, f64, &'static str)>,
    notes: Vec<(String, String)>,
}

impl Quantities {
    fn new() -> Self {
        Self {
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    fn num(&mut self, name: &str, value: f64, unit: &'static str) {
        self.rows.push((name.to_string(), value, unit));
    }

    fn text(&mut self, name: &str, value: impl Into<String>) {
        self.notes.push((name.to_string(), value.into()));
    }

    /// The rendered table.
    pub fn table(&self, title: &str) -> Result<Table, CliError> {
        let mut t = Table::new(vec![
            Column::new("quantity"),
            Column::new("value"),
            Column::new("unit"),
        ])
        .title(title)
        .number_format(NumberFormat::significant(5));
        for (name, text) in &self.notes {
            t.push_row(vec![
                Cell::from(name.as_str()),
                Cell::from(text.as_str()),
                Cell::from(""),
            ])?;
        }
        for (name, v, unit) in &self.rows {
            t.push_row(vec![
                Cell::from(name.as_str()),
                Cell::from(*v),
                Cell::from(*unit),
            ])?;
        }
        Ok(t)
    }
}

fn iron_rule(c: &DesignChoices) -> String {
    match c.iron_ratio {
        IronRatioChoice::Fixed(f) => format!("fixed {f}"),
        IronRatioChoice::SquareJournal => "square journal (l = 2 r_j)".into(),
    }
}

/// The tables of a chapter-5 design: stator, electrical, amplifier and coils, package.
pub fn design_tables(
    material: &str,
    c: &DesignChoices,
    d: &Design,
    m: &DesignMetrics,
) -> Result<Vec<Table>, CliError> {
    let mut stator = Quantities::new();
    stator.text(
        "poles / coils",
        format!("{} / {}", c.n_poles, coil_word(c.arrangement)),
    );
    stator.text("material", material);
    stator.text("iron ratio rule", iron_rule(c));
    stator.num("B_sat", c.saturation, "T");
    stator.num("alpha (capacity factor)", d.capacity.alpha, "");
    stator.num("gap area A_g", d.stator.gap_area, "m^2");
    stator.num("iron ratio f_i", d.iron_ratio, "");
    stator.num("leakage limit of f_i", d.leakage_iron_ratio_limit, "");
    stator.num("journal radius r_j", d.pole.journal_radius, "m");
    stator.num("pole width w", d.pole.pole_width, "m");
    stator.num("axial length l", d.pole.axial_length, "m");
    let mut elec = Quantities::new();
    elec.num("K_i/(N^2 I_b)", d.stator.gain, "N/(A^2 turn^2)");
    elec.num("K_x/(N^2 I_b^2)", d.stator.stiffness, "N/(m A^2 turn^2)");
    elec.num("L/N^2", d.stator.inductance, "H/turn^2");
    elec.num("N I_sat", d.stator.saturation_ampere_turns, "A-turns");
    elec.num("kVA at biasing ratio 1", d.unit_kva, "kVA");
    elec.num("linearity biasing ratio", d.linear_bias_ratio, "");
    elec.num("required kVA (per amplifier)", d.required_kva, "kVA");
    let mut amp = Quantities::new();
    amp.text("amplifier", d.amplifier.amplifier.model.clone());
    amp.num("amplifier kVA", d.amplifier.amplifier.kva(), "kVA");
    amp.num("slew biasing ratio", d.amplifier.slew_bias_ratio, "");
    amp.num("biasing ratio I_b/I_sat", d.amplifier.bias_ratio, "");
    amp.num("turns (exact)", d.turns_exact, "");
    amp.num("turns N", d.turns, "");
    amp.num("bias current I_b", d.bias_current, "A");
    amp.num("RMS perturbation current", d.rms_perturbation_current, "A");
    amp.num("RMS ampere-turns", d.rms_ampere_turns, "A-turns");
    amp.num("coil area A_c", d.coil_area, "m^2");
    amp.num("amplifiers", m.amplifiers as f64, "");
    amp.num("installed kVA", m.total_kva, "kVA");
    amp.num("amplifier cost", m.total_cost, "$");
    amp.num("copper loss", m.copper_loss, "W");
    let mut pkg = package(d.coil_radius, d.outer_radius, &d.mass, &d.journal_speed);
    pkg.num("outer diameter", m.outer_diameter, "m");
    Ok(vec![
        stator.table("Stator iron (spec 3.4, 5.2)")?,
        elec.table("Normalized electrical properties (spec 5.1.3)")?,
        amp.table("Amplifier, turns and coils (spec 5.1.4-5.3.5)")?,
        pkg.table("Package and weights (spec 5.3.6)")?,
    ])
}

fn package(
    coil_radius: f64,
    outer_radius: f64,
    mass: &ambkit_design::BearingMass,
    speed: &ambkit_design::JournalSpeed,
) -> Quantities {
    let mut q = Quantities::new();
    q.text(
        "journal speed",
        if speed.within_limits {
            "within the surface-speed and DN limits"
        } else {
            "BEYOND the surface-speed or DN limit"
        },
    );
    q.num("coil-space radius r_c", coil_radius, "m");
    q.num("outer radius r_s", outer_radius, "m");
    q.num("axial length with end turns", mass.axial_length, "m");
    q.num("volume", mass.volume, "m^3");
    q.num("stator iron weight", mass.stator_iron, "kg");
    q.num("coil weight", mass.coils, "kg");
    q.num("journal weight", mass.journal, "kg");
    q.num("total weight", mass.total, "kg");
    q.num("capacity/weight (1 g)", mass.capacity_per_weight, "");
    q.num("journal surface speed", speed.surface_speed, "m/s");
    q.num("journal DN", speed.dn, "mm rpm");
    q
}

fn stator_tables(spec: &DesignSpec, s: &StatorSizing) -> Result<Vec<Table>, CliError> {
    let c = &spec.choices;
    let mut stator = Quantities::new();
    stator.text(
        "poles / coils",
        format!("{} / {}", c.n_poles, coil_word(c.arrangement)),
    );
    stator.text("material", spec.material.clone());
    stator.text("iron ratio rule", iron_rule(c));
    stator.num("B_sat", c.saturation, "T");
    stator.num("alpha (capacity factor)", s.capacity.alpha, "");
    stator.num("gap area A_g", s.gap_area, "m^2");
    stator.num("iron ratio f_i", s.iron_ratio, "");
    stator.num("leakage limit of f_i", s.leakage_iron_ratio_limit, "");
    stator.num("journal radius r_j", s.pole.journal_radius, "m");
    stator.num("pole width w", s.pole.pole_width, "m");
    stator.num("axial length l", s.pole.axial_length, "m");
    stator.num("coil area A_c (given)", s.coil_area, "m^2");
    let pkg = package(s.coil_radius, s.outer_radius, &s.mass, &s.journal_speed);
    Ok(vec![
        stator.table("Stator iron (spec 3.6)")?,
        pkg.table("Coil space, package and weights (spec 3.4, 3.6)")?,
    ])
}

/// The design (or stator sizing) of a spec: its JSON document and tables.
pub fn evaluate(spec: &DesignSpec) -> Result<(SizeJson, Vec<Table>), CliError> {
    match &spec.sizing {
        Sizing::Full(req) => {
            let d = design(req, &spec.choices, &spec.catalog)?;
            let m = DesignMetrics::of(&d, &spec.choices, spec.copper_resistivity)?;
            let tables = design_tables(&spec.material, &spec.choices, &d, &m)?;
            Ok((design_json(&spec.material, &spec.choices, &d, m), tables))
        }
        Sizing::Stator(req) => {
            let s = size_stator(req, &spec.choices)?;
            let tables = stator_tables(spec, &s)?;
            Ok((stator_json(spec, &s), tables))
        }
    }
}

/// Runs the subcommand.
pub fn run(args: &DesignSizeArgs) -> Result<(), CliError> {
    let spec = load(&args.file)?;
    let (json, tables) = evaluate(&spec)?;
    if args.common.json {
        return print_json(&json);
    }
    if args.common.quiet {
        return Ok(());
    }
    let verdict = if json.violations.is_empty() {
        "meets the journal-speed and leakage limits".to_string()
    } else {
        format!("VIOLATES: {}", json.violations.join("; "))
    };
    let mut out = format!("Design {}: {verdict}\n\n", spec.display_name());
    for t in tables {
        out.push_str(&t.to_text());
        out.push('\n');
    }
    print(&out)
}
