//! Design specs (`[requirements]`, `[choices]`, `[catalog]`, `[search]`): the examples
//! of spec 3.6 and 5.2-5.4 load, and every bad input names its line and valid range.
#![allow(clippy::unwrap_used, clippy::panic, reason = "test helpers")]

use std::path::Path;

use ambkit_design::{AmplifierChoice, CoilArrangement, IronRatioChoice, Objective};
use ambkit_model::{Sizing, load_design_spec, parse_design_spec};

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn err(text: &str) -> String {
    let e = parse_design_spec(text, "spec.toml", Path::new(".")).unwrap_err();
    format!("{e:?}")
}

const REQ: &str = r#"[requirements]
peak_force = "6500 N"
rms_force = "3500 N"
slew_rate = "5e6 N/s"
gap = "0.6 mm"
shaft_radius = "5 cm"
max_speed = "8000 rpm"
"#;

#[test]
fn examples_load_with_their_units() {
    let s = load_design_spec(&root().join("examples/design/sec_5_3.toml")).unwrap();
    let Sizing::Full(r) = s.sizing else {
        panic!("5.3 is a chapter-5 spec")
    };
    assert_eq!(r.peak_force, 6500.0);
    assert!((r.gap - 0.6e-3).abs() < 1e-15);
    assert!((r.max_speed - 8000.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
    assert_eq!(s.choices.n_poles, 8);
    assert_eq!(s.choices.arrangement, CoilArrangement::HorseshoePaired);
    assert_eq!(s.choices.iron_ratio, IronRatioChoice::Fixed(0.28));
    assert_eq!(s.choices.saturation, 2.2);
    assert!((s.choices.coil_limits.current_density - 6e6).abs() < 1e-6);
    assert_eq!(s.catalog.amplifiers.len(), 13);
    let s = load_design_spec(&root().join("examples/design/sec_3_6.toml")).unwrap();
    let Sizing::Stator(r) = s.sizing else {
        panic!("3.6 sizes the stator only")
    };
    assert!((r.coil_area - 0.4e-4).abs() < 1e-18);
    assert_eq!(s.choices.journal_radius, Some(0.03));
    assert_eq!(s.choices.saturation, 1.2);
    for name in ["sec_5_2", "sec_5_4"] {
        load_design_spec(&root().join(format!("examples/design/{name}.toml"))).unwrap();
    }
    let s = load_design_spec(&root().join("examples/design/search.toml")).unwrap();
    let plan = s.search.unwrap();
    assert_eq!(plan.space.len().unwrap(), 112_000);
    assert_eq!(plan.space.flux_splittings.len(), 10);
    assert!((plan.space.flux_splittings[9] - 1.0).abs() < 1e-15);
    assert_eq!(
        plan.options.pareto,
        Some([Objective::Weight, Objective::Kva])
    );
    assert_eq!(plan.options.constraints.max_outer_diameter, Some(0.4));
}

#[test]
fn catalogs_inline_and_all_amplifiers() {
    let text = format!(
        "{REQ}[[catalog.amplifier]]\nmodel = \"A\"\nmax_current = \"10 A\"\nmax_voltage = \"100 V\"\ncost = 100\n\
         [[catalog.amplifier]]\nmodel = \"B\"\nmax_current = 20\nmax_voltage = 200\n\
         [search]\namplifiers = [\"all\", \"cheapest\"]\n"
    );
    let s = parse_design_spec(&text, "spec.toml", Path::new(".")).unwrap();
    assert_eq!(s.catalog.amplifiers.len(), 2);
    let amps = s.search.unwrap().space.amplifiers;
    assert_eq!(
        amps,
        vec![
            AmplifierChoice::Named("A".into()),
            AmplifierChoice::Named("B".into()),
            AmplifierChoice::Cheapest
        ]
    );
}

#[test]
fn bad_specs_name_line_field_and_range() {
    for poles in [2, 1000] {
        let e = err(&format!("{REQ}[choices]\npoles = {poles}\n"));
        assert!(
            e.contains("choices.poles") && e.contains("from 3 to 200"),
            "{e}"
        );
    }
    let e = err(&format!(
        "{REQ}[choices]\npoles = 7\ncoils = \"horseshoe\"\n"
    ));
    assert!(e.contains("even number of poles"), "{e}");
    let e = err(&format!("{REQ}[choices]\niron_ratio = 0.0\n"));
    assert!(e.contains("0 < f_i < 1"), "{e}");
    let e = err(&format!("{REQ}[choices]\nflux_spliting = 0.5\n"));
    assert!(e.contains("did you mean `flux_splitting`"), "{e}");
    let e = err(&format!("{REQ}[choices]\nmaterial = \"unobtainium\"\n"));
    assert!(e.contains("not a known material"), "{e}");
    let e = err(&format!("{REQ}[choices]\namplifier = \"999A9\"\n"));
    assert!(
        e.contains("not in the catalog") && e.contains("25A20"),
        "{e}"
    );
    let e = err(&format!("{REQ}[choices]\ncoil_area = \"1 cm^2\"\n"));
    assert!(e.contains("conflicts with the amplifier sequence"), "{e}");
    let e = err("[requirements]\npeak_force = \"500 N\"\ngap = \"0.2 mm\"\n");
    assert!(e.contains("nothing sizes the coils"), "{e}");
    let e =
        err("[requirements]\npeak_force = \"500 N\"\ngap = \"0.2 mm\"\nslew_rate = \"1e6 N/s\"\n");
    assert!(e.contains("rms_force"), "{e}");
    let e = err("[requirements]\npeak_force = \"5 mm\"\ngap = \"0.2 mm\"\n");
    assert!(e.contains("peak_force"), "{e}");
    let e = err(&format!("{REQ}[catalog]\namplifier = []\n"));
    assert!(e.contains("catalog is empty"), "{e}");
    let e = err(&format!(
        "{REQ}[search]\nflux_splitting = {{ from = 0.1, to = 1.5, count = 5 }}\n"
    ));
    assert!(
        e.contains("search.flux_splitting.to") && e.contains("0 < value <= 1"),
        "{e}"
    );
    let e = err(&format!("{REQ}[search]\npareto = [\"weight\"]\n"));
    assert!(e.contains("two different objectives"), "{e}");
    let e = err(&format!("{REQ}[search]\nobjective = \"beauty\"\n"));
    assert!(
        e.contains("not an objective") && e.contains("copper-loss"),
        "{e}"
    );
    let e = err(
        "[requirements]\npeak_force = \"500 N\"\ngap = \"0.2 mm\"\n[choices]\ncoil_area = \"0.4 cm^2\"\n[search]\npoles = [6, 8]\n",
    );
    assert!(e.contains("needs rms_force and slew_rate"), "{e}");
    // Every error carries its line.
    let e = parse_design_spec(
        &format!("{REQ}[choices]\nmax_bias_ratio = 0.7\n"),
        "spec.toml",
        Path::new("."),
    )
    .unwrap_err();
    let text = format!("{:?}", miette::Report::new(e));
    assert!(text.contains("spec.toml:9:18"), "{text}");
}
