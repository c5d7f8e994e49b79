//! Unbalance response versus speed (spec chapter 8): the steady-state synchronous
//! response of the rotor to mass unbalances, for a bare rotor on its supports
//! ([`unbalance_response`]) and for an assembled AMB closed loop
//! ([`closed_loop_unbalance_response`]).
//!
//! An unbalance `m e` (kg m) at node `n` with phase `phi` spinning at `Omega` is the
//! rotating force `F = m e Omega^2 (cos(Omega t + phi), sin(Omega t + phi))`, i.e. the
//! phasors (response `Re(Q e^{j Omega t})`)
//!
//! ```text
//! f_x = m e Omega^2 e^{j phi},   f_y = -j m e Omega^2 e^{j phi}
//! ```
//!
//! on the `x` and `y` DOFs of the node (the same convention as ROSS's
//! `run_unbalance_response`; with the DOF order `[x, y, alpha, beta]` the forward whirl
//! is `y` lagging `x` by 90 degrees). The response of the bare rotor solves
//!
//! ```text
//! (K(Omega) - Omega^2 M + j Omega (C(Omega) + Omega G)) q = Omega^2 f0
//! ```
//!
//! at every speed. At `Omega = 0` the force vanishes and the response is exactly zero
//! (no factorization, as ROSS returns); at any other speed a matrix that is singular to
//! working precision (an undamped rotor exactly at a natural frequency) is an error
//! naming the speed, never an infinite or NaN response.

use ambkit_lti::stability::{StabilityTolerance, classify};
use std::f64::consts::PI;

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use num_complex::Complex64;
use rayon::prelude::*;

use ambkit_lti::freqresp::{FrequencyMethod, FrequencyOptions, frequency_response};
use ambkit_lti::{SignalNames, StateSpace, Timebase};

use crate::closed_loop::{ClosedLoop, StructuralModel};
use crate::element::{ALPHA, BETA, DOFS_PER_NODE, NodeId, RotorElement, X, Y};
use crate::error::{Result, RotorError};
use crate::modal::Plane;
use crate::rotor::Rotor;

/// A mass unbalance: `magnitude = m e` (kg m) at a node, with its angular phase.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Unbalance {
    /// The node it acts at.
    pub node: NodeId,
    /// Unbalance `m e`, kg m (finite, >= 0).
    pub magnitude: f64,
    /// Phase angle `phi` of the unbalance, rad.
    pub phase: f64,
}

impl Unbalance {
    /// An unbalance of `magnitude` kg m at `node` with phase `phase` (rad).
    pub fn new(node: usize, magnitude: f64, phase: f64) -> Self {
        Self {
            node: NodeId(node),
            magnitude,
            phase,
        }
    }

    /// The complex amplitude `m e e^{j phi}`.
    fn amplitude(&self) -> Complex64 {
        Complex64::from_polar(self.magnitude, self.phase)
    }
}

/// A lateral DOF of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Translation in x, m.
    X,
    /// Translation in y, m.
    Y,
    /// Rotation alpha about x, rad.
    Alpha,
    /// Rotation beta about y, rad.
    Beta,
}

impl Direction {
    /// The local DOF index in `[x, y, alpha, beta]`.
    pub fn local_dof(self) -> usize {
        match self {
            Self::X => X,
            Self::Y => Y,
            Self::Alpha => ALPHA,
            Self::Beta => BETA,
        }
    }

    fn label(self) -> &'static str {
        match self {
            Self::X => "x",
            Self::Y => "y",
            Self::Alpha => "alpha",
            Self::Beta => "beta",
        }
    }
}

/// A response output: one DOF of one node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Probe {
    /// The node.
    pub node: NodeId,
    /// The DOF.
    pub direction: Direction,
}

impl Probe {
    /// The DOF `direction` of node `node`.
    pub fn new(node: usize, direction: Direction) -> Self {
        Self {
            node: NodeId(node),
            direction,
        }
    }

    /// The two translations `x`, `y` of a node (for its orbit).
    pub fn translations(node: usize) -> [Self; 2] {
        [Self::new(node, Direction::X), Self::new(node, Direction::Y)]
    }

