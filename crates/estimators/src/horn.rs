//! [`Horn`]: least-squares rigid registration by Horn's unit quaternion.
//!
//! B. K. P. Horn, "Closed-form solution of absolute orientation using unit
//! quaternions", J. Opt. Soc. Am. A 4(4), 629–642, 1987. For weighted pairs
//! `(pᵢ, qᵢ)` it minimises `Σ wᵢ ‖qᵢ − (R pᵢ + t)‖²` over proper rotations `R` and
//! translations `t`:
//!
//! 1. Centroids (Horn §2): the best translation takes the weighted source centroid
//!    `c_p` to the target centroid `c_q`, `t = c_q − R c_p`, so the rotation is
//!    found from the centred points alone.
//! 2. Sums of products (Horn §4): `M = Σ wᵢ (pᵢ − c_p)(qᵢ − c_q)ᵀ` with entries
//!    `S_ab = Σ wᵢ a′ᵢ b′ᵢ` (`a` a source coordinate, `b` a target one). Here
//!    `M = Hᵀ` for framereg's cross-covariance
//!    [`H`](framereg_core::PairMoments::cross_covariance).
//! 3. The symmetric 4×4 matrix `N` of Horn §4 built from the `S_ab`
//!    ([`horn_matrix`]): the sum to maximise is the quadratic form `q̊ᵀ N q̊` in the
//!    unit quaternion `q̊`.
//! 4. Horn §4: the maximising unit quaternion is the eigenvector of `N`'s most
//!    positive eigenvalue ([`horn_rotation`]).
//!
//! The eigen-solver is nalgebra's `SymmetricEigen` on the 4×4 `N`: Horn is here as
//! an independent check on the SVD methods ([`Kabsch`](crate::Kabsch),
//! [`Umeyama`](crate::Umeyama)), with which it agrees to about 1e-15 on
//! well-conditioned data, not to be fast.
//!
//! # Reflections
//! The quaternion parametrises SO(3) directly, so Horn never returns a reflection,
//! whatever the data. When the best *orthogonal* fit would have been one (a
//! mirrored frame, a flipped axis), [`Horn::estimate`] still says so
//! ([`ReflectionReport::check`] on the cross-covariance), like the SVD methods.

use framereg_core::scaling::fit_in_scaled_coordinates;
use nalgebra::{Quaternion, SymmetricEigen};
use serde::{Deserialize, Serialize};

use framereg_core::error::Field;
use framereg_core::{
    Estimator, Fit, Isometry3, Matrix3, Matrix4, PairMoments, Point3, Problem, ReflectionReport,
    RegistrationError, Translation3, UnitQuaternion,
};

/// Horn's (1987) unit-quaternion least-squares registration, weighted, rigid (see
/// the [module docs](self)).
///
/// ```
/// use framereg_core::metrics::rotation_error;
/// use framereg_core::{Estimator, Isometry3, PointPair, Problem, Vector3};
/// use framereg_estimators::Horn;
/// let truth = Isometry3::new(Vector3::new(10.0, -5.0, 2.0), Vector3::new(0.3, -0.1, 1.2));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 80.0, 0.0], [0.0, 0.0, 60.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * nalgebra::Point3::from(p)))
///     .collect();
/// let registration = Horn::new().estimate(&Problem::new(&pairs))?;
/// assert!(registration.rms() < 1e-12);
/// assert!(rotation_error(&registration.target_from_source, &truth) < 1e-15);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Horn;

impl Horn {
    /// The registry name, `"horn"`.
    pub const NAME: &'static str = "horn";

    /// Horn's method (it has no options: weights come with the
    /// [`Problem`]).
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::Horn;
    /// let method = Horn::new();
    /// assert_eq!(method.name(), "horn");
    /// assert!(!method.estimates_scale());
    /// ```
    pub const fn new() -> Self {
        Self
    }
}

impl Estimator for Horn {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn min_pairs(&self) -> usize {
        3
    }

    /// # Errors
    /// Those of [`Problem::validate`], and [`RegistrationError::NonFinite`] naming
    /// the largest value should the products of finite coordinates overflow (the
    /// pre-fit checks of `estimate` report that first, as out of range).
    fn unit_free(&self) -> bool {
        true
    }

    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        fit_in_scaled_coordinates(problem, self.min_pairs(), true, |problem| {
            problem.validate(self.min_pairs())?;
            let moments = PairMoments::accumulate(problem.pairs(), problem.weights());
            let fit = fit_moments(&moments).ok_or_else(|| overflow(problem))?;
            Ok(fit.with_moments(moments))
        })
    }
}

/// Horn's fit for the given moments (no pass over the pairs), or `None` when the
/// cross-covariance is not finite.
pub(crate) fn fit_moments(moments: &PairMoments) -> Option<Fit> {
    let cross_covariance = moments.cross_covariance();
    let rotation = horn_rotation(&cross_covariance)?;
    // Horn §2: the translation takes the rotated source centroid to the target's.
    let translation =
        moments.target_centroid().coords - rotation * moments.source_centroid().coords;
    let target_from_source = Isometry3::from_parts(Translation3::from(translation), rotation);
    Some(
        Fit::new(target_from_source, 1.0)
            .with_reflection(ReflectionReport::check(&cross_covariance)),
    )
}

