//! [`Diagnostics`]: what a registration found out about its input and its fit.
//!
//! [`Estimator::estimate`](crate::Estimator::estimate) runs [`Diagnostics::prefit`]
//! once per problem: the degeneracy test
//! on both point sets (an `Err` when a rotation cannot be determined), the rigid
//! consistency check, and warnings for what is suspicious but not fatal. The
//! consensus methods run [`Diagnostics::prefit_robust`] instead, which goes on past
//! a blunder that only makes a set look collinear ([`crate::far_points`]) and
//! leaves naming the bad pairs to their inlier mask ([`PrefitPolicy`]). After the
//! fit, the method's own findings (a wanted reflection, its warnings) are added
//! and [`Registration`](crate::Registration) adds the residual figures; what is
//! specific to a method (the 3-point triangle, iterations) is its
//! [`MethodReport`](crate::MethodReport).

use serde::{Deserialize, Serialize};

use crate::consistency::{CulpritSearch, DistanceDisagreement, RigidConsistency};
use crate::error::{AlsoFar, Frame, RegistrationError};
use crate::far_points::FarPoints;
use crate::geometry::PointSetGeometry;
use crate::moments::PairMoments;
use crate::problem::Problem;
use crate::reflection::ReflectionReport;

/// Above this relative distance disagreement (over the source RMS spread) the
/// rigid-consistency check warns.
pub const INCONSISTENCY_WARNING: f64 = 0.01;

/// A robust fit on at most this many pairs (or a tenth of them, when more), and
/// fewer than half, is "a handful" ([`Warning::ContradictedFit`]).
pub const HANDFUL: usize = 6;

/// Whether a robust fit that kept `kept` of `usable` pairs rests on a handful
/// of them ([`HANDFUL`]).
///
/// ```
/// use framereg_core::diagnostics::rests_on_a_handful;
/// assert!(rests_on_a_handful(4, 15));
/// assert!(!rests_on_a_handful(5, 6));
/// assert!(!rests_on_a_handful(300, 1000));
/// ```
pub fn rests_on_a_handful(kept: usize, usable: usize) -> bool {
    kept < usable / 2 && kept <= HANDFUL.max(usable / 10)
}

/// Whether the method fits a rigid motion or a similarity (rigid plus scale):
/// decides how distances are compared and whether unequal spreads are suspicious.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScaleModel {
    /// Rotation and translation only.
    Rigid,
    /// Rotation, translation and one uniform scale.
    Similarity,
}

/// Something suspicious about the input or the fit that does not stop it.
///
/// Its one text is [`Warning::render`], which names the pairs, frames and unit
/// through the caller's [`PairNamer`](crate::warning_text::PairNamer);
/// `Display` names pairs by index ([`crate::warning_text`]).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Warning {
    /// The points of one frame are nearly on a line.
    NearlyCollinear {
        /// The frame.
        frame: Frame,
        /// σ₂/σ₁.
        ratio: f64,
    },
    /// Distances disagree between the two frames by more than
    /// [`INCONSISTENCY_WARNING`] of the spread and by more than the noise
    /// explains ([`RigidConsistency::beyond_noise`]).
    RigidInconsistency(DistanceDisagreement),
    /// The two point sets have different spreads: a unit mismatch, or a scale.
    SpreadMismatch {
        /// Target RMS spread over source RMS spread.
        ratio: f64,
    },
    /// The best orthogonal fit was a reflection; the proper rotation was returned.
    Reflection(ReflectionReport),
    /// A robust method's fit rests on a handful of the pairs, which the others
    /// contradict, or the least-squares fit of all pairs is a reflection: the
    /// mark of a mirrored frame (a handedness or axis-sign mistake), which a
    /// robust method would otherwise "fit" perfectly on three pairs.
    ContradictedFit {
        /// The pairs the robust fit kept (its inliers).
        kept: usize,
        /// The pairs that count (positive weight).
        usable: usize,
        /// The reflection the least-squares fit of every pair wanted, if any.
        all_pairs_reflection: Option<ReflectionReport>,
    },
    /// A length the user gave a robust method (an inlier threshold, a noise
    /// bound) is comparable to the spread of the points, so that it can hardly
    /// reject anything: most likely typed in another unit.
    ThresholdNearSpread {
        /// The parameter, as the registry spells it (`threshold`, `noise-bound`).
        parameter: String,
        /// The value given (the data's unit).
        value: f64,
        /// The source points' RMS spread (the data's unit).
        spread: f64,
    },
    /// A robust method went on although a few points lie so far from the others
    /// that the whole set looks collinear ([`crate::far_points`]): without them
    /// the points span a triangle, and the method is expected to reject them.
    /// (A least-squares method stops with [`RegistrationError::FarPoints`].)
    FarPoints {
        /// The frame whose points are far.
        frame: Frame,
        /// The 0-based index of the farthest pair.
        pair: usize,
        /// How many pairs are far in that frame.
        count: usize,
        /// The farthest pair's distance from the median point over the median
        /// distance.
        ratio: f64,
    },
    /// Pruning by maximum clique found a second clique of consistent pairs,
    /// disjoint from the one kept, nearly as large: two rigid motions fit the
    /// data about equally well (e.g. a fixture moved between measurements, or a
    /// cluster of matches on a repeated part), and the largest set is not
    /// necessarily the true one.
    AmbiguousConsensus {
        /// Pairs in the clique kept.
        kept: usize,
        /// Pairs in the largest clique disjoint from it.
        runner_up: usize,
        /// The 0-based index of the runner-up clique's first pair.
        runner_up_first: usize,
    },
}