    /// The label `node <n> <dof>`, e.g. `node 15 x`.
    pub fn label(&self) -> String {
        format!("node {} {}", self.node.0, self.direction.label())
    }
}

/// Serializes complex values as `[re, im]` pairs.
pub(crate) fn complex_pairs<S: serde::Serializer>(
    values: &[Complex64],
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    serializer.collect_seq(values.iter().map(|v| [v.re, v.im]))
}

/// The response of one output over the speeds.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ProbeResponse {
    /// `node <n> <dof>` for a probe, or the closed-loop signal name (e.g. `A1.x.force`).
    pub label: String,
    /// The probe, `None` for a closed-loop signal.
    pub probe: Option<Probe>,
    /// Complex amplitude per speed (m, rad, or the signal's unit); serialized as
    /// `[re, im]` pairs.
    #[serde(serialize_with = "complex_pairs")]
    pub values: Vec<Complex64>,
    /// `|value|` per speed.
    pub magnitude: Vec<f64>,
    /// `arg(value)` per speed, degrees.
    pub phase_deg: Vec<f64>,
}

impl ProbeResponse {
    fn new(label: String, probe: Option<Probe>, values: Vec<Complex64>) -> Self {
        Self {
            label,
            probe,
            magnitude: values.iter().map(|v| v.norm()).collect(),
            phase_deg: values.iter().map(|v| v.arg().to_degrees()).collect(),
            values,
        }
    }

    /// The largest magnitude and the index of its speed (the first one on ties).
    pub fn peak(&self) -> (usize, f64) {
        self.magnitude
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (k, &m)| {
                    if m > acc.1 { (k, m) } else { acc }
                },
            )
    }
}

/// Unbalance response versus speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UnbalanceResponse {
    /// The spin speeds, rad/s.
    pub speeds: Vec<f64>,
    /// One entry per requested probe (then per signal), in order.
    pub outputs: Vec<ProbeResponse>,
}

impl UnbalanceResponse {
    /// The output labelled `label` (e.g. `node 15 x`), if any.
    pub fn output(&self, label: &str) -> Option<&ProbeResponse> {
        self.outputs.iter().find(|o| o.label == label)
    }
}

/// Semi-axes of the elliptical orbit of a node from its `x` and `y` phasors:
/// `(major, minor)`, with `major = (|X + jY| + |X - jY|) / 2` and
/// `minor = ||X + jY| - |X - jY|| / 2` (`|X + jY| / 2` is the backward and
/// `|X - jY| / 2` the forward circular component).
pub fn orbit_axes(x: Complex64, y: Complex64) -> (f64, f64) {
    let j = Complex64::new(0.0, 1.0);
    let (a, b) = ((x + j * y).norm(), (x - j * y).norm());
    (0.5 * (a + b), 0.5 * (a - b).abs())
}

fn check_speeds(speeds: &[f64]) -> Result<()> {
    if speeds.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "speeds",
            value: 0.0,
            valid: "a list of at least one speed (rad/s)".into(),
        });
    }
    for &s in speeds {
        if !(s.is_finite() && s >= 0.0) {
            return Err(RotorError::InvalidOption {
                option: "speed",
                value: s,
                valid: "finite and >= 0 rad/s".into(),
            });
        }
    }
    Ok(())
}

fn check_unbalances(unbalances: &[Unbalance], nodes: usize) -> Result<()> {
    if unbalances.is_empty() {
        return Err(RotorError::InvalidOption {
            option: "unbalances",
            value: 0.0,
            valid: "at least one unbalance".into(),
        });
    }
    for (i, u) in unbalances.iter().enumerate() {
        let element = format!("unbalance {i}");
        if u.node.0 >= nodes {
            return Err(RotorError::NodeOutOfRange {
                element,
                node: u.node.0,
                last: nodes.saturating_sub(1),
            });
        }
        if !(u.magnitude.is_finite() && u.magnitude >= 0.0) {
            return Err(RotorError::InvalidProperty {
                element,
                property: "magnitude m e (kg m)",
                value: u.magnitude,
                valid: "finite and >= 0",
            });
        }
        if !u.phase.is_finite() {
            return Err(RotorError::InvalidProperty {
                element,
                property: "phase (rad)",
                value: u.phase,
                valid: "finite",
            });
        }
    }
    Ok(())
}

