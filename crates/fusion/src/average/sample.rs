//! The data of averaging: [`Sample`] in, [`Average`] out, [`Spread`] and
//! [`Convergence`].

use std::collections::BTreeMap;

use framereg_core::{Isometry3, Mapping, Matrix4, Point3, Registration, Similarity3};
use serde::{Deserialize, Serialize};

use super::element_wise::ElementWiseReport;
use crate::se3::Matrix6;
use crate::warning::Warning;

/// One registration to average: the rigid part, an optional uniform scale, and an
/// optional 6×6 covariance.
///
/// On disk it is a registration file of framereg-core
/// ([`RegistrationFile`](framereg_core::RegistrationFile), the layout `framereg
/// register -o` writes): it serialises as one of the current version, and
/// deserialises from any version framereg-core reads, with its checks (only
/// `target_from_source` is required, `scale` defaults to 1, `covariance` is read
/// when present, the report fields framereg writes beside the map are skipped,
/// and any other key is refused by name), or from the quaternion layout
/// [`Average`] serialises to (see `sample_file.rs`). `Sample::try_from(&file)`
/// converts a file already read.
///
/// # Covariance convention
/// `covariance` is the covariance of a **left** perturbation in the target frame,
/// `T = Exp(ξ) T̄`, with `ξ` ordered `[rotation ω (rad), translation ν (length)]`
/// (see [`se3`](crate::se3)); in JSON, six rows of six numbers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    into = "framereg_core::RegistrationFile",
    try_from = "super::sample_file::SampleFields"
)]
pub struct Sample {
    /// The rigid part of the map (`H(N←R)`).
    pub target_from_source: Isometry3,
    /// The uniform scale (1 for rigid registrations).
    pub scale: f64,
    /// Covariance of `ξ = [ω; ν]`, left perturbation, 6×6.
    pub covariance: Option<Matrix6>,
}

impl Sample {
    /// A rigid registration without covariance.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_fusion::average::Sample;
    /// let sample = Sample::new(Isometry3::translation(10.0, 0.0, 0.0));
    /// assert_eq!(sample.scale, 1.0);
    /// assert!(sample.covariance.is_none());
    /// ```
    pub fn new(target_from_source: Isometry3) -> Self {
        Self {
            target_from_source,
            scale: 1.0,
            covariance: None,
        }
    }

    /// The same sample with a uniform scale.
    #[must_use]
    pub fn with_scale(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }

    /// The same sample with a 6×6 covariance, ordered `[rotation ω, translation ν]`
    /// (left perturbation in the target frame).
    #[must_use]
    pub fn with_covariance(mut self, covariance: Matrix6) -> Self {
        self.covariance = Some(covariance);
        self
    }

    /// The 4×4 homogeneous matrix `[s R, t; 0ᵀ, 1]`.
    pub fn matrix(&self) -> Matrix4 {
        Similarity3::from_isometry(self.target_from_source, self.scale).to_homogeneous()
    }
}

impl From<Isometry3> for Sample {
    fn from(target_from_source: Isometry3) -> Self {
        Self::new(target_from_source)
    }
}

impl From<&Registration> for Sample {
    fn from(registration: &Registration) -> Self {
        Self::new(registration.target_from_source).with_scale(registration.scale)
    }
}

/// How far the inputs lie from the average: rotation angles (radians) and
/// translation distances (the caller's unit), the maximum and the weighted RMS
/// over the inputs with positive weight.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    /// Largest geodesic angle between the average's rotation and an input's.
    pub max_rotation: f64,
    /// Weighted RMS of those angles.
    pub rms_rotation: f64,
    /// Largest distance between the average's translation and an input's.
    pub max_translation: f64,
    /// Weighted RMS of those distances.
    pub rms_translation: f64,
}

