//! The field of a circular filament loop: the kernel shared by every coil type.
//!
//! # Formulation
//!
//! For a loop of radius `a` in the local plane `z = 0`, centred at the origin,
//! current `I` counter-clockwise about `+z`, Biot-Savart gives, with
//! `s = x^2 + y^2`, `u = a^2 + s + z^2`, `w = 2 a rho` and the averages
//! `J0 = <D^{-3/2}>`, `J1 = <cos(phi) D^{-3/2}>` over `phi` of
//! `D = u - w cos(phi)`:
//!
//! ```text
//! B_x = (mu0 I a / 2) z x H,   B_y = (mu0 I a / 2) z y H,   H = J1 / rho,
//! B_z = (mu0 I a / 2) (a J0 - rho J1) = (mu0 I a / 2) (a (J0 - J1) + (a - rho) J1).
//! ```
//!
//! Two evaluations, chosen by `tau = (w/u)^2` (never both wrong):
//!
//! * `tau < 0.04` (near the axis and far away): `J0 = u^{-3/2} P0(tau)` and
//!   `H = 2 a u^{-5/2} P1(tau)` with the binomial series `P0, P1` (14 terms,
//!   truncation below `0.04^14 ~ 3e-20`). These are polynomials in `s`, so the
//!   field is analytic on the axis and its derivatives of any order are exact;
//!   no `1/rho` appears and nothing cancels.
//! * otherwise: Bulirsch's complete elliptic integral
//!   `cel(kc, kc^2, a, b)` with `kc^2 = alpha^2 / beta^2`,
//!   `alpha^2 = (a - rho)^2 + z^2` computed directly (accurate next to the wire),
//!   `beta^2 = (a + rho)^2 + z^2`:
//!   `J1 = 2/(pi beta^3) cel(kc, kc^2, -1, 1)` and
//!   `J0 - J1 = 2/(pi beta^3) cel(kc, kc^2, 2, 0)`, whose integrand is positive.
//!   In this branch `kc <= 0.82`, so the one sign change of the `J1` integrand
//!   costs at most a factor of about 4 in rounding.
//!
//! Both branches are generic over the crate's scalar type, so the same code
//! yields B, `[dB]` and the second-order gradients by exact forward-mode
//! differentiation. Cost: O(1) per point, about 5 `cel` iterations (quadratic
//! convergence; more only within ~1e-6 radii of the wire).
//!
//! # The f64 kernel
//!
//! [`CircularLoop::field`] and [`CircularLoop::field_at_points`] need only
//! the value, and use a second implementation of the same two branches
//! (`loop_lanes`): the elliptic pair comes from the arithmetic-geometric mean
//! of `beta` and `alpha` (two to four steps of one square root each in the
//! bulk), and a single division serves `H`, `J1` and `J0 - J1`; no `1/rho`,
//! no data-dependent branch per point. Batches go through it sixteen points
//! at a time, all lanes taking the same number of AGM steps, so the compiler
//! vectorizes it. It agrees with the generic kernel to a few units of
//! rounding (tests/fast_kernel.rs: 1e-13 relative to |B|, observed below
//! 5e-15), and is about 2.5 times faster per point on one thread.

use crate::error::LevitationError;
use crate::field::{FieldExpansion, MU_0};
use crate::jet::{Jet2, Real};

/// Series branch threshold on `tau = (2 a rho / u)^2`.
const SERIES_TAU_MAX: f64 = 0.04;
/// Number of series terms.
const N_SERIES: usize = 14;
/// Smallest accepted distance to the wire, relative to the loop radius.
pub(crate) const WIRE_REL: f64 = 1e-12;

