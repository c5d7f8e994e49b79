//! The AMB controllers of a rotor model file: `[[controller]]` wiring (a sensor axis to
//! an actuator axis, or a sensor to an actuator for both planes), the
//! `[[controller.factor]]` transfer functions of spec 8.15 and `[controller.digital]`.

use ambkit_lti::TransferFunction;
use ambkit_lti::discretize::DiscretizationMethod;
use ambkit_rotor::controller::{
    lead_lag, notch, pd, pd_stiffness_damping, pid, pid_expanded, pid_series, pid_sum,
    pole_zero_pair, rolloff,
};
use ambkit_rotor::{Actuator, AxisController, ControlLaw, DigitalController, RotorError, Sensor};

use super::{
    CONTROLLER_FACTOR_KINDS, CONTROLLER_KEYS, DIGITAL_KEYS, FeedbackSign, boolean, choice,
    device_name, out_of_range, positive, whole,
};
use crate::document::{Context, Table, required, table_items};
use crate::error::{Issue, IssueKind};
use crate::units::Dimension;

/// The signal a controller `input`/`output` names: a device axis (`S1.x`) or a device
/// (`S1`, meaning both planes).
enum Wiring {
    /// One axis (`S1.x`).
    Axis(String),
    /// Both planes of a device.
    Device(String),
}

fn wiring(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    key: &str,
    what: &str,
    names: &[String],
) -> Option<Wiring> {
    let n = required(cx, t, key, "\"S1.x\"")?;
    let text = cx.string(n, &t.key_path(key))?;
    if names.contains(&text) {
        return Some(Wiring::Device(text));
    }
    if let Some((dev, axis)) = text.rsplit_once('.')
        && names.iter().any(|d| d == dev)
        && (axis == "x" || axis == "y")
    {
        return Some(Wiring::Axis(text));
    }
    let valid: Vec<String> = names
        .iter()
        .flat_map(|d| [d.clone(), format!("{d}.x"), format!("{d}.y")])
        .collect();
    let help = if valid.is_empty() {
        format!("the model has no {what}; add a [[{what}]] table")
    } else {
        format!("valid {what} signals: {}", valid.join(", "))
    };
    cx.push(
        Issue::new(
            IssueKind::System,
            format!(
                "`{}` = {text:?} names no {what} (or {what} axis)",
                t.key_path(key)
            ),
        )
        .at(n.span(), format!("no such {what}"))
        .key(t.key_path(key))
        .help(help),
    );
    None
}

pub(super) fn read_controllers(
    cx: &mut Context<'_>,
    top: &Table<'_, '_>,
    sensors: &[Sensor],
    actuators: &[Actuator],
    feedback: FeedbackSign,
) -> Option<Vec<AxisController>> {
    let sensor_names: Vec<String> = sensors.iter().map(|s| s.name.clone()).collect();
    let actuator_names: Vec<String> = actuators.iter().map(|a| a.name.clone()).collect();
    let mut out = Vec::new();
    let mut names = Vec::new();
    let mut ok = true;
    for (key, node) in table_items(cx, top, "controller") {
        let Some(t) = Table::open(cx, top, &key, node, CONTROLLER_KEYS) else {
            ok = false;
            continue;
        };
        let name = device_name(cx, &t, "controller", &mut names);
        let input = wiring(cx, &t, "input", "sensor", &sensor_names);
        let output = wiring(cx, &t, "output", "actuator", &actuator_names);
        let factors = read_factors(cx, &t, feedback);
        let digital = match t.get("digital") {
            Some(n) => Table::open(cx, &t, "digital", n, DIGITAL_KEYS)
                .and_then(|d| read_digital(cx, &d))
                .map(Some),
            None => Some(None),
        };
        let (Some(name), Some(input), Some(output), Some(factors), Some(digital)) =
            (name, input, output, factors, digital)
        else {
            ok = false;
            continue;
        };
        let law = match digital {
            Some(mut d) => {
                d.design = factors;
                ControlLaw::Digital(d)
            }
            None => ControlLaw::Factors(factors),
        };
        let pairs = match (input, output) {
            (Wiring::Axis(i), Wiring::Axis(o)) => vec![(name.clone(), i, o)],
            (Wiring::Device(i), Wiring::Device(o)) => ["x", "y"]
                .iter()
                .map(|p| {
                    (
                        format!("{name}.{p}"),
                        format!("{i}.{p}"),
                        format!("{o}.{p}"),
                    )
                })
                .collect(),
            _ => {
                cx.push(
                    Issue::new(IssueKind::Conflict, format!("[{}] mixes a device and an axis in `input` and `output`", t.path()))
                        .at(t.span(), "input and output differ in kind")
                        .key(t.key_path("output"))
                        .help("name two axes (input = \"S1.x\", output = \"A1.x\") or two devices (input = \"S1\", output = \"A1\", both planes)"),
                );
                ok = false;
                continue;
            }
        };
        for (n, i, o) in pairs {
            let c = AxisController {
                name: n,
                input: i,
                output: o,
                law: law.clone(),
            };
            if let Err(e) = c.block() {
                let too_large = matches!(
                    e,
                    ambkit_rotor::RotorError::Lti(ambkit_lti::LtiError::TooLarge { .. })
                );
                let help = if too_large {
                    "lower the order of the law (the lengths of its factors' denominators)"
                } else {
                    "the law must be a proper continuous SISO transfer function (no more zeros than poles)"
                };
                cx.push(
                    Issue::new(IssueKind::System, e.to_string())
                        .at(t.span(), "this controller")
                        .key(t.path().to_string())
                        .help(help),
                );
                ok = false;
                break;
            }
            out.push(c);
        }
    }
    ok.then_some(out)
}

