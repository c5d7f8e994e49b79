//! Coils: a winding (filament or rectangular section), a number of turns, a
//! current limit and a pose in space.

use serde::{Deserialize, Serialize};

use crate::error::LevitationError;
use crate::field::{FieldExpansion, MU_0};
use crate::filament::{
    Kernel, LANES, WIRE_REL, expansion_from_jets, fast_radius, loop_kernel, loop_kernel_f64,
    loop_lanes,
};
use crate::jet::{Jet2, Real};
use crate::quadrature::{bernstein, cached_gauss_legendre, gauss_legendre, nodes_for};

/// The largest field-point coordinate, m (farther than the Moon). The field there is
/// below 1e-30 T for any coil of this crate, while the squares of a coordinate near
/// 1e308 overflow and made the field NaN.
pub const MAX_COORDINATE: f64 = 1e9;

/// Default relative accuracy of the winding-section quadrature.
pub const DEFAULT_QUADRATURE_TOLERANCE: f64 = 1e-12;
/// Largest Gauss-Legendre node count per direction of a thick winding.
pub const MAX_QUADRATURE_NODES: usize = 64;

/// The winding of a coil, in the coil's local frame (axis `+z`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Winding {
    /// All turns on one circle of radius `radius` (m) in the local plane `z = 0`.
    Filament {
        /// Loop radius (m), > 0.
        radius: f64,
    },
    /// Turns spread uniformly over the rectangle `inner_radius <= r <=
    /// outer_radius`, `-height/2 <= z <= height/2` (uniform current density).
    Rectangular {
        /// Inner winding radius (m), >= 0.
        inner_radius: f64,
        /// Outer winding radius (m), > inner radius.
        outer_radius: f64,
        /// Axial winding height (m), > 0.
        height: f64,
    },
}

impl Winding {
    /// `(inner, outer)` radius (m); both equal for a filament.
    pub fn radial_extent(&self) -> (f64, f64) {
        match *self {
            Winding::Filament { radius } => (radius, radius),
            Winding::Rectangular {
                inner_radius,
                outer_radius,
                ..
            } => (inner_radius, outer_radius),
        }
    }

    /// Axial height (m); zero for a filament.
    pub fn height(&self) -> f64 {
        match *self {
            Winding::Filament { .. } => 0.0,
            Winding::Rectangular { height, .. } => height,
        }
    }

