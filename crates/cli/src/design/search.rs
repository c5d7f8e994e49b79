//! `ambkit design search`: every combination of the spec's `[search]` values through
//! the chapter-5 sequence, the best design for an objective and a Pareto front.

use std::io::IsTerminal;

use ambkit_design::{
    AmplifierChoice, IronRatioChoice, Objective, SearchOutcome, SearchedDesign, search,
};
use ambkit_report::{Cell, Column, NumberFormat, Table};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use super::size::{SizeJson, design_json, design_tables};
use super::{DesignSearchArgs, coil_word, load};
use crate::error::CliError;
use crate::output::{print, print_json, write_file};

fn objective(flag: &str, text: &str) -> Result<Objective, CliError> {
    Objective::parse(text).ok_or_else(|| {
        let names: Vec<&str> = Objective::ALL.iter().map(|o| o.name()).collect();
        CliError::argument(
            format!("{flag} {text:?} is not an objective"),
            format!("use one of {}", names.join(", ")),
        )
    })
}

#[derive(Serialize)]
struct Choice {
    poles: usize,
    coils: &'static str,
    iron_ratio: String,
    flux_splitting: f64,
    max_bias_ratio: f64,
    material: String,
    coil_packing: &'static str,
    amplifier_rule: String,
}

fn choice(d: &SearchedDesign) -> Choice {
    let c = &d.choices;
    Choice {
        poles: c.n_poles,
        coils: coil_word(c.arrangement),
        iron_ratio: match c.iron_ratio {
            IronRatioChoice::Fixed(f) => format!("{f}"),
            IronRatioChoice::SquareJournal => "square".into(),
        },
        flux_splitting: c.flux_splitting,
        max_bias_ratio: c.max_bias_ratio,
        material: d.material.clone(),
        coil_packing: match c.coil_packing {
            ambkit_design::CoilPacking::Removable => "removable",
            ambkit_design::CoilPacking::FullyPacked => "fully-packed",
        },
        amplifier_rule: match &c.amplifier {
            AmplifierChoice::Cheapest => "cheapest".into(),
            AmplifierChoice::SmallestAtLinearity => "smallest-at-linearity".into(),
            AmplifierChoice::Named(m) => m.clone(),
        },
    }
}

#[derive(Serialize)]
struct Entry {
    index: usize,
    choices: Choice,
    objectives: serde_json::Map<String, serde_json::Value>,
    design: SizeJson,
}

fn entry(d: &SearchedDesign) -> Entry {
    let mut objectives = serde_json::Map::new();
    for o in Objective::ALL {
        objectives.insert(o.name().into(), serde_json::json!(o.value(&d.metrics)));
    }
    Entry {
        index: d.index,
        choices: choice(d),
        objectives,
        design: design_json(&d.material, &d.choices, &d.design, d.metrics),
    }
}

#[derive(Serialize)]
struct Rejected {
    constraint: &'static str,
    count: usize,
}

