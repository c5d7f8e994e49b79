//! Timoshenko (and Euler-Bernoulli) beam elements for the shaft.
//!
//! The element is the two-node, 8-DOF rotating beam of Nelson (1980): in each plane a
//! cubic deflection and a quadratic rotation field interpolated with the shape functions
//! that solve the static Timoshenko equations exactly (interdependent interpolation), so
//! shear deformation enters through `phi = 12 E I / (kappa G A L^2)` alone. From
//! those fields:
//!
//! - `M = int rho A N^T N + rho I R^T R ds` (translational plus rotary inertia),
//! - `K = int E I R'^T R' + kappa G A (N' - R)^T (N' - R) ds`,
//! - `G = int rho I_p (R_alpha^T R_beta - R_beta^T R_alpha) ds` with `I_p = 2 I`,
//!
//! evaluated by 4-point Gauss-Legendre quadrature, which is exact for these polynomial
//! integrands (degree <= 6). The x-z plane holds `(x, beta)` with `beta = x'`, the y-z
//! plane `(y, alpha)` with `alpha = -y'` (see [`crate::element`]).

use faer::Mat;

use crate::element::{ALPHA, BETA, NodeId, RotorElement, X, Y};
use crate::error::{Result, non_negative, positive};
use crate::material::Material;

/// The shear coefficient `kappa` of a section.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ShearCoefficient {
    /// Cowper (1966) for a circular or annular section with `m = d_i / d_o`:
    /// `kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2)`
    /// (ROSS's default `shear_method_calc = "cowper"`).
    Cowper,
    /// A given value, > 0.
    Given(f64),
}

/// Stiffness- and mass-proportional (Rayleigh) damping `C = a M + b K` of an element.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct RayleighDamping {
    /// Mass-proportional coefficient `a`, 1/s.
    pub mass: f64,
    /// Stiffness-proportional coefficient `b`, s.
    pub stiffness: f64,
}

/// A cylindrical shaft element with a circular or annular section.
///
/// Built with [`ShaftElement::new`] (Timoshenko with rotary inertia and gyroscopics, as
/// ROSS's defaults) or [`ShaftElement::euler_bernoulli`]. Its left node is set by
/// [`crate::RotorBuilder::shaft`], which chains elements from node 0.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShaftElement {
    /// Length, m, > 0.
    pub length: f64,
    /// Outer diameter, m, > 0.
    pub outer_diameter: f64,
    /// Inner diameter, m, 0 for a solid shaft, < the outer diameter.
    pub inner_diameter: f64,
    /// The material.
    pub material: Material,
    /// Shear deformation (Timoshenko) if true; Euler-Bernoulli bending if false.
    pub shear_effects: bool,
    /// Rotary inertia of the cross-sections.
    pub rotary_inertia: bool,
    /// Gyroscopic effect of the spinning cross-sections.
    pub gyroscopic: bool,
    /// The shear coefficient used when `shear_effects` is on.
    pub shear_coefficient: ShearCoefficient,
    /// Optional proportional damping of this element.
    pub rayleigh: Option<RayleighDamping>,
    /// The left node; the element connects `node` and `node + 1`.
    pub node: NodeId,
}

impl ShaftElement {
    /// A Timoshenko element with rotary inertia, gyroscopics and Cowper's shear
    /// coefficient, no damping, at node 0 (until placed by the rotor builder).
    pub fn new(length: f64, inner_diameter: f64, outer_diameter: f64, material: Material) -> Self {
        Self {
            length,
            outer_diameter,
            inner_diameter,
            material,
            shear_effects: true,
            rotary_inertia: true,
            gyroscopic: true,
            shear_coefficient: ShearCoefficient::Cowper,
            rayleigh: None,
            node: NodeId(0),
        }
    }

    /// A classical Euler-Bernoulli element: no shear deformation, no rotary inertia and no
    /// gyroscopics.
    pub fn euler_bernoulli(
        length: f64,
        inner_diameter: f64,
        outer_diameter: f64,
        material: Material,
    ) -> Self {
        Self {
            shear_effects: false,
            rotary_inertia: false,
            gyroscopic: false,
            ..Self::new(length, inner_diameter, outer_diameter, material)
        }
    }

