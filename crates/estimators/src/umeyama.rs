//! [`Umeyama`]: the weighted least-squares similarity fit (rotation, translation and
//! one uniform scale).
//!
//! Minimises `Σ wᵢ |c R pᵢ + t − qᵢ|²` over rotations `R`, translations `t` and
//! scales `c > 0`, following Umeyama (1991), "Least-squares estimation of
//! transformation parameters between two point patterns", IEEE TPAMI 13(4), with
//! the weights carried through every sum. In the paper's notation (`x` = source,
//! `y` = target, here weighted means and sums):
//!
//! - Eqs. 34–37: the centroids `μ_x = c_p`, `μ_y = c_q` and the source variance
//!   `σ²_x = Σ wᵢ |pᵢ − c_p|² / W`;
//! - Eq. 38: the cross-covariance `Σ_xy = H / W` with
//!   `H = Σ wᵢ (qᵢ − c_q)(pᵢ − c_p)ᵀ`, whose SVD is `U D Vᵀ`;
//! - Eq. 39 (and 43 for rank 2): `S = diag(1, 1, det(U Vᵀ))`;
//! - Eq. 40: `R = U S Vᵀ`;
//! - Eq. 42: `c = tr(D S) / σ²_x = (σ₁ + σ₂ + det(U Vᵀ) σ₃) / Σ wᵢ |pᵢ − c_p|²`
//!   (the factors `1/W` cancel);
//! - Eq. 41: `t = μ_y − c R μ_x`.
//!
//! The rotation and `tr(DS)` come from the shared kernel
//! [`best_rotation`] (one decomposition also gives the reflection report), the
//! moments from one pass ([`crate::parallel`]). A source with no spread is the
//! [`Degenerate`](framereg_core::RegistrationError::Degenerate) coincident error of
//! the pre-fit checks: the scale is then undefined.
//!
//! The map is `target = scale · R · source + t` with `target_from_source = (R, t)`
//! and `scale = c` ([`Registration::similarity`](framereg_core::Registration::similarity)).

use framereg_core::scaling::fit_in_scaled_coordinates;
use framereg_core::{
    Estimator, Fit, Isometry3, PairMoments, Point3, PointPair, Problem, RegistrationError,
    Translation3,
};
use serde::{Deserialize, Serialize};

use crate::parallel::{
    CrossMoments, Parallelism, accumulate_cross_moments_with, accumulate_moments_with,
};
use crate::rotation::{RotationFit, best_rotation};

/// The registry name of [`Umeyama`].
pub const NAME: &str = "umeyama";

/// Weighted least-squares similarity registration (Umeyama 1991): rotation,
/// translation and one uniform scale, always with a proper rotation.
///
/// ```
/// use framereg_core::{Estimator, Isometry3, PointPair, Problem, Vector3};
/// use framereg_estimators::Umeyama;
/// // The target frame is in millimetres, the source in metres.
/// let world_from_camera = Isometry3::new(Vector3::new(500.0, 0.0, 20.0), Vector3::new(0.1, 0.0, 0.4));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.0, 0.3, 0.0], [0.0, 0.0, 0.3]]
///     .iter()
///     .map(|&p| {
///         let source = nalgebra::Point3::from(p);
///         PointPair::new(source, world_from_camera * (source * 1000.0))
///     })
///     .collect();
/// let registration = Umeyama::new().estimate(&Problem::new(&pairs))?;
/// assert!((registration.scale - 1000.0).abs() < 1e-9);
/// assert!(registration.rms() < 1e-9);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Umeyama {
    /// Whether the pass over the pairs may use the rayon pool (the result is the
    /// same bits either way).
    pub parallelism: Parallelism,
}

impl Umeyama {
    /// The method, parallel above
    /// [`PARALLEL_CROSSOVER`](crate::parallel::PARALLEL_CROSSOVER) pairs.
    ///
    /// ```
    /// use framereg_core::Estimator;
    /// use framereg_estimators::Umeyama;
    /// let umeyama = Umeyama::new();
    /// assert_eq!((umeyama.name(), umeyama.min_pairs(), umeyama.estimates_scale()), ("umeyama", 3, true));
    /// ```
    pub fn new() -> Self {
        Self::default()
    }

