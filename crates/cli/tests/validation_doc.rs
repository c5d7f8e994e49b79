//! `docs/validation.md` states numbers that ambkit's commands print; these tests parse
//! them out of the document and run the commands, so the document stays true
//! (issue 12 item 9). Each printed number must equal the command's value to half a
//! unit of its last printed digit.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    reason = "test helpers fail loudly by design"
)]

use serde_json::Value;

mod common;

use common::*;

/// The document with line breaks folded to spaces.
fn document() -> String {
    let text = std::fs::read_to_string(root().join("docs/validation.md")).unwrap();
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The text from `start` up to (not including) `end`.
fn passage<'a>(doc: &'a str, start: &str, end: &str) -> &'a str {
    let a = doc
        .find(start)
        .unwrap_or_else(|| panic!("validation.md lost the passage starting {start:?}"));
    let b = doc[a..]
        .find(end)
        .unwrap_or_else(|| panic!("validation.md lost {end:?} after {start:?}"));
    &doc[a..a + b]
}

/// Reads printed numbers in order: each `next(marker)` finds `marker` after the
/// previous number and parses the number that follows it.
struct Printed<'a> {
    text: &'a str,
    at: usize,
}

impl<'a> Printed<'a> {
    fn new(text: &'a str) -> Self {
        Self { text, at: 0 }
    }

    /// The number after `marker` and half a unit of its last printed digit.
    fn next(&mut self, marker: &str) -> (f64, f64) {
        let rest = &self.text[self.at..];
        let i = rest
            .find(marker)
            .unwrap_or_else(|| panic!("no {marker:?} after {:?}", &rest[..rest.len().min(80)]));
        let start = self.at + i + marker.len();
        let bytes = self.text.as_bytes();
        let mut end = start;
        if end < bytes.len() && (bytes[end] == b'-' || bytes[end] == b'+') {
            end += 1;
        }
        while end < bytes.len() && (bytes[end].is_ascii_digit() || bytes[end] == b'.') {
            end += 1;
        }
        let mantissa = &self.text[start..end];
        let mut exponent = 0i32;
        if end + 1 < bytes.len()
            && bytes[end] == b'e'
            && (bytes[end + 1].is_ascii_digit() || bytes[end + 1] == b'-' || bytes[end + 1] == b'+')
        {
            let mut e = end + 1;
            if bytes[e] == b'-' || bytes[e] == b'+' {
                e += 1;
            }
            while e < bytes.len() && bytes[e].is_ascii_digit() {
                e += 1;
            }
            exponent = self.text[end + 1..e].parse().unwrap();
            end = e;
        }
        let value: f64 = mantissa
            .parse::<f64>()
            .unwrap_or_else(|_| panic!("{marker:?} is not followed by a number"))
            * 10f64.powi(exponent);
        let decimals = mantissa.split('.').nth(1).map_or(0, str::len) as i32;
        self.at = end;
        (value, 0.5 * 10f64.powi(exponent - decimals))
    }

    /// The word right after the last number's `skip` text (e.g. "more" in
    /// "0.086 N (7 %) more").
    fn word_after(&self, skip: &str) -> &'a str {
        let rest = &self.text[self.at..];
        let i = rest.find(skip).unwrap() + skip.len();
        rest[i..].split_whitespace().next().unwrap()
    }
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("a number")
}

/// `|doc - got| <= half a unit of the printed digit` (plus rounding slack).
fn agrees(what: &str, (doc, half): (f64, f64), got: f64) {
    assert!(
        (doc - got).abs() <= half * (1.0 + 1e-9) + 1e-12 * got.abs(),
        "docs/validation.md says {what} = {doc}, the command gives {got}"
    );
}

fn pct(exact: f64, paper: f64) -> f64 {
    100.0 * (exact / paper - 1.0)
}

