//! Block algebra on [`StateSpace`] systems: series, parallel, feedback, append, and
//! wiring by signal names ([`interconnect`]).
//!
//! All functions keep feedthrough (`D`) terms. Loops through feedthrough are
//! algebraic loops; they are solved exactly with `(I - M D)^-1` and reported as
//! [`LtiError::Singular`] when that matrix is singular (an ill-posed loop). Every
//! combination requires equal timebases ([`LtiError::TimebaseMismatch`]).
//!
//! State names are concatenated; when that would repeat a name, each state is
//! prefixed with the index of its system (`s0.x0`, `s1.x0`, ...). [`append`] names
//! its inputs and outputs the same way.

use std::collections::HashMap;

use faer::Mat;

use crate::error::{LtiError, Result};
use crate::linalg::{identity, solve};
use crate::names::{SignalNames, numbered};
use crate::state_space::{StateSpace, Timebase};

/// The sign with which a feedback signal enters the summing junction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FeedbackSign {
    /// `u = r - K y`, the usual regulator loop.
    #[default]
    Negative,
    /// `u = r + K y`.
    Positive,
}

impl FeedbackSign {
    fn factor(self) -> f64 {
        match self {
            FeedbackSign::Negative => -1.0,
            FeedbackSign::Positive => 1.0,
        }
    }
}

/// The common timebase of two systems, or [`LtiError::TimebaseMismatch`].
pub(crate) fn common_timebase(left: Timebase, right: Timebase) -> Result<Timebase> {
    if left == right {
        Ok(left)
    } else {
        Err(LtiError::TimebaseMismatch {
            left: left.to_string(),
            right: right.to_string(),
        })
    }
}

/// The system `second(first(u))`: the outputs of `first` drive the inputs of `second`.
///
/// States are `[x_first; x_second]`:
/// `A = [A1 0; B2 C1 A2]`, `B = [B1; B2 D1]`, `C = [D2 C1  C2]`, `D = D2 D1`.
/// Input names come from `first`, output names from `second`.
/// Errors when `first` has not as many outputs as `second` has inputs, or on a
/// timebase mismatch. Cost: O((n1 + n2)^2 (m + p)).
pub fn series(first: &StateSpace, second: &StateSpace) -> Result<StateSpace> {
    let timebase = common_timebase(first.timebase(), second.timebase())?;
    if first.outputs() != second.inputs() {
        return Err(LtiError::Dimension {
            name: "B",
            rows: second.states(),
            cols: second.inputs(),
            expected: format!(
                "{} input columns in the second system (one per output of the first)",
                first.outputs()
            ),
        });
    }
    let (n1, n2) = (first.states(), second.states());
    let (m, p) = (first.inputs(), second.outputs());
    check_combined("a series connection", n1 + n2, m, p)?;
    let mut a = Mat::zeros(n1 + n2, n1 + n2);
    place(&mut a, 0, 0, first.a());
    place(&mut a, n1, 0, &(second.b() * first.c()));
    place(&mut a, n1, n1, second.a());
    let mut b = Mat::zeros(n1 + n2, m);
    place(&mut b, 0, 0, first.b());
    place(&mut b, n1, 0, &(second.b() * first.d()));
    let mut c = Mat::zeros(p, n1 + n2);
    place(&mut c, 0, 0, &(second.d() * first.c()));
    place(&mut c, 0, n1, second.c());
    let d = second.d() * first.d();
    let names = SignalNames {
        inputs: first.names().inputs.clone(),
        outputs: second.names().outputs.clone(),
        states: merge(&[&first.names().states, &second.names().states], "x"),
    };
    StateSpace::with_names(a, b, c, d, names, timebase)
}

/// The system `y = G1 u + G2 u`: both driven by the same inputs, outputs summed.
///
/// `A = diag(A1, A2)`, `B = [B1; B2]`, `C = [C1 C2]`, `D = D1 + D2`. Signal names
/// come from `left`. Errors on different input or output counts, or a timebase mismatch.
pub fn parallel(left: &StateSpace, right: &StateSpace) -> Result<StateSpace> {
    let timebase = common_timebase(left.timebase(), right.timebase())?;
    if left.inputs() != right.inputs() || left.outputs() != right.outputs() {
        return Err(LtiError::Dimension {
            name: "D",
            rows: right.outputs(),
            cols: right.inputs(),
            expected: format!(
                "{}x{} (the same inputs and outputs as the other parallel branch)",
                left.outputs(),
                left.inputs()
            ),
        });
    }
    let (n1, n2) = (left.states(), right.states());
    let (m, p) = (left.inputs(), left.outputs());
    check_combined("a parallel connection", n1 + n2, m, p)?;
    let mut a = Mat::zeros(n1 + n2, n1 + n2);
    place(&mut a, 0, 0, left.a());
    place(&mut a, n1, n1, right.a());
    let mut b = Mat::zeros(n1 + n2, m);
    place(&mut b, 0, 0, left.b());
    place(&mut b, n1, 0, right.b());
    let mut c = Mat::zeros(p, n1 + n2);
    place(&mut c, 0, 0, left.c());
    place(&mut c, 0, n1, right.c());
    let d = left.d() + right.d();
    let names = SignalNames {
        inputs: left.names().inputs.clone(),
        outputs: left.names().outputs.clone(),
        states: merge(&[&left.names().states, &right.names().states], "x"),
    };
    StateSpace::with_names(a, b, c, d, names, timebase)
}

