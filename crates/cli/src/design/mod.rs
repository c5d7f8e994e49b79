//! `ambkit design <verb>`: the chapter-3/chapter-5 sizing sequence for given choices
//! (`size`), the per-coil sizing of a selection law (`coils`, spec Table 3.1) and the
//! search over the free parameters of spec Table 3.3 (`search`).

pub mod coils;
pub mod search;
pub mod size;

use std::path::{Path, PathBuf};

use ambkit_design::CoilArrangement;
use ambkit_model::DesignSpec;
use clap::{Args, Subcommand};

use crate::args::CommonArgs;
use crate::error::CliError;

/// `ambkit design <verb>`.
#[derive(Debug, Subcommand)]
pub enum DesignCommand {
    /// Size a bearing for given choices: iron, journal, poles, amplifier, turns, coils,
    /// weights (spec 5.2-5.4; the chapter-3 stator sizing of 3.6 when the spec gives a
    /// coil area instead of amplifier requirements).
    Size(DesignSizeArgs),
    /// Size the coils of a current selection law: per-coil RMS ampere-turns, RMS
    /// currents (with turns) and coil areas at each bias flux density (spec 3.1-3.2,
    /// Table 3.1).
    Coils(DesignCoilsArgs),
    /// Search the free design parameters (poles, coil arrangement, iron ratio, flux
    /// splitting, biasing ratio, material, coil packing, amplifier) for the best design
    /// and a Pareto front.
    Search(DesignSearchArgs),
}

/// `ambkit design size`.
#[derive(Debug, Args)]
pub struct DesignSizeArgs {
    /// Design spec (TOML) with `[requirements]` and optional `[choices]`, `[catalog]`.
    pub file: PathBuf,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit design coils`.
#[derive(Debug, Args)]
pub struct DesignCoilsArgs {
    /// Coil-sizing spec (TOML) with a `[coil_sizing]` table.
    pub file: PathBuf,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `ambkit design search`.
#[derive(Debug, Args)]
pub struct DesignSearchArgs {
    /// Design spec (TOML) with `[requirements]`, `[choices]` and a `[search]` table.
    pub file: PathBuf,
    /// Objective to minimize (weight, outer-diameter, axial-length, kva, cost,
    /// copper-loss); default: the spec's `search.objective`, else weight.
    #[arg(long)]
    pub objective: Option<String>,
    /// Two objectives for a Pareto front, e.g. "weight,kva"; default: `search.pareto`.
    #[arg(long)]
    pub pareto: Option<String>,
    /// Write the Pareto scatter (SVG) to this file (needs a Pareto pair).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Shared options.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Runs a `design` subcommand.
pub fn run(command: &DesignCommand) -> Result<(), CliError> {
    match command {
        DesignCommand::Size(a) => size::run(a),
        DesignCommand::Coils(a) => coils::run(a),
        DesignCommand::Search(a) => search::run(a),
    }
}

/// Loads a design spec.
pub fn load(path: &Path) -> Result<DesignSpec, CliError> {
    let spec = ambkit_model::load_design_spec(path)?;
    // An amplifier catalog the spec names is an input too.
    crate::output::check_read_files()?;
    Ok(spec)
}

/// The model-file word of a coil arrangement.
pub fn coil_word(a: CoilArrangement) -> &'static str {
    match a {
        CoilArrangement::Independent => "independent",
        CoilArrangement::HorseshoePaired => "horseshoe",
    }
}

/// The search of a report: the spec's own `[search]`, or a small neighbourhood of its
/// choices (poles 6-16, both coil arrangements, five iron-ratio rules, two flux
/// splittings).
fn report_search(spec: &DesignSpec) -> ambkit_model::DesignSearch {
    use ambkit_design::{IronRatioChoice, Objective, SearchOptions, SearchSpace, StatorMaterial};
    if let Some(s) = &spec.search {
        let mut s = s.clone();
        s.options
            .pareto
            .get_or_insert([Objective::Weight, Objective::Kva]);
        s.options.keep_cloud = true;
        return s;
    }
    let c = &spec.choices;
    let mut iron_ratios = vec![IronRatioChoice::SquareJournal];
    iron_ratios.extend([0.2, 0.3, 0.4, 0.5].map(IronRatioChoice::Fixed));
    ambkit_model::DesignSearch {
        space: SearchSpace {
            n_poles: vec![6, 8, 12, 16],
            arrangements: vec![
                CoilArrangement::Independent,
                CoilArrangement::HorseshoePaired,
            ],
            iron_ratios,
            flux_splittings: vec![0.5, 1.0],
            max_bias_ratios: vec![c.max_bias_ratio],
            materials: vec![StatorMaterial {
                name: spec.material.clone(),
                saturation: c.saturation,
                density: c.densities.stator_iron,
            }],
            coil_packings: vec![c.coil_packing],
            amplifiers: vec![c.amplifier.clone()],
        },
        options: SearchOptions {
            pareto: Some([Objective::Weight, Objective::Kva]),
            copper_resistivity: spec.copper_resistivity,
            keep_cloud: true,
            ..SearchOptions::default()
        },
    }
}

/// The report section of a design spec: the sized design's tables and, for a chapter-5
/// spec, a search around it with its Pareto front of weight and installed kVA.
pub fn report_section(spec: &DesignSpec) -> Result<ambkit_report::Section, CliError> {
    let (_, tables) = size::evaluate(spec)?;
    let mut section = ambkit_report::Section::new(format!("Bearing design: {}", spec.display_name()))
        .paragraph(format!(
            "Source: {}. The design sequence of spec chapter 5 (chapter 3 when the spec gives a coil area): gap area from the capacity factor, iron and journal, normalized gains, amplifier, turns, coils, package and weights.",
            spec.file
        ));
    if let Some(d) = &spec.info.description {
        section = section.paragraph(d.clone());
    }
    for t in tables {
        section = section.table(t);
    }
    let ambkit_model::Sizing::Full(req) = spec.sizing else {
        return Ok(section);
    };
    let plan = report_search(spec);
    let outcome = ambkit_design::search(
        &req,
        &plan.space,
        &spec.choices,
        &spec.catalog,
        &plan.options,
        &|_| {},
    )?;
    let Some(p) = &outcome.pareto else {
        return Ok(section);
    };
    let svg = search::pareto_plot(
        &format!(
            "Design search: {} feasible of {}",
            outcome.feasible, outcome.candidates
        ),
        p,
    )?;
    let best = &outcome.best;
    let mut sub = ambkit_report::Section::new("Design search (spec Table 3.3)")
        .paragraph(format!(
            "{} candidates over poles, coil arrangement, iron ratio and flux splitting; {} feasible. Lightest: {:.4} kg with {} poles, {} coils, f_i = {:.4}, gamma = {}.",
            outcome.candidates,
            outcome.feasible,
            best.metrics.weight,
            best.choices.n_poles,
            coil_word(best.choices.arrangement),
            best.design.iron_ratio,
            best.choices.flux_splitting
        ))
        .figure(
            svg,
            "Every feasible candidate (grey) and the Pareto front of total weight and installed amplifier kVA.",
        );
    if let Some(t) = search::front_table(&outcome)? {
        sub = sub.table(t);
    }
    Ok(section.subsection(sub))
}