/// The coefficients of `P0` and `P1` (see the module docs).
const fn series_coefficients() -> ([f64; N_SERIES], [f64; N_SERIES]) {
    // c[m] = (3/2)_m / m!  (binomial series of (1 - y)^{-3/2})
    let mut c = [0.0; 2 * N_SERIES + 2];
    c[0] = 1.0;
    let mut m = 0;
    while m + 1 < 2 * N_SERIES + 2 {
        c[m + 1] = c[m] * (m as f64 + 1.5) / (m as f64 + 1.0);
        m += 1;
    }
    // mean of cos^{2n}(phi) = (1/2)_n / n!
    let mut mc = [0.0; N_SERIES + 1];
    mc[0] = 1.0;
    let mut n = 0;
    while n < N_SERIES {
        mc[n + 1] = mc[n] * (2.0 * n as f64 + 1.0) / (2.0 * n as f64 + 2.0);
        n += 1;
    }
    let mut p0 = [0.0; N_SERIES];
    let mut p1 = [0.0; N_SERIES];
    let mut n = 0;
    while n < N_SERIES {
        p0[n] = c[2 * n] * mc[n];
        p1[n] = c[2 * n + 1] * mc[n + 1];
        n += 1;
    }
    (p0, p1)
}

const COEFFS: ([f64; N_SERIES], [f64; N_SERIES]) = series_coefficients();

#[inline(always)]
fn horner<T: Real>(c: &[f64; N_SERIES], t: T) -> T {
    let mut acc = T::cst(c[N_SERIES - 1]);
    for &ck in c[..N_SERIES - 1].iter().rev() {
        acc = acc * t + ck;
    }
    acc
}

/// Bulirsch's `cel(kc, kc^2, a, b)` for the two pairs `(a, b) = (-1, 1)` and
/// `(2, 0)` at once (the recursion is linear in `(a, b)`). `kc` in `(0, 1)`.
#[inline(always)]
fn cel_pair<T: Real>(kc0: T) -> (T, T) {
    // Convergence test on the value part; quadratic convergence makes the
    // result (and its derivative parts) exact to rounding once the relative
    // step is below 1e-9.
    const CA: f64 = 1e-9;
    let mut kc = kc0;
    let mut e = kc;
    let mut m = T::cst(1.0);
    let mut p = kc; // sqrt(p) with p = kc^2
    let mut a1 = T::cst(-1.0);
    let mut b1 = kc.recip(); // b / sqrt(p)
    let mut a2 = T::cst(2.0);
    let mut b2 = T::cst(0.0);
    for _ in 0..64 {
        let rp = p.recip();
        let g = e * rp;
        let f1 = a1;
        a1 = a1 + b1 * rp;
        b1 = (b1 + f1 * g) * 2.0;
        let f2 = a2;
        a2 = a2 + b2 * rp;
        b2 = (b2 + f2 * g) * 2.0;
        p = g + p;
        let gm = m;
        m = kc + m;
        if (gm.re() - kc.re()).abs() <= gm.re() * CA {
            break;
        }
        kc = e.sqrt() * 2.0;
        e = kc * m;
    }
    let den = (m * (m + p)).recip() * core::f64::consts::FRAC_PI_2;
    ((a1 * m + b1) * den, (a2 * m + b2) * den)
}

/// Relative size of `c_n / a_n` at which the AGM of [`loop_lanes`] stops: one
/// more step and Gauss's correction `M = a - c^2 / (4 a)` then leave a
/// relative error of order `TOL^8 / 3000 < 1e-19`.
const AGM_TOL: f64 = 1e-2;
/// Upper bound on AGM steps (7 suffice at `WIRE_REL`).
const AGM_MAX_STEPS: usize = 40;
/// Radii (m) for which every intermediate of [`loop_lanes`] stays within the
/// normal f64 range (its one division takes a product of ten lengths, between
/// about `1e-28 a^10` next to the wire and `1e9 a^10`).
const FAST_RADIUS_MIN: f64 = 1e-25;
/// See [`FAST_RADIUS_MIN`].
const FAST_RADIUS_MAX: f64 = 1e25;
/// Points per block of the batch kernel: four AVX2 vectors of independent
/// dependency chains for the pipelined square roots (measured fastest of 4,
/// 8, 16 and 32; the lanes of a block take the same number of AGM steps).
pub(crate) const LANES: usize = 16;

