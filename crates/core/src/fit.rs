//! [`Fit`]: what an estimator's cheap path returns, and [`MethodReport`], what a
//! method found out on the way (the 3-point triangle, the iterations of a robust
//! method and why it stopped).
//!
//! [`Estimator::fit`](crate::Estimator::fit) validates the input and fits, and
//! nothing more: no pairwise consistency check, no residual vector. A [`Fit`]
//! holds the transform, the scale and what the method knows at no extra cost.
//! [`Estimator::estimate`](crate::Estimator::estimate) wraps it into the rich
//! [`Registration`](crate::Registration): the pre-fit
//! [`Diagnostics`](crate::Diagnostics), the residuals of every pair, the fit
//! figures. Composite methods (RANSAC refits, the inner solves of GNC and IRLS,
//! local zones, Monte Carlo trials) call `fit` in their loops and run the
//! diagnostics once, on the problem they were given.

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::diagnostics::Warning;
use crate::math::Isometry3;
use crate::moments::PairMoments;
use crate::reflection::ReflectionReport;
use crate::triangle::TriangleGeometry;

/// Why an iterative or consensus method stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Termination {
    /// The estimate stopped moving (or the cost settled) within the tolerance.
    Converged,
    /// The start already fitted every pair to rounding: nothing to iterate.
    AlreadyOptimal,
    /// Every minimal sample was tried (exhaustive consensus).
    Exhausted,
    /// Enough hypotheses were drawn for the requested confidence.
    ConfidenceReached,
    /// The iteration (or hypothesis) cap was reached first: not converged.
    IterationCap,
    /// No step improves the objective any more (a collapsed trust region, a
    /// solver that cannot improve): the best estimate found, not a certificate.
    Stalled,
}

impl Termination {
    /// Whether the method reached its own stopping criterion (everything but
    /// [`IterationCap`](Self::IterationCap)). A fit that did not converge is still
    /// returned by [`Estimator::fit`](crate::Estimator::fit);
    /// [`Estimator::estimate`](crate::Estimator::estimate) turns it into
    /// [`RegistrationError::NotConverged`](crate::RegistrationError::NotConverged).
    pub fn converged(self) -> bool {
        !matches!(self, Termination::IterationCap)
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Termination::Converged => "converged",
            Termination::AlreadyOptimal => "already optimal",
            Termination::Exhausted => "exhausted",
            Termination::ConfidenceReached => "confidence reached",
            Termination::IterationCap => "iteration cap",
            Termination::Stalled => "stalled",
        })
    }
}

/// The counters and figures of an iterative or consensus method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IterationReport {
    /// Why the method stopped.
    pub termination: Termination,
    /// The same in words, with the numbers (e.g. "estimate moved 3.1e-13 <
    /// tolerance 1e-10").
    pub detail: String,
    /// Iterations (for a consensus method: hypotheses drawn).
    pub iterations: usize,
    /// Hypotheses drawn (consensus methods only).
    pub hypotheses: Option<u64>,
    /// Pairs the method kept as inliers, when it classifies.
    pub inliers: Option<usize>,
    /// Figures truly specific to the method, by name (e.g. `"msac_cost"`).
    pub extra: BTreeMap<String, f64>,
}

impl IterationReport {
    /// A report with no counters beyond the iterations.
    ///
    /// ```
    /// use framereg_core::{IterationReport, Termination};
    /// let report = IterationReport::new(Termination::Converged, "moved 1e-14", 7)
    ///     .with_inliers(30)
    ///     .with_extra("scale", 0.1);
    /// assert_eq!((report.iterations, report.inliers, report.extra["scale"]), (7, Some(30), 0.1));
    /// ```
    pub fn new(termination: Termination, detail: impl Into<String>, iterations: usize) -> Self {
        Self {
            termination,
            detail: detail.into(),
            iterations,
            hypotheses: None,
            inliers: None,
            extra: BTreeMap::new(),
        }
    }

    /// The same report with the number of hypotheses drawn.
    #[must_use]
    pub fn with_hypotheses(mut self, hypotheses: u64) -> Self {
        self.hypotheses = Some(hypotheses);
        self
    }

    /// The same report with the number of inliers.
    #[must_use]
    pub fn with_inliers(mut self, inliers: usize) -> Self {
        self.inliers = Some(inliers);
        self
    }

    /// The same report with a method-specific figure.
    #[must_use]
    pub fn with_extra(mut self, name: impl Into<String>, value: f64) -> Self {
        self.extra.insert(name.into(), value);
        self
    }
}

/// What a method reports beyond the transform: nothing for the closed-form least
/// squares, the triangle for the paper's 3-point method, the iterations for the
/// robust methods.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum MethodReport {
    /// A closed-form fit (Kabsch, Umeyama, Horn): nothing more to say.
    ClosedForm,
    /// The paper's 3-point method: the triangle its frame was built on.
    ThreePoint(TriangleGeometry),
    /// An iterative or consensus method.
    Iterative(IterationReport),
}

