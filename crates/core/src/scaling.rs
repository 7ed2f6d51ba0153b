//! Scaled coordinates: the estimators compute on data brought into a
//! comfortable range by powers of two, and scale their results back.
//!
//! The closed-form fits square coordinate differences (the scatter and the
//! cross-covariance) and multiply them by weights; the 3-point frame takes
//! fourth powers (`‖v1 × v2‖²`). Spreads beyond about 1e±75, or weights beyond
//! about 1e±150, would underflow into subnormal numbers (losing digits) or
//! overflow. So before the arithmetic the data is normalised by its extent and
//! its weight scale:
//!
//! - every coordinate is multiplied by one power of two `L` that brings the
//!   larger spread of the two frames near 1 (only for methods whose result does
//!   not depend on the length unit, [`Estimator::unit_free`](crate::Estimator::unit_free):
//!   a threshold in millimetres would no longer be one);
//! - every weight by one power of two `W` that brings the largest near 1 (every
//!   method: a uniform change of the weights changes no optimum).
//!
//! Multiplying by a power of two is exact, and so is the way back: the
//! translation, residuals and figures in the caller's unit are divided by `L`,
//! the weighted figures by `W`. Data already in the comfortable range
//! ([`COMFORTABLE`]) is not touched at all: the arithmetic and its bits are
//! exactly those of an unscaled computation.
//!
//! The spreads framereg accepts are [`SUPPORTED_SPREAD`] (about 1e-154 to 1e154 in
//! the caller's unit); outside it the answer is
//! [`RegistrationError::OutOfRange`], naming the frame and its extent.

use crate::diagnostics::{Diagnostics, ScaleModel, Warning};
use crate::error::{Frame, RegistrationError};
use crate::fit::{Fit, MethodReport};
use crate::geometry::PointSetGeometry;
use crate::math::Vector3;
use crate::moments::PairMoments;
use crate::pair::PointPair;
use crate::problem::Problem;
use crate::reflection::ReflectionReport;
use crate::registration::Registration;

/// The spreads (largest coordinate difference in a frame) framereg computes
/// with: `1e-154..=1e154` in the caller's unit, where their squares are normal numbers.
pub const SUPPORTED_SPREAD: std::ops::RangeInclusive<f64> = 1e-154..=1e154;

/// The extents and weights left as they are: `2⁻⁶⁰..=2⁶⁰` (about 1e±18).
/// Their squares, fourth powers and products with each other stay normal numbers.
pub const COMFORTABLE: std::ops::RangeInclusive<f64> = 8.673617379884035e-19..=1.152921504606847e18;

/// The power of two that brings the largest component of `edges` into
/// [`COMFORTABLE`]; exactly 1 when it already is there, or when every
/// component is 0 or one is not finite (the callers test those cases).
///
/// ```
/// use framereg_core::Vector3;
/// use framereg_core::scaling::comfortable_scale;
/// assert_eq!(comfortable_scale(&[Vector3::new(150.0, -3.0, 0.0)]), 1.0);
/// let tiny = Vector3::new(3e-120, 1e-121, 0.0);
/// let scale = comfortable_scale(&[tiny]);
/// assert!((1.0..2.0).contains(&(tiny.x * scale)));
/// ```
pub fn comfortable_scale(edges: &[Vector3]) -> f64 {
    let largest = edges
        .iter()
        .flat_map(|edge| edge.iter())
        .fold(0.0_f64, |largest, c| largest.max(c.abs()));
    if !largest.is_finite() || largest == 0.0 || COMFORTABLE.contains(&largest) {
        return 1.0;
    }
    power_of_two_reciprocal(largest)
}

/// `2⁻ᵉ` for the binary exponent `e` of a positive finite `x`, so that
/// `x · 2⁻ᵉ ∈ [1, 2)`, clamped to a normal power of two (for a subnormal `x`
/// the product lands in `[2⁻⁵¹, 2)`).
///
/// ```
/// use framereg_core::scaling::power_of_two_reciprocal;
/// assert_eq!(power_of_two_reciprocal(1e300) * 1e300, 1e300 / 2f64.powi(996));
/// assert_eq!(power_of_two_reciprocal(3.0), 0.5);
/// ```
pub fn power_of_two_reciprocal(x: f64) -> f64 {
    let exponent = x.log2().floor() as i32;
    2f64.powi((-exponent).clamp(-1022, 1023))
}

