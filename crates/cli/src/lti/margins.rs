//! `ambkit lti margins FILE`: gain/phase/delay margins and the sensitivity peak of a SISO loop.

use ambkit_lti::margins::{StabilityMargins, margins};
use serde::Serialize;

use crate::args::MarginsArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

#[derive(Serialize)]
struct MarginsOutput<'a> {
    model: String,
    #[serde(flatten)]
    margins: &'a StabilityMargins,
}

/// Runs the subcommand.
pub fn run(args: &MarginsArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    let sys = model.to_state_space()?;
    if !sys.is_siso() {
        return Err(CliError::argument(
            format!(
                "{} has {} inputs and {} outputs; margins need a SISO loop transfer function",
                args.file.display(),
                sys.inputs(),
                sys.outputs()
            ),
            "give the loop L = plant x controller as a [transfer_function] or a one-input one-output [state_space]",
        ));
    }
    let result = margins(&sys)?;
    if args.common.json {
        return print_json(&MarginsOutput {
            model: model.display_name(),
            margins: &result,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!("{}: loop L(s), negative feedback\n\n", model.display_name());
    text.push_str(&ambkit_report::lti::margins_text(&result)?);
    print(&text)
}
