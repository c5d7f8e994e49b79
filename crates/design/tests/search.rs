//! Design search over the free parameters of spec Table 3.3 (issue 4 item 6): the best
//! design and the Pareto front agree with a brute-force sequential evaluation of every
//! candidate with `design()`, and impossible requirements name their binding constraint.
#![allow(clippy::unwrap_used, clippy::panic, reason = "test helpers")]

use std::f64::consts::PI;

use ambkit_design::{
    AmplifierCatalog, AmplifierChoice, CoilArrangement, CoilPacking, DesignChoices, DesignError,
    DesignMetrics, IronRatioChoice, Objective, Rejection, Requirements, SearchConstraints,
    SearchOptions, SearchSpace, StatorMaterial, capacity_factor, design, design_with_capacity,
    search,
};

/// The requirements of spec 5.3 (6500 N peak, 3500 N RMS, 5e6 N/s, 0.6 mm gap, 5 cm
/// shaft radius, 8000 rpm).
fn req() -> Requirements {
    Requirements {
        peak_force: 6500.0,
        rms_force: 3500.0,
        slew_rate: 5.0e6,
        gap: 0.6e-3,
        shaft_radius: 0.05,
        max_speed: 8000.0 * 2.0 * PI / 60.0,
    }
}

fn catalog() -> AmplifierCatalog {
    AmplifierCatalog::advanced_motion_controls()
}

/// 4 x 2 x 6 x 3 x 3 x 2 x 2 x 2 = 3456 candidates, including the 5.3 and 5.4 choices.
fn space() -> SearchSpace {
    let mut iron_ratios = vec![IronRatioChoice::SquareJournal];
    iron_ratios.extend([0.2, 0.3, 0.4, 0.5, 0.6].map(IronRatioChoice::Fixed));
    SearchSpace {
        n_poles: vec![6, 8, 12, 16],
        arrangements: vec![
            CoilArrangement::Independent,
            CoilArrangement::HorseshoePaired,
        ],
        iron_ratios,
        flux_splittings: vec![0.5, 0.75, 1.0],
        max_bias_ratios: vec![0.3, 0.4, 0.5],
        materials: vec![
            StatorMaterial::silicon_iron(),
            StatorMaterial::vanadium_permendur(),
        ],
        coil_packings: vec![CoilPacking::Removable, CoilPacking::FullyPacked],
        amplifiers: vec![
            AmplifierChoice::Cheapest,
            AmplifierChoice::SmallestAtLinearity,
        ],
    }
}

/// Every candidate evaluated one by one with the design sequence and the default
/// constraints (the capacity factor, the slow part, cached per stator).
fn brute_force(space: &SearchSpace, base: &DesignChoices) -> Vec<(usize, DesignMetrics)> {
    let n = space.len().unwrap();
    let mut cache = std::collections::HashMap::new();
    let mut out = Vec::new();
    for i in 0..n {
        let c = space.candidate(base, i);
        let Ok(cap) = cache
            .entry((c.n_poles, c.arrangement))
            .or_insert_with(|| capacity_factor(c.n_poles, c.arrangement))
        else {
            continue;
        };
        let Ok(d) = design_with_capacity(&req(), &c, &catalog(), cap) else {
            continue;
        };
        if d.iron_ratio >= d.leakage_iron_ratio_limit || !d.journal_speed.within_limits {
            continue;
        }
        out.push((i, DesignMetrics::of(&d, &c, 1.72e-8).unwrap()));
    }
    out
}

#[test]
fn table_3_3_search_best_equals_brute_force_for_every_objective() {
    let base = DesignChoices::section_5_3();
    let space = space();
    let all = brute_force(&space, &base);
    assert!(all.len() > 100, "{} feasible", all.len());
    for objective in Objective::ALL {
        let options = SearchOptions {
            objective,
            ..SearchOptions::default()
        };
        let out = search(&req(), &space, &base, &catalog(), &options, &|_| {}).unwrap();
        assert_eq!(out.candidates, space.len().unwrap());
        assert_eq!(out.feasible, all.len());
        let expected = all
            .iter()
            .min_by(|a, b| {
                objective
                    .value(&a.1)
                    .total_cmp(&objective.value(&b.1))
                    .then(a.0.cmp(&b.0))
            })
            .unwrap();
        assert_eq!(out.best.index, expected.0, "{objective:?}");
        assert_eq!(
            objective.value(&out.best.metrics),
            objective.value(&expected.1)
        );
        let rejected: usize = out.rejections.iter().map(|r| r.count).sum();
        assert_eq!(rejected + out.feasible, out.candidates);
    }
}

