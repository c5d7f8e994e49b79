//! The state-space representation `x' = A x + B u`, `y = C x + D u`.

use faer::Mat;

use crate::error::{LtiError, Result};
use crate::names::SignalNames;

/// Whether a system evolves in continuous time or at a fixed sample interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Timebase {
    /// `x'(t) = A x(t) + B u(t)`.
    Continuous,
    /// `x[k+1] = A x[k] + B u[k]`, with the sample interval in seconds.
    Discrete {
        /// Sample interval, s.
        sample_time: f64,
    },
}

impl std::fmt::Display for Timebase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Timebase::Continuous => write!(f, "continuous"),
            Timebase::Discrete { sample_time } => write!(f, "discrete (Ts = {sample_time} s)"),
        }
    }
}

/// A linear time-invariant system in state-space form.
///
/// `A` is n x n, `B` n x m, `C` p x n and `D` p x m. The constructor checks the
/// shapes and that every entry is finite, so every `StateSpace` in existence is
/// well formed.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
    names: SignalNames,
    timebase: Timebase,
}

impl StateSpace {
    /// A continuous-time system with default signal names.
    ///
    /// Errors if the shapes are inconsistent or an entry is not finite.
    pub fn new(a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>) -> Result<Self> {
        let names = SignalNames::numbered(b.ncols(), c.nrows(), a.nrows());
        Self::with_names(a, b, c, d, names, Timebase::Continuous)
    }

    /// A system with the given names and timebase.
    pub fn with_names(
        a: Mat<f64>,
        b: Mat<f64>,
        c: Mat<f64>,
        d: Mat<f64>,
        names: SignalNames,
        timebase: Timebase,
    ) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(dim("A", &a, format!("square; A has {n} rows")));
        }
        if b.nrows() != n {
            return Err(dim("B", &b, format!("{n} rows (one per state of A)")));
        }
        let m = b.ncols();
        if c.ncols() != n {
            return Err(dim("C", &c, format!("{n} columns (one per state of A)")));
        }
        let p = c.nrows();
        if d.nrows() != p || d.ncols() != m {
            return Err(dim(
                "D",
                &d,
                format!("{p}x{m} (outputs of C x inputs of B)"),
            ));
        }
        for (name, mat) in [("A", &a), ("B", &b), ("C", &c), ("D", &d)] {
            check_finite(name, mat)?;
        }
        if let Timebase::Discrete { sample_time } = timebase {
            if !(sample_time.is_finite() && sample_time > 0.0) {
                return Err(LtiError::OutOfRange {
                    name: "sample time",
                    value: sample_time,
                    valid: "a finite positive number of seconds".into(),
                });
            }
        }
        names.check(m, p, n)?;
        Ok(Self {
            a,
            b,
            c,
            d,
            names,
            timebase,
        })
    }

    /// A system with only a dynamics matrix: no inputs, no outputs.
    pub fn from_a(a: Mat<f64>) -> Result<Self> {
        let n = a.nrows();
        Self::new(a, Mat::zeros(n, 0), Mat::zeros(0, n), Mat::zeros(0, 0))
    }

    /// A static gain `y = D u` with no states.
    pub fn static_gain(d: Mat<f64>) -> Result<Self> {
        let (p, m) = (d.nrows(), d.ncols());
        Self::new(Mat::zeros(0, 0), Mat::zeros(0, m), Mat::zeros(p, 0), d)
    }

    /// Dynamics matrix `A` (n x n).
    pub fn a(&self) -> &Mat<f64> {
        &self.a
    }
    /// Input matrix `B` (n x m).
    pub fn b(&self) -> &Mat<f64> {
        &self.b
    }
    /// Output matrix `C` (p x n).
    pub fn c(&self) -> &Mat<f64> {
        &self.c
    }
    /// Feedthrough matrix `D` (p x m).
    pub fn d(&self) -> &Mat<f64> {
        &self.d
    }
    /// Signal names.
    pub fn names(&self) -> &SignalNames {
        &self.names
    }
    /// Continuous or discrete.
    pub fn timebase(&self) -> Timebase {
        self.timebase
    }
    /// Number of states n.
    pub fn states(&self) -> usize {
        self.a.nrows()
    }
    /// Number of inputs m.
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }
    /// Number of outputs p.
    pub fn outputs(&self) -> usize {
        self.c.nrows()
    }
    /// True for one input and one output.
    pub fn is_siso(&self) -> bool {
        self.inputs() == 1 && self.outputs() == 1
    }

    /// The same system with other signal names (checked against the sizes).
    pub fn renamed(mut self, names: SignalNames) -> Result<Self> {
        names.check(self.inputs(), self.outputs(), self.states())?;
        self.names = names;
        Ok(self)
    }

    /// The same matrices on another timebase (used by discretization).
    pub fn with_timebase(mut self, timebase: Timebase) -> Self {
        self.timebase = timebase;
        self
    }

    /// Splits into `(A, B, C, D, names, timebase)`.
    pub fn into_parts(
        self,
    ) -> (
        Mat<f64>,
        Mat<f64>,
        Mat<f64>,
        Mat<f64>,
        SignalNames,
        Timebase,
    ) {
        (self.a, self.b, self.c, self.d, self.names, self.timebase)
    }

    /// The similarity transform `w = T x`: `(T A T^-1, T B, C T^-1, D)`, given `T`
    /// and its inverse. Eigenvalues and the transfer function are unchanged.
    pub fn transformed(&self, t: &Mat<f64>, t_inv: &Mat<f64>) -> Result<Self> {
        let n = self.states();
        if t.nrows() != n || t.ncols() != n {
            return Err(dim("T", t, format!("{n}x{n}")));
        }
        if t_inv.nrows() != n || t_inv.ncols() != n {
            return Err(dim("T^-1", t_inv, format!("{n}x{n}")));
        }
        let a = t * &self.a * t_inv;
        let b = t * &self.b;
        let c = &self.c * t_inv;
        Self::with_names(a, b, c, self.d.clone(), self.names.clone(), self.timebase)
    }
}

fn dim(name: &'static str, m: &Mat<f64>, expected: String) -> LtiError {
    LtiError::Dimension {
        name,
        rows: m.nrows(),
        cols: m.ncols(),
        expected,
    }
}

/// Errors on the first NaN or infinite entry of `m`.
pub(crate) fn check_finite(name: &'static str, m: &Mat<f64>) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(LtiError::NonFinite {
                    name,
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Builds a matrix from rows (test and example convenience).
///
/// Errors if the rows have different lengths.
pub fn mat_from_rows(rows: &[Vec<f64>]) -> Result<Mat<f64>> {
    let nrows = rows.len();
    let ncols = rows.first().map_or(0, Vec::len);
    if let Some((i, r)) = rows.iter().enumerate().find(|(_, r)| r.len() != ncols) {
        return Err(LtiError::Invalid(format!(
            "row {i} has {} entries, row 0 has {ncols}",
            r.len()
        )));
    }
    Ok(Mat::from_fn(nrows, ncols, |i, j| rows[i][j]))
}

/// The rows of a matrix as nested vectors (for serialization).
pub fn mat_to_rows(m: &Mat<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Errors on the first NaN or infinite entry of a coefficient list.
pub(crate) fn check_finite_slice(name: &'static str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(LtiError::NonFinite {
            name,
            row: 0,
            col: i,
            value: v[i],
        }),
        None => Ok(()),
    }
}