fn check_probes(probes: &[Probe], nodes: usize, signals: usize) -> Result<()> {
    if probes.is_empty() && signals == 0 {
        return Err(RotorError::InvalidOption {
            option: "probes",
            value: 0.0,
            valid: "at least one probe (node and DOF) or signal".into(),
        });
    }
    for (i, p) in probes.iter().enumerate() {
        if p.node.0 >= nodes {
            return Err(RotorError::NodeOutOfRange {
                element: format!("probe {i}"),
                node: p.node.0,
                last: nodes.saturating_sub(1),
            });
        }
    }
    Ok(())
}

/// The four real matrices of the constant part in band storage, plus the elements whose
/// stiffness or damping depends on speed.
struct BandModel {
    n: usize,
    kl: usize,
    ku: usize,
    ld: usize,
    m: Vec<f64>,
    k: Vec<f64>,
    c: Vec<f64>,
    g: Vec<f64>,
    /// Free index of every global DOF (`usize::MAX` when constrained).
    index: Vec<usize>,
}

impl BandModel {
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        (self.kl + self.ku + i - j) + j * self.ld
    }
}

/// Elements split by whether `K` and `C` vary with speed.
struct Split<'a> {
    constant: Vec<&'a dyn RotorElement>,
    supports: Vec<&'a crate::lumped::Support>,
    custom: Vec<&'a dyn RotorElement>,
}

fn split(rotor: &Rotor) -> Split<'_> {
    let fixed = rotor.shaft().len() + rotor.disks().len() + rotor.point_masses().len();
    let nsup = rotor.supports().len();
    let all: Vec<&dyn RotorElement> = rotor.elements().collect();
    let mut constant: Vec<&dyn RotorElement> = all[..fixed].to_vec();
    let mut supports = Vec::new();
    for s in rotor.supports() {
        let tables = [
            &s.kxx, &s.kxy, &s.kyx, &s.kyy, &s.cxx, &s.cxy, &s.cyx, &s.cyy,
        ];
        if tables
            .iter()
            .all(|t| matches!(t, crate::element::SpeedTable::Constant(_)))
        {
            constant.push(s as &dyn RotorElement);
        } else {
            supports.push(s);
        }
    }
    let custom = all[fixed + nsup..].to_vec();
    Split {
        constant,
        supports,
        custom,
    }
}

fn band_model(rotor: &Rotor, parts: &Split<'_>) -> BandModel {
    let free = rotor.free_dofs();
    let mut index = vec![usize::MAX; rotor.ndof()];
    for (i, &g) in free.iter().enumerate() {
        index[g] = i;
    }
    let n = free.len();
    // bandwidth over every element's mapped DOFs (a safe superset of the nonzeros)
    let mut b = 0usize;
    let all = parts
        .constant
        .iter()
        .chain(parts.custom.iter())
        .copied()
        .chain(parts.supports.iter().map(|s| *s as &dyn RotorElement));
    for e in all {
        let map: Vec<usize> = e
            .dof_mapping()
            .into_iter()
            .map(|g| index[g])
            .filter(|&i| i != usize::MAX)
            .collect();
        if let (Some(lo), Some(hi)) = (map.iter().min(), map.iter().max()) {
            b = b.max(hi - lo);
        }
    }
    let (kl, ku) = (b, b);
    let ld = 2 * kl + ku + 1;
    let mut out = BandModel {
        n,
        kl,
        ku,
        ld,
        m: vec![0.0; ld * n],
        k: vec![0.0; ld * n],
        c: vec![0.0; ld * n],
        g: vec![0.0; ld * n],
        index,
    };
    let mut add = |e: &dyn RotorElement, with_kc: bool| {
        let map = e.dof_mapping();
        let (m, g) = (e.mass(), e.gyroscopic());
        let kc = with_kc.then(|| (e.stiffness(0.0), e.damping(0.0)));
        for (a, &ga) in map.iter().enumerate() {
            let i = out.index[ga];
            if i == usize::MAX {
                continue;
            }
            for (bb, &gb) in map.iter().enumerate() {
                let j = out.index[gb];
                if j == usize::MAX {
                    continue;
                }
                let p = out.idx(i, j);
                out.m[p] += m[(a, bb)];
                out.g[p] += g[(a, bb)];
                if let Some((k, c)) = &kc {
                    out.k[p] += k[(a, bb)];
                    out.c[p] += c[(a, bb)];
                }
            }
        }
    };
    for e in &parts.constant {
        add(*e, true);
    }
    for e in &parts.custom {
        add(*e, false);
    }
    out
}

