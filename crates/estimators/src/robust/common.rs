//! Pieces every robust method shares: parameter checks, subsets by mask, the motion
//! between two estimates, the prepared pairs of the reweighting methods, and the
//! fit in scaled lengths with its figures brought back.

use framereg_core::geometry::coordinate_median;
use framereg_core::scaling::{ProblemScale, ScaledProblem, shape_weights, with_other_weights};
use framereg_core::{
    Diagnostics, Fit, Isometry3, Matrix3, MethodReport, PairMoments, Point3, PointPair,
    PointSetGeometry, PrefitPolicy, Problem, Registration, RegistrationError, Vector3, Warning,
};

use crate::kabsch::{RigidFit, fit_cross_moments};
use crate::parallel::CrossMoments;

/// `Err(InvalidParameter)` unless `value` is finite and `> 0`.
pub(crate) fn require_positive(
    name: &str,
    value: f64,
    unit: &str,
) -> Result<(), RegistrationError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(RegistrationError::invalid_parameter(
            name,
            format!("must be a finite number > 0 ({unit}), got {value}"),
        ))
    }
}

/// `Err(InvalidParameter)` unless `value >= minimum`.
pub(crate) fn require_at_least(
    name: &str,
    value: usize,
    minimum: usize,
) -> Result<(), RegistrationError> {
    if value >= minimum {
        Ok(())
    } else {
        Err(RegistrationError::invalid_parameter(
            name,
            format!("must be at least {minimum}, got {value}"),
        ))
    }
}

/// `Err(InvalidParameter)` naming `parameter` when the solver `name` estimates a
/// scale: the robust methods here (`method`) fit rigid motions.
pub(crate) fn require_rigid(
    parameter: &str,
    name: &str,
    estimates_scale: bool,
    method: &str,
) -> Result<(), RegistrationError> {
    if estimates_scale {
        return Err(RegistrationError::invalid_parameter(
            parameter,
            format!("`{name}` estimates a scale; {method} here is rigid"),
        ));
    }
    Ok(())
}

/// The pairs (and, when weighted, their weights) selected by `mask`, in input
/// order.
pub(crate) fn subset(
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    mask: &[bool],
) -> (Vec<PointPair>, Option<Vec<f64>>) {
    let chosen: Vec<PointPair> = pairs
        .iter()
        .zip(mask)
        .filter(|(_, inlier)| **inlier)
        .map(|(p, _)| *p)
        .collect();
    let chosen_weights = weights.map(|weights| {
        weights
            .iter()
            .zip(mask)
            .filter(|(_, inlier)| **inlier)
            .map(|(w, _)| *w)
            .collect()
    });
    (chosen, chosen_weights)
}

/// How far apart two estimates are, unit-free: the angle between their rotations
/// (radians) plus the distance between the images of `anchor` (a point of the
/// source set, e.g. its centroid) over `spread` (the source set's RMS spread).
pub(crate) fn motion(a: &Isometry3, b: &Isometry3, anchor: &Point3, spread: f64) -> f64 {
    let angle = a.rotation.angle_to(&b.rotation);
    let displacement = (a * anchor - b * anchor).norm();
    angle + displacement / spread
}

/// The figures of the robust methods' reports (`IterationReport::extra`) that
/// are lengths (power 1) or squared lengths (power 2, the MSAC cost), so that a
/// fit in scaled lengths reports them in the caller's unit.
const LENGTH_FIGURES: [(&str, i32); 5] = [
    ("threshold", 1),
    ("robust_scale", 1),
    ("noise_bound", 1),
    ("scale", 1),
    ("msac_cost", 2),
];