/// Horn's symmetric 4×4 matrix `N` (Horn 1987 §4) for the cross-covariance
/// `H = Σ wᵢ (qᵢ − c_q)(pᵢ − c_p)ᵀ` (target times source transposed, as
/// [`PairMoments::cross_covariance`] gives it). For a unit quaternion
/// `q̊ = (w, x, y, z)`, `q̊ᵀ N q̊ = Σ wᵢ (qᵢ − c_q) · R(q̊) (pᵢ − c_p)`, the sum the
/// best rotation maximises.
///
/// ```
/// use framereg_core::Matrix3;
/// use framereg_estimators::horn::horn_matrix;
/// // Identical point sets: H is the scatter, N's top-left entry its trace.
/// let h = Matrix3::from_diagonal(&[3.0, 2.0, 1.0].into());
/// let n = horn_matrix(&h);
/// assert_eq!(n[(0, 0)], 6.0);
/// assert_eq!(n, n.transpose());
/// ```
pub fn horn_matrix(cross_covariance: &Matrix3) -> Matrix4 {
    // Horn's S_ab = Σ a′ b′ with a a source (left) and b a target (right)
    // coordinate: the entries of M = Hᵀ, i.e. S_ab = H[(b, a)].
    let s = |a: usize, b: usize| cross_covariance[(b, a)];
    let (sxx, sxy, sxz) = (s(0, 0), s(0, 1), s(0, 2));
    let (syx, syy, syz) = (s(1, 0), s(1, 1), s(1, 2));
    let (szx, szy, szz) = (s(2, 0), s(2, 1), s(2, 2));
    #[rustfmt::skip]
    let n = Matrix4::new(
        sxx + syy + szz, syz - szy,        szx - sxz,        sxy - syx,
        syz - szy,       sxx - syy - szz,  sxy + syx,        szx + sxz,
        szx - sxz,       sxy + syx,        -sxx + syy - szz, syz + szy,
        sxy - syx,       szx + sxz,        syz + szy,        -sxx - syy + szz,
    );
    n
}

/// The proper rotation maximising `Σ wᵢ (qᵢ − c_q) · R (pᵢ − c_p)` for the
/// cross-covariance `H` ([`PairMoments::cross_covariance`]): the unit eigenvector
/// of [`horn_matrix`]'s most positive eigenvalue (Horn 1987 §4), as a quaternion
/// `(w, x, y, z)`.
///
/// `None` when `H` has a non-finite entry.
///
/// When that eigenvalue is repeated (collinear or coincident points, which
/// [`Diagnostics::prefit`](framereg_core::Diagnostics::prefit) rejects first) the
/// rotation is not unique and one of the optimal rotations is returned.
///
/// ```
/// use framereg_core::metrics::rotation_angle;
/// use framereg_core::{Matrix3, Rotation3, UnitQuaternion, Vector3};
/// use framereg_estimators::horn::horn_rotation;
/// let truth = Rotation3::new(Vector3::new(0.2, -0.4, 0.9));
/// let scatter = Matrix3::from_diagonal(&[5.0, 3.0, 1.0].into());
/// let h = truth.matrix() * scatter; // H = R Σ (p pᵀ)
/// let estimate = horn_rotation(&h).unwrap();
/// let error = rotation_angle(&(estimate.inverse() * UnitQuaternion::from(truth)));
/// assert!(error < 1e-15);
/// ```
pub fn horn_rotation(cross_covariance: &Matrix3) -> Option<UnitQuaternion> {
    if !cross_covariance.iter().all(|h| h.is_finite()) {
        return None;
    }
    // `SymmetricEigen::new` iterates until it converges, which the implicit
    // symmetric QR algorithm does for every finite symmetric matrix.
    let eigen = SymmetricEigen::new(horn_matrix(cross_covariance));
    let largest = eigen.eigenvalues.imax();
    let v = eigen.eigenvectors.column(largest);
    Some(UnitQuaternion::from_quaternion(Quaternion::new(
        v[0], v[1], v[2], v[3],
    )))
}

/// The error for sums that overflowed: the pair with the largest coordinate.
fn overflow(problem: &Problem<'_>) -> RegistrationError {
    let magnitude = |p: &Point3| p.coords.amax();
    let (index, field) = problem
        .pairs()
        .iter()
        .enumerate()
        .flat_map(|(i, pair)| {
            [
                (i, Field::Source, magnitude(&pair.source)),
                (i, Field::Target, magnitude(&pair.target)),
            ]
        })
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .map_or((0, Field::Source), |(i, field, _)| (i, field));
    RegistrationError::NonFinite { index, field }
}
