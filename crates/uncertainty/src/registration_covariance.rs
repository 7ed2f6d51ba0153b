//! [`RegistrationCovariance`]: the first-order 6×6 covariance of a least-squares
//! registration, and from it the predicted error at any target point.
//!
//! # Convention (framereg-fusion's and the registration file's)
//! `ξ = [ω; ν]`, a **left** perturbation in the target frame: the true map is
//! `Exp(ξ) · T̂`, so a point `p` of the source frame, mapped to `ŷ = T̂ p`, is off by
//!
//! ```text
//! δy = ω × ŷ + ν = J(ŷ) ξ,   J(ŷ) = [ −[ŷ]×  I ]
//! ```
//!
//! to first order. `ν` is the translation error **at the target frame's origin**;
//! [`RegistrationCovariance::about`] restates it at another origin `o`
//! (`ν_o = ν + ω × o`), e.g. the centroid, where rotation and translation errors
//! of a least-squares fit are uncorrelated.
//!
//! # The first-order covariance
//! A method minimising `Σᵢ wᵢ ‖qᵢ − T pᵢ‖²` (Kabsch, Horn, Umeyama without
//! scale) satisfies, linearised about the truth, the weighted normal equations
//! `H ξ = Σᵢ wᵢ Jᵢᵀ nᵢ` with `H = Σᵢ wᵢ Jᵢᵀ Jᵢ`, `Jᵢ = J(ŷᵢ)` and `nᵢ` the pair's
//! residual noise, of covariance `Cᵢ = R Σ_src,ᵢ Rᵀ + Σ_dst,ᵢ`. Hence the sandwich
//!
//! ```text
//! Σ_ξ = H⁻¹ (Σᵢ wᵢ² Jᵢᵀ Cᵢ Jᵢ) H⁻¹
//! ```
//!
//! which is `σ² H⁻¹` when `Cᵢ = σ²/wᵢ · I`. At a target `y` the error covariance is
//! `Σ_TRE(y) = J(ŷ) Σ_ξ J(ŷ)ᵀ` (the general first-order TRE; for isotropic noise its
//! trace is exactly the Fitzpatrick–West–Maurer formula, see
//! [`fitzpatrick_tre`](crate::fitzpatrick_tre)). Valid while the noise is small
//! against the extent of the points. It describes least squares: a method that
//! fits a subset exactly or rejects pairs has another covariance: the paper's
//! 3-point method's is [`RegistrationCovariance::three_point`] (by its own
//! Jacobian), and the Monte Carlo of [`MonteCarlo`](crate::MonteCarlo) measures
//! any method's.

use framereg_core::{Isometry3, Matrix3, Point3, PointPair, Vector3};
use nalgebra::{Cholesky, Matrix3x6, Matrix6};

use crate::error::UncertaintyError;
use crate::noise::NoiseModel;
use crate::target_error::TargetError;

/// The 6×6 covariance of a registration and what it predicts (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct RegistrationCovariance {
    target_from_source: Isometry3,
    /// `Σ_ξ` about the target frame's origin.
    covariance: Matrix6<f64>,
    /// The weighted centroid of the mapped points (target frame).
    centroid: Vector3,
}

/// The squared RMS error as a quadratic in the source point, for maps of millions
/// of points: with `r = p − p₀` (`p₀` the source point mapped to the centroid),
/// `TRE²(p) = rᵀ Q r + 2 gᵀ r + c`.
///
/// Derivation: with `Σ_ξ` about the centroid split as `[[A, B], [Bᵀ, C]]`
/// (`A = E[ω ωᵀ]`, `B = E[ω νᵀ]`, `C = E[ν νᵀ]`) and `d = ŷ − c = R r`,
/// `E‖ω × d + ν‖² = dᵀ (tr A · I − A) d + 2 d · E[ν × ω] + tr C`, and
/// `E[ν × ω] = (B₃₂ − B₂₃, B₁₃ − B₃₁, B₂₁ − B₁₂)`; then `Q = Rᵀ (tr A · I − A) R`,
/// `g = Rᵀ E[ν × ω]`, `c = tr C`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RmsField {
    center: Vector3,
    quadratic: Matrix3,
    linear: Vector3,
    constant: f64,
}

