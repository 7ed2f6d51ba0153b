//! [`Kabsch`]: the weighted least-squares rigid fit.
//!
//! Minimises `Σ wᵢ |R pᵢ + t − qᵢ|²` over rotations `R` and translations `t`
//! (source points `pᵢ`, target points `qᵢ`, weights `wᵢ ≥ 0`):
//!
//! 1. the optimal translation puts the weighted source centroid onto the target
//!    centroid, `t = c_q − R c_p` (Kabsch 1976; Arun, Huang & Blostein 1987,
//!    Eq. 10);
//! 2. the optimal rotation maximises `tr(Rᵀ H)` for the centred cross-covariance
//!    `H = Σ wᵢ (qᵢ − c_q)(pᵢ − c_p)ᵀ`: with the SVD `H = U Σ Vᵀ`,
//!    `R = U diag(1, 1, det(U Vᵀ)) Vᵀ` (Kabsch 1976 and its 1978 correction for the
//!    reflection case; Arun et al. 1987 Eq. 13, whose `X = V Uᵀ` is for the
//!    transposed `H`; Umeyama 1991 Eqs. 39–40 with `c = 1`).
//!
//! The moments come from one pass over the pairs taken about the first pair of
//! positive weight
//! ([`PairMoments`]), in parallel for large inputs ([`crate::parallel`]); the
//! rotation from the shared kernel [`best_rotation`], a one-sided Jacobi SVD that
//! also gives the singular values and `det(U Vᵀ)`. A fit that wanted a reflection
//! still returns the proper rotation and records a
//! [`ReflectionReport`](framereg_core::ReflectionReport) in the diagnostics (with a
//! warning): on well-spread points a wanted reflection means one frame is mirrored.
//!
//! Besides the [`Estimator`] implementation, which validates, diagnoses and reports
//! residuals, the module has an allocation-free hot path for composite methods
//! (RANSAC hypotheses, local refits, Monte Carlo): [`kabsch`] (and
//! [`kabsch_with`]) and [`fit_moments`] / [`fit_cross_moments`] return a
//! [`RigidFit`] by value and nothing else (gathered with the other kernels in
//! [`crate::kernels`]). On 32 pairs the kernel is about 3.5× faster
//! than a plain nalgebra implementation (centroids, covariance, `Matrix3::svd`,
//! determinant fix), and `estimate` takes about five times as long as that plain
//! one, most of it the pre-fit checks (every pairwise distance compared between
//! the frames) and the residuals (`kabsch-vs-plain-nalgebra` in
//! `benches/estimators.rs`; the README states the current ratios, `BENCHMARKS.md`
//! the runs).

use framereg_core::scaling::fit_in_scaled_coordinates;
use framereg_core::{
    Estimator, Fit, Isometry3, PairMoments, Point3, PointPair, Problem, RegistrationError,
    Translation3,
};
use serde::{Deserialize, Serialize};

use crate::parallel::{
    CrossMoments, Parallelism, accumulate_moments_with, accumulate_rigid_moments,
};
use crate::rotation::{RotationFit, best_rotation};

/// The registry name of [`Kabsch`].
pub const NAME: &str = "kabsch";

/// Weighted least-squares rigid registration (Kabsch 1976/1978; Arun, Huang &
/// Blostein 1987), always returning a proper rotation.
///
/// ```
/// use framereg_core::{Estimator, Isometry3, PointPair, Problem, Vector3};
/// use framereg_estimators::Kabsch;
/// let world_from_robot =
///     Isometry3::new(Vector3::new(500.0, -250.0, 10.0), Vector3::new(0.0, 0.0, 0.7));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [300.0, 0.0, 0.0], [0.0, 300.0, 0.0], [0.0, 0.0, 300.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), world_from_robot * nalgebra::Point3::from(p)))
///     .collect();
/// let registration = Kabsch::new().estimate(&Problem::new(&pairs))?;
/// let error = registration.target_from_source.inverse() * world_from_robot;
/// assert!(error.rotation.angle() < 1e-14 && error.translation.vector.norm() < 1e-12);
/// assert!(registration.rms() < 1e-12);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Kabsch {
    /// Whether the pass over the pairs may use the rayon pool (the result is the
    /// same bits either way).
    pub parallelism: Parallelism,
}

