//! The centre of pressure of **one** wrench on a known plane: the paper's
//! Eqs 14–15 and the general line-of-action form, with the Jacobian that
//! carries the sensor noise into the point.
//!
//! ## The model
//! The tool presses on the plate at `p` with force `F`. About the sensor origin
//! that force has the moment `M = p × F`; written out,
//!
//! ```text
//! [Mx]   [  0   Fz  -Fy] [px]            Mx = py·Fz − pz·Fy
//! [My] = [-Fz    0   Fx] [py]    i.e.    My = pz·Fx − px·Fz
//! [Mz]   [ Fy  -Fx    0] [pz]            Mz = px·Fy − py·Fx
//! ```
//!
//! The matrix is `−[F]×`, of rank 2 (`F` itself is in its null space: sliding
//! `p` along the line of action changes nothing), so one coordinate must come
//! from elsewhere: the plate's plane `n · p = d`.
//!
//! *Sign note.* The paper prints this matrix as `[F]×` (the one with `−Fz` in
//! the first row), which is `F × p = −(p × F)`. With `M = p × F`, as the paper's
//! text says and as a sensor measures the moment of the applied force, the
//! matrix above is the right one; the paper's would mirror the point through
//! the sensor origin. The workcell note's `CoPx = −My/Fz, CoPy = Mx/Fz` (plate
//! surface through the origin) agrees with the matrix above.
//!
//! ## Eqs 14–15: one coordinate known ([`CopMethod::KnownCoordinate`])
//! On a plate `z = d` the first two rows give the point directly:
//!
//! ```text
//! px = (d·Fx − My) / Fz,    py = (Mx + d·Fy) / Fz,    pz = d
//! ```
//!
//! For a plane in any orientation the same equations are written in the
//! plane's own axes `(t1, t2, n)` ([`ContactPlane::basis`]). The third row is
//! not used: whatever is left of `M` about the normal, `τ = Mz − (px·Fy −
//! py·Fx)`, is a free moment about `n`, which is exactly what torsional friction
//! at a tool tip produces. It is returned as [`Cop::residual_moment`] `= τ·n`.
//!
//! Worked example (the numbers of the crate docs): `F = (0, 0, −20)` N and
//! `M = (800, 600, 0)` N·mm on the plate `z = 10` mm give
//! `px = (10·0 − 600)/(−20) = 30` mm and `py = (800 + 10·0)/(−20) = −40` mm.
//!
//! ## The line of action ([`CopMethod::LineOfAction`])
//! All points with `p × F = M⊥` (the part of `M` perpendicular to `F`) form the
//! wrench's line of action, `p(λ) = F × M / |F|² + λ·F`. It meets `n · p = d` at
//! `λ = (d − n · (F × M)/|F|²) / (n · F)`. Here the free moment is taken about
//! `F` instead of about `n`: the residual moment is `(M · F/|F|²)·F`.
//!
//! The two forms agree exactly whenever the wrench is that of a pure force
//! (`M · F = 0`), and for any wrench when the force is normal to the plate. They
//! differ when there is a free moment and the force is tilted; the tests check
//! both statements.
//!
//! ## Conditioning
//! Both forms divide by the force's normal component `n · F`, so a moment error
//! `δM` moves the point by about `|δM| / |n·F|`, and a force nearly parallel to
//! the plate is ill-conditioned. [`CopSolver`] refuses forces weaker than its
//! minimum ([`AcquireError::ForceTooSmall`]), forces that pull
//! ([`AcquireError::NotPressing`]) and forces closer to the plate than its
//! minimum angle ([`AcquireError::ForceNearlyParallel`]).
//!
//! ## Uncertainty
//! [`Cop::jacobian`] is `∂p/∂[M, F]` (3×6, moment columns first), so a wrench
//! covariance `Σ` gives the point covariance `J Σ Jᵀ` ([`Cop::covariance`]);
//! its component along `n` is zero because the point is on the plane. The plate
//! thickness tolerance `σd` adds `σd² · F Fᵀ / (n·F)²`.

use serde::{Deserialize, Serialize};

use framereg_core::{Matrix3, Point3, Vector3};
use nalgebra::Matrix3x6;

