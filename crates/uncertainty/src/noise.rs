//! [`NoiseModel`]: how much each measured pair is off, the fiducial localisation
//! error (FLE) in Fitzpatrick's terms.
//!
//! Three sources, reported as [`FleSource`]:
//! - **residuals**: `σ̂² = Σᵢ wᵢ ‖eᵢ‖² / (3N − 6)` per axis, the unbiased estimate of
//!   the isotropic per-axis variance of a unit-weight pair after a least-squares
//!   fit (3N observations, 6 parameters);
//! - **given**: one number, the FLE, the RMS 3-D error of one pair, so that
//!   Gaussian noise of σ per axis is `FLE = √3 σ` (Fitzpatrick, West & Maurer 1998);
//! - **covariances**: a 3×3 covariance per point in the source and/or the target
//!   frame (a robot's error and a laser tracker's differ, and both are
//!   anisotropic), validated as positive semi-definite.
//!
//! With weights `wᵢ` (relative trust, `1/σᵢ²` up to a factor) the isotropic models
//! give pair `i` the per-axis variance `σ²/wᵢ`: `σ` is the error of a pair of
//! weight 1.

use framereg_core::{Frame, Isometry3, Matrix3, PointPair};
use serde::{Deserialize, Serialize};

use crate::error::UncertaintyError;

/// How far from symmetric (relative to the largest entry) a covariance may be,
/// and how negative (relative to the largest eigenvalue) its smallest eigenvalue.
const PSD_TOLERANCE: f64 = 1e-9;

/// Where the FLE came from (the JSON's `fle.from`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FleSource {
    /// Estimated from the residuals of the fit.
    Residuals,
    /// Given by the user as one number.
    Given,
    /// Per-point covariances given by the user.
    Covariances,
}

/// The covariances of one pair's two measured points, each in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointCovariance {
    /// Covariance of the source point, in the source frame.
    pub source: Matrix3,
    /// Covariance of the target point, in the target frame.
    pub target: Matrix3,
}

impl PointCovariance {
    /// A pair's covariances, checked to be finite, symmetric and positive
    /// semi-definite; `index` names the pair in the errors.
    ///
    /// # Errors
    /// [`UncertaintyError::NonFiniteCovariance`] or
    /// [`UncertaintyError::NotPositiveSemiDefinite`].
    ///
    /// ```
    /// use framereg_core::Matrix3;
    /// use framereg_uncertainty::PointCovariance;
    /// let robot = Matrix3::from_diagonal(&[0.04, 0.04, 0.09].into());
    /// let tracker = Matrix3::identity() * 0.0004;
    /// let pair = PointCovariance::new(0, robot, tracker)?;
    /// assert_eq!(pair.target, tracker);
    /// assert!(PointCovariance::new(3, -robot, tracker).is_err());
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn new(index: usize, source: Matrix3, target: Matrix3) -> Result<Self, UncertaintyError> {
        check_covariance(index, Frame::Source, &source)?;
        check_covariance(index, Frame::Target, &target)?;
        Ok(Self {
            source: symmetrised(&source),
            target: symmetrised(&target),
        })
    }

    /// The covariance of the pair's residual `qᵢ − R pᵢ − t`, in the target frame:
    /// `R Σ_src Rᵀ + Σ_dst`.
    pub fn in_target_frame(&self, target_from_source: &Isometry3) -> Matrix3 {
        let rotation = target_from_source.rotation.to_rotation_matrix();
        let rotation = rotation.matrix();
        rotation * self.source * rotation.transpose() + self.target
    }
}

/// `(Σ + Σᵀ)/2`.
fn symmetrised(matrix: &Matrix3) -> Matrix3 {
    (matrix + matrix.transpose()) * 0.5
}

/// Finite, symmetric to rounding, and no eigenvalue below `−tolerance · λ_max`.
fn check_covariance(
    index: usize,
    frame: Frame,
    covariance: &Matrix3,
) -> Result<(), UncertaintyError> {
    if !covariance.iter().all(|c| c.is_finite()) {
        return Err(UncertaintyError::NonFiniteCovariance { index, frame });
    }
    let largest_entry = covariance.amax();
    let asymmetry = (covariance - covariance.transpose()).amax();
    let eigenvalues = symmetrised(covariance).symmetric_eigenvalues();
    let smallest = eigenvalues.min();
    let largest = eigenvalues.max().max(0.0);
    if asymmetry > PSD_TOLERANCE * largest_entry || smallest < -PSD_TOLERANCE * largest {
        return Err(UncertaintyError::NotPositiveSemiDefinite {
            index,
            frame,
            smallest_eigenvalue: if asymmetry > PSD_TOLERANCE * largest_entry {
                // An asymmetric matrix is no covariance: report what its
                // symmetric part would have, which is what a reader can check.
                smallest.min(-asymmetry)
            } else {
                smallest
            },
        });
    }
    Ok(())
}