/// Per-thread scratch of the band solver.
struct Workspace {
    ab: Vec<Complex64>,
    piv: Vec<usize>,
    rhs: Vec<Complex64>,
}

/// Fills `Z(Omega) = K - Omega^2 M + j Omega (C + Omega G)` into `ws.ab`.
fn fill(bm: &BandModel, parts: &Split<'_>, speed: f64, ws: &mut Workspace) {
    let (w, w2) = (speed, speed * speed);
    for ((((z, &m), &k), &c), &g) in ws.ab.iter_mut().zip(&bm.m).zip(&bm.k).zip(&bm.c).zip(&bm.g) {
        *z = Complex64::new(k - w2 * m, w * c + w2 * g);
    }
    for s in &parts.supports {
        let (k, c) = (s.stiffness_at(speed), s.damping_at(speed));
        let base = s.node.0 * DOFS_PER_NODE;
        for (a, la) in [X, Y].into_iter().enumerate() {
            let i = bm.index[base + la];
            if i == usize::MAX {
                continue;
            }
            for (b, lb) in [X, Y].into_iter().enumerate() {
                let j = bm.index[base + lb];
                if j == usize::MAX {
                    continue;
                }
                let p = bm.idx(i, j);
                ws.ab[p] += Complex64::new(k[a][b], w * c[a][b]);
            }
        }
    }
    for e in &parts.custom {
        let (k, c) = (e.stiffness(speed), e.damping(speed));
        let map = e.dof_mapping();
        for (a, &ga) in map.iter().enumerate() {
            let i = bm.index[ga];
            if i == usize::MAX {
                continue;
            }
            for (b, &gb) in map.iter().enumerate() {
                let j = bm.index[gb];
                if j == usize::MAX {
                    continue;
                }
                let p = bm.idx(i, j);
                ws.ab[p] += Complex64::new(k[(a, b)], w * c[(a, b)]);
            }
        }
    }
}

/// Band LU with partial pivoting in place (LAPACK `gbtrf` layout) and the solve of
/// `ws.rhs`. Errors with the failing pivot `(index, |pivot|)`.
fn factor_solve(bm: &BandModel, ws: &mut Workspace) -> std::result::Result<(), (usize, f64)> {
    let (n, kl, ku) = (bm.n, bm.kl, bm.ku);
    let scale = ws
        .ab
        .iter()
        .map(|v| v.norm_sqr())
        .fold(0.0, f64::max)
        .sqrt();
    let tiny = f64::EPSILON * scale * n as f64;
    let ab = &mut ws.ab;
    for j in 0..n {
        let last = (j + kl).min(n - 1);
        let mut p = j;
        let mut best = ab[bm.idx(j, j)].norm_sqr();
        for i in j + 1..=last {
            let v = ab[bm.idx(i, j)].norm_sqr();
            if v > best {
                best = v;
                p = i;
            }
        }
        ws.piv[j] = p;
        let best = best.sqrt();
        if !(best > tiny && best.is_finite()) {
            return Err((j, best));
        }
        let cmax = (j + kl + ku).min(n - 1);
        if p != j {
            for c in j..=cmax {
                ab.swap(bm.idx(j, c), bm.idx(p, c));
            }
        }
        let d = bm.idx(j, j);
        let inv = Complex64::new(1.0, 0.0) / ab[d];
        let len = last - j;
        for v in &mut ab[d + 1..=d + len] {
            *v *= inv;
        }
        for c in j + 1..=cmax {
            let top = bm.idx(j, c);
            let (head, tail) = ab.split_at_mut(top + 1);
            let ajc = head[top];
            if ajc.norm_sqr() == 0.0 {
                continue;
            }
            for (a, &l) in tail[..len].iter_mut().zip(&head[d + 1..=d + len]) {
                *a -= l * ajc;
            }
        }
    }
    let b = &mut ws.rhs;
    for j in 0..n {
        let p = ws.piv[j];
        if p != j {
            b.swap(j, p);
        }
        let bj = b[j];
        if bj.norm_sqr() != 0.0 {
            for i in j + 1..=(j + kl).min(n - 1) {
                b[i] -= ab[bm.idx(i, j)] * bj;
            }
        }
    }
    for j in (0..n).rev() {
        b[j] /= ab[bm.idx(j, j)];
        let bj = b[j];
        for i in j.saturating_sub(kl + ku)..j {
            b[i] -= ab[bm.idx(i, j)] * bj;
        }
    }
    Ok(())
}