use crate::error::{AcquireError, require_non_negative, require_positive};
use crate::noise::SensorNoise;
use crate::plane::ContactPlane;
use crate::wrench::Wrench;

/// Which equations locate the point.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CopMethod {
    /// The paper's Eqs 14–15: the two moment equations along the plate, with
    /// the coordinate along the normal known from the plate. A free moment about
    /// the normal (torsional friction) does not bias it. The default.
    #[default]
    KnownCoordinate,
    /// The wrench's line of action `F × M / |F|² + λF` intersected with the
    /// plane. A free moment about the force does not bias it.
    LineOfAction,
}

/// Which force the sensor reports, which decides what "pressing" means. The
/// point itself does not depend on it (`F` and `M` change sign together).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceSense {
    /// The force the tool applies to the plate (pressing: `n · F < 0`). The
    /// default.
    #[default]
    OnPlate,
    /// The reaction, the force the plate applies to the tool (pressing:
    /// `n · F > 0`).
    OnTool,
}

impl ForceSense {
    /// The pressing component of `force` against a plane with unit normal `n`
    /// (positive when pressing), newtons.
    pub fn pressing_force(self, force: &Vector3, normal: &Vector3) -> f64 {
        match self {
            ForceSense::OnPlate => -normal.dot(force),
            ForceSense::OnTool => normal.dot(force),
        }
    }
}

/// The centre of pressure of one wrench, in the sensor frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cop {
    /// The contact point, sensor frame, length unit. It lies on the plane.
    pub point: Point3,
    /// `|F|`, newtons.
    pub force: f64,
    /// The pressing component of the force along the normal, newtons (> 0).
    pub normal_force: f64,
    /// The angle between the force and the plate, radians (`π/2` for a square
    /// press).
    pub plate_angle: f64,
    /// `M − p × F`, the part of the moment no contact point explains (a free
    /// moment: torsional friction, sensor cross-talk), newton × length unit.
    pub residual_moment: Vector3,
    /// `∂p/∂[M, F]`, 3×6, moment columns first.
    pub jacobian: Matrix3x6<f64>,
    /// `∂p/∂d`, the point's sensitivity to the plane offset: `F / (n·F)`.
    pub offset_sensitivity: Vector3,
}

impl Cop {
    /// The covariance of the point (length unit²) for a single reading with
    /// the sensor's per-sample and systematic noise and the plane's offset
    /// uncertainty: `J (Σ_sample + Σ_systematic) Jᵀ + σd² · s sᵀ` with
    /// `s = F/(n·F)`.
    ///
    /// ```
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::noise::SensorNoise;
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::Wrench;
    ///
    /// let solver = CopSolver::new(ContactPlane::horizontal(10.0)?);
    /// let cop = solver.solve(&Wrench::from_components([0.0, 0.0, -20.0, 800.0, 600.0, 0.0]))?;
    /// // 20 N·mm of moment noise at a 20 N press: 1 mm (the workcell note's rule).
    /// let noise = SensorNoise::new(1e-9, 20.0)?;
    /// let c = cop.covariance(&noise, 0.0);
    /// assert!((c[(0, 0)].sqrt() - 1.0).abs() < 1e-6);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn covariance(&self, noise: &SensorNoise, offset_std: f64) -> Matrix3 {
        let j = &self.jacobian;
        let s = &self.offset_sensitivity;
        j * noise.total() * j.transpose() + s * s.transpose() * (offset_std * offset_std)
    }
}

/// The largest force (newtons) a contact point is computed from. The fit
/// takes `|F|²` (the line of action), 2×2 determinants of the point's
/// covariance (about `(σ/|F|)⁴`) and sums of information matrices (about
/// `|F|²/σ²`): up to 1e50 N every one stays a normal number for any noise from
/// 1e-50 N to 1e50 N, and no sensor measures a millionth of it. (At 1e100 N
/// the determinants underflowed and the point came out NaN; at 1e300 N the
/// force's norm overflowed and the check reported "0.00° from the plate".) A
/// larger force is [`AcquireError::ForceOutOfRange`].
pub const MAX_FORCE: f64 = 1e50;