/// The two powers of two a problem is scaled by (`scaled = original · length`,
/// `scaled weight = weight · weight`), with the extents they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProblemScale {
    /// The factor on every coordinate (1: unscaled).
    pub length: f64,
    /// The factor on every weight (1: unscaled).
    pub weight: f64,
    /// The largest coordinate difference from the reference pair over the
    /// pairs that count, in each frame (source, target), in the caller's unit.
    pub extents: [f64; 2],
    /// Whether the extents and weights already lie in [`COMFORTABLE`] (or are
    /// zero, or the data is not finite, for the checks to report).
    pub comfortable: bool,
}

/// The larger of `a` and `b`, as one `maxsd` (`f64::max` also orders NaN,
/// at about four instructions): `a` when `b` is NaN, which
/// [`CoordinateSurvey::of`] reports through its finiteness flag instead.
#[inline(always)]
fn larger(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// What [`ProblemScale::of`] reads off the pairs in its one pass.
struct CoordinateSurvey {
    /// The largest `|c − reference|` over the pairs of positive weight, by frame.
    extents: [f64; 2],
    /// The largest `|c|` over every pair.
    largest_coordinate: f64,
    /// The largest weight (1 unweighted).
    largest_weight: f64,
    /// Whether every coordinate and weight is finite (a weight missing for a
    /// pair counts as not finite).
    finite: bool,
}

impl CoordinateSurvey {
    /// The survey of `pairs` (with `weights` when `WEIGHTED`). Branch-free, with
    /// one running maximum per coordinate: the maxima are exact whatever the
    /// order, so they are those of the pair-by-pair scan it replaces (which
    /// took about 190 instructions a pair at 32 pairs, three times the fit's
    /// whole moment pass; BENCHMARKS.md).
    #[inline(always)]
    fn of<const WEIGHTED: bool>(
        pairs: &[PointPair],
        weights: &[f64],
        reference: &PointPair,
    ) -> Self {
        let origin = [
            reference.source.x,
            reference.source.y,
            reference.source.z,
            reference.target.x,
            reference.target.y,
            reference.target.z,
        ];
        let mut extent = [0.0_f64; 6];
        let mut largest = [0.0_f64; 6];
        let mut nan_if_not_finite = [0.0_f64; 6];
        let mut largest_weight = if WEIGHTED { 0.0_f64 } else { 1.0 };
        let mut finite = !WEIGHTED || weights.len() >= pairs.len();
        for (index, pair) in pairs.iter().enumerate() {
            let weight = if WEIGHTED {
                weights.get(index).copied().unwrap_or(0.0)
            } else {
                1.0
            };
            finite &= weight.is_finite();
            largest_weight = larger(largest_weight, weight);
            let counts = weight > 0.0;
            let coordinates = [
                pair.source.x,
                pair.source.y,
                pair.source.z,
                pair.target.x,
                pair.target.y,
                pair.target.z,
            ];
            for k in 0..6 {
                let c = coordinates[k];
                // 0 for a finite coordinate, NaN otherwise (one product and
                // one sum, where `is_finite` costs a comparison and a branch).
                nan_if_not_finite[k] += c * 0.0;
                largest[k] = larger(largest[k], c.abs());
                let distance = (c - origin[k]).abs();
                extent[k] = larger(extent[k], if counts { distance } else { 0.0 });
            }
        }
        finite &= nan_if_not_finite.iter().all(|x| *x == 0.0);
        let frame = |e: &[f64; 6], f: usize| e[3 * f].max(e[3 * f + 1]).max(e[3 * f + 2]);
        Self {
            extents: [frame(&extent, 0), frame(&extent, 1)],
            largest_coordinate: frame(&largest, 0).max(frame(&largest, 1)),
            largest_weight,
            finite,
        }
    }
}

impl ProblemScale {
    /// No scaling.
    pub const IDENTITY: Self = Self {
        length: 1.0,
        weight: 1.0,
        extents: [0.0, 0.0],
        comfortable: true,
    };

    /// The scale of `problem`: its extents and largest weight, and the powers
    /// of two that bring them near 1 when they lie outside [`COMFORTABLE`].
    /// With `lengths` false only the weights are scaled (a method with a
    /// parameter in length units). One pass over the pairs; data that is not
    /// finite is left to [`Problem::validate`] (identity).
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem};
    /// use framereg_core::scaling::ProblemScale;
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([1e-130, 0.0, 0.0], [1.0, 1e-130, 0.0]),
    /// ];
    /// let scale = ProblemScale::of(&Problem::new(&pairs), true);
    /// assert!(!scale.comfortable && scale.length > 1e129);
    /// assert_eq!(scale.weight, 1.0);
    /// ```
    pub fn of(problem: &Problem<'_>, lengths: bool) -> Self {
        let pairs = problem.pairs();
        let weights = problem.weights();
        let reference = PairMoments::default_reference_pair(pairs, weights);
        let survey = match weights {
            None => CoordinateSurvey::of::<false>(pairs, &[], reference),
            Some(weights) => CoordinateSurvey::of::<true>(pairs, weights, reference),
        };
        let CoordinateSurvey {
            extents,
            largest_coordinate,
            largest_weight,
            finite,
        } = survey;
        let in_range = |x: f64| x == 0.0 || COMFORTABLE.contains(&x);
        if !finite || pairs.is_empty() {
            return Self::IDENTITY;
        }
        let comfortable = extents.iter().all(|&e| in_range(e))
            && (weights.is_none()
                || largest_weight == 0.0
                || COMFORTABLE.contains(&largest_weight));
        if comfortable {
            return Self {
                extents,
                ..Self::IDENTITY
            };
        }
        let spread = extents[0].max(extents[1]);
        let mut length = 1.0;
        if lengths && spread > 0.0 && !COMFORTABLE.contains(&spread) {
            length = power_of_two_reciprocal(spread);
            // Points the fit ignores (weight 0) must not overflow when scaled up:
            // the largest coordinate stays below 2^991.
            if length > 1.0 && largest_coordinate * length > 2f64.powi(990) {
                let ceiling = power_of_two_reciprocal(largest_coordinate) * 2f64.powi(990);
                length = ceiling.clamp(1.0, length);
            }
        }
        let weight = if weights.is_some()
            && largest_weight > 0.0
            && !COMFORTABLE.contains(&largest_weight)
        {
            power_of_two_reciprocal(largest_weight)
        } else {
            1.0
        };
        Self {
            length,
            weight,
            extents,
            comfortable,
        }
    }

    /// Whether the problem is computed as given (both factors exactly 1).
    pub fn is_identity(&self) -> bool {
        self.length == 1.0 && self.weight == 1.0
    }

    /// [`RegistrationError::OutOfRange`] for the first frame (source first)
    /// whose points spread outside [`SUPPORTED_SPREAD`] (a spread of 0 is left
    /// to the degeneracy checks).
    ///
    /// # Errors
    /// As said.
    pub fn check_range(&self) -> Result<(), RegistrationError> {
        for (frame, extent) in [Frame::Source, Frame::Target].into_iter().zip(self.extents) {
            if extent > 0.0 && !SUPPORTED_SPREAD.contains(&extent) {
                return Err(RegistrationError::OutOfRange { frame, extent });
            }
        }
        Ok(())
    }

    fn scale_length(&self, x: f64) -> f64 {
        x / self.length
    }

    /// Figures that scale with length times the square root of the weight (the
    /// singular values of the weighted, centred points).
    fn scale_root_weighted(&self, x: f64) -> f64 {
        x / self.length / self.weight.sqrt()
    }

    /// Figures that scale with length squared times the weight (the singular
    /// values of the cross-covariance).
    fn scale_weighted_square(&self, x: f64) -> f64 {
        x / self.length / self.length / self.weight
    }

    /// A fit of the scaled problem, in the caller's unit and weights. Its
    /// moments (of the scaled problem) are dropped.
    pub fn restore_fit(&self, mut fit: Fit) -> Fit {
        fit.target_from_source.translation.vector /= self.length;
        if let Some(values) = fit.singular_values.as_mut() {
            values
                .iter_mut()
                .for_each(|v| *v = self.scale_weighted_square(*v));
        }
        if let Some(report) = fit.reflection.as_mut() {
            self.restore_reflection(report);
        }
        if let Some(weights) = fit.weights.as_mut() {
            weights.iter_mut().for_each(|w| *w /= self.weight);
        }
        self.restore_report(&mut fit.report);
        fit.warnings
            .iter_mut()
            .for_each(|w| self.restore_warning(w));
        fit.moments = None;
        fit
    }

    /// A registration of the scaled problem, in the caller's unit and weights.
    pub fn restore_registration(&self, mut registration: Registration) -> Registration {
        registration.target_from_source.translation.vector /= self.length;
        registration
            .residuals
            .iter_mut()
            .for_each(|r| *r = self.scale_length(*r));
        if let Some(weights) = registration.weights.as_mut() {
            weights.iter_mut().for_each(|w| *w /= self.weight);
        }
        self.restore_diagnostics(&mut registration.diagnostics);
        self.restore_report(&mut registration.report);
        registration
    }

    /// An error of the scaled problem, with the registration it may carry in
    /// the caller's unit.
    pub fn restore_error(&self, error: RegistrationError) -> RegistrationError {
        match error {
            RegistrationError::NotConverged { iterations, best } => {
                RegistrationError::NotConverged {
                    iterations,
                    best: Box::new(self.restore_registration(*best)),
                }
            }
            RegistrationError::OutOfRange { frame, extent } => RegistrationError::OutOfRange {
                frame,
                extent: self.scale_length(extent),
            },
            other => other,
        }
    }

    fn restore_diagnostics(&self, diagnostics: &mut Diagnostics) {
        self.restore_geometry(&mut diagnostics.source);
        self.restore_geometry(&mut diagnostics.target);
        if let Some(worst) = diagnostics.consistency.worst.as_mut() {
            self.restore_disagreement(worst);
        }
        if let Some(report) = diagnostics.reflection.as_mut() {
            self.restore_reflection(report);
        }
        diagnostics.rms = self.scale_length(diagnostics.rms);
        diagnostics.max_residual = self.scale_length(diagnostics.max_residual);
        diagnostics
            .warnings
            .iter_mut()
            .for_each(|w| self.restore_warning(w));
    }

    fn restore_geometry(&self, geometry: &mut PointSetGeometry) {
        geometry.centroid.coords /= self.length;
        geometry
            .singular_values
            .iter_mut()
            .for_each(|v| *v = self.scale_root_weighted(*v));
        geometry.rms_spread = self.scale_length(geometry.rms_spread);
    }

    fn restore_disagreement(&self, worst: &mut crate::consistency::DistanceDisagreement) {
        worst.source_distance = self.scale_length(worst.source_distance);
        worst.target_distance = self.scale_length(worst.target_distance);
        worst.difference = self.scale_length(worst.difference);
        worst.culprit_median_difference = self.scale_length(worst.culprit_median_difference);
    }

    fn restore_reflection(&self, report: &mut ReflectionReport) {
        report
            .singular_values
            .iter_mut()
            .for_each(|v| *v = self.scale_weighted_square(*v));
    }

    fn restore_warning(&self, warning: &mut Warning) {
        match warning {
            Warning::RigidInconsistency(worst) => self.restore_disagreement(worst),
            Warning::Reflection(report) => self.restore_reflection(report),
            _ => {}
        }
    }

    fn restore_report(&self, report: &mut MethodReport) {
        if let MethodReport::ThreePoint(triangle) = report {
            triangle
                .side_lengths
                .iter_mut()
                .for_each(|s| *s = self.scale_length(*s));
            triangle.p3_distance_from_line = self.scale_length(triangle.p3_distance_from_line);
        }
    }
}

