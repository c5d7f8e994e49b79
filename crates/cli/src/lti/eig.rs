//! `ambkit lti eig FILE`: balanced eigenvalues of A in the EIGS table form (spec Table 8.3).

use ambkit_lti::Timebase;
use ambkit_lti::eigen::{EigenTable, eigenvalues};
use ambkit_lti::stability::Stability;
use serde::Serialize;

use crate::args::EigArgs;
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

/// The JSON contract of `lti eig --json` (keys scripts depend on).
#[derive(Serialize)]
struct EigOutput<'a> {
    model: String,
    states: usize,
    eigenvalues: Vec<Complex>,
    stable: bool,
    /// `"stable"`, `"marginal"` or `"unstable"`.
    stability: Stability,
    /// Continuous time: the real-part tolerance (1/s); discrete time: the
    /// tolerance on `|z| - 1`.
    marginal_tolerance: f64,
    timebase: &'static str,
    table: &'a EigenTable,
}

#[derive(Serialize)]
struct Complex {
    re: f64,
    im: f64,
}

/// Runs the subcommand.
pub fn run(args: &EigArgs) -> Result<(), CliError> {
    let model = super::load(&args.file)?;
    // Balancing, Hessenberg and the Schur form (about 15 n^3); the table prints a
    // row of three numbers per eigenvalue.
    super::check_size(
        &args.file,
        &model,
        4.0,
        15.0,
        args.common.json || !args.common.quiet,
        |n, _, _| 3.0 * n,
    )?;
    let sys = model.to_state_space()?;
    let values = eigenvalues(sys.a())?;
    // A discrete model is judged on the unit circle, not on the real part.
    let discrete = matches!(sys.timebase(), Timebase::Discrete { .. });
    let table = if discrete {
        EigenTable::discrete(sys.a(), &values)?
    } else {
        EigenTable::from_matrix_eigenvalues(sys.a(), &values)?
    };
    if let Some(path) = &args.plot {
        let svg = ambkit_report::lti::pole_map_svg(
            &format!("Eigenvalues: {}", model.display_name()),
            &values,
        )?;
        write_file(path, svg.as_bytes())?;
    }
    if args.common.json {
        return print_json(&EigOutput {
            model: model.display_name(),
            states: sys.states(),
            eigenvalues: values
                .iter()
                .map(|v| Complex { re: v.re, im: v.im })
                .collect(),
            stable: table.stable,
            stability: table.stability,
            marginal_tolerance: table.tolerance.boundary,
            timebase: if discrete { "discrete" } else { "continuous" },
            table: &table,
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "{}: {}\n\n",
        model.display_name(),
        ambkit_report::count(sys.states(), "state")
    );
    text.push_str(&ambkit_report::lti::eigen_table_text(&table)?);
    print(&text)
}
