//! The cheap path for fusion's inner loops: an estimator's
//! [`fit`](Estimator::fit) with exactly the checks that make its
//! [`estimate`](Estimator::estimate) refuse the same problem, and the fit figures
//! a zone keeps.
//!
//! Local zones, their cross-validation folds and the global fit of an error
//! field call an estimator many times (candidate zone counts × folds × zones ×
//! merge rounds). `estimate` runs the pre-fit [`Diagnostics`] on every call: the
//! all-pairs (or anchor-scheme) consistency check and its warnings, which these
//! loops throw away. What they need of it is only its refusals: zone merging
//! reacts to a zone that is coincident, collinear or made collinear by a
//! blunder ([`RegistrationError::Degenerate`], [`RegistrationError::FarPoints`]),
//! and `fit` alone does not raise those. So [`checked_fit`] runs, in
//! `estimate`'s order ([`framereg_core::estimate_by_fit`]):
//!
//! 1. the method's `fit`, and the finite check `estimate` applies to it;
//! 2. on success the shape checks of [`Diagnostics::geometries_as`] (range,
//!    degeneracy, far points, with the method's [`PrefitPolicy`](framereg_core::PrefitPolicy)) on the fit's
//!    own moments — the refusals of [`Diagnostics::prefit_as`] without its
//!    consistency check, which never refuses;
//! 3. on a fit error, validation and the same shape checks first, as `estimate`
//!    does, so the error is the one `estimate` gives.
//!
//! The transform is the fit's, which is `estimate`'s to the bit. Two rare cases
//! go through `estimate` itself, so that nothing changes there either: data
//! outside the comfortable range (`estimate` scales it by powers of two,
//! [`framereg_core::scaling`]) and a fit that stopped at its iteration cap
//! (`estimate` turns it into [`RegistrationError::NotConverged`]).
//! [`Checks::Full`] adds the pre-fit diagnostics and the rich registration, for
//! the one fit whose warnings are kept (a final zone).

use framereg_core::scaling::{
    ProblemScale, finite_fit_or_error, shape_weights, with_other_weights,
};
use framereg_core::{
    Diagnostics, Estimator, Fit, Isometry3, PairMoments, Problem, Registration, RegistrationError,
    ScaleModel, Warning,
};

/// How much of `estimate` a [`checked_fit`] runs besides the fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Checks {
    /// The refusals only (inner loops): no consistency check, no warnings.
    Refusals,
    /// Everything `estimate` runs, for the warnings.
    Full,
}

/// A fit that `estimate` would have accepted, with the figures a zone keeps.
#[derive(Debug, Clone)]
pub(crate) struct CheckedFit {
    /// The rigid part of the map (the fit's, to the bit).
    pub target_from_source: Isometry3,
    /// The scale (exactly 1 for rigid methods).
    pub scale: f64,
    /// [`Registration::rms`] of the same fit, to the bit.
    pub rms: f64,
    /// [`Registration::max_residual`] of the same fit, to the bit.
    pub max_residual: f64,
    /// The registration's warnings ([`Checks::Full`] only; empty otherwise).
    pub warnings: Vec<Warning>,
}

impl CheckedFit {
    fn of_registration(registration: Registration) -> Self {
        Self {
            target_from_source: registration.target_from_source,
            scale: registration.scale,
            rms: registration.rms(),
            max_residual: registration.max_residual(),
            warnings: registration.diagnostics.warnings,
        }
    }
}

/// `estimator`'s fit of `problem`, refused exactly when `estimate` refuses it
/// (see the [module docs](self)).
///
/// # Errors
/// The error `estimator.estimate(problem)` returns.
pub(crate) fn checked_fit(
    estimator: &dyn Estimator,
    problem: &Problem<'_>,
    checks: Checks,
) -> Result<CheckedFit, RegistrationError> {
    let mut fitted = fit_with_checks(estimator, problem, checks)?;
    if checks == Checks::Refusals {
        // The rare paths through `estimate` bring its warnings; none are asked for.
        fitted.warnings.clear();
    }
    Ok(fitted)
}

fn fit_with_checks(
    estimator: &dyn Estimator,
    problem: &Problem<'_>,
    checks: Checks,
) -> Result<CheckedFit, RegistrationError> {
    if !ProblemScale::of(problem, estimator.unit_free()).comfortable {
        // Scaled coordinates, their range checks and the way back: estimate's.
        return estimator.estimate(problem).map(CheckedFit::of_registration);
    }
    let scale_model = if estimator.estimates_scale() {
        ScaleModel::Similarity
    } else {
        ScaleModel::Rigid
    };
    let policy = estimator.prefit_policy();
    // The shape checks judge weights of wildly different sizes floored, as
    // estimate does (framereg_core::scaling::shape_weights).
    let floored = problem.weights().and_then(shape_weights);
    let floored_problem = floored
        .as_deref()
        .map(|weights| with_other_weights(problem, weights));
    let judged = floored_problem.as_ref().unwrap_or(problem);
    let fit = match estimator
        .fit(problem)
        .and_then(|fit| finite_fit_or_error(fit, judged, scale_model))
    {
        Ok(fit) => fit,
        Err(error) => {
            problem.validate(estimator.min_pairs())?;
            let moments = PairMoments::accumulate(judged.pairs(), judged.weights());
            Diagnostics::geometries_as(judged, &moments, policy)?;
            return Err(error);
        }
    };
    let moments = match &fit.moments {
        Some(moments) if floored.is_none() => *moments,
        _ => PairMoments::accumulate(judged.pairs(), judged.weights()),
    };
    if !fit.converged() {
        // estimate's NotConverged, with the registration it carries.
        return estimator.estimate(problem).map(CheckedFit::of_registration);
    }
    match checks {
        Checks::Refusals => {
            Diagnostics::geometries_as(judged, &moments, policy)?;
            Ok(figures(fit, problem))
        }
        Checks::Full => {
            let diagnostics = Diagnostics::prefit_as(judged, &moments, scale_model, policy)?;
            Ok(CheckedFit::of_registration(Registration::from_fit(
                estimator.name(),
                fit,
                problem,
                diagnostics,
            )))
        }
    }
}

