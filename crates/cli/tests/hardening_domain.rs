//! Issue 11 (hardening), the domain defects: every reproducer of the issue run on
//! the real binary. Oversized problems are refused with the estimate (no panic,
//! no allocation), marginal poles are "marginal", whirl labels and rigid-body
//! modes are clean, the report computes margins only for loops, and the LGMSS
//! options are validated with the option, the value and the limit.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers fail loudly by design"
)]

use std::path::Path;

use serde_json::Value;

mod common;

use common::*;

const LGMSS: &str = "examples/lgmss/eight_coil.toml";
const COMPRESSOR: &str = "examples/rotor/compressor_like.toml";
const PINNED: &str = "examples/rotor/pinned_beam.toml";

/// Runs `ambkit args` in `dir`, requires the exit code `code` and returns stderr
/// (with stdout appended).
fn fails_in(dir: &Path, args: &[&str], code: i32) -> String {
    let out = ambkit_in(dir, args);
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stderr),
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(out.status.code(), Some(code), "ambkit {args:?}:\n{text}");
    assert!(!text.contains("panicked"), "{text}");
    text
}

fn fails(args: &[&str], code: i32) -> String {
    fails_in(&root(), args, code)
}

fn stdout(args: &[&str]) -> String {
    let out = ambkit(args);
    assert!(
        out.status.success(),
        "ambkit {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The text of `miette` without its line breaks and box drawing, for matching
/// phrases that wrap.
fn flat(text: &str) -> String {
    text.split_whitespace()
        .filter(|w| !w.chars().all(|c| "│╰─▶×├".contains(c)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Item 1: a one-segment shaft of a million elements (a 4 000 004-DOF dense
/// problem, 448 TB) is refused as the model file is read: the element count is
/// bounded (at most 100 000, named with the field and line). 5000 elements (the
/// 6.2 GB case, within the bound) is refused by the dense check with the estimate
/// and the limit, exit 2, in bounded memory: the limit is the CLI's 4 GiB memory cap
/// (4.29 GB), which the CLI hands to the domain crates' dense checks.
#[test]
fn issue_11_huge_rotor_is_refused_with_the_memory_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let shaft = |elements: usize| {
        std::fs::write(
            dir.path().join("shaft.toml"),
            format!(
                "[[rotor.shaft]]\nlength = \"1 m\"\nelements = {elements}\nouter_diameter = \"50 mm\"\n"
            ),
        )
        .unwrap();
        flat(&fails_in(dir.path(), &["rotor", "modes", "shaft.toml"], 2))
    };
    let text = shaft(1_000_000);
    assert!(
        text.contains("rotor.shaft[0].elements")
            && text.contains("out of range")
            && text.contains("from 1 to 100000")
            && text.contains("shaft.toml:3"),
        "{text}"
    );
    let text = shaft(5000);
    assert!(text.contains("would need about"), "{text}");
    assert!(text.contains("11.2 GB"), "{text}");
    assert!(text.contains("4.29 GB"), "{text}");
    assert!(text.contains("5000 shaft elements"), "{text}");
    assert!(text.contains("--max-memory"), "{text}");
}

/// Item 1: `rotor campbell --count` beyond the modes the rotor has is a clear
/// error naming the largest valid count (the choice: an error, not a clamp).
#[test]
fn issue_11_campbell_count_beyond_the_modes_is_an_error() {
    let text = flat(&fails(
        &[
            "rotor",
            "campbell",
            COMPRESSOR,
            "--speeds",
            "0..1000:3",
            "--count",
            "97",
        ],
        2,
    ));
    assert!(text.contains("at most 96"), "{text}");
    let text = flat(&fails(
        &[
            "rotor",
            "campbell",
            PINNED,
            "--speeds",
            "0..1000:3",
            "--count",
            "1000",
        ],
        2,
    ));
    assert!(text.contains("at most 242"), "{text}");
    // The largest valid count runs.
    stdout(&[
        "rotor",
        "campbell",
        COMPRESSOR,
        "--speeds",
        "0..1000:3",
        "--count",
        "96",
        "--quiet",
    ]);
}

/// Item 1: `lti eig` on a transfer function with 200 002 denominator
/// coefficients is refused before its state-space form is built (200 001 dense
/// states: the matrices alone are over a TiB), not an allocation panic.
#[test]
fn issue_11_huge_transfer_function_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let den = vec!["1.0"; 200_002].join(", ");
    std::fs::write(
        dir.path().join("tf.toml"),
        format!("[transfer_function]\nnumerator = [1.0]\ndenominator = [{den}]\n"),
    )
    .unwrap();
    let text = flat(&fails_in(dir.path(), &["lti", "eig", "tf.toml"], 2));
    assert!(
        text.contains("200001 states") && text.contains("TiB") && text.contains("4 GiB limit"),
        "{text}"
    );
}

/// Item 2: `lgmss control` calls the undamped x, y oscillations and the yaw
/// double integrator "marginal" (not "stable"), and `lgmss model --yaw 30` the
/// split double zero +-4.6e-7 too (not "unstable" and "stable").
#[test]
fn issue_11_lgmss_marginal_poles_are_marginal() {
    let v = json(&["lgmss", "control", LGMSS, "--json"]);
    for m in v["open_loop"].as_array().unwrap() {
        let re = m["re"].as_f64().unwrap();
        let want = if re.abs() < 1.0 {
            "marginal"
        } else if re > 0.0 {
            "unstable"
        } else {
            "stable"
        };
        assert_eq!(m["stability"], want, "{m}");
    }
    assert_eq!(v["open_loop_stability"], "unstable");
    assert_eq!(v["closed_loop_stability"], "stable");
    let text = stdout(&["lgmss", "control", LGMSS]);
    assert!(text.contains("marginal"), "{text}");
    assert!(
        !text.contains("  yes") && !text.contains(" stable\n yaw"),
        "{text}"
    );
    let v = json(&["lgmss", "model", LGMSS, "--yaw", "30", "--json"]);
    let values = v["eigenvalues"].as_array().unwrap();
    let verdicts = v["eigenvalue_stability"].as_array().unwrap();
    assert_eq!(values.len(), verdicts.len());
    let mut marginal = 0;
    for (e, s) in values.iter().zip(verdicts) {
        if e["re"].as_f64().unwrap().abs() < 1.0 {
            assert_eq!(s, "marginal", "{e}");
            marginal += 1;
        }
    }
    assert_eq!(marginal, 6);
    assert_eq!(v["stability"], "unstable");
    let text = stdout(&["lgmss", "model", LGMSS, "--yaw", "30"]);
    assert!(text.contains("marginal"), "{text}");
}

/// Item 2: an undamped pair in `lti eig` is marginal with the tolerance stated.
#[test]
fn issue_11_lti_eig_undamped_pair_is_marginal() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("a.toml"),
        "[state_space]\na = [[0.0, 1.0], [-4.0, 0.0]]\n",
    )
    .unwrap();
    let out = ambkit_in(dir.path(), &["lti", "eig", "a.toml", "--json"]);
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["stability"], "marginal");
    assert_eq!(v["stable"], false);
    assert!(v["marginal_tolerance"].as_f64().unwrap() > 0.0);
    let out = ambkit_in(dir.path(), &["lti", "eig", "a.toml"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("marginal: 1 table entry on the imaginary axis"),
        "{text}"
    );
}

/// Item 3: the isotropic compressor's Campbell diagram labels every mode forward
/// or backward at every speed (no "mixed", no flicker along a branch).
#[test]
fn issue_11_isotropic_campbell_is_forward_or_backward_along_each_branch() {
    let v = json(&[
        "rotor",
        "campbell",
        COMPRESSOR,
        "--speeds",
        "0..10000:11",
        "--json",
    ]);
    for m in v["modes"].as_array().unwrap() {
        let whirl: Vec<&str> = m["whirl"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_str().unwrap())
            .collect();
        assert!(
            whirl.iter().all(|w| *w == whirl[0]),
            "mode {}: {whirl:?}",
            m["mode"]
        );
        assert!(whirl[0] == "forward" || whirl[0] == "backward", "{whirl:?}");
    }
}

/// Item 3: rigid-body modes are 0 Hz within the stated tolerance; in the pole
/// table their damping is undefined (JSON null), not 4 %.
#[test]
fn issue_11_rigid_body_modes_are_zero_with_undefined_damping() {
    let v = json(&["rotor", "modes", COMPRESSOR, "--json"]);
    let hz: Vec<f64> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["hz"].as_f64().unwrap())
        .collect();
    assert_eq!(&hz[..2], &[0.0, 0.0], "{hz:?}");
    assert!(hz[2] > 300.0);
    let v = json(&[
        "system",
        "poles-zeros",
        PINNED,
        "--input",
        "A.x",
        "--output",
        "S.x",
        "--json",
    ]);
    let first = &v["poles"][0];
    assert_eq!(first["hz"], 0.0, "{first}");
    assert!(first["damping"].is_null(), "{first}");
    let text = stdout(&[
        "system",
        "poles-zeros",
        PINNED,
        "--input",
        "A.x",
        "--output",
        "S.x",
    ]);
    assert!(text.contains("undefined"), "{text}");
}

/// Item 4: `[system] modes = 1000` on the pinned beam (121 planar modes) reports
/// the modes kept and that the request was capped.
#[test]
fn issue_11_truncation_reports_the_real_mode_count() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join(PINNED)).unwrap();
    let text = text.replace("modes = 6 ", "modes = 1000 ");
    assert!(text.contains("modes = 1000"));
    std::fs::write(dir.path().join("beam.toml"), text).unwrap();
    let out = ambkit_in(dir.path(), &["rotor", "modes", "beam.toml"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("plant truncated to 121 modes per plane (system.modes = 1000 capped"),
        "{text}"
    );
    assert!(!text.contains("truncated to 1000"), "{text}");
}