/// When an iterative mean stops: after `max_iterations`, or when a step is below
/// `tolerance` — in radians for the rotation and `tolerance · L` for the
/// translation, `L` being the largest input translation (so the test does not
/// depend on the length unit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Convergence {
    /// Most iterations before [`FusionError::NotConverged`](crate::FusionError::NotConverged).
    pub max_iterations: usize,
    /// Step size below which the iteration has converged (relative, see above).
    pub tolerance: f64,
}

impl Convergence {
    /// The defaults for the mean iterations: 100 iterations, tolerance 1e-12.
    ///
    /// ```
    /// use framereg_fusion::average::Convergence;
    /// let c = Convergence::new();
    /// assert_eq!((c.max_iterations, c.tolerance), (100, 1e-12));
    /// ```
    pub fn new() -> Self {
        Self {
            max_iterations: 100,
            tolerance: 1e-12,
        }
    }

    /// The same with another iteration limit.
    #[must_use]
    pub fn with_max_iterations(mut self, max_iterations: usize) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The same with another tolerance.
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    pub(crate) fn validate(&self) -> Result<(), crate::FusionError> {
        if self.max_iterations == 0 {
            return Err(crate::FusionError::invalid_parameter(
                "max-iterations",
                "must be >= 1, got 0",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(crate::FusionError::invalid_parameter(
                "tolerance",
                format!("must be finite and > 0, got {}", self.tolerance),
            ));
        }
        Ok(())
    }
}

impl Default for Convergence {
    fn default() -> Self {
        Self::new()
    }
}

/// The result of averaging: a rigid transform (and scale) with what the method
/// found out on the way.
///
/// It serialises in the layout [`Sample`] reads, so an average can be averaged
/// again, and it is a [`Mapping`] like a single registration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Average {
    /// The method's registry name.
    pub method: String,
    /// The averaged rigid transform (rotation orthonormal, det +1).
    #[serde(deserialize_with = "crate::strict_isometry::deserialize")]
    pub target_from_source: Isometry3,
    /// The averaged uniform scale (exactly 1 when every input is rigid).
    pub scale: f64,
    /// The fused covariance of `ξ = [ω; ν]` (left perturbation, 6×6), from
    /// [`CovarianceFusion`](super::CovarianceFusion) only.
    #[serde(
        default,
        with = "super::covariance_serde",
        skip_serializing_if = "Option::is_none"
    )]
    pub covariance: Option<Matrix6>,
    /// Iterations an iterative method took (0 for closed forms).
    pub iterations: usize,
    /// How far the inputs lie from the average.
    pub spread: Spread,
    /// The raw element-wise mean and its defects ([`ElementWise`](super::ElementWise) only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub element_wise: Option<ElementWiseReport>,
    /// Method-specific figures by name (e.g. `"workspace-rms"`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub extra: BTreeMap<String, f64>,
    /// Everything worth a human's attention.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<Warning>,
}

impl Average {
    /// The average as a [`Sample`] (to average it again, or to feed it on).
    pub fn to_sample(&self) -> Sample {
        Sample {
            target_from_source: self.target_from_source,
            scale: self.scale,
            covariance: self.covariance,
        }
    }

    /// The map as the 4×4 matrix `[s R, t; 0ᵀ, 1]`.
    pub fn matrix(&self) -> Matrix4 {
        self.to_sample().matrix()
    }
}

impl Mapping for Average {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        self.target_from_source.rotation * (point_in_source * self.scale)
            + self.target_from_source.translation.vector
    }

    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let position = self.map_point(&Point3::from(pose_in_source.translation.vector));
        Isometry3::from_parts(
            position.coords.into(),
            self.target_from_source.rotation * pose_in_source.rotation,
        )
    }

    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return None;
        }
        Some(Point3::from(
            self.target_from_source
                .inverse_transform_point(point_in_target)
                .coords
                / self.scale,
        ))
    }

    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        let position = self.inverse_map_point(&Point3::from(pose_in_target.translation.vector))?;
        Some(Isometry3::from_parts(
            position.coords.into(),
            self.target_from_source.rotation.inverse() * pose_in_target.rotation,
        ))
    }
}