    /// The same element with proportional damping.
    pub fn with_rayleigh(mut self, damping: RayleighDamping) -> Self {
        self.rayleigh = Some(damping);
        self
    }

    /// Section area `pi (d_o^2 - d_i^2) / 4`, m^2.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2)) / 4.0
    }

    /// Diametral second moment of area `pi (d_o^4 - d_i^4) / 64`, m^4.
    pub fn second_moment(&self) -> f64 {
        std::f64::consts::PI * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4)) / 64.0
    }

    /// Element mass `rho A L`, kg.
    pub fn element_mass(&self) -> f64 {
        self.material.density * self.area() * self.length
    }

    /// The shear coefficient `kappa`.
    pub fn kappa(&self) -> f64 {
        match self.shear_coefficient {
            ShearCoefficient::Given(k) => k,
            ShearCoefficient::Cowper => {
                let nu = self.material.poisson();
                let m2 = (self.inner_diameter / self.outer_diameter).powi(2);
                let a = (1.0 + m2).powi(2);
                6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2)
            }
        }
    }

    /// The shear parameter `phi = 12 E I / (kappa G A L^2)`, 0 without shear effects.
    pub fn phi(&self) -> f64 {
        if self.shear_effects {
            12.0 * self.material.young * self.second_moment()
                / (self.kappa() * self.material.shear * self.area() * self.length.powi(2))
        } else {
            0.0
        }
    }

    /// Checks lengths, diameters and material; `name` labels the element in errors.
    pub(crate) fn validate(&self, name: &str) -> Result<()> {
        let el = || name.to_string();
        positive(&el, "length", self.length)?;
        positive(&el, "outer diameter", self.outer_diameter)?;
        non_negative(&el, "inner diameter", self.inner_diameter)?;
        if self.inner_diameter >= self.outer_diameter {
            return Err(crate::RotorError::InvalidProperty {
                element: el(),
                property: "inner diameter",
                value: self.inner_diameter,
                valid: "smaller than the outer diameter",
            });
        }
        positive(&el, "density", self.material.density)?;
        positive(&el, "Young's modulus", self.material.young)?;
        positive(&el, "shear modulus", self.material.shear)?;
        if let ShearCoefficient::Given(k) = self.shear_coefficient {
            positive(&el, "shear coefficient", k)?;
        }
        if let Some(r) = self.rayleigh {
            non_negative(&el, "Rayleigh mass coefficient", r.mass)?;
            non_negative(&el, "Rayleigh stiffness coefficient", r.stiffness)?;
        }
        Ok(())
    }

    /// The planar 4x4 mass, stiffness and gyroscopic-kernel matrices in the x-z plane,
    /// DOFs `[x1, beta1, x2, beta2]`; the kernel is `int R^T R ds` (rotation fields).
    fn planar(&self) -> Planar {
        let l = self.length;
        let phi = self.phi();
        let d = 1.0 + phi;
        let rho = self.material.density;
        let area = self.area();
        let ie = self.second_moment();
        let ei = self.material.young * ie;
        let kga = if self.shear_effects {
            self.kappa() * self.material.shear * area
        } else {
            0.0
        };
        let rot = if self.rotary_inertia { rho * ie } else { 0.0 };
        let mut p = Planar::default();
        for (xi_ref, w_ref) in GAUSS4 {
            let xi = 0.5 * (xi_ref + 1.0);
            let w = 0.5 * w_ref * l;
            let (n, dn, r, dr) = shape(xi, l, phi, d);
            let gamma: [f64; 4] = std::array::from_fn(|i| dn[i] - r[i]);
            for i in 0..4 {
                for j in 0..4 {
                    p.m[i][j] += w * (rho * area * n[i] * n[j] + rot * r[i] * r[j]);
                    p.k[i][j] += w * (ei * dr[i] * dr[j] + kga * gamma[i] * gamma[j]);
                    p.rr[i][j] += w * r[i] * r[j];
                }
            }
        }
        p
    }
}

#[derive(Default)]
struct Planar {
    m: [[f64; 4]; 4],
    k: [[f64; 4]; 4],
    rr: [[f64; 4]; 4],
}

/// Gauss-Legendre points and weights on [-1, 1], exact for degree <= 7.
const GAUSS4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
];

