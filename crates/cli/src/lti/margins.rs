//! `ambkit lti margins FILE`: gain/phase/delay margins and the sensitivity peak of a SISO loop.

use ambkit_lti::eigen::eigenvalues;
use ambkit_lti::interconnect::{FeedbackSign, feedback};
use ambkit_lti::margins::{StabilityMargins, margins};
use ambkit_lti::stability::{Stability, StabilityTolerance, classify, classify_discrete, overall};
use ambkit_lti::{StateSpace, Timebase};
use faer::Mat;
use serde::Serialize;

use crate::args::MarginsArgs;
use crate::error::CliError;
use crate::output::{print, print_json};

#[derive(Serialize)]
struct MarginsOutput<'a> {
    model: String,
    /// Open-loop poles of L in the right half plane (outside the unit circle in
    /// discrete time): with any, margins alone do not decide closed-loop stability.
    open_loop_unstable_poles: usize,
    /// Whether the unity negative-feedback loop 1/(1 + L) is stable (its eigenvalues).
    closed_loop_stable: bool,
    #[serde(flatten)]
    margins: &'a StabilityMargins,
}

/// Counts open-loop poles strictly inside the right half plane (outside the unit
/// circle), which the Nyquist criterion must see encircled, and checks that every
/// closed-loop eigenvalue is strictly stable, both with the tolerance of
/// [`ambkit_lti::stability`]. Poles on the stability boundary (integrators,
/// marginal within the tolerance) are not counted: the Nyquist contour is
/// indented around them.
fn loop_stability(sys: &StateSpace) -> Result<(usize, bool), CliError> {
    let timebase = sys.timebase();
    let verdicts = |a: &Mat<f64>| -> Result<Vec<Stability>, CliError> {
        let values = eigenvalues(a)?;
        Ok(match timebase {
            Timebase::Continuous => classify(&values, &StabilityTolerance::for_matrix(a, &values)),
            Timebase::Discrete { .. } => {
                classify_discrete(&values, &StabilityTolerance::discrete(Some(a), &values))
            }
        })
    };
    let open_unstable = verdicts(sys.a())?
        .iter()
        .filter(|v| **v == Stability::Unstable)
        .count();
    let unity = StateSpace::static_gain(Mat::from_fn(1, 1, |_, _| 1.0))?.with_timebase(timebase);
    let closed = feedback(sys, &unity, FeedbackSign::Negative)?;
    let closed_stable = overall(&verdicts(closed.a())?).is_stable();
    Ok((open_unstable, closed_stable))
}

/// Runs the subcommand.
pub fn run(args: &MarginsArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    // Poles, zeros, and one complex solve per point of a grid of some thousands of
    // frequencies (about 5000 n^3).
    super::check_size(&args.file, &model, 6.0, 5000.0, false, |_, _, _| 0.0)?;
    let sys = model.to_state_space()?;
    if !sys.is_siso() {
        return Err(CliError::argument(
            format!(
                "{} has {} and {}; margins need a SISO loop transfer function",
                args.file.display(),
                ambkit_report::count(sys.inputs(), "input"),
                ambkit_report::count(sys.outputs(), "output")
            ),
            "give the loop L = plant x controller as a [transfer_function] or a one-input one-output [state_space]",
        ));
    }
    let result = margins(&sys)?;
    let (open_loop_unstable_poles, closed_loop_stable) = loop_stability(&sys)?;
    if args.common.json {
        return print_json(&MarginsOutput {
            model: model.display_name(),
            open_loop_unstable_poles,
            closed_loop_stable,
            margins: &result,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!("{}: loop L(s), negative feedback\n\n", model.display_name());
    text.push_str(&ambkit_report::lti::margins_text(&result)?);
    text.push_str(&format!(
        "\nclosed loop 1/(1 + L): {}\n",
        if closed_loop_stable {
            "stable"
        } else {
            "UNSTABLE"
        }
    ));
    if open_loop_unstable_poles > 0 {
        text.push_str(&format!(
            "note: L has {open_loop_unstable_poles} unstable open-loop pole(s); the margins above \
             are distances to the critical point, not a stability proof (Nyquist: the closed \
             loop needs {open_loop_unstable_poles} counter-clockwise encirclement(s) of -1)\n"
        ));
    }
    print(&text)
}
