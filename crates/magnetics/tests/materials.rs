//! Materials (spec 2.2): linear, ideal saturation, smooth B-H curves, Table 2.2 presets.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::needless_range_loop,
    reason = "tests: fail loudly; index matrices by row and column as the text does"
)]

use ambkit_magnetics::material::SATURATION_BLEND;
use ambkit_magnetics::{BhCurve, MU0, MagneticsError, Material, MaterialPreset};
use proptest::prelude::*;

/// A silicon-iron-like first-quadrant curve (H in A/m, B in T).
fn table() -> Vec<(f64, f64)> {
    vec![
        (50.0, 0.3),
        (100.0, 0.7),
        (200.0, 1.1),
        (400.0, 1.3),
        (1000.0, 1.45),
        (5000.0, 1.6),
        (20000.0, 1.75),
    ]
}

fn message(e: MagneticsError) -> String {
    e.to_string()
}

/// Table 2.2: 3% silicon iron B_sat ~ 1.2-1.6 T; vanadium permendur (Hyperco) ~ 2.2-2.4 T.
/// The presets carry these numbers; `saturation()` is the low end (conservative).
#[test]
fn table_2_2_presets() {
    assert_eq!(MaterialPreset::SiliconIron3.saturation_range(), (1.2, 1.6));
    assert_eq!(
        MaterialPreset::VanadiumPermendur.saturation_range(),
        (2.2, 2.4)
    );
    let si = Material::from_preset(MaterialPreset::SiliconIron3, 3000.0).unwrap();
    assert_eq!(si.saturation(), Some(1.2));
    assert_eq!(si.name(), "3% silicon iron");
    let v = Material::from_preset(MaterialPreset::VanadiumPermendur, 5000.0).unwrap();
    assert_eq!(v.saturation(), Some(2.2));
    assert_eq!(
        MaterialPreset::from_name("Hyperco").unwrap(),
        MaterialPreset::VanadiumPermendur
    );
    assert_eq!(
        MaterialPreset::from_name("3% Silicon Iron").unwrap(),
        MaterialPreset::SiliconIron3
    );
    assert!(MaterialPreset::from_name("unobtainium").is_err());
    assert_eq!(Material::linear(1000.0).unwrap().saturation(), None);
}

#[test]
fn linear_material() {
    let m = Material::linear(2000.0).unwrap();
    assert!(m.is_linear());
    assert!((m.h_of_b(1.0) - 1.0 / (MU0 * 2000.0)).abs() < 1e-9);
    assert!(Material::linear(-1.0).is_err());
    assert!(Material::linear(f64::NAN).is_err());
}

/// Ideal saturation: linear below `B_sat (1 - 1%)`, slope `1/mu0` above `B_sat (1 + 1%)`,
/// odd in B, dH/dB continuous (relative 1e-6 by central differences) and positive.
#[test]
fn ideal_saturation_law() {
    let (mu_r, bsat) = (3000.0, 1.2);
    let m = Material::ideal_saturation("si", mu_r, bsat).unwrap();
    assert!(!m.is_linear());
    assert_eq!(m.saturation(), Some(bsat));
    let b = 0.5 * bsat;
    assert!((m.h_of_b(b) - b / (MU0 * mu_r)).abs() <= 1e-12 * b / (MU0 * mu_r));
    assert!((m.h_of_b(-b) + m.h_of_b(b)).abs() < 1e-12);
    assert!((m.dh_db(2.0 * bsat) - 1.0 / MU0).abs() <= 1e-9 / MU0);
    // Above the band, B grows by mu0 per A/m: H(B_sat + 0.1 T) - H(B_sat + 0.05 T) = 0.05/mu0.
    let dh = m.h_of_b(bsat + 0.1) - m.h_of_b(bsat + 0.05);
    assert!((dh - 0.05 / MU0).abs() <= 1e-9 * dh);
    let lo = bsat * (1.0 - 2.0 * SATURATION_BLEND);
    let hi = bsat * (1.0 + 2.0 * SATURATION_BLEND);
    for k in 0..=200 {
        let b = lo + (hi - lo) * k as f64 / 200.0;
        let e = 1e-9;
        let fd = (m.h_of_b(b + e) - m.h_of_b(b - e)) / (2.0 * e);
        assert!(m.dh_db(b) > 0.0);
        assert!(
            (fd - m.dh_db(b)).abs() <= 1e-6 * (1.0 / MU0),
            "b = {b}: fd {fd} vs {}",
            m.dh_db(b)
        );
    }
    assert!(Material::ideal_saturation("x", 0.5, 1.2).is_err());
    assert!(Material::ideal_saturation("x", 3000.0, 0.0).is_err());
}

