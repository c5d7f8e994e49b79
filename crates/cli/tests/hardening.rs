//! Issue 11 (hardening): outputs that destroyed devices, inputs or each other, stdout
//! write errors, unbounded inputs, the size policy, units on every physical option,
//! negative values, and the messages of bad input.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers outside #[test] functions fail loudly by design"
)]

use std::path::Path;
use std::process::Output;

mod common;

use common::*;

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs a command that must be refused as bad input (exit code 2) and returns stderr.
fn refused(args: &[&str]) -> String {
    let out = ambkit(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "ambkit {args:?}: {err}");
    assert!(out.stdout.is_empty(), "ambkit {args:?} printed on stdout");
    err
}

fn lti(name: &str) -> String {
    example_file(&format!("lti/{name}"))
}

fn lgmss() -> String {
    example_file("lgmss/eight_coil.toml")
}

fn path(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

// ---- outputs ----

#[test]
fn plot_onto_the_input_model_is_refused_and_the_model_kept() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.toml");
    std::fs::copy(lti("modes.toml"), &model).unwrap();
    let before = std::fs::read(&model).unwrap();
    let err = refused(&["lti", "eig", &path(&model), "--plot", &path(&model)]);
    assert!(
        err.contains("--plot") && err.contains("input FILE"),
        "{err}"
    );
    // The same file through another spelling of its path.
    let dotted = dir.path().join(".").join("m.toml");
    refused(&["lti", "eig", &path(&model), "--plot", &path(&dotted)]);
    assert_eq!(std::fs::read(&model).unwrap(), before);
}

#[test]
fn csv_and_plot_onto_the_same_file_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let x = path(&dir.path().join("x"));
    let err = refused(&[
        "lgmss",
        "simulate",
        &lgmss(),
        "--scenario",
        "release",
        "--csv",
        &x,
        "--plot",
        &x,
    ]);
    assert!(err.contains("--csv") && err.contains("same file"), "{err}");
    assert!(!dir.path().join("x").exists());
}

#[cfg(unix)]
#[test]
fn plot_into_a_fifo_writes_through_it_and_keeps_the_fifo() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("plot.fifo");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        return; // no mkfifo here
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = ambkit(&[
        "lti",
        "eig",
        &lti("modes.toml"),
        "--plot",
        &path(&fifo),
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let svg = reader.join().unwrap();
    assert!(svg.starts_with("<svg"), "{svg:.60}");
    let kind = std::fs::metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced by a regular file");
}

#[cfg(unix)]
#[test]
fn plot_onto_a_character_device_keeps_the_device() {
    use std::os::unix::fs::FileTypeExt;
    // A private null device (needs root); elsewhere /dev/null itself is written,
    // which only root could have replaced in the first place.
    let dir = tempfile::tempdir().unwrap();
    let private = dir.path().join("null");
    let made = std::process::Command::new("mknod")
        .args([path(&private).as_str(), "c", "1", "3"])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    let device = if made {
        private
    } else {
        Path::new("/dev/null").to_path_buf()
    };
    let out = ambkit(&[
        "lti",
        "eig",
        &lti("modes.toml"),
        "--plot",
        &path(&device),
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        std::fs::metadata(&device)
            .unwrap()
            .file_type()
            .is_char_device()
    );
}

#[cfg(target_os = "linux")]
#[test]
fn a_stdout_write_error_exits_1_naming_stdout() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else { return };
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ambkit"))
        .args(["lti", "bode", &lti("modes.toml"), "--json"])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("<stdout>"), "{}", stderr(&out));
}

#[cfg(unix)]
#[test]
fn a_closed_pipe_stays_a_silent_success() {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ambkit"))
        .args(["lti", "bode", &lti("modes.toml"), "--points", "20000"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // stdout is dropped (closed) here, mid-output.
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(out.stderr.is_empty(), "{}", stderr(&out));
}

// ---- inputs ----

#[cfg(unix)]
#[test]
fn a_model_or_matrix_linked_to_dev_zero_is_refused_quickly() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &model).unwrap();
    let start = std::time::Instant::now();
    let err = refused(&["lti", "eig", &path(&model)]);
    assert!(
        err.contains("256 MiB") && err.contains("zero.toml"),
        "{err}"
    );
    assert!(start.elapsed().as_secs() < 20);
    // A matrix file of a model.
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("A.npy")).unwrap();
    let m = dir.path().join("m.toml");
    std::fs::write(&m, "[state_space]\na = \"A.npy\"\n").unwrap();
    let err = refused(&["lti", "eig", &path(&m)]);
    assert!(err.contains("A.npy") && err.contains("256 MiB"), "{err}");
    // A points file.
    let points = dir.path().join("points.csv");
    std::os::unix::fs::symlink("/dev/zero", &points).unwrap();
    let err = refused(&["field", &lgmss(), "--points", &path(&points)]);
    assert!(err.contains("--points") && err.contains("256 MiB"), "{err}");
}

