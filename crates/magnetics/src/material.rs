//! Magnetic materials: the constitutive law H(B) of iron paths (spec 2.2).
//!
//! Three kinds, as in spec 2.2.1 ("simplest", "add saturation", "use smooth B-H curve"):
//!
//! - [`Material::Linear`]: `B = mu0 mu_r H`;
//! - [`Material::IdealSaturation`]: linear up to `B_sat`, then the free-space slope
//!   (see [`Material::ideal_saturation`] for exactly what the solver sees);
//! - [`Material::Curve`]: a smooth [`BhCurve`] through tabulated `(H, B)` points.
//!
//! The solver only needs `H(B)` ([`Material::h_of_b`]) and its derivative
//! ([`Material::dh_db`]); both are odd / even in `B` respectively (no hysteresis).
//! Named presets carry the saturation densities of spec Table 2.2 ([`MaterialPreset`]).

use crate::error::{MagneticsError, Result};

/// Permeability of free space, H/m (the exact pre-2019 SI value used by the reference text).
pub const MU0: f64 = 4.0e-7 * std::f64::consts::PI;

/// Fraction of `B_sat` over which the ideal-saturation law blends from the iron slope
/// to the free-space slope (half-width of the blend band).
pub const SATURATION_BLEND: f64 = 0.01;

/// A soft magnetic material of an iron path.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Material {
    /// `B = mu0 mu_r H` everywhere.
    Linear {
        /// Relative permeability mu_r (> 0).
        relative_permeability: f64,
    },
    /// Spec 2.2.1 "add saturation": `B = mu0 mu_r H` for `|B| < B_sat`; above it the
    /// slope `dB/dH` falls to `mu0` (see [`Material::ideal_saturation`]).
    IdealSaturation {
        /// A name for messages (`"3% silicon iron"`).
        name: String,
        /// Relative permeability mu_r below saturation (> 1).
        relative_permeability: f64,
        /// Saturation flux density B_sat, T (> 0).
        saturation: f64,
    },
    /// A smooth B-H curve through tabulated points.
    Curve(BhCurve),
}

impl Material {
    /// A linear material; errors unless `mu_r` is finite and positive.
    pub fn linear(relative_permeability: f64) -> Result<Self> {
        if !(relative_permeability.is_finite() && relative_permeability > 0.0) {
            return Err(MagneticsError::Material {
                material: "linear".into(),
                message: format!(
                    "relative permeability {relative_permeability} must be finite and > 0"
                ),
            });
        }
        Ok(Material::Linear {
            relative_permeability,
        })
    }

    /// Ideal saturation (spec 2.2.1) with relative permeability `mu_r` below `B_sat`.
    ///
    /// The text's law `B = min(mu H, B_sat)` leaves `H` undefined above `B_sat`, which a
    /// Newton solver cannot use. The solver instead sees, for `b = |B|`:
    ///
    /// - `b <= B_sat (1 - d)`: `H = b / (mu0 mu_r)` (the linear law);
    /// - `b >= B_sat (1 + d)`: slope `dH/dB = 1/mu0`, the asymptotic permeability of
    ///   spec 2.2.1 ("the asymptotic behavior is mu0"), so `B` exceeds `B_sat` only by
    ///   `mu0` times the extra field: very steep in `H`, but finite;
    /// - in between, `dH/dB` rises linearly from `1/(mu0 mu_r)` to `1/mu0`, so `H(B)`
    ///   is continuously differentiable (Newton converges quadratically),
    ///
    /// with `d =` [`SATURATION_BLEND`] (1 %). `H` is odd in `B`.
    /// Errors unless `mu_r > 1` and `B_sat > 0` are finite.
    pub fn ideal_saturation(
        name: impl Into<String>,
        relative_permeability: f64,
        saturation: f64,
    ) -> Result<Self> {
        let name = name.into();
        if !(relative_permeability.is_finite() && relative_permeability > 1.0) {
            return Err(MagneticsError::Material {
                material: name,
                message: format!(
                    "relative permeability {relative_permeability} must be finite and > 1"
                ),
            });
        }
        if !(saturation.is_finite() && saturation > 0.0) {
            return Err(MagneticsError::Material {
                material: name,
                message: format!("saturation flux density {saturation} T must be finite and > 0"),
            });
        }
        Ok(Material::IdealSaturation {
            name,
            relative_permeability,
            saturation,
        })
    }

