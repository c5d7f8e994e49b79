//! Solving a magnetic network for its fluxes at a rotor pose and coil currents
//! (spec 2.10 step 9).
//!
//! ambkit solves for loop fluxes `phi` (one per independent loop of
//! [`crate::equations`]), with branch fluxes `Phi = M^T phi` (`M` the loop-branch
//! matrix), so conservation of flux holds exactly by construction. The loop MMF
//! balance is `M h(M^T phi, q) = M F(I)`, with `h_b` the MMF drop `H_b l_b` of branch
//! `b` and `F_b` its sources (coil ampere-turns, magnet `H_c l`).
//!
//! - linear networks: `h = diag(R(q)) Phi`, so `J phi = M F` with
//!   `J = M diag(R) M^T` symmetric positive definite; one LU factorization;
//! - saturating iron (any material with `!is_linear()`): damped Newton on the
//!   residual with the tangent `J = M diag(dh/dPhi) M^T`, started from the
//!   initial-permeability solution; non-convergence is an error carrying the residual.
//!
//! Complexity per pose: O(n_b k^2 + n_l^3) with `k` the number of loops through a
//! branch; n_l is small (about n_gaps), so a solve costs microseconds.

use faer::Mat;
use faer::linalg::solvers::{PartialPivLu, SolveCore};

use crate::equations::{NetworkEquations, derive_equations};
use crate::error::{MagneticsError, Result};
use crate::material::{MU0, Material};
use crate::network::{AirGap, BranchId, BranchKind, MagneticNetwork};
use crate::pose::Pose;

/// Length of `gap` at `pose`: `g0 - n . (t + theta x r)`, m.
pub(crate) fn gap_length(gap: &AirGap, pose: &Pose) -> f64 {
    let d = pose.displacement(gap.lever);
    gap.length - (gap.normal[0] * d[0] + gap.normal[1] * d[1] + gap.normal[2] * d[2])
}

/// Generalized force directions of a gap: `[n, r x n]`, so that `dg/dq_j = -w_j` and
/// the gap's force and moment are `B^2 A/(2 mu0) w`.
pub(crate) fn gap_weights(gap: &AirGap) -> [f64; 6] {
    let [nx, ny, nz] = gap.normal;
    let [rx, ry, rz] = gap.lever;
    [
        nx,
        ny,
        nz,
        ry * nz - rz * ny,
        rz * nx - rx * nz,
        rx * ny - ry * nx,
    ]
}

/// A branch as the solver sees it.
#[derive(Debug, Clone)]
pub(crate) enum Element {
    /// An air gap; reluctance `g(q)/(mu0 A)`.
    Gap {
        area: f64,
        nominal: f64,
        gap: AirGap,
        weights: [f64; 6],
    },
    /// A fixed linear reluctance (linear iron, leakage, magnet) with a constant MMF source.
    Fixed { reluctance: f64, source: f64 },
    /// Saturating iron: `h = l H(Phi/A)`.
    Iron {
        length: f64,
        area: f64,
        material: Material,
    },
}

/// Settings of the saturating-iron Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Maximum Newton iterations (each may halve its step up to 40 times).
    pub max_iterations: usize,
    /// Convergence when the largest loop MMF residual is below
    /// `tolerance * max(1 A, largest loop MMF source)`.
    pub tolerance: f64,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            tolerance: 1e-12,
        }
    }
}

/// The fluxes of a network at a pose and coil currents.
#[derive(Debug, Clone, PartialEq)]
pub struct FluxSolution {
    /// The pose solved at.
    pub pose: Pose,
    /// The coil currents, A (one per coil).
    pub currents: Vec<f64>,
    /// Branch fluxes Phi_b, Wb, positive from the branch's `from` to its `to` node.
    pub flux: Vec<f64>,
    /// Branch flux densities B_b = Phi_b / A_b, T (for a leakage permeance, which has no
    /// area, this is its flux in Wb).
    pub flux_density: Vec<f64>,
    /// MMF drop `H_b l_b` across each branch, A (excluding a magnet's own `H_c l` source).
    pub mmf_drop: Vec<f64>,
    /// The air-gap lengths at the pose, m, in branch order.
    pub gap_lengths: Vec<(BranchId, f64)>,
    /// Loop fluxes, Wb (one per loop of [`crate::equations::NetworkEquations::loops`]).
    pub loop_flux: Vec<f64>,
    /// Newton iterations spent (0 for a linear network, solved directly).
    pub iterations: usize,
}

impl FluxSolution {
    /// Flux density of each air gap, T, in branch order.
    pub fn gap_flux_density(&self) -> Vec<(BranchId, f64)> {
        self.gap_lengths
            .iter()
            .map(|&(id, _)| (id, self.flux_density[id.0]))
            .collect()
    }
}

