//! `ambkit report [FILE]`: an HTML report of a model, or of the bundled default system.
//!
//! Each analysis contributes a section; later capabilities add theirs here.

use std::f64::consts::PI;
use std::path::Path;

use ambkit_lti::bode::{bode, default_frequency_range};
use ambkit_lti::difference_equation::tustin_polynomials;
use ambkit_lti::discretize::{DiscretizationMethod, discretize};
use ambkit_lti::eigen::{EigenTable, eigenvalues};
use ambkit_lti::freqresp::{FrequencyOptions, frequency_response, system_frequency_grid};
use ambkit_lti::margins::margins;
use ambkit_lti::time_response::{ResponseOptions, step};
use ambkit_lti::{StateSpace, Timebase};
use ambkit_model::{LtiModel, LtiSystem, ModelRole, parse_lti_model};
use ambkit_report::lti as render;
use ambkit_report::{HtmlReport, Section};

use crate::args::ReportArgs;
use crate::error::CliError;
use crate::output::{print, write_file};

/// The bundled default system: the spec 7.19 controller and a loop for margins.
const DEFAULT_MODELS: [(&str, &str); 2] = [
    (
        "examples/lti/second_order.toml",
        include_str!("../../../examples/lti/second_order.toml"),
    ),
    (
        "examples/lti/type1_loop.toml",
        include_str!("../../../examples/lti/type1_loop.toml"),
    ),
];

/// The bundled actuators of the default report (spec 2.11.1 and 2.11.2).
const DEFAULT_ACTUATORS: [(&str, &str); 2] = [
    (
        "examples/actuators/two_horseshoes.toml",
        include_str!("../../../examples/actuators/two_horseshoes.toml"),
    ),
    (
        "examples/actuators/eight_pole.toml",
        include_str!("../../../examples/actuators/eight_pole.toml"),
    ),
];

/// The bundled LGMSS of the default report (issue 6, item 8).
const DEFAULT_LGMSS: (&str, &str) = (
    "examples/lgmss/eight_coil.toml",
    include_str!("../../../examples/lgmss/eight_coil.toml"),
);

/// The bundled rotor of the default report (spec 8.15.1).
const DEFAULT_ROTOR: (&str, &str) = (
    "examples/rotor/pinned_beam.toml",
    include_str!("../../../examples/rotor/pinned_beam.toml"),
);

/// The bundled bearing design of the default report (spec 5.3).
const DEFAULT_DESIGN: (&str, &str) = (
    "examples/design/sec_5_3.toml",
    include_str!("../../../examples/design/sec_5_3.toml"),
);

/// The bundled coil sizing of the default report (spec 3.2, Table 3.1).
const DEFAULT_COILS: (&str, &str) = (
    "examples/design/sec_3_2.toml",
    include_str!("../../../examples/design/sec_3_2.toml"),
);

/// The sample interval of the discretization section (spec 7.19 uses 100 us).
const REPORT_SAMPLE_TIME: f64 = 1e-4;

/// The kind of model a file holds, from the first table header that names one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FileKind {
    Rotor,
    Lgmss,
    Actuator,
    Design,
    Coils,
    Lti,
}

/// What `path` defines: `[rotor]`, `[lgmss]`, `[actuator]`, `[requirements]` (a
/// design spec) or `[coil_sizing]` headers decide; anything else is read as an LTI
/// model.
fn file_kind(path: &Path) -> FileKind {
    let Ok(text) = ambkit_model::input::read_text(path) else {
        return FileKind::Lti;
    };
    let headers = [
        ("rotor", FileKind::Rotor),
        ("lgmss", FileKind::Lgmss),
        ("actuator", FileKind::Actuator),
        ("requirements", FileKind::Design),
        ("coil_sizing", FileKind::Coils),
    ];
    for line in text.lines() {
        let name = line.trim_start().trim_start_matches('[');
        if line.trim_start().starts_with('[')
            && let Some((_, kind)) = headers.iter().find(|(h, _)| {
                name.strip_prefix(h)
                    .is_some_and(|rest| rest.starts_with([']', '.']))
            })
        {
            return *kind;
        }
    }
    FileKind::Lti
}

/// Runs the subcommand.
pub fn run(args: &ReportArgs) -> Result<(), CliError> {
    let title = match &args.file {
        Some(path) => format!("ambkit report: {}", path.display()),
        None => "ambkit report: bundled default system".to_string(),
    };
    let mut report = HtmlReport::new(title)
        .subtitle("Linear systems (eigenvalues, frequency and step response, discretization, margins), magnetic actuators (forces, K_i, K_x, inductance, slew rate, force maps), large-gap suspension, rotors and AMB closed loops (modes, stability, poles and zeros, sensitivity) and bearing design (sizing sequence, design search, coil sizing)")
        .meta("ambkit", env!("CARGO_PKG_VERSION"));
    match &args.file {
        None => {
            for (name, text) in DEFAULT_MODELS {
                let model = parse_lti_model(text, name, Path::new("."))?;
                report.push_section(model_section(&model)?);
            }
            for (name, text) in DEFAULT_ACTUATORS {
                let a = ambkit_model::parse_actuator_model(text, name)?;
                report.push_section(super::actuator::report_section(&a)?);
            }
            let m = ambkit_model::parse_lgmss_model(DEFAULT_LGMSS.1, DEFAULT_LGMSS.0)?;
            report.push_section(super::lgmss::report_section(&m)?);
            let r = ambkit_model::parse_rotor_model(DEFAULT_ROTOR.1, DEFAULT_ROTOR.0)?;
            report.push_section(super::rotor::report_section(&r)?);
            let spec = ambkit_model::parse_design_spec(
                DEFAULT_DESIGN.1,
                DEFAULT_DESIGN.0,
                Path::new("."),
            )?;
            report.push_section(super::design::report_section(&spec)?);
            let coils = ambkit_model::parse_coil_sizing_spec(DEFAULT_COILS.1, DEFAULT_COILS.0)?;
            report.push_section(super::design::coils::report_section(&coils)?);
        }
        Some(path) => {
            let section = match file_kind(path) {
                FileKind::Rotor => super::rotor::report_section(&super::rotor::load(path)?)?,
                FileKind::Lgmss => super::lgmss::report_section(&super::lgmss::load(path)?)?,
                FileKind::Actuator => {
                    super::actuator::report_section(&super::actuator::load(path)?)?
                }
                FileKind::Design => super::design::report_section(&super::design::load(path)?)?,
                FileKind::Coils => super::design::coils::report_section(
                    &ambkit_model::load_coil_sizing_spec(path)?,
                )?,
                FileKind::Lti => model_section(&super::lti::load(path)?)?,
            };
            report.push_section(section);
        }
    }
    let path = args.out.join("index.html");
    write_file(&path, report.render().as_bytes())?;
    if !args.quiet {
        print(&format!("report written to {}\n", path.display()))?;
    }
    Ok(())
}

