//! [`WorkspaceMean`]: the rigid transform that best agrees with the inputs where
//! the robot will work.
//!
//! For source points `x` distributed over the work volume with centroid `c` and
//! covariance `S = E[(x − c)(x − c)ᵀ]`, the mean minimises the expected squared
//! mapped-point disagreement
//!
//! ```text
//! T̄ = argmin_{T = (R, t)} Σₖ ŵₖ E‖T x − Tₖ x‖²
//! ```
//!
//! Write the element-wise mean as `A = Σ ŵₖ sₖ Rₖ`, `b = Σ ŵₖ tₖ`. Expanding,
//! `Σₖ ŵₖ E‖T x − Tₖ x‖² = E‖R x + t − (A x + b)‖² + const`, and with `x = c + d`:
//! `E‖(R − A) d‖² + ‖(R − A) c + t − b‖²`. The second term vanishes for
//! `t = b + (A − R) c`; the first is `const − 2 tr(Rᵀ A S)`, maximised by the
//! polar factor:
//!
//! ```text
//! R̄ = polar(A S),    t̄ = b + (A − R̄) c
//! ```
//!
//! (with a scale, when the inputs carry one: `s̄ = tr(R̄ᵀ A S)/tr S` and
//! `t̄ = b + (A − s̄R̄) c`). Closed form; it is the projection of the paper's
//! element-wise average that is right for mapping points, and it reduces to the
//! [`Chordal`](super::Chordal) mean for an isotropic work volume centred at the
//! source origin. Moving the source frame moves it exactly when the work volume
//! moves with it. The achieved RMS disagreement, `√(Σₖ ŵₖ E‖T̄ x − Tₖ x‖²)`, is
//! reported as `extra["workspace-rms"]`.
//!
//! A planar work volume (rank-2 `S`) is fine; a linear one leaves the rotation
//! about the line undetermined, so `S` is regularised by `10⁻⁹ tr(S) I`.

use framereg_core::{Isometry3, Matrix3, Point3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::prepared::rotation_matrix;
use super::{Average, Averager, Prepared, Sample};
use crate::error::FusionError;
use crate::projection::nearest_rotation;
use crate::warning::Warning;

/// Relative regularisation of the work-volume covariance.
const REGULARISATION: f64 = 1e-9;

/// Where the robot will work, in the source frame: the centroid and the covariance
/// (per point, the caller's length unit squared) of the points it will visit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// The centroid `c` of the work volume (source frame).
    pub centroid: Point3,
    /// `S = E[(x − c)(x − c)ᵀ]`, symmetric positive semi-definite.
    pub covariance: Matrix3,
}

