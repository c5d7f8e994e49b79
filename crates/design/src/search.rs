//! Design search over the free parameters of spec Table 3.3 (and the amplifier of 5.1.5).
//!
//! The text stops at "these parameters are chosen iteratively to minimize some
//! performance measure". [`search`] does that iteration exhaustively: every point of the
//! Cartesian product of a [`SearchSpace`] (number of poles, coil arrangement, iron ratio,
//! flux splitting, largest biasing ratio, stator material, coil packing, amplifier) is
//! run through the chapter-5 sequence ([`crate::design`]), checked against the
//! requirements' limits ([`SearchConstraints`]: journal surface speed and DN, the
//! leakage rule on the iron ratio, optional envelope limits), and scored by the chosen
//! [`Objective`]. The result is the best design and, optionally, the Pareto front of two
//! objectives. When nothing is feasible the error names the binding constraint and how
//! many candidates each constraint rejected.
//!
//! Candidates are independent, so the sweep runs in parallel with rayon over chunks of
//! the index space; the capacity factor `α(n)` is computed once per pole count and
//! arrangement. Ties are broken by the candidate index, so results do not depend on the
//! thread count.

use std::collections::HashMap;

use ambkit_magnetics::MaterialPreset;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::amplifier::{AmplifierCatalog, AmplifierChoice};
use crate::capacity::{CapacityFactor, CoilArrangement, capacity_factor};
use crate::error::{DesignError, Result, check_positive};
use crate::sequence::{Design, DesignChoices, IronRatioChoice, Requirements, design_with_capacity};
use crate::stator::CoilPacking;

/// Electrical resistivity of copper at 20 °C, Ω·m.
pub const COPPER_RESISTIVITY_20C: f64 = 1.72e-8;

/// A stator (and journal) lamination material: its saturation density and density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StatorMaterial {
    /// Name, for tables.
    pub name: String,
    /// Saturation density `B_sat`, T.
    pub saturation: f64,
    /// Density, kg/m³ (used for the stator iron and the journal).
    pub density: f64,
}

impl StatorMaterial {
    /// A preset of spec Table 2.2 at the low end of its `B_sat` range, with its density
    /// (3% silicon iron 7650 kg/m³, vanadium permendur 8120 kg/m³).
    pub fn from_preset(preset: MaterialPreset) -> Self {
        let (name, density) = match preset {
            MaterialPreset::SiliconIron3 => ("3% silicon iron", 7650.0),
            MaterialPreset::VanadiumPermendur => ("vanadium permendur", 8120.0),
        };
        Self {
            name: name.into(),
            saturation: preset.saturation(),
            density,
        }
    }

    /// 3% silicon iron: `B_sat` 1.2 T (low end of spec Table 2.2), 7650 kg/m³.
    pub fn silicon_iron() -> Self {
        Self::from_preset(MaterialPreset::SiliconIron3)
    }

    /// Vanadium permendur (Hyperco): `B_sat` 2.2 T (low end of Table 2.2), 8120 kg/m³.
    pub fn vanadium_permendur() -> Self {
        Self::from_preset(MaterialPreset::VanadiumPermendur)
    }

    fn validate(&self) -> Result<()> {
        check_positive("material saturation", self.saturation)?;
        check_positive("material density", self.density)
    }
}

/// A quantity to minimize.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Total bearing weight (stator iron, coils, journal), kg.
    Weight,
    /// Stator outer diameter `2 r_s`, m.
    OuterDiameter,
    /// Axial length with the coil end turns, m.
    AxialLength,
    /// Installed amplifier kVA: number of amplifiers times the chosen model's kVA.
    Kva,
    /// Amplifier cost: number of amplifiers times the chosen model's cost.
    Cost,
    /// Copper loss of all coils at the RMS currents, W.
    CopperLoss,
}

impl Objective {
    /// Every objective, in display order.
    pub const ALL: [Objective; 6] = [
        Objective::Weight,
        Objective::OuterDiameter,
        Objective::AxialLength,
        Objective::Kva,
        Objective::Cost,
        Objective::CopperLoss,
    ];

