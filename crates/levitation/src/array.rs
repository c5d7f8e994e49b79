//! Coil arrays: arbitrary lists of coils, and the planar ring arrangements of
//! the LGMSS (Groom, NASA TM-112868, figure 1).

use serde::{Deserialize, Serialize};

use crate::coil::{Coil, Pose, Winding};
use crate::error::LevitationError;
use crate::field::FieldExpansion;
use crate::filament::LANES;

/// What every coil of a planar array has in common.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoilDesign {
    /// The winding (local frame, axis `+z`).
    pub winding: Winding,
    /// Number of turns.
    pub turns: u32,
    /// Current limit (A).
    pub current_limit: f64,
}

/// Coils on a circle of radius `radius` (m) about the array axis (global `z`)
/// at the azimuths `angles` (rad, from `+x` towards `+y`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ring {
    /// Location radius of the coil centres (m).
    pub radius: f64,
    /// Azimuths of the coil centres (rad).
    pub angles: Vec<f64>,
}

impl Ring {
    /// `count` coils equally spaced, the first at azimuth `offset` (rad).
    pub fn equally_spaced(radius: f64, count: usize, offset: f64) -> Self {
        let step = core::f64::consts::TAU / count.max(1) as f64;
        Self {
            radius,
            angles: (0..count).map(|k| offset + step * k as f64).collect(),
        }
    }
}

/// An ordered list of coils; coil `n` carries current `I[n]`.
///
/// Coil order is the order of the current vector, of the columns of the K
/// matrices (eq. 54) and of the input matrix B (eq. 48).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoilArray {
    coils: Vec<Coil>,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Why two coils overlap, if they do.
fn overlap(a: &Coil, b: &Coil) -> Option<String> {
    let (ca, cb) = (a.pose().centre(), b.pose().centre());
    let d = [cb[0] - ca[0], cb[1] - ca[1], cb[2] - ca[2]];
    let dist = dot(d, d).sqrt();
    let (ria, roa) = a.winding().radial_extent();
    let (rib, rob) = b.winding().radial_extent();
    let scale = roa.max(rob);
    let tol = 1e-9 * scale;
    let radial_overlap = ria <= rob + tol && rib <= roa + tol;
    if dist <= tol {
        if radial_overlap {
            return Some(format!(
                "same centre {ca:?} m and overlapping winding radii [{ria}, {roa}] m and [{rib}, {rob}] m"
            ));
        }
        return None;
    }
    let (na, nb) = (a.pose().axis(), b.pose().axis());
    if dot(na, nb).abs() < 1.0 - 1e-9 {
        return None;
    }
    let axial = dot(d, na);
    let planar = (dist * dist - axial * axial).max(0.0).sqrt();
    let half = 0.5 * (a.winding().height() + b.winding().height());
    if axial.abs() >= half + tol && !(half == 0.0 && axial.abs() <= tol) {
        return None;
    }
    let rings_overlap = if planar <= tol {
        radial_overlap
    } else {
        planar < roa + rob - tol && planar + rob > ria + tol && planar + roa > rib + tol
    };
    rings_overlap.then(|| {
        format!(
            "parallel axes, centres {planar} m apart in plane and {axial} m apart axially, windings of radii [{ria}, {roa}] m and [{rib}, {rob}] m intersect"
        )
    })
}

impl CoilArray {
    /// An array of the given coils (at least one). Coils whose windings
    /// overlap are rejected: same centre with overlapping radial ranges, or
    /// parallel axes with overlapping axial ranges and intersecting annuli.
    /// O(m^2) in the number of coils.
    pub fn new(coils: Vec<Coil>) -> Result<Self, LevitationError> {
        if coils.is_empty() {
            return Err(LevitationError::EmptyArray);
        }
        for i in 0..coils.len() {
            for j in i + 1..coils.len() {
                if let Some(reason) = overlap(&coils[i], &coils[j]) {
                    return Err(LevitationError::CoincidentCoils {
                        first: format!("#{} '{}'", i + 1, coils[i].name()),
                        second: format!("#{} '{}'", j + 1, coils[j].name()),
                        reason,
                    });
                }
            }
        }
        Ok(Self { coils })
    }

