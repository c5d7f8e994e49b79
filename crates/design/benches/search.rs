//! Design search (issue 4 item 6): 1.6 x 10^5 candidates of the spec 5.3 requirements over
//! poles, arrangement, iron ratio, flux splitting, biasing ratio, material, packing and
//! amplifier.
#![allow(missing_docs, clippy::unwrap_used, reason = "benchmark")]

use ambkit_design::{
    AmplifierCatalog, AmplifierChoice, CoilArrangement, CoilPacking, DesignChoices,
    IronRatioChoice, Objective, Requirements, SearchOptions, SearchSpace, StatorMaterial, search,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn requirements() -> Requirements {
    Requirements {
        peak_force: 6500.0,
        rms_force: 3500.0,
        slew_rate: 5.0e6,
        gap: 0.6e-3,
        shaft_radius: 0.05,
        max_speed: 8000.0 * 2.0 * std::f64::consts::PI / 60.0,
    }
}

/// 5 pole counts x 2 arrangements x 25 iron ratios x 10 splittings x 4 bias ratios x 2
/// materials x 2 packings x (cheapest + 3 of the catalog's models) = 160 000 candidates.
fn space(catalog: &AmplifierCatalog) -> SearchSpace {
    let mut amplifiers = vec![AmplifierChoice::Cheapest];
    amplifiers.extend(
        catalog
            .amplifiers
            .iter()
            .take(3)
            .map(|a| AmplifierChoice::Named(a.model.clone())),
    );
    SearchSpace {
        n_poles: vec![4, 6, 8, 12, 16],
        arrangements: vec![
            CoilArrangement::Independent,
            CoilArrangement::HorseshoePaired,
        ],
        iron_ratios: (1..=25)
            .map(|k| IronRatioChoice::Fixed(0.02 + 0.03 * k as f64))
            .collect(),
        flux_splittings: (1..=10).map(|k| 0.1 * k as f64).collect(),
        max_bias_ratios: vec![0.2, 0.3, 0.4, 0.5],
        materials: vec![
            StatorMaterial::silicon_iron(),
            StatorMaterial::vanadium_permendur(),
        ],
        coil_packings: vec![CoilPacking::Removable, CoilPacking::FullyPacked],
        amplifiers,
    }
}

fn bench(c: &mut Criterion) {
    let catalog = AmplifierCatalog::advanced_motion_controls();
    let req = requirements();
    let base = DesignChoices::section_5_3();
    let space = space(&catalog);
    let options = SearchOptions {
        objective: Objective::Weight,
        pareto: Some([Objective::Weight, Objective::Kva]),
        ..SearchOptions::default()
    };
    let mut g = c.benchmark_group("design_search");
    g.sample_size(10);
    g.bench_function("search_160k_candidates", |b| {
        b.iter(|| search(&req, &space, &base, &catalog, &options, &|_| {}).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
