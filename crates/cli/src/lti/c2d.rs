//! `ambkit lti c2d FILE --ts T --method M`: discretization (spec 7.18-7.22).

use ambkit_lti::difference_equation::{DifferenceEquation, TustinPolynomials, tustin_polynomials};
use ambkit_lti::discretize::{Discretization, DiscretizationMethod, discretize};
use ambkit_lti::{Timebase, mat_to_rows};
use ambkit_model::LtiSystem;
use ambkit_model::units::Dimension;
use serde::Serialize;

use crate::args::{C2dArgs, C2dMethod};
use crate::error::CliError;
use crate::output::{print, print_json};

/// The JSON contract of `lti c2d --json`.
#[derive(Serialize)]
struct C2dOutput {
    model: String,
    method: &'static str,
    ts_s: f64,
    prewarp_hz: Option<f64>,
    /// How `gamma` enters: `"u(t)"` or `"u(t) + u(t - ts)"`.
    input_term: &'static str,
    phi: Vec<Vec<f64>>,
    gamma: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
    /// Difference-equation coefficients (spec 7.18 step 4), highest power of z first.
    #[serde(skip_serializing_if = "Option::is_none")]
    numerator: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    denominator: Option<Vec<f64>>,
    /// The causal recursion of spec 7.18 step 7.
    #[serde(skip_serializing_if = "Option::is_none")]
    recursion: Option<Recursion>,
}

#[derive(Serialize)]
struct Recursion {
    /// Coefficients on y(t - k ts), k = 1..n.
    output_coeffs: Vec<f64>,
    /// Coefficients on x(t - k ts), k = 1..n+1.
    input_coeffs: Vec<f64>,
}