/// Item 5: the report computes margins only for a model declared a loop
/// (`[model] role = "loop"`); for a plant it says why not.
#[test]
fn issue_11_report_margins_only_for_loops() {
    let dir = tempfile::tempdir().unwrap();
    let out = ambkit(&[
        "report",
        &example_file("lti/second_order.toml"),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    assert!(
        html.contains("Not computed: the model is not declared a loop"),
        "plant"
    );
    assert!(!html.contains("gain margin"), "no margins for a plant");
    let out = ambkit(&[
        "report",
        &example_file("lti/type1_loop.toml"),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    assert!(html.contains("Stability margins (the loop L"), "loop");
    // A bad role is a model error naming the key.
    std::fs::write(
        dir.path().join("bad.toml"),
        "[model]\nrole = \"plant\"\n[transfer_function]\nnumerator = [1.0]\ndenominator = [1.0, 1.0]\n",
    )
    .unwrap();
    let text = fails_in(dir.path(), &["lti", "eig", "bad.toml"], 2);
    assert!(text.contains("model.role"), "{text}");
}

/// Item 6: `lgmss yaw --no-torque` does not claim a 0 N m torque.
#[test]
fn issue_11_no_torque_is_not_computed() {
    let text = stdout(&["lgmss", "yaw", LGMSS, "--no-torque"]);
    assert!(text.contains("not computed (--no-torque)"), "{text}");
    assert!(!text.contains(" 0 N m"), "{text}");
    let v = json(&["lgmss", "yaw", LGMSS, "--no-torque", "--json"]);
    assert!(v["largest_frozen_current_torque_z_N_m"].is_null());
}

/// Item 9: the torque column runs fast enough to be tested on the full sweep,
/// and its largest value is the largest of the column.
#[test]
fn issue_11_yaw_torque_column_on_the_example() {
    let v = json(&["lgmss", "yaw", LGMSS, "--json"]);
    let column: Vec<f64> = v["frozen_current_torque_z_N_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(column.len(), 361);
    let largest = column.iter().map(|t| t.abs()).fold(0.0, f64::max);
    assert!(largest > 0.0);
    assert_eq!(v["largest_frozen_current_torque_z_N_m"], largest);
}

/// Item 7: `lgmss simulate --scenario yaw360` settles after the turn (8 s), within
/// a stated 2 % band of the 0.11 mm excursion, not "after 0.01 s".
#[test]
fn issue_11_yaw360_settling_is_relative_and_stated() {
    let text = stdout(&["lgmss", "simulate", LGMSS, "--scenario", "yaw360"]);
    assert!(
        text.contains("within 2 % of the peak deviation from the final value"),
        "{text}"
    );
    assert!(!text.contains("settled after 0.01 s"), "{text}");
    let v = json(&["lgmss", "simulate", LGMSS, "--scenario", "yaw360", "--json"]);
    let ts = v["settling_time_s"].as_f64().unwrap();
    assert!(ts > 8.0 && ts < 9.0, "{ts}");
    let band = v["settle_band_position_m"].as_f64().unwrap();
    assert!(band > 1e-6 && band < 5e-6, "{band}");
}

/// Item 8: durations, sample intervals and steps implying unbounded runs are bad
/// input (exit 2) naming the option, the implied count and the limit.
#[test]
fn issue_11_simulation_sizes_are_validated() {
    for (args, option, limit) in [
        (&["--duration", "100000"][..], "sample_interval", "1000000"),
        (&["--duration", "1e308"][..], "sample_interval", "1000000"),
        (&["--sample", "1e-9"][..], "sample_interval", "1000000"),
        (
            &["--integrator", "rk4", "--step", "1e-12"][..],
            "step",
            "100000000",
        ),
    ] {
        // The CLI's size policy (memory, steps) refuses first, naming the option and
        // the limit it can be raised to; past it (--no-limits) the domain's own bound
        // on the run still holds.
        let mut all = vec!["lgmss", "simulate", LGMSS, "--scenario", "yaw360"];
        all.extend_from_slice(args);
        let text = flat(&fails(&all, 2));
        assert!(
            text.contains(args[args.len() - 2]) && text.contains("limit"),
            "{args:?}: {text}"
        );
        all.push("--no-limits");
        let text = flat(&fails(&all, 2));
        assert!(
            text.contains(option) && text.contains(limit),
            "{args:?}: {text}"
        );
        assert!(text.contains("implies"), "{text}");
    }
}

/// Item 10: a sample time too slow for the fastest unstable pole, and a
/// gain-table step of 1000 degrees, are bad input (exit 2) with the numbers and
/// the valid range.
#[test]
fn issue_11_slow_sample_time_and_coarse_gain_step_are_bad_input() {
    let text = flat(&fails(
        &[
            "lgmss",
            "simulate",
            LGMSS,
            "--scenario",
            "release",
            "--sample-time",
            "20ms",
            "--delay",
        ],
        2,
    ));
    assert!(
        text.contains("too slow for the fastest unstable open-loop pole 188.68"),
        "{text}"
    );
    let text = flat(&fails(
        &[
            "lgmss",
            "simulate",
            LGMSS,
            "--scenario",
            "release",
            "--gain-step",
            "1000",
        ],
        2,
    ));
    assert!(
        text.contains("gain_step") && text.contains("at most 10 deg"),
        "{text}"
    );
}

/// Item 11: on the bundled search example (`pareto = ["weight", "kva"]`) the
/// best-weight design is the front's first design, 14.4 kVA (it was a 16.8 kVA
/// design of the same weight).
#[test]
fn issue_11_best_design_is_the_dominating_one_of_its_weight() {
    let v = json(&[
        "design",
        "search",
        &example_file("design/search.toml"),
        "--json",
    ]);
    let best = &v["best"];
    let first = &v["pareto"][0];
    assert_eq!(best["index"], first["index"], "{best} vs {first}");
    let kva = best["objectives"]["kva"].as_f64().unwrap();
    assert!((kva - 14.4).abs() < 1e-9, "{kva}");
    assert_eq!(best["objectives"]["weight"], first["objectives"]["weight"]);
}
