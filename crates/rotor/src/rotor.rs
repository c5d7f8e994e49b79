//! The assembled rotor: elements, nodes and the global matrices.

use faer::Mat;

use crate::banded::Csr;
use crate::element::{DOFS_PER_NODE, ElementId, ElementKind, NodeId, RotorElement};
use crate::error::{Result, RotorError};
use crate::lumped::{Constraint, DiskElement, PointMass, Support};
use crate::shaft::ShaftElement;

/// A rotor: shaft elements chained from node 0, lumped disks and point masses,
/// supports, constraints and any user elements.
///
/// Build it with [`Rotor::builder`] or [`Rotor::new`]; every element is checked when
/// the rotor is built.
#[derive(Debug)]
pub struct Rotor {
    shaft: Vec<ShaftElement>,
    disks: Vec<DiskElement>,
    point_masses: Vec<PointMass>,
    supports: Vec<Support>,
    constraints: Vec<Constraint>,
    custom: Vec<Box<dyn RotorElement>>,
    positions: Vec<f64>,
}

/// The most shaft elements a rotor may have: 100 000 elements are 400 004 DOFs,
/// far beyond any dense analysis (a rotor model needs tens to hundreds), and a
/// bound that keeps a mistyped `elements = 1e9` from allocating gigabytes before
/// any analysis can refuse it.
pub const MAX_SHAFT_ELEMENTS: usize = 100_000;

/// The fastest spin speed an analysis accepts, rad/s (about 95 million rpm). No rotor
/// survives it (a 1 mm journal would run at 10 km/s, five times the burst speed of
/// the strongest steels), while a speed of 1e308 rad/s overflows the gyroscopic terms
/// and 1e12 rad/s leaves the damping below the eigensolver's rounding, so that a
/// stability verdict would be noise.
pub const MAX_SPEED: f64 = 1e7;

/// Collects the elements of a [`Rotor`].
#[derive(Debug, Default)]
pub struct RotorBuilder {
    shaft: Vec<ShaftElement>,
    disks: Vec<DiskElement>,
    point_masses: Vec<PointMass>,
    supports: Vec<Support>,
    constraints: Vec<Constraint>,
    custom: Vec<Box<dyn RotorElement>>,
}

impl RotorBuilder {
    /// Appends shaft elements; each is placed after the previous one (the first at node 0),
    /// overriding its `node` field.
    pub fn shaft(mut self, elements: impl IntoIterator<Item = ShaftElement>) -> Self {
        for mut e in elements {
            e.node = NodeId(self.shaft.len());
            self.shaft.push(e);
        }
        self
    }
    /// Adds a disk.
    pub fn disk(mut self, disk: DiskElement) -> Self {
        self.disks.push(disk);
        self
    }
    /// Adds a point mass.
    pub fn point_mass(mut self, mass: PointMass) -> Self {
        self.point_masses.push(mass);
        self
    }
    /// Adds a support.
    pub fn support(mut self, support: Support) -> Self {
        self.supports.push(support);
        self
    }
    /// Adds a constraint.
    pub fn constraint(mut self, constraint: Constraint) -> Self {
        self.constraints.push(constraint);
        self
    }
    /// Adds a user element (e.g. a magnetic bearing) implementing [`RotorElement`].
    pub fn element(mut self, element: Box<dyn RotorElement>) -> Self {
        self.custom.push(element);
        self
    }