    /// The name used on the command line and in model files.
    pub fn name(self) -> &'static str {
        match self {
            Objective::Weight => "weight",
            Objective::OuterDiameter => "outer-diameter",
            Objective::AxialLength => "axial-length",
            Objective::Kva => "kva",
            Objective::Cost => "cost",
            Objective::CopperLoss => "copper-loss",
        }
    }

    /// The SI unit of the objective's value.
    pub fn unit(self) -> &'static str {
        match self {
            Objective::Weight => "kg",
            Objective::OuterDiameter | Objective::AxialLength => "m",
            Objective::Kva => "kVA",
            Objective::Cost => "$",
            Objective::CopperLoss => "W",
        }
    }

    /// Parses a name of [`Objective::name`] (also `diameter`, `length`, `loss`).
    pub fn parse(text: &str) -> Option<Objective> {
        let t = text.trim().to_ascii_lowercase().replace('_', "-");
        match t.as_str() {
            "weight" | "mass" => Some(Objective::Weight),
            "outer-diameter" | "diameter" => Some(Objective::OuterDiameter),
            "axial-length" | "length" => Some(Objective::AxialLength),
            "kva" => Some(Objective::Kva),
            "cost" => Some(Objective::Cost),
            "copper-loss" | "loss" => Some(Objective::CopperLoss),
            _ => None,
        }
    }

    /// The objective's value for `metrics`.
    pub fn value(self, metrics: &DesignMetrics) -> f64 {
        match self {
            Objective::Weight => metrics.weight,
            Objective::OuterDiameter => metrics.outer_diameter,
            Objective::AxialLength => metrics.axial_length,
            Objective::Kva => metrics.total_kva,
            Objective::Cost => metrics.total_cost,
            Objective::CopperLoss => metrics.copper_loss,
        }
    }
}

/// The figures a design is compared by.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DesignMetrics {
    /// Total weight, kg.
    pub weight: f64,
    /// Outer diameter `2 r_s`, m.
    pub outer_diameter: f64,
    /// Axial length with end turns, m.
    pub axial_length: f64,
    /// Number of amplifiers: one per pole for independent coils, one per horseshoe pair.
    pub amplifiers: usize,
    /// Installed kVA, `amplifiers ×` the model's kVA.
    pub total_kva: f64,
    /// Amplifier cost, `amplifiers ×` the model's cost.
    pub total_cost: f64,
    /// Copper loss `ρ_e J² V_cu` of all coils, W, with `J = N I_RMS / (k_cu A_c)` and
    /// `V_cu` the copper volume of the weight model.
    pub copper_loss: f64,
}

impl DesignMetrics {
    /// The metrics of `design` made with `choices`; `resistivity` is the copper's, Ω·m.
    pub fn of(design: &Design, choices: &DesignChoices, resistivity: f64) -> Result<Self> {
        check_positive("copper resistivity", resistivity)?;
        let amplifiers = match choices.arrangement {
            CoilArrangement::Independent => choices.n_poles,
            CoilArrangement::HorseshoePaired => choices.n_poles / 2,
        };
        let n = amplifiers as f64;
        let k_cu = choices.coil_limits.copper_factor;
        let density = design.rms_ampere_turns / (k_cu * design.coil_area);
        let copper_volume = design.mass.coils / choices.densities.copper;
        Ok(Self {
            weight: design.mass.total,
            outer_diameter: 2.0 * design.outer_radius,
            axial_length: design.mass.axial_length,
            amplifiers,
            total_kva: n * design.amplifier.amplifier.kva(),
            total_cost: n * design.amplifier.amplifier.cost,
            copper_loss: resistivity * density * density * copper_volume,
        })
    }
}

/// The values each free parameter may take. Every list must be non-empty.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSpace {
    /// Numbers of poles `n_p`.
    pub n_poles: Vec<usize>,
    /// Coil arrangements.
    pub arrangements: Vec<CoilArrangement>,
    /// Iron-ratio rules (fixed values and/or the square journal).
    pub iron_ratios: Vec<IronRatioChoice>,
    /// Flux splittings `γ` in (0, 1].
    pub flux_splittings: Vec<f64>,
    /// Largest allowed biasing ratios `I_b/I_sat` in (0, 0.5].
    pub max_bias_ratios: Vec<f64>,
    /// Stator and journal materials.
    pub materials: Vec<StatorMaterial>,
    /// Coil packings.
    pub coil_packings: Vec<CoilPacking>,
    /// Amplifier rules (e.g. `Cheapest`, or every catalog model by name).
    pub amplifiers: Vec<AmplifierChoice>,
}

impl SearchSpace {
    /// Sizes of the dimensions, in decoding order.
    fn radices(&self) -> [usize; 8] {
        [
            self.n_poles.len(),
            self.arrangements.len(),
            self.iron_ratios.len(),
            self.flux_splittings.len(),
            self.max_bias_ratios.len(),
            self.materials.len(),
            self.coil_packings.len(),
            self.amplifiers.len(),
        ]
    }