fn read_digital(cx: &mut Context<'_>, d: &Table<'_, '_>) -> Option<DigitalController> {
    let ts = positive(cx, d, "sample_time", Dimension::TIME, "\"100 us\"");
    let method = match d.get("method") {
        Some(n) => choice(cx, n, &d.key_path("method"), &["tustin", "zoh"]).map(|k| {
            if k == 0 {
                DiscretizationMethod::TUSTIN
            } else {
                DiscretizationMethod::ZeroOrderHold
            }
        }),
        None => Some(DiscretizationMethod::TUSTIN),
    };
    let delay = match d.get("delay_samples") {
        Some(n) => whole(
            cx,
            n,
            &d.key_path("delay_samples"),
            0,
            "the computation delay must be a whole number of samples >= 0",
        ),
        None => Some(1),
    };
    let hold = match d.get("hold_delay") {
        Some(n) => boolean(cx, n, &d.key_path("hold_delay")),
        None => Some(true),
    };
    let pade = match d.get("pade_order") {
        Some(n) => match whole(
            cx,
            n,
            &d.key_path("pade_order"),
            1,
            "the Pade order must be 1..=10",
        ) {
            Some(v) if v <= 10 => Some(v),
            Some(_) => {
                cx.push(out_of_range(
                    n,
                    &d.key_path("pade_order"),
                    "the Pade order must be 1..=10",
                ));
                None
            }
            None => None,
        },
        None => Some(2),
    };
    Some(DigitalController {
        design: Vec::new(),
        ts: ts?,
        method: method?,
        delay_samples: delay?,
        hold_delay: hold?,
        pade_order: pade?,
    })
}

fn all_factor_keys() -> Vec<&'static str> {
    let mut keys = vec!["kind"];
    for (_, ks) in CONTROLLER_FACTOR_KINDS {
        for k in *ks {
            if !keys.contains(k) {
                keys.push(k);
            }
        }
    }
    keys
}

fn read_factors(
    cx: &mut Context<'_>,
    t: &Table<'_, '_>,
    feedback: FeedbackSign,
) -> Option<Vec<TransferFunction>> {
    let items = table_items(cx, t, "factor");
    if items.is_empty() && t.get("factor").is_none() {
        cx.push(
            Issue::new(IssueKind::MissingKey, format!("[{}] has no control law: add [[controller.factor]] tables", t.path()))
                .at(t.span(), "no factors")
                .key(t.key_path("factor"))
                .help("e.g.\n[[controller.factor]]\nkind = \"pd\"\nk = 9e6\ntz = \"1.86 ms\"\ntp = \"0.124 ms\""),
        );
        return None;
    }
    let keys = all_factor_keys();
    let mut out = Vec::new();
    let mut ok = true;
    for (key, node) in items {
        let Some(f) = Table::open(cx, t, &key, node, &keys) else {
            ok = false;
            continue;
        };
        match read_factor(cx, &f) {
            Some(tf) => out.push(tf),
            None => ok = false,
        }
    }
    if !ok {
        return None;
    }
    if feedback == FeedbackSign::Positive {
        // c = +H v: the block computes -H' v, so H' = -H.
        match TransferFunction::new(vec![-1.0], vec![1.0]) {
            Ok(g) => out.insert(0, g),
            Err(e) => {
                cx.push(
                    Issue::new(IssueKind::System, e.to_string()).at(t.span(), "this controller"),
                );
                return None;
            }
        }
    }
    Some(out)
}