/// `|v|` without overflow or underflow for any finite `v`: the norm of `v`
/// divided by its largest component, times that component.
fn scaled_norm(v: &Vector3) -> f64 {
    let largest = v.amax();
    if largest == 0.0 || !largest.is_finite() {
        return largest;
    }
    (v / largest).norm() * largest
}

/// Locates the contact point of single wrenches on a known plane.
///
/// Defaults: [`CopMethod::KnownCoordinate`] (Eqs 14–15), [`ForceSense::OnPlate`],
/// minimum force 1 N, minimum angle between force and plate 30° (errors along
/// the plate grow as `1/sin(angle)`: ×2 at 30°).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CopSolver {
    plane: ContactPlane,
    method: CopMethod,
    sense: ForceSense,
    min_force: f64,
    min_plate_angle_deg: f64,
}

impl CopSolver {
    /// Default minimum force, newtons.
    pub const DEFAULT_MIN_FORCE: f64 = 1.0;
    /// Default minimum angle between force and plate, degrees.
    pub const DEFAULT_MIN_PLATE_ANGLE_DEG: f64 = 30.0;

    /// A solver for contacts on `plane` (sensor frame) with the defaults.
    ///
    /// ```
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::Wrench;
    ///
    /// let solver = CopSolver::new(ContactPlane::horizontal(10.0)?);
    /// let cop = solver.solve(&Wrench::from_components([0.0, 0.0, -20.0, 800.0, 600.0, 0.0]))?;
    /// assert!((cop.point.x - 30.0).abs() < 1e-12);
    /// assert!((cop.point.y + 40.0).abs() < 1e-12);
    /// assert_eq!(cop.point.z, 10.0);
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn new(plane: ContactPlane) -> Self {
        Self {
            plane,
            method: CopMethod::default(),
            sense: ForceSense::default(),
            min_force: Self::DEFAULT_MIN_FORCE,
            min_plate_angle_deg: Self::DEFAULT_MIN_PLATE_ANGLE_DEG,
        }
    }

    /// The same solver with another method.
    #[must_use]
    pub fn with_method(self, method: CopMethod) -> Self {
        Self { method, ..self }
    }

    /// The same solver for a sensor that reports the other force
    /// ([`ForceSense`]).
    #[must_use]
    pub fn with_force_sense(self, sense: ForceSense) -> Self {
        Self { sense, ..self }
    }

    /// The same solver with another minimum force, newtons (> 0).
    /// Default: 1 N.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] unless finite and positive.
    ///
    /// ```
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::plane::ContactPlane;
    /// let solver = CopSolver::new(ContactPlane::horizontal(10.0)?).with_min_force(5.0)?;
    /// assert_eq!(solver.min_force(), 5.0);
    /// assert!(solver.with_min_force(0.0).is_err());
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn with_min_force(self, min_force: f64) -> Result<Self, AcquireError> {
        require_positive("min_force", min_force)?;
        Ok(Self { min_force, ..self })
    }

    /// The same solver with another minimum angle between force and plate,
    /// **degrees**, in `[0, 90)`. Default: 30°.
    ///
    /// # Errors
    ///
    /// [`AcquireError::InvalidParameter`] outside `[0, 90)`.
    ///
    /// ```
    /// use framereg_acquire::cop::CopSolver;
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::Wrench;
    /// use framereg_acquire::AcquireError;
    /// // 10 N along the plate and 5 N into it: 26.6° from the plate.
    /// let oblique = Wrench::from_components([10.0, 0.0, -5.0, 0.0, 0.0, 0.0]);
    /// let strict = CopSolver::new(ContactPlane::horizontal(0.0)?);
    /// assert!(matches!(strict.solve(&oblique), Err(AcquireError::ForceNearlyParallel { .. })));
    /// assert!(strict.with_min_plate_angle_deg(20.0)?.solve(&oblique).is_ok());
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn with_min_plate_angle_deg(self, degrees: f64) -> Result<Self, AcquireError> {
        require_non_negative("min_plate_angle", degrees)?;
        if degrees >= 90.0 {
            return Err(AcquireError::invalid_parameter(
                "min_plate_angle",
                format!("must be below 90 degrees, got {degrees}"),
            ));
        }
        Ok(Self {
            min_plate_angle_deg: degrees,
            ..self
        })
    }