    /// Number of candidates (the product of the list lengths).
    pub fn len(&self) -> Result<usize> {
        self.radices().iter().try_fold(1usize, |acc, &r| {
            acc.checked_mul(r).ok_or(DesignError::InvalidParameter {
                field: "search space",
                value: f64::INFINITY,
                valid: "fewer than 2^64 candidates",
            })
        })
    }

    /// True when some list is empty (no candidates).
    pub fn is_empty(&self) -> bool {
        self.radices().contains(&0)
    }

    /// Checks every list is non-empty and every material valid.
    pub fn validate(&self) -> Result<()> {
        const NAMES: [&str; 8] = [
            "n_poles",
            "arrangements",
            "iron_ratios",
            "flux_splittings",
            "max_bias_ratios",
            "materials",
            "coil_packings",
            "amplifiers",
        ];
        for (name, r) in NAMES.iter().zip(self.radices()) {
            if r == 0 {
                return Err(DesignError::Infeasible {
                    what: format!("the search space has no values for `{name}`: give at least one"),
                });
            }
        }
        for &n in &self.n_poles {
            if n < 3 {
                return Err(DesignError::InvalidParameter {
                    field: "n_poles",
                    value: n as f64,
                    valid: "at least 3 poles",
                });
            }
        }
        for r in &self.iron_ratios {
            if let IronRatioChoice::Fixed(f) = *r {
                crate::error::check_open("iron_ratio", f, 0.0, 1.0, "0 < f_i < 1")?;
            }
        }
        for &g in &self.flux_splittings {
            crate::error::check_open("flux_splitting", g, 0.0, 1.0 + 1e-12, "0 < gamma <= 1")?;
        }
        for &b in &self.max_bias_ratios {
            crate::error::check_open(
                "max_bias_ratio",
                b,
                0.0,
                0.5 + 1e-12,
                "0 < I_b/I_sat <= 0.5",
            )?;
        }
        self.materials.iter().try_for_each(StatorMaterial::validate)
    }

    /// The choices of candidate `index` (mixed-radix decoding), other fields from `base`.
    pub fn candidate(&self, base: &DesignChoices, index: usize) -> DesignChoices {
        let mut c = base.clone();
        let mut k = index;
        let mut digit = |r: usize| {
            let d = k % r;
            k /= r;
            d
        };
        let r = self.radices();
        c.n_poles = self.n_poles[digit(r[0])];
        c.arrangement = self.arrangements[digit(r[1])];
        c.iron_ratio = self.iron_ratios[digit(r[2])];
        c.flux_splitting = self.flux_splittings[digit(r[3])];
        c.max_bias_ratio = self.max_bias_ratios[digit(r[4])];
        let m = &self.materials[digit(r[5])];
        c.saturation = m.saturation;
        c.densities.stator_iron = m.density;
        c.densities.journal = m.density;
        c.coil_packing = self.coil_packings[digit(r[6])];
        c.amplifier = self.amplifiers[digit(r[7])].clone();
        c
    }

    /// The material of candidate `index`.
    pub fn material(&self, index: usize) -> &StatorMaterial {
        let r = self.radices();
        let below: usize = r[..5].iter().product();
        &self.materials[(index / below) % r[5]]
    }
}

/// Limits a design must meet besides those the sequence itself enforces.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SearchConstraints {
    /// Reject journals beyond the surface-speed or DN limit of the choices.
    pub journal_speed: bool,
    /// Reject iron ratios above the leakage rule `2π(r_j + g)(1 − f_i) > 3g` (Table 3.3).
    pub leakage: bool,
    /// Largest stator outer diameter, m.
    pub max_outer_diameter: Option<f64>,
    /// Largest axial length with end turns, m.
    pub max_axial_length: Option<f64>,
    /// Largest total weight, kg.
    pub max_weight: Option<f64>,
    /// Largest installed amplifier kVA.
    pub max_kva: Option<f64>,
}

impl Default for SearchConstraints {
    fn default() -> Self {
        Self {
            journal_speed: true,
            leakage: true,
            max_outer_diameter: None,
            max_axial_length: None,
            max_weight: None,
            max_kva: None,
        }
    }
}