/// The f64 loop kernel for `N` points at once, written lane by lane so that
/// it vectorizes: `[B_x, B_y, B_z] / (mu0 I a / 2)` in the local frame and,
/// per lane, whether the point is off the wire (`alpha^2 > (WIRE_REL a)^2`;
/// lanes on the wire or with non-finite values hold garbage). Same formulas
/// and branch rule as [`loop_kernel`] (module docs), but the elliptic branch
/// uses the arithmetic-geometric mean `M = AGM(beta, alpha)` (steps
/// `a' = (a + b)/2`, `b' = sqrt(a b)`, `c' = (a - b)/2`, from `a = beta`,
/// `b = alpha`) and `C = sum_{n>=1} 2^(n-1) c_n^2` instead of `cel`. With
/// `W = 2 a rho` and `u = (alpha^2 + beta^2) / 2`, the Legendre forms
/// `J1 = 2/(pi beta^3) (B/kc^2 - D)` and `J0 - J1 = 4/(pi beta^3) D` (`B`,
/// `D` the associate complete integrals, `m = 4 a rho / beta^2`) become
///
/// ```text
/// J1 = (W^2 - u C) / (W alpha^2 beta^2 M),   J0 - J1 = (W + C) / (W beta^2 M),
/// H = J1 / rho = 2 a (W^2 - u C) / (W^2 alpha^2 beta^2 M),
/// ```
///
/// so one division serves all three and no `1/rho` appears. `W^2 - u c_1^2`
/// is taken in the cancellation-free form
/// `(beta - alpha)^2 (beta^2 + 4 alpha beta + alpha^2) / 8`; the rest of
/// `u C` removes at most a factor `ln(4/kc)/2` (15 at `WIRE_REL`) of
/// accuracy. All lanes take the same number of AGM steps (the most any lane
/// needs: 2 for `kc` near 0.8, 4 at `kc = 0.1`, 7 at `WIRE_REL`).
#[inline(always)]
#[allow(clippy::needless_range_loop, reason = "lane loops vectorize")]
pub(crate) fn loop_lanes<const N: usize>(p: &[[f64; 3]; N], a: f64) -> ([[f64; 3]; N], [bool; N]) {
    let lim2 = (WIRE_REL * a) * (WIRE_REL * a);
    let a2 = a * a;
    // Plain lane loops (array::from_fn and map are not reliably inlined into
    // the vector-dispatched callers).
    let (mut x, mut y, mut z) = ([0.0; N], [0.0; N], [0.0; N]);
    for i in 0..N {
        [x[i], y[i], z[i]] = p[i];
    }
    let mut s = [0.0; N];
    let mut z2 = [0.0; N];
    let mut u = [0.0; N];
    let mut series = [false; N];
    for i in 0..N {
        s[i] = x[i] * x[i] + y[i] * y[i];
        z2[i] = z[i] * z[i];
        u[i] = s[i] + z2[i] + a2;
        // tau = 4 a^2 s / u^2 < SERIES_TAU_MAX, without the division
        series[i] = 4.0 * a2 * s[i] < SERIES_TAU_MAX * u[i] * u[i];
    }
    // per lane: z H and the axial component
    let mut zh = [0.0; N];
    let mut bz = [0.0; N];
    let mut ok = [true; N];
    if series.iter().any(|&b| b) {
        for i in 0..N {
            let ru = 1.0 / u[i];
            let tau = s[i] * ru * ru * (4.0 * a2);
            let p0 = horner(&COEFFS.0, tau);
            let p1 = horner(&COEFFS.1, tau);
            let u_m32 = ru * ru.sqrt();
            let h = u_m32 * ru * p1 * (2.0 * a);
            zh[i] = z[i] * h;
            bz[i] = u_m32 * p0 * a - s[i] * h;
        }
    }
    if !series.iter().all(|&b| b) {
        let mut rho = [0.0; N];
        let mut dr = [0.0; N];
        let mut alpha2 = [0.0; N];
        let mut beta2 = [0.0; N];
        for i in 0..N {
            rho[i] = s[i].sqrt();
            dr[i] = a - rho[i];
            alpha2[i] = dr[i] * dr[i] + z2[i];
            let rp = rho[i] + a;
            beta2[i] = rp * rp + z2[i];
            ok[i] = series[i] || alpha2[i] > lim2;
            // lanes that take the series, lie on the wire or are not finite
            // run the AGM on (1, 1), which stops at once
            let ell = !series[i] && alpha2[i] > lim2 && beta2[i] < f64::INFINITY;
            alpha2[i] = if ell { alpha2[i] } else { 1.0 };
            beta2[i] = if ell { beta2[i] } else { 1.0 };
        }
        let mut first = [0.0; N];
        let mut c1sq = [0.0; N];
        let mut am = [0.0; N];
        let mut bm = [0.0; N];
        for i in 0..N {
            let alpha = alpha2[i].sqrt();
            let beta = beta2[i].sqrt();
            let d = beta - alpha;
            first[i] = d * d * (beta2[i] + 4.0 * alpha * beta + alpha2[i]) * 0.125;
            c1sq[i] = 0.25 * d * d;
            am[i] = 0.5 * (beta + alpha);
            bm[i] = (alpha * beta).sqrt();
        }
        let mut tail = [0.0; N]; // sum_{n>=2} 2^(n-1) c_n^2
        let mut weight = 1.0;
        for _ in 0..AGM_MAX_STEPS {
            weight *= 2.0;
            let mut done = true;
            for i in 0..N {
                let c = 0.5 * (am[i] - bm[i]);
                tail[i] += weight * c * c;
                let an = 0.5 * (am[i] + bm[i]);
                done &= c <= AGM_TOL * an;
                bm[i] = (am[i] * bm[i]).sqrt();
                am[i] = an;
            }
            if done {
                break;
            }
        }
        weight *= 2.0;
        for i in 0..N {
            let c = 0.5 * (am[i] - bm[i]);
            let tail = tail[i] + weight * c * c;
            let an = 0.5 * (am[i] + bm[i]);
            // 1/M = an / (an^2 - c^2/4)
            let w = 2.0 * a * rho[i];
            let r = an / (w * w * alpha2[i] * beta2[i] * (an * an - 0.25 * c * c));
            let nr = (first[i] - 0.5 * (alpha2[i] + beta2[i]) * tail) * r;
            let j01 = (w + c1sq[i] + tail) * w * alpha2[i] * r;
            let zh_e = z[i] * nr * (2.0 * a);
            let bz_e = j01 * a + dr[i] * (nr * w);
            zh[i] = if series[i] { zh[i] } else { zh_e };
            bz[i] = if series[i] { bz[i] } else { bz_e };
        }
    }
    let mut b = [[0.0; 3]; N];
    for i in 0..N {
        b[i] = [zh[i] * x[i], zh[i] * y[i], bz[i]];
    }
    (b, ok)
}

