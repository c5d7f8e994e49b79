//! `ambkit actuator capacity FILE`: the polar load capacity of an actuator model with its
//! current selection law or at limiting performance (spec 2.12, 2.12.1), with the dual
//! bound that certifies it.

use ambkit_magnetics::CurrentSelection;
use ambkit_magnetics::capacity::{CapacityMode, CapacityOptions, CapacityProblem, Certificate};
use serde::Serialize;

use crate::args::{ActuatorCapacityArgs, CapacityModeArg, CoilsArg};
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// One direction of the JSON contract.
#[derive(Serialize)]
#[expect(non_snake_case, reason = "JSON keys carry their SI units")]
struct DirectionOut {
    direction_deg: f64,
    capacity_N: f64,
    bound_N: f64,
    gap_N: f64,
    certificate: &'static str,
    flux_density_T: Vec<f64>,
}

/// The JSON contract of `actuator capacity --json`.
#[derive(Serialize)]
#[expect(non_snake_case, reason = "JSON keys carry their SI units")]
struct CapacityOut {
    model: String,
    mode: &'static str,
    saturation_T: f64,
    min_capacity_N: f64,
    worst_direction_deg: f64,
    alpha: Option<f64>,
    unit_force_N: Option<f64>,
    max_gap_N: f64,
    method: String,
    /// Order of the network's symmetry group (1: none).
    symmetry_order: usize,
    /// Directions solved; the others are symmetry images of solved ones.
    solved_directions: usize,
    branches: Vec<String>,
    polar: Vec<DirectionOut>,
}

/// One line saying how the capacity was established, and plainly which directions are
/// not proven optimal.
fn method_summary(polar: &ambkit_magnetics::capacity::PolarCapacity) -> String {
    let count = |c: Certificate| {
        polar
            .directions
            .iter()
            .filter(|d| d.certificate == c)
            .count()
    };
    let total = polar.directions.len();
    let (tight, branched, enumerated) = (
        count(Certificate::DualTight),
        count(Certificate::BranchAndBound),
        count(Certificate::Enumeration),
    );
    let mut parts = vec![format!(
        "Lagrangian dual bound tight (optimal by duality) in {tight} of {total} directions"
    )];
    if branched > 0 {
        parts.push(format!(
            "global optimum by branch and bound (dual bounds of every open box closed, at most {} boxes) in {branched}",
            polar.max_nodes
        ));
    }
    if enumerated > 0 {
        parts.push(format!(
            "global optimum by exhaustive KKT enumeration ({} box faces) in {enumerated}",
            polar.faces
        ));
    }
    if polar.unproven > 0 {
        let gap = polar
            .directions
            .iter()
            .filter(|d| d.certificate == Certificate::Unproven)
            .fold(0.0_f64, |m, d| m.max(d.gap));
        parts.push(format!(
            "NOT PROVEN OPTIMAL in {} directions: best flux pattern found, the dual bound is up to {gap:.4} N higher (largest gap)",
            polar.unproven
        ));
    }
    if polar.symmetry_order > 1 {
        parts.push(format!(
            "{} of {total} directions solved, the others mapped by the network's symmetry group of order {}",
            polar.solved, polar.symmetry_order
        ));
    }
    parts.join("; ")
}

/// The polar capacity of an actuator model in `directions` directions: in current-law
/// mode the bias control (if the model names one) stays at its operating value.
pub fn polar_capacity(
    model: &ambkit_model::ActuatorModel,
    mode: CapacityMode,
    horseshoe: bool,
    saturation: f64,
    directions: usize,
) -> Result<ambkit_magnetics::capacity::PolarCapacity, CliError> {
    let mut options = CapacityOptions::new(mode, saturation);
    options.max_work = crate::limits::capacity_work();
    if horseshoe {
        options.coil_coupling = Some(ambkit_magnetics::capacity::horseshoe_pairs(
            model.network.coils().len(),
        )?);
    }
    let selection = CurrentSelection::new(model.selection.clone(), model.controls.clone())?;
    if mode == CapacityMode::CurrentLaw
        && let Some(b) = model.bias
    {
        // The bias stays at its operating value; the other controls are free.
        options.fixed_controls.push((
            b,
            model.operating_point.control.get(b).copied().unwrap_or(0.0),
        ));
    }
    let work_limit = |e: ambkit_magnetics::MagneticsError| match e {
        ambkit_magnetics::MagneticsError::WorkLimit { .. } => CliError::argument(
            e.to_string(),
            "lower --directions, or run it whatever it costs with --no-limits",
        ),
        other => other.into(),
    };
    let problem =
        CapacityProblem::new(&model.network, Some(&selection), &options).map_err(work_limit)?;
    problem.polar(directions).map_err(work_limit)
}

/// The report subsection of an actuator's polar load capacity (spec 2.12): the
/// limiting and the current-law capacity at `saturation`, as a polar plot and a summary.
pub fn report_section(
    model: &ambkit_model::ActuatorModel,
    saturation: f64,
) -> Result<ambkit_report::Section, CliError> {
    let directions = 72;
    let mut curves = Vec::new();
    let mut text = Vec::new();
    for (mode, name) in [
        (CapacityMode::Limiting, "limiting"),
        (CapacityMode::CurrentLaw, "current-law"),
    ] {
        let polar = polar_capacity(model, mode, false, saturation, directions)?;
        let alpha = polar
            .alpha
            .map(|a| format!(" (alpha = {a:.4} A_g B_sat^2/mu0)"))
            .unwrap_or_default();
        text.push(format!(
            "{name}: minimum {:.5} N at {:.2} deg{alpha}; {}.",
            polar.min_capacity,
            polar.worst_direction.to_degrees(),
            method_summary(&polar)
        ));
        curves.push((
            format!("{name} capacity"),
            polar.directions.iter().map(|d| d.direction).collect(),
            polar.directions.iter().map(|d| d.capacity).collect(),
        ));
    }
    let svg = ambkit_report::design::polar_svg(
        &format!("Load capacity: {}", model.display_name()),
        "N",
        &curves,
    )?;
    let mut section =
        ambkit_report::Section::new(format!("Load capacity (spec 2.12), B_sat = {saturation} T"));
    for t in text {
        section = section.paragraph(t);
    }
    Ok(section.figure(
        svg,
        "Largest force in each direction with |B| <= B_sat in every flux-carrying branch: limiting performance (gap fluxes free up to conservation) and the model's current selection law.",
    ))
}