/// Why a candidate was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rejection {
    /// The combination of choices is not a valid stator (e.g. horseshoe pairs on an odd
    /// number of poles, an iron ratio outside (0, 1)).
    InvalidChoice,
    /// The largest allowed biasing ratio is below what the linearity requirement
    /// `f_lin/f_max = (2 I_b/I_sat)²` needs.
    Linearity,
    /// No amplifier meets the slew-rate requirement within the biasing-ratio limit.
    AmplifierSlew,
    /// The coils do not fit: the coil space or the radii cannot be constructed.
    CoilSpace,
    /// The journal exceeds the surface-speed or DN limit.
    JournalSpeed,
    /// The iron ratio violates the leakage rule.
    Leakage,
    /// Outer diameter above the limit.
    OuterDiameter,
    /// Axial length above the limit.
    AxialLength,
    /// Weight above the limit.
    Weight,
    /// Installed kVA above the limit.
    Kva,
}

impl Rejection {
    /// A description of the constraint, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Rejection::InvalidChoice => "invalid combination of choices",
            Rejection::Linearity => {
                "linearity: the biasing-ratio limit is below sqrt(f_lin/f_max)/2"
            }
            Rejection::AmplifierSlew => {
                "amplifier kVA for the slew rate (biasing ratio limit I_b/I_sat)"
            }
            Rejection::CoilSpace => "coil space (the coils do not fit around the poles)",
            Rejection::JournalSpeed => "journal surface speed / DN limit",
            Rejection::Leakage => "leakage rule on the iron ratio, 2 pi (r_j + g)(1 - f_i) > 3 g",
            Rejection::OuterDiameter => "maximum outer diameter",
            Rejection::AxialLength => "maximum axial length",
            Rejection::Weight => "maximum weight",
            Rejection::Kva => "maximum installed kVA",
        }
    }

    fn of_error(e: &DesignError) -> Self {
        match e {
            DesignError::NoFeasibleAmplifier { .. } | DesignError::AmplifierTooSmall { .. } => {
                Rejection::AmplifierSlew
            }
            DesignError::Infeasible { .. } => Rejection::CoilSpace,
            DesignError::InvalidParameter {
                field: "linear_bias_ratio",
                ..
            } => Rejection::Linearity,
            _ => Rejection::InvalidChoice,
        }
    }
}

/// How many candidates one constraint rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct RejectionCount {
    /// The constraint.
    pub constraint: Rejection,
    /// Number of candidates it rejected first.
    pub count: usize,
}

/// Options of a search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchOptions {
    /// The objective the best design minimizes.
    pub objective: Objective,
    /// Two objectives for a Pareto front (both minimized), if wanted.
    pub pareto: Option<[Objective; 2]>,
    /// Limits besides the sequence's own.
    pub constraints: SearchConstraints,
    /// Copper resistivity for the copper loss, Ω·m.
    pub copper_resistivity: f64,
    /// Keep every feasible point's pair of Pareto objectives (for scatter plots).
    pub keep_cloud: bool,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            objective: Objective::Weight,
            pareto: None,
            constraints: SearchConstraints::default(),
            copper_resistivity: COPPER_RESISTIVITY_20C,
            keep_cloud: false,
        }
    }
}

/// One evaluated design of the search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchedDesign {
    /// Candidate index in the search space.
    pub index: usize,
    /// The material name.
    pub material: String,
    /// The choices.
    pub choices: DesignChoices,
    /// The completed design.
    pub design: Design,
    /// Its figures.
    pub metrics: DesignMetrics,
}

/// The Pareto front of two objectives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoFront {
    /// The two objectives.
    pub objectives: [Objective; 2],
    /// Non-dominated designs, ascending in the first objective.
    pub designs: Vec<SearchedDesign>,
    /// Every feasible point's two objective values (when asked for).
    pub cloud: Vec<[f64; 2]>,
}

/// The outcome of a search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchOutcome {
    /// Number of candidates evaluated.
    pub candidates: usize,
    /// Number meeting every constraint.
    pub feasible: usize,
    /// Rejections per constraint, most frequent first.
    pub rejections: Vec<RejectionCount>,
    /// The objective minimized.
    pub objective: Objective,
    /// The best design. With a Pareto pair ([`SearchOptions::pareto`]), ties in
    /// the objective go to the design that is better in the pair's other
    /// objective, then in the remaining objectives in [`Objective::ALL`] order,
    /// then to the lowest index: a lexicographic minimum, so the best design is
    /// never dominated (in the pair) by another of the same objective value, and
    /// it is the front's first design. Without a pair, ties go to the lowest
    /// index. Either way the result does not depend on the thread count.
    pub best: SearchedDesign,
    /// The Pareto front, when asked for.
    pub pareto: Option<ParetoFront>,
}