impl Workspace {
    /// The work volume of a set of points (the robot's targets, the registration
    /// points, a grid over the cell).
    ///
    /// # Errors
    /// [`FusionError::Empty`] without points, [`FusionError::NonFinite`] naming a
    /// bad point.
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_fusion::average::Workspace;
    /// let points = [Point3::new(0.0, 0.0, 0.0), Point3::new(2.0, 0.0, 0.0)];
    /// let workspace = Workspace::from_points(&points)?;
    /// assert_eq!(workspace.centroid, Point3::new(1.0, 0.0, 0.0));
    /// assert_eq!(workspace.covariance[(0, 0)], 1.0);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn from_points(points: &[Point3]) -> Result<Self, FusionError> {
        if points.is_empty() {
            return Err(FusionError::empty("workspace points"));
        }
        if let Some(index) = points.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(FusionError::non_finite("workspace point", index));
        }
        let n = points.len() as f64;
        let centroid = Point3::from(points.iter().map(|p| p.coords).sum::<Vector3>() / n);
        let mut covariance = Matrix3::zeros();
        for p in points {
            let d = p - centroid;
            covariance += d * d.transpose();
        }
        Ok(Self {
            centroid,
            covariance: covariance / n,
        })
    }

    /// A uniformly filled axis-aligned box from corner `min` to corner `max`
    /// (covariance `diag(Lᵢ²/12)`).
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_fusion::average::Workspace;
    /// let cell = Workspace::from_box(Point3::new(0.0, -600.0, 0.0), Point3::new(1200.0, 600.0, 1200.0));
    /// assert_eq!(cell.centroid, Point3::new(600.0, 0.0, 600.0));
    /// assert_eq!(cell.covariance[(0, 0)], 1200.0 * 1200.0 / 12.0);
    /// ```
    pub fn from_box(min: Point3, max: Point3) -> Self {
        let size = max - min;
        Self {
            centroid: nalgebra::center(&min, &max),
            covariance: Matrix3::from_diagonal(&size.map(|l| l * l / 12.0)),
        }
    }

    /// A uniformly filled ball (covariance `r²/5 · I`).
    ///
    /// ```
    /// use framereg_core::Point3;
    /// use framereg_fusion::average::Workspace;
    /// let ball = Workspace::ball(Point3::origin(), 5.0);
    /// assert_eq!(ball.covariance[(1, 1)], 5.0);
    /// ```
    pub fn ball(center: Point3, radius: f64) -> Self {
        Self {
            centroid: center,
            covariance: Matrix3::identity() * (radius * radius / 5.0),
        }
    }

    fn validate(&self) -> Result<(), FusionError> {
        let finite = self
            .centroid
            .iter()
            .chain(self.covariance.iter())
            .all(|c| c.is_finite());
        if !finite {
            return Err(FusionError::invalid_parameter(
                "workspace",
                "centroid and covariance must be finite",
            ));
        }
        let symmetric = (self.covariance - self.covariance.transpose()).norm();
        let eigen = ((self.covariance + self.covariance.transpose()) * 0.5).symmetric_eigenvalues();
        let scale = self.covariance.norm();
        if symmetric > 1e-9 * scale || eigen.min() < -1e-9 * scale || self.covariance.trace() <= 0.0
        {
            return Err(FusionError::invalid_parameter(
                "workspace",
                "the covariance must be symmetric positive semi-definite and not zero",
            ));
        }
        Ok(())
    }
}

/// The RMS disagreement `√(Σₖ ŵₖ E‖(L − Lₖ) x + (t − tₖ)‖²)` over the work
/// volume (centroid `c`, covariance `S`):
/// `E‖…‖² = ‖(L − Lₖ) c + t − tₖ‖² + tr((L − Lₖ) S (L − Lₖ)ᵀ)`. Its squares
/// are taken on lengths multiplied by a power of two `k` when they would
/// overflow (a 1e150 disagreement is representable, its square is not), and
/// the root divided by `k`: exactly the same figure when nothing overflows.
fn workspace_rms(
    prepared: &Prepared,
    linear: &[Matrix3],
    l: &Matrix3,
    t: &Vector3,
    c: &Vector3,
    covariance: &Matrix3,
) -> f64 {
    let cost = |k: f64| {
        let mut cost = 0.0;
        for ((lk, tk), w) in linear
            .iter()
            .zip(&prepared.transforms)
            .zip(&prepared.weights)
        {
            let d = l - lk;
            let offset = (d * c + t - tk.translation.vector) * k;
            cost +=
                w * (offset.norm_squared() + (d * (covariance * (k * k)) * d.transpose()).trace());
        }
        cost.max(0.0).sqrt() / k
    };
    let rms = cost(1.0);
    if rms.is_finite() {
        return rms;
    }
    let largest = linear
        .iter()
        .zip(&prepared.transforms)
        .map(|(lk, tk)| {
            let d = l - lk;
            (d * c + t - tk.translation.vector)
                .amax()
                .max(d.amax() * covariance.amax().sqrt())
        })
        .fold(0.0_f64, f64::max);
    if largest.is_finite() && largest > 0.0 {
        cost(framereg_core::scaling::power_of_two_reciprocal(largest))
    } else {
        rms
    }
}

/// The workspace mean: `R̄ = polar(A S)`, `t̄ = b + (A − R̄) c`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceMean {
    workspace: Workspace,
}

impl WorkspaceMean {
    /// The registry name, `"workspace"`.
    pub const NAME: &'static str = "workspace";