/// The factorized tangent `J = M diag(dh/dPhi) M^T` at a solution.
pub(crate) struct Tangent {
    pub(crate) lu: PartialPivLu<f64>,
}

/// A network with its topology derived once, for many poses and currents
/// (force maps, linearizations, sweeps).
#[derive(Debug, Clone)]
pub struct PreparedNetwork {
    pub(crate) equations: NetworkEquations,
    pub(crate) names: Vec<String>,
    pub(crate) elements: Vec<Element>,
    /// Area used for flux density (1 m^2 for leakage).
    pub(crate) area: Vec<f64>,
    /// Loop -> (branch, sign).
    pub(crate) loops: Vec<Vec<(usize, f64)>>,
    /// Branch -> (loop, sign).
    pub(crate) branch_loops: Vec<Vec<(usize, f64)>>,
    /// Coil -> (branch, turns * sense).
    pub(crate) coil_links: Vec<Vec<(usize, f64)>>,
    /// Indices of the air-gap branches.
    pub(crate) gaps: Vec<usize>,
    linear: bool,
    options: NewtonOptions,
}

impl PreparedNetwork {
    /// Derives the equations of `net` (see [`derive_equations`] for the topology errors).
    /// Complexity: O(n_nodes + n_b d), done once.
    pub fn new(net: &MagneticNetwork) -> Result<Self> {
        let equations = derive_equations(net)?;
        let n_b = net.branches().len();
        let mut elements = Vec::with_capacity(n_b);
        let mut area = Vec::with_capacity(n_b);
        let mut gaps = Vec::new();
        let mut linear = true;
        for (b, br) in net.branches().iter().enumerate() {
            let (el, a) = match &br.kind {
                BranchKind::AirGap(g) => {
                    gaps.push(b);
                    (
                        Element::Gap {
                            area: g.area,
                            nominal: g.length,
                            gap: g.clone(),
                            weights: gap_weights(g),
                        },
                        g.area,
                    )
                }
                BranchKind::Iron(i) if i.material.is_linear() => (
                    Element::Fixed {
                        reluctance: i.length * i.material.dh_db(0.0) / i.area,
                        source: 0.0,
                    },
                    i.area,
                ),
                BranchKind::Iron(i) => {
                    linear = false;
                    (
                        Element::Iron {
                            length: i.length,
                            area: i.area,
                            material: i.material.clone(),
                        },
                        i.area,
                    )
                }
                BranchKind::Leakage { permeance } => (
                    Element::Fixed {
                        reluctance: 1.0 / permeance,
                        source: 0.0,
                    },
                    1.0,
                ),
                BranchKind::Magnet(m) => (
                    Element::Fixed {
                        reluctance: m.length / (MU0 * m.recoil_permeability * m.area),
                        source: m.coercivity * m.length,
                    },
                    m.area,
                ),
            };
            elements.push(el);
            area.push(a);
        }
        let loops: Vec<Vec<(usize, f64)>> = equations
            .loops
            .iter()
            .map(|l| l.branches.iter().map(|&(b, s)| (b.0, s)).collect())
            .collect();
        let mut branch_loops = vec![Vec::new(); n_b];
        for (l, lp) in loops.iter().enumerate() {
            for &(b, s) in lp {
                branch_loops[b].push((l, s));
            }
        }
        let coil_links = net
            .coils()
            .iter()
            .map(|c| c.links.iter().map(|&(b, s)| (b.0, s * c.turns)).collect())
            .collect();
        Ok(Self {
            equations,
            names: net.branches().iter().map(|b| b.name.clone()).collect(),
            elements,
            area,
            loops,
            branch_loops,
            coil_links,
            gaps,
            linear,
            options: NewtonOptions::default(),
        })
    }

    /// The same network with other Newton settings.
    pub fn with_newton_options(mut self, options: NewtonOptions) -> Self {
        self.options = options;
        self
    }

    /// The derived equations.
    pub fn equations(&self) -> &NetworkEquations {
        &self.equations
    }

    /// Number of coils (the length of a current vector).
    pub fn n_coils(&self) -> usize {
        self.coil_links.len()
    }

    /// Number of branches.
    pub fn n_branches(&self) -> usize {
        self.elements.len()
    }

    /// True when no branch saturates (one factorization per pose).
    pub fn is_linear(&self) -> bool {
        self.linear
    }

    /// Solves for the fluxes at `pose` with coil `currents` (A, one per coil).
    /// Errors: `Size`, `GapClosed`, `Singular`, `NoConvergence`.
    pub fn solve(&self, pose: &Pose, currents: &[f64]) -> Result<FluxSolution> {
        self.solve_with_tangent(pose, currents).map(|(s, _)| s)
    }