    fn validate(&self, owner: &str) -> Result<(), LevitationError> {
        let bad = |parameter, value, valid| LevitationError::InvalidParameter {
            owner: owner.to_string(),
            parameter,
            value,
            valid,
        };
        match *self {
            Winding::Filament { radius } => {
                if !(radius.is_finite() && radius > 0.0) {
                    return Err(bad(
                        "radius",
                        radius,
                        "the loop radius must be finite and > 0 m",
                    ));
                }
            }
            Winding::Rectangular {
                inner_radius,
                outer_radius,
                height,
            } => {
                if !(inner_radius.is_finite() && inner_radius >= 0.0) {
                    return Err(bad(
                        "inner radius",
                        inner_radius,
                        "the inner radius must be finite and >= 0 m",
                    ));
                }
                if !(outer_radius.is_finite() && outer_radius > inner_radius) {
                    return Err(bad(
                        "outer radius",
                        outer_radius,
                        "the outer radius must be finite and > the inner radius",
                    ));
                }
                if !(height.is_finite() && height > 0.0) {
                    return Err(bad(
                        "height",
                        height,
                        "the winding height must be finite and > 0 m",
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Position and orientation of a coil: `global = rotation * local + centre`.
///
/// The columns of `rotation` are the local axes expressed in the global frame;
/// the third column is the coil axis (direction of the moment of a positive
/// current).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    centre: [f64; 3],
    rotation: [[f64; 3]; 3],
}

impl Pose {
    /// The identity pose (coil at the origin, axis `+z`).
    pub fn identity() -> Self {
        Self {
            centre: [0.0; 3],
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        }
    }

    /// Centre `centre` (m), axis `+z`.
    pub fn at(centre: [f64; 3]) -> Result<Self, LevitationError> {
        Self::new(centre, Self::identity().rotation)
    }

    /// Centre and rotation matrix (row-major, `rotation[i][j]` = global
    /// component i of local axis j); it must be orthonormal with determinant +1
    /// to 1e-9.
    pub fn new(centre: [f64; 3], rotation: [[f64; 3]; 3]) -> Result<Self, LevitationError> {
        let err = |reason: String| LevitationError::InvalidPose {
            owner: "pose".into(),
            reason,
        };
        if !centre.iter().all(|c| c.is_finite()) {
            return Err(err(format!("centre {centre:?} m is not finite")));
        }
        if !rotation.iter().flatten().all(|c| c.is_finite()) {
            return Err(err("rotation has non-finite entries".into()));
        }
        for a in 0..3 {
            for b in 0..3 {
                let dot: f64 = (0..3).map(|i| rotation[i][a] * rotation[i][b]).sum();
                let want = if a == b { 1.0 } else { 0.0 };
                if (dot - want).abs() > 1e-9 {
                    return Err(err(format!(
                        "rotation is not orthonormal (R^T R [{a}][{b}] = {dot}, want {want}, tolerance 1e-9)"
                    )));
                }
            }
        }
        let r = &rotation;
        let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
            - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
            + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
        if det < 0.0 {
            return Err(err(format!(
                "rotation has determinant {det}; a proper rotation has +1"
            )));
        }
        Ok(Self { centre, rotation })
    }

    /// Centre and coil axis (any non-zero length; normalized). The rotation is
    /// the smallest one taking `+z` to the axis (for axisymmetric coils the
    /// roll about the axis does not matter).
    pub fn from_axis(centre: [f64; 3], axis: [f64; 3]) -> Result<Self, LevitationError> {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if !(n.is_finite() && n > 0.0) {
            return Err(LevitationError::InvalidPose {
                owner: "pose".into(),
                reason: format!("axis {axis:?} must be finite and non-zero"),
            });
        }
        let [x, y, z] = axis.map(|c| c / n);
        // Rodrigues rotation of e_z onto (x, y, z); for z ~ -1 use a half turn about x.
        let rotation = if z < -1.0 + 1e-12 {
            [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]
        } else {
            let k = 1.0 / (1.0 + z);
            [
                [1.0 - k * x * x, -k * x * y, x],
                [-k * x * y, 1.0 - k * y * y, y],
                [-x, -y, z],
            ]
        };
        Self::new(centre, rotation)
    }

    /// Centre (m).
    pub fn centre(&self) -> [f64; 3] {
        self.centre
    }

    /// Rotation matrix (local to global).
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        self.rotation
    }

    /// The coil axis (unit vector, global frame).
    pub fn axis(&self) -> [f64; 3] {
        [
            self.rotation[0][2],
            self.rotation[1][2],
            self.rotation[2][2],
        ]
    }

    /// Global point to local coordinates: `R^T (p - c)`.
    pub fn to_local(&self, p: [f64; 3]) -> [f64; 3] {
        self.local_of(p)
    }

    #[inline(always)]
    fn local_of<T: Real>(&self, p: [T; 3]) -> [T; 3] {
        let c = &self.centre;
        let d = [p[0] + (-c[0]), p[1] + (-c[1]), p[2] + (-c[2])];
        let r = &self.rotation;
        let column = |j: usize| d[0] * r[0][j] + d[1] * r[1][j] + d[2] * r[2][j];
        [column(0), column(1), column(2)]
    }

    #[inline(always)]
    fn global_of<T: Real>(&self, v: [T; 3]) -> [T; 3] {
        let r = &self.rotation;
        let row = |i: usize| v[0] * r[i][0] + v[1] * r[i][1] + v[2] * r[i][2];
        [row(0), row(1), row(2)]
    }
}

/// One air-core coil: winding, turns, current limit and pose.
///
/// A positive current circulates counter-clockwise about the coil axis (the
/// moment points along [`Pose::axis`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coil {
    name: String,
    winding: Winding,
    turns: u32,
    current_limit: f64,
    pose: Pose,
    tolerance: f64,
}

impl Coil {
    /// A coil named `name` (used in every error message).
    ///
    /// `turns >= 1`; `current_limit` (A) finite and > 0.
    pub fn new(
        name: impl Into<String>,
        winding: Winding,
        turns: u32,
        current_limit: f64,
        pose: Pose,
    ) -> Result<Self, LevitationError> {
        let name = name.into();
        winding.validate(&name)?;
        if turns == 0 {
            return Err(LevitationError::InvalidParameter {
                owner: name,
                parameter: "turns",
                value: 0.0,
                valid: "a coil needs at least 1 turn",
            });
        }
        if !(current_limit.is_finite() && current_limit > 0.0) {
            return Err(LevitationError::InvalidParameter {
                owner: name,
                parameter: "current limit",
                value: current_limit,
                valid: "the current limit must be finite and > 0 A",
            });
        }
        Ok(Self {
            name,
            winding,
            turns,
            current_limit,
            pose,
            tolerance: DEFAULT_QUADRATURE_TOLERANCE,
        })
    }

    /// The same coil with another relative accuracy for the winding-section
    /// quadrature (`1e-15 <= tol <= 1e-2`; default
    /// [`DEFAULT_QUADRATURE_TOLERANCE`]). Ignored for filaments.
    pub fn with_quadrature_tolerance(mut self, tol: f64) -> Result<Self, LevitationError> {
        if !(1e-15..=1e-2).contains(&tol) {
            return Err(LevitationError::InvalidParameter {
                owner: self.name,
                parameter: "quadrature tolerance",
                value: tol,
                valid: "the tolerance must lie in [1e-15, 1e-2]",
            });
        }
        self.tolerance = tol;
        Ok(self)
    }

    /// The coil's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The winding.
    pub fn winding(&self) -> &Winding {
        &self.winding
    }
    /// Number of turns.
    pub fn turns(&self) -> u32 {
        self.turns
    }
    /// Current limit (A): valid currents satisfy `|I| <= limit`.
    pub fn current_limit(&self) -> f64 {
        self.current_limit
    }
    /// The pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }
    /// Quadrature tolerance (relative).
    pub fn quadrature_tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The Gauss-Legendre node counts `(radial, axial)` the accuracy rule picks
    /// for `point` (global, m); `(1, 1)` for a filament.
    ///
    /// Rule: in the meridian plane the filament field, as a function of the
    /// section coordinate, is singular where the loop passes through the point,
    /// i.e. at `r' = rho_p +- i dz` and `z' = z_p +- i dr` (`dz`, `dr`: distance
    /// of the point from the section's axial and radial ranges). With `rho` the
    /// Bernstein-ellipse parameter of that singularity for the interval, the
    /// n-point rule errs like `rho^(-2n)`, so `n = ceil(ln(1/tol) / (2 ln rho)) + 2`.
    /// Points inside the winding, or needing more than [`MAX_QUADRATURE_NODES`],
    /// are an error.
    pub fn quadrature_nodes(&self, point: [f64; 3]) -> Result<(usize, usize), LevitationError> {
        match self.winding {
            Winding::Filament { .. } => Ok((1, 1)),
            Winding::Rectangular {
                inner_radius,
                outer_radius,
                height,
            } => {
                let l = self.pose.to_local(point);
                let rho = l[0].hypot(l[1]);
                let hr = 0.5 * (outer_radius - inner_radius);
                let cr = 0.5 * (outer_radius + inner_radius);
                let hz = 0.5 * height;
                let dz = (l[2].abs() - hz).max(0.0);
                let dr = (inner_radius - rho).max(rho - outer_radius).max(0.0);
                let nr = nodes_for(bernstein((rho - cr) / hr, dz / hr), self.tolerance);
                let nz = nodes_for(bernstein(l[2] / hz, dr / hz), self.tolerance);
                if nr > MAX_QUADRATURE_NODES || nz > MAX_QUADRATURE_NODES {
                    return Err(LevitationError::InsideWinding {
                        owner: self.name.clone(),
                        point,
                        nodes: nr.max(nz),
                        max_nodes: MAX_QUADRATURE_NODES,
                    });
                }
                Ok((nr, nz))
            }
        }
    }

    fn check_point(&self, point: [f64; 3]) -> Result<(), LevitationError> {
        if point.iter().all(|c| c.abs() <= MAX_COORDINATE) {
            Ok(())
        } else {
            Err(LevitationError::NonFinitePoint {
                owner: self.name.clone(),
                point,
            })
        }
    }

    fn check_current(&self, current: f64) -> Result<(), LevitationError> {
        if current.is_finite() {
            Ok(())
        } else {
            Err(LevitationError::NonFiniteCurrent {
                owner: self.name.clone(),
                value: current,
            })
        }
    }

    /// B per ampere of coil current, in the global frame, generic over the
    /// scalar type. `point_re` is the value part of `p`.
    #[inline(always)]
    fn eval<T: Real>(&self, p: [T; 3], point_re: [f64; 3]) -> Result<[T; 3], LevitationError> {
        let l = self.pose.local_of(p);
        let turns = f64::from(self.turns);
        let on_wire = |radius: f64, distance: f64| LevitationError::OnWire {
            owner: self.name.clone(),
            point: point_re,
            distance,
            limit: WIRE_REL * radius,
        };
        let local = match self.winding {
            Winding::Filament { radius } => match loop_kernel(l[0], l[1], l[2], radius) {
                Kernel::Field(b) => b.map(|c| c * (0.5 * MU_0 * radius * turns)),
                Kernel::OnWire(d) => return Err(on_wire(radius, d)),
            },
            Winding::Rectangular {
                inner_radius,
                outer_radius,
                height,
            } => {
                let (nr, nz) = self.quadrature_nodes(point_re)?;
                let owned;
                let (xr, wr, xz, wz) = match (cached_gauss_legendre(nr), cached_gauss_legendre(nz))
                {
                    (Some(r), Some(z)) => (&r.0, &r.1, &z.0, &z.1),
                    _ => {
                        owned = (gauss_legendre(nr), gauss_legendre(nz));
                        (&owned.0.0, &owned.0.1, &owned.1.0, &owned.1.1)
                    }
                };
                let hr = 0.5 * (outer_radius - inner_radius);
                let cr = 0.5 * (outer_radius + inner_radius);
                let hz = 0.5 * height;
                let mut acc = [T::cst(0.0); 3];
                for (&xi, &wi) in xr.iter().zip(wr.iter()) {
                    let r = cr + hr * xi;
                    for (&zj, &wj) in xz.iter().zip(wz.iter()) {
                        let zz = l[2] + (-hz * zj);
                        // mean over the section: weights sum to 2 per direction
                        let k = 0.125 * MU_0 * r * turns * wi * wj;
                        match loop_kernel(l[0], l[1], zz, r) {
                            Kernel::Field(b) => {
                                for c in 0..3 {
                                    acc[c] = acc[c] + b[c] * k;
                                }
                            }
                            Kernel::OnWire(d) => return Err(on_wire(r, d)),
                        }
                    }
                }
                acc
            }
        };
        Ok(self.pose.global_of(local))
    }

    /// B (T) per ampere of coil current at `point` (m, global frame).
    /// O(1) for a filament, O(n_r n_z) for a thick winding (see
    /// [`Self::quadrature_nodes`]).
    pub fn field_per_ampere(&self, point: [f64; 3]) -> Result<[f64; 3], LevitationError> {
        self.check_point(point)?;
        // A filament in f64 takes the vectorizable kernel; the generic one serves the jets.
        if let Winding::Filament { radius } = self.winding
            && fast_radius(radius)
        {
            let l = self.pose.local_of(point);
            return match loop_kernel_f64(l[0], l[1], l[2], radius) {
                Kernel::Field(b) => {
                    let k = 0.5 * MU_0 * radius * f64::from(self.turns);
                    Ok(self.pose.global_of(b.map(|c| c * k)))
                }
                Kernel::OnWire(distance) => Err(LevitationError::OnWire {
                    owner: self.name.clone(),
                    point,
                    distance,
                    limit: WIRE_REL * radius,
                }),
            };
        }
        self.eval(point, point)
    }

    /// B (T) per ampere at [`LANES`] points at once by the vectorized
    /// filament kernel, or `None` when this coil is not a filament the f64
    /// kernel covers or a point is not finite or lies on the wire (the
    /// single-point [`Self::field_per_ampere`] then gives the answer or names
    /// the error).
    #[inline(always)]
    pub(crate) fn filament_lanes(&self, points: &[[f64; 3]; LANES]) -> Option<[[f64; 3]; LANES]> {
        let Winding::Filament { radius } = self.winding else {
            return None;
        };
        if !fast_radius(radius) || !points.iter().flatten().all(|c| c.is_finite()) {
            return None;
        }
        let mut local = [[0.0; 3]; LANES];
        for (l, p) in local.iter_mut().zip(points) {
            *l = self.pose.local_of(*p);
        }
        let (mut b, ok) = loop_lanes(&local, radius);
        if !ok.iter().all(|&k| k) {
            return None;
        }
        let k = 0.5 * MU_0 * radius * f64::from(self.turns);
        for bi in &mut b {
            *bi = self.pose.global_of([bi[0] * k, bi[1] * k, bi[2] * k]);
        }
        Some(b)
    }

    /// B (T) per ampere at every point of `points` (m, global) into `out`
    /// (one entry per point), in blocks of [`LANES`] points by the vectorized
    /// filament kernel: one call per filament, or per node of the winding
    /// quadrature of a thick coil (the block takes the most nodes any of its
    /// points needs, so every point keeps at least its accuracy). Errors as
    /// [`Self::field_per_ampere`] (the first offending point), or when the
    /// lengths differ. O(points).
    pub fn field_per_ampere_at_points(
        &self,
        points: &[[f64; 3]],
        out: &mut [[f64; 3]],
    ) -> Result<(), LevitationError> {
        if points.len() != out.len() {
            return Err(LevitationError::InvalidParameter {
                owner: self.name.clone(),
                parameter: "output length",
                value: out.len() as f64,
                valid: "the output slice must have one entry per point",
            });
        }
        pulp::Arch::new().dispatch(CoilPoints {
            coil: self,
            points,
            out,
        })
    }

    /// B (T) per ampere of a thick winding at [`LANES`] points at once: every
    /// node of the section quadrature (the most nodes any point needs) by the
    /// vectorized filament kernel. `None` when the coil is a filament, a radius
    /// is outside the fast kernel's range, or a point is not finite, inside
    /// the winding or on a node's wire (the single-point path then answers or
    /// names the error).
    #[inline(always)]
    pub(crate) fn thick_lanes(&self, points: &[[f64; 3]; LANES]) -> Option<[[f64; 3]; LANES]> {
        let Winding::Rectangular {
            inner_radius,
            outer_radius,
            height,
        } = self.winding
        else {
            return None;
        };
        let usable = fast_radius(inner_radius)
            && fast_radius(outer_radius)
            && points.iter().flatten().all(|c| c.is_finite());
        if !usable {
            return None;
        }
        let (mut nr, mut nz) = (1, 1);
        for p in points {
            let (a, b) = self.quadrature_nodes(*p).ok()?;
            nr = nr.max(a);
            nz = nz.max(b);
        }
        let (rr, rz) = (cached_gauss_legendre(nr)?, cached_gauss_legendre(nz)?);
        let mut local = [[0.0; 3]; LANES];
        for (l, p) in local.iter_mut().zip(points) {
            *l = self.pose.local_of(*p);
        }
        let hr = 0.5 * (outer_radius - inner_radius);
        let cr = 0.5 * (outer_radius + inner_radius);
        let hz = 0.5 * height;
        let turns = f64::from(self.turns);
        let mut acc = [[0.0; 3]; LANES];
        let mut shifted = local;
        for (&xi, &wi) in rr.0.iter().zip(rr.1.iter()) {
            let r = cr + hr * xi;
            for (&zj, &wj) in rz.0.iter().zip(rz.1.iter()) {
                for (s, l) in shifted.iter_mut().zip(&local) {
                    s[2] = l[2] + (-hz * zj);
                }
                let (b, ok) = loop_lanes(&shifted, r);
                if !ok.iter().all(|&k| k) {
                    return None;
                }
                // mean over the section: weights sum to 2 per direction
                let k = 0.125 * MU_0 * r * turns * wi * wj;
                for (a, bl) in acc.iter_mut().zip(&b) {
                    for c in 0..3 {
                        a[c] += bl[c] * k;
                    }
                }
            }
        }
        for a in &mut acc {
            *a = self.pose.global_of(*a);
        }
        Some(acc)
    }

    /// B (T) at `point` (m) for `current` (A).
    pub fn field(&self, point: [f64; 3], current: f64) -> Result<[f64; 3], LevitationError> {
        self.check_current(current)?;
        Ok(self.field_per_ampere(point)?.map(|c| c * current))
    }

    /// B, `[dB]` and the second-order gradients per ampere at `point`, exact
    /// to rounding (automatic differentiation). About 20 times the cost of
    /// [`Self::field_per_ampere`].
    pub fn expansion_per_ampere(&self, point: [f64; 3]) -> Result<FieldExpansion, LevitationError> {
        self.check_point(point)?;
        let p = [0, 1, 2].map(|i| Jet2::var(point[i], i));
        Ok(expansion_from_jets(&self.eval(p, point)?))
    }

    /// B, `[dB]` and second-order gradients at `point` for `current` (A).
    pub fn expansion(
        &self,
        point: [f64; 3],
        current: f64,
    ) -> Result<FieldExpansion, LevitationError> {
        self.check_current(current)?;
        Ok(self.expansion_per_ampere(point)?.scaled(current))
    }
}

/// [`Coil::field_per_ampere_at_points`] with the processor's vector
/// instructions.
struct CoilPoints<'a> {
    coil: &'a Coil,
    points: &'a [[f64; 3]],
    out: &'a mut [[f64; 3]],
}

impl pulp::WithSimd for CoilPoints<'_> {
    type Output = Result<(), LevitationError>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let coil = self.coil;
        let mut blocks = self.points.chunks_exact(LANES);
        let mut outs = self.out.chunks_exact_mut(LANES);
        for (pb, ob) in (&mut blocks).zip(&mut outs) {
            let lanes = <&[[f64; 3]; LANES]>::try_from(pb)
                .ok()
                .and_then(|p| coil.filament_lanes(p).or_else(|| coil.thick_lanes(p)));
            match lanes {
                Some(b) => ob.copy_from_slice(&b),
                None => {
                    for (o, p) in ob.iter_mut().zip(pb) {
                        *o = coil.field_per_ampere(*p)?;
                    }
                }
            }
        }
        for (o, p) in outs.into_remainder().iter_mut().zip(blocks.remainder()) {
            *o = coil.field_per_ampere(*p)?;
        }
        Ok(())
    }
}