impl Kabsch {
    /// The method, parallel above
    /// [`PARALLEL_CROSSOVER`](crate::parallel::PARALLEL_CROSSOVER) pairs.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::Kabsch;
    /// let kabsch = Kabsch::new();
    /// assert_eq!((kabsch.name(), kabsch.min_pairs(), kabsch.estimates_scale()), ("kabsch", 3, false));
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// The same method with another [`Parallelism`] (e.g. `Sequential` inside an
    /// already parallel loop).
    ///
    /// ```
    /// use framereg_estimators::{Kabsch, parallel::Parallelism};
    /// let kabsch = Kabsch::new().with_parallelism(Parallelism::Sequential);
    /// assert_eq!(kabsch.parallelism, Parallelism::Sequential);
    /// ```
    #[must_use]
    pub fn with_parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }
}

impl Estimator for Kabsch {
    fn name(&self) -> &str {
        NAME
    }

    fn min_pairs(&self) -> usize {
        3
    }

    fn unit_free(&self) -> bool {
        true
    }

    /// In scaled coordinates ([`framereg_core::scaling`]) when the spread or the
    /// weights are far from 1. One pass for the cross moments only (the kernel's
    /// pass), from which the fit is formed as [`fit_moments`] forms it from the
    /// full moments: the same bits as [`fit_for_estimate`](Self::fit_for_estimate).
    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        fit_in_scaled_coordinates(problem, self.min_pairs(), true, |problem| {
            problem.validate(self.min_pairs())?;
            let moments =
                accumulate_rigid_moments(problem.pairs(), problem.weights(), self.parallelism);
            Ok(fit_cross_moments_as_full(&moments).to_fit())
        })
    }

    /// [`fit`](Self::fit) with the full moments (the scatter sums too, taken in
    /// the same pass), which the diagnostics of `estimate` reuse.
    fn fit_for_estimate(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        fit_in_scaled_coordinates(problem, self.min_pairs(), true, |problem| {
            problem.validate(self.min_pairs())?;
            let moments =
                accumulate_moments_with(problem.pairs(), problem.weights(), self.parallelism);
            Ok(fit_moments(&moments).to_fit().with_moments(moments))
        })
    }
}

/// [`fit_moments`] from the cross moments alone, with the same bits: the inner
/// loops take the cross sums with the same operations whether or not they take
/// the scatters too ([`crate::parallel`]), and the centroids and the
/// cross-covariance are formed here with the divisions of
/// [`PairMoments`](framereg_core::PairMoments) (the kernel's
/// [`fit_cross_moments`] multiplies by one reciprocal instead, which differs in
/// the last bits).
#[inline(always)]
fn fit_cross_moments_as_full(moments: &CrossMoments) -> RigidFit {
    rigid_fit(
        best_rotation(&moments.cross_covariance()),
        moments.source_centroid(),
        moments.target_centroid(),
        moments.weight_sum,
    )
}

/// A least-squares rigid fit without diagnostics: what the hot path writes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidFit {
    /// The fitted map, `target ≈ target_from_source * source`.
    pub target_from_source: Isometry3,
    /// The rotation as found by the kernel, with the singular values of the
    /// cross-covariance and the sign of `det(U Vᵀ)`.
    pub rotation: RotationFit,
    /// The weighted source centroid `c_p`.
    pub source_centroid: Point3,
    /// The weighted target centroid `c_q`.
    pub target_centroid: Point3,
    /// The total weight `Σ w` (the number of pairs when unweighted).
    pub weight_sum: f64,
}

impl RigidFit {
    /// The fit as the trait's [`Fit`]: the transform, scale 1, the singular values
    /// and the wanted reflection, if any.
    ///
    /// ```
    /// use framereg_estimators::kabsch::RigidFit;
    /// let fit = RigidFit::identity().to_fit();
    /// assert_eq!(fit.scale, 1.0);
    /// ```
    #[inline]
    pub fn to_fit(&self) -> Fit {
        Fit::new(self.target_from_source, 1.0)
            .with_rotation_figures(self.rotation.singular_values, self.rotation.reflection())
    }