    /// The same method with another [`Parallelism`].
    ///
    /// ```
    /// use framereg_estimators::{Umeyama, parallel::Parallelism};
    /// let umeyama = Umeyama::new().with_parallelism(Parallelism::Sequential);
    /// assert_eq!(umeyama.parallelism, Parallelism::Sequential);
    /// ```
    #[must_use]
    pub fn with_parallelism(mut self, parallelism: Parallelism) -> Self {
        self.parallelism = parallelism;
        self
    }
}

impl Estimator for Umeyama {
    fn name(&self) -> &str {
        NAME
    }

    fn min_pairs(&self) -> usize {
        3
    }

    fn estimates_scale(&self) -> bool {
        true
    }

    fn unit_free(&self) -> bool {
        true
    }

    /// In scaled coordinates ([`framereg_core::scaling`]) when the spread or the
    /// weights are far from 1.
    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        fit_in_scaled_coordinates(problem, self.min_pairs(), true, |problem| {
            problem.validate(self.min_pairs())?;
            let moments =
                accumulate_moments_with(problem.pairs(), problem.weights(), self.parallelism);
            let fit = fit_moments(&moments);
            Ok(Fit::new(fit.target_from_source, fit.scale)
                .with_rotation_figures(fit.rotation.singular_values, fit.rotation.reflection())
                .with_moments(moments))
        })
    }
}

/// A least-squares similarity fit without diagnostics: what the hot path writes.
/// The map is `target ≈ scale · R · source + t` with `target_from_source = (R, t)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SimilarityFit {
    /// The rigid part `(R, t)`.
    pub target_from_source: Isometry3,
    /// The uniform scale `c` (Umeyama's Eq. 42); 0 when source and target are
    /// uncorrelated (`H = 0`).
    pub scale: f64,
    /// The rotation as found by the kernel, with the singular values of the
    /// cross-covariance and the sign of `det(U Vᵀ)`.
    pub rotation: RotationFit,
    /// The weighted source centroid `c_p`.
    pub source_centroid: Point3,
    /// The weighted target centroid `c_q`.
    pub target_centroid: Point3,
    /// The total weight `Σ w`.
    pub weight_sum: f64,
}

impl SimilarityFit {
    /// The identity fit (scale 1) with zero weight: a starting value for caller
    /// storage.
    ///
    /// ```
    /// use framereg_estimators::umeyama::SimilarityFit;
    /// assert_eq!(SimilarityFit::identity().scale, 1.0);
    /// ```
    pub fn identity() -> Self {
        Self {
            target_from_source: Isometry3::identity(),
            scale: 1.0,
            rotation: best_rotation(&framereg_core::Matrix3::zeros()),
            source_centroid: Point3::origin(),
            target_centroid: Point3::origin(),
            weight_sum: 0.0,
        }
    }

    /// Whether every figure is finite (false after a fit of no pair, zero total
    /// weight, a source without spread, or non-finite input).
    pub fn is_finite(&self) -> bool {
        let isometry = &self.target_from_source;
        self.scale.is_finite()
            && isometry.translation.vector.iter().all(|x| x.is_finite())
            && isometry.rotation.coords.iter().all(|x| x.is_finite())
            && self.rotation.singular_values.iter().all(|x| x.is_finite())
            && self.source_centroid.iter().all(|x| x.is_finite())
            && self.target_centroid.iter().all(|x| x.is_finite())
    }
}

impl Default for SimilarityFit {
    fn default() -> Self {
        Self::identity()
    }
}

/// The least-squares similarity fit for the given moments (no pass over the pairs).
///
/// ```
/// use framereg_core::{Isometry3, PairMoments, PointPair, Vector3};
/// use framereg_estimators::umeyama::fit_moments;
/// let truth = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * (nalgebra::Point3::from(p) * 2.5)))
///     .collect();
/// let fit = fit_moments(&PairMoments::accumulate(&pairs, None));
/// assert!((fit.scale - 2.5).abs() < 1e-14);
/// ```
pub fn fit_moments(moments: &PairMoments) -> SimilarityFit {
    similarity_fit(
        best_rotation(&moments.cross_covariance()),
        moments.source_scatter().trace(),
        moments.source_centroid(),
        moments.target_centroid(),
        moments.weight_sum,
    )
}