/// One point of [`loop_lanes`]: the f64 counterpart of [`loop_kernel`].
#[inline(always)]
/// True when the f64 kernel [`loop_kernel_f64`] covers loops of radius `a` (its one
/// division uses a product of lengths that must neither overflow nor underflow).
pub(crate) fn fast_radius(a: f64) -> bool {
    (FAST_RADIUS_MIN..=FAST_RADIUS_MAX).contains(&a)
}

pub(crate) fn loop_kernel_f64(x: f64, y: f64, z: f64, a: f64) -> Kernel<f64> {
    let (b, ok) = loop_lanes(&[[x, y, z]], a);
    if ok[0] {
        Kernel::Field(b[0])
    } else {
        let rho = (x * x + y * y).sqrt();
        let dr = a - rho;
        Kernel::OnWire((dr * dr + z * z).sqrt())
    }
}

/// Result of the kernel: B per unit `mu0 I a / 2`, or the distance to the wire
/// when the point is on it.
pub(crate) enum Kernel<T> {
    /// `[B_x, B_y, B_z] / (mu0 I a / 2)` in the local frame.
    Field([T; 3]),
    /// The point is within `WIRE_REL * a` of the wire; its distance.
    OnWire(f64),
}

/// The loop kernel in the local frame (see the module docs). `a > 0`.
#[inline(always)]
pub(crate) fn loop_kernel<T: Real>(x: T, y: T, z: T, a: f64) -> Kernel<T> {
    let s = x * x + y * y;
    let z2 = z * z;
    let u = s + z2 + a * a;
    let ru = u.recip();
    let tau = s * ru * ru * (4.0 * a * a);
    if tau.re() < SERIES_TAU_MAX {
        let p0 = horner(&COEFFS.0, tau);
        let p1 = horner(&COEFFS.1, tau);
        let u_m32 = ru * ru.sqrt();
        let j0 = u_m32 * p0;
        let h = u_m32 * ru * p1 * (2.0 * a);
        let zh = z * h;
        Kernel::Field([zh * x, zh * y, j0 * a - s * h])
    } else {
        let rho = s.sqrt();
        let dr = -rho + a;
        let alpha2 = dr * dr + z2;
        if alpha2.re() <= (WIRE_REL * a) * (WIRE_REL * a) {
            return Kernel::OnWire(alpha2.re().sqrt());
        }
        let rp = rho + a;
        let beta2 = rp * rp + z2;
        let kc = (alpha2 / beta2).sqrt();
        let (c1, c01) = cel_pair(kc);
        let pref = (beta2 * beta2.sqrt()).recip() * core::f64::consts::FRAC_2_PI;
        let j1 = pref * c1;
        let j01 = pref * c01;
        let zh = z * j1 / rho;
        Kernel::Field([zh * x, zh * y, j01 * a + dr * j1])
    }
}