/// The noise on the measured pairs (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseModel {
    kind: NoiseKind,
    source: FleSource,
}

#[derive(Debug, Clone, PartialEq)]
enum NoiseKind {
    /// `σ²/wᵢ · I` on pair `i`'s residual (in either frame: it is isotropic).
    Isotropic { variance_per_axis: f64 },
    /// One covariance per pair.
    PerPoint(Vec<PointCovariance>),
}

impl NoiseModel {
    /// Isotropic noise of the given FLE (RMS 3-D error of one pair of weight 1):
    /// `σ² = FLE²/3` per axis.
    ///
    /// # Errors
    /// [`UncertaintyError::InvalidFle`] for a negative or non-finite FLE.
    ///
    /// ```
    /// use framereg_uncertainty::{FleSource, NoiseModel};
    /// let noise = NoiseModel::from_fle(0.5)?;
    /// assert!((noise.sigma_per_axis().unwrap() - 0.5 / 3f64.sqrt()).abs() < 1e-15);
    /// assert_eq!((noise.fle(), noise.source()), (0.5, FleSource::Given));
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn from_fle(fle: f64) -> Result<Self, UncertaintyError> {
        if !(fle.is_finite() && fle >= 0.0) {
            return Err(UncertaintyError::InvalidFle { value: fle });
        }
        Ok(Self {
            kind: NoiseKind::Isotropic {
                variance_per_axis: fle * fle / 3.0,
            },
            source: FleSource::Given,
        })
    }

    /// Isotropic noise estimated from the residuals of `target_from_source` on
    /// `pairs`: `σ̂² = Σᵢ wᵢ ‖eᵢ‖² / (3N − 6)` per axis, `N` the pairs of positive
    /// weight (the unbiased estimate after a least-squares fit).
    ///
    /// # Errors
    /// [`UncertaintyError::NoRedundancy`] for fewer than 3 pairs of positive
    /// weight.
    ///
    /// ```
    /// use framereg_core::{Isometry3, PointPair};
    /// use framereg_uncertainty::{FleSource, NoiseModel};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [0.0, 0.0, 0.1]),
    ///     PointPair::from_arrays([1.0, 0.0, 0.0], [1.0, 0.0, -0.1]),
    ///     PointPair::from_arrays([0.0, 1.0, 0.0], [0.0, 1.0, 0.1]),
    ///     PointPair::from_arrays([1.0, 1.0, 0.0], [1.0, 1.0, -0.1]),
    /// ];
    /// let noise = NoiseModel::from_residuals(&pairs, None, &Isometry3::identity())?;
    /// // Σ‖e‖² = 4 · 0.01 over 3·4 − 6 = 6 degrees of freedom.
    /// assert!((noise.sigma_per_axis().unwrap().powi(2) - 0.04 / 6.0).abs() < 1e-15);
    /// assert_eq!(noise.source(), FleSource::Residuals);
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn from_residuals(
        pairs: &[PointPair],
        weights: Option<&[f64]>,
        target_from_source: &Isometry3,
    ) -> Result<Self, UncertaintyError> {
        let (sum, count) = weighted_square_sum(pairs, weights, target_from_source);
        if count < 3 {
            return Err(UncertaintyError::NoRedundancy { pairs: count });
        }
        Ok(Self {
            kind: NoiseKind::Isotropic {
                variance_per_axis: sum / (3 * count - 6) as f64,
            },
            source: FleSource::Residuals,
        })
    }