/// A robust method's fit in scaled lengths (issue 17, [`framereg_core::scaling`]):
/// `fit` runs on `problem` itself when its spreads and weights are comfortable,
/// otherwise on its copy multiplied by powers of two (coordinates by `L`, which
/// brings the larger spread near 1, and weights by `W`), and gets `L` to scale
/// its own parameters in length units (a given threshold or noise bound) the
/// same way. Multiplying by a power of two is exact, and so is the way back:
/// the translation, the weights, the length figures of the report
/// ([`LENGTH_FIGURES`]), the threshold warnings and the threshold of
/// [`RegistrationError::NoScoredHypothesis`] come back in the caller's unit.
/// The fit's weights are divided by `W` unless `unitless_weights` (a method
/// reporting its own weights in `[0, 1]`, which do not scale).
///
/// Without it the minimal-sample checks, which take fourth powers of the
/// coordinates (`is_flat`), overflowed beyond spreads of about 1e75 and
/// underflowed below 1e-75: RANSAC and GNC called every sample flat.
///
/// # Errors
/// Those of `fit`, [`Problem::validate`] and [`ProblemScale::check_range`]
/// (a spread outside the supported range).
pub(crate) fn fit_in_scaled_lengths(
    problem: &Problem<'_>,
    min_pairs: usize,
    unitless_weights: bool,
    fit: impl FnOnce(&Problem<'_>, f64) -> Result<Fit, RegistrationError>,
) -> Result<Fit, RegistrationError> {
    let scale = ProblemScale::of(problem, true);
    if scale.comfortable {
        return fit(problem, 1.0);
    }
    problem.validate(min_pairs)?;
    scale.check_range()?;
    if scale.is_identity() {
        return fit(problem, 1.0);
    }
    let scaled = ScaledProblem::new(problem, scale);
    let length = scale.length;
    let fitted = fit(&scaled.problem(problem), length).map_err(|error| match error {
        RegistrationError::NoScoredHypothesis {
            hypotheses,
            degenerate,
            inconsistent,
            solver_failed,
            shape_tolerance,
            threshold,
        } => RegistrationError::NoScoredHypothesis {
            hypotheses,
            degenerate,
            inconsistent,
            solver_failed,
            shape_tolerance,
            threshold: threshold / length,
        },
        other => scale.restore_error(other),
    })?;
    let own_weights = if unitless_weights {
        fitted.weights.clone()
    } else {
        None
    };
    let mut fitted = scale.restore_fit(fitted);
    if own_weights.is_some() {
        fitted.weights = own_weights;
    }
    if let MethodReport::Iterative(report) = &mut fitted.report {
        for (key, power) in LENGTH_FIGURES {
            if let Some(value) = report.extra.get_mut(key) {
                *value /= length.powi(power);
            }
        }
    }
    for warning in &mut fitted.warnings {
        if let Warning::ThresholdNearSpread { value, spread, .. } = warning {
            *value /= length;
            *spread /= length;
        }
    }
    Ok(fitted)
}

/// `estimated` ([`estimate_by_fit`](framereg_core::estimate_by_fit) of
/// `problem`) with the weights of a method that reports its own weights in
/// `[0, 1]` (IRLS's kernel weights, GNC's weights) put back as the method
/// computed them: the estimate ran on weights multiplied by a power of two `W`
/// when they were far from 1, and brought every weight back by dividing by `W`,
/// which is right for the problem's weights and wrong for these.
pub(crate) fn with_unitless_weights(
    problem: &Problem<'_>,
    estimated: Result<Registration, RegistrationError>,
) -> Result<Registration, RegistrationError> {
    let scale = ProblemScale::of(problem, false);
    if scale.comfortable || scale.weight == 1.0 {
        return estimated;
    }
    let undo = |mut registration: Registration| {
        if let Some(weights) = registration.weights.as_mut() {
            weights.iter_mut().for_each(|w| *w *= scale.weight);
        }
        registration
    };
    match estimated {
        Ok(registration) => Ok(undo(registration)),
        Err(RegistrationError::NotConverged { iterations, best }) => {
            Err(RegistrationError::NotConverged {
                iterations,
                best: Box::new(undo(*best)),
            })
        }
        Err(other) => Err(other),
    }
}

/// The pre-fit geometry of both frames ([`Diagnostics::geometries_as`]) judged
/// with the weights floored as the pre-fit checks floor them
/// ([`shape_weights`]): one weight of 1e300 among ones says how far to trust
/// that pair, not that the other points coincide.
///
/// # Errors
/// Those of [`Diagnostics::geometries_as`] (coincident or collinear points).
pub(crate) fn geometries_judged(
    problem: &Problem<'_>,
    moments: &PairMoments,
    policy: PrefitPolicy,
) -> Result<(PointSetGeometry, PointSetGeometry), RegistrationError> {
    match problem.weights().and_then(shape_weights) {
        None => Diagnostics::geometries_as(problem, moments, policy),
        Some(floored) => {
            let judged = with_other_weights(problem, &floored);
            let floored_moments = PairMoments::accumulate(judged.pairs(), judged.weights());
            Diagnostics::geometries_as(&judged, &floored_moments, policy)
        }
    }
}

/// The robust per-axis scale of the pairs in `mask` under `model`: their median
/// residual over [`MEDIAN_RESIDUAL_PER_SIGMA`](super::irls::MEDIAN_RESIDUAL_PER_SIGMA)
/// (0 when the mask is empty).
pub(crate) fn inlier_scale(model: &Isometry3, pairs: &[PointPair], mask: &[bool]) -> f64 {
    let compact = super::scoring::CompactModel::new(model);
    let mut inside: Vec<f64> = pairs
        .iter()
        .zip(mask)
        .filter(|(_, inlier)| **inlier)
        .map(|(pair, _)| compact.squared_residual(pair).sqrt())
        .collect();
    framereg_core::select::upper_median_in_place(&mut inside).map_or(0.0, |median| {
        median / super::irls::MEDIAN_RESIDUAL_PER_SIGMA
    })
}

/// The pairs' own weight of pair `index` (1 when unweighted).
pub(crate) fn base_weight(weights: Option<&[f64]>, index: usize) -> f64 {
    weights.map_or(1.0, |weights| weights[index])
}

/// The pairs as offsets from a reference point in each frame, one array per
/// coordinate (structure of arrays), for the passes a reweighting method repeats
/// every iteration: squared residuals and weighted moments in loops the compiler
/// can keep in vector registers.
///
/// The references are the coordinate-wise medians of the pairs of positive base
/// weight ([`median_references`]), so that coordinates far from the origin keep
/// their digits: the sums `Σ w e dᵀ` lose about `ε |offset|²` to cancellation
/// when the centroid is subtracted, so the offsets must be of the size of the
/// inliers' spread. The first pair, which the one-pass kernels take (see
/// [`PairMoments`](framereg_core::PairMoments)), would not do here: the very
/// outlier these methods exist to reject may be that pair, and a target typed
/// as 1e9 among points a metre apart then left IRLS jittering at 1e-6 mm,
/// never meeting its tolerance.
#[derive(Debug, Clone)]
pub(crate) struct CentredPairs {
    source_reference: Point3,
    target_reference: Point3,
    /// `p − p_ref`, by coordinate.
    d: [Vec<f64>; 3],
    /// `q − q_ref`, by coordinate.
    e: [Vec<f64>; 3],
}

impl CentredPairs {
    pub(crate) fn new(pairs: &[PointPair], weights: Option<&[f64]>) -> Self {
        let (source_reference, target_reference) = median_references(pairs, weights);
        let column = |f: &dyn Fn(&PointPair) -> f64| pairs.iter().map(f).collect::<Vec<f64>>();
        let (sr, tr) = (source_reference, target_reference);
        Self {
            source_reference,
            target_reference,
            d: [
                column(&|p| p.source.x - sr.x),
                column(&|p| p.source.y - sr.y),
                column(&|p| p.source.z - sr.z),
            ],
            e: [
                column(&|p| p.target.x - tr.x),
                column(&|p| p.target.y - tr.y),
                column(&|p| p.target.z - tr.z),
            ],
        }
    }

    /// `|T pᵢ − qᵢ|²` for every pair into `out` (resized to the pair count).
    pub(crate) fn squared_residuals(&self, model: &Isometry3, out: &mut Vec<f64>) {
        let n = self.d[0].len();
        out.resize(n, 0.0);
        let m = model.rotation.to_rotation_matrix();
        let r = m.matrix();
        // T p − q = R d + (R p_ref + t − q_ref) − e.
        let c = r * self.source_reference.coords + model.translation.vector
            - self.target_reference.coords;
        let [dx, dy, dz] = [&self.d[0][..n], &self.d[1][..n], &self.d[2][..n]];
        let [ex, ey, ez] = [&self.e[0][..n], &self.e[1][..n], &self.e[2][..n]];
        let out = &mut out[..n];
        for i in 0..n {
            let x = r[(0, 0)] * dx[i] + r[(0, 1)] * dy[i] + r[(0, 2)] * dz[i] + (c.x - ex[i]);
            let y = r[(1, 0)] * dx[i] + r[(1, 1)] * dy[i] + r[(1, 2)] * dz[i] + (c.y - ey[i]);
            let z = r[(2, 0)] * dx[i] + r[(2, 1)] * dy[i] + r[(2, 2)] * dz[i] + (c.z - ez[i]);
            out[i] = x * x + y * y + z * z;
        }
    }

    /// The weighted least-squares fit (one weight `≥ 0` per pair), or `None` with
    /// fewer than three positive weights or a non-finite result. Two lanes, each
    /// summing every other pair, then added: a fixed order, so the same bits on
    /// every run.
    pub(crate) fn fit(&self, weights: &[f64]) -> Option<RigidFit> {
        let n = self.d[0].len().min(weights.len());
        let positive = weights[..n].iter().filter(|&&w| w > 0.0).count();
        if positive < 3 {
            return None;
        }
        let [dx, dy, dz] = [&self.d[0][..n], &self.d[1][..n], &self.d[2][..n]];
        let [ex, ey, ez] = [&self.e[0][..n], &self.e[1][..n], &self.e[2][..n]];
        let w = &weights[..n];
        // Lanes: w, s(3), t(3), dd, ts(9) = 17 sums.
        let mut acc = [[0.0f64; 2]; 17];
        let pairs_of_two = n / 2;
        for k in 0..pairs_of_two {
            for lane in 0..2 {
                let i = 2 * k + lane;
                accumulate(
                    &mut acc,
                    lane,
                    w[i],
                    [dx[i], dy[i], dz[i]],
                    [ex[i], ey[i], ez[i]],
                );
            }
        }
        if n % 2 == 1 {
            let i = n - 1;
            accumulate(
                &mut acc,
                0,
                w[i],
                [dx[i], dy[i], dz[i]],
                [ex[i], ey[i], ez[i]],
            );
        }
        let total: Vec<f64> = acc.iter().map(|lanes| lanes[0] + lanes[1]).collect();
        let moments = CrossMoments {
            source_reference: self.source_reference,
            target_reference: self.target_reference,
            weight_sum: total[0],
            sum_source: Vector3::new(total[1], total[2], total[3]),
            sum_target: Vector3::new(total[4], total[5], total[6]),
            sum_target_source: Matrix3::from_row_slice(&total[8..17]),
            sum_source_squared_norm: total[7],
        };
        let fit = fit_cross_moments(&moments);
        fit.is_finite().then_some(fit)
    }
}

/// The coordinate-wise medians of the source and of the target points of the
/// pairs of positive base weight (the upper median of an even count), or the
/// origin when none counts. Fewer than half of the pairs lying anywhere cannot
/// move the medians out of the range of the others, and a reference needs no
/// more than that: any point among the inliers keeps their digits. (Six
/// selections over every pair: 4–7 % of IRLS at 1000 pairs, `reweighting`
/// group of `benches/robust.rs`. An evenly spaced sample of 65 pairs was
/// cheaper, but a blunder on every tenth row of 650 would have been all of it.)
pub(crate) fn median_references(pairs: &[PointPair], weights: Option<&[f64]>) -> (Point3, Point3) {
    let (sources, targets): (Vec<Point3>, Vec<Point3>) = pairs
        .iter()
        .enumerate()
        .filter(|&(i, _)| base_weight(weights, i) > 0.0)
        .map(|(_, pair)| (pair.source, pair.target))
        .unzip();
    match (coordinate_median(&sources), coordinate_median(&targets)) {
        (Some(source), Some(target)) => (source, target),
        _ => (Point3::origin(), Point3::origin()),
    }
}

/// Adds one pair (offsets `d`, `e`, weight `w`) to lane `lane` of the 17 sums of
/// [`CentredPairs::fit`]: `w`, `w d`, `w e`, `w |d|²`, `w e dᵀ` (row-major).
#[inline(always)]
fn accumulate(acc: &mut [[f64; 2]; 17], lane: usize, w: f64, d: [f64; 3], e: [f64; 3]) {
    let wd = [w * d[0], w * d[1], w * d[2]];
    acc[0][lane] += w;
    for k in 0..3 {
        acc[1 + k][lane] += wd[k];
        acc[4 + k][lane] += w * e[k];
    }
    acc[7][lane] += wd[0] * d[0] + wd[1] * d[1] + wd[2] * d[2];
    for r in 0..3 {
        for c in 0..3 {
            acc[8 + 3 * r + c][lane] += e[r] * wd[c];
        }
    }
}
