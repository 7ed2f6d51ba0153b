//! [`TargetError`]: the predicted error at one target point, and
//! [`fitzpatrick_tre`], the closed form for isotropic noise.

use framereg_core::{Matrix3, Point3, Vector3};
use serde::Serialize;

use crate::chi_square_mixture::radius_of;
use crate::error::UncertaintyError;

/// The probability of the reported radius.
pub const RADIUS_PROBABILITY: f64 = 0.95;

/// The predicted error of one mapped point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TargetError {
    /// RMS 3-D error, `√trace Σ` (the TRE of Fitzpatrick et al.).
    pub rms: f64,
    /// Its 3×3 covariance in the target frame.
    pub covariance: Matrix3,
    /// The radius the error stays within with 95 % probability: the quantile of
    /// a weighted sum of χ²₁ variables, not a Gaussian or χ²₃ shortcut.
    pub radius_95: f64,
}

impl TargetError {
    /// The error of a zero-mean Gaussian of `covariance`.
    ///
    /// # Errors
    /// None in practice (the radius probability is fixed and valid); the type is
    /// that of [`radius_of`].
    ///
    /// ```
    /// use framereg_core::Matrix3;
    /// use framereg_uncertainty::TargetError;
    /// let error = TargetError::from_covariance(Matrix3::from_diagonal(&[0.04, 0.0, 0.0].into()))?;
    /// assert!((error.rms - 0.2).abs() < 1e-15);
    /// assert!((error.radius_95 - 0.2 * 1.959963984540054).abs() < 1e-7); // 1-D: 1.96 σ
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn from_covariance(covariance: Matrix3) -> Result<Self, UncertaintyError> {
        Ok(Self {
            rms: covariance.trace().max(0.0).sqrt(),
            covariance,
            radius_95: radius_of(&covariance, RADIUS_PROBABILITY)?,
        })
    }
}

/// The RMS target registration error for isotropic noise, Fitzpatrick, West &
/// Maurer, "Predicting error in rigid-body point-based registration", IEEE TMI
/// 17(5), 1998, Eq. 46:
///
/// ```text
/// TRE²(y) = FLE²/N · (1 + ⅓ Σₖ dₖ²/fₖ²)
/// ```
///
/// with `dₖ` the distance of `y` from the k-th principal axis of the `N` fiducials
/// and `fₖ` the RMS distance of the fiducials from that axis. `fle` is the RMS 3-D
/// error of one pair. Returns `None` for fewer than 3 points or points on a line
/// (some `fₖ` is 0).
///
/// ```
/// use framereg_core::Point3;
/// use framereg_uncertainty::fitzpatrick_tre;
/// let seats = [Point3::new(0.0, 0.0, 0.0), Point3::new(150.0, 0.0, 0.0), Point3::new(0.0, 150.0, 0.0)];
/// let near = fitzpatrick_tre(0.5, &seats, &Point3::new(50.0, 50.0, 0.0)).unwrap();
/// let far = fitzpatrick_tre(0.5, &seats, &Point3::new(1000.0, 50.0, 0.0)).unwrap();
/// assert!((near - 0.5 / 3f64.sqrt()).abs() < 1e-12 && far > 5.0 * near);
/// ```
pub fn fitzpatrick_tre(fle: f64, fiducials: &[Point3], target: &Point3) -> Option<f64> {
    let n = fiducials.len();
    if n < 3 {
        return None;
    }
    let centroid = fiducials
        .iter()
        .fold(Vector3::zeros(), |sum, p| sum + p.coords)
        / n as f64;
    let scatter = fiducials.iter().fold(Matrix3::zeros(), |sum, p| {
        let d = p.coords - centroid;
        sum + d * d.transpose()
    });
    let eigen = scatter.symmetric_eigen();
    let offset = target.coords - centroid;
    let total: f64 = eigen.eigenvalues.sum();
    let mut ratio_sum = 0.0;
    for k in 0..3 {
        let axis = eigen.eigenvectors.column(k);
        // Mean squared distance from axis k: the scatter off that axis.
        let f2 = (total - eigen.eigenvalues[k]) / n as f64;
        if f2 <= 1e-12 * total / n as f64 {
            return None;
        }
        let along = axis.dot(&offset);
        let d2 = offset.norm_squared() - along * along;
        ratio_sum += d2 / f2;
    }
    Some((fle * fle / n as f64 * (1.0 + ratio_sum / 3.0)).sqrt())
}