/// A copy of a problem's pairs and weights, scaled by a [`ProblemScale`].
#[derive(Debug, Clone)]
pub struct ScaledProblem {
    pairs: Vec<PointPair>,
    weights: Option<Vec<f64>>,
    scale: ProblemScale,
}

impl ScaledProblem {
    /// The pairs and weights of `problem`, multiplied by `scale`'s factors. A
    /// positive weight that the factor would flush to zero stays the smallest
    /// positive number (it still counts, with no influence).
    ///
    /// ```
    /// use framereg_core::{PointPair, Problem};
    /// use framereg_core::scaling::{ProblemScale, ScaledProblem};
    /// let pairs = [PointPair::from_arrays([1e-140, 0.0, 0.0], [0.0, 2e-140, 0.0]); 3];
    /// let problem = Problem::new(&pairs);
    /// let scale = ProblemScale { length: 2f64.powi(460), ..ProblemScale::IDENTITY };
    /// let scaled = ScaledProblem::new(&problem, scale);
    /// assert_eq!(scaled.problem(&problem).pairs()[0].source.x, 1e-140 * 2f64.powi(460));
    /// ```
    pub fn new(problem: &Problem<'_>, scale: ProblemScale) -> Self {
        let pairs = problem
            .pairs()
            .iter()
            .map(|pair| PointPair::new(pair.source * scale.length, pair.target * scale.length))
            .collect();
        let weights = problem.weights().map(|weights| {
            weights
                .iter()
                .map(|&w| {
                    let scaled = w * scale.weight;
                    if w > 0.0 && scaled == 0.0 {
                        f64::from_bits(1)
                    } else {
                        scaled
                    }
                })
                .collect()
        });
        Self {
            pairs,
            weights,
            scale,
        }
    }