    /// A named preset of spec Table 2.2 with relative permeability `mu_r` below
    /// saturation (the table gives no permeability) and `B_sat` =
    /// [`MaterialPreset::saturation`] (the lower end of the table's range).
    pub fn from_preset(preset: MaterialPreset, relative_permeability: f64) -> Result<Self> {
        Material::ideal_saturation(preset.name(), relative_permeability, preset.saturation())
    }

    /// A smooth B-H curve through `points = [(H, B), ...]` (see [`BhCurve::new`]).
    pub fn curve(name: impl Into<String>, points: &[(f64, f64)]) -> Result<Self> {
        Ok(Material::Curve(BhCurve::new(name, points)?))
    }

    /// The material's name for messages.
    pub fn name(&self) -> String {
        match self {
            Material::Linear {
                relative_permeability,
            } => format!("linear (mu_r = {relative_permeability})"),
            Material::IdealSaturation { name, .. } => name.clone(),
            Material::Curve(c) => c.name.clone(),
        }
    }

    /// Field strength H (A/m) at flux density `b` (T).
    pub fn h_of_b(&self, b: f64) -> f64 {
        match self {
            Material::Linear {
                relative_permeability,
            } => b / (MU0 * relative_permeability),
            Material::IdealSaturation {
                relative_permeability,
                saturation,
                ..
            } => b.signum() * saturated_h(b.abs(), *relative_permeability, *saturation).0,
            Material::Curve(c) => c.h_of_b(b),
        }
    }

    /// Differential reluctivity dH/dB (A/(m T)) at flux density `b` (T); always > 0.
    pub fn dh_db(&self, b: f64) -> f64 {
        match self {
            Material::Linear {
                relative_permeability,
            } => 1.0 / (MU0 * relative_permeability),
            Material::IdealSaturation {
                relative_permeability,
                saturation,
                ..
            } => saturated_h(b.abs(), *relative_permeability, *saturation).1,
            Material::Curve(c) => c.dh_db(b),
        }
    }

    /// True when H is proportional to B (the network is then solved by one factorization).
    pub fn is_linear(&self) -> bool {
        matches!(self, Material::Linear { .. })
    }

    /// The saturation flux density, T, where the material defines one: `B_sat` of an
    /// ideal-saturation material or preset, the stated `B_sat` of a curve.
    pub fn saturation(&self) -> Option<f64> {
        match self {
            Material::Linear { .. } => None,
            Material::IdealSaturation { saturation, .. } => Some(*saturation),
            Material::Curve(c) => c.saturation,
        }
    }
}

/// `(H, dH/dB)` of the ideal-saturation law at `b >= 0`.
fn saturated_h(b: f64, mu_r: f64, b_sat: f64) -> (f64, f64) {
    let k_iron = 1.0 / (MU0 * mu_r);
    let k_air = 1.0 / MU0;
    let b1 = b_sat * (1.0 - SATURATION_BLEND);
    let b2 = b_sat * (1.0 + SATURATION_BLEND);
    if b <= b1 {
        (k_iron * b, k_iron)
    } else if b < b2 {
        // dH/dB linear in b across the band; H is its integral.
        let s = (b - b1) / (b2 - b1);
        let slope = k_iron + (k_air - k_iron) * s;
        let h = k_iron * b + 0.5 * (k_air - k_iron) * s * (b - b1);
        (h, slope)
    } else {
        let h2 = k_iron * b2 + 0.5 * (k_air - k_iron) * (b2 - b1);
        (h2 + k_air * (b - b2), k_air)
    }
}

/// The saturating materials of spec Table 2.2 ("Typical Saturation Densities").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum MaterialPreset {
    /// 3% silicon iron: B_sat ~ 1.2 - 1.6 T.
    SiliconIron3,
    /// Vanadium permendur (Hyperco): B_sat ~ 2.2 - 2.4 T.
    VanadiumPermendur,
}

impl MaterialPreset {
    /// All presets, in table order.
    pub const ALL: [MaterialPreset; 2] = [
        MaterialPreset::SiliconIron3,
        MaterialPreset::VanadiumPermendur,
    ];