    /// Checks every element and builds the rotor.
    ///
    /// Errors: no shaft; an element with a non-positive length or diameter, a negative
    /// mass or inertia, a bad coefficient table; an element at a node the shaft lacks;
    /// a user element whose matrices do not fit its nodes.
    pub fn build(self) -> Result<Rotor> {
        if self.shaft.is_empty() {
            return Err(RotorError::NoShaft);
        }
        if self.shaft.len() > MAX_SHAFT_ELEMENTS {
            return Err(RotorError::TooManyElements {
                elements: self.shaft.len(),
                max: MAX_SHAFT_ELEMENTS,
            });
        }
        let name = |kind, index| ElementId { kind, index }.to_string();
        for (i, e) in self.shaft.iter().enumerate() {
            e.validate(&name(ElementKind::Shaft, i))?;
        }
        let last = self.shaft.len();
        let check_node = |element: String, node: NodeId| {
            if node.0 > last {
                Err(RotorError::NodeOutOfRange {
                    element,
                    node: node.0,
                    last,
                })
            } else {
                Ok(())
            }
        };
        for (i, d) in self.disks.iter().enumerate() {
            let n = name(ElementKind::Disk, i);
            check_node(n.clone(), d.node)?;
            d.validate(&n)?;
        }
        for (i, p) in self.point_masses.iter().enumerate() {
            let n = name(ElementKind::PointMass, i);
            check_node(n.clone(), p.node)?;
            p.validate(&n)?;
        }
        for (i, s) in self.supports.iter().enumerate() {
            let n = name(ElementKind::Support, i);
            check_node(n.clone(), s.node)?;
            s.validate(&n)?;
        }
        for (i, c) in self.constraints.iter().enumerate() {
            check_node(format!("constraint {i}"), c.node)?;
        }
        for (i, e) in self.custom.iter().enumerate() {
            let n = name(ElementKind::Custom, i);
            let nodes = e.nodes();
            for &node in &nodes {
                check_node(n.clone(), node)?;
            }
            let expected = DOFS_PER_NODE * nodes.len();
            for m in [e.mass(), e.stiffness(0.0), e.damping(0.0), e.gyroscopic()] {
                if m.nrows() != expected || m.ncols() != expected {
                    return Err(RotorError::ElementShape {
                        element: n,
                        rows: m.nrows(),
                        cols: m.ncols(),
                        nodes: nodes.len(),
                        expected,
                    });
                }
            }
        }
        let mut positions = Vec::with_capacity(last + 1);
        let mut z = 0.0;
        positions.push(z);
        for e in &self.shaft {
            z += e.length;
            positions.push(z);
        }
        Ok(Rotor {
            shaft: self.shaft,
            disks: self.disks,
            point_masses: self.point_masses,
            supports: self.supports,
            constraints: self.constraints,
            custom: self.custom,
            positions,
        })
    }
}

/// The global matrices of a rotor at one speed, restricted to the free DOFs.
///
/// Equations of motion: `M q'' + (C + Omega G) q' + K q = f`, with `q` the free DOFs
/// listed in `free` (global indices `4 node + [x, y, alpha, beta]`).
#[derive(Debug, Clone)]
pub struct RotorMatrices {
    /// The spin speed the speed-dependent coefficients were evaluated at, rad/s.
    pub speed: f64,
    /// Mass matrix, symmetric positive (semi)definite.
    pub m: Mat<f64>,
    /// Stiffness matrix at `speed`.
    pub k: Mat<f64>,
    /// Damping matrix at `speed` (supports and proportional damping).
    pub c: Mat<f64>,
    /// Gyroscopic matrix per unit speed, skew-symmetric.
    pub g: Mat<f64>,
    /// Global DOF index of each row/column.
    pub free: Vec<usize>,
    /// The number of global DOFs (`4 x nodes`), constrained ones included.
    pub ndof: usize,
}

impl RotorMatrices {
    /// The total velocity matrix `C + Omega G` at the stored speed.
    pub fn velocity_matrix(&self) -> Mat<f64> {
        &self.c + &self.g * faer::Scale(self.speed)
    }

    /// The sparse form used by the banded solvers. Cost O(n^2).
    pub(crate) fn to_sparse(&self) -> SparseMatrices {
        SparseMatrices {
            m: Csr::from_dense(&self.m),
            k: Csr::from_dense(&self.k),
            d: Csr::from_dense(&self.velocity_matrix()),
            free: self.free.clone(),
            ndof: self.ndof,
        }
    }
}

/// `M`, `K(Omega)` and `D = C(Omega) + Omega G` on the free DOFs in compressed rows.
#[derive(Debug, Clone)]
pub(crate) struct SparseMatrices {
    /// Mass.
    pub(crate) m: Csr,
    /// Stiffness at the speed.
    pub(crate) k: Csr,
    /// Velocity matrix `C + Omega G` at the speed.
    pub(crate) d: Csr,
    /// Global DOF of each row.
    pub(crate) free: Vec<usize>,
    /// Number of global DOFs.
    pub(crate) ndof: usize,
}

/// Which global matrix to assemble.
#[derive(Clone, Copy)]
enum Which {
    M,
    K(f64),
    C(f64),
    G,
}

impl Rotor {
    /// An empty builder.
    pub fn builder() -> RotorBuilder {
        RotorBuilder::default()
    }

    /// A rotor from shaft elements (chained from node 0), disks and supports, ROSS style.
    pub fn new(
        shaft: Vec<ShaftElement>,
        disks: Vec<DiskElement>,
        supports: Vec<Support>,
    ) -> Result<Self> {
        let mut b = Self::builder().shaft(shaft);
        for d in disks {
            b = b.disk(d);
        }
        for s in supports {
            b = b.support(s);
        }
        b.build()
    }