/// The field expansion of a kernel evaluated with [`Jet2`] components.
#[allow(clippy::needless_range_loop, reason = "tensor indices read clearer")]
pub(crate) fn expansion_from_jets(b: &[Jet2; 3]) -> FieldExpansion {
    use crate::jet::SYM;
    let mut e = FieldExpansion::zero();
    for i in 0..3 {
        e.b[i] = b[i].v;
        for j in 0..3 {
            e.gradient[i][j] = b[i].g[j];
            for k in 0..3 {
                e.second_gradient[i][j][k] = b[i].h[SYM[j][k]];
            }
        }
    }
    e
}

/// A single circular filament loop at the origin of its own frame.
///
/// Radius `radius` (m), in the plane `z = 0`, positive current counter-clockwise
/// about `+z` (moment along `+z`). For loops elsewhere use [`crate::Coil`] with
/// [`crate::Winding::Filament`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CircularLoop {
    radius: f64,
}

impl CircularLoop {
    /// A loop of the given radius (m); it must be finite and positive.
    pub fn new(radius: f64) -> Result<Self, LevitationError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(LevitationError::InvalidParameter {
                owner: "circular loop".into(),
                parameter: "radius",
                value: radius,
                valid: "the radius must be finite and > 0 m",
            });
        }
        Ok(Self { radius })
    }

    /// The loop radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Whether the radius lies in the range of the f64 kernel, whose single
    /// division takes a product of ten lengths (outside, the generic kernel
    /// serves [`Self::field`] too).
    fn fast_kernel(&self) -> bool {
        fast_radius(self.radius)
    }

    fn owner(&self) -> String {
        format!("circular loop of radius {} m", self.radius)
    }

    fn check(&self, point: [f64; 3], current: f64) -> Result<(), LevitationError> {
        if !point.iter().all(|c| c.is_finite()) {
            return Err(LevitationError::NonFinitePoint {
                owner: self.owner(),
                point,
            });
        }
        if !current.is_finite() {
            return Err(LevitationError::NonFiniteCurrent {
                owner: self.owner(),
                value: current,
            });
        }
        Ok(())
    }

    fn on_wire(&self, point: [f64; 3], distance: f64) -> LevitationError {
        LevitationError::OnWire {
            owner: self.owner(),
            point,
            distance,
            limit: WIRE_REL * self.radius,
        }
    }

    /// Flux density B (T) at `point` (m) for `current` (A). O(1).
    pub fn field(&self, point: [f64; 3], current: f64) -> Result<[f64; 3], LevitationError> {
        self.check(point, current)?;
        let scale = MU_0 * current * self.radius * 0.5;
        let [x, y, z] = point;
        let kernel = if self.fast_kernel() {
            loop_kernel_f64(x, y, z, self.radius)
        } else {
            loop_kernel(x, y, z, self.radius)
        };
        match kernel {
            Kernel::Field(b) => Ok([b[0] * scale, b[1] * scale, b[2] * scale]),
            Kernel::OnWire(d) => Err(self.on_wire(point, d)),
        }
    }

    /// B at many points, written into `out` (same length as `points`).
    /// O(points); fails if any point is on the wire. Above
    /// [`crate::PARALLEL_MIN_POINTS`] points the work is split over the rayon
    /// thread pool (chunks of 1024 points). The points are evaluated in
    /// blocks of sixteen by the vectorized f64 kernel.
    pub fn field_at_points(
        &self,
        points: &[[f64; 3]],
        current: f64,
        out: &mut [[f64; 3]],
    ) -> Result<(), LevitationError> {
        if points.len() != out.len() {
            return Err(LevitationError::InvalidParameter {
                owner: self.owner(),
                parameter: "output length",
                value: out.len() as f64,
                valid: "the output slice must have one entry per point",
            });
        }
        if !(current.is_finite() && self.fast_kernel()) {
            // the per-point path (generic kernel for extreme radii) reports the
            // error of the first point
            return crate::par::for_each_point(points, out, |p| self.field(p, current));
        }
        let scale = MU_0 * current * self.radius * 0.5;
        crate::par::for_each_chunk(points, out, |ps, os| {
            pulp::Arch::new().dispatch(LoopChunk {
                lp: self,
                current,
                scale,
                ps,
                os,
            })
        })
    }

    /// B, `[dB]` and the second-order gradients at `point` for `current`,
    /// exact to rounding (forward-mode automatic differentiation of the same
    /// closed form). O(1), about 20 times the cost of [`Self::field`].
    pub fn expansion(
        &self,
        point: [f64; 3],
        current: f64,
    ) -> Result<FieldExpansion, LevitationError> {
        self.check(point, current)?;
        let scale = MU_0 * current * self.radius * 0.5;
        let [x, y, z] = [0, 1, 2].map(|i| Jet2::var(point[i], i));
        match loop_kernel(x, y, z, self.radius) {
            Kernel::Field(b) => Ok(expansion_from_jets(&b.map(|c| c * scale))),
            Kernel::OnWire(d) => Err(self.on_wire(point, d)),
        }
    }
}