/// Splits `count` items into chunks for rayon: a few per thread.
fn chunk_len(count: usize) -> usize {
    let parts = (4 * rayon::current_num_threads()).max(1);
    count.div_ceil(parts).max(1)
}

/// Unbalance response of a bare rotor on its supports (spec 8), as ROSS's
/// `run_unbalance_response`: at each speed `Omega` (rad/s) solves
/// `(K(Omega) - Omega^2 M + j Omega (C(Omega) + Omega G)) q = Omega^2 f0` with the
/// force convention of the [module docs](self), and returns the complex amplitudes of
/// the `probes`.
///
/// The rotor matrices are banded (half-bandwidth 7 for chained beam elements), so each
/// speed costs one complex band LU, O(n b^2), filled straight from band images of
/// `M`, `K`, `C` and `G` assembled once; supports with speed tables are re-evaluated per
/// speed without allocation (user elements through their matrices). Speeds run in
/// parallel (rayon), each thread reusing its band storage.
///
/// `Omega = 0` gives an exactly zero response. A force on a constrained DOF is taken by
/// the constraint, and a probe on a constrained DOF reads zero. Errors: an empty or
/// negative speed
/// list; no unbalance, or one at a node the rotor lacks or with a negative or
/// non-finite magnitude; no probe, or one at a missing node; a matrix singular to
/// working precision at some speed (the error names the speed).
pub fn unbalance_response(
    rotor: &Rotor,
    unbalances: &[Unbalance],
    speeds: &[f64],
    probes: &[Probe],
) -> Result<UnbalanceResponse> {
    check_speeds(speeds)?;
    let nodes = rotor.node_count();
    check_unbalances(unbalances, nodes)?;
    check_probes(probes, nodes, 0)?;
    let parts = split(rotor);
    let bm = band_model(rotor, &parts);
    let n = bm.n;
    let j = Complex64::new(0.0, 1.0);
    let mut f0 = vec![Complex64::new(0.0, 0.0); n];
    for u in unbalances {
        let a = u.amplitude();
        for (local, f) in [(X, a), (Y, -j * a)] {
            let i = bm.index[u.node.dof(local)];
            if i != usize::MAX {
                f0[i] += f;
            }
        }
    }
    // probe rows (None: constrained DOF, always zero)
    let rows: Vec<Option<usize>> = probes
        .iter()
        .map(|p| {
            let i = bm.index[p.node.dof(p.direction.local_dof())];
            (i != usize::MAX).then_some(i)
        })
        .collect();
    let np = probes.len();
    let mut out = vec![Complex64::new(0.0, 0.0); speeds.len() * np];
    let chunk = chunk_len(speeds.len());
    let errors: Vec<Option<RotorError>> = out
        .par_chunks_mut(chunk * np)
        .zip(speeds.par_chunks(chunk))
        .map(|(dst, sp)| {
            let mut ws = Workspace {
                ab: vec![Complex64::new(0.0, 0.0); bm.ld * n],
                piv: vec![0; n],
                rhs: vec![Complex64::new(0.0, 0.0); n],
            };
            for (k, &w) in sp.iter().enumerate() {
                if w == 0.0 {
                    continue;
                }
                fill(&bm, &parts, w, &mut ws);
                let w2 = w * w;
                for (r, f) in ws.rhs.iter_mut().zip(&f0) {
                    *r = f * w2;
                }
                if let Err((pivot, value)) = factor_solve(&bm, &mut ws) {
                    return Some(RotorError::Singular {
                        what: format!(
                            "the dynamic stiffness K - Omega^2 M + j Omega (C + Omega G) at Omega = {w} rad/s (an undamped natural frequency?)"
                        ),
                        pivot,
                        size: n,
                        value,
                    });
                }
                for (p, row) in rows.iter().enumerate() {
                    if let Some(i) = row {
                        dst[k * np + p] = ws.rhs[*i];
                    }
                }
            }
            None
        })
        .collect();
    if let Some(e) = errors.into_iter().flatten().next() {
        return Err(e);
    }
    let outputs = probes
        .iter()
        .enumerate()
        .map(|(p, probe)| {
            let values = (0..speeds.len()).map(|k| out[k * np + p]).collect();
            ProbeResponse::new(probe.label(), Some(*probe), values)
        })
        .collect();
    Ok(UnbalanceResponse {
        speeds: speeds.to_vec(),
        outputs,
    })
}