    /// The scaled problem, with `original`'s seed and its initial guess scaled.
    pub fn problem(&self, original: &Problem<'_>) -> Problem<'_> {
        let mut problem = Problem::new(&self.pairs).with_seed(original.seed());
        if let Some(weights) = self.weights.as_deref() {
            problem = problem.with_weights(weights);
        }
        if let Some(mut guess) = original.initial_guess() {
            guess.translation.vector *= self.scale.length;
            problem = problem.with_initial_guess(guess);
        }
        problem
    }
}

/// A method's [`fit`](crate::Estimator::fit) in scaled coordinates: `fit` runs
/// on `problem` itself when it is comfortable, on its [`ScaledProblem`]
/// otherwise (after [`Problem::validate`] with `min_pairs` and the range
/// check), and the result comes back in the caller's unit. A fit that is not
/// finite becomes the error that explains it ([`finite_fit_or_error`]).
///
/// # Errors
/// Those of `fit`, [`Problem::validate`], [`ProblemScale::check_range`] and
/// [`finite_fit_or_error`].
///
/// ```
/// use framereg_core::{Fit, Isometry3, PointPair, Problem};
/// use framereg_core::scaling::fit_in_scaled_coordinates;
/// let pairs = [[1e-140, 3e-140], [0.0, 2e-140], [5e-140, 7e-140]]
///     .map(|[s, t]| PointPair::from_arrays([s, 0.0, 0.0], [t, 0.0, 0.0]));
/// let shift = |problem: &Problem<'_>| {
///     let p = problem.pairs()[0];
///     // Here the pairs arrive multiplied by a power of two near 1e140.
///     assert!(p.source.x > 0.1);
///     Ok(Fit::new(Isometry3::translation(p.target.x - p.source.x, 0.0, 0.0), 1.0))
/// };
/// let fit = fit_in_scaled_coordinates(&Problem::new(&pairs), 3, true, shift)?;
/// assert_eq!(fit.target_from_source.translation.vector.x, 3e-140 - 1e-140);
/// # Ok::<(), framereg_core::RegistrationError>(())
/// ```
pub fn fit_in_scaled_coordinates(
    problem: &Problem<'_>,
    min_pairs: usize,
    lengths: bool,
    fit: impl FnOnce(&Problem<'_>) -> Result<Fit, RegistrationError>,
) -> Result<Fit, RegistrationError> {
    let scale = ProblemScale::of(problem, lengths);
    if scale.comfortable {
        return fit(problem).and_then(|fit| finite_fit_or_error(fit, problem, ScaleModel::Rigid));
    }
    problem.validate(min_pairs)?;
    scale.check_range()?;
    if scale.is_identity() {
        return fit(problem).and_then(|fit| finite_fit_or_error(fit, problem, ScaleModel::Rigid));
    }
    let scaled = ScaledProblem::new(problem, scale);
    let scaled_problem = scaled.problem(problem);
    fit(&scaled_problem)
        .and_then(|fit| finite_fit_or_error(fit, &scaled_problem, ScaleModel::Rigid))
        .map(|fit| scale.restore_fit(fit))
        .map_err(|error| scale.restore_error(error))
}

/// The weights the pre-fit shape checks judge a problem with, when its
/// positive weights span more than `1 / REFERENCE_WEIGHT_FRACTION` (2²⁰): each
/// positive weight floored at that fraction of the largest. `None` (the
/// weights as given) otherwise, which is every ordinary case.
///
/// A weight says how far to trust a pair, not where its point lies: one
/// weight of 1e300 among ones puts the weighted centroid on its pair and makes
/// the weighted RMS spread 1e-150 of the points' true spread, so that the other
/// points would look coincident, and every distance check would be measured
/// against that vanishing spread. The fit itself uses the weights as given.
///
/// ```
/// use framereg_core::scaling::shape_weights;
/// assert_eq!(shape_weights(&[1.0, 2.0, 0.0]), None);
/// let floored = shape_weights(&[1.0, 1e300, 0.0]).unwrap();
/// assert_eq!(floored[1], 1e300);
/// assert!(floored[0] > 1e293 && floored[2] == 0.0);
/// ```
pub fn shape_weights(weights: &[f64]) -> Option<Vec<f64>> {
    use crate::moments::REFERENCE_WEIGHT_FRACTION;
    let largest = weights.iter().fold(0.0_f64, |a, &w| a.max(w));
    let smallest = weights
        .iter()
        .filter(|&&w| w > 0.0)
        .fold(f64::INFINITY, |a, &w| a.min(w));
    let floor = largest * REFERENCE_WEIGHT_FRACTION;
    if !(largest.is_finite() && smallest < floor) {
        return None;
    }
    Some(
        weights
            .iter()
            .map(|&w| if w > 0.0 { w.max(floor) } else { w })
            .collect(),
    )
}

/// `problem` with other weights (its pairs, seed and initial guess).
pub fn with_other_weights<'a>(problem: &Problem<'a>, weights: &'a [f64]) -> Problem<'a> {
    let mut other = Problem::new(problem.pairs())
        .with_weights(weights)
        .with_seed(problem.seed());
    if let Some(guess) = problem.initial_guess() {
        other = other.with_initial_guess(guess);
    }
    other
}

/// A fit that is finite as it is, or the typed error that explains why it is
/// not: the pre-fit checks of `scale_model` first (coincident or collinear
/// points, spreads out of range), else [`RegistrationError::NonFinite`] naming
/// the largest coordinate (finite values whose products overflowed). A method's
/// cheap [`fit`](crate::Estimator::fit) runs no pre-fit check; this turns a NaN
/// it would return on such input into the error its `estimate` gives.
///
/// # Errors
/// As said, only when `fit` is not finite.
///
/// ```
/// use framereg_core::{Fit, Isometry3, PointPair, Problem, RegistrationError, ScaleModel};
/// use framereg_core::scaling::finite_fit_or_error;
/// let same = [PointPair::from_arrays([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]); 4];
/// let mut nan = Fit::new(Isometry3::identity(), 1.0);
/// nan.target_from_source.translation.vector.x = f64::NAN;
/// let error = finite_fit_or_error(nan, &Problem::new(&same), ScaleModel::Rigid).unwrap_err();
/// assert!(matches!(error, RegistrationError::Degenerate { .. }));
/// ```
pub fn finite_fit_or_error(
    fit: Fit,
    problem: &Problem<'_>,
    scale_model: ScaleModel,
) -> Result<Fit, RegistrationError> {
    if fit.is_finite() {
        return Ok(fit);
    }
    let moments = PairMoments::accumulate(problem.pairs(), problem.weights());
    Diagnostics::prefit(problem, &moments, scale_model)?;
    Err(largest_coordinate_error(problem))
}

/// [`RegistrationError::NonFinite`] naming the pair and frame of the largest
/// coordinate (the one whose products overflow first).
fn largest_coordinate_error(problem: &Problem<'_>) -> RegistrationError {
    use crate::error::Field;
    let magnitude = |p: &crate::math::Point3| p.coords.amax();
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