    /// The plane.
    pub fn plane(&self) -> &ContactPlane {
        &self.plane
    }

    /// The method.
    pub fn method(&self) -> CopMethod {
        self.method
    }

    /// The force sense.
    pub fn force_sense(&self) -> ForceSense {
        self.sense
    }

    /// The minimum force, newtons.
    pub fn min_force(&self) -> f64 {
        self.min_force
    }

    /// The minimum angle between force and plate, radians.
    pub fn min_plate_angle(&self) -> f64 {
        self.min_plate_angle_deg.to_radians()
    }

    /// The minimum angle between force and plate, degrees.
    pub fn min_plate_angle_deg(&self) -> f64 {
        self.min_plate_angle_deg
    }

    /// Checks that `wrench` is usable and returns its pressing force (N) and
    /// its angle to the plate (radians).
    ///
    /// # Errors
    ///
    /// [`AcquireError::NonFinite`], [`AcquireError::ForceOutOfRange`],
    /// [`AcquireError::ForceTooSmall`], [`AcquireError::NotPressing`],
    /// [`AcquireError::ForceNearlyParallel`].
    pub fn check(&self, wrench: &Wrench) -> Result<(f64, f64), AcquireError> {
        if !wrench.force.iter().all(|c| c.is_finite()) {
            return Err(AcquireError::NonFinite {
                what: "force".into(),
                index: 0,
            });
        }
        if !wrench.moment.iter().all(|c| c.is_finite()) {
            return Err(AcquireError::NonFinite {
                what: "moment".into(),
                index: 0,
            });
        }
        // `|F|` is finite for any finite force here, so the comparisons are total.
        let force = scaled_norm(&wrench.force);
        if force > MAX_FORCE {
            return Err(AcquireError::ForceOutOfRange {
                force,
                max_force: MAX_FORCE,
            });
        }
        if force < self.min_force {
            return Err(AcquireError::ForceTooSmall {
                force,
                min_force: self.min_force,
            });
        }
        let normal = self.plane.normal();
        let pressing = self.sense.pressing_force(&wrench.force, &normal);
        if pressing <= 0.0 {
            return Err(AcquireError::NotPressing {
                normal_force: pressing,
            });
        }
        let angle = (pressing / force).clamp(0.0, 1.0).asin();
        if angle < self.min_plate_angle() {
            return Err(AcquireError::ForceNearlyParallel {
                angle_deg: angle.to_degrees(),
                min_angle_deg: self.min_plate_angle_deg,
            });
        }
        Ok((pressing, angle))
    }

    /// The contact point of one wrench (sensor frame), with its Jacobian.
    ///
    /// # Errors
    ///
    /// As [`CopSolver::check`].
    ///
    /// ```
    /// use framereg_acquire::cop::{CopMethod, CopSolver};
    /// use framereg_acquire::plane::ContactPlane;
    /// use framereg_acquire::wrench::Wrench;
    /// use framereg_core::{Point3, Vector3};
    ///
    /// let plate = ContactPlane::new(Vector3::new(0.0, 0.6, 0.8), 10.0)?;
    /// let p = Point3::new(25.0, 2.0, 11.0); // 0.6·2 + 0.8·11 = 10: on the plate
    /// let wrench = Wrench::from_point_force(&p, Vector3::new(3.0, -4.0, -15.0));
    /// for method in [CopMethod::KnownCoordinate, CopMethod::LineOfAction] {
    ///     let cop = CopSolver::new(plate).with_method(method).solve(&wrench)?;
    ///     assert!((cop.point - p).norm() < 1e-9);
    /// }
    /// # Ok::<(), framereg_acquire::AcquireError>(())
    /// ```
    pub fn solve(&self, wrench: &Wrench) -> Result<Cop, AcquireError> {
        let (normal_force, plate_angle) = self.check(wrench)?;
        let frame = PlaneFrame::of(&self.plane);
        let (f, m) = frame.wrench_to_plane(wrench);
        let (u, v, j) = solve_in_plane(self.method, frame.d, &f, &m);
        let point = frame.point_from_plane(u, v);
        // Back to sensor axes: J = R [J'; 0] blockdiag(Rᵀ, Rᵀ).
        let r = &frame.r;
        let mut jacobian = Matrix3x6::zeros();
        for block in 0..2 {
            let mut j_plane = Matrix3::zeros();
            for row in 0..2 {
                for col in 0..3 {
                    j_plane[(row, col)] = j[row][3 * block + col];
                }
            }
            jacobian
                .fixed_view_mut::<3, 3>(0, 3 * block)
                .copy_from(&(r * j_plane * r.transpose()));
        }
        let n_dot_f = self.plane.normal().dot(&wrench.force);
        Ok(Cop {
            point,
            force: wrench.force.norm(),
            normal_force,
            plate_angle,
            residual_moment: wrench.moment - point.coords.cross(&wrench.force),
            jacobian,
            offset_sensitivity: wrench.force / n_dot_f,
        })
    }
}