    /// Solves and also returns the factorized tangent (for linearization).
    pub(crate) fn solve_with_tangent(
        &self,
        pose: &Pose,
        currents: &[f64],
    ) -> Result<(FluxSolution, Tangent)> {
        if currents.len() != self.n_coils() {
            return Err(MagneticsError::Size {
                what: "coil currents".into(),
                found: currents.len(),
                expected: self.n_coils(),
            });
        }
        let n_b = self.n_branches();
        let n_l = self.loops.len();
        // Gap lengths at the pose; gap reluctances.
        let mut gap_lengths = Vec::with_capacity(self.gaps.len());
        let mut reluctance = vec![0.0; n_b];
        let mut source = vec![0.0; n_b];
        for (b, el) in self.elements.iter().enumerate() {
            match el {
                Element::Gap {
                    area, nominal, gap, ..
                } => {
                    let len = gap_length(gap, pose);
                    if len.is_nan() || len < crate::network::MIN_GAP {
                        return Err(MagneticsError::GapClosed {
                            gap: self.names[b].clone(),
                            length: len,
                            nominal: *nominal,
                        });
                    }
                    gap_lengths.push((BranchId(b), len));
                    reluctance[b] = len / (MU0 * area);
                }
                Element::Fixed {
                    reluctance: r,
                    source: s,
                } => {
                    reluctance[b] = *r;
                    source[b] = *s;
                }
                Element::Iron {
                    length,
                    area,
                    material,
                } => reluctance[b] = length * material.dh_db(0.0) / area,
            }
        }
        for (k, links) in self.coil_links.iter().enumerate() {
            for &(b, t) in links {
                source[b] += t * currents[k];
            }
        }
        let mut rhs = Mat::<f64>::zeros(n_l, 1);
        for (l, lp) in self.loops.iter().enumerate() {
            rhs[(l, 0)] = lp.iter().map(|&(b, s)| s * source[b]).sum::<f64>();
        }
        let mut tangent = self.factor(&reluctance)?;
        let mut phi = rhs.clone();
        tangent
            .lu
            .solve_in_place_with_conj(faer::Conj::No, phi.as_mut());
        self.check_finite(&phi)?;
        let mut flux = vec![0.0; n_b];
        self.branch_flux(&phi, &mut flux);
        let mut iterations = 0;
        let mut drop = vec![0.0; n_b];
        if !self.linear {
            let scale = (0..n_l).map(|l| rhs[(l, 0)].abs()).fold(1.0, f64::max);
            let tol = self.options.tolerance * scale;
            let mut residual = Mat::<f64>::zeros(n_l, 1);
            let mut norm = self.residual(&flux, &reluctance, &rhs, &mut drop, &mut residual);
            let mut trial_phi = phi.clone();
            let mut trial_flux = flux.clone();
            let mut trial_res = residual.clone();
            while norm > tol {
                if iterations >= self.options.max_iterations {
                    return Err(MagneticsError::NoConvergence {
                        iterations,
                        residual: norm,
                    });
                }
                iterations += 1;
                self.tangent_reluctance(&flux, &mut reluctance);
                tangent = self.factor(&reluctance)?;
                let mut step = residual.clone();
                tangent
                    .lu
                    .solve_in_place_with_conj(faer::Conj::No, step.as_mut());
                self.check_finite(&step)?;
                let mut alpha = 1.0;
                let mut accepted = false;
                for _ in 0..40 {
                    for l in 0..n_l {
                        trial_phi[(l, 0)] = phi[(l, 0)] - alpha * step[(l, 0)];
                    }
                    self.branch_flux(&trial_phi, &mut trial_flux);
                    let trial_norm =
                        self.residual(&trial_flux, &reluctance, &rhs, &mut drop, &mut trial_res);
                    if trial_norm < norm * (1.0 - 1e-4 * alpha) || trial_norm <= tol {
                        std::mem::swap(&mut phi, &mut trial_phi);
                        std::mem::swap(&mut flux, &mut trial_flux);
                        std::mem::swap(&mut residual, &mut trial_res);
                        norm = trial_norm;
                        accepted = true;
                        break;
                    }
                    alpha *= 0.5;
                }
                if !accepted {
                    return Err(MagneticsError::NoConvergence {
                        iterations,
                        residual: norm,
                    });
                }
            }
            // The tangent at the converged point, for linearization and inductance.
            self.tangent_reluctance(&flux, &mut reluctance);
            tangent = self.factor(&reluctance)?;
            // `drop` holds the last trial evaluation; recompute at the accepted fluxes
            // (gap and fixed entries of `reluctance` are untouched by the tangent).
            self.drops_with(&flux, &reluctance, &mut drop);
        } else {
            for b in 0..n_b {
                drop[b] = reluctance[b] * flux[b];
            }
        }
        let flux_density = flux
            .iter()
            .zip(&self.area)
            .map(|(phi, a)| phi / a)
            .collect();
        let solution = FluxSolution {
            pose: *pose,
            currents: currents.to_vec(),
            flux,
            flux_density,
            mmf_drop: drop,
            gap_lengths,
            loop_flux: (0..n_l).map(|l| phi[(l, 0)]).collect(),
            iterations,
        };
        Ok((solution, tangent))
    }