/// How the gyroscopic coupling of the closed loop follows the spin speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gyroscopics {
    /// The closed loop as assembled (gyroscopics at the model's speed) at every speed:
    /// one stability check and one Hessenberg reduction, then O(n^2) per speed.
    #[default]
    AtAssembly,
    /// `A(Omega) = A(Omega_0) - (Omega - Omega_0) [0; M^-1 G]` at each speed: a
    /// stability check (eigenvalues, ~10 n^3) and a dense complex LU (8/3 n^3) per
    /// speed. Meant for modally reduced models.
    FollowSpeed,
}

/// Options of [`closed_loop_unbalance_response`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct ClosedLoopUnbalanceOptions {
    /// Gyroscopics at the assembly speed or following the speed.
    pub gyroscopics: Gyroscopics,
}

/// The eigenvalues of `a` that are not stable with the tolerance of
/// [`ambkit_lti::stability`] (unstable or marginal), one per conjugate pair.
pub(crate) fn unstable_modes(a: &Mat<f64>) -> Result<Vec<Complex64>> {
    let eig = ambkit_lti::eigen::eigenvalues(a)?;
    let verdicts = classify(&eig, &StabilityTolerance::for_matrix(a, &eig));
    Ok(eig
        .into_iter()
        .zip(verdicts)
        .filter(|(l, v)| !v.is_stable() && l.im >= 0.0)
        .map(|(l, _)| l)
        .collect())
}

/// An error saying that the closed loop is not stable, listing its unstable and
/// marginal modes, when `a` has an eigenvalue whose real part is not negative
/// beyond the tolerance of [`ambkit_lti::stability`].
pub(crate) fn require_stable(a: &Mat<f64>, what: &str) -> Result<()> {
    let bad = unstable_modes(a)?;
    if bad.is_empty() {
        return Ok(());
    }
    let list: Vec<String> = bad
        .iter()
        .take(12)
        .map(|l| {
            if l.im.abs() <= 1e3 * f64::EPSILON * l.norm() {
                format!("{:.6e} 1/s (real)", l.re)
            } else {
                format!(
                    "{:.6e} +- {:.6e}j rad/s ({:.4} Hz)",
                    l.re,
                    l.im,
                    l.im / (2.0 * PI)
                )
            }
        })
        .collect();
    let more = if bad.len() > 12 {
        format!(" and {} more", bad.len() - 12)
    } else {
        String::new()
    };
    Err(RotorError::Component {
        element: "closed loop".into(),
        problem: format!(
            "it is unstable, so {what} is meaningless; unstable or marginal modes (Re >= 0 within the tolerance of ambkit_lti::stability): {}{more}",
            list.join(", ")
        ),
    })
}