    /// Number of nodes (shaft elements + 1).
    pub fn node_count(&self) -> usize {
        self.positions.len()
    }
    /// Number of global DOFs, `4 x nodes`.
    pub fn ndof(&self) -> usize {
        DOFS_PER_NODE * self.node_count()
    }
    /// Axial node positions, m, node 0 at z = 0.
    pub fn node_positions(&self) -> &[f64] {
        &self.positions
    }
    /// The shaft elements, in order.
    pub fn shaft(&self) -> &[ShaftElement] {
        &self.shaft
    }
    /// The disks.
    pub fn disks(&self) -> &[DiskElement] {
        &self.disks
    }
    /// The point masses.
    pub fn point_masses(&self) -> &[PointMass] {
        &self.point_masses
    }
    /// The supports.
    pub fn supports(&self) -> &[Support] {
        &self.supports
    }
    /// The constraints.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }
    /// Total mass, kg (shaft, disks, and the x mass of point masses).
    pub fn total_mass(&self) -> f64 {
        self.shaft
            .iter()
            .map(ShaftElement::element_mass)
            .sum::<f64>()
            + self.disks.iter().map(|d| d.mass).sum::<f64>()
            + self.point_masses.iter().map(|p| p.mx).sum::<f64>()
    }

    /// Every element through the common contract.
    pub fn elements(&self) -> impl Iterator<Item = &dyn RotorElement> {
        let shaft = self.shaft.iter().map(|e| e as &dyn RotorElement);
        let disks = self.disks.iter().map(|e| e as &dyn RotorElement);
        let pm = self.point_masses.iter().map(|e| e as &dyn RotorElement);
        let sup = self.supports.iter().map(|e| e as &dyn RotorElement);
        let custom = self.custom.iter().map(|e| e.as_ref());
        shaft.chain(disks).chain(pm).chain(sup).chain(custom)
    }

    /// Global DOFs not fixed by a constraint, ascending.
    pub fn free_dofs(&self) -> Vec<usize> {
        let mut fixed = vec![false; self.ndof()];
        for c in &self.constraints {
            for (j, &f) in c.fixed.iter().enumerate() {
                if f {
                    fixed[c.node.dof(j)] = true;
                }
            }
        }
        (0..self.ndof()).filter(|&i| !fixed[i]).collect()
    }

    /// Errors with [`RotorError::TooLarge`] when `matrices` dense `n x n`
    /// matrices plus `extra` bytes exceed [`ambkit_lti::memory::MEMORY_LIMIT`],
    /// naming `what` and the estimate: the check every dense analysis makes
    /// before it allocates.
    pub(crate) fn check_dense(
        &self,
        what: &str,
        n: usize,
        matrices: u64,
        extra: u64,
    ) -> Result<()> {
        let bytes = ambkit_lti::memory::dense_bytes(n, n)
            .saturating_mul(matrices)
            .saturating_add(extra);
        crate::error::check_memory(what, n, self.shaft.len(), bytes)
    }

    /// The estimated memory (bytes) of the dense matrices [`Self::matrices`]
    /// allocates: four `ndof x ndof` global matrices and their four copies
    /// on the free DOFs.
    pub fn dense_memory(&self) -> u64 {
        let (n, f) = (self.ndof(), self.free_dofs().len());
        ambkit_lti::memory::dense_bytes(n, n)
            .saturating_add(ambkit_lti::memory::dense_bytes(f, f))
            .saturating_mul(4)
    }

    fn assemble(&self, which: Which, supports: bool) -> Result<Mat<f64>> {
        let n = self.ndof();
        self.check_dense("a global rotor matrix", n, 1, 0)?;
        let mut out = Mat::zeros(n, n);
        let elements: Box<dyn Iterator<Item = &dyn RotorElement>> = if supports {
            Box::new(self.elements())
        } else {
            Box::new(
                self.shaft
                    .iter()
                    .map(|e| e as &dyn RotorElement)
                    .chain(self.disks.iter().map(|e| e as &dyn RotorElement))
                    .chain(self.point_masses.iter().map(|e| e as &dyn RotorElement)),
            )
        };
        for e in elements {
            let local = match which {
                Which::M => e.mass(),
                Which::K(s) => e.stiffness(s),
                Which::C(s) => e.damping(s),
                Which::G => e.gyroscopic(),
            };
            let map = e.dof_mapping();
            for (a, &ga) in map.iter().enumerate() {
                for (b, &gb) in map.iter().enumerate() {
                    out[(ga, gb)] += local[(a, b)];
                }
            }
        }
        Ok(out)
    }