#[derive(Serialize)]
struct SearchJson {
    candidates: usize,
    feasible: usize,
    objective: &'static str,
    rejections: Vec<Rejected>,
    best: Entry,
    pareto_objectives: Option<[&'static str; 2]>,
    pareto: Vec<Entry>,
}

fn to_json(out: &SearchOutcome) -> SearchJson {
    SearchJson {
        candidates: out.candidates,
        feasible: out.feasible,
        objective: out.objective.name(),
        rejections: out
            .rejections
            .iter()
            .map(|r| Rejected {
                constraint: r.constraint.describe(),
                count: r.count,
            })
            .collect(),
        best: entry(&out.best),
        pareto_objectives: out
            .pareto
            .as_ref()
            .map(|p| [p.objectives[0].name(), p.objectives[1].name()]),
        pareto: out
            .pareto
            .as_ref()
            .map_or_else(Vec::new, |p| p.designs.iter().map(entry).collect()),
    }
}

/// A progress bar on stderr when it is a terminal and output is for people.
fn progress_bar(total: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} design search [{bar:30}] {pos}/{len} candidates ({eta} left)",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// The Pareto scatter (SVG): every feasible candidate (the renderer thins the
/// dominated cloud so the file stays small) and the front highlighted.
pub fn pareto_plot(title: &str, p: &ambkit_design::ParetoFront) -> Result<String, CliError> {
    let [a, b] = p.objectives;
    let mut points: Vec<(f64, f64)> = p.cloud.iter().map(|v| (v[0], v[1])).collect();
    let first = points.len();
    points.extend(
        p.designs
            .iter()
            .map(|d| (a.value(&d.metrics), b.value(&d.metrics))),
    );
    let front: Vec<usize> = (first..points.len()).collect();
    Ok(ambkit_report::design::pareto_svg(
        title,
        &format!("{} [{}]", a.name(), a.unit()),
        &format!("{} [{}]", b.name(), b.unit()),
        &points,
        &front,
    )?)
}

/// The Pareto front as a table (none without a Pareto pair).
pub fn front_table(out: &SearchOutcome) -> Result<Option<Table>, CliError> {
    let Some(p) = &out.pareto else {
        return Ok(None);
    };
    let [a, b] = p.objectives;
    let mut t = Table::new(vec![
        Column::new("poles"),
        Column::new("coils"),
        Column::new("f_i"),
        Column::new("gamma"),
        Column::new("max I_b/I_sat"),
        Column::new("material"),
        Column::new("packing"),
        Column::new("amplifier"),
        Column::new(format!("{} [{}]", a.name(), a.unit())),
        Column::new(format!("{} [{}]", b.name(), b.unit())),
    ])
    .title(format!(
        "Pareto front: {} designs not beaten in both {} and {}",
        p.designs.len(),
        a.name(),
        b.name()
    ))
    .number_format(NumberFormat::significant(4));
    for d in &p.designs {
        let c = choice(d);
        t.push_row(vec![
            Cell::from(c.poles as f64),
            Cell::from(c.coils),
            Cell::from(format!("{:.4}", d.design.iron_ratio)),
            Cell::from(c.flux_splitting),
            Cell::from(c.max_bias_ratio),
            Cell::from(c.material),
            Cell::from(c.coil_packing),
            Cell::from(d.design.amplifier.amplifier.model.clone()),
            Cell::from(a.value(&d.metrics)),
            Cell::from(b.value(&d.metrics)),
        ])?;
    }
    Ok(Some(t))
}

/// Runs the subcommand.
pub fn run(args: &DesignSearchArgs) -> Result<(), CliError> {
    let spec = load(&args.file)?;
    let ambkit_model::Sizing::Full(req) = spec.sizing else {
        return Err(CliError::argument(
            format!(
                "{}: a design search needs rms_force and slew_rate",
                spec.file
            ),
            "add them to [requirements]; the chapter-3 sizing (coil_area) is for `design size`",
        ));
    };
    let Some(mut plan) = spec.search.clone() else {
        return Err(CliError::argument(
            format!("{} has no [search] table", spec.file),
            "add a [search] table listing the values to try, e.g. poles = [8, 12], coils = [\"independent\", \"horseshoe\"] (see examples/design/search.toml)",
        ));
    };
    if let Some(o) = &args.objective {
        plan.options.objective = objective("--objective", o)?;
    }
    if let Some(p) = &args.pareto {
        let parts: Vec<&str> = p.split(',').map(str::trim).collect();
        let [x, y] = parts.as_slice() else {
            return Err(CliError::argument(
                format!("--pareto {p:?} needs two objectives"),
                "write e.g. --pareto weight,kva",
            ));
        };
        let pair = [objective("--pareto", x)?, objective("--pareto", y)?];
        if pair[0] == pair[1] {
            return Err(CliError::argument(
                format!("--pareto {p:?} names the same objective twice"),
                "give two different objectives, e.g. --pareto weight,kva",
            ));
        }
        plan.options.pareto = Some(pair);
    }
    if args.plot.is_some() && plan.options.pareto.is_none() {
        return Err(CliError::argument(
            "--plot draws the Pareto front, but no Pareto pair is given",
            "add --pareto weight,kva (or search.pareto in the spec)",
        ));
    }
    plan.options.keep_cloud = args.plot.is_some();
    let total = plan.space.len().map_err(|_| {
        CliError::argument(
            format!(
                "{}: the [search] table gives more than 2^64 candidates",
                spec.file
            ),
            "list fewer values (or smaller `count`s) in [search]",
        )
    })?;
    crate::limits::design_search(&spec.file, total, plan.options.keep_cloud).check()?;
    let bar = progress_bar(total, args.common.quiet || args.common.json);
    let outcome = search(
        &req,
        &plan.space,
        &spec.choices,
        &spec.catalog,
        &plan.options,
        &|n| bar.inc(n as u64),
    );
    bar.finish_and_clear();
    let outcome = outcome?;
    if let (Some(path), Some(p)) = (&args.plot, &outcome.pareto) {
        let title = format!(
            "{}: {} feasible designs",
            spec.display_name(),
            outcome.feasible
        );
        write_file(path, pareto_plot(&title, p)?.as_bytes())?;
    }
    if args.common.json {
        return print_json(&to_json(&outcome));
    }
    if args.common.quiet {
        return Ok(());
    }
    let mut text = format!(
        "Design search {}: {} candidates, {} feasible\n\n",
        spec.display_name(),
        outcome.candidates,
        outcome.feasible
    );
    let mut rej = Table::new(vec![Column::new("rejected by"), Column::new("candidates")])
        .title("Rejections (first constraint each candidate failed)");
    for r in &outcome.rejections {
        rej.push_row(vec![
            Cell::from(r.constraint.describe()),
            Cell::from(r.count.to_string()),
        ])?;
    }
    if !outcome.rejections.is_empty() {
        text.push_str(&rej.to_text());
        text.push('\n');
    }
    let best = &outcome.best;
    let c = choice(best);
    text.push_str(&format!(
        "Best {} = {:.5} {}: {} poles, {} coils, f_i {}, gamma {}, max I_b/I_sat {}, {}, {} coils, amplifier rule {}\n\n",
        outcome.objective.name(),
        outcome.objective.value(&best.metrics),
        outcome.objective.unit(),
        c.poles,
        c.coils,
        c.iron_ratio,
        c.flux_splitting,
        c.max_bias_ratio,
        c.material,
        c.coil_packing,
        c.amplifier_rule
    ));
    for t in design_tables(&best.material, &best.choices, &best.design, &best.metrics)? {
        text.push_str(&t.to_text());
        text.push('\n');
    }
    if let Some(t) = front_table(&outcome)? {
        text.push_str(&t.to_text());
    }
    if let Some(path) = &args.plot {
        text.push_str(&format!("Pareto plot written to {}\n", path.display()));
    }
    print(&text)
}