impl Warning {
    /// The same warning with every pair index `i` it names replaced by
    /// `input_index(i)`: for a warning about a subset of the pairs (a zone of a
    /// local registration) told in the indices of the whole input.
    ///
    /// ```
    /// use framereg_core::{Frame, Warning};
    /// let far = Warning::FarPoints { frame: Frame::Target, pair: 2, count: 1, ratio: 1e6 };
    /// let members = [10, 11, 15, 40];
    /// match far.with_pairs_renumbered(|i| members[i]) {
    ///     Warning::FarPoints { pair, .. } => assert_eq!(pair, 15),
    ///     other => panic!("{other:?}"),
    /// }
    /// ```
    #[must_use]
    pub fn with_pairs_renumbered(self, input_index: impl Fn(usize) -> usize) -> Self {
        match self {
            Warning::RigidInconsistency(mut worst) => {
                worst.first = input_index(worst.first);
                worst.second = worst.second.map(&input_index);
                worst.likely_culprit = worst.likely_culprit.map(&input_index);
                Warning::RigidInconsistency(worst)
            }
            Warning::FarPoints {
                frame,
                pair,
                count,
                ratio,
            } => Warning::FarPoints {
                frame,
                pair: input_index(pair),
                count,
                ratio,
            },
            other => other,
        }
    }
}

/// What an estimator found out about its input and fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Shape of the source points (without the blunders when
    /// [`prefit_robust`](Self::prefit_robust) went on past them: see
    /// [`Warning::FarPoints`]).
    pub source: PointSetGeometry,
    /// Shape of the target points (likewise).
    pub target: PointSetGeometry,
    /// Distance agreement between the frames.
    pub consistency: RigidConsistency,
    /// Set when the best orthogonal fit wanted a reflection.
    pub reflection: Option<ReflectionReport>,
    /// RMS of the residuals (filled in by [`Registration`](crate::Registration)).
    pub rms: f64,
    /// Largest residual (filled in by [`Registration`](crate::Registration)).
    pub max_residual: f64,
    /// Everything worth a human's attention, in the order found.
    pub warnings: Vec<Warning>,
}