/// The closed loop of `plant` with `controller` in the return path:
/// `u = r - K y` ([`FeedbackSign::Negative`]) or `u = r + K y`, output `y`.
///
/// For SISO systems this is `G / (1 +- G K)`. The closed loop has the plant's
/// input and output names and states `[x_plant; x_controller]`. Feedthrough in both
/// is handled exactly; the loop is ill-posed, and [`LtiError::Singular`] is returned,
/// when `I -+ D_plant D_controller` is singular. Errors also when the controller is
/// not `plant.inputs()` x `plant.outputs()` in shape, or on a timebase mismatch.
/// Cost: O((n1 + n2 + m + p)^3).
pub fn feedback(
    plant: &StateSpace,
    controller: &StateSpace,
    sign: FeedbackSign,
) -> Result<StateSpace> {
    let timebase = common_timebase(plant.timebase(), controller.timebase())?;
    let (m, p) = (plant.inputs(), plant.outputs());
    if controller.inputs() != p || controller.outputs() != m {
        return Err(LtiError::Dimension {
            name: "D",
            rows: controller.outputs(),
            cols: controller.inputs(),
            expected: format!(
                "{m}x{p} (controller inputs = plant outputs, controller outputs = plant inputs)"
            ),
        });
    }
    let stack = Stack::new(&[plant, controller]);
    // Stacked inputs [u; e], outputs [y; v]: u = r + sign * v, e = y.
    let mut wiring = Mat::zeros(m + p, p + m);
    for i in 0..m {
        wiring[(i, p + i)] = sign.factor();
    }
    for j in 0..p {
        wiring[(m + j, j)] = 1.0;
    }
    let external = Mat::from_fn(m + p, m, |i, j| if i == j { 1.0 } else { 0.0 });
    let select = Mat::from_fn(p, p + m, |i, j| if i == j { 1.0 } else { 0.0 });
    let names = SignalNames {
        inputs: plant.names().inputs.clone(),
        outputs: plant.names().outputs.clone(),
        states: merge(&[&plant.names().states, &controller.names().states], "x"),
    };
    stack.close(
        &wiring,
        &external,
        &select,
        names,
        timebase,
        "I -+ D_plant D_controller (feedback loop)",
    )
}

/// The block-diagonal system of independent subsystems: inputs, outputs and states
/// concatenated in order, `A = diag(A_i)`, `B = diag(B_i)`, `C = diag(C_i)`, `D = diag(D_i)`.
///
/// Errors on an empty list or mismatched timebases.
pub fn append(systems: &[StateSpace]) -> Result<StateSpace> {
    let first = systems
        .first()
        .ok_or_else(|| LtiError::Invalid("append needs at least one system".into()))?;
    let mut timebase = first.timebase();
    for sys in systems {
        timebase = common_timebase(timebase, sys.timebase())?;
    }
    let refs: Vec<&StateSpace> = systems.iter().collect();
    let stack = Stack::new(&refs);
    let lists = |f: fn(&SignalNames) -> &Vec<String>| -> Vec<&Vec<String>> {
        systems.iter().map(|s| f(s.names())).collect()
    };
    let names = SignalNames {
        inputs: merge(&lists(|n| &n.inputs), "u"),
        outputs: merge(&lists(|n| &n.outputs), "y"),
        states: merge(&lists(|n| &n.states), "x"),
    };
    StateSpace::with_names(stack.a, stack.b, stack.c, stack.d, names, timebase)
}

