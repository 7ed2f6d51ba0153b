//! [`Registration`]: the result every estimator returns.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::diagnostics::Diagnostics;
use crate::fit::{Fit, IterationReport, MethodReport, Termination};
use crate::mapping::Mapping;
use crate::math::{Isometry3, Matrix4, Point3, Similarity3, Translation3};
use crate::metrics::residuals;
use crate::pair::PointPair;
use crate::problem::Problem;
use crate::triangle::TriangleGeometry;

/// An estimated registration: the transform, how well it fits each pair, and what
/// the estimator found out on the way.
///
/// The map is `target = scale · R · source + t` with `target_from_source = (R, t)`;
/// `scale` is exactly 1 for rigid methods.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Registration {
    /// The estimator's registry name (e.g. `"kabsch"`).
    pub method: String,
    /// The rigid part of the map (`H(N←R)` in the paper's notation).
    pub target_from_source: Isometry3,
    /// The uniform scale (1 for rigid methods).
    pub scale: f64,
    /// `|scale · R pᵢ + t − qᵢ|` for every pair, in input order.
    pub residuals: Vec<f64>,
    /// Which pairs the method trusted, in input order: set by robust methods, and
    /// by every method given zero weights (the pairs of positive weight; see
    /// [`leaving_out_zero_weights`](Self::leaving_out_zero_weights)).
    pub inliers: Option<Vec<bool>>,
    /// The final per-pair weights a robust method settled on, in input order.
    pub weights: Option<Vec<f64>>,
    /// Input checks and fit figures.
    pub diagnostics: Diagnostics,
    /// What the method found out on the way (the 3-point triangle, the iterations
    /// of a robust method).
    #[serde(default = "closed_form")]
    pub report: MethodReport,
}

fn closed_form() -> MethodReport {
    MethodReport::ClosedForm
}

/// The sum of squares, the largest value (0 when none) and the count of
/// `residuals`, in one pass and in order (the same bits as summing a collected
/// copy).
fn fit_figures(residuals: impl Iterator<Item = f64>) -> (f64, f64, usize) {
    residuals.fold((0.0, 0.0, 0), |(sum, largest, count), r| {
        (sum + r * r, f64::max(largest, r), count + 1)
    })
}

/// What [`Registration::extra`] lends when a method has no figures of its own.
static NO_EXTRA: BTreeMap<String, f64> = BTreeMap::new();