    /// The table's name of the material.
    pub fn name(self) -> &'static str {
        match self {
            MaterialPreset::SiliconIron3 => "3% silicon iron",
            MaterialPreset::VanadiumPermendur => "vanadium permendur (Hyperco)",
        }
    }

    /// The saturation-density range of Table 2.2, T: `(low, high)`.
    pub fn saturation_range(self) -> (f64, f64) {
        match self {
            MaterialPreset::SiliconIron3 => (1.2, 1.6),
            MaterialPreset::VanadiumPermendur => (2.2, 2.4),
        }
    }

    /// The preset's B_sat, T: the low end of the table's range, so load capacities
    /// computed from it are conservative (spec 2.12).
    pub fn saturation(self) -> f64 {
        self.saturation_range().0
    }

    /// Looks a preset up by name: `"silicon-iron"`, `"3% silicon iron"`, `"si-fe"`,
    /// `"vanadium-permendur"`, `"hyperco"` (case, spaces, `-` and `_` ignored).
    pub fn from_name(name: &str) -> Result<Self> {
        let key: String = name
            .chars()
            .filter(|c| !matches!(c, ' ' | '-' | '_' | '%'))
            .flat_map(char::to_lowercase)
            .collect();
        match key.as_str() {
            "siliconiron" | "3siliconiron" | "sife" | "siliconiron3" => {
                Ok(MaterialPreset::SiliconIron3)
            }
            "vanadiumpermendur" | "hyperco" | "permendur" | "cofe" => {
                Ok(MaterialPreset::VanadiumPermendur)
            }
            _ => Err(MagneticsError::Material {
                material: name.to_string(),
                message: "unknown preset; valid: \"silicon-iron\" (3% silicon iron), \
                          \"vanadium-permendur\" (Hyperco)"
                    .into(),
            }),
        }
    }
}

/// A smooth, monotone B-H curve through tabulated `(H, B)` points.
///
/// `B(H)` is the monotone piecewise-cubic Hermite interpolant of Fritsch and Carlson
/// (1980) through the points, with the origin prepended when the table does not start
/// there; `H(B)` is its exact inverse (safeguarded Newton on one cubic segment). Beyond
/// the last point the curve continues linearly with slope `mu0` (the saturated
/// asymptote), and the cubic's end slope is set to `mu0` too (when the Fritsch-Carlson
/// bound allows it), so `dH/dB` is continuous there. Negative `B` mirrors the curve
/// (`H(-B) = -H(B)`; no hysteresis).
///
/// # Performance
/// Each evaluation is a binary search over the `n` points, `O(log n)`, plus at most a
/// few dozen Newton steps on one cubic when inverting.
///
/// Serialized as its table (`name`, `points`, `saturation`); deserializing validates the
/// table like [`BhCurve::new`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "BhTable", into = "BhTable")]
pub struct BhCurve {
    /// A name for messages.
    pub name: String,
    /// Field strengths H, A/m, strictly increasing from 0.
    h: Vec<f64>,
    /// Flux densities B, T, strictly increasing from 0.
    b: Vec<f64>,
    /// dB/dH at each point, H/m.
    slope: Vec<f64>,
    /// The stated saturation flux density, T (for load capacity), if any.
    pub saturation: Option<f64>,
}

