//! End-to-end tests of `ambkit rotor ...` and `ambkit system ...` on
//! examples/rotor/pinned_beam.toml and compressor_like.toml, on bad input, and of the
//! rotor sections of `ambkit report`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers fail loudly by design"
)]

use serde_json::Value;

mod common;

use common::*;

const BEAM: &str = "examples/rotor/pinned_beam.toml";
const COMPRESSOR: &str = "examples/rotor/compressor_like.toml";

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

#[test]
fn rotor_modes_json_has_the_contract_keys() {
    let v = json(&["rotor", "modes", BEAM, "--count", "4", "--json"]);
    let nodes = v["nodes_m"].as_array().unwrap();
    assert_eq!(nodes.len(), 61);
    assert!((f(&nodes[60]) - 0.6).abs() < 1e-12);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    for m in modes {
        assert!(m["hz"].is_number());
        assert_eq!(m["shape"].as_array().unwrap().len(), 61);
    }
    // Spec 8.13.1 (1 inch beam, see pinned_beam.rs): the rigid pivot mode, then the
    // first bending mode near 310 Hz (the fixture's finding; 2 % band).
    assert!(f(&modes[0]["hz"]).abs() < 1.0);
    assert!(
        (f(&modes[1]["hz"]) - 310.0).abs() < 0.02 * 310.0,
        "{}",
        modes[1]["hz"]
    );
    // the pin node (10 cm, node 10) does not move
    assert!(f(&modes[1]["shape"][10]).abs() < 1e-12);
}

#[test]
fn rotor_modes_table_and_plot() {
    let (text, svg) = with_plot(&["rotor", "modes", BEAM], "shapes.svg");
    assert!(text.contains("Undamped planar modes"), "{text}");
    assert!(svg.contains("<svg"));
    let quiet = ambkit(&["rotor", "modes", BEAM, "--quiet"]);
    assert!(quiet.status.success() && quiet.stdout.is_empty());
}

#[test]
fn rotor_campbell_labels_forward_and_backward_whirl() {
    let v = json(&[
        "rotor",
        "campbell",
        COMPRESSOR,
        "--speeds",
        "0..15000rpm:7",
        "--count",
        "4",
        "--json",
    ]);
    let speeds = v["speeds_rpm"].as_array().unwrap();
    assert_eq!(speeds.len(), 7);
    assert!((f(&speeds[6]) - 15000.0).abs() < 1e-6);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4);
    let last: Vec<&str> = modes
        .iter()
        .map(|m| m["whirl"].as_array().unwrap()[6].as_str().unwrap())
        .collect();
    assert!(
        last.contains(&"forward") && last.contains(&"backward"),
        "{last:?}"
    );
    for m in modes {
        assert_eq!(m["hz"].as_array().unwrap().len(), 7);
        assert_eq!(m["mac"].as_array().unwrap().len(), 7);
    }
    let (_, svg) = with_plot(
        &[
            "rotor",
            "campbell",
            COMPRESSOR,
            "--speeds",
            "0..15000:4",
            "--count",
            "2",
        ],
        "campbell.svg",
    );
    assert!(svg.contains("forward"));
}