/// `∂(u, v)/∂[M', F']`: the Jacobian of the plane coordinates of the point with
/// respect to the wrench in the plate's axes, as plain arrays (the fit's inner
/// loop runs it for every sample).
pub(crate) type PlaneJacobian = [[f64; 6]; 2];

/// The plate's own axes `R = [t1 t2 n]` (columns) and its offset `d`: in these
/// axes the plane is `z' = d` and both forms take their simplest shape. Every
/// formula here is covariant under rotations, so solving in the plate's axes
/// and rotating back is exact.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneFrame {
    /// `[t1 t2 n]`, columns.
    pub r: Matrix3,
    /// The offset `d`.
    pub d: f64,
}

impl PlaneFrame {
    pub(crate) fn of(plane: &ContactPlane) -> Self {
        let (t1, t2) = plane.basis();
        Self {
            r: Matrix3::from_columns(&[t1, t2, plane.normal()]),
            d: plane.offset(),
        }
    }

    /// `(Rᵀ F, Rᵀ M)`.
    pub(crate) fn wrench_to_plane(&self, wrench: &Wrench) -> ([f64; 3], [f64; 3]) {
        let rt = self.r.transpose();
        let f = rt * wrench.force;
        let m = rt * wrench.moment;
        ([f.x, f.y, f.z], [m.x, m.y, m.z])
    }

    /// `R (u, v, d)`.
    pub(crate) fn point_from_plane(&self, u: f64, v: f64) -> Point3 {
        Point3::from(self.r * Vector3::new(u, v, self.d))
    }

    /// A wrench covariance (`[M, F]`) in the plate's axes:
    /// `blockdiag(Rᵀ, Rᵀ) Σ blockdiag(R, R)`.
    pub(crate) fn covariance_to_plane(&self, sigma: &nalgebra::Matrix6<f64>) -> [[f64; 6]; 6] {
        let mut b = nalgebra::Matrix6::zeros();
        b.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&self.r.transpose());
        b.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.r.transpose());
        let c = b * sigma * b.transpose();
        let mut out = [[0.0; 6]; 6];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, value) in row.iter_mut().enumerate() {
                *value = c[(i, j)];
            }
        }
        out
    }
}

/// The point `(u, v)` on the plane `z' = d` and its Jacobian, for a wrench
/// `(f, m)` in the plate's axes (no checks: `f[2] != 0`).
pub(crate) fn solve_in_plane(
    method: CopMethod,
    d: f64,
    f: &[f64; 3],
    m: &[f64; 3],
) -> (f64, f64, PlaneJacobian) {
    match method {
        CopMethod::KnownCoordinate => known_coordinate(d, f, m),
        CopMethod::LineOfAction => line_of_action(d, f, m),
    }
}

/// Eqs 14–15 on `z' = d`: `u = (d·Fx − My)/Fz`, `v = (Mx + d·Fy)/Fz`.
fn known_coordinate(d: f64, f: &[f64; 3], m: &[f64; 3]) -> (f64, f64, PlaneJacobian) {
    let inv = 1.0 / f[2];
    let u = (d * f[0] - m[1]) * inv;
    let v = (m[0] + d * f[1]) * inv;
    // Columns [Mx, My, Mz, Fx, Fy, Fz].
    let j = [
        [0.0, -inv, 0.0, d * inv, 0.0, -u * inv],
        [inv, 0.0, 0.0, 0.0, d * inv, -v * inv],
    ];
    (u, v, j)
}