/// The "Exact LGMSS model" paragraph for examples/lgmss/eight_coil.toml against
/// `ambkit lgmss model examples/lgmss/eight_coil.toml --exact --json`: the paper's
/// I_o imbalance (its sign: issue 12 item 9), both sets of currents, the stiffness
/// entries and their relative differences, the B column differences, the yaw
/// stiffness and the eigenvalues of both models.
#[test]
fn validation_md_exact_lgmss_paragraph_matches_the_command() {
    let doc = document();
    let text = passage(&doc, "For `examples/lgmss/eight_coil.toml`", "Time:");
    let v = json(&[
        "lgmss",
        "model",
        "examples/lgmss/eight_coil.toml",
        "--exact",
        "--json",
    ]);
    let x = &v["exact"]["magnetic_jacobian"];
    let d = &v["difference_from_paper"];
    let p = &d["magnetic_jacobian"];
    let j = |m: &Value, r: usize, c: usize| f(&m[r][c]);
    let mg = f(&v["mass_kg"]) * f(&v["gravity_m_per_s2"]);
    let residual = f(&d["paper_currents_residual"][5]);
    let mut t = Printed::new(text);
    agrees("height h", t.next("h = "), f(&v["height_m"]));
    agrees(
        "the paper's I_o imbalance",
        t.next("I_o lifts "),
        residual.abs(),
    );
    agrees("its percentage", t.next("N ("), 100.0 * residual.abs() / mg);
    let word = t.word_after("%)");
    assert_eq!(
        word,
        if residual > 0.0 { "more" } else { "less" },
        "F_z - m_c g = {residual} N at the paper's I_o"
    );
    agrees("m_c g", t.next("m_c g = "), mg);
    let cur = &v["equilibrium_currents_A"];
    let names = v["coil_names"].as_array().unwrap();
    assert_eq!(names[0], "inner 0 deg");
    assert_eq!(names[1], "inner 90 deg");
    assert_eq!(names[4], "outer 45 deg");
    agrees("exact I_o inner 0/180", t.next("I_o is "), f(&cur[0]));
    assert!(
        close(f(&cur[2]), f(&cur[0]), 1e-9),
        "inner 0 and 180 deg carry the same current"
    );
    agrees("exact I_o inner 90/270", t.next("deg), "), f(&cur[1]));
    agrees("exact I_o outer", t.next("deg), "), f(&cur[4]));
    let pc = &d["equilibrium_currents_A"];
    agrees("paper I_o inner", t.next("paper's "), f(&pc[0]));
    agrees("paper I_o outer", t.next("A and "), f(&pc[4]));
    for (name, r, c) in [
        ("dF_x/dx = ", 3, 3),
        ("dF_y/dy = ", 4, 4),
        ("dF_z/dz = ", 5, 5),
    ] {
        agrees(name, t.next(name), j(x, r, c));
        if name == "dF_y/dy = " {
            agrees("its difference", t.next("("), pct(j(x, r, c), j(p, r, c)));
        } else {
            agrees("the paper's", t.next("(paper "), j(p, r, c));
            agrees("its difference", t.next(", "), pct(j(x, r, c), j(p, r, c)));
        }
    }
    for (name, r, c) in [("dT_x/dtheta_x = ", 0, 0), ("dT_y/dtheta_y = ", 1, 1)] {
        agrees(name, t.next(name), j(x, r, c));
        agrees("its difference", t.next("("), pct(j(x, r, c), j(p, r, c)));
    }
    agrees("dT_y/dx", t.next("dT_y/dx = "), j(x, 1, 3));
    agrees("the paper's dT_y/dx", t.next("(paper "), j(p, 1, 3));
    agrees("larger by", t.next(", "), pct(j(x, 1, 3), j(p, 1, 3)));
    let bc = &d["b_column_relative"];
    agrees(
        "B column, inner 0/180",
        t.next("by up to "),
        100.0 * f(&bc[0]),
    );
    agrees(
        "B column, inner 90/270",
        t.next("axis), "),
        100.0 * f(&bc[1]),
    );
    agrees("B column, outer", t.next("it) and "), 100.0 * f(&bc[4]));
    agrees("yaw stiffness", t.next("exact one is "), j(x, 2, 2));
    // eigenvalues: real ones by size, oscillatory ones by frequency
    let split = |e: &Value| {
        let mut re: Vec<f64> = Vec::new();
        let mut im: Vec<f64> = Vec::new();
        for z in e.as_array().unwrap() {
            let (a, b) = (f(&z["re"]), f(&z["im"]));
            if b.abs() > 1e-3 {
                if b > 0.0 {
                    im.push(b);
                }
            } else if a > 1e-6 {
                re.push(a);
            }
        }
        re.sort_by(|a, b| b.total_cmp(a));
        im.sort_by(|a, b| b.total_cmp(a));
        (re, im)
    };
    let (xr, xi) = split(&v["eigenvalues"]);
    let (pr, pi) = split(&d["eigenvalues"]);
    assert_eq!((xr.len(), xi.len()), (4, 2), "{xr:?} {xi:?}");
    assert_eq!((pr.len(), pi.len()), (3, 2), "{pr:?} {pi:?}");
    agrees("yaw eigenvalue", t.next("eigenvalues +-"), xr[3]);
    agrees("unstable 1", t.next("eigenvalues are "), xr[0]);
    agrees("unstable 2", t.next(", "), xr[1]);
    agrees("unstable 3", t.next("and "), xr[2]);
    agrees("paper unstable 1", t.next("(paper "), pr[0]);
    agrees("paper unstable 2", t.next(", "), pr[1]);
    agrees("paper unstable 3", t.next(", "), pr[2]);
    agrees("oscillatory 1", t.next("pairs +-"), xi[0]);
    agrees("oscillatory 2", t.next("and +-"), xi[1]);
    agrees("paper oscillatory 1", t.next("(paper +-"), pi[1]);
    agrees("paper oscillatory 2", t.next(", +-"), pi[0]);
}

