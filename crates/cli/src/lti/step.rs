//! `ambkit lti step FILE`: unit-step response of every output to every input.

use ambkit_lti::time_response::{ResponseOptions, TimeResponse, step};
use ambkit_model::units::Dimension;
use serde::Serialize;

use crate::args::StepArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `lti step --json`.
#[derive(Serialize)]
struct StepOutput {
    model: String,
    /// One response per input: `responses[j].outputs[i][k]`.
    responses: Vec<InputResponse>,
}

#[derive(Serialize)]
struct InputResponse {
    input: String,
    outputs: Vec<String>,
    time_s: Vec<f64>,
    values: Vec<Vec<f64>>,
}

/// Runs the subcommand.
pub fn run(args: &StepArgs) -> Result<(), CliError> {
    let duration = args
        .duration
        .as_deref()
        .map(|d| super::quantity_arg("--duration", d, Dimension::TIME))
        .transpose()?;
    if args.points < 2 {
        return Err(CliError::argument(
            format!("--points {} is too few", args.points),
            "give at least 2 time samples",
        ));
    }
    let model = super::load(&args.file)?;
    // The matrix exponential of the sample step (about 40 n^3); the samples are
    // checked with --points below.
    super::check_size(&args.file, &model, 8.0, 40.0, false, |_, _, _| 0.0)?;
    let sys = model.to_state_space()?;
    if sys.inputs() == 0 || sys.outputs() == 0 {
        return Err(CliError::argument(
            format!(
                "{} has no inputs or no outputs: there is no step response",
                args.file.display()
            ),
            "give b and c in [state_space], or use a [transfer_function]",
        ));
    }
    crate::limits::step_response(
        args.points,
        sys.inputs(),
        sys.outputs(),
        sys.states(),
        args.common.json || !args.common.quiet,
    )
    .check()?;
    let options = ResponseOptions {
        duration,
        samples: Some(args.points),
        keep_states: false,
    };
    let names = sys.names().clone();
    let mut responses: Vec<(String, TimeResponse)> = Vec::with_capacity(sys.inputs());
    for j in 0..sys.inputs() {
        responses.push((names.inputs[j].clone(), step(&sys, j, &options)?));
    }
    let name = model.display_name();
    if let Some(path) = &args.plot {
        // One figure: the first input's response when there are several (each is in the JSON).
        let (input, first) = &responses[0];
        let svg = ambkit_report::lti::time_response_svg(
            &format!("Step response from {input}: {name}"),
            first,
            &names.outputs,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&StepOutput {
            model: name,
            responses: responses
                .into_iter()
                .map(|(input, r)| InputResponse {
                    input,
                    outputs: names.outputs.clone(),
                    time_s: r.time,
                    values: r.outputs,
                })
                .collect(),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!("{name}: unit step response\n\n");
    for (input, r) in &responses {
        text.push_str(&ambkit_report::lti::step_summary_text(
            input,
            &names.outputs,
            r,
        )?);
        text.push('\n');
    }
    if let Some(path) = &args.plot {
        text.push_str(&format!("step response written to {}\n", path.display()));
    }
    print(&text)
}