impl RmsField {
    /// `TRE²` at the source point `p`.
    #[inline]
    pub fn mean_square(&self, p: &Point3) -> f64 {
        let (x, y, z) = (
            p.x - self.center.x,
            p.y - self.center.y,
            p.z - self.center.z,
        );
        let q = &self.quadratic;
        let quadratic = q[(0, 0)] * x * x
            + q[(1, 1)] * y * y
            + q[(2, 2)] * z * z
            + 2.0 * (q[(0, 1)] * x * y + q[(0, 2)] * x * z + q[(1, 2)] * y * z);
        let linear = self.linear.x * x + self.linear.y * y + self.linear.z * z;
        (quadratic + 2.0 * linear + self.constant).max(0.0)
    }

    /// The RMS error at the source point `p`.
    #[inline]
    pub fn rms(&self, p: &Point3) -> f64 {
        self.mean_square(p).sqrt()
    }
}

/// `[v]×`, the cross-product matrix: `[v]× w = v × w`.
pub(crate) fn hat(v: &Vector3) -> Matrix3 {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// `J(y) = [ −[y]×  I ]`: how a left perturbation `[ω; ν]` moves the point `y`.
pub(crate) fn point_jacobian(y: &Vector3) -> Matrix3x6<f64> {
    let mut jacobian = Matrix3x6::zeros();
    jacobian.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-hat(y)));
    jacobian
        .fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::identity());
    jacobian
}

/// The 6×6 map `[ω; ν_a] → [ω; ν_b]` that moves the origin of the translation
/// part from `a` to `b` (`ν_b = ν_a + ω × (b − a)`).
fn shift_origin(from: &Vector3, to: &Vector3) -> Matrix6<f64> {
    let mut shift = Matrix6::identity();
    shift
        .fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(-hat(&(to - from))));
    shift
}