/// Runs the subcommand.
pub fn run(args: &C2dArgs) -> Result<(), CliError> {
    let ts = super::quantity_arg("--ts", &args.ts, Dimension::TIME)?;
    let prewarp_hz = args
        .prewarp
        .as_deref()
        .map(|p| super::quantity_arg("--prewarp", p, Dimension::FREQUENCY))
        .transpose()?;
    if let (Some(f), Some(text)) = (prewarp_hz, args.prewarp.as_deref()) {
        // The Tustin prewarp needs 0 < w < pi / ts: below the Nyquist frequency
        // 1 / (2 ts). Said in the unit the frequency was typed in.
        let nyquist = 0.5 / ts;
        if f >= nyquist {
            let (limit, unit) = crate::quantity::frequency_in_unit_of(text, nyquist);
            return Err(CliError::argument(
                format!(
                    "--prewarp {text:?} is not below the Nyquist frequency {} {unit} of --ts {:?}",
                    ambkit_report::NumberFormat::significant(6).format(limit),
                    args.ts
                ),
                "prewarp below the Nyquist frequency 1 / (2 ts), or shorten --ts",
            ));
        }
    }
    let prewarp = prewarp_hz.map(|f| 2.0 * std::f64::consts::PI * f);
    let model = super::load(&args.file)?;
    if let Timebase::Discrete { sample_time } = model.timebase() {
        return Err(CliError::argument(
            format!(
                "{} is already discrete (sample_time = {sample_time} s)",
                args.file.display()
            ),
            "c2d discretizes continuous models: remove sample_time from the model",
        ));
    }
    let (method, name, input_term) = match args.method {
        C2dMethod::Tustin => (DiscretizationMethod::Tustin { prewarp }, "tustin", "u(t)"),
        C2dMethod::TustinDelayed => (
            DiscretizationMethod::TustinDelayedInput { prewarp },
            "tustin-delayed",
            "u(t) + u(t - ts)",
        ),
        C2dMethod::Bilinear => (
            DiscretizationMethod::Bilinear { prewarp },
            "bilinear",
            "u(t)",
        ),
        C2dMethod::Zoh => {
            if prewarp.is_some() {
                return Err(CliError::argument(
                    "--prewarp applies to the Tustin methods only",
                    "drop --prewarp, or use --method tustin|tustin-delayed|bilinear",
                ));
            }
            (DiscretizationMethod::ZeroOrderHold, "zoh", "u(t)")
        }
    };
    // The matrix exponential or the Tustin solve (at most about 40 n^3); Phi, Gamma,
    // C and D are printed, with the polynomials of a transfer function.
    super::check_size(
        &args.file,
        &model,
        8.0,
        40.0,
        args.common.json || !args.common.quiet,
        |n, m, p| n * n + n * m + p * n + p * m + 4.0 * (n + 1.0),
    )?;
    let sys = model.to_state_space()?;
    // The model is valid and the method known: a failure here comes from --ts (a
    // pole at 2 / ts makes the Tustin map singular; an absurd --ts overflows).
    let ts_error = |e: ambkit_lti::LtiError| match e {
        ambkit_lti::LtiError::Singular { .. } | ambkit_lti::LtiError::OutOfRange { .. } => {
            CliError::argument(
                format!("--ts {:?}: {e}", args.ts),
                "choose another sample time (a model pole at 2 / ts makes the Tustin map singular)",
            )
        }
        // Finite coefficients and sample time whose result overflows (a coefficient
        // near 1e308, powers of 2 / ts of a high order).
        ambkit_lti::LtiError::NonFinite { .. } => CliError::argument(
            format!(
                "--ts {:?} with the coefficients of {}: {e}",
                args.ts,
                args.file.display()
            ),
            "the result does not fit in double precision: rescale the model's coefficients \
             (they must stay far below 1e308 with their powers of 2 / ts) or choose another --ts",
        ),
        other => CliError::Analysis(other),
    };
    let disc = discretize(&sys, ts, method).map_err(ts_error)?;
    // The difference equation of spec 7.18 exists for transfer-function models
    // under the Tustin map.
    let polys = match (&model.system, args.method) {
        (
            LtiSystem::TransferFunction(tf),
            C2dMethod::Tustin | C2dMethod::TustinDelayed | C2dMethod::Bilinear,
        ) => {
            let p = tustin_polynomials(tf, ts, prewarp).map_err(ts_error)?;
            let r = p.delayed_causal()?;
            Some((p, r))
        }
        _ => None,
    };
    if args.common.json {
        return print_json(&C2dOutput {
            model: model.display_name(),
            method: name,
            ts_s: ts,
            prewarp_hz,
            input_term,
            phi: mat_to_rows(&disc.phi),
            gamma: mat_to_rows(&disc.gamma),
            c: mat_to_rows(&disc.c),
            d: mat_to_rows(&disc.d),
            numerator: polys.as_ref().map(|(p, _)| p.beta.clone()),
            denominator: polys.as_ref().map(|(p, _)| p.alpha.clone()),
            recursion: polys.as_ref().map(|(_, r)| Recursion {
                output_coeffs: r.output_coeffs.clone(),
                input_coeffs: r.input_coeffs.clone(),
            }),
        });
    }
    if args.common.quiet {
        return Ok(());
    }
    print(&human(
        &model.display_name(),
        name,
        input_term,
        &disc,
        polys.as_ref(),
    )?)
}

fn human(
    model: &str,
    method: &str,
    input_term: &str,
    disc: &Discretization,
    polys: Option<&(TustinPolynomials, DifferenceEquation)>,
) -> Result<String, CliError> {
    use ambkit_report::lti::{difference_equation_text, discretization_text};
    let mut text = format!(
        "{model}: {method}, ts = {} s\nx(t + ts) = Phi x(t) + Gamma [{input_term}],  y = C x + D u\n\n",
        ambkit_report::NumberFormat::significant(6).format(disc.ts)
    );
    text.push_str(&discretization_text(disc)?);
    if let Some((p, r)) = polys {
        text.push('\n');
        text.push_str(&difference_equation_text(p, r)?);
    }
    Ok(text)
}
