//! The [`Estimator`] trait every registration method implements: a cheap
//! [`fit`](Estimator::fit) and the rich [`estimate`](Estimator::estimate) built on it.

use crate::diagnostics::{Diagnostics, PrefitPolicy, ScaleModel};
use crate::error::RegistrationError;
use crate::fit::Fit;
use crate::moments::PairMoments;
use crate::problem::Problem;
use crate::registration::Registration;
use crate::scaling::{
    ProblemScale, ScaledProblem, finite_fit_or_error, shape_weights, with_other_weights,
};

/// A registration method: estimates `target_from_source` from point pairs.
///
/// Object safe and `Send + Sync`, so methods are swapped as `Box<dyn Estimator>`
/// and shared across threads as `Arc<dyn Estimator>`. Anything that takes a method
/// takes `&dyn Estimator`.
///
/// # Two paths
/// - [`fit`](Self::fit) (required) validates the input ([`Problem::validate`]) and
///   fits, and nothing more: no pairwise consistency check, no residual vector.
///   Composite methods call it in their inner loops (RANSAC refits, GNC and IRLS
///   solves, local zones, Monte Carlo trials).
/// - [`estimate`](Self::estimate) (provided, by [`estimate_by_fit`]) runs the
///   pre-fit [`Diagnostics`] once, fits, and returns the rich [`Registration`]:
///   residuals of every pair in input order, the fit figures, every warning. Its
///   transform is the fit's, to the bit.
///
/// # Contract
/// - Bad input is a typed error: never a silent identity, never a panic.
/// - Residuals (and the inlier mask, when the method classifies) are in input order.
/// - For a given problem (including its seed) the result is the same bits every
///   time, on any number of threads.
/// - An iterative method that stops at its iteration cap returns its last
///   estimate from `fit` (with [`Termination::IterationCap`](crate::Termination));
///   `estimate` turns that into [`RegistrationError::NotConverged`] with the
///   registration inside.
/// - Every implementation passes `framereg_core::testkit::conformance`, which
///   also checks that `fit` and `estimate` agree to the bit.
///
/// # Example: a method of your own
/// ```
/// use framereg_core::{Estimator, Fit, Isometry3, PointPair, Problem, RegistrationError};
/// /// Registers by the centroid shift alone (a toy: no rotation).
/// #[derive(Debug)]
/// struct CentroidShift;
/// impl Estimator for CentroidShift {
///     fn name(&self) -> &str { "centroid-shift" }
///     fn min_pairs(&self) -> usize { 3 }
///     fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
///         problem.validate(self.min_pairs())?;
///         let n = problem.len() as f64;
///         let shift = problem.pairs().iter().map(|p| p.target - p.source).sum::<nalgebra::Vector3<f64>>() / n;
///         Ok(Fit::new(Isometry3::translation(shift.x, shift.y, shift.z), 1.0))
///     }
/// }
/// let pairs = [
///     PointPair::from_arrays([0.0, 0.0, 0.0], [5.0, 0.0, 0.0]),
///     PointPair::from_arrays([1.0, 0.0, 0.0], [6.0, 0.0, 0.0]),
///     PointPair::from_arrays([0.0, 1.0, 0.0], [5.0, 1.0, 0.0]),
/// ];
/// let registration = CentroidShift.estimate(&Problem::new(&pairs))?;
/// assert_eq!(registration.target_from_source.translation.vector.x, 5.0);
/// assert_eq!(registration.rms(), 0.0);
/// # Ok::<(), RegistrationError>(())
/// ```
pub trait Estimator: Send + Sync + std::fmt::Debug {
    /// Stable, kebab-case identifier for tables and the command line, e.g. `"kabsch"`.
    fn name(&self) -> &str;

    /// Fewest pairs this method accepts.
    fn min_pairs(&self) -> usize;

    /// Whether the method estimates a scale (otherwise `scale` is exactly 1).
    fn estimates_scale(&self) -> bool {
        false
    }

    /// Which pre-fit checks [`estimate`](Self::estimate) runs: strict for least
    /// squares (a blunder that makes a set look collinear is an error),
    /// [`PrefitPolicy::Robust`] for a method that rejects outliers by itself.
    fn prefit_policy(&self) -> PrefitPolicy {
        PrefitPolicy::Strict
    }

    /// Whether the result is independent of the length unit: multiplying every
    /// coordinate by `s` multiplies the translation and the residuals by `s` and
    /// changes nothing else (the method has no parameter in length units, such
    /// as a threshold). [`estimate`](Self::estimate) then computes in scaled
    /// coordinates ([`crate::scaling`]) when the spread is far from 1;
    /// otherwise only the weights are scaled. `false` unless a method says so.
    fn unit_free(&self) -> bool {
        false
    }