impl BhCurve {
    /// Builds the curve from `points = [(H, B), ...]` in A/m and T.
    ///
    /// Errors (naming the material and the 1-based row) when fewer than two points are
    /// given, a value is negative or not finite, H is not strictly increasing (unsorted
    /// or repeated), or B is not strictly increasing (not monotone).
    pub fn new(name: impl Into<String>, points: &[(f64, f64)]) -> Result<Self> {
        let name = name.into();
        let err = |message: String| MagneticsError::Material {
            material: name.clone(),
            message,
        };
        if points.len() < 2 {
            return Err(err(format!(
                "a B-H table needs at least 2 points (H, B), found {}",
                points.len()
            )));
        }
        for (row, &(h, b)) in points.iter().enumerate() {
            let row = row + 1;
            if !(h.is_finite() && b.is_finite()) {
                return Err(err(format!("row {row}: (H, B) = ({h}, {b}) is not finite")));
            }
            if h < 0.0 || b < 0.0 {
                return Err(err(format!(
                    "row {row}: (H, B) = ({h} A/m, {b} T) is negative; give the first-quadrant \
                     curve (H >= 0, B >= 0), the negative half is mirrored"
                )));
            }
        }
        for row in 1..points.len() {
            let (h0, b0) = points[row - 1];
            let (h1, b1) = points[row];
            if h1 <= h0 {
                return Err(err(format!(
                    "row {}: H = {h1} A/m does not exceed H = {h0} A/m of row {row}; \
                     the table must be sorted by strictly increasing H",
                    row + 1
                )));
            }
            if b1 <= b0 {
                return Err(err(format!(
                    "row {}: B = {b1} T does not exceed B = {b0} T of row {row}; \
                     a B-H curve must be monotone (B strictly increasing with H)",
                    row + 1
                )));
            }
        }
        let (first_h, first_b) = points[0];
        if (first_h == 0.0) != (first_b == 0.0) {
            return Err(err(format!(
                "row 1: (H, B) = ({first_h} A/m, {first_b} T); the curve passes through the \
                 origin, so H = 0 needs B = 0 and B = 0 needs H = 0"
            )));
        }
        let mut h = Vec::with_capacity(points.len() + 1);
        let mut b = Vec::with_capacity(points.len() + 1);
        if first_h > 0.0 {
            h.push(0.0);
            b.push(0.0);
        }
        for &(hi, bi) in points {
            h.push(hi);
            b.push(bi);
        }
        let slope = fritsch_carlson_slopes(&h, &b);
        Ok(BhCurve {
            name,
            h,
            b,
            slope,
            saturation: None,
        })
    }

    /// The same curve with a stated saturation flux density `b_sat` (T, > 0) for
    /// load-capacity checks.
    pub fn with_saturation(mut self, b_sat: f64) -> Result<Self> {
        if !(b_sat.is_finite() && b_sat > 0.0) {
            return Err(MagneticsError::Material {
                material: self.name,
                message: format!("saturation flux density {b_sat} T must be finite and > 0"),
            });
        }
        self.saturation = Some(b_sat);
        Ok(self)
    }

    /// The table points `(H, B)` the curve interpolates (origin included).
    pub fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.h.iter().copied().zip(self.b.iter().copied())
    }

    /// Flux density B (T) at field strength `h` (A/m).
    pub fn b_of_h(&self, h: f64) -> f64 {
        h.signum() * self.b_and_slope(h.abs()).0
    }

    /// Differential permeability dB/dH (H/m) at field strength `h` (A/m); always > 0.
    pub fn db_dh(&self, h: f64) -> f64 {
        self.b_and_slope(h.abs()).1
    }

    /// Field strength H (A/m) at flux density `b` (T): the inverse of [`BhCurve::b_of_h`].
    pub fn h_of_b(&self, b: f64) -> f64 {
        b.signum() * self.h_of_abs_b(b.abs())
    }

    /// Differential reluctivity dH/dB (A/(m T)) at flux density `b` (T).
    pub fn dh_db(&self, b: f64) -> f64 {
        let h = self.h_of_abs_b(b.abs());
        1.0 / self.b_and_slope(h).1
    }

    /// `(B, dB/dH)` at `h >= 0`.
    fn b_and_slope(&self, h: f64) -> (f64, f64) {
        let n = self.h.len();
        let (h_last, b_last) = (self.h[n - 1], self.b[n - 1]);
        if h >= h_last {
            return (b_last + MU0 * (h - h_last), MU0);
        }
        // Segment k with h[k] <= h < h[k+1].
        let k = self.h.partition_point(|&x| x <= h).saturating_sub(1);
        hermite(
            self.h[k],
            self.h[k + 1],
            self.b[k],
            self.b[k + 1],
            self.slope[k],
            self.slope[k + 1],
            h,
        )
    }

    /// H at `b >= 0`, inverting the monotone cubic on its segment.
    fn h_of_abs_b(&self, b: f64) -> f64 {
        let n = self.b.len();
        let (h_last, b_last) = (self.h[n - 1], self.b[n - 1]);
        if b >= b_last {
            return h_last + (b - b_last) / MU0;
        }
        let k = self.b.partition_point(|&x| x <= b).saturating_sub(1);
        let (mut lo, mut hi) = (self.h[k], self.h[k + 1]);
        // Start from the secant guess; keep a bracket so a poor Newton step bisects.
        let mut x = lo + (hi - lo) * (b - self.b[k]) / (self.b[k + 1] - self.b[k]);
        for _ in 0..100 {
            let (f, df) = self.b_and_slope(x);
            let r = f - b;
            if r > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let step = r / df;
            let mut next = x - step;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - x).abs() <= 1e-15 * (1.0 + x.abs()) || hi - lo <= 1e-14 * (1.0 + hi) {
                return next;
            }
            x = next;
        }
        x
    }
}