impl Diagnostics {
    /// The checks every estimator runs before fitting, from the problem and its
    /// [`PairMoments`].
    ///
    /// # Errors
    /// [`RegistrationError::Degenerate`] when either point set is coincident or
    /// collinear (the source is checked first); [`RegistrationError::FarPoints`]
    /// when a set looks collinear only because a few of its points lie more than
    /// [`FAR_FACTOR`](crate::far_points::FAR_FACTOR) median distances out (the
    /// others span a triangle: a blunder, named by pair);
    /// [`RegistrationError::OutOfRange`] when the points differ but their scatter
    /// underflowed to zero or overflowed (spreads beyond about 1e-150 to 1e150),
    /// which would otherwise read as coincident.
    ///
    /// ```
    /// use framereg_core::{Diagnostics, PairMoments, PointPair, Problem, ScaleModel};
    /// let pairs = [
    ///     PointPair::from_arrays([0.0, 0.0, 0.0], [10.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([150.0, 0.0, 0.0], [160.0, 0.0, 0.0]),
    ///     PointPair::from_arrays([0.0, 150.0, 0.0], [10.0, 150.0, 0.0]),
    /// ];
    /// let problem = Problem::new(&pairs);
    /// let moments = PairMoments::accumulate(&pairs, None);
    /// let diagnostics = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid)?;
    /// assert!(diagnostics.warnings.is_empty());
    /// # Ok::<(), framereg_core::RegistrationError>(())
    /// ```
    pub fn prefit(
        problem: &Problem<'_>,
        moments: &PairMoments,
        scale_model: ScaleModel,
    ) -> Result<Self, RegistrationError> {
        Self::prefit_as(problem, moments, scale_model, PrefitPolicy::Strict)
    }

    /// [`prefit`](Self::prefit) for a method that rejects outliers by itself
    /// (consensus): a set that looks collinear only because of a few far points
    /// ([`crate::far_points`]) is not an error but a [`Warning::FarPoints`], and
    /// the other warnings (nearly collinear, spread mismatch, the relative
    /// inconsistency) are judged on the points without them. No likely
    /// mis-measured pair is looked for ([`CulpritSearch::Never`]): the method's
    /// inlier mask names the bad pairs.
    ///
    /// ```
    /// use framereg_core::{Diagnostics, PairMoments, PointPair, Problem, RegistrationError,
    ///     ScaleModel, Warning};
    /// // A 1 m cube, and one target typed in nanometres.
    /// let mut pairs: Vec<PointPair> = (0..8)
    ///     .map(|i| {
    ///         let corner = [(i & 1) as f64, ((i >> 1) & 1) as f64, (i >> 2) as f64];
    ///         PointPair::from_arrays(corner, corner)
    ///     })
    ///     .collect();
    /// pairs[3].target.x *= 1e9;
    /// let problem = Problem::new(&pairs);
    /// let moments = PairMoments::accumulate(&pairs, None);
    /// let strict = Diagnostics::prefit(&problem, &moments, ScaleModel::Rigid);
    /// assert!(matches!(strict, Err(RegistrationError::FarPoints { pair: 3, .. })));
    /// let robust = Diagnostics::prefit_robust(&problem, &moments, ScaleModel::Rigid)?;
    /// assert!(matches!(robust.warnings[0], Warning::FarPoints { pair: 3, count: 1, .. }));
    /// # Ok::<(), RegistrationError>(())
    /// ```
    ///
    /// # Errors
    /// As [`prefit`](Self::prefit), except [`RegistrationError::FarPoints`].
    pub fn prefit_robust(
        problem: &Problem<'_>,
        moments: &PairMoments,
        scale_model: ScaleModel,
    ) -> Result<Self, RegistrationError> {
        Self::prefit_as(problem, moments, scale_model, PrefitPolicy::Robust)
    }