    /// `Phi = M^T phi`.
    fn branch_flux(&self, phi: &Mat<f64>, flux: &mut [f64]) {
        for (b, f) in flux.iter_mut().enumerate() {
            *f = self.branch_loops[b]
                .iter()
                .map(|&(l, s)| s * phi[(l, 0)])
                .sum();
        }
    }

    /// MMF drops `h_b(Phi_b)` of all branches; `reluctance` must hold the gap and fixed
    /// reluctances at the pose (saturating iron is evaluated from its B-H law).
    fn drops_with(&self, flux: &[f64], reluctance: &[f64], drop: &mut [f64]) {
        for (b, el) in self.elements.iter().enumerate() {
            drop[b] = match el {
                Element::Iron {
                    length,
                    area,
                    material,
                } => length * material.h_of_b(flux[b] / area),
                _ => reluctance[b] * flux[b],
            };
        }
    }

    /// Residual `M h(Phi) - M F`, returns its infinity norm.
    fn residual(
        &self,
        flux: &[f64],
        reluctance: &[f64],
        rhs: &Mat<f64>,
        drop: &mut [f64],
        out: &mut Mat<f64>,
    ) -> f64 {
        self.drops_with(flux, reluctance, drop);
        let mut norm = 0.0_f64;
        for (l, lp) in self.loops.iter().enumerate() {
            let r = lp.iter().map(|&(b, s)| s * drop[b]).sum::<f64>() - rhs[(l, 0)];
            out[(l, 0)] = r;
            norm = norm.max(r.abs());
        }
        norm
    }

    /// Replaces the saturating-iron entries of `reluctance` by their tangent dh/dPhi.
    fn tangent_reluctance(&self, flux: &[f64], reluctance: &mut [f64]) {
        for (b, el) in self.elements.iter().enumerate() {
            if let Element::Iron {
                length,
                area,
                material,
            } = el
            {
                reluctance[b] = length * material.dh_db(flux[b] / area) / area;
            }
        }
    }

    /// Builds and factors `J = M diag(r) M^T`.
    fn factor(&self, reluctance: &[f64]) -> Result<Tangent> {
        let n_l = self.loops.len();
        let mut j = Mat::<f64>::zeros(n_l, n_l);
        for (b, bl) in self.branch_loops.iter().enumerate() {
            let r = reluctance[b];
            for &(l1, s1) in bl {
                for &(l2, s2) in bl {
                    j[(l1, l2)] += s1 * s2 * r;
                }
            }
        }
        let largest = (0..n_l).map(|l| j[(l, l)].abs()).fold(0.0, f64::max);
        for l in 0..n_l {
            let d = j[(l, l)];
            if !(d.is_finite() && d > 1e-14 * largest) {
                let names: Vec<&str> = self.loops[l]
                    .iter()
                    .map(|&(b, _)| self.names[b].as_str())
                    .collect();
                return Err(MagneticsError::Singular(format!(
                    "the loop through {} has reluctance {d:.3e} A/Wb (zero, negative or not finite); \
                     every closed flux path needs a gap or iron of finite permeability",
                    names.join(", ")
                )));
            }
        }
        Ok(Tangent {
            lu: j.partial_piv_lu(),
        })
    }

    fn check_finite(&self, m: &Mat<f64>) -> Result<()> {
        for l in 0..m.nrows() {
            for c in 0..m.ncols() {
                if !m[(l, c)].is_finite() {
                    return Err(MagneticsError::Singular(
                        "the loop equations have no finite solution".into(),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Solves `net` at `pose` for coil `currents` (A, one per coil): branch fluxes, flux
/// densities, gap lengths, MMF drops (see [`PreparedNetwork::solve`]; prepare the network
/// once when solving many poses).
pub fn solve_fluxes(net: &MagneticNetwork, pose: &Pose, currents: &[f64]) -> Result<FluxSolution> {
    PreparedNetwork::new(net)?.solve(pose, currents)
}