/// Wires systems together by their signal names.
///
/// - `connections`: pairs `(output, input)`; the named system output feeds the named
///   system input. An input fed by several outputs receives their sum.
/// - `inputs`: names of system inputs that become the external inputs, in this
///   order. An external input may also be fed by connections (a summing junction:
///   external signal plus connected outputs).
/// - `outputs`: names of system outputs that become the external outputs, in order.
///
/// Input names must be unique across all systems, and so must output names (an input
/// and an output may share a name). Negative feedback needs a sign somewhere, e.g. a
/// static-gain summing junction `e = r - y` built with [`StateSpace::static_gain`].
/// Errors ([`LtiError::Interconnection`]) name the unknown signal, the duplicated name
/// or connection, and every input that is neither connected nor external (dangling).
/// Algebraic loops through feedthrough are solved with `(I - D K)^-1`
/// ([`LtiError::Singular`] when ill-posed); timebases must match.
/// The result has the external names as its input and output names.
/// Cost: O((N + M)^3) for N states and M inputs in total.
pub fn interconnect(
    systems: &[StateSpace],
    connections: &[(&str, &str)],
    inputs: &[&str],
    outputs: &[&str],
) -> Result<StateSpace> {
    let first = systems
        .first()
        .ok_or_else(|| interconnection("at least one system is needed".into()))?;
    let mut timebase = first.timebase();
    for sys in systems {
        timebase = common_timebase(timebase, sys.timebase())?;
    }
    let input_index = index_names(systems, "input", |n| &n.inputs)?;
    let output_index = index_names(systems, "output", |n| &n.outputs)?;
    let total_in = systems.iter().map(StateSpace::inputs).sum::<usize>();
    let total_out = systems.iter().map(StateSpace::outputs).sum::<usize>();

    let find_input = |name: &str, role: &str| -> Result<usize> {
        input_index.get(name).map(|&(_, g)| g).ok_or_else(|| {
            let hint = if output_index.contains_key(name) {
                " (it is an output name)"
            } else {
                ""
            };
            interconnection(format!(
                "{role}: no system has an input named {name:?}{hint}"
            ))
        })
    };
    let find_output = |name: &str, role: &str| -> Result<usize> {
        output_index.get(name).map(|&(_, g)| g).ok_or_else(|| {
            let hint = if input_index.contains_key(name) {
                " (it is an input name)"
            } else {
                ""
            };
            interconnection(format!(
                "{role}: no system has an output named {name:?}{hint}"
            ))
        })
    };

    let mut fed = vec![false; total_in];
    let mut wiring = Mat::zeros(total_in, total_out);
    let mut seen = std::collections::HashSet::new();
    for &(from, to) in connections {
        let role = format!("connection {from:?} -> {to:?}");
        let out = find_output(from, &role)?;
        let inp = find_input(to, &role)?;
        if !seen.insert((out, inp)) {
            return Err(interconnection(format!("{role} is listed twice")));
        }
        wiring[(inp, out)] += 1.0;
        fed[inp] = true;
    }
    let mut external = Mat::zeros(total_in, inputs.len());
    for (k, &name) in inputs.iter().enumerate() {
        let inp = find_input(name, "external input")?;
        if inputs[..k].contains(&name) {
            return Err(interconnection(format!(
                "external input {name:?} is listed twice"
            )));
        }
        external[(inp, k)] = 1.0;
        fed[inp] = true;
    }
    let mut select = Mat::zeros(outputs.len(), total_out);
    for (k, &name) in outputs.iter().enumerate() {
        let out = find_output(name, "external output")?;
        if outputs[..k].contains(&name) {
            return Err(interconnection(format!(
                "external output {name:?} is listed twice"
            )));
        }
        select[(k, out)] = 1.0;
    }
    let dangling: Vec<String> = systems
        .iter()
        .enumerate()
        .flat_map(|(s, sys)| sys.names().inputs.iter().map(move |n| (s, n)))
        .zip(&fed)
        .filter(|(_, fed)| !**fed)
        .map(|((s, n), _)| format!("{n:?} (system {s})"))
        .collect();
    if !dangling.is_empty() {
        return Err(interconnection(format!(
            "inputs neither connected nor external (dangling): {}",
            dangling.join(", ")
        )));
    }

    let refs: Vec<&StateSpace> = systems.iter().collect();
    let state_lists: Vec<&Vec<String>> = systems.iter().map(|s| &s.names().states).collect();
    let names = SignalNames {
        inputs: inputs.iter().map(|s| s.to_string()).collect(),
        outputs: outputs.iter().map(|s| s.to_string()).collect(),
        states: merge(&state_lists, "x"),
    };
    Stack::new(&refs).close(
        &wiring,
        &external,
        &select,
        names,
        timebase,
        "I - D K (algebraic loop of the interconnection)",
    )
}

fn interconnection(message: String) -> LtiError {
    LtiError::Interconnection { message }
}