/// The curve interpolates its table exactly and round-trips B -> H -> B (relative 1e-12).
#[test]
fn curve_interpolates_and_round_trips() {
    let c = BhCurve::new("M270", &table()).unwrap();
    for (h, b) in table() {
        assert!((c.b_of_h(h) - b).abs() <= 1e-12 * b);
        assert!(
            (c.h_of_b(b) - h).abs() <= 1e-9 * h,
            "H({b}) = {} vs {h}",
            c.h_of_b(b)
        );
    }
    for k in 0..=400 {
        let b = -2.0 + 4.0 * k as f64 / 400.0;
        let h = c.h_of_b(b);
        assert!(
            (c.b_of_h(h) - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "b = {b}"
        );
    }
    // Beyond the table: slope mu0.
    let h = c.h_of_b(1.9);
    assert!((h - (20000.0 + 0.15 / MU0)).abs() <= 1e-6 * h);
    assert!((c.db_dh(30000.0) - MU0).abs() <= 1e-15);
}

/// Monotone (Fritsch-Carlson): B(H) never decreases between table points, dH/dB > 0 and
/// continuous at the table end (relative 1e-6).
#[test]
fn curve_is_monotone_with_positive_dh_db() {
    let m = Material::curve("M270", &table()).unwrap();
    let c = match &m {
        Material::Curve(c) => c.clone(),
        _ => unreachable!(),
    };
    let mut last = 0.0;
    for k in 1..=5000 {
        let h = 25000.0 * k as f64 / 5000.0;
        let b = c.b_of_h(h);
        assert!(b > last, "B({h}) = {b} <= {last}");
        assert!(c.db_dh(h) > 0.0);
        last = b;
    }
    for k in 0..=300 {
        let b = 1.8 * k as f64 / 300.0;
        assert!(m.dh_db(b) > 0.0);
    }
    let (below, above) = (c.db_dh(20000.0 - 1e-6), c.db_dh(20000.0 + 1e-6));
    assert!((below - above).abs() <= 1e-6 * above);
}

/// The solver's dH/dB matches central differences of H(B) (relative 1e-5).
#[test]
fn curve_derivative_matches_finite_differences() {
    let m = Material::curve("M270", &table()).unwrap();
    for k in 1..90 {
        let b = 0.02 * k as f64;
        let e = 1e-7;
        let fd = (m.h_of_b(b + e) - m.h_of_b(b - e)) / (2.0 * e);
        assert!(
            (fd - m.dh_db(b)).abs() <= 1e-5 * m.dh_db(b),
            "b = {b}: {fd} vs {}",
            m.dh_db(b)
        );
    }
}

/// Bad tables: each error names the material and the offending row.
#[test]
fn curve_validation_names_material_and_row() {
    let e = message(BhCurve::new("M270", &[(100.0, 1.0)]).unwrap_err());
    assert!(e.contains("M270") && e.contains("at least 2"), "{e}");

    let mut t = table();
    t[3].1 = 1.0; // B drops at row 4
    let e = message(BhCurve::new("M270", &t).unwrap_err());
    assert!(
        e.contains("M270") && e.contains("row 4") && e.contains("monotone"),
        "{e}"
    );

    let mut t = table();
    t[2].0 = 90.0; // H out of order at row 3
    let e = message(BhCurve::new("M270", &t).unwrap_err());
    assert!(e.contains("row 3") && e.contains("sorted"), "{e}");

    let mut t = table();
    t[5].1 = -1.6;
    let e = message(BhCurve::new("M270", &t).unwrap_err());
    assert!(e.contains("row 6") && e.contains("negative"), "{e}");

    let mut t = table();
    t[1].0 = f64::INFINITY;
    let e = message(BhCurve::new("M270", &t).unwrap_err());
    assert!(e.contains("row 2") && e.contains("finite"), "{e}");

    let e = message(BhCurve::new("M270", &[(0.0, 0.5), (10.0, 1.0)]).unwrap_err());
    assert!(e.contains("row 1") && e.contains("origin"), "{e}");

    assert!(BhCurve::new("ok", &[(0.0, 0.0), (100.0, 1.0)]).is_ok());
    assert!(
        BhCurve::new("ok", &table())
            .unwrap()
            .with_saturation(-1.0)
            .is_err()
    );
    let c = BhCurve::new("ok", &table())
        .unwrap()
        .with_saturation(1.5)
        .unwrap();
    assert_eq!(Material::Curve(c).saturation(), Some(1.5));
}

proptest! {
    /// Any strictly increasing table gives a monotone curve whose inverse round-trips.
    #[test]
    fn prop_curve_round_trip(
        steps in proptest::collection::vec((1.0f64..2000.0, 0.01f64..0.5), 2..10),
        probe in 0.0f64..1.0,
    ) {
        let mut pts = Vec::new();
        let (mut h, mut b) = (0.0, 0.0);
        for (dh, db) in steps {
            h += dh;
            b += db;
            pts.push((h, b));
        }
        let c = BhCurve::new("random", &pts).unwrap();
        let bq = probe * 1.2 * b;
        let hq = c.h_of_b(bq);
        prop_assert!((c.b_of_h(hq) - bq).abs() <= 1e-10 * (1.0 + bq));
        prop_assert!(c.dh_db(bq) > 0.0);
        prop_assert!(c.db_dh(probe * 1.2 * h) > 0.0);
    }
}