/// Per-thread accumulator of the sweep.
#[derive(Default)]
struct Tally {
    rejections: HashMap<Rejection, usize>,
    feasible: usize,
    best: Option<(TieKey, usize)>,
    points: Vec<(usize, [f64; 2])>,
}

/// The values compared (lexicographically, with the candidate index last) to
/// pick the best design: the searched objective, then with a Pareto pair the
/// pair's other objective and the rest in [`Objective::ALL`] order; unused
/// slots are 0 (see [`SearchOutcome::best`]).
type TieKey = [f64; 6];

/// The objectives of a [`TieKey`] for `options`: the searched one alone
/// without a Pareto pair, else all six in tie-breaking order.
fn tie_order(options: &SearchOptions) -> Vec<Objective> {
    let mut order = vec![options.objective];
    if let Some(pair) = options.pareto {
        for o in pair.into_iter().chain(Objective::ALL) {
            if !order.contains(&o) {
                order.push(o);
            }
        }
    }
    order
}

impl Tally {
    fn merge(mut self, other: Tally) -> Tally {
        for (k, v) in other.rejections {
            *self.rejections.entry(k).or_default() += v;
        }
        self.feasible += other.feasible;
        self.best = better(self.best, other.best);
        self.points.extend(other.points);
        self
    }
}

fn better(a: Option<(TieKey, usize)>, b: Option<(TieKey, usize)>) -> Option<(TieKey, usize)> {
    match (a, b) {
        (Some(x), Some(y)) => {
            let order =
                x.0.iter()
                    .zip(&y.0)
                    .map(|(p, q)| q.total_cmp(p))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
                    .then(y.1.cmp(&x.1));
            Some(if order.is_lt() { y } else { x })
        }
        (x, None) => x,
        (None, y) => y,
    }
}

/// Candidates per parallel work item (and per progress report).
const CHUNK: usize = 2048;

/// Everything fixed during a sweep.
struct Sweep<'a> {
    req: &'a Requirements,
    space: &'a SearchSpace,
    base: &'a DesignChoices,
    catalog: &'a AmplifierCatalog,
    options: &'a SearchOptions,
    capacity: HashMap<(usize, CoilArrangement), CapacityFactor>,
}

impl Sweep<'_> {
    /// Runs candidate `index`: the design, its metrics, or the first constraint it fails.
    fn evaluate(
        &self,
        index: usize,
    ) -> std::result::Result<(Design, DesignChoices, DesignMetrics), Rejection> {
        let choices = self.space.candidate(self.base, index);
        let cap = self
            .capacity
            .get(&(choices.n_poles, choices.arrangement))
            .ok_or(Rejection::InvalidChoice)?;
        let d = design_with_capacity(self.req, &choices, self.catalog, cap)
            .map_err(|e| Rejection::of_error(&e))?;
        let limits = &self.options.constraints;
        if limits.leakage && d.iron_ratio >= d.leakage_iron_ratio_limit {
            return Err(Rejection::Leakage);
        }
        if limits.journal_speed && !d.journal_speed.within_limits {
            return Err(Rejection::JournalSpeed);
        }
        let m = DesignMetrics::of(&d, &choices, self.options.copper_resistivity)
            .map_err(|_| Rejection::InvalidChoice)?;
        let over = |limit: Option<f64>, value: f64| limit.is_some_and(|l| value > l);
        if over(limits.max_outer_diameter, m.outer_diameter) {
            return Err(Rejection::OuterDiameter);
        }
        if over(limits.max_axial_length, m.axial_length) {
            return Err(Rejection::AxialLength);
        }
        if over(limits.max_weight, m.weight) {
            return Err(Rejection::Weight);
        }
        if over(limits.max_kva, m.total_kva) {
            return Err(Rejection::Kva);
        }
        Ok((d, choices, m))
    }

    fn searched(&self, index: usize) -> Result<SearchedDesign> {
        let (design, choices, metrics) =
            self.evaluate(index).map_err(|r| DesignError::Infeasible {
                what: format!("candidate {index} is no longer feasible ({})", r.describe()),
            })?;
        Ok(SearchedDesign {
            index,
            material: self.space.material(index).name.clone(),
            choices,
            design,
            metrics,
        })
    }

    fn run_chunk(&self, start: usize, end: usize) -> Tally {
        let mut t = Tally::default();
        let order = tie_order(self.options);
        for index in start..end {
            match self.evaluate(index) {
                Ok((_, _, m)) => {
                    t.feasible += 1;
                    let mut key = [0.0; 6];
                    for (k, o) in key.iter_mut().zip(&order) {
                        *k = o.value(&m);
                    }
                    t.best = better(t.best, Some((key, index)));
                    if let Some([a, b]) = self.options.pareto {
                        t.points.push((index, [a.value(&m), b.value(&m)]));
                    }
                }
                Err(r) => *t.rejections.entry(r).or_default() += 1,
            }
        }
        t
    }
}