impl MethodReport {
    /// The 3-point triangle, if any.
    pub fn triangle(&self) -> Option<&TriangleGeometry> {
        match self {
            MethodReport::ThreePoint(triangle) => Some(triangle),
            _ => None,
        }
    }

    /// The iteration report, if any.
    pub fn iteration(&self) -> Option<&IterationReport> {
        match self {
            MethodReport::Iterative(report) => Some(report),
            _ => None,
        }
    }
}

/// A fitted transform without the rich diagnostics: what
/// [`Estimator::fit`](crate::Estimator::fit) returns.
///
/// The map is `target = scale · R · source + t` with `target_from_source = (R, t)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    /// The rigid part of the map.
    pub target_from_source: Isometry3,
    /// The uniform scale (exactly 1 for rigid methods).
    pub scale: f64,
    /// The singular values of the cross-covariance, when the method computed them.
    pub singular_values: Option<[f64; 3]>,
    /// Set when the best orthogonal fit wanted a reflection (the proper rotation is
    /// returned).
    pub reflection: Option<ReflectionReport>,
    /// Which pairs the method trusted, in input order (robust methods).
    pub inliers: Option<Vec<bool>>,
    /// The final per-pair weights a robust method settled on, in input order.
    pub weights: Option<Vec<f64>>,
    /// What the method found out on the way.
    pub report: MethodReport,
    /// Warnings only the method can give (e.g. a nearly collinear 3-point triple
    /// in a well-spread set), beside the pre-fit ones.
    pub warnings: Vec<Warning>,
    /// The moments of every pair, when the method took them: the rich
    /// [`estimate`](crate::Estimator::estimate) reuses them instead of reading the
    /// pairs again. Not serialised.
    #[serde(skip)]
    pub moments: Option<PairMoments>,
}

impl Fit {
    /// A fit of `target_from_source` with `scale` and nothing else known.
    ///
    /// ```
    /// use framereg_core::{Fit, Isometry3, MethodReport};
    /// let fit = Fit::new(Isometry3::translation(1.0, 2.0, 3.0), 1.0);
    /// assert!(fit.is_finite() && fit.converged());
    /// assert_eq!(fit.report, MethodReport::ClosedForm);
    /// ```
    pub fn new(target_from_source: Isometry3, scale: f64) -> Self {
        Self {
            target_from_source,
            scale,
            singular_values: None,
            reflection: None,
            inliers: None,
            weights: None,
            report: MethodReport::ClosedForm,
            warnings: Vec::new(),
            moments: None,
        }
    }

    /// The same fit with the singular values of the cross-covariance and the
    /// reflection they imply.
    #[must_use]
    pub fn with_rotation_figures(
        mut self,
        singular_values: [f64; 3],
        reflection: Option<ReflectionReport>,
    ) -> Self {
        self.singular_values = Some(singular_values);
        self.reflection = reflection;
        self
    }

    /// The same fit with a wanted reflection recorded (or none).
    #[must_use]
    pub fn with_reflection(mut self, reflection: Option<ReflectionReport>) -> Self {
        self.reflection = reflection;
        self
    }

    /// The same fit with the moments it was computed from.
    #[must_use]
    pub fn with_moments(mut self, moments: PairMoments) -> Self {
        self.moments = Some(moments);
        self
    }

    /// The same fit with a method report.
    #[must_use]
    pub fn with_report(mut self, report: MethodReport) -> Self {
        self.report = report;
        self
    }

    /// The same fit with an inlier mask (input order).
    #[must_use]
    pub fn with_inliers(mut self, inliers: Vec<bool>) -> Self {
        self.inliers = Some(inliers);
        self
    }

    /// The same fit with the final per-pair weights (input order).
    #[must_use]
    pub fn with_weights(mut self, weights: Vec<f64>) -> Self {
        self.weights = Some(weights);
        self
    }

    /// The same fit with a warning of the method's own.
    #[must_use]
    pub fn with_warning(mut self, warning: Warning) -> Self {
        self.warnings.push(warning);
        self
    }

    /// Whether the method reached its stopping criterion (always, for a
    /// closed-form method).
    pub fn converged(&self) -> bool {
        self.report
            .iteration()
            .is_none_or(|report| report.termination.converged())
    }

    /// Whether the transform and the scale are finite.
    pub fn is_finite(&self) -> bool {
        let isometry = &self.target_from_source;
        self.scale.is_finite()
            && isometry.translation.vector.iter().all(|x| x.is_finite())
            && isometry.rotation.coords.iter().all(|x| x.is_finite())
    }
}