    /// The identity fit with zero weight: a starting value for caller storage.
    ///
    /// ```
    /// use framereg_estimators::kabsch::RigidFit;
    /// let fit = RigidFit::identity();
    /// assert_eq!(fit.weight_sum, 0.0);
    /// assert!(fit.is_finite());
    /// ```
    pub fn identity() -> Self {
        Self {
            target_from_source: Isometry3::identity(),
            rotation: best_rotation(&framereg_core::Matrix3::zeros()),
            source_centroid: Point3::origin(),
            target_centroid: Point3::origin(),
            weight_sum: 0.0,
        }
    }

    /// Whether every figure is finite: false after a fit of no pair, of zero total
    /// weight, or of non-finite input (the hot path does not validate).
    pub fn is_finite(&self) -> bool {
        let isometry = &self.target_from_source;
        isometry.translation.vector.iter().all(|x| x.is_finite())
            && isometry.rotation.coords.iter().all(|x| x.is_finite())
            && self.rotation.singular_values.iter().all(|x| x.is_finite())
            && self.source_centroid.iter().all(|x| x.is_finite())
            && self.target_centroid.iter().all(|x| x.is_finite())
    }
}

impl Default for RigidFit {
    fn default() -> Self {
        Self::identity()
    }
}

/// The least-squares rigid fit for the given moments (no pass over the pairs).
///
/// ```
/// use framereg_core::{Isometry3, PairMoments, PointPair, Vector3};
/// use framereg_estimators::kabsch::fit_moments;
/// let truth = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * nalgebra::Point3::from(p)))
///     .collect();
/// let fit = fit_moments(&PairMoments::accumulate(&pairs, None));
/// assert!((fit.target_from_source.inverse() * truth).rotation.angle() < 1e-15);
/// ```
pub fn fit_moments(moments: &PairMoments) -> RigidFit {
    rigid_fit(
        best_rotation(&moments.cross_covariance()),
        moments.source_centroid(),
        moments.target_centroid(),
        moments.weight_sum,
    )
}

/// The least-squares rigid fit for the given reduced moments (no pass over the
/// pairs).
///
/// ```
/// use framereg_core::{Isometry3, PointPair, Vector3};
/// use framereg_estimators::{kabsch::fit_cross_moments, parallel::accumulate_cross_moments};
/// let truth = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * nalgebra::Point3::from(p)))
///     .collect();
/// let fit = fit_cross_moments(&accumulate_cross_moments(&pairs, None));
/// assert!((fit.target_from_source.inverse() * truth).translation.vector.norm() < 1e-14);
/// ```
// Always inlined, so that the kernels build the fit in the caller's storage.
// Left to the compiler, the choice moved with unrelated code: once out of
// line, the result went through a memcpy, which made the 32-pair kernel about
// 7 % slower (BENCHMARKS.md).
#[inline(always)]
pub fn fit_cross_moments(moments: &CrossMoments) -> RigidFit {
    let (source_centroid, target_centroid, cross_covariance) = moments.centred();
    rigid_fit(
        best_rotation(&cross_covariance),
        source_centroid,
        target_centroid,
        moments.weight_sum,
    )
}

/// The allocation-free hot path: the weighted least-squares rigid fit of `pairs`,
/// returned by value, with no validation and no diagnostics (one pass over the
/// pairs for [`CrossMoments`], the rotation kernel, the translation).
///
/// The input is not checked: with no pair, zero total weight or non-finite values,
/// the fit is not [finite](RigidFit::is_finite), and degenerate geometry
/// (coincident or collinear points) gives *a* minimiser, not an error. Validate
/// once with [`Problem::validate`] and
/// [`Diagnostics::prefit`](framereg_core::Diagnostics::prefit) when that matters.
/// Parallel above [`PARALLEL_CROSSOVER`](crate::parallel::PARALLEL_CROSSOVER)
/// pairs (same bits as sequential).
///
/// ```
/// use framereg_core::{Isometry3, PointPair, Vector3};
/// use framereg_estimators::kernels::kabsch;
/// let truth = Isometry3::new(Vector3::new(10.0, 0.0, -5.0), Vector3::new(0.0, 1.0, 0.0));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * nalgebra::Point3::from(p)))
///     .collect();
/// let fit = kabsch(&pairs, None);
/// assert!((fit.target_from_source.inverse() * truth).rotation.angle() < 1e-15);
/// assert_eq!(fit.weight_sum, 3.0);
/// ```
pub fn kabsch(pairs: &[PointPair], weights: Option<&[f64]>) -> RigidFit {
    kabsch_with(pairs, weights, Parallelism::Auto)
}