/// The serialized form of a [`BhCurve`]: its name, table and stated saturation.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BhTable {
    /// The material's name.
    pub name: String,
    /// `(H, B)` points, A/m and T.
    pub points: Vec<(f64, f64)>,
    /// Stated saturation flux density, T.
    #[serde(default)]
    pub saturation: Option<f64>,
}

impl TryFrom<BhTable> for BhCurve {
    type Error = MagneticsError;
    fn try_from(t: BhTable) -> Result<Self> {
        let c = BhCurve::new(t.name, &t.points)?;
        match t.saturation {
            Some(b) => c.with_saturation(b),
            None => Ok(c),
        }
    }
}

impl From<BhCurve> for BhTable {
    fn from(c: BhCurve) -> Self {
        BhTable {
            points: c.points().collect(),
            name: c.name,
            saturation: c.saturation,
        }
    }
}

/// Cubic Hermite value and derivative on `[x0, x1]`.
fn hermite(x0: f64, x1: f64, y0: f64, y1: f64, m0: f64, m1: f64, x: f64) -> (f64, f64) {
    let dx = x1 - x0;
    let t = (x - x0) / dx;
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let y = h00 * y0 + h10 * dx * m0 + h01 * y1 + h11 * dx * m1;
    let d00 = 6.0 * t2 - 6.0 * t;
    let d10 = 3.0 * t2 - 4.0 * t + 1.0;
    let d01 = -6.0 * t2 + 6.0 * t;
    let d11 = 3.0 * t2 - 2.0 * t;
    let dy = (d00 * y0 + d01 * y1) / dx + d10 * m0 + d11 * m1;
    (y, dy)
}

/// Fritsch-Carlson node slopes for strictly increasing data (all secants > 0).
///
/// Interior slopes start as the mean of the neighbouring secants; the end slopes are
/// one-sided (the last one is `mu0`, the saturated asymptote, when the bound allows).
/// Then each segment's pair `(alpha, beta) = (m_k, m_k+1) / secant` is pulled inside the
/// circle of radius 3, which guarantees a monotone cubic; with positive secants all
/// slopes stay positive, so `dB/dH > 0` everywhere.
fn fritsch_carlson_slopes(h: &[f64], b: &[f64]) -> Vec<f64> {
    let n = h.len();
    let secant: Vec<f64> = (0..n - 1)
        .map(|k| (b[k + 1] - b[k]) / (h[k + 1] - h[k]))
        .collect();
    let mut m = vec![0.0; n];
    m[0] = secant[0];
    for k in 1..n - 1 {
        m[k] = 0.5 * (secant[k - 1] + secant[k]);
    }
    let last = secant[n - 2];
    m[n - 1] = if MU0 <= 3.0 * last { MU0 } else { last };
    for k in 0..n - 1 {
        let alpha = m[k] / secant[k];
        let beta = m[k + 1] / secant[k];
        let r2 = alpha * alpha + beta * beta;
        if r2 > 9.0 {
            let tau = 3.0 / r2.sqrt();
            m[k] = tau * alpha * secant[k];
            m[k + 1] = tau * beta * secant[k];
        }
    }
    m
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, reason = "tests")]
    use super::*;

    #[test]
    fn ideal_saturation_is_c1_at_band_edges() {
        let m = Material::ideal_saturation("si", 3000.0, 1.2).unwrap();
        for &b in &[1.2 * 0.99, 1.2 * 1.01] {
            let e = 1e-9;
            let fd = (m.h_of_b(b + e) - m.h_of_b(b - e)) / (2.0 * e);
            assert!((fd - m.dh_db(b)).abs() <= 1e-4 * m.dh_db(b + e));
        }
    }
}
