//! Reflections: when the best orthogonal fit is a mirror image.
//!
//! Kabsch's SVD `H = U Σ Vᵀ` of the cross-covariance gives the best orthogonal
//! matrix `U Vᵀ`; when `det(U Vᵀ) = −1` it is a reflection, and the best *proper*
//! rotation is `U diag(1, 1, −1) Vᵀ` (the determinant fix: Arun et al. 1987,
//! Umeyama 1991 Lemma). framereg always returns the proper rotation, but says that
//! the data wanted a reflection, and how strongly:
//!
//! - σ₃/σ₂ small: the points are nearly planar, and noise alone can tip the fit
//!   into a reflection (a ground vehicle's trajectory, a flat fixture). A warning.
//! - σ₃/σ₂ not small: the data is a well-spread mirror image, which is almost
//!   surely a handedness, unit-sign or axis-order mistake in one of the frames.
//!
//! A point set that is exactly planar (three points always are) has σ₃ = 0: the
//! reflection then fits no better than the rotation and nothing is reported. So a
//! mirrored triangle of three points cannot be detected from the points alone.
//! "Exactly" is to the rounding of `H`: σ₃/σ₁ below [`EXACTLY_PLANAR_RATIO`]
//! (1e-12). Measured on exactly planar data (random tilted planes, both frames,
//! spreads 1e-6 to 1e9 at offsets up to 10⁶ spreads; 2 000 sets each up to 200
//! pairs, 20 at 10⁴ and 10⁵), the
//! computed σ₃/σ₁ stayed below 2.7e-16 for 3 pairs, 6.7e-16 for 20, 2.4e-15 for
//! 200, 5.6e-15 for 10⁴ and 1.5e-14 for 10⁵ pairs, growing like √N, while about
//! half of them wanted a reflection by that hair. The rounding of the coordinates
//! themselves does not raise the floor: a plane's points off by `δ` in both
//! frames move σ₃ by about `N δ²`, second order. Noise does the same: points of a
//! flat fixture with noise `δ` across a spread `L` in both frames give
//! σ₃/σ₁ ≈ (δ/L)², so 1e-12 reports a noise-driven reflection from `δ/L` ≈ 1e-6
//! on (a micrometre on a metre; a laser tracker's 10 µm on 1 m gives about 1e-10).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::math::Matrix3;

/// Below this σ₃/σ₂ a wanted reflection is put down to near-planarity and noise.
pub const PLANAR_REFLECTION_RATIO: f64 = 0.05;
/// Below this σ₃/σ₁ the cross-covariance is exactly planar (to rounding) and no
/// reflection is reported: about 60 times the rounding floor measured at 10⁵
/// pairs (see the [module docs](self)). (It was 1e-9, which silently folded the
/// noise-driven reflections of flat fixtures measured to 30 µm on a metre.)
pub const EXACTLY_PLANAR_RATIO: f64 = 1e-12;

/// The likely reason a fit wanted a reflection.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReflectionCause {
    /// Nearly planar points; noise can flip the fit.
    NearlyPlanar,
    /// A well-spread mirror image: a handedness or axis-order mistake.
    MirrorImage,
}

/// Reported when the best orthogonal fit is a reflection (det = −1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReflectionReport {
    /// Singular values σ₁ ≥ σ₂ ≥ σ₃ of the cross-covariance.
    pub singular_values: [f64; 3],
    /// σ₃/σ₂: small for nearly planar data, near 1 for a spread-out mirror image.
    pub smallest_ratio: f64,
    /// The likely cause, from `smallest_ratio`.
    pub cause: ReflectionCause,
}

impl ReflectionReport {
    /// The report for a cross-covariance with the given singular values (any
    /// order) whose best orthogonal factor has determinant `determinant_sign`
    /// (±1); `None` when no reflection is wanted, or when the data is exactly
    /// planar so that the reflection fits no better.
    ///
    /// ```
    /// use framereg_core::{ReflectionCause, ReflectionReport};
    /// let report = ReflectionReport::from_singular_values([3.0, 2.0, 1.5], -1.0).unwrap();
    /// assert_eq!(report.cause, ReflectionCause::MirrorImage);
    /// assert!(ReflectionReport::from_singular_values([3.0, 2.0, 1.5], 1.0).is_none());
    /// ```
    pub fn from_singular_values(singular_values: [f64; 3], determinant_sign: f64) -> Option<Self> {
        if determinant_sign >= 0.0 {
            return None;
        }
        let mut sorted = singular_values;
        sorted.sort_by(|a, b| b.total_cmp(a));
        if sorted[0] <= 0.0 || sorted[2] <= EXACTLY_PLANAR_RATIO * sorted[0] {
            return None;
        }
        let smallest_ratio = if sorted[1] > 0.0 {
            sorted[2] / sorted[1]
        } else {
            0.0
        };
        let cause = if smallest_ratio < PLANAR_REFLECTION_RATIO {
            ReflectionCause::NearlyPlanar
        } else {
            ReflectionCause::MirrorImage
        };
        Some(Self {
            singular_values: sorted,
            smallest_ratio,
            cause,
        })
    }

    /// Checks a cross-covariance `H` directly with nalgebra's SVD (for methods that
    /// do not decompose `H` themselves, such as the 3-point method).
    ///
    /// ```
    /// use framereg_core::{Matrix3, ReflectionReport};
    /// // A mirror in z of a well-spread set: H = diag(1, 1, -1) * scatter.
    /// let h = Matrix3::from_diagonal(&[3.0, 2.0, -1.0].into());
    /// assert!(ReflectionReport::check(&h).is_some());
    /// ```
    pub fn check(cross_covariance: &Matrix3) -> Option<Self> {
        let svd = cross_covariance.svd(true, true);
        let (u, v_t) = (svd.u?, svd.v_t?);
        let sign = (u * v_t).determinant().signum();
        let s = svd.singular_values;
        Self::from_singular_values([s[0], s[1], s[2]], sign)
    }
}

impl fmt::Display for ReflectionReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.cause {
            ReflectionCause::NearlyPlanar => write!(
                f,
                "the best fit is a reflection, but the points are nearly planar \
                 (sigma3/sigma2 = {:.3e}): noise can cause this; the proper rotation \
                 was returned — add points off the plane to be sure",
                self.smallest_ratio
            ),
            ReflectionCause::MirrorImage => write!(
                f,
                "the best fit is a reflection of well-spread points (sigma3/sigma2 = \
                 {:.3e}): one frame is almost surely mirrored — check handedness, \
                 axis order and axis signs; the proper rotation was returned",
                self.smallest_ratio
            ),
        }
    }
}