    /// Per-point covariances, one per pair in input order (see
    /// [`PointCovariance::new`] for the checks).
    ///
    /// ```
    /// use framereg_core::Matrix3;
    /// use framereg_uncertainty::{FleSource, NoiseModel, PointCovariance};
    /// let one = PointCovariance::new(0, Matrix3::identity() * 0.02, Matrix3::identity() * 0.01)?;
    /// let noise = NoiseModel::per_point(vec![one; 4]);
    /// assert_eq!(noise.source(), FleSource::Covariances);
    /// assert!((noise.fle() - 0.09f64.sqrt()).abs() < 1e-15); // √(trace of 0.03 I)
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn per_point(covariances: Vec<PointCovariance>) -> Self {
        Self {
            kind: NoiseKind::PerPoint(covariances),
            source: FleSource::Covariances,
        }
    }

    /// Where the noise level came from.
    pub fn source(&self) -> FleSource {
        self.source
    }

    /// The FLE: the RMS 3-D error of one pair (of weight 1; the RMS over the pairs
    /// for per-point covariances, `√(mean trace(Σ_src + Σ_dst))`).
    pub fn fle(&self) -> f64 {
        match &self.kind {
            NoiseKind::Isotropic { variance_per_axis } => (3.0 * variance_per_axis).sqrt(),
            NoiseKind::PerPoint(covariances) => {
                let n = covariances.len().max(1) as f64;
                (covariances
                    .iter()
                    .map(|c| c.source.trace() + c.target.trace())
                    .sum::<f64>()
                    / n)
                    .sqrt()
            }
        }
    }

    /// The per-axis σ of a unit-weight pair when the noise is isotropic.
    pub fn sigma_per_axis(&self) -> Option<f64> {
        match &self.kind {
            NoiseKind::Isotropic { variance_per_axis } => Some(variance_per_axis.sqrt()),
            NoiseKind::PerPoint(_) => None,
        }
    }

    /// The per-point covariances, when given.
    pub fn point_covariances(&self) -> Option<&[PointCovariance]> {
        match &self.kind {
            NoiseKind::Isotropic { .. } => None,
            NoiseKind::PerPoint(covariances) => Some(covariances),
        }
    }

    /// Checks the model fits a problem of `pairs` pairs.
    ///
    /// # Errors
    /// [`UncertaintyError::NoiseLength`] when the per-point covariances are not one
    /// per pair.
    pub fn check_length(&self, pairs: usize) -> Result<(), UncertaintyError> {
        match &self.kind {
            NoiseKind::PerPoint(covariances) if covariances.len() != pairs => {
                Err(UncertaintyError::NoiseLength {
                    noise: covariances.len(),
                    pairs,
                })
            }
            _ => Ok(()),
        }
    }

    /// The covariance of pair `index`'s residual in the target frame, for weight
    /// `weight` (isotropic models: `σ²/w · I`; per-point: `R Σ_src Rᵀ + Σ_dst`).
    /// A pair of weight 0 is not fitted and gets a zero covariance.
    pub fn residual_covariance(
        &self,
        index: usize,
        weight: f64,
        target_from_source: &Isometry3,
    ) -> Matrix3 {
        if weight <= 0.0 {
            return Matrix3::zeros();
        }
        match &self.kind {
            NoiseKind::Isotropic { variance_per_axis } => {
                Matrix3::identity() * (variance_per_axis / weight)
            }
            NoiseKind::PerPoint(covariances) => {
                covariances[index].in_target_frame(target_from_source)
            }
        }
    }

    /// The covariances of pair `index`'s source and target points, each in its
    /// frame, for weight `weight`: what a Monte Carlo trial draws. The isotropic
    /// models put all of a pair's noise on the target point.
    pub fn point_covariance(&self, index: usize, weight: f64) -> PointCovariance {
        match &self.kind {
            NoiseKind::Isotropic { variance_per_axis } => PointCovariance {
                source: Matrix3::zeros(),
                target: if weight > 0.0 {
                    Matrix3::identity() * (variance_per_axis / weight)
                } else {
                    Matrix3::zeros()
                },
            },
            NoiseKind::PerPoint(covariances) => covariances[index],
        }
    }
}

/// `Σᵢ wᵢ ‖qᵢ − T pᵢ‖²` over the pairs of positive weight, and their count.
pub(crate) fn weighted_square_sum(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    target_from_source: &Isometry3,
) -> (f64, usize) {
    let mut sum = 0.0;
    let mut count = 0;
    for (index, pair) in pairs.iter().enumerate() {
        let weight = weights.map_or(1.0, |w| w[index]);
        if weight > 0.0 {
            sum += weight * (pair.target - target_from_source * pair.source).norm_squared();
            count += 1;
        }
    }
    (sum, count)
}