    /// Validates the problem and fits: the cheap path (see the trait docs).
    ///
    /// # Errors
    /// See [`RegistrationError`].
    fn fit(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError>;

    /// [`fit`](Self::fit) as [`estimate`](Self::estimate) calls it: the same
    /// fit to the bit, with [`Fit::moments`] when the method can take every
    /// moment the pre-fit diagnostics read in its own pass over the pairs (so
    /// that `estimate` reads the pairs once). By default `fit` itself; a method
    /// whose cheap `fit` takes fewer moments than the diagnostics read (Kabsch
    /// takes only the cross moments) overrides it.
    ///
    /// # Errors
    /// Those of [`fit`](Self::fit).
    fn fit_for_estimate(&self, problem: &Problem<'_>) -> Result<Fit, RegistrationError> {
        self.fit(problem)
    }

    /// Estimates the registration with every diagnostic (see the trait docs).
    ///
    /// # Errors
    /// See [`RegistrationError`].
    fn estimate(&self, problem: &Problem<'_>) -> Result<Registration, RegistrationError> {
        estimate_by_fit(self, problem)
    }
}

/// The rich estimate from a method's [`fit`](Estimator::fit): the one sequence
/// every method shares.
///
/// 0. A problem whose spread or weights lie far from 1 is scaled by powers of
///    two first ([`crate::scaling`]), and the registration scaled back; one
///    whose spread lies outside [`SUPPORTED_SPREAD`](crate::scaling::SUPPORTED_SPREAD)
///    is [`RegistrationError::OutOfRange`].
/// 1. Fit ([`Estimator::fit_for_estimate`]). On a fit error the input checks and the pre-fit diagnostics speak first
///    (a degenerate set is reported as such, not as whatever the fit made of it).
/// 2. The pre-fit [`Diagnostics`] of the method's [`PrefitPolicy`], on the fit's
///    moments when it took them (one pass over the pairs, not two).
/// 3. [`Registration::from_fit`]: residuals, fit figures, the method's report and
///    warnings.
/// 4. A fit that stopped at its iteration cap becomes
///    [`RegistrationError::NotConverged`] carrying that registration.
///
/// # Errors
/// Those of the method's `fit`, [`Problem::validate`] and the pre-fit diagnostics.
pub fn estimate_by_fit<E: Estimator + ?Sized>(
    estimator: &E,
    problem: &Problem<'_>,
) -> Result<Registration, RegistrationError> {
    // Scaled coordinates (crate::scaling): the whole estimate, diagnostics
    // included, runs on the problem scaled by powers of two when its spread or
    // weights are far from 1, and comes back in the caller's unit; a problem in
    // the comfortable range runs as given.
    let scale = ProblemScale::of(problem, estimator.unit_free());
    if scale.comfortable {
        return estimate_as_given(estimator, problem);
    }
    problem.validate(estimator.min_pairs())?;
    scale.check_range()?;
    if scale.is_identity() {
        return estimate_as_given(estimator, problem);
    }
    let scaled = ScaledProblem::new(problem, scale);
    estimate_as_given(estimator, &scaled.problem(problem))
        .map(|registration| scale.restore_registration(registration))
        .map_err(|error| scale.restore_error(error))
}

/// [`estimate_by_fit`] on the problem as given, unscaled.
fn estimate_as_given<E: Estimator + ?Sized>(
    estimator: &E,
    problem: &Problem<'_>,
) -> Result<Registration, RegistrationError> {
    let scale_model = if estimator.estimates_scale() {
        ScaleModel::Similarity
    } else {
        ScaleModel::Rigid
    };
    let policy = estimator.prefit_policy();
    // The shape checks judge weights of wildly different sizes floored
    // (crate::scaling::shape_weights): one weight of 1e300 among ones does not
    // make the others' points look coincident.
    let floored = problem.weights().and_then(shape_weights);
    let floored_problem = floored
        .as_deref()
        .map(|weights| with_other_weights(problem, weights));
    let judged = floored_problem.as_ref().unwrap_or(problem);
    let fit = match estimator
        .fit_for_estimate(problem)
        .and_then(|fit| finite_fit_or_error(fit, judged, scale_model))
    {
        Ok(fit) => fit,
        Err(error) => {
            problem.validate(estimator.min_pairs())?;
            let moments = PairMoments::accumulate(judged.pairs(), judged.weights());
            Diagnostics::prefit_as(judged, &moments, scale_model, policy)?;
            return Err(error);
        }
    };
    let moments = match fit.moments {
        Some(moments) if floored.is_none() => moments,
        _ => PairMoments::accumulate(judged.pairs(), judged.weights()),
    };
    let diagnostics = Diagnostics::prefit_as(judged, &moments, scale_model, policy)?;
    let registration = Registration::from_fit(estimator.name(), fit, problem, diagnostics);
    match registration.report.iteration() {
        Some(report) if !report.termination.converged() => Err(RegistrationError::NotConverged {
            iterations: report.iterations,
            best: Box::new(registration),
        }),
        _ => Ok(registration),
    }
}