impl Registration {
    /// A registration from its transform: computes the residuals over `pairs` and
    /// fills in the diagnostics' RMS and maximum residual.
    ///
    /// ```
    /// use framereg_core::{
    ///     Diagnostics, Isometry3, PairMoments, PointPair, Problem, Registration, ScaleModel,
    /// };
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 1.0, 0.0], [1.0, 1.0, 0.0]),
    /// ];
    /// let problem = Problem::new(&pairs);
    /// let moments = PairMoments::accumulate(&pairs, None);
    /// let diagnostics = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid)?;
    /// let shift = Isometry3::translation(1.0, 0.0, 0.0);
    /// let registration = Registration::new("hand-made", shift, 1.0, &pairs, diagnostics);
    /// assert_eq!(registration.rms(), 0.0);
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn new(
        method: impl Into<String>,
        target_from_source: Isometry3,
        scale: f64,
        pairs: &[PointPair],
        diagnostics: Diagnostics,
    ) -> Self {
        let residuals = residuals(&target_from_source, scale, pairs);
        let mut registration = Self {
            method: method.into(),
            target_from_source,
            scale,
            residuals,
            inliers: None,
            weights: None,
            diagnostics,
            report: MethodReport::ClosedForm,
        };
        registration.refresh_fit_figures();
        registration
    }

    /// The rich registration of a method's [`Fit`] on `problem`, after the pre-fit
    /// `diagnostics`: the method's own warnings and wanted reflection join the
    /// diagnostics, the residuals of every pair are taken, the inlier mask (narrowed
    /// to the pairs of positive weight) and the final weights are kept, and the
    /// method's report is carried over. The transform is the fit's, to the bit.
    ///
    /// ```
    /// use framereg_core::{Diagnostics, Fit, Isometry3, PairMoments, PointPair, Problem,
    ///     Registration, ScaleModel};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 1.0, 0.0], [1.0, 1.0, 0.0]),
    /// ];
    /// let problem = Problem::new(&pairs);
    /// let moments = PairMoments::accumulate(&pairs, None);
    /// let diagnostics = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid)?;
    /// let fit = Fit::new(Isometry3::translation(1.0, 0.0, 0.0), 1.0);
    /// let registration = Registration::from_fit("hand-made", fit, &problem, diagnostics);
    /// assert_eq!((registration.rms(), registration.residuals.len()), (0.0, 3));
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn from_fit(
        method: impl Into<String>,
        fit: Fit,
        problem: &Problem<'_>,
        diagnostics: Diagnostics,
    ) -> Self {
        let diagnostics = diagnostics
            .with_fit_warnings(fit.warnings)
            .with_reflection(fit.reflection);
        let mut registration = Self::new(
            method,
            fit.target_from_source,
            fit.scale,
            problem.pairs(),
            diagnostics,
        );
        registration.report = fit.report;
        if let Some(mask) = fit.inliers {
            registration = registration.with_inliers(mask);
        }
        registration = registration.leaving_out_zero_weights(problem.weights());
        if let Some(weights) = fit.weights {
            registration = registration.with_weights(weights);
        }
        registration
    }

    /// The triangle the paper's 3-point method built its frame on.
    pub fn triangle(&self) -> Option<&TriangleGeometry> {
        self.report.triangle()
    }

    /// The iteration report of an iterative or consensus method.
    pub fn iteration(&self) -> Option<&IterationReport> {
        self.report.iteration()
    }

    /// Iterations of an iterative method (hypotheses of a consensus method).
    pub fn iterations(&self) -> Option<usize> {
        self.iteration().map(|report| report.iterations)
    }

    /// Why an iterative method stopped.
    pub fn termination(&self) -> Option<Termination> {
        self.iteration().map(|report| report.termination)
    }

    /// Method-specific figures by name (empty for a method without any).
    pub fn extra(&self) -> &BTreeMap<String, f64> {
        self.iteration().map_or(&NO_EXTRA, |report| &report.extra)
    }

    /// The same registration with an inlier mask (input order); the RMS and maximum
    /// residual are then taken over the inliers only.
    #[must_use]
    pub fn with_inliers(mut self, inliers: Vec<bool>) -> Self {
        self.inliers = Some(inliers);
        self.refresh_fit_figures();
        self
    }

    /// The same registration with the pairs of zero weight left out of the RMS and
    /// maximum residual: a row switched off with weight 0 (a typo, a check point)
    /// keeps its residual in [`residuals`](Self::residuals), but the fit figures
    /// describe the pairs that were fitted. When `weights` holds a weight that is
    /// not positive, the inlier mask becomes (or is narrowed to) the pairs of
    /// positive weight; otherwise nothing changes.
    ///
    /// ```
    /// use framereg_core::{
    ///     Diagnostics, Isometry3, PairMoments, PointPair, Problem, Registration, ScaleModel,
    /// };
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 1.0, 0.0], [0.0, 1.0, 0.0]),
    ///     PointPair::from_arrays([1e9, 0.0, 0.0], [5.0, 0.0, 0.0]), // switched off
    /// ];
    /// let weights = [1.0, 1.0, 1.0, 0.0];
    /// let problem = Problem::new(&pairs).with_weights(&weights);
    /// let moments = PairMoments::accumulate(&pairs, Some(&weights));
    /// let diagnostics = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid)?;
    /// let registration = Registration::new("identity", Isometry3::identity(), 1.0, &pairs, diagnostics)
    ///     .leaving_out_zero_weights(Some(&weights));
    /// assert_eq!((registration.rms(), registration.max_residual()), (0.0, 0.0));
    /// assert_eq!(registration.residuals[3], 1e9 - 5.0);
    /// assert_eq!(registration.inliers, Some(vec![true, true, true, false]));
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    #[must_use]
    pub fn leaving_out_zero_weights(mut self, weights: Option<&[f64]>) -> Self {
        let Some(weights) = weights else {
            return self;
        };
        if weights.iter().all(|&w| w > 0.0) {
            return self;
        }
        let n = self.residuals.len();
        let positive = (0..n).map(|i| weights.get(i).is_some_and(|&w| w > 0.0));
        let mask = match self.inliers.take() {
            Some(mask) => mask.iter().zip(positive).map(|(&a, b)| a && b).collect(),
            None => positive.collect(),
        };
        self.with_inliers(mask)
    }

    /// The same registration with the per-pair weights a robust method settled on.
    #[must_use]
    pub fn with_weights(mut self, weights: Vec<f64>) -> Self {
        self.weights = Some(weights);
        self
    }

    fn refresh_fit_figures(&mut self) {
        let (sum_of_squares, largest, count) = match &self.inliers {
            Some(mask) => fit_figures(
                self.residuals
                    .iter()
                    .zip(mask)
                    .filter(|(_, inlier)| **inlier)
                    .map(|(r, _)| *r),
            ),
            None => fit_figures(self.residuals.iter().copied()),
        };
        let n = count.max(1) as f64;
        self.diagnostics.rms = (sum_of_squares / n).sqrt();
        self.diagnostics.max_residual = largest;
    }

    /// RMS residual, unweighted, over the inliers when a mask is set (so never over
    /// pairs of zero weight), over every pair otherwise.
    pub fn rms(&self) -> f64 {
        self.diagnostics.rms
    }

    /// Largest residual, over the inliers when a mask is set (so never over pairs of
    /// zero weight), over every pair otherwise.
    pub fn max_residual(&self) -> f64 {
        self.diagnostics.max_residual
    }

    /// The map as a similarity (`scale` times the rigid part).
    pub fn similarity(&self) -> Similarity3 {
        Similarity3::from_isometry(self.target_from_source, self.scale)
    }

    /// The map as the paper's 4×4 homogeneous matrix `H(N←R)` (with the scale in
    /// the rotation block when not 1).
    pub fn matrix(&self) -> Matrix4 {
        self.similarity().to_homogeneous()
    }

    /// Number of inliers (all pairs when there is no mask).
    pub fn inlier_count(&self) -> usize {
        self.inliers.as_ref().map_or(self.residuals.len(), |mask| {
            mask.iter().filter(|&&inlier| inlier).count()
        })
    }
}

impl Mapping for Registration {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        self.target_from_source.rotation * (point_in_source * self.scale)
            + self.target_from_source.translation.vector
    }

    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let position = self.map_point(&Point3::from(pose_in_source.translation.vector));
        Isometry3::from_parts(
            Translation3::from(position.coords),
            self.target_from_source.rotation * pose_in_source.rotation,
        )
    }

    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        if self.scale == 0.0 || !self.scale.is_finite() {
            return None;
        }
        let unrotated = self
            .target_from_source
            .inverse_transform_point(point_in_target);
        Some(Point3::from(unrotated.coords / self.scale))
    }

    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        let position = self.inverse_map_point(&Point3::from(pose_in_target.translation.vector))?;
        Some(Isometry3::from_parts(
            Translation3::from(position.coords),
            self.target_from_source.rotation.inverse() * pose_in_target.rotation,
        ))
    }
}