    /// A planar array: identical coils with axes along `+z`, their top faces
    /// in the plane `z = top_face_z` (m), on the given rings, listed ring by
    /// ring in the given order. Coil names are `ring <r> at <deg> deg`.
    pub fn planar_rings(
        design: &CoilDesign,
        rings: &[Ring],
        top_face_z: f64,
    ) -> Result<Self, LevitationError> {
        let zc = top_face_z - 0.5 * design.winding.height();
        let mut coils = Vec::new();
        for (r, ring) in rings.iter().enumerate() {
            if !(ring.radius.is_finite() && ring.radius >= 0.0) {
                return Err(LevitationError::InvalidParameter {
                    owner: format!("ring {}", r + 1),
                    parameter: "ring radius",
                    value: ring.radius,
                    valid: "the ring radius must be finite and >= 0 m",
                });
            }
            for &angle in &ring.angles {
                let centre = [ring.radius * angle.cos(), ring.radius * angle.sin(), zc];
                let pose = Pose::at(centre).map_err(|e| match e {
                    LevitationError::InvalidPose { reason, .. } => LevitationError::InvalidPose {
                        owner: format!("ring {} at {} deg", r + 1, angle.to_degrees()),
                        reason,
                    },
                    other => other,
                })?;
                let name = format!("ring {} at {} deg", r + 1, round_deg(angle));
                coils.push(Coil::new(
                    name,
                    design.winding,
                    design.turns,
                    design.current_limit,
                    pose,
                )?);
            }
        }
        Self::new(coils)
    }

    /// The documented eight-coil LGMSS configuration of issue 6, item 8: eight
    /// identical coils (winding radii 0.020..0.065 m, height 0.070 m, 2000
    /// turns, 30 A limit) with top faces in `z = -suspension_height`; inner ring
    /// of radius 0.10 m at 0, 90, 180, 270 deg, then outer ring of radius
    /// 0.25 m at 45, 135, 225, 315 deg. Names `inner 0 deg` ... `outer 315 deg`.
    pub fn lgmss_eight_coil(suspension_height: f64) -> Result<Self, LevitationError> {
        if !(suspension_height.is_finite() && suspension_height > 0.0) {
            return Err(LevitationError::InvalidParameter {
                owner: "eight-coil LGMSS array".into(),
                parameter: "suspension height",
                value: suspension_height,
                valid: "the suspension height must be finite and > 0 m",
            });
        }
        let design = Self::lgmss_coil_design();
        let quarter = core::f64::consts::FRAC_PI_2;
        let mut array = Self::planar_rings(
            &design,
            &[
                Ring::equally_spaced(0.10, 4, 0.0),
                Ring::equally_spaced(0.25, 4, 0.5 * quarter),
            ],
            -suspension_height,
        )?;
        for (n, coil) in array.coils.iter_mut().enumerate() {
            let ring = if n < 4 { "inner" } else { "outer" };
            let deg = 90 * (n % 4) + if n < 4 { 0 } else { 45 };
            *coil = Coil::new(
                format!("{ring} {deg} deg"),
                *coil.winding(),
                coil.turns(),
                coil.current_limit(),
                *coil.pose(),
            )?;
        }
        Ok(array)
    }

    /// The coil of [`Self::lgmss_eight_coil`]: radii 0.020..0.065 m, height
    /// 0.070 m, 2000 turns, 30 A.
    pub fn lgmss_coil_design() -> CoilDesign {
        CoilDesign {
            winding: Winding::Rectangular {
                inner_radius: 0.020,
                outer_radius: 0.065,
                height: 0.070,
            },
            turns: 2000,
            current_limit: 30.0,
        }
    }

    /// The coils, in current-vector order.
    pub fn coils(&self) -> &[Coil] {
        &self.coils
    }

    /// Number of coils `m`.
    pub fn len(&self) -> usize {
        self.coils.len()
    }

    /// Always false (an array has at least one coil); for API completeness.
    pub fn is_empty(&self) -> bool {
        self.coils.is_empty()
    }

    /// The per-coil current limits (A).
    pub fn current_limits(&self) -> Vec<f64> {
        self.coils.iter().map(Coil::current_limit).collect()
    }

    /// Checks that `currents` has one finite entry per coil.
    pub fn check_currents(&self, currents: &[f64]) -> Result<(), LevitationError> {
        if currents.len() != self.coils.len() {
            return Err(LevitationError::CurrentCountMismatch {
                expected: self.coils.len(),
                got: currents.len(),
            });
        }
        for (n, (c, &i)) in self.coils.iter().zip(currents).enumerate() {
            if !i.is_finite() {
                return Err(LevitationError::NonFiniteCurrent {
                    owner: format!("coil #{} '{}'", n + 1, c.name()),
                    value: i,
                });
            }
        }
        Ok(())
    }

    /// [`Self::check_currents`], plus `|I_n| <= limit_n` for every coil.
    pub fn check_current_limits(&self, currents: &[f64]) -> Result<(), LevitationError> {
        self.check_currents(currents)?;
        for (n, (c, &i)) in self.coils.iter().zip(currents).enumerate() {
            if i.abs() > c.current_limit() {
                return Err(LevitationError::CurrentLimitExceeded {
                    owner: format!("coil #{} '{}'", n + 1, c.name()),
                    current: i,
                    limit: c.current_limit(),
                });
            }
        }
        Ok(())
    }