/// Every analysis of one model as a report section.
fn model_section(model: &LtiModel) -> Result<Section, CliError> {
    let name = model.display_name();
    let sys = model.to_state_space()?;
    let mut section = Section::new(name.clone()).paragraph(format!(
        "Source: {}. {}, {}, {}, {}.",
        model.file,
        ambkit_report::count(sys.states(), "state"),
        ambkit_report::count(sys.inputs(), "input"),
        ambkit_report::count(sys.outputs(), "output"),
        sys.timebase()
    ));
    if let Some(d) = &model.info.description {
        section = section.paragraph(d.clone());
    }
    let values = eigenvalues(sys.a())?;
    let table = if matches!(sys.timebase(), Timebase::Discrete { .. }) {
        EigenTable::discrete(sys.a(), &values)?
    } else {
        EigenTable::from_matrix_eigenvalues(sys.a(), &values)?
    };
    let mut eig = Section::new("Eigenvalues (EIGS form, spec Table 8.3)");
    for t in render::eigen_tables(&table)? {
        if !t.rows().is_empty() {
            eig = eig.table(t);
        }
    }
    eig = eig.paragraph(super::rotor::capitalized(&render::stability_verdict(
        &table,
    )));
    if !values.is_empty() {
        eig = eig.figure(
            render::pole_map_svg(&format!("Eigenvalues: {name}"), &values)?,
            "Eigenvalues in the complex plane; the dashed line is the stability boundary.",
        );
    }
    section = section.subsection(eig);
    if sys.inputs() > 0 && sys.outputs() > 0 {
        section = section.subsection(bode_section(&name, &sys)?);
        section = section.subsection(step_section(&name, &sys)?);
    }
    if let (LtiSystem::TransferFunction(tf), Timebase::Continuous) =
        (&model.system, model.timebase())
    {
        let disc = discretize(&sys, REPORT_SAMPLE_TIME, DiscretizationMethod::TUSTIN)?;
        let raw = tustin_polynomials(tf, REPORT_SAMPLE_TIME, None)?;
        let rec = raw.delayed_causal()?;
        section = section.subsection(
            Section::new("Digital implementation at 100 us (spec 7.18-7.22)")
                .paragraph(
                    "Tustin, common form of spec 7.22: x(t + ts) = Phi x(t) + Gamma u(t), y = C x.",
                )
                .preformatted(render::discretization_text(&disc)?)
                .preformatted(render::difference_equation_text(&raw, &rec)?),
        );
    }
    // Margins are distances of a loop transfer L from -1; for a plant or a
    // controller they mean nothing, so only a model declared a loop gets them.
    match (sys.is_siso(), model.role) {
        (true, ModelRole::Loop) => {
            let m = margins(&sys)?;
            section = section.subsection(
                Section::new("Stability margins (the loop L, negative feedback)")
                    .preformatted(render::margins_text(&m)?),
            );
        }
        (true, ModelRole::System) => {
            section = section.subsection(Section::new("Stability margins").paragraph(
                "Not computed: the model is not declared a loop transfer (margins of a plant or a controller alone are meaningless). Declare an open loop L = plant x controller with `role = \"loop\"` in its [model] table.",
            ));
        }
        (false, _) => {}
    }
    Ok(section)
}

fn bode_section(name: &str, sys: &StateSpace) -> Result<Section, CliError> {
    let (lo, hi) = default_frequency_range(sys)?;
    let omega = system_frequency_grid(sys, lo, hi, 400)?;
    let response = frequency_response(sys, &omega, &FrequencyOptions::default())?;
    let data = bode(&response, sys.names());
    let svg = render::bode_svg(&format!("Bode diagram: {name}"), &data)?;
    Ok(Section::new("Frequency response").figure(
        svg,
        format!(
            "Magnitude and unwrapped phase, {:.3} Hz to {:.3} Hz, {:?} method.",
            lo / (2.0 * PI),
            hi / (2.0 * PI),
            response.method
        ),
    ))
}

fn step_section(name: &str, sys: &StateSpace) -> Result<Section, CliError> {
    let options = ResponseOptions {
        duration: None,
        samples: Some(500),
        keep_states: false,
    };
    let response = step(sys, 0, &options)?;
    let svg = render::time_response_svg(
        &format!("Step response: {name}"),
        &response,
        &sys.names().outputs,
    )?;
    Ok(Section::new("Step response")
        .figure(svg, format!("Unit step on {}.", sys.names().inputs[0])))
}