/// The fit with the RMS and largest residual [`Registration::from_fit`] gives it:
/// over the fit's inliers narrowed to the pairs of positive weight (every pair
/// when there is neither), summed in input order.
fn figures(fit: Fit, problem: &Problem<'_>) -> CheckedFit {
    let residuals =
        framereg_core::metrics::residuals(&fit.target_from_source, fit.scale, problem.pairs());
    let positive = |i: usize| problem.weights().is_none_or(|w| w[i] > 0.0);
    let counted = |i: usize| fit.inliers.as_ref().is_none_or(|mask| mask[i]) && positive(i);
    let (sum_of_squares, largest, count) = residuals
        .iter()
        .enumerate()
        .filter(|&(i, _)| counted(i))
        .fold((0.0, 0.0, 0usize), |(sum, largest, count), (_, &r)| {
            (sum + r * r, f64::max(largest, r), count + 1)
        });
    CheckedFit {
        target_from_source: fit.target_from_source,
        scale: fit.scale,
        rms: (sum_of_squares / count.max(1) as f64).sqrt(),
        max_residual: largest,
        warnings: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::{Point3, PointPair, Vector3};
    use framereg_estimators::{Kabsch, Umeyama};

    fn cloud(n: usize) -> Vec<PointPair> {
        let truth = Isometry3::new(
            Vector3::new(600.0, -450.0, 20.0),
            Vector3::new(0.1, -0.2, 0.7),
        );
        (0..n)
            .map(|i| {
                let f = i as f64;
                let p = Point3::new((f * 37.0) % 400.0, (f * 53.0) % 300.0, (f * 71.0) % 200.0);
                let noise = Vector3::new((f * 0.7).sin(), (f * 1.3).cos(), (f * 2.1).sin()) * 0.05;
                PointPair::new(p, truth * p + noise)
            })
            .collect()
    }

    /// The cheap path against `estimate`: the same transform, figures and
    /// warnings to the bit, or the same error.
    fn agrees_with_estimate(estimator: &dyn Estimator, problem: &Problem<'_>) {
        let rich = estimator.estimate(problem);
        for checks in [Checks::Refusals, Checks::Full] {
            let cheap = checked_fit(estimator, problem, checks);
            match (&rich, &cheap) {
                (Ok(r), Ok(c)) => {
                    assert_eq!(c.target_from_source, r.target_from_source);
                    assert_eq!(c.scale.to_bits(), r.scale.to_bits());
                    assert_eq!(c.rms.to_bits(), r.rms().to_bits());
                    assert_eq!(c.max_residual.to_bits(), r.max_residual().to_bits());
                    if checks == Checks::Full {
                        assert_eq!(c.warnings, r.diagnostics.warnings);
                    } else {
                        assert!(c.warnings.is_empty());
                    }
                    let rotation = c.target_from_source.rotation.to_rotation_matrix();
                    let m = rotation.matrix();
                    assert!(
                        (m.transpose() * m - framereg_core::Matrix3::identity()).norm() < 1e-14
                    );
                    assert!((m.determinant() - 1.0).abs() < 1e-14);
                }
                (Err(r), Err(c)) => assert_eq!(format!("{c:?}"), format!("{r:?}")),
                _ => panic!("{checks:?}: estimate gave {rich:?}, the cheap path {cheap:?}"),
            }
        }
    }

    #[test]
    fn accepts_and_refuses_what_estimate_does() {
        let kabsch = Kabsch::new();
        let umeyama = Umeyama::new();
        let ransac = framereg_estimators::registry::create("ransac", &[]).unwrap();
        let estimators: [&dyn Estimator; 3] = [&kabsch, &umeyama, ransac.as_ref()];
        let good = cloud(40);
        let mut blunder = good.clone();
        blunder[7].target.z += 50.0;
        // Collinear sources: a degenerate zone.
        let line: Vec<PointPair> = (0..12)
            .map(|i| {
                PointPair::from_arrays([i as f64 * 10.0, 0.0, 0.0], [i as f64 * 10.0, 5.0, 0.0])
            })
            .collect();
        // A line and one far blunder that makes it look like a triangle's set.
        let mut far = line.clone();
        far[3].target.y += 1e7;
        let mut nan = good.clone();
        nan[5].source.x = f64::NAN;
        let tiny: Vec<PointPair> = good
            .iter()
            .map(|p| PointPair::new(p.source * 1e-30, p.target * 1e-30))
            .collect();
        let weights: Vec<f64> = (0..40)
            .map(|i| if i % 5 == 0 { 0.0 } else { 1.0 + i as f64 })
            .collect();
        let lopsided: Vec<f64> = (0..40).map(|i| if i == 3 { 1e300 } else { 1.0 }).collect();
        for estimator in estimators {
            for pairs in [
                &good,
                &blunder,
                &line,
                &far,
                &nan,
                &tiny,
                &good[..2].to_vec(),
            ] {
                agrees_with_estimate(estimator, &Problem::new(pairs));
            }
            agrees_with_estimate(estimator, &Problem::new(&good).with_weights(&weights));
            agrees_with_estimate(estimator, &Problem::new(&blunder).with_weights(&lopsided));
        }
    }
}
