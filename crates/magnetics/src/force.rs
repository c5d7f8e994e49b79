//! Forces and moments on the rotor by the lumped Maxwell stress (spec 1.4.3, 2.4), and
//! the magnetic co-energy for virtual-work checks.
//!
//! Each air gap pulls the rotor towards its pole face with `B^2 A / (2 mu0)` along the
//! gap normal `n`; its moment about the rotor reference point is `r x f` (`r` the gap's
//! lever). Normals and levers are those of the centred pose (small-motion model), which
//! makes the Maxwell-stress force exactly the generalized force `dW'/dq` of the
//! co-energy, since the gap length `g0 - n . (t + theta x r)` is linear in the pose.

use crate::error::{MagneticsError, Result};
use crate::material::{MU0, Material, SATURATION_BLEND};
use crate::network::MagneticNetwork;
use crate::pose::Pose;
use crate::solve::{Element, FluxSolution, PreparedNetwork};

/// A force component on the rotor; as a pose coordinate (for stiffness columns) Fx
/// stands for the translation x, Mx for the rotation rx, and so on.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum ForceComponent {
    /// Force along x, N (pose coordinate x, m).
    Fx,
    /// Force along y, N (pose coordinate y, m).
    Fy,
    /// Force along z, N (pose coordinate z, m).
    Fz,
    /// Moment about x, N m (pose coordinate rx, rad).
    Mx,
    /// Moment about y, N m (pose coordinate ry, rad).
    My,
    /// Moment about z, N m (pose coordinate rz, rad).
    Mz,
}

impl ForceComponent {
    /// All six, in the order of [`Wrench::to_array`] and [`crate::pose::POSE_COORDINATES`].
    pub const ALL: [ForceComponent; 6] = [
        ForceComponent::Fx,
        ForceComponent::Fy,
        ForceComponent::Fz,
        ForceComponent::Mx,
        ForceComponent::My,
        ForceComponent::Mz,
    ];

    /// Index 0..6 (fx, fy, fz, mx, my, mz), also the pose coordinate index.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Short name ("fx", .., "mz").
    pub fn name(self) -> &'static str {
        ["fx", "fy", "fz", "mx", "my", "mz"][self.index()]
    }

    /// Name of the matching pose coordinate ("x", .., "rz").
    pub fn coordinate_name(self) -> &'static str {
        crate::pose::POSE_COORDINATES[self.index()]
    }
}

/// Net force and moment on the rotor.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wrench {
    /// Force (fx, fy, fz), N.
    pub force: [f64; 3],
    /// Moment (mx, my, mz) about the rotor reference point, N m.
    pub moment: [f64; 3],
}

impl Wrench {
    /// The six components fx, fy, fz, mx, my, mz.
    pub fn to_array(&self) -> [f64; 6] {
        let [a, b, c] = self.force;
        let [d, e, f] = self.moment;
        [a, b, c, d, e, f]
    }

    /// One component.
    pub fn component(&self, c: ForceComponent) -> f64 {
        self.to_array()[c.index()]
    }

    fn from_array(a: [f64; 6]) -> Self {
        Self {
            force: [a[0], a[1], a[2]],
            moment: [a[3], a[4], a[5]],
        }
    }
}

impl PreparedNetwork {
    /// The wrench of a solution: sum over gaps of `Phi^2/(2 mu0 A) [n, r x n]`.
    /// Errors `Size` if the solution belongs to another network. Complexity O(n_gaps).
    pub fn wrench_of(&self, solution: &FluxSolution) -> Result<Wrench> {
        if solution.flux.len() != self.n_branches() {
            return Err(MagneticsError::Size {
                what: "flux solution".into(),
                found: solution.flux.len(),
                expected: self.n_branches(),
            });
        }
        Ok(Wrench::from_array(self.wrench_array(&solution.flux)))
    }

    pub(crate) fn wrench_array(&self, flux: &[f64]) -> [f64; 6] {
        let mut w = [0.0; 6];
        for &b in &self.gaps {
            if let Element::Gap { area, weights, .. } = &self.elements[b] {
                let p = flux[b] * flux[b] / (2.0 * MU0 * area);
                for (wi, ni) in w.iter_mut().zip(weights) {
                    *wi += p * ni;
                }
            }
        }
        w
    }

    /// Force and moment at `pose` for coil `currents` (A). Errors as [`Self::solve`].
    pub fn wrench(&self, pose: &Pose, currents: &[f64]) -> Result<Wrench> {
        let s = self.solve(pose, currents)?;
        Ok(Wrench::from_array(self.wrench_array(&s.flux)))
    }

    /// The nonlinear force map over a grid: `map[i][j]` is the wrench at `base` moved to
    /// `x = xs[i]`, `y = ys[j]` (m), for fixed coil `currents`. Errors at the first pose
    /// that fails (e.g. closes a gap). Complexity: `xs.len() * ys.len()` solves.
    pub fn force_map(
        &self,
        base: &Pose,
        xs: &[f64],
        ys: &[f64],
        currents: &[f64],
    ) -> Result<Vec<Vec<Wrench>>> {
        xs.iter()
            .map(|&x| {
                ys.iter()
                    .map(|&y| {
                        let mut p = *base;
                        p.translation[0] = x;
                        p.translation[1] = y;
                        self.wrench(&p, currents)
                    })
                    .collect()
            })
            .collect()
    }