/// The 5.4 design (12 independent poles, half back iron) is lighter than the 5.3 one
/// (8 poles, horseshoes), as the text's iteration concludes; the search's best weight is
/// no heavier than either.
#[test]
fn sec_5_4_iteration_direction_and_search_beats_both_hand_designs() {
    let base = DesignChoices::section_5_3();
    let d53 = design(&req(), &base, &catalog()).unwrap();
    let mut c54 = base.clone();
    c54.n_poles = 12;
    c54.arrangement = CoilArrangement::Independent;
    c54.flux_splitting = 0.5;
    let d54 = design(&req(), &c54, &catalog()).unwrap();
    assert!(d54.mass.total < d53.mass.total);
    let out = search(
        &req(),
        &space(),
        &base,
        &catalog(),
        &SearchOptions::default(),
        &|_| {},
    )
    .unwrap();
    assert!(out.best.metrics.weight <= d54.mass.total * (1.0 + 1e-12));
}

#[test]
fn pareto_front_is_exactly_the_non_dominated_set() {
    let base = DesignChoices::section_5_3();
    let space = space();
    let pair = [Objective::Weight, Objective::Kva];
    let options = SearchOptions {
        pareto: Some(pair),
        keep_cloud: true,
        ..SearchOptions::default()
    };
    let out = search(&req(), &space, &base, &catalog(), &options, &|_| {}).unwrap();
    let front = out.pareto.unwrap();
    assert_eq!(front.cloud.len(), out.feasible);
    let all = brute_force(&space, &base);
    let val = |m: &DesignMetrics| [pair[0].value(m), pair[1].value(m)];
    let dominated = |p: [f64; 2]| {
        all.iter().any(|(_, m)| {
            let q = val(m);
            q[0] <= p[0] && q[1] <= p[1] && (q[0] < p[0] || q[1] < p[1])
        })
    };
    assert!(!front.designs.is_empty());
    for d in &front.designs {
        assert!(
            !dominated(val(&d.metrics)),
            "front member {} is dominated",
            d.index
        );
    }
    // Every non-dominated value pair appears on the front.
    for (_, m) in &all {
        let p = val(m);
        if !dominated(p) {
            assert!(front.designs.iter().any(|d| val(&d.metrics) == p));
        }
    }
    let firsts: Vec<f64> = front.designs.iter().map(|d| val(&d.metrics)[0]).collect();
    assert!(firsts.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn progress_counts_every_candidate_and_threads_do_not_change_the_result() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let base = DesignChoices::section_5_3();
    let space = space();
    let done = AtomicUsize::new(0);
    let options = SearchOptions {
        pareto: Some([Objective::OuterDiameter, Objective::CopperLoss]),
        ..SearchOptions::default()
    };
    let a = search(&req(), &space, &base, &catalog(), &options, &|n| {
        done.fetch_add(n, Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(done.load(Ordering::Relaxed), space.len().unwrap());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = pool
        .install(|| search(&req(), &space, &base, &catalog(), &options, &|_| {}))
        .unwrap();
    assert_eq!(a, b);
}

#[test]
fn impossible_requirements_name_the_binding_constraint() {
    let base = DesignChoices::section_5_3();
    // A journal speed no stator can meet: 200 000 rpm with a 5 cm shaft.
    let mut fast = req();
    fast.max_speed = 200_000.0 * 2.0 * PI / 60.0;
    let e = search(
        &fast,
        &space(),
        &base,
        &catalog(),
        &SearchOptions::default(),
        &|_| {},
    )
    .unwrap_err();
    match &e {
        DesignError::NoFeasibleDesign { binding, .. } => {
            assert_eq!(*binding, Rejection::JournalSpeed)
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("journal surface speed"), "{e}");
    // An envelope smaller than the journal.
    let options = SearchOptions {
        constraints: SearchConstraints {
            max_outer_diameter: Some(0.05),
            ..SearchConstraints::default()
        },
        ..SearchOptions::default()
    };
    match search(&req(), &space(), &base, &catalog(), &options, &|_| {}).unwrap_err() {
        DesignError::NoFeasibleDesign { binding, .. } => {
            assert_eq!(binding, Rejection::OuterDiameter)
        }
        other => panic!("{other}"),
    }
    // A slew rate no catalog amplifier reaches.
    let mut slew = req();
    slew.slew_rate = 1e12;
    match search(
        &slew,
        &space(),
        &base,
        &catalog(),
        &SearchOptions::default(),
        &|_| {},
    )
    .unwrap_err()
    {
        DesignError::NoFeasibleDesign { binding, .. } => {
            assert_eq!(binding, Rejection::AmplifierSlew)
        }
        other => panic!("{other}"),
    }
}

#[test]
fn bad_search_inputs_are_clear_errors() {
    let base = DesignChoices::section_5_3();
    let empty = AmplifierCatalog {
        amplifiers: Vec::new(),
    };
    assert_eq!(
        search(
            &req(),
            &space(),
            &base,
            &empty,
            &SearchOptions::default(),
            &|_| {}
        ),
        Err(DesignError::EmptyCatalog)
    );
    let mut s = space();
    s.iron_ratios.push(IronRatioChoice::Fixed(1.2));
    let e = search(
        &req(),
        &s,
        &base,
        &catalog(),
        &SearchOptions::default(),
        &|_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("iron_ratio = 1.2"), "{e}");
    assert!(e.to_string().contains("0 < f_i < 1"), "{e}");
    let mut s = space();
    s.amplifiers.clear();
    let e = search(
        &req(),
        &s,
        &base,
        &catalog(),
        &SearchOptions::default(),
        &|_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("`amplifiers`"), "{e}");
    // The single design: an iron ratio outside (0, 1).
    let mut c = base.clone();
    c.iron_ratio = IronRatioChoice::Fixed(0.0);
    let e = design(&req(), &c, &catalog()).unwrap_err();
    assert!(e.to_string().contains("iron_ratio"), "{e}");
}

/// Issue 11, item 11: with a Pareto pair, a tie in the objective goes to the design
/// that dominates in the pair: the best-weight design has the least kVA of every
/// feasible design of its weight, so it is the front's first design (it was a
/// 16.8 kVA design beside a 14.4 kVA one of the same weight), whatever the thread
/// count.
#[test]
fn issue_11_objective_ties_go_to_the_dominating_design() {
    let base = DesignChoices::section_5_3();
    let space = space();
    let options = SearchOptions {
        objective: Objective::Weight,
        pareto: Some([Objective::Weight, Objective::Kva]),
        ..SearchOptions::default()
    };
    let out = search(&req(), &space, &base, &catalog(), &options, &|_| {}).unwrap();
    let all = brute_force(&space, &base);
    let w = out.best.metrics.weight;
    let ties: Vec<&(usize, DesignMetrics)> = all.iter().filter(|(_, m)| m.weight == w).collect();
    println!("{} designs share the best weight {w} kg", ties.len());
    for (i, m) in &ties {
        assert!(
            out.best.metrics.total_kva <= m.total_kva,
            "candidate {i} has the best weight and {} kVA < {}",
            m.total_kva,
            out.best.metrics.total_kva
        );
    }
    let front = out.pareto.unwrap();
    assert_eq!(front.designs[0].index, out.best.index);
    // Ties in both weight and kVA fall to the remaining objectives, then the index.
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| search(&req(), &space, &base, &catalog(), &options, &|_| {}))
        .unwrap();
    assert_eq!(one.best.index, out.best.index);
}