/// One chunk of [`CircularLoop::field_at_points`] in blocks of [`LANES`]
/// points, run with the processor's vector instructions.
struct LoopChunk<'a> {
    lp: &'a CircularLoop,
    current: f64,
    scale: f64,
    ps: &'a [[f64; 3]],
    os: &'a mut [[f64; 3]],
}

impl pulp::WithSimd for LoopChunk<'_> {
    type Output = Result<(), LevitationError>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let (lp, current, scale) = (self.lp, self.current, self.scale);
        let mut blocks = self.ps.chunks_exact(LANES);
        let mut outs = self.os.chunks_exact_mut(LANES);
        for (pb, ob) in (&mut blocks).zip(&mut outs) {
            let fast = <&[[f64; 3]; LANES]>::try_from(pb).ok().and_then(|pb| {
                let (b, ok) = loop_lanes(pb, lp.radius);
                let finite = pb.iter().flatten().all(|c| c.is_finite());
                (finite && ok.iter().all(|&k| k)).then_some(b)
            });
            match fast {
                Some(b) => {
                    for (o, bi) in ob.iter_mut().zip(&b) {
                        *o = [bi[0] * scale, bi[1] * scale, bi[2] * scale];
                    }
                }
                // a point of this block is on the wire or not finite:
                // the single-point path names the first one
                None => {
                    for (o, p) in ob.iter_mut().zip(pb) {
                        *o = lp.field(*p, current)?;
                    }
                }
            }
        }
        for (o, p) in outs.into_remainder().iter_mut().zip(blocks.remainder()) {
            *o = lp.field(*p, current)?;
        }
        Ok(())
    }
}
