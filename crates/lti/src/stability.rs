//! Stable, marginal or unstable: the verdict on computed eigenvalues, with a
//! stated tolerance instead of the sign of rounding noise.
//!
//! A computed eigenvalue of `A` is exact for a nearby matrix `A + E` with
//! `|E| ~ eps |A|` (backward stable QR), so a real part within a few hundred
//! `eps |A|` of zero carries no sign. Worse, a defective eigenvalue (the double
//! zero of a double integrator, a rigid-body mode, an undamped axis of a
//! levitated magnet) splits under that perturbation into a cluster of radius
//! about `sqrt(eps) |A|`, e.g. `+-4.6e-7` for the yaw axis of the LGMSS (|A| ~
//! 190 1/s): one member "unstable", the other "stable", both meaningless. The
//! *mean* of such a cluster is accurate to `eps |A|` again (it is the trace of
//! `A` on the cluster's invariant subspace divided by its dimension, which is
//! well conditioned).
//!
//! The rule, for a continuous-time `A` with scale `s` ([`StabilityTolerance`]):
//!
//! 1. eigenvalues closer than `cluster = sqrt(1000 eps) s` (about `4.7e-7 s`)
//!    to each other are grouped (single linkage); a group is judged by its mean;
//! 2. a group is [`Stability::Marginal`] when `|Re mean| <= boundary = 1000 eps s`
//!    (about `2.2e-13 s`), [`Stability::Stable`] below, [`Stability::Unstable`]
//!    above; every member gets its group's verdict;
//! 3. the system is unstable if any eigenvalue is, else marginal if any is, else
//!    stable.
//!
//! The scale `s` is the largest of the spectral radius and, where the matrix is
//! at hand, the Frobenius norm of the balanced matrix (what the eigensolver
//! actually works on). Clusters cover Jordan blocks of size 2 (double
//! integrators, rigid-body modes), whose splitting `sqrt(eps) s` is 30 times
//! inside the cluster radius; larger blocks (triple integrators) split by
//! `eps^(1/3) s` and are not recognized. Discrete-time systems use the same
//! rule on `|z| - 1` ([`classify_discrete`]), with `s >= 1`.
//!
//! ```
//! use ambkit_lti::stability::{Stability, StabilityTolerance, classify, overall};
//! use num_complex::Complex64;
//! // A double integrator beside a stable pole, as QR returns it: +-4.6e-7.
//! let values = [
//!     Complex64::new(4.6e-7, 0.0),
//!     Complex64::new(-4.6e-7, 0.0),
//!     Complex64::new(-188.7, 0.0),
//! ];
//! let tol = StabilityTolerance::for_eigenvalues(&values);
//! let verdicts = classify(&values, &tol);
//! assert_eq!(verdicts, [Stability::Marginal, Stability::Marginal, Stability::Stable]);
//! assert_eq!(overall(&verdicts), Stability::Marginal);
//! ```

use faer::Mat;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// The factor `c` of the tolerances: `boundary = c eps s`, `cluster = sqrt(c eps) s`.
pub const TOLERANCE_FACTOR: f64 = 1e3;

/// The verdict on one eigenvalue (or a whole system).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Stability {
    /// Decaying: real part below `-boundary` (`|z| < 1 - boundary` in discrete time).
    Stable,
    /// On the stability boundary within the tolerance (undamped oscillation,
    /// integrator, rigid-body mode): neither decays nor grows measurably.
    Marginal,
    /// Growing: real part above `+boundary` (`|z| > 1 + boundary`).
    Unstable,
}

impl Stability {
    /// `"stable"`, `"marginal"` or `"unstable"`.
    pub fn label(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Marginal => "marginal",
            Stability::Unstable => "unstable",
        }
    }

    /// True for [`Stability::Stable`] only.
    pub fn is_stable(self) -> bool {
        self == Stability::Stable
    }
}

impl std::fmt::Display for Stability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// The tolerances of a verdict (see the module docs), all in the units of the
/// eigenvalues (1/s in continuous time, dimensionless for `|z|`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StabilityTolerance {
    /// The scale `s`: the largest of the spectral radius and the balanced
    /// matrix's Frobenius norm (at least 1 in discrete time).
    pub scale: f64,
    /// `|Re| <= boundary` (or `||z| - 1| <= boundary`) is marginal:
    /// `1000 eps s`.
    pub boundary: f64,
    /// Eigenvalues closer than this form one group, judged by its mean:
    /// `sqrt(1000 eps) s`.
    pub cluster: f64,
}

impl StabilityTolerance {
    /// The tolerances for the scale `scale` (negative or non-finite taken as 0).
    pub fn from_scale(scale: f64) -> Self {
        let s = if scale.is_finite() {
            scale.max(0.0)
        } else {
            0.0
        };
        Self {
            scale: s,
            boundary: TOLERANCE_FACTOR * f64::EPSILON * s,
            cluster: (TOLERANCE_FACTOR * f64::EPSILON).sqrt() * s,
        }
    }

    /// The tolerances scaled to the spectral radius of `values` (when the
    /// matrix is not at hand).
    pub fn for_eigenvalues(values: &[Complex64]) -> Self {
        Self::from_scale(spectral_radius(values))
    }

    /// The tolerances for the eigenvalues `values` of `a`: the scale is the
    /// larger of their spectral radius and the Frobenius norm of the balanced
    /// `a` ([`crate::balance`]). Cost O(n^2).
    pub fn for_matrix(a: &Mat<f64>, values: &[Complex64]) -> Self {
        let norm = if a.nrows() == a.ncols() && a.nrows() > 0 {
            crate::balance::balance(a).balanced.norm_l2()
        } else {
            0.0
        };
        Self::from_scale(spectral_radius(values).max(norm))
    }