    /// [`prefit`](Self::prefit) or [`prefit_robust`](Self::prefit_robust), as
    /// `policy` says (what [`Estimator::estimate`](crate::Estimator::estimate)
    /// runs for a method's [`prefit_policy`](crate::Estimator::prefit_policy)).
    ///
    /// # Errors
    /// As the function `policy` names.
    pub fn prefit_as(
        problem: &Problem<'_>,
        moments: &PairMoments,
        scale_model: ScaleModel,
        far_point_policy: PrefitPolicy,
    ) -> Result<Self, RegistrationError> {
        let (source, target) = geometries(moments);
        for (frame, geometry) in [(Frame::Source, &source), (Frame::Target, &target)] {
            out_of_range(problem, frame, geometry)?;
        }
        let mut warnings = Vec::new();
        // When blunders were tolerated, the geometries without them: what the
        // warnings are judged on, what is reported, and what the robust methods
        // measure their convergence against.
        let (source, target) =
            match Self::require_fit(problem, [&source, &target], far_point_policy)? {
                Some((far, core_source, core_target)) => {
                    warnings.extend(far.iter().map(|far| Warning::FarPoints {
                        frame: far.frame,
                        pair: far.farthest,
                        count: far.pairs.len(),
                        ratio: far.ratio,
                    }));
                    (core_source, core_target)
                }
                None => (source, target),
            };
        let culprit_search = match far_point_policy {
            PrefitPolicy::Strict => CulpritSearch::WhenInconsistent,
            PrefitPolicy::Robust => CulpritSearch::Never,
        };
        let spread_ratio = target.rms_spread / source.rms_spread;
        let consistency = RigidConsistency::check(
            problem,
            (source.centroid, target.centroid),
            spread_ratio,
            scale_model == ScaleModel::Similarity,
            source.rms_spread,
            culprit_search,
        );

        for (frame, geometry) in [(Frame::Source, &source), (Frame::Target, &target)] {
            if geometry.is_nearly_collinear() {
                warnings.push(Warning::NearlyCollinear {
                    frame,
                    ratio: geometry.collinearity_ratio,
                });
            }
        }
        if scale_model == ScaleModel::Rigid && consistency.spreads_mismatch() {
            warnings.push(Warning::SpreadMismatch {
                ratio: spread_ratio,
            });
        }
        // With the spreads apart and no single pair to blame (every distance off by
        // the same factor: a unit mismatch), the spread warning says it all. When
        // no culprit was looked for, nothing is known, and both warnings stand.
        let explained_by_spread = warnings
            .iter()
            .any(|w| matches!(w, Warning::SpreadMismatch { .. }))
            && culprit_search == CulpritSearch::WhenInconsistent
            && !consistency.has_culprit();
        if let Some(worst) = consistency.worst.filter(|w| {
            w.relative > INCONSISTENCY_WARNING && consistency.beyond_noise() && !explained_by_spread
        }) {
            warnings.push(Warning::RigidInconsistency(worst));
        }
        Ok(Self {
            source,
            target,
            consistency,
            reflection: None,
            rms: 0.0,
            max_residual: 0.0,
            warnings,
        })
    }

    /// Records a wanted reflection (and its warning).
    #[must_use]
    pub fn with_reflection(mut self, reflection: Option<ReflectionReport>) -> Self {
        if let Some(report) = reflection {
            self.warnings.push(Warning::Reflection(report));
        }
        self.reflection = reflection;
        self
    }

    /// Adds the warnings a method gave of its own
    /// ([`Fit::warnings`](crate::Fit::warnings)), except a nearly-collinear
    /// warning for a frame the pre-fit checks already called nearly collinear.
    #[must_use]
    pub fn with_fit_warnings(mut self, warnings: Vec<Warning>) -> Self {
        for warning in warnings {
            let already_warned = match &warning {
                Warning::NearlyCollinear { frame, .. } => self.warnings.iter().any(
                    |w| matches!(w, Warning::NearlyCollinear { frame: warned, .. } if warned == frame),
                ),
                _ => false,
            };
            if !already_warned {
                self.warnings.push(warning);
            }
        }
        self
    }

    /// The shapes of both point sets as the pre-fit checks judge them, without
    /// the consistency check: what a robust method measures its convergence
    /// against. With [`PrefitPolicy::Robust`], a set that looks collinear only
    /// because of a few far points gives the shapes without them.
    ///
    /// # Errors
    /// As [`prefit_as`](Self::prefit_as) for the degeneracy and range checks.
    pub fn geometries_as(
        problem: &Problem<'_>,
        moments: &PairMoments,
        policy: PrefitPolicy,
    ) -> Result<(PointSetGeometry, PointSetGeometry), RegistrationError> {
        let (source, target) = geometries(moments);
        for (frame, geometry) in [(Frame::Source, &source), (Frame::Target, &target)] {
            out_of_range(problem, frame, geometry)?;
        }
        Ok(
            match Self::require_fit(problem, [&source, &target], policy)? {
                Some((_, core_source, core_target)) => (core_source, core_target),
                None => (source, target),
            },
        )
    }
}

/// Which pre-fit checks a method runs ([`Diagnostics::prefit_as`]): what happens
/// to a set that looks collinear only because of far points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum PrefitPolicy {
    /// Least squares ([`Diagnostics::prefit`]): an error naming the farthest point.
    Strict,
    /// Methods that reject outliers by themselves
    /// ([`Diagnostics::prefit_robust`]): a warning, and the warnings judged
    /// without the far points.
    Robust,
}