/// Checks that the first `2 q` states of the closed loop are the rotor's `q` and `q'`
/// of `model` (as [`crate::assemble`] orders them).
fn check_rotor_states(model: &StructuralModel, cl: &ClosedLoop) -> Result<usize> {
    let q = model.order();
    let states = &cl.system.names().states;
    let ok = states.len() >= 2 * q
        && (0..q).all(|j| {
            states[j].ends_with(&format!("rotor.q{j}"))
                && states[q + j].ends_with(&format!("rotor.dq{j}"))
        });
    if ok {
        Ok(q)
    } else {
        Err(RotorError::Component {
            element: "closed loop".into(),
            problem: format!(
                "its first states are not the {q} rotor coordinates and velocities of the structural model; pass the model it was assembled from"
            ),
        })
    }
}

/// Unbalance response of an assembled AMB closed loop (spec 8.8 with the forcing of
/// the [module docs](self)): the unbalance forces enter the rotor at the unbalance
/// nodes (distributed consistently by the shape functions of the model); controller,
/// sensor and amplifier states are part of the system. The response at speed `Omega`
/// is `Omega^2 H(j Omega) f0`, with `H` the closed loop from the force to the outputs.
///
/// Outputs: `probes` (translations `x`/`y` at nodes of the model's rotor; rotations
/// are not available from the closed loop and are an error) and `signals`, any
/// external outputs of the closed loop (e.g. `A1.x.force` for the bearing force,
/// `S1.x` for the sensor signal).
///
/// With [`Gyroscopics::AtAssembly`] the closed loop at its assembly speed is used at
/// every speed (Hessenberg frequency response, O(n^2) per speed); with
/// [`Gyroscopics::FollowSpeed`] the rotor's gyroscopic term follows each speed.
///
/// Errors: an unstable closed loop (at the assembly speed, or at the offending speed),
/// naming its unstable eigenvalues; a closed loop not assembled from `model`; the
/// input errors of [`unbalance_response`]; an unknown signal.
pub fn closed_loop_unbalance_response(
    model: &StructuralModel,
    closed_loop: &ClosedLoop,
    unbalances: &[Unbalance],
    speeds: &[f64],
    probes: &[Probe],
    signals: &[&str],
    options: &ClosedLoopUnbalanceOptions,
) -> Result<UnbalanceResponse> {
    check_speeds(speeds)?;
    let nodes = model.node_positions.len();
    check_unbalances(unbalances, nodes)?;
    check_probes(probes, nodes, signals.len())?;
    let q = check_rotor_states(model, closed_loop)?;
    let sys = &closed_loop.system;
    let ns = sys.states();
    let llt = model
        .m
        .llt(Side::Lower)
        .map_err(|_| RotorError::MassNotPositiveDefinite {
            what: "structural model",
        })?;
    let plane_row = |what: &str, node: NodeId, plane: Plane| {
        model.location(what, model.node_positions[node.0], plane)
    };
    // inputs: x and y force patterns of each unbalance, weights a and -j a
    let j = Complex64::new(0.0, 1.0);
    let mut cols: Vec<Vec<f64>> = Vec::new();
    let mut weights: Vec<Complex64> = Vec::new();
    for (i, u) in unbalances.iter().enumerate() {
        let what = format!("unbalance {i}");
        for (plane, w) in [(Plane::Xz, u.amplitude()), (Plane::Yz, -j * u.amplitude())] {
            let r = plane_row(&what, u.node, plane)?;
            let rhs = Mat::from_fn(q, 1, |k, _| r[k]);
            let mb = llt.solve(&rhs);
            let mut col = vec![0.0; ns];
            for k in 0..q {
                col[q + k] = mb[(k, 0)];
            }
            cols.push(col);
            weights.push(w);
        }
    }
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut labels: Vec<(String, Option<Probe>)> = Vec::new();
    for (i, p) in probes.iter().enumerate() {
        let plane = match p.direction {
            Direction::X => Plane::Xz,
            Direction::Y => Plane::Yz,
            Direction::Alpha | Direction::Beta => {
                return Err(RotorError::Component {
                    element: format!("probe {i} ({})", p.label()),
                    problem:
                        "the closed-loop response is available for the translations x and y only"
                            .into(),
                });
            }
        };
        let r = plane_row(&format!("probe {i}"), p.node, plane)?;
        let mut row = vec![0.0; ns];
        row[..q].copy_from_slice(&r);
        rows.push(row);
        labels.push((p.label(), Some(*p)));
    }
    for &s in signals {
        let o = sys
            .names()
            .output_index(s)
            .ok_or_else(|| RotorError::Component {
                element: format!("signal {s:?}"),
                problem: format!(
                    "the closed loop has no such output; outputs are {:?}",
                    sys.names().outputs
                ),
            })?;
        rows.push((0..ns).map(|k| sys.c()[(o, k)]).collect());
        labels.push((s.to_string(), None));
    }
    let (ni, no) = (cols.len(), rows.len());
    let b = Mat::from_fn(ns, ni, |r, c| cols[c][r]);
    let c = Mat::from_fn(no, ns, |r, k| rows[r][k]);
    let mut values = vec![vec![Complex64::new(0.0, 0.0); speeds.len()]; no];
    match options.gyroscopics {
        Gyroscopics::AtAssembly => {
            require_stable(sys.a(), "its unbalance response")?;
            let ss = StateSpace::with_names(
                sys.a().clone(),
                b,
                c,
                Mat::zeros(no, ni),
                SignalNames::numbered(ni, no, ns),
                Timebase::Continuous,
            )?;
            let nonzero: Vec<usize> = (0..speeds.len()).filter(|&k| speeds[k] > 0.0).collect();
            let omega: Vec<f64> = nonzero.iter().map(|&k| speeds[k]).collect();
            if !omega.is_empty() {
                let resp = frequency_response(
                    &ss,
                    &omega,
                    &FrequencyOptions {
                        method: FrequencyMethod::Hessenberg,
                    },
                )?;
                for (t, &k) in nonzero.iter().enumerate() {
                    let w2 = speeds[k] * speeds[k];
                    for (o, v) in values.iter_mut().enumerate() {
                        let h: Complex64 = (0..ni).map(|i| resp.at(t, o, i) * weights[i]).sum();
                        v[k] = h * w2;
                    }
                }
            }
        }
        Gyroscopics::FollowSpeed => {
            let minv_g = llt.solve(&model.g);
            let f: Vec<Complex64> = (0..ns)
                .map(|r| (0..ni).map(|i| weights[i] * b[(r, i)]).sum())
                .collect();
            let a0 = sys.a();
            let results: Vec<Result<Vec<Complex64>>> = speeds
                .par_iter()
                .map(|&w| {
                    if w == 0.0 {
                        return Ok(vec![Complex64::new(0.0, 0.0); no]);
                    }
                    let dw = w - model.speed;
                    let mut a = a0.clone();
                    for r in 0..q {
                        for k in 0..q {
                            a[(q + r, q + k)] -= dw * minv_g[(r, k)];
                        }
                    }
                    require_stable(&a, &format!("its unbalance response at {w} rad/s"))?;
                    let z = Mat::from_fn(ns, ns, |r, k| {
                        let d = if r == k { w } else { 0.0 };
                        Complex64::new(-a[(r, k)], d)
                    });
                    let rhs = Mat::from_fn(ns, 1, |r, _| f[r] * (w * w));
                    let x = z.partial_piv_lu().solve(&rhs);
                    let y: Vec<Complex64> = (0..no)
                        .map(|o| (0..ns).map(|k| x[(k, 0)] * c[(o, k)]).sum())
                        .collect();
                    if y.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
                        return Err(RotorError::Singular {
                            what: format!("j Omega I - A at Omega = {w} rad/s"),
                            pivot: 0,
                            size: ns,
                            value: 0.0,
                        });
                    }
                    Ok(y)
                })
                .collect();
            for (k, r) in results.into_iter().enumerate() {
                for (o, v) in r?.into_iter().enumerate() {
                    values[o][k] = v;
                }
            }
        }
    }
    let outputs = labels
        .into_iter()
        .zip(values)
        .map(|((label, probe), v)| ProbeResponse::new(label, probe, v))
        .collect();
    Ok(UnbalanceResponse {
        speeds: speeds.to_vec(),
        outputs,
    })
}