/// The least-squares similarity fit for the given reduced moments.
///
/// ```
/// use framereg_core::{Isometry3, PointPair, Vector3};
/// use framereg_estimators::{parallel::accumulate_cross_moments, umeyama::fit_cross_moments};
/// let truth = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * (nalgebra::Point3::from(p) * 0.5)))
///     .collect();
/// let fit = fit_cross_moments(&accumulate_cross_moments(&pairs, None));
/// assert!((fit.scale - 0.5).abs() < 1e-15);
/// ```
// Always inlined, so that `umeyama` builds the fit in the caller's storage,
// as `kabsch::fit_cross_moments` is for `kabsch` (whose 32-pair time grew
// by about 7 % when the compiler once left it out of line, behind a memcpy).
#[inline(always)]
pub fn fit_cross_moments(moments: &CrossMoments) -> SimilarityFit {
    let (source_centroid, target_centroid, cross_covariance) = moments.centred();
    similarity_fit(
        best_rotation(&cross_covariance),
        moments.source_variance_sum(),
        source_centroid,
        target_centroid,
        moments.weight_sum,
    )
}

/// The allocation-free hot path: the weighted least-squares similarity of
/// `pairs`, returned by value, with no validation and no diagnostics.
///
/// ```
/// use framereg_core::{Isometry3, PointPair, Vector3};
/// use framereg_estimators::kernels::umeyama;
/// let truth = Isometry3::new(Vector3::new(10.0, 0.0, -5.0), Vector3::new(0.0, 1.0, 0.0));
/// let pairs: Vec<PointPair> = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]]
///     .iter()
///     .map(|&p| PointPair::new(p.into(), truth * (nalgebra::Point3::from(p) * 4.0)))
///     .collect();
/// assert!((umeyama(&pairs, None).scale - 4.0).abs() < 1e-14);
/// ```
pub fn umeyama(pairs: &[PointPair], weights: Option<&[f64]>) -> SimilarityFit {
    umeyama_with(pairs, weights, Parallelism::Auto)
}

/// [`umeyama`] with an explicit [`Parallelism`] (the same bits for every
/// choice).
///
/// ```
/// use framereg_core::PointPair;
/// use framereg_estimators::{kernels::umeyama_with, parallel::Parallelism};
/// let pairs: Vec<PointPair> = (0..100)
///     .map(|i| {
///         let f = i as f64;
///         PointPair::from_arrays([f, f.sin(), f.cos()], [2.0 * f, 2.0 * f.sin(), 2.0 * f.cos()])
///     })
///     .collect();
/// let fit = umeyama_with(&pairs, None, Parallelism::Sequential);
/// assert!((fit.scale - 2.0).abs() < 1e-14);
/// ```
pub fn umeyama_with(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    parallelism: Parallelism,
) -> SimilarityFit {
    fit_cross_moments(&accumulate_cross_moments_with(pairs, weights, parallelism))
}

/// Assembles the fit: `c = tr(DS) / (W σ²_x)` (Eq. 42), `t = c_q − c R c_p`
/// (Eq. 41).
fn similarity_fit(
    rotation: RotationFit,
    source_variance_sum: f64,
    source_centroid: Point3,
    target_centroid: Point3,
    weight_sum: f64,
) -> SimilarityFit {
    let scale = rotation.optimal_trace() / source_variance_sum;
    let translation = target_centroid.coords - (rotation.rotation * source_centroid.coords) * scale;
    SimilarityFit {
        target_from_source: Isometry3::from_parts(
            Translation3::from(translation),
            rotation.quaternion(),
        ),
        scale,
        rotation,
        source_centroid,
        target_centroid,
        weight_sum,
    }
}