// ---- the size policy ----

#[test]
fn bode_and_step_point_counts_are_refused_up_front_with_the_estimate() {
    let start = std::time::Instant::now();
    let err = refused(&["lti", "bode", &lti("modes.toml"), "--points", "100000000"]);
    assert!(
        err.contains("--points 100000000") && err.contains("GiB"),
        "{err}"
    );
    assert!(
        err.contains("--max-memory") && err.contains("--no-limits"),
        "{err}"
    );
    for cmd in ["bode", "step"] {
        let err = refused(&["lti", cmd, &lti("modes.toml"), "--points", "1000000000"]);
        assert!(
            err.contains("--points 1000000000") && err.contains("4 GiB limit"),
            "{err}"
        );
    }
    assert!(
        start.elapsed().as_secs() < 30,
        "refusals must not compute anything"
    );
}

#[test]
fn max_memory_is_one_global_flag_with_units() {
    // The default 400 points fit the default cap, not a 1 KiB one; the flag goes
    // before or after the subcommand.
    let err = refused(&["--max-memory", "1 KiB", "lti", "bode", &lti("modes.toml")]);
    // miette wraps the message: compare it with the frame and line breaks removed.
    let err = err
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(err.contains("1 KiB limit"), "{err}");
    let out = ambkit(&[
        "lti",
        "bode",
        &lti("modes.toml"),
        "--max-memory",
        "8GiB",
        "-q",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = ambkit(&["lti", "bode", &lti("modes.toml"), "--no-limits", "-q"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let err = refused(&["lti", "bode", &lti("modes.toml"), "--max-memory", "lots"]);
    assert!(err.contains("--max-memory \"lots\""), "{err}");
}

#[test]
fn simulation_durations_samples_and_steps_are_refused_up_front() {
    let start = std::time::Instant::now();
    let model = lgmss();
    for (args, needle) in [
        (&["--duration", "100000"][..], "--duration \"100000\""),
        (&["--duration", "1e308"][..], "--duration \"1e308\""),
        (&["--sample", "1e-9"][..], "--sample \"1e-9\""),
        (
            &["--integrator", "rk4", "--step", "1e-12"][..],
            "--step \"1e-12\"",
        ),
    ] {
        let mut all = vec!["lgmss", "simulate", &model, "--scenario", "release"];
        all.extend_from_slice(args);
        let err = refused(&all);
        assert!(
            err.contains(needle) && err.contains("limit"),
            "{args:?}: {err}"
        );
    }
    assert!(start.elapsed().as_secs() < 60);
}

#[test]
fn a_design_search_of_a_billion_candidates_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example_file("design/search.toml")).unwrap();
    let big = text.replace("count = 10 }", "count = 100000 }");
    assert_ne!(big, text, "the example's flux_splitting range changed");
    let spec = dir.path().join("search.toml");
    std::fs::write(&spec, big).unwrap();
    let err = refused(&["design", "search", &path(&spec)]);
    // (miette wraps lines: check the words one by one.)
    assert!(
        err.contains("[search]") && err.contains("1.1e9") && err.contains("candidates"),
        "{err}"
    );
    assert!(err.contains("1e7") && err.contains("--no-limits"), "{err}");
}

#[test]
fn campbell_and_unbalance_point_counts_are_refused() {
    let rotor = example_file("rotor/compressor_like.toml");
    let err = refused(&[
        "rotor",
        "campbell",
        &rotor,
        "--speeds",
        "0..20000rpm:100000000",
    ]);
    assert!(
        err.contains("--speeds") && err.contains("Campbell"),
        "{err}"
    );
    let err = refused(&[
        "system",
        "unbalance",
        &rotor,
        "--speeds",
        "0..20000rpm:100000000",
    ]);
    assert!(
        err.contains("--speeds") && err.contains("unbalance"),
        "{err}"
    );
}

// ---- units and negative values ----

#[test]
fn simulation_options_take_units() {
    let model = lgmss();
    let v = json(&[
        "lgmss",
        "simulate",
        &model,
        "--scenario",
        "release",
        "--duration",
        "20 ms",
        "--sample",
        "2 ms",
        "--gain-step",
        "0.05 rad",
        "--json",
    ]);
    assert!(
        close(v["duration_s"].as_f64().unwrap(), 0.02, 1e-12),
        "{}",
        v["duration_s"]
    );
    let t = v["time_s"].as_array().unwrap();
    assert!(close(
        t[1].as_f64().unwrap() - t[0].as_f64().unwrap(),
        2e-3,
        1e-9
    ));
    let v = json(&[
        "lgmss",
        "simulate",
        &model,
        "--scenario",
        "release",
        "--duration",
        "5 ms",
        "--integrator",
        "rk4",
        "--step",
        "10 us",
        "--json",
    ]);
    assert!(close(v["duration_s"].as_f64().unwrap(), 5e-3, 1e-12));
    let err = refused(&[
        "lgmss",
        "simulate",
        &model,
        "--scenario",
        "release",
        "--duration",
        "5 mm",
    ]);
    assert!(err.contains("\"5 mm\"") && err.contains("time"), "{err}");
}

#[test]
fn field_currents_take_units_and_a_nan_is_named() {
    let model = lgmss();
    let points = example_file("lgmss/points.csv");
    let a = json(&[
        "field",
        &model,
        "--points",
        &points,
        "--currents",
        "1,0,0,0,0,0,0,0",
        "--json",
    ]);
    let b = json(&[
        "field",
        &model,
        "--points",
        &points,
        "--currents",
        "1000 mA, 0 A, 0, 0, 0, 0, 0, 0",
        "--json",
    ]);
    assert_eq!(a["b_T"], b["b_T"]);
    let err = refused(&[
        "field",
        &model,
        "--points",
        &points,
        "--currents",
        "1,1,1,1,1,1,1,NaN",
    ]);
    assert!(err.contains("value 8") && err.contains("NaN"), "{err}");
    assert!(!err.contains("has 8 values"), "{err}");
}

#[test]
fn a_bare_range_end_takes_the_other_ends_unit() {
    let model = example_file("actuators/eight_pole.toml");
    let v = json(&[
        "actuator",
        "force-map",
        &model,
        "--x",
        "-0.3..0.3 mm",
        "--y",
        "-0.2 mm..0.2",
        "--points",
        "3",
        "--json",
    ]);
    let x: Vec<f64> = v["x_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let y: Vec<f64> = v["y_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        close(x[0], -3e-4, 1e-12) && close(x[2], 3e-4, 1e-12),
        "{x:?}"
    );
    assert!(
        close(y[0], -2e-4, 1e-12) && close(y[2], 2e-4, 1e-12),
        "{y:?}"
    );
}

#[test]
fn saturation_takes_a_bare_number_in_tesla() {
    let model = example_file("actuators/eight_pole.toml");
    let bare = json(&[
        "actuator",
        "capacity",
        &model,
        "--directions",
        "4",
        "--saturation",
        "1.2",
        "--json",
    ]);
    let unit = json(&[
        "actuator",
        "capacity",
        &model,
        "--directions",
        "4",
        "--saturation",
        "1200 mT",
        "--json",
    ]);
    assert_eq!(bare["saturation_T"], serde_json::json!(1.2));
    assert_eq!(bare["min_capacity_N"], unit["min_capacity_N"]);
}

#[test]
fn negative_values_reach_the_command_without_clap_hints() {
    let err = refused(&[
        "lti",
        "bode",
        &lti("modes.toml"),
        "--from",
        "-1",
        "--to",
        "10",
    ]);
    assert!(
        err.contains("--from \"-1\"") && err.contains("positive"),
        "{err}"
    );
    assert!(!err.contains("-- -1"), "{err}");
    let out = ambkit(&["lgmss", "control", &lgmss(), "--yaw", "-30", "-q"]);
    assert!(out.status.success(), "{}", stderr(&out));
}

// ---- messages and exit codes ----

#[test]
fn bad_sample_times_and_prewarps_exit_2_in_the_typed_unit() {
    let tf = lti("second_order.toml");
    let err = refused(&["lti", "c2d", &tf, "--ts", "1e308"]);
    assert!(err.contains("--ts \"1e308\""), "{err}");
    // The error and its cause are printed once.
    assert_eq!(err.matches("is singular").count(), 1, "{err}");
    let err = refused(&["lti", "c2d", &tf, "--ts", "100 us", "--prewarp", "10 kHz"]);
    assert!(err.contains("5 kHz") && !err.contains("rad/s"), "{err}");
    let err = refused(&[
        "lgmss",
        "simulate",
        &lgmss(),
        "--scenario",
        "release",
        "--sample-time",
        "1 s",
    ]);
    assert!(
        err.contains("--sample-time \"1 s\"") && err.contains("Riccati"),
        "{err}"
    );
}

/// Writes `text` as a model in a temporary directory and runs `args` + the file,
/// requiring exit code 2; returns stderr.
fn bad_model(text: &str, args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("model.toml");
    std::fs::write(&file, text).unwrap();
    let mut all = args.to_vec();
    let p = path(&file);
    all.push(&p);
    refused(&all)
}

fn eight_pole(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(example_file("actuators/eight_pole.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    text.replacen(from, to, 1)
}

#[test]
fn dimensionless_values_print_bare_with_hints_of_their_kind() {
    let err = bad_model(
        &eight_pole("turns = 100", "turns = -1"),
        &["actuator", "analyze"],
    );
    assert!(err.contains("is -1, but it must be positive"), "{err}");
    assert!(!err.contains("-1 1") && !err.contains("e.g. 0.5"), "{err}");
    assert!(err.contains("turns = 100"), "{err}");
    let err = bad_model(
        &eight_pole("poles = 8 ", "poles = 2000 "),
        &["actuator", "analyze"],
    );
    assert!(err.contains("from 2 to 1000"), "{err}");
}

#[test]
fn an_overflowing_bias_is_out_of_range_not_a_dead_network() {
    let err = bad_model(
        &eight_pole("\"0.4 T\"", "\"1e200 T\""),
        &["actuator", "analyze"],
    );
    assert!(err.contains("1e200 T") && err.contains("100 T"), "{err}");
    assert!(!err.contains("drives no flux"), "{err}");
}

#[test]
fn a_missing_actuator_type_is_one_error_with_the_types() {
    let err = bad_model(
        &eight_pole("type = \"heteropolar\"\n", ""),
        &["actuator", "analyze"],
    );
    assert!(
        err.contains("has no `type`") && err.contains("\"heteropolar\""),
        "{err}"
    );
    assert!(
        !err.contains("problems in model file") && !err.contains("unknown key"),
        "{err}"
    );
}

#[test]
fn a_bad_element_or_mode_count_is_one_error() {
    let beam = std::fs::read_to_string(example_file("rotor/pinned_beam.toml")).unwrap();
    let err = bad_model(
        &beam.replacen("elements = 60", "elements = 0", 1),
        &["rotor", "modes"],
    );
    assert!(
        err.contains("elements") && !err.contains("problems in model file"),
        "{err}"
    );
    assert!(!err.contains("length must be"), "{err}");
    let err = bad_model(
        &beam.replacen("modes = 6 ", "modes = 0 ", 1),
        &["rotor", "modes"],
    );
    assert!(
        err.contains("system.modes") && !err.contains("problems in model file"),
        "{err}"
    );
}

#[test]
fn counts_of_one_are_singular_and_round_off_prints_as_zero() {
    let out = ambkit(&["rotor", "modes", &example_file("rotor/pinned_beam.toml")]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("1 constraint;") && text.contains("1 sensor,"),
        "{text}"
    );
    assert!(
        !text.contains("1 constraints") && !text.contains("1 sensors"),
        "{text}"
    );
    let out = ambkit(&["lgmss", "model", &lgmss()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", stderr(&out));
    // The balanced wrench is exact to round-off (1e-16 N next to a 1.16 N weight).
    assert!(text.contains("F = [0, 0, "), "{text}");
    // The free yaw mode's double zero eigenvalue (solver error ~2.8e-7).
    assert!(!text.contains("e-07"), "{text}");
}

#[test]
fn the_readme_field_tour_runs_on_the_bundled_points() {
    let v = json(&[
        "field",
        &lgmss(),
        "--points",
        &example_file("lgmss/points.csv"),
        "--gradients",
        "--json",
    ]);
    assert_eq!(v["points_m"].as_array().unwrap().len(), 5);
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(readme.contains("--points examples/lgmss/points.csv"));
}

#[test]
fn the_help_names_the_references_and_the_limits() {
    let out = ambkit(&["--help"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for needle in [
        "Maslen",
        "Magnetic Bearings",
        "2000",
        "Groom",
        "NASA TM-112868",
        "--max-memory",
        "--no-limits",
        "256 MiB",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
}