/// One factor; keys of another kind are reported.
fn read_factor(cx: &mut Context<'_>, f: &Table<'_, '_>) -> Option<TransferFunction> {
    let kinds: Vec<&str> = CONTROLLER_FACTOR_KINDS.iter().map(|(k, _)| *k).collect();
    let n = required(cx, f, "kind", "\"pd\"")?;
    let k = choice(cx, n, &f.key_path("kind"), &kinds)?;
    let (kind, allowed) = CONTROLLER_FACTOR_KINDS[k];
    let mut clean = true;
    for key in all_factor_keys() {
        if key != "kind"
            && !allowed.contains(&key)
            && let Some(span) = f.key_span(key)
        {
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!("`{}` does not belong to a `{kind}` factor", f.key_path(key)),
                )
                .at(span, format!("not a {kind} key"))
                .key(f.key_path(key))
                .help(format!("a {kind} factor takes: {}", allowed.join(", "))),
            );
            clean = false;
        }
    }
    if !clean {
        return None;
    }
    let num = Dimension::DIMENSIONLESS;
    let time = Dimension::TIME;
    let hz = Dimension::FREQUENCY;
    let built = match kind {
        "pd" => {
            if f.get("stiffness").is_some()
                || f.get("damping").is_some()
                || f.get("alpha").is_some()
            {
                let v = params(
                    cx,
                    f,
                    &[("stiffness", num), ("damping", num), ("alpha", num)],
                    &["k", "tz", "tp"],
                )?;
                pd_stiffness_damping(v[0], v[1], v[2])
            } else {
                let v = params(cx, f, &[("k", num), ("tz", time), ("tp", time)], &[])?;
                pd(v[0], v[1], v[2])
            }
        }
        "pid" => {
            let forms = ["sum", "expanded", "series", "parallel"];
            let form = required(cx, f, "form", "\"sum\"")
                .and_then(|n| choice(cx, n, &f.key_path("form"), &forms))?;
            let sets: [&[(&str, Dimension)]; 4] = [
                &[("t", num), ("k", num), ("tz", time), ("tp", time)],
                &[
                    ("k", num),
                    ("a2", num),
                    ("a1", num),
                    ("a0", num),
                    ("b2", num),
                ],
                &[
                    ("k", num),
                    ("c_over_k", time),
                    ("z", Dimension::ANGULAR_VELOCITY),
                    ("ratio", num),
                ],
                &[("kp", num), ("ki", num), ("kd", num), ("tau", time)],
            ];
            let mine: Vec<&str> = sets[form].iter().map(|(k, _)| *k).collect();
            let others: Vec<&str> = sets
                .iter()
                .flat_map(|s| s.iter().map(|(k, _)| *k))
                .filter(|k| !mine.contains(k))
                .collect();
            let v = params(cx, f, sets[form], &others)?;
            match form {
                0 => pid_sum(v[0], v[1], v[2], v[3]),
                1 => pid_expanded(v[0], v[1], v[2], v[3], v[4]),
                2 => pid_series(v[0], v[1], v[2], v[3]),
                _ => pid(v[0], v[1], v[2], v[3]),
            }
        }
        "rolloff" => {
            let v = params(cx, f, &[("frequency", hz)], &[])?;
            rolloff(v[0])
        }
        "lead_lag" => {
            let v = params(cx, f, &[("zero", hz), ("pole", hz)], &[])?;
            lead_lag(v[0], v[1])
        }
        "notch" => {
            let v = params(
                cx,
                f,
                &[("frequency", hz), ("zeta_zero", num), ("zeta_pole", num)],
                &[],
            )?;
            notch(v[0], v[1], v[2])
        }
        "pole_zero_pair" => {
            let v = params(
                cx,
                f,
                &[
                    ("zero_frequency", hz),
                    ("zero_damping", num),
                    ("pole_frequency", hz),
                    ("pole_damping", num),
                ],
                &[],
            )?;
            pole_zero_pair(v[0], v[1], v[2], v[3])
        }
        _ => {
            let numerator = required(cx, f, "numerator", "[1.0, 0.0]")
                .and_then(|n| cx.number_list(n, &f.key_path("numerator")));
            let denominator = required(cx, f, "denominator", "[1.0, 10.0]")
                .and_then(|n| cx.number_list(n, &f.key_path("denominator")));
            TransferFunction::new(numerator?, denominator?).map_err(RotorError::from)
        }
    };
    match built {
        Ok(tf) => Some(tf),
        Err(e) => {
            cx.push(
                Issue::new(IssueKind::OutOfRange, format!("[{}]: {e}", f.path()))
                    .at(f.span(), format!("invalid {kind} factor"))
                    .key(f.path().to_string())
                    .help("see the controller factors in docs/model-format.md"),
            );
            None
        }
    }
}

/// Required parameters of a factor; `excluded` keys (another form's) are conflicts.
fn params(
    cx: &mut Context<'_>,
    f: &Table<'_, '_>,
    keys: &[(&str, Dimension)],
    excluded: &[&str],
) -> Option<Vec<f64>> {
    let mut ok = true;
    for key in excluded {
        if let Some(span) = f.key_span(key) {
            let mine: Vec<&str> = keys.iter().map(|(k, _)| *k).collect();
            cx.push(
                Issue::new(
                    IssueKind::Conflict,
                    format!(
                        "`{}` belongs to another form of this factor",
                        f.key_path(key)
                    ),
                )
                .at(span, "other form")
                .key(f.key_path(key))
                .help(format!("this form takes: {}", mine.join(", "))),
            );
            ok = false;
        }
    }
    let mut out = Vec::with_capacity(keys.len());
    for (key, dim) in keys {
        let example = if *dim == Dimension::TIME {
            "\"1 ms\""
        } else if *dim == Dimension::FREQUENCY {
            "\"300 Hz\""
        } else {
            "1.0"
        };
        match required(cx, f, key, example).and_then(|n| cx.quantity(n, &f.key_path(key), *dim)) {
            Some(v) => out.push(v),
            None => ok = false,
        }
    }
    ok.then_some(out)
}