    /// Magnetic co-energy `W'(q, I) = sum_b (F_b Phi_b - int_0^Phi_b h_b)`, J, with `F_b`
    /// the branch's sources (coil ampere-turns and magnet `H_c l`) and `h_b` its MMF drop.
    /// Its pose gradient at constant currents is the generalized force (virtual work);
    /// for saturating iron the integral uses adaptive Gauss-Legendre quadrature.
    pub fn coenergy(&self, pose: &Pose, currents: &[f64]) -> Result<f64> {
        let s = self.solve(pose, currents)?;
        let mut w = 0.0;
        for (b, el) in self.elements.iter().enumerate() {
            let phi = s.flux[b];
            match el {
                Element::Iron {
                    length,
                    area,
                    material,
                } => {
                    let bmax = phi / area;
                    w -= length * area * integrate_h(material, bmax);
                }
                Element::Fixed { source, .. } => {
                    w += source * phi - 0.5 * s.mmf_drop[b] * phi;
                }
                Element::Gap { .. } => w -= 0.5 * s.mmf_drop[b] * phi,
            }
        }
        for (k, links) in self.coil_links.iter().enumerate() {
            for &(b, t) in links {
                w += t * currents[k] * s.flux[b];
            }
        }
        Ok(w)
    }
}

/// `int_0^upper H(B) dB` for `material`, split at the kinks of its B-H law (where the
/// curvature of `H(B)` jumps) so that the adaptive quadrature on each piece cannot
/// step over a kink.
fn integrate_h(material: &Material, upper: f64) -> f64 {
    let mut knots: Vec<f64> = match material {
        Material::Linear { .. } => Vec::new(),
        Material::IdealSaturation { saturation, .. } => vec![
            saturation * (1.0 - SATURATION_BLEND),
            saturation * (1.0 + SATURATION_BLEND),
        ],
        Material::Curve(c) => c.points().map(|(_, b)| b).collect(),
        #[allow(
            unreachable_patterns,
            reason = "materials added later fall back to panels"
        )]
        _ => (1..256).map(|k| upper.abs() * k as f64 / 256.0).collect(),
    };
    let a = upper.abs();
    knots.retain(|&k| k > 0.0 && k < a);
    knots.push(a);
    knots.sort_by(f64::total_cmp);
    let sign = upper.signum();
    let mut lo = 0.0;
    let mut total = 0.0;
    for k in knots {
        total += integrate(|x| material.h_of_b(sign * x), lo, k);
        lo = k;
    }
    sign * total
}

/// `int_lower^upper f` (a smooth piece) by adaptive 4-point Gauss-Legendre (bisection until two halves agree
/// with the whole to 1e-15 relative; depth at most 40): B-H laws are only piecewise
/// smooth, and virtual-work differences need the co-energy to near machine precision.
fn integrate(f: impl Fn(f64) -> f64, lower: f64, upper: f64) -> f64 {
    fn gauss(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        const X: [f64; 4] = [
            -0.861_136_311_594_052_6,
            -0.339_981_043_584_856_3,
            0.339_981_043_584_856_3,
            0.861_136_311_594_052_6,
        ];
        const W: [f64; 4] = [
            0.347_854_845_137_453_9,
            0.652_145_154_862_546_1,
            0.652_145_154_862_546_1,
            0.347_854_845_137_453_9,
        ];
        let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
        h * X.iter().zip(W).map(|(x, w)| w * f(m + h * x)).sum::<f64>()
    }
    fn adapt(f: &impl Fn(f64) -> f64, a: f64, b: f64, whole: f64, tol: f64, depth: u32) -> f64 {
        let m = 0.5 * (a + b);
        let (l, r) = (gauss(f, a, m), gauss(f, m, b));
        if depth == 0 || (l + r - whole).abs() <= tol {
            l + r
        } else {
            adapt(f, a, m, l, 0.5 * tol, depth - 1) + adapt(f, m, b, r, 0.5 * tol, depth - 1)
        }
    }
    let whole = gauss(&f, lower, upper);
    let tol = 1e-15 * ((upper - lower) * f(upper)).abs().max(f64::MIN_POSITIVE);
    adapt(&f, lower, upper, whole, tol, 40)
}

/// Force and moment on the rotor of `net` at `pose` for coil `currents` (A).
pub fn wrench(net: &MagneticNetwork, pose: &Pose, currents: &[f64]) -> Result<Wrench> {
    PreparedNetwork::new(net)?.wrench(pose, currents)
}

/// The wrench of a flux solution of `net`.
pub fn wrench_of(net: &MagneticNetwork, solution: &FluxSolution) -> Result<Wrench> {
    PreparedNetwork::new(net)?.wrench_of(solution)
}

/// Magnetic co-energy of `net` at `pose` and `currents`, J (see [`PreparedNetwork::coenergy`]).
pub fn coenergy(net: &MagneticNetwork, pose: &Pose, currents: &[f64]) -> Result<f64> {
    PreparedNetwork::new(net)?.coenergy(pose, currents)
}