/// [`kabsch`] with an explicit [`Parallelism`] (e.g. `Sequential` for the many
/// small fits of a consensus loop that is itself parallel); the same bits for
/// every choice.
///
/// ```
/// use framereg_core::PointPair;
/// use framereg_estimators::{kernels::kabsch_with, parallel::Parallelism};
/// let pairs: Vec<PointPair> = (0..100)
///     .map(|i| {
///         let f = i as f64;
///         PointPair::from_arrays([f, f.sin(), f.cos()], [-f.sin(), f, f.cos() + 1.0])
///     })
///     .collect();
/// let one = kabsch_with(&pairs, None, Parallelism::Sequential);
/// let many = kabsch_with(&pairs, None, Parallelism::Parallel);
/// assert_eq!(one, many);
/// ```
pub fn kabsch_with(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    parallelism: Parallelism,
) -> RigidFit {
    fit_cross_moments(&accumulate_rigid_moments(pairs, weights, parallelism))
}

/// Assembles the fit: `t = c_q − R c_p`.
#[inline(always)]
fn rigid_fit(
    rotation: RotationFit,
    source_centroid: Point3,
    target_centroid: Point3,
    weight_sum: f64,
) -> RigidFit {
    let translation = target_centroid - rotation.rotation * source_centroid;
    RigidFit {
        target_from_source: Isometry3::from_parts(
            Translation3::from(translation),
            rotation.quaternion(),
        ),
        rotation,
        source_centroid,
        target_centroid,
        weight_sum,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cheap `fit` (cross moments only) and the `fit` that `estimate` calls
    /// (the full moments) give the same bits, weighted or not, on one block,
    /// many, and the parallel tree.
    #[test]
    fn the_cheap_fit_has_the_bits_of_the_full_moment_fit() {
        use framereg_core::Problem;
        for count in [3usize, 32, 257, 1000, 70_000] {
            let pairs: Vec<PointPair> = (0..count)
                .map(|i| {
                    let f = i as f64;
                    let p = [
                        1e3 * (0.37 * f).sin(),
                        2e3 + 1e3 * (0.71 * f).cos(),
                        1e3 * (0.13 * f).sin(),
                    ];
                    let q = [
                        -p[1] + 5.0 + 1e-3 * (3.1 * f).sin(),
                        p[0] - 3.0,
                        p[2] + 1e-3 * (5.3 * f).cos(),
                    ];
                    PointPair::from_arrays(p, q)
                })
                .collect();
            let weights: Vec<f64> = (0..count).map(|i| 0.5 + (i % 7) as f64).collect();
            for weighted in [false, true] {
                let mut problem = Problem::new(&pairs);
                if weighted {
                    problem = problem.with_weights(&weights);
                }
                for parallelism in [Parallelism::Sequential, Parallelism::Parallel] {
                    let kabsch = Kabsch::new().with_parallelism(parallelism);
                    let cheap = kabsch.fit(&problem).unwrap();
                    let full = kabsch.fit_for_estimate(&problem).unwrap();
                    assert!(cheap.moments.is_none() && full.moments.is_some());
                    assert_eq!(
                        cheap.target_from_source, full.target_from_source,
                        "{count} {weighted}"
                    );
                    assert_eq!(cheap.singular_values, full.singular_values);
                    assert_eq!(cheap.reflection, full.reflection);
                    let rotation = cheap.target_from_source.rotation.to_rotation_matrix();
                    let matrix = rotation.matrix();
                    assert!(
                        (matrix.transpose() * matrix - framereg_core::Matrix3::identity()).norm()
                            < 1e-14
                    );
                    assert!((matrix.determinant() - 1.0).abs() < 1e-14);
                }
            }
        }
    }

    #[test]
    fn empty_input_is_not_finite_and_does_not_panic() {
        assert!(!kabsch(&[], None).is_finite());
        let pairs = [PointPair::from_arrays([0.0; 3], [1.0; 3]); 3];
        assert!(!kabsch(&pairs, Some(&[0.0, 0.0, 0.0])).is_finite());
    }
}