#[test]
fn system_stability_json_contract_and_verdicts() {
    let v = json(&["system", "stability", BEAM, "--json"]);
    assert_eq!(v["stable"], Value::Bool(true));
    for r in v["real"].as_array().unwrap() {
        assert!(r.get("exponent").is_some() && r.get("time_constant_s").is_some());
    }
    let complex = v["complex"].as_array().unwrap();
    assert!(!complex.is_empty());
    for c in complex {
        for key in ["real", "imag", "log_dec", "hz", "cpm"] {
            assert!(c.get(key).is_some(), "missing {key}");
        }
        assert!(f(&c["real"]) < 0.0);
    }
    let hz: Vec<f64> = complex.iter().map(|c| f(&c["hz"])).collect();
    assert!(
        hz.windows(2).all(|w| w[0] <= w[1]),
        "not sorted by frequency: {hz:?}"
    );
    // rotor 2 x 12, controller 2 x (2 + 2 + 2) states
    assert_eq!(v["states"], Value::from(36));
    // Spec Table 8.3 lists 2 real eigenvalues and 8 complex pairs for one plane; the
    // model has both planes, each entry twice (exact counts).
    assert_eq!(v["real"].as_array().unwrap().len(), 4);
    assert_eq!(complex.len(), 16);
    let c = json(&[
        "system",
        "stability",
        COMPRESSOR,
        "--speed",
        "12000",
        "--json",
    ]);
    assert_eq!(c["stable"], Value::Bool(true));
    assert!((f(&c["speed_rpm"]) - 12000.0).abs() < 1e-9);
    let text = ambkit(&["system", "stability", BEAM]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("Complex eigenvalues") && text.contains("stable: every eigenvalue"),
        "{text}"
    );
}