    /// B (T) per ampere of every coil at `point` (m): entry `n` is coil `n`'s
    /// field for 1 A. Column `n` of the `K_x, K_y, K_z` rows. O(m).
    pub fn field_per_ampere(&self, point: [f64; 3]) -> Result<Vec<[f64; 3]>, LevitationError> {
        self.coils
            .iter()
            .map(|c| c.field_per_ampere(point))
            .collect()
    }

    /// B, `[dB]` and second-order gradients per ampere of every coil at
    /// `point`: the columns of the K matrices of eq. 54 (e.g. `K_xz[n] =
    /// out[n].gradient[0][2]`, `K_(xy)z[n] = out[n].second_gradient[0][1][2]`).
    pub fn expansion_per_ampere(
        &self,
        point: [f64; 3],
    ) -> Result<Vec<FieldExpansion>, LevitationError> {
        self.coils
            .iter()
            .map(|c| c.expansion_per_ampere(point))
            .collect()
    }

    /// Total B (T) at `point` for the current vector `currents` (A). O(m).
    pub fn field(&self, point: [f64; 3], currents: &[f64]) -> Result<[f64; 3], LevitationError> {
        self.check_currents(currents)?;
        let mut b = [0.0; 3];
        for (c, &i) in self.coils.iter().zip(currents) {
            let bc = c.field_per_ampere(point)?;
            for k in 0..3 {
                b[k] += i * bc[k];
            }
        }
        Ok(b)
    }

    /// Total B at many points (written to `out`, one entry per point). O(m N);
    /// parallel over points (rayon) above [`crate::PARALLEL_MIN_POINTS`].
    pub fn field_at_points(
        &self,
        points: &[[f64; 3]],
        currents: &[f64],
        out: &mut [[f64; 3]],
    ) -> Result<(), LevitationError> {
        if points.len() != out.len() {
            return Err(LevitationError::InvalidParameter {
                owner: "coil array".into(),
                parameter: "output length",
                value: out.len() as f64,
                valid: "the output slice must have one entry per point",
            });
        }
        self.check_currents(currents)?;
        crate::par::for_each_chunk(points, out, |ps, os| {
            pulp::Arch::new().dispatch(ArrayChunk {
                array: self,
                currents,
                ps,
                os,
            })
        })
    }

    /// Total B at one point, coil by coil.
    fn field_at(&self, p: [f64; 3], currents: &[f64]) -> Result<[f64; 3], LevitationError> {
        let mut b = [0.0; 3];
        for (c, &i) in self.coils.iter().zip(currents) {
            let bc = c.field_per_ampere(p)?;
            for k in 0..3 {
                b[k] += i * bc[k];
            }
        }
        Ok(b)
    }

    /// Total B, `[dB]` and second-order gradients at `point` for `currents`.
    pub fn expansion(
        &self,
        point: [f64; 3],
        currents: &[f64],
    ) -> Result<FieldExpansion, LevitationError> {
        self.check_currents(currents)?;
        let mut e = FieldExpansion::zero();
        for (c, &i) in self.coils.iter().zip(currents) {
            e.add_scaled(&c.expansion_per_ampere(point)?, i);
        }
        Ok(e)
    }
}

fn round_deg(angle: f64) -> f64 {
    (angle.to_degrees() * 1e6).round() / 1e6
}

/// One chunk of [`CoilArray::field_at_points`]: blocks of [`LANES`] points,
/// each coil by the vectorized filament kernel where it applies, run with
/// the processor's vector instructions. A block with a point the kernel does
/// not cover goes point by point, so errors name the first offending point.
struct ArrayChunk<'a> {
    array: &'a CoilArray,
    currents: &'a [f64],
    ps: &'a [[f64; 3]],
    os: &'a mut [[f64; 3]],
}

impl pulp::WithSimd for ArrayChunk<'_> {
    type Output = Result<(), LevitationError>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        let (array, currents) = (self.array, self.currents);
        let mut blocks = self.ps.chunks_exact(LANES);
        let mut outs = self.os.chunks_exact_mut(LANES);
        for (pb, ob) in (&mut blocks).zip(&mut outs) {
            let Ok(pb) = <&[[f64; 3]; LANES]>::try_from(pb) else {
                continue;
            };
            let mut acc = [[0.0; 3]; LANES];
            for (c, &i) in array.coils.iter().zip(currents) {
                match c.filament_lanes(pb) {
                    Some(b) => {
                        for (a, bl) in acc.iter_mut().zip(&b) {
                            for k in 0..3 {
                                a[k] += i * bl[k];
                            }
                        }
                    }
                    None => {
                        for (a, p) in acc.iter_mut().zip(pb) {
                            let bl = c.field_per_ampere(*p)?;
                            for k in 0..3 {
                                a[k] += i * bl[k];
                            }
                        }
                    }
                }
            }
            ob.copy_from_slice(&acc);
        }
        for (o, p) in outs.into_remainder().iter_mut().zip(blocks.remainder()) {
            *o = array.field_at(*p, currents)?;
        }
        Ok(())
    }
}