    /// The tolerances for a discrete-time system: as [`Self::for_matrix`] (or
    /// [`Self::for_eigenvalues`] without a matrix), with the scale at least 1,
    /// the size of the unit circle.
    pub fn discrete(a: Option<&Mat<f64>>, values: &[Complex64]) -> Self {
        let base = match a {
            Some(a) => Self::for_matrix(a, values),
            None => Self::for_eigenvalues(values),
        };
        Self::from_scale(base.scale.max(1.0))
    }
}

/// The largest `|lambda|` (0 for none; non-finite values ignored).
pub fn spectral_radius(values: &[Complex64]) -> f64 {
    values
        .iter()
        .map(|v| v.norm())
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

/// The verdict on each continuous-time eigenvalue (same order as `values`);
/// see the module docs for the rule. Cost O(n log n) plus O(k^2) for k
/// eigenvalues within `cluster` in real part of each other.
pub fn classify(values: &[Complex64], tol: &StabilityTolerance) -> Vec<Stability> {
    classify_by(values, tol, |v| v.re)
}

/// The verdict on each discrete-time eigenvalue: the rule of [`classify`]
/// applied to `|z| - 1` of each group's mean.
pub fn classify_discrete(values: &[Complex64], tol: &StabilityTolerance) -> Vec<Stability> {
    classify_by(values, tol, |v| v.norm() - 1.0)
}

/// The system's verdict: unstable if any entry is, else marginal if any is,
/// else stable (also for no eigenvalues).
pub fn overall(verdicts: &[Stability]) -> Stability {
    verdicts.iter().copied().max().unwrap_or(Stability::Stable)
}

fn classify_by(
    values: &[Complex64],
    tol: &StabilityTolerance,
    excess: impl Fn(Complex64) -> f64,
) -> Vec<Stability> {
    let n = values.len();
    // Single-linkage groups by union-find over pairs closer than `cluster`,
    // found by a sweep over the values sorted by real part.
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut order: Vec<usize> = (0..n).filter(|&i| values[i].is_finite()).collect();
    order.sort_by(|&a, &b| values[a].re.total_cmp(&values[b].re));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if values[j].re - values[i].re > tol.cluster {
                break;
            }
            if (values[j] - values[i]).norm() <= tol.cluster {
                let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                if ri != rj {
                    parent[ri.max(rj)] = ri.min(rj);
                }
            }
        }
    }
    let mut sum = vec![Complex64::new(0.0, 0.0); n];
    let mut count = vec![0usize; n];
    for (i, &v) in values.iter().enumerate() {
        let r = root(&mut parent, i);
        sum[r] += v;
        count[r] += 1;
    }
    (0..n)
        .map(|i| {
            let r = root(&mut parent, i);
            let mean = sum[r] / count[r] as f64;
            let e = excess(mean);
            if !e.is_finite() || e > tol.boundary {
                Stability::Unstable
            } else if e < -tol.boundary {
                Stability::Stable
            } else {
                Stability::Marginal
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex64 {
        Complex64::new(re, im)
    }

    /// The LGMSS open loop at yaw 30 deg as computed: a split double zero, an
    /// undamped pair with a rounding-level real part, saddle pairs.
    #[test]
    fn lgmss_like_spectrum_is_marginal() {
        let values = [
            c(188.68, 0.0),
            c(-188.68, 0.0),
            c(4.59377e-7, 0.0),
            c(-4.59377e-7, 0.0),
            c(8.88178e-16, 11.6003),
            c(8.88178e-16, -11.6003),
            c(-3.3e-21, 2.78831e-7),
            c(-3.3e-21, -2.78831e-7),
        ];
        let tol = StabilityTolerance::for_eigenvalues(&values);
        let v = classify(&values, &tol);
        use Stability::*;
        assert_eq!(
            v,
            [
                Unstable, Stable, Marginal, Marginal, Marginal, Marginal, Marginal, Marginal
            ]
        );
        assert_eq!(overall(&v), Unstable);
        assert_eq!(overall(&v[1..]), Marginal);
        assert_eq!(overall(&[]), Stable);
    }

    /// A repeated stable pair (isotropic planes) stays stable; an exact zero is
    /// marginal even at zero scale; a small but real growth rate is unstable.
    #[test]
    fn repeated_pairs_zero_and_slow_growth() {
        let values = [c(-5.0, 100.0), c(-5.0, 100.0 + 1e-12), c(0.0, 0.0)];
        let tol = StabilityTolerance::for_eigenvalues(&values);
        assert_eq!(
            classify(&values, &tol),
            [Stability::Stable, Stability::Stable, Stability::Marginal]
        );
        let zero = StabilityTolerance::from_scale(0.0);
        assert_eq!(classify(&[c(0.0, 0.0)], &zero), [Stability::Marginal]);
        // 1e-6 1/s against a scale of 100: far above 2.2e-11, and apart from -1e-6
        // by more than the 4.7e-5 cluster radius? No: 2e-6 < 4.7e-5, so the pair
        // is a group with mean 0. Alone it is unstable.
        let slow = [c(1e-6, 0.0), c(-100.0, 0.0)];
        let t = StabilityTolerance::for_eigenvalues(&slow);
        assert_eq!(classify(&slow, &t)[0], Stability::Unstable);
    }

    #[test]
    fn discrete_unit_circle() {
        let values = [
            c(1.0 + 1e-9, 0.0),
            c(1.0 - 1e-9, 0.0),
            c(0.5, 0.2),
            c(1.2, 0.0),
        ];
        let tol = StabilityTolerance::discrete(None, &values);
        assert_eq!(
            classify_discrete(&values, &tol),
            [
                Stability::Marginal,
                Stability::Marginal,
                Stability::Stable,
                Stability::Unstable
            ]
        );
    }
}