/// Runs the subcommand.
pub fn run(args: &ActuatorCapacityArgs) -> Result<(), CliError> {
    let model = crate::actuator::load(&args.file)?;
    if args.directions == 0 || args.directions > 3600 {
        return Err(CliError::argument(
            format!("--directions {} is out of range", args.directions),
            "give 1 to 3600 directions",
        ));
    }
    let saturation = crate::quantity::positive(
        "--saturation",
        &args.saturation,
        ambkit_model::units::Dimension::MAGNETIC_FLUX_DENSITY,
        crate::quantity::Bare::si("T"),
    )?;
    let mode = match args.mode {
        CapacityModeArg::CurrentLaw => CapacityMode::CurrentLaw,
        CapacityModeArg::Limiting => CapacityMode::Limiting,
    };
    let horseshoe = args.coils == CoilsArg::Horseshoe;
    if horseshoe && mode != CapacityMode::Limiting {
        return Err(CliError::argument(
            "--coils horseshoe applies to --mode limiting only".to_string(),
            "drop --coils, or use --mode limiting (the current-law mode uses the file's law)",
        ));
    }
    let polar = polar_capacity(&model, mode, horseshoe, saturation, args.directions)?;
    let name = model.display_name();
    let method = method_summary(&polar);
    let mode_name = match mode {
        CapacityMode::CurrentLaw => "current-law",
        CapacityMode::Limiting => "limiting",
    };
    if let Some(path) = &args.plot {
        let th: Vec<f64> = polar.directions.iter().map(|d| d.direction).collect();
        let r: Vec<f64> = polar.directions.iter().map(|d| d.capacity).collect();
        let svg = ambkit_report::design::polar_svg(
            &format!("Load capacity ({mode_name}): {name}"),
            "N",
            &[(
                format!("{mode_name} capacity, B_sat = {saturation} T"),
                th,
                r,
            )],
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&CapacityOut {
            model: name,
            mode: mode_name,
            saturation_T: saturation,
            min_capacity_N: polar.min_capacity,
            worst_direction_deg: polar.worst_direction.to_degrees(),
            alpha: polar.alpha,
            unit_force_N: polar.unit_force,
            max_gap_N: polar.max_gap,
            method,
            symmetry_order: polar.symmetry_order,
            solved_directions: polar.solved,
            branches: polar.branch_names.clone(),
            polar: polar
                .directions
                .iter()
                .map(|d| DirectionOut {
                    direction_deg: d.direction.to_degrees(),
                    capacity_N: d.capacity,
                    bound_N: d.bound,
                    gap_N: d.gap,
                    certificate: match d.certificate {
                        Certificate::DualTight => "dual-tight",
                        Certificate::BranchAndBound => "branch-and-bound",
                        Certificate::Enumeration => "enumeration",
                        Certificate::Unproven => "unproven",
                    },
                    flux_density_T: d.flux_density.clone(),
                })
                .collect(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let f = ambkit_report::NumberFormat::significant(5);
    let mut text = format!(
        "{name}: {mode_name} load capacity, B_sat = {saturation} T, {} directions\n\
         minimum {} N at {} deg{}\nmethod: {method}\n\n",
        polar.directions.len(),
        f.format(polar.min_capacity),
        // To the printed 1e-4 deg, in [0, 360): a minimum found at -1e-8 rad is 0 deg.
        f.format(((polar.worst_direction.to_degrees() * 1e4).round() / 1e4).rem_euclid(360.0)),
        polar
            .alpha
            .map(|a| format!(" (alpha = {} A_g B_sat^2/mu0)", f.format(a)))
            .unwrap_or_default(),
    );
    let mut table = ambkit_report::Table::new([
        ambkit_report::Column::new("direction").unit("deg"),
        ambkit_report::Column::new("capacity").unit("N"),
        ambkit_report::Column::new("dual bound").unit("N"),
        ambkit_report::Column::new("gap").unit("N"),
    ])
    .title("Polar capacity (flux patterns: --json)")
    .number_format(ambkit_report::NumberFormat::significant(6));
    let step = (polar.directions.len() / 24).max(1);
    // Gaps below round-off of the largest capacity print as 0 (the JSON keeps them).
    let scale = ambkit_report::number::scale_of(polar.directions.iter().map(|d| d.capacity));
    for d in polar.directions.iter().step_by(step) {
        table.push_row([
            ambkit_report::Cell::from(d.direction.to_degrees()),
            ambkit_report::Cell::from(d.capacity),
            ambkit_report::Cell::from(d.bound),
            ambkit_report::Cell::from(ambkit_report::number::round_off(
                d.gap,
                scale,
                ambkit_report::number::ROUND_OFF,
            )),
        ])?;
    }
    text.push_str(&table.to_text());
    if let Some(path) = &args.plot {
        text.push_str(&format!("\npolar plot written to {}\n", path.display()));
    }
    print(&text)
}