/// Indices of the non-dominated points (both coordinates minimized), ascending in the
/// first coordinate; of equal points the lowest index is kept.
pub fn pareto_indices(points: &[(usize, [f64; 2])]) -> Vec<usize> {
    let mut sorted: Vec<&(usize, [f64; 2])> = points.iter().collect();
    sorted.sort_by(|a, b| {
        a.1[0]
            .total_cmp(&b.1[0])
            .then(a.1[1].total_cmp(&b.1[1]))
            .then(a.0.cmp(&b.0))
    });
    let mut front = Vec::new();
    let mut best_second = f64::INFINITY;
    for p in sorted {
        if p.1[1] < best_second {
            best_second = p.1[1];
            front.push(p.0);
        }
    }
    front
}

/// Searches `space` (other choices from `base`) for the design minimizing
/// `options.objective`. `progress` is called with the number of candidates finished
/// since its last call (from any thread).
///
/// Errors: an invalid space, requirements or catalog; or, when no candidate is
/// feasible, [`DesignError::NoFeasibleDesign`] naming the binding constraint.
pub fn search(
    req: &Requirements,
    space: &SearchSpace,
    base: &DesignChoices,
    catalog: &AmplifierCatalog,
    options: &SearchOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SearchOutcome> {
    space.validate()?;
    if catalog.amplifiers.is_empty() {
        return Err(DesignError::EmptyCatalog);
    }
    check_positive("copper resistivity", options.copper_resistivity)?;
    // Requirements are checked once here so that a bad one is an error, not a rejection.
    crate::sequence::validate_requirements(req)?;
    let total = space.len()?;
    let mut capacity = HashMap::new();
    for &n in &space.n_poles {
        for &a in &space.arrangements {
            if let Ok(c) = capacity_factor(n, a) {
                capacity.insert((n, a), c);
            }
        }
    }
    let sweep = Sweep {
        req,
        space,
        base,
        catalog,
        options,
        capacity,
    };
    let tally = (0..total.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let start = c * CHUNK;
            let end = (start + CHUNK).min(total);
            let t = sweep.run_chunk(start, end);
            progress(end - start);
            t
        })
        .reduce(Tally::default, Tally::merge);
    let mut rejections: Vec<RejectionCount> = tally
        .rejections
        .iter()
        .map(|(&constraint, &count)| RejectionCount { constraint, count })
        .collect();
    rejections.sort_by(|a, b| b.count.cmp(&a.count).then(a.constraint.cmp(&b.constraint)));
    let Some((_, best_index)) = tally.best else {
        return Err(no_feasible_design(total, &rejections));
    };
    let best = sweep.searched(best_index)?;
    let pareto = match options.pareto {
        Some(objectives) => {
            let designs = pareto_indices(&tally.points)
                .into_iter()
                .map(|i| sweep.searched(i))
                .collect::<Result<Vec<_>>>()?;
            let cloud = if options.keep_cloud {
                let mut pts = tally.points;
                pts.sort_by_key(|p| p.0);
                pts.into_iter().map(|p| p.1).collect()
            } else {
                Vec::new()
            };
            Some(ParetoFront {
                objectives,
                designs,
                cloud,
            })
        }
        None => None,
    };
    Ok(SearchOutcome {
        candidates: total,
        feasible: tally.feasible,
        rejections,
        objective: options.objective,
        best,
        pareto,
    })
}

/// The error for a search without a feasible candidate: the binding constraint is the
/// one that rejected the most candidates whose choices were valid.
fn no_feasible_design(total: usize, rejections: &[RejectionCount]) -> DesignError {
    let binding = rejections
        .iter()
        .find(|r| r.constraint != Rejection::InvalidChoice)
        .or(rejections.first())
        .map_or(Rejection::InvalidChoice, |r| r.constraint);
    let tally = rejections
        .iter()
        .map(|r| format!("{} by {}", r.count, r.constraint.describe()))
        .collect::<Vec<_>>()
        .join("; ");
    DesignError::NoFeasibleDesign {
        candidates: total,
        binding,
        tally,
    }
}