/// Deflection `N`, its slope `N'`, rotation `R` and its slope `R'` at `xi = s / L`.
#[allow(clippy::type_complexity)]
fn shape(xi: f64, l: f64, phi: f64, d: f64) -> ([f64; 4], [f64; 4], [f64; 4], [f64; 4]) {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    let n = [
        (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi)) / d,
        l * (xi - 2.0 * x2 + x3 + 0.5 * phi * (xi - x2)) / d,
        (3.0 * x2 - 2.0 * x3 + phi * xi) / d,
        l * (-x2 + x3 + 0.5 * phi * (x2 - xi)) / d,
    ];
    let dn = [
        (-6.0 * xi + 6.0 * x2 - phi) / (d * l),
        (1.0 - 4.0 * xi + 3.0 * x2 + 0.5 * phi * (1.0 - 2.0 * xi)) / d,
        (6.0 * xi - 6.0 * x2 + phi) / (d * l),
        (-2.0 * xi + 3.0 * x2 + 0.5 * phi * (2.0 * xi - 1.0)) / d,
    ];
    let r = [
        6.0 * (x2 - xi) / (d * l),
        (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - xi)) / d,
        6.0 * (xi - x2) / (d * l),
        (-2.0 * xi + 3.0 * x2 + phi * xi) / d,
    ];
    let dr = [
        6.0 * (2.0 * xi - 1.0) / (d * l * l),
        (-4.0 + 6.0 * xi - phi) / (d * l),
        6.0 * (1.0 - 2.0 * xi) / (d * l * l),
        (-2.0 + 6.0 * xi + phi) / (d * l),
    ];
    (n, dn, r, dr)
}

/// Local 8-DOF indices of the x-z plane DOFs `[x1, beta1, x2, beta2]`.
const XZ: [usize; 4] = [X, BETA, 4 + X, 4 + BETA];
/// Local 8-DOF indices of the y-z plane DOFs `[y1, alpha1, y2, alpha2]`.
const YZ: [usize; 4] = [Y, ALPHA, 4 + Y, 4 + ALPHA];
/// The y-z plane uses the x-z fields with `(y, -alpha)`.
const YZ_SIGN: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Scatters a planar 4x4 matrix into both planes of an 8x8 element matrix.
fn both_planes(p: &[[f64; 4]; 4]) -> Mat<f64> {
    let mut out = Mat::zeros(8, 8);
    for i in 0..4 {
        for j in 0..4 {
            out[(XZ[i], XZ[j])] = p[i][j];
            out[(YZ[i], YZ[j])] = YZ_SIGN[i] * YZ_SIGN[j] * p[i][j];
        }
    }
    out
}

impl RotorElement for ShaftElement {
    fn nodes(&self) -> Vec<NodeId> {
        vec![self.node, NodeId(self.node.0 + 1)]
    }

    fn mass(&self) -> Mat<f64> {
        both_planes(&self.planar().m)
    }

    fn stiffness(&self, _speed: f64) -> Mat<f64> {
        both_planes(&self.planar().k)
    }

    fn damping(&self, _speed: f64) -> Mat<f64> {
        match self.rayleigh {
            None => Mat::zeros(8, 8),
            Some(r) => {
                let p = self.planar();
                let c: [[f64; 4]; 4] = std::array::from_fn(|i| {
                    std::array::from_fn(|j| r.mass * p.m[i][j] + r.stiffness * p.k[i][j])
                });
                both_planes(&c)
            }
        }
    }

    fn gyroscopic(&self) -> Mat<f64> {
        let mut g = Mat::zeros(8, 8);
        if !self.gyroscopic {
            return g;
        }
        // beta(s) = R q_xz, alpha(s) = -R q_yz with q_yz = (y, -alpha) signs.
        let jp = self.material.density * 2.0 * self.second_moment();
        let rr = self.planar().rr;
        for i in 0..4 {
            for j in 0..4 {
                // G[alpha_i, beta_j] = + jp int (alpha-field_i)(beta-field_j)
                let v = jp * (-YZ_SIGN[i]) * rr[i][j];
                g[(YZ[i], XZ[j])] += v;
                g[(XZ[j], YZ[i])] -= v;
            }
        }
        g
    }
}