/// Map from signal name to `(system, global index)`; errors on a name used twice.
fn index_names(
    systems: &[StateSpace],
    kind: &str,
    list: fn(&SignalNames) -> &Vec<String>,
) -> Result<HashMap<String, (usize, usize)>> {
    let mut map: HashMap<String, (usize, usize)> = HashMap::new();
    let mut global = 0;
    for (s, sys) in systems.iter().enumerate() {
        for name in list(sys.names()) {
            if let Some(&(other, _)) = map.get(name) {
                return Err(interconnection(format!(
                    "{kind} name {name:?} is used by system {other} and system {s}; {kind} names must be unique across systems"
                )));
            }
            map.insert(name.clone(), (s, global));
            global += 1;
        }
    }
    Ok(map)
}

/// Concatenated names; prefixed with the system index when plain concatenation would
/// repeat a name, and numbered `prefix0, prefix1, ...` if even that repeats.
fn merge(lists: &[&Vec<String>], prefix: &str) -> Vec<String> {
    let plain: Vec<String> = lists.iter().flat_map(|l| l.iter().cloned()).collect();
    if unique(&plain) {
        return plain;
    }
    let tagged: Vec<String> = lists
        .iter()
        .enumerate()
        .flat_map(|(k, l)| l.iter().map(move |n| format!("s{k}.{n}")))
        .collect();
    if unique(&tagged) {
        tagged
    } else {
        numbered(prefix, plain.len())
    }
}

fn unique(list: &[String]) -> bool {
    let mut seen = std::collections::HashSet::new();
    list.iter().all(|n| seen.insert(n.as_str()))
}

/// Copies `src` into `dst` with its top-left corner at `(r0, c0)`.
fn place(dst: &mut Mat<f64>, r0: usize, c0: usize, src: &Mat<f64>) {
    for j in 0..src.ncols() {
        for i in 0..src.nrows() {
            dst[(r0 + i, c0 + j)] = src[(i, j)];
        }
    }
}

/// The block-diagonal stack of several systems, before any wiring.
struct Stack {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
}

impl Stack {
    fn new(systems: &[&StateSpace]) -> Self {
        let n: usize = systems.iter().map(|s| s.states()).sum();
        let m: usize = systems.iter().map(|s| s.inputs()).sum();
        let p: usize = systems.iter().map(|s| s.outputs()).sum();
        let (mut a, mut b, mut c, mut d) = (
            Mat::zeros(n, n),
            Mat::zeros(n, m),
            Mat::zeros(p, n),
            Mat::zeros(p, m),
        );
        let (mut x, mut u, mut y) = (0, 0, 0);
        for s in systems {
            place(&mut a, x, x, s.a());
            place(&mut b, x, u, s.b());
            place(&mut c, y, x, s.c());
            place(&mut d, y, u, s.d());
            x += s.states();
            u += s.inputs();
            y += s.outputs();
        }
        Self { a, b, c, d }
    }

    /// Closes the loops `v = W w + E r` (stacked inputs `v`, stacked outputs
    /// `w = C x + D v`, external inputs `r`) and selects `y = S w`.
    ///
    /// `(I - W D) v = W C x + E r` is solved once for both right-hand sides;
    /// without feedthrough in any loop `W D = 0` and no solve is needed.
    fn close(
        self,
        wiring: &Mat<f64>,
        external: &Mat<f64>,
        select: &Mat<f64>,
        names: SignalNames,
        timebase: Timebase,
        what: &str,
    ) -> Result<StateSpace> {
        let n = self.a.nrows();
        let r = external.ncols();
        let loop_gain = wiring * &self.d;
        let wc = wiring * &self.c;
        let mut rhs = Mat::zeros(wiring.nrows(), n + r);
        place(&mut rhs, 0, 0, &wc);
        place(&mut rhs, 0, n, external);
        let v = if crate::linalg::max_abs(&loop_gain) == 0.0 || rhs.nrows() == 0 {
            rhs
        } else {
            let lhs = identity(loop_gain.nrows()) - &loop_gain;
            solve(&lhs, &rhs, what)?
        };
        let vx = v.subcols(0, n).to_owned();
        let vr = v.subcols(n, r).to_owned();
        let a = &self.a + &self.b * &vx;
        let b = &self.b * &vr;
        let w_x = &self.c + &self.d * &vx;
        let c = select * &w_x;
        let d = select * (&self.d * &vr);
        StateSpace::with_names(a, b, c, d, names, timebase)
    }
}

/// Refuses a combined system of `n` states, `m` inputs and `p` outputs whose
/// matrices (and the products that fill them) would not fit beside what the process
/// holds.
fn check_combined(what: &str, n: usize, m: usize, p: usize) -> Result<()> {
    use crate::memory::{check_memory, dense_bytes};
    let bytes = dense_bytes(n, n)
        .saturating_mul(2)
        .saturating_add(dense_bytes(n, m))
        .saturating_add(dense_bytes(p, n));
    check_memory(format!("the {n}-state model of {what}"), bytes)
}