impl RegistrationCovariance {
    /// The first-order covariance of the least-squares registration
    /// `target_from_source` of `pairs` (with the fit's `weights`, if any) under
    /// `noise`.
    ///
    /// # Errors
    /// [`UncertaintyError::NoiseLength`] when the per-point covariances are not one
    /// per pair; [`UncertaintyError::Degenerate`] when the points of positive
    /// weight do not determine the registration (collinear, coincident, fewer
    /// than 3).
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3, PointPair};
    /// use framereg_uncertainty::{NoiseModel, RegistrationCovariance};
    /// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0]]
    ///     .map(|p| PointPair::from_arrays(p, p))
    ///     .to_vec();
    /// let noise = NoiseModel::from_fle(0.5)?;
    /// let covariance = RegistrationCovariance::first_order(&pairs, None, &Isometry3::identity(), &noise)?;
    /// // At the centroid of N points the error is FLE/√N (Fitzpatrick et al. 1998).
    /// let centroid = Point3::new(100.0, 100.0, 0.0);
    /// let at_centroid = covariance.target_error(&centroid)?;
    /// assert!((at_centroid.rms - 0.5 / 3f64.sqrt()).abs() < 1e-12);
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn first_order(
        pairs: &[PointPair],
        weights: Option<&[f64]>,
        target_from_source: &Isometry3,
        noise: &NoiseModel,
    ) -> Result<Self, UncertaintyError> {
        noise.check_length(pairs.len())?;
        let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
        // Work about the weighted centroid of the mapped points: H is then
        // block-diagonal up to rounding and well conditioned in any unit.
        let (mut centroid, mut total) = (Vector3::zeros(), 0.0);
        for (i, pair) in pairs.iter().enumerate() {
            let w = weight(i);
            if w > 0.0 {
                centroid += (target_from_source * pair.source).coords * w;
                total += w;
            }
        }
        if total <= 0.0 {
            return Err(UncertaintyError::Degenerate);
        }
        centroid /= total;
        let mut information = Matrix6::zeros();
        let mut meat = Matrix6::zeros();
        for (i, pair) in pairs.iter().enumerate() {
            let w = weight(i);
            if w <= 0.0 {
                continue;
            }
            let mapped = (target_from_source * pair.source).coords - centroid;
            let jacobian = point_jacobian(&mapped);
            let residual_covariance = noise.residual_covariance(i, w, target_from_source);
            information += jacobian.transpose() * jacobian * w;
            meat += jacobian.transpose() * residual_covariance * jacobian * (w * w);
        }
        let inverse = invert_information(&information)?;
        let about_centroid = inverse * meat * inverse;
        let about_centroid = (about_centroid + about_centroid.transpose()) * 0.5;
        let to_origin = shift_origin(&centroid, &Vector3::zeros());
        Ok(Self {
            target_from_source: *target_from_source,
            covariance: to_origin * about_centroid * to_origin.transpose(),
            centroid,
        })
    }

    /// A covariance `Σ_ξ` about the target frame's origin, with the point its
    /// translation part is best stated about (target frame).
    pub(crate) fn from_parts(
        target_from_source: Isometry3,
        covariance: Matrix6<f64>,
        centroid: Vector3,
    ) -> Self {
        Self {
            target_from_source,
            covariance,
            centroid,
        }
    }

    /// The registration whose covariance this is.
    pub fn target_from_source(&self) -> &Isometry3 {
        &self.target_from_source
    }

    /// `Σ_ξ`, `ξ = [ω; ν]`, about the target frame's origin: framereg-fusion's and
    /// the registration file's convention.
    pub fn covariance(&self) -> &Matrix6<f64> {
        &self.covariance
    }

    /// `Σ_ξ` with the translation part stated at `origin` (a point of the target
    /// frame): `ν_o = ν + ω × o`.
    pub fn about(&self, origin: &Point3) -> Matrix6<f64> {
        let shift = shift_origin(&Vector3::zeros(), &origin.coords);
        let moved = shift * self.covariance * shift.transpose();
        (moved + moved.transpose()) * 0.5
    }

    /// The weighted centroid of the mapped points (target frame): where rotation
    /// and translation errors of a least-squares fit are uncorrelated (for
    /// [`three_point`](Self::three_point), the centroid of the three points used).
    pub fn centroid(&self) -> Point3 {
        Point3::from(self.centroid)
    }

    /// The RMS error as a quadratic form in the source point (see [`RmsField`]):
    /// the same numbers as [`target_rms`](Self::target_rms) at a fraction of the
    /// cost.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Point3, PointPair, Vector3};
    /// use framereg_uncertainty::{NoiseModel, RegistrationCovariance};
    /// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0], [100.0, 50.0, 80.0]]
    ///     .map(|p| PointPair::from_arrays(p, p)).to_vec();
    /// let map = Isometry3::new(Vector3::new(2000.0, 100.0, -500.0), Vector3::new(0.1, 0.2, 0.5));
    /// let pairs: Vec<PointPair> = pairs.iter().map(|p| PointPair::new(p.source, map * p.source)).collect();
    /// let covariance = RegistrationCovariance::first_order(&pairs, None, &map, &NoiseModel::from_fle(0.5)?)?;
    /// let field = covariance.rms_field();
    /// let y = Point3::new(900.0, -400.0, 300.0);
    /// assert!((field.rms(&y) / covariance.target_rms(&y) - 1.0).abs() < 1e-12);
    /// # Ok::<(), framereg_uncertainty::UncertaintyError>(())
    /// ```
    pub fn rms_field(&self) -> RmsField {
        let about = self.about(&Point3::from(self.centroid));
        let a = about.fixed_view::<3, 3>(0, 0).into_owned();
        let b = about.fixed_view::<3, 3>(0, 3).into_owned();
        let c = about.fixed_view::<3, 3>(3, 3).into_owned();
        let cross = Vector3::new(
            b[(2, 1)] - b[(1, 2)],
            b[(0, 2)] - b[(2, 0)],
            b[(1, 0)] - b[(0, 1)],
        );
        let rotation = *self
            .target_from_source
            .rotation
            .to_rotation_matrix()
            .matrix();
        let quadratic = rotation.transpose() * (Matrix3::identity() * a.trace() - a) * rotation;
        RmsField {
            center: (self.target_from_source.inverse() * Point3::from(self.centroid)).coords,
            quadratic: (quadratic + quadratic.transpose()) * 0.5,
            linear: rotation.transpose() * cross,
            constant: c.trace(),
        }
    }

    /// The covariance of the error of the mapped point `T̂ p`, for `p` a point of
    /// the source frame: `J(ŷ) Σ_ξ J(ŷ)ᵀ`.
    pub fn target_covariance(&self, point_in_source: &Point3) -> Matrix3 {
        let mapped = (self.target_from_source * point_in_source).coords;
        let jacobian = point_jacobian(&mapped);
        let covariance = jacobian * self.covariance * jacobian.transpose();
        (covariance + covariance.transpose()) * 0.5
    }

    /// The RMS error of the mapped point `T̂ p` (`√trace Σ_TRE`): the fast path of
    /// error maps, with no allocation and no eigen-decomposition.
    pub fn target_rms(&self, point_in_source: &Point3) -> f64 {
        self.target_covariance(point_in_source)
            .trace()
            .max(0.0)
            .sqrt()
    }

    /// RMS, covariance and 95 % radius of the error at `point_in_source`.
    ///
    /// # Errors
    /// [`UncertaintyError::NonFiniteTarget`] (index 0) for a non-finite point.
    pub fn target_error(&self, point_in_source: &Point3) -> Result<TargetError, UncertaintyError> {
        if !point_in_source.iter().all(|c| c.is_finite()) {
            return Err(UncertaintyError::NonFiniteTarget { index: 0 });
        }
        TargetError::from_covariance(self.target_covariance(point_in_source))
    }

    /// [`target_error`](Self::target_error) at every point, naming a bad one by
    /// its index.
    ///
    /// # Errors
    /// [`UncertaintyError::NonFiniteTarget`] with the point's index.
    pub fn target_errors(
        &self,
        points_in_source: &[Point3],
    ) -> Result<Vec<TargetError>, UncertaintyError> {
        points_in_source
            .iter()
            .enumerate()
            .map(|(index, point)| {
                self.target_error(point).map_err(|error| match error {
                    UncertaintyError::NonFiniteTarget { .. } => {
                        UncertaintyError::NonFiniteTarget { index }
                    }
                    other => other,
                })
            })
            .collect()
    }
}

/// `H⁻¹` by Cholesky, refusing a singular or badly conditioned `H` (collinear
/// points leave the rotation about their line free).
pub(crate) fn invert_information(
    information: &Matrix6<f64>,
) -> Result<Matrix6<f64>, UncertaintyError> {
    let symmetric = (information + information.transpose()) * 0.5;
    let eigenvalues = symmetric.symmetric_eigenvalues();
    // The rotation block scales with length², the translation block not: compare
    // each block to its own largest eigenvalue.
    let rotation = symmetric.fixed_view::<3, 3>(0, 0).symmetric_eigenvalues();
    let translation = symmetric.fixed_view::<3, 3>(3, 3).symmetric_eigenvalues();
    let finite = eigenvalues.iter().all(|l| l.is_finite());
    if !finite
        || rotation.min() <= 1e-12 * rotation.max()
        || translation.min() <= 1e-12 * translation.max()
    {
        return Err(UncertaintyError::Degenerate);
    }
    let cholesky = Cholesky::new(symmetric).ok_or(UncertaintyError::Degenerate)?;
    Ok(cholesky.inverse())
}