/// Spec 8.14.3: with the sensor at 50 cm, modes 2 and 6 violate interlacing.
#[test]
fn sec_8_14_3_poles_zeros_show_the_violations_of_modes_2_and_6() {
    let v = json(&[
        "system",
        "poles-zeros",
        BEAM,
        "--input",
        "A.x",
        "--output",
        "S.x",
        "--json",
    ]);
    let modes: Vec<u64> = v["interlacing_violations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["mode"].as_u64().unwrap())
        .collect();
    assert_eq!(modes, vec![2, 6]);
    let poles = v["poles"].as_array().unwrap();
    assert!(!poles.is_empty() && !v["zeros"].as_array().unwrap().is_empty());
    for p in poles {
        assert!(p.get("hz").is_some() && p.get("damping").is_some());
    }
    let text = ambkit(&[
        "system",
        "poles-zeros",
        BEAM,
        "--input",
        "A.x",
        "--output",
        "S.x",
    ]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(text.contains("Interlacing violations: mode 2"), "{text}");
}

#[test]
fn system_bode_and_sensitivity() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("bode.svg");
    let v = json(&[
        "system",
        "bode",
        BEAM,
        "--input",
        "A.x.f",
        "--output",
        "S.x.w",
        "--points",
        "50",
        "--plot",
        svg.to_str().unwrap(),
        "--json",
    ]);
    // --points is the base grid: the 50 log-spaced frequencies are all there, exactly
    // (to rounding), plus points near the beam's lightly damped modes (0.5 %).
    let hz: Vec<f64> = v["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    assert!(hz.windows(2).all(|w| w[0] < w[1]));
    let (first, last) = (hz[0], hz[hz.len() - 1]);
    for k in 0..50 {
        let base = first * (last / first).powf(k as f64 / 49.0);
        assert!(
            hz.iter().any(|h| (h - base).abs() <= 1e-9 * base),
            "base frequency {base} Hz missing"
        );
    }
    assert!(hz.len() > 50, "{}", hz.len());
    assert_eq!(v["magnitude_db"].as_array().unwrap().len(), 1);
    assert_eq!(v["magnitude_db"][0].as_array().unwrap().len(), hz.len());
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    let bad = ambkit(&[
        "system", "bode", BEAM, "--input", "nothing", "--output", "S.x.w",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("A.x.f"));
    let s = json(&["system", "sensitivity", COMPRESSOR, "--json"]);
    let axes = s["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 4);
    for a in axes {
        assert!(f(&a["peak"]) >= 1.0);
        assert!(["A", "B", "C", "D"].contains(&a["zone"].as_str().unwrap()));
    }
    let svg = dir.path().join("s.svg");
    let out = ambkit(&[
        "system",
        "sensitivity",
        BEAM,
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("ISO 14839-3"));
}

/// Writes `text` as a model file and runs `ambkit args... FILE`; returns (code, stderr).
fn bad(text: &str, args: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let mut full: Vec<&str> = args.to_vec();
    let p = path.to_str().unwrap().to_string();
    full.push(&p);
    let out = ambkit(&full);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The acceptance items of issue 5: each bad input exits with 2 and a miette error
/// naming the file line and the key.
#[test]
fn bad_inputs_exit_2_with_line_and_key() {
    let beam = std::fs::read_to_string(root().join(BEAM)).unwrap();
    let line_of =
        |text: &str, needle: &str| text.lines().position(|l| l.contains(needle)).unwrap() + 1;
    // a zero-length element
    let t = beam.replace("length = \"60 cm\"", "length = \"0 cm\"");
    let (code, err) = bad(&t, &["rotor", "modes"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("zero") && err.contains("rotor.shaft[0].length"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}", line_of(&t, "length = \"0 cm\""))),
        "{err}"
    );
    // a sensor outside the rotor
    let t = beam.replace("position = \"50 cm\"", "position = \"75 cm\"");
    let (code, err) = bad(&t, &["system", "stability"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("outside the rotor"), "{err}");
    assert!(
        err.contains(&format!("bad.toml:{}", line_of(&t, "\"75 cm\""))),
        "{err}"
    );
    // a disk at no node
    let t = format!(
        "{beam}\n[[rotor.disk]]\nposition = \"10.5 cm\"\nmass = 1.0\npolar_inertia = 0.001\ndiametral_inertia = 0.001\n"
    );
    let (code, err) = bad(&t, &["rotor", "modes"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("no node") && err.contains("rotor.disk[0].position"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}", line_of(&t, "10.5 cm"))),
        "{err}"
    );
    // a controller whose input names nothing
    let t = beam.replace("input = \"S\"", "input = \"probe\"");
    let (code, err) = bad(&t, &["system", "stability"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("names no sensor") && err.contains("controller[0].input"),
        "{err}"
    );
    assert!(
        err.contains(&format!("bad.toml:{}", line_of(&t, "\"probe\""))),
        "{err}"
    );
    // a bad range
    let out = ambkit(&["rotor", "campbell", BEAM, "--speeds", "5000..100rpm"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn report_has_the_rotor_and_stability_sections() {
    let dir = tempfile::tempdir().unwrap();
    let out = ambkit(&["report", "--out", dir.path().to_str().unwrap(), "--quiet"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    for needle in [
        "Rotor: pinned beam",
        "Undamped planar modes",
        "Closed-loop stability",
        "Interlacing violations: mode 2",
        "Sensitivity",
    ] {
        assert!(html.contains(needle), "missing {needle}");
    }
    let own = ambkit(&[
        "report",
        COMPRESSOR,
        "--out",
        dir.path().to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        own.status.success(),
        "{}",
        String::from_utf8_lossy(&own.stderr)
    );
    let html = std::fs::read_to_string(dir.path().join("index.html")).unwrap();
    assert!(html.contains("Rotor: compressor-like"));
}

/// Spec 8.15.1 (figs 8.15/8.16): on the critical speed map with the spring at the
/// actuator, the first two critical speeds at about 9e6 N/m average 331 Hz (3 %: the
/// text reads the value off its figure).
#[test]
fn sec_8_15_1_critical_speed_map_at_the_actuator() {
    let v = json(&[
        "rotor",
        "csmap",
        BEAM,
        "--stiffness",
        "9e6..1e9:3",
        "--count",
        "3",
        "--json",
    ]);
    assert_eq!(v["bearing_positions_m"].as_array().unwrap().len(), 1);
    assert!((f(&v["bearing_positions_m"][0]) - 0.45).abs() < 1e-12);
    let k = v["stiffness_N_per_m"].as_array().unwrap();
    assert_eq!(k.len(), 3);
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 3);
    let mean = 0.5 * (f(&modes[0]["hz"][0]) + f(&modes[1]["hz"][0]));
    assert!((mean - 331.0).abs() < 0.03 * 331.0, "{mean}");
    // frequencies rise with the stiffness
    for m in modes {
        let hz: Vec<f64> = m["hz"].as_array().unwrap().iter().map(f).collect();
        assert!(hz.windows(2).all(|w| w[1] >= w[0]), "{hz:?}");
    }
    let (text, svg) = with_plot(&["rotor", "csmap", BEAM], "csmap.svg");
    assert!(text.contains("Critical speed map"));
    assert!(svg.contains("<svg"));
}

#[test]
fn system_unbalance_of_the_compressor_closed_loop() {
    let v = json(&[
        "system",
        "unbalance",
        COMPRESSOR,
        "--speeds",
        "1000..15000rpm:8",
        "--json",
    ]);
    assert_eq!(v["closed_loop"], Value::Bool(true));
    // ":8" is the base grid: the 8 evenly spaced speeds are all there, plus points
    // near the lightly damped closed-loop modes in the range.
    let speeds: Vec<f64> = v["speeds_rpm"].as_array().unwrap().iter().map(f).collect();
    assert!(speeds.windows(2).all(|w| w[0] < w[1]));
    for k in 0..8 {
        let base = 1000.0 + 2000.0 * k as f64;
        assert!(
            speeds.iter().any(|s| (s - base).abs() <= 1e-9 * base),
            "base speed {base} rpm missing from {speeds:?}"
        );
    }
    assert!(speeds.len() > 8, "{speeds:?}");
    assert!((speeds[0] - 1000.0).abs() < 1e-9 && (speeds[speeds.len() - 1] - 15000.0).abs() < 1e-9);
    let outputs = v["outputs"].as_array().unwrap();
    let labels: Vec<&str> = outputs
        .iter()
        .map(|o| o["label"].as_str().unwrap())
        .collect();
    for l in ["SA.x.w", "SB.y.w", "A.x.force", "B.y.force"] {
        assert!(labels.contains(&l), "{labels:?}");
    }
    for o in outputs {
        let m: Vec<f64> = o["magnitude"].as_array().unwrap().iter().map(f).collect();
        assert_eq!(m.len(), speeds.len());
        assert!(m.iter().all(|x| x.is_finite() && *x > 0.0));
        assert!(
            (f(&o["peak"]) - m.iter().copied().fold(0.0, f64::max)).abs() <= 1e-15 * f(&o["peak"])
        );
    }
    let (text, _) = with_plot(
        &[
            "system",
            "unbalance",
            COMPRESSOR,
            "--speeds",
            "1000..15000:4",
        ],
        "unbalance.svg",
    );
    assert!(text.contains("peak SA.x.w"));
    // the pinned beam defines no unbalance: bad input
    let none = ambkit(&["system", "unbalance", BEAM, "--speeds", "0..1000"]);
    assert_eq!(none.status.code(), Some(2));
}

/// Spec 8.15.1 (fig 8.19): adding a roll-off pole to H_ir H_PID destabilizes the loop
/// when the pole is low; the sweep finds a boundary with the loop stable above it.
#[test]
fn sec_8_15_1_bandwidth_sweep_finds_the_stability_boundary() {
    let v = json(&[
        "system",
        "bandwidth-sweep",
        BEAM,
        "--pole",
        "1 kHz..100 kHz:9",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 9);
    assert_eq!(points[0]["stable"], Value::Bool(false));
    assert_eq!(points[8]["stable"], Value::Bool(true));
    for p in points {
        assert!(p.get("pole_hz").is_some() && p.get("max_real").is_some());
        assert_eq!(p["leading"].as_array().unwrap().len(), 4);
    }
    let boundaries = v["boundaries"].as_array().unwrap();
    let last = boundaries.last().unwrap();
    assert_eq!(last["stable_above"], Value::Bool(true));
    let hz = f(&last["pole_hz"]);
    assert!(hz > 1e3 && hz < 1e5, "{hz}");
    let (text, _) = with_plot(
        &[
            "system",
            "bandwidth-sweep",
            BEAM,
            "--pole",
            "2 kHz..50 kHz:5",
        ],
        "sweep.svg",
    );
    assert!(text.contains("stability boundary"));
}