/// The line of action `a + λF`, `a = F × M / |F|²`, met with `z' = d`:
/// `λ = (d − a_z)/F_z`.
///
/// Jacobian: with the oblique projection `P = I − F e_zᵀ/F_z` onto the plane
/// along `F`, `dp = P (da + λ dF)`, so `∂p/∂M = P [F]× / |F|²` and
/// `∂p/∂F = P (−[M]×/|F|² − 2 a Fᵀ/|F|² + λ I)`; `(u, v)` are its first two
/// rows.
fn line_of_action(d: f64, f: &[f64; 3], m: &[f64; 3]) -> (f64, f64, PlaneJacobian) {
    let s = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    let a = [
        (f[1] * m[2] - f[2] * m[1]) / s,
        (f[2] * m[0] - f[0] * m[2]) / s,
        (f[0] * m[1] - f[1] * m[0]) / s,
    ];
    let lambda = (d - a[2]) / f[2];
    let u = a[0] + lambda * f[0];
    let v = a[1] + lambda * f[1];
    let cross = |x: &[f64; 3]| [[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]];
    let (fx, mx) = (cross(f), cross(m));
    let p = [[1.0, 0.0, -f[0] / f[2]], [0.0, 1.0, -f[1] / f[2]]];
    let mut j = [[0.0; 6]; 2];
    for row in 0..2 {
        for col in 0..3 {
            let mut jm = 0.0;
            let mut jf = 0.0;
            for k in 0..3 {
                jm += p[row][k] * fx[k][col] / s;
                let delta = if k == col { lambda } else { 0.0 };
                jf += p[row][k] * (-mx[k][col] / s - 2.0 * a[k] * f[col] / s + delta);
            }
            j[row][col] = jm;
            j[row][3 + col] = jf;
        }
    }
    (u, v, j)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate() -> ContactPlane {
        ContactPlane::new(Vector3::new(0.2, -0.3, 0.9), 7.5).unwrap()
    }

    fn wrench_on(plane: &ContactPlane, u: f64, v: f64, force: Vector3) -> (Point3, Wrench) {
        let (t1, t2) = plane.basis();
        let p = plane.origin() + t1 * u + t2 * v;
        (p, Wrench::from_point_force(&p, force))
    }

    fn numeric_jacobian(solver: &CopSolver, w: &Wrench) -> Matrix3x6<f64> {
        let mut j = Matrix3x6::zeros();
        let v = w.to_vector();
        for c in 0..6 {
            let h = 1e-6 * v[c].abs().max(1.0);
            let mut plus = v;
            plus[c] += h;
            let mut minus = v;
            minus[c] -= h;
            let pp = solver.solve(&Wrench::from_vector(&plus)).unwrap().point;
            let pm = solver.solve(&Wrench::from_vector(&minus)).unwrap().point;
            j.set_column(c, &((pp - pm) / (2.0 * h)));
        }
        j
    }

    #[test]
    fn closed_form_on_a_horizontal_plate() {
        let solver = CopSolver::new(ContactPlane::horizontal(10.0).unwrap());
        // F = (2, -1, -20) N at p = (30, -40, 10) mm.
        let p = Point3::new(30.0, -40.0, 10.0);
        let f = Vector3::new(2.0, -1.0, -20.0);
        let w = Wrench::from_point_force(&p, f);
        // By hand: M = p × F = (py·Fz − pz·Fy, pz·Fx − px·Fz, px·Fy − py·Fx)
        //   = (800 + 10, 20 + 600, −30 + 80) = (810, 620, 50).
        assert_eq!(w.moment, Vector3::new(810.0, 620.0, 50.0));
        // px = (d·Fx − My)/Fz = (20 − 620)/(−20) = 30;
        // py = (Mx + d·Fy)/Fz = (810 − 10)/(−20) = −40.
        let cop = solver.solve(&w).unwrap();
        assert!((cop.point - p).norm() < 1e-12);
        assert!(cop.residual_moment.norm() < 1e-12);
        assert_eq!(cop.normal_force, 20.0);
        assert!((cop.plate_angle - (20.0 / f.norm()).asin()).abs() < 1e-15);
    }

    #[test]
    fn both_forms_agree_on_pure_forces() {
        let plane = plate();
        for (k, force) in [
            Vector3::new(0.0, 0.0, -25.0),
            Vector3::new(4.0, -3.0, -18.0),
            Vector3::new(-9.0, 6.0, -11.0),
            -plane.normal() * 30.0 + Vector3::new(1.0, 2.0, 0.5),
        ]
        .into_iter()
        .enumerate()
        {
            let (p, w) = wrench_on(
                &plane,
                40.0 - 13.0 * k as f64,
                -25.0 + 7.0 * k as f64,
                force,
            );
            let a = CopSolver::new(plane).solve(&w).unwrap();
            let b = CopSolver::new(plane)
                .with_method(CopMethod::LineOfAction)
                .solve(&w)
                .unwrap();
            assert!((a.point - p).norm() < 1e-10, "{k}");
            assert!((b.point - p).norm() < 1e-10, "{k}");
            assert!(plane.signed_distance(&a.point).abs() < 1e-10);
        }
    }

    #[test]
    fn free_moments_separate_the_forms() {
        let plane = plate();
        let (p, w) = wrench_on(&plane, 12.0, -30.0, Vector3::new(4.0, -3.0, -18.0));
        let f_hat = w.force.normalize();
        let n = plane.normal();
        // Torsion about the normal: Eqs 14–15 are unbiased, the line of action is not.
        let twisted = w.with_free_moment(n * 50.0);
        let a = CopSolver::new(plane).solve(&twisted).unwrap();
        let b = CopSolver::new(plane)
            .with_method(CopMethod::LineOfAction)
            .solve(&twisted)
            .unwrap();
        assert!((a.point - p).norm() < 1e-10);
        assert!((a.residual_moment - n * 50.0).norm() < 1e-9);
        assert!((b.point - p).norm() > 0.1);
        // A couple about the force: the line of action is unbiased, Eqs 14–15 are not.
        let about_f = w.with_free_moment(f_hat * 50.0);
        let a = CopSolver::new(plane).solve(&about_f).unwrap();
        let b = CopSolver::new(plane)
            .with_method(CopMethod::LineOfAction)
            .solve(&about_f)
            .unwrap();
        assert!((b.point - p).norm() < 1e-10);
        assert!((b.residual_moment - f_hat * 50.0).norm() < 1e-9);
        assert!((a.point - p).norm() > 0.1);
        // With the force normal to the plate the two couples are the same and the forms agree.
        let (_, square) = wrench_on(&plane, 12.0, -30.0, -n * 20.0);
        let square = square.with_free_moment(n * 50.0);
        let a = CopSolver::new(plane).solve(&square).unwrap();
        let b = CopSolver::new(plane)
            .with_method(CopMethod::LineOfAction)
            .solve(&square)
            .unwrap();
        assert!((a.point - b.point).norm() < 1e-10);
    }

    #[test]
    fn analytic_jacobians_match_finite_differences() {
        let plane = plate();
        let (_, w) = wrench_on(&plane, 35.0, -20.0, Vector3::new(4.0, -3.0, -18.0));
        let w = w.with_free_moment(Vector3::new(3.0, -2.0, 5.0));
        for method in [CopMethod::KnownCoordinate, CopMethod::LineOfAction] {
            let solver = CopSolver::new(plane).with_method(method);
            let analytic = solver.solve(&w).unwrap().jacobian;
            let numeric = numeric_jacobian(&solver, &w);
            assert!(
                (analytic - numeric).amax() < 1e-6,
                "{method:?}: {analytic} vs {numeric}"
            );
            // No component along the normal: the point stays on the plane.
            assert!((plane.normal().transpose() * analytic).amax() < 1e-12);
        }
    }

    #[test]
    fn in_plane_coordinates_match_the_point() {
        let plane = plate();
        let (p, w) = wrench_on(&plane, 35.0, -20.0, Vector3::new(4.0, -3.0, -18.0));
        let frame = PlaneFrame::of(&plane);
        let (f, m) = frame.wrench_to_plane(&w);
        for method in [CopMethod::KnownCoordinate, CopMethod::LineOfAction] {
            let (u, v, _) = solve_in_plane(method, frame.d, &f, &m);
            assert!((u - 35.0).abs() < 1e-10 && (v + 20.0).abs() < 1e-10);
            assert!((frame.point_from_plane(u, v) - p).norm() < 1e-10);
        }
    }

    #[test]
    fn offset_sensitivity_is_the_derivative_in_d() {
        let plane = ContactPlane::horizontal(10.0).unwrap();
        let f = Vector3::new(2.0, -1.0, -20.0);
        let w = Wrench::from_point_force(&Point3::new(30.0, -40.0, 10.0), f);
        let cop = CopSolver::new(plane).solve(&w).unwrap();
        let shifted = CopSolver::new(ContactPlane::horizontal(10.001).unwrap())
            .solve(&w)
            .unwrap();
        assert!(((shifted.point - cop.point) / 0.001 - cop.offset_sensitivity).norm() < 1e-9);
        let c = cop.covariance(&SensorNoise::new(1e-12, 1e-12).unwrap(), 0.1);
        assert!((c[(2, 2)] - 0.01).abs() < 1e-12);
    }

    #[test]
    fn refusals() {
        let solver = CopSolver::new(ContactPlane::horizontal(0.0).unwrap());
        let weak = Wrench::from_components([0.0, 0.0, -0.5, 0.0, 0.0, 0.0]);
        assert!(matches!(
            solver.solve(&weak),
            Err(AcquireError::ForceTooSmall { .. })
        ));
        let pulling = Wrench::from_components([0.0, 0.0, 5.0, 0.0, 0.0, 0.0]);
        assert!(matches!(
            solver.solve(&pulling),
            Err(AcquireError::NotPressing { .. })
        ));
        assert!(
            solver
                .with_force_sense(ForceSense::OnTool)
                .solve(&pulling)
                .is_ok()
        );
        // 10 N along the plate, 2 N into it: 11.3° from the plate.
        let oblique = Wrench::from_components([10.0, 0.0, -2.0, 0.0, 0.0, 0.0]);
        match solver.solve(&oblique) {
            Err(AcquireError::ForceNearlyParallel {
                angle_deg,
                min_angle_deg,
            }) => {
                assert!((angle_deg - (2.0f64).atan2(10.0).to_degrees()).abs() < 1e-9);
                assert_eq!(min_angle_deg, 30.0);
            }
            other => panic!("{other:?}"),
        }
        assert!(
            solver
                .with_min_plate_angle_deg(10.0)
                .unwrap()
                .solve(&oblique)
                .is_ok()
        );
        let nan = Wrench::from_components([0.0, 0.0, -5.0, f64::NAN, 0.0, 0.0]);
        assert!(matches!(
            solver.solve(&nan),
            Err(AcquireError::NonFinite { .. })
        ));
        assert!(solver.with_min_force(0.0).is_err());
        assert!(solver.with_min_plate_angle_deg(90.0).is_err());
        assert!(solver.with_min_plate_angle_deg(-1.0).is_err());
    }

    #[test]
    fn single_wrench_covariance_matches_a_hand_computation() {
        // Horizontal plate z = d, square press: Var(px) = (d²σFx² + σMy² + px²σFz²)/Fz².
        let d = 10.0;
        let (px, py) = (30.0, -40.0);
        let w = Wrench::from_point_force(&Point3::new(px, py, d), Vector3::new(0.0, 0.0, -20.0));
        let cop = CopSolver::new(ContactPlane::horizontal(d).unwrap())
            .solve(&w)
            .unwrap();
        let noise = SensorNoise::per_axis([0.1, 0.2, 0.3], [5.0, 6.0, 7.0]).unwrap();
        let c = cop.covariance(&noise, 0.0);
        let var_px = (d * d * 0.01 + 36.0 + px * px * 0.09) / 400.0;
        let var_py = (d * d * 0.04 + 25.0 + py * py * 0.09) / 400.0;
        let cov_xy = (px * py * 0.09) / 400.0;
        assert!((c[(0, 0)] - var_px).abs() < 1e-12);
        assert!((c[(1, 1)] - var_py).abs() < 1e-12);
        assert!((c[(0, 1)] - cov_xy).abs() < 1e-12);
    }
}