/// The Table 2.3 values of the load-capacity section, against `capacity table`.
#[test]
fn validation_doc_table_2_3_values_are_what_capacity_table_prints() {
    let doc = document();
    let text = passage(&doc, "ambkit's certified values", "## Bearing design");
    let (independent, horseshoe) = text
        .split_once("horseshoe pairs:")
        .expect("the horseshoe cells");
    let independent = independent
        .split_once("independent coils:")
        .expect("the independent cells")
        .1;
    // "n: a/b" cells, n a leg count or ∞.
    let cells = |part: &str| -> Vec<(Option<u64>, f64, f64)> {
        part.split(',')
            .filter_map(|cell| {
                let (legs, values) = cell.split_once(':')?;
                let (a, b) = values.trim().trim_end_matches(['.', ';']).split_once('/')?;
                let legs = legs.trim();
                Some((
                    if legs == "∞" {
                        None
                    } else {
                        Some(legs.parse().ok()?)
                    },
                    a.trim().parse().ok()?,
                    b.trim().parse().ok()?,
                ))
            })
            .collect()
    };
    let v = json(&[
        "capacity",
        "table",
        "--legs",
        "3,4,5,6,7,8,9,10,12,14,16,18,20",
        "--iron-ratio",
        "0.5,0.75",
        "--coils",
        "independent,horseshoe",
        "--json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    let mut checked = 0;
    for (coils, part) in [("independent", independent), ("horseshoe", horseshoe)] {
        for (legs, half, three_quarters) in cells(part) {
            for (ratio, printed) in [(0.5, half), (0.75, three_quarters)] {
                let row = rows
                    .iter()
                    .find(|r| {
                        r["legs"].as_u64() == legs
                            && r["coils"] == coils
                            && r["iron_ratio"].as_f64() == Some(ratio)
                    })
                    .unwrap_or_else(|| panic!("no row {legs:?} {coils} {ratio}"));
                assert_eq!(row["proven"], true, "{row}");
                let fc = row["specific_capacity"].as_f64().unwrap();
                assert!(
                    (fc - printed).abs() <= 0.0005 + 1e-12,
                    "{legs:?} {coils} {ratio}: document {printed}, ambkit {fc}"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(
        checked,
        2 * (14 + 8),
        "every cell of the paragraph is checked"
    );
}