    /// The mean over `workspace`.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3, Vector3};
    /// use framereg_fusion::average::{Averager, Sample, Workspace, WorkspaceMean};
    /// let a = Isometry3::new(Vector3::new(1000.0, 0.0, 0.0), Vector3::z() * 0.02);
    /// let b = Isometry3::new(Vector3::new(1000.0, 5.0, 0.0), Vector3::z() * -0.02);
    /// let cell = Workspace::ball(Point3::new(800.0, 0.0, 0.0), 300.0);
    /// let mean = WorkspaceMean::new(cell).average(&[a.into(), b.into()], None)?;
    /// // At the centre of the cell it maps exactly like the mean of the two maps:
    /// let c = Point3::new(800.0, 0.0, 0.0);
    /// let midpoint = nalgebra::center(&(a * c), &(b * c));
    /// assert!((mean.map_point(&c) - midpoint).norm() < 1e-9);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new(workspace: Workspace) -> Self {
        Self { workspace }
    }

    /// The work volume this mean optimises for.
    pub fn workspace(&self) -> &Workspace {
        &self.workspace
    }
}

impl Averager for WorkspaceMean {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn average(&self, samples: &[Sample], weights: Option<&[f64]>) -> Result<Average, FusionError> {
        self.workspace.validate()?;
        let prepared = Prepared::new(samples, weights)?;
        let mut a = Matrix3::zeros();
        let linear: Vec<Matrix3> = prepared
            .transforms
            .iter()
            .zip(&prepared.scales)
            .map(|(t, s)| rotation_matrix(&t.rotation) * *s)
            .collect();
        for (l, w) in linear.iter().zip(&prepared.weights) {
            a += l * *w;
        }
        let b = prepared.mean_translation();
        let c = self.workspace.centroid.coords;
        let s = self.workspace.covariance
            + Matrix3::identity() * (REGULARISATION * self.workspace.covariance.trace());
        // polar(A S) is that of A (c S) for any c > 0: a work volume far from 1
        // in size (1e-150 or 1e150 wide) is projected with S brought near 1 by
        // a power of two, exactly, so that A S neither underflows nor overflows.
        let s_near_one = match s.trace() {
            trace if trace > 0.0 && !framereg_core::scaling::COMFORTABLE.contains(&trace) => {
                s * framereg_core::scaling::power_of_two_reciprocal(trace)
            }
            _ => s,
        };
        let projection = nearest_rotation(&(a * s_near_one))
            .ok_or_else(|| FusionError::non_finite("mean", 0))?;
        let r = rotation_matrix(&projection.rotation);
        let scale = if prepared.all_rigid {
            1.0
        } else {
            // The same ratio on the normalised S: a scale of 1e150 over a
            // 1e120-wide volume would overflow the raw product (found by fuzzing).
            (r.transpose() * a * s_near_one).trace() / s_near_one.trace()
        };
        // Subnormal input scales can round the mean's scale to 0 (found by
        // fuzzing): a typed error, not a similarity of scale 0.
        if !scale.is_finite() || scale <= 0.0 {
            return Err(FusionError::Singular {
                what: "workspace mean".into(),
                reason: format!(
                    "the mean of the scaled rotation matrices has no positive finite scale \
                     ({scale:e}): the inputs' scales are too small or their rotations cancel"
                ),
            });
        }
        let t = b + (a - r * scale) * c;
        // Finite inputs whose products overflow (translations or scales near
        // the top of the range, a work volume far from the origin) can give an
        // infinite translation (found by fuzzing): a typed error, never a
        // non-finite mean.
        if !t.iter().all(|v| v.is_finite()) {
            return Err(FusionError::Singular {
                what: "workspace mean".into(),
                reason: format!(
                    "its translation overflows ({:e}, {:e}, {:e}): the inputs' translations, \
                     scales or work volume are too large to combine",
                    t.x, t.y, t.z
                ),
            });
        }
        let mean = Isometry3::from_parts(Translation3::from(t), projection.rotation);

        // Σₖ ŵₖ E‖(L − Lₖ) x + (t − tₖ)‖² with E over (c, S):
        // ‖(L − Lₖ) c + t − tₖ‖² + tr((L − Lₖ) S (L − Lₖ)ᵀ).
        let l = r * scale;
        let rms = workspace_rms(&prepared, &linear, &l, &t, &c, &self.workspace.covariance);
        let mut average = prepared.finish(Self::NAME, mean, scale, 0);
        average.extra.insert("workspace-rms".into(), rms);
        if !projection.is_unique() {
            average.warnings.push(Warning::NonUniqueProjection {
                singular_values: projection.singular_values,
            });
        }
        Ok(average)
    }
}