impl Diagnostics {
    /// The degeneracy test of both frames (the source first). When every
    /// degenerate frame has blunders ([`FarPoints::find`]: far in that frame
    /// only) and both sets are fine without them, that is
    /// [`RegistrationError::FarPoints`] (naming both frames' blunders when both
    /// sets look degenerate because of them), or, tolerated, the blunders and the
    /// geometries without them; otherwise the error of the first degenerate
    /// frame that no blunder explains (or of the first, if the sets are still
    /// degenerate without the blunders).
    #[allow(clippy::type_complexity)]
    fn require_fit(
        problem: &Problem<'_>,
        [source, target]: [&PointSetGeometry; 2],
        policy: PrefitPolicy,
    ) -> Result<Option<(Vec<FarPoints>, PointSetGeometry, PointSetGeometry)>, RegistrationError>
    {
        let checks = [
            (Frame::Source, source.require_fit(Frame::Source)),
            (Frame::Target, target.require_fit(Frame::Target)),
        ];
        let Some(first_error) = checks.iter().find_map(|(_, check)| check.clone().err()) else {
            return Ok(None);
        };
        let mut far = Vec::new();
        for (frame, check) in &checks {
            if let Err(error) = check {
                match FarPoints::find(problem, *frame) {
                    Some(found) => far.push(found),
                    // No blunder explains this frame: its own error stands.
                    None => return Err(error.clone()),
                }
            }
        }
        let pairs = problem.pairs();
        let mut weights: Vec<f64> = (0..pairs.len()).map(|i| problem.weight(i)).collect();
        for &blunder in far.iter().flat_map(|f| &f.pairs) {
            weights[blunder] = 0.0;
        }
        let (core_source, core_target) =
            geometries(&PairMoments::accumulate(pairs, Some(&weights)));
        if core_source.degeneracy().is_some() || core_target.degeneracy().is_some() {
            return Err(first_error);
        }
        match policy {
            PrefitPolicy::Strict => {
                let first = &far[0];
                Err(RegistrationError::FarPoints {
                    frame: first.frame,
                    pair: first.farthest,
                    count: first.pairs.len(),
                    ratio: first.ratio,
                    also: far.get(1).map(|second| AlsoFar {
                        frame: second.frame,
                        pair: second.farthest,
                        count: second.pairs.len(),
                        ratio: second.ratio,
                    }),
                })
            }
            PrefitPolicy::Robust => Ok(Some((far, core_source, core_target))),
        }
    }
}

/// The shapes of the source and the target points from their moments.
fn geometries(moments: &PairMoments) -> (PointSetGeometry, PointSetGeometry) {
    let source = PointSetGeometry::from_scatter(
        moments.source_centroid(),
        &moments.source_scatter(),
        moments.weight_sum,
    );
    let target = PointSetGeometry::from_scatter(
        moments.target_centroid(),
        &moments.target_scatter(),
        moments.weight_sum,
    );
    (source, target)
}

/// [`RegistrationError::OutOfRange`] when the scatter of `frame` is zero or not
/// finite although its points differ: the squares under- or overflowed. Only
/// looked at in that case, so it costs nothing on ordinary data.
fn out_of_range(
    problem: &Problem<'_>,
    frame: Frame,
    geometry: &PointSetGeometry,
) -> Result<(), RegistrationError> {
    if geometry.rms_spread > 0.0 && geometry.rms_spread.is_finite() {
        return Ok(());
    }
    let pairs = problem.pairs();
    let counted: Vec<usize> = (0..pairs.len())
        .filter(|&i| problem.weight(i) > 0.0)
        .collect();
    let point = |i: usize| match frame {
        Frame::Source => pairs[i].source,
        Frame::Target => pairs[i].target,
    };
    let Some(&first) = counted.first() else {
        return Ok(());
    };
    let extent = counted
        .iter()
        .map(|&i| (point(i) - point(first)).amax())
        .fold(0.0, f64::max);
    if extent > 0.0 {
        return Err(RegistrationError::OutOfRange { frame, extent });
    }
    Ok(())
}