    /// Global mass matrix over all DOFs (constraints ignored), `4n x 4n`.
    ///
    /// Banded: half-bandwidth 7 for shaft, disk, mass and support elements. Stored dense
    /// (`8 ndof^2` bytes); cost O(ndof^2) to zero plus O(elements) to add. Errors with
    /// [`RotorError::TooLarge`] (before allocating) when that exceeds
    /// [`ambkit_lti::memory::MEMORY_LIMIT`], about 32 700 DOFs (8 000 elements).
    pub fn mass(&self) -> Result<Mat<f64>> {
        self.assemble(Which::M, true)
    }
    /// Global stiffness matrix at the spin speed `speed`, rad/s (errors as [`Self::mass`]).
    pub fn stiffness(&self, speed: f64) -> Result<Mat<f64>> {
        self.assemble(Which::K(speed), true)
    }
    /// Global damping matrix at `speed` (without the gyroscopic part; errors as
    /// [`Self::mass`]).
    pub fn damping(&self, speed: f64) -> Result<Mat<f64>> {
        self.assemble(Which::C(speed), true)
    }
    /// Global gyroscopic matrix per unit spin speed (errors as [`Self::mass`]).
    pub fn gyroscopic(&self) -> Result<Mat<f64>> {
        self.assemble(Which::G, true)
    }

    /// Stiffness of the shaft alone (no supports and no user elements), all DOFs: the
    /// free-free stiffness of spec 8.12 (errors as [`Self::mass`]).
    pub fn shaft_stiffness(&self) -> Result<Mat<f64>> {
        self.assemble(Which::K(0.0), false)
    }

    /// `M`, `K(speed)` and `C(speed) + speed G` on the free DOFs, assembled straight
    /// into compressed rows (no dense `ndof x ndof` storage). Cost O(elements).
    pub(crate) fn sparse_matrices(&self, speed: f64) -> SparseMatrices {
        let free = self.free_dofs();
        let mut index = vec![usize::MAX; self.ndof()];
        for (i, &g) in free.iter().enumerate() {
            index[g] = i;
        }
        let (mut tm, mut tk, mut td) = (Vec::new(), Vec::new(), Vec::new());
        for e in self.elements() {
            let map = e.dof_mapping();
            let (m, k, c, g) = (
                e.mass(),
                e.stiffness(speed),
                e.damping(speed),
                e.gyroscopic(),
            );
            for (a, &ga) in map.iter().enumerate() {
                let i = index[ga];
                if i == usize::MAX {
                    continue;
                }
                for (b, &gb) in map.iter().enumerate() {
                    let j = index[gb];
                    if j == usize::MAX {
                        continue;
                    }
                    tm.push((i, j, m[(a, b)]));
                    tk.push((i, j, k[(a, b)]));
                    td.push((i, j, c[(a, b)] + speed * g[(a, b)]));
                }
            }
        }
        let n = free.len();
        SparseMatrices {
            m: Csr::from_triplets(n, tm),
            k: Csr::from_triplets(n, tk),
            d: Csr::from_triplets(n, td),
            free,
            ndof: self.ndof(),
        }
    }

    /// M, K, C, G at `speed`, restricted to the free DOFs.
    ///
    /// Errors with [`RotorError::TooLarge`] (before allocating) when the dense
    /// matrices ([`Self::dense_memory`]) exceed [`ambkit_lti::memory::MEMORY_LIMIT`].
    pub fn matrices(&self, speed: f64) -> Result<RotorMatrices> {
        crate::error::check_memory(
            "the dense mass, stiffness, damping and gyroscopic matrices",
            self.ndof(),
            self.shaft.len(),
            self.dense_memory(),
        )?;
        let free = self.free_dofs();
        let pick = |a: Mat<f64>| {
            if free.len() == a.nrows() {
                a
            } else {
                Mat::from_fn(free.len(), free.len(), |i, j| a[(free[i], free[j])])
            }
        };
        Ok(RotorMatrices {
            speed,
            m: pick(self.mass()?),
            k: pick(self.stiffness(speed)?),
            c: pick(self.damping(speed)?),
            g: pick(self.gyroscopic()?),
            ndof: self.ndof(),
            free,
        })
    }
}
