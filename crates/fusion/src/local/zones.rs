//! Zones: clustering the registration points by position (k-means) and fitting
//! one registration per cluster, merging the clusters that are too small or too
//! degenerate to fit.
//!
//! The clustering is linfa-clustering's k-means (k-means++ initialisation, Lloyd
//! iterations, the best of several seeded runs by inertia) on the **source**
//! positions: the queries are source (robot) points, so zones are cells of the
//! source frame. On large sets the Lloyd iterations run on a seeded sample of
//! 2 000 points (or 50 per cluster) and every point is then assigned to its
//! nearest centroid. Each zone is then fitted with any `&dyn Estimator` on its own
//! pairs (and weights), on the cheap path (`crate::checked_fit`: the method's
//! `fit` and the refusals of its `estimate`; the pre-fit diagnostics only where
//! the zone's warnings are kept). A zone with fewer than `min_points` pairs, or
//! one the estimator refuses as degenerate (collinear points, too few pairs), is
//! either merged — its points go to the nearest remaining zone centre and the
//! centres are recomputed — or the whole fit is refused, as the caller chooses.

use framereg_core::{Estimator, Isometry3, Point3, PointPair, Problem, RegistrationError, Vector3};
use linfa::DatasetBase;
use linfa::prelude::*;
use linfa_clustering::KMeans;
use ndarray::Array2;
use rand_xoshiro::Xoshiro256Plus;
use rand_xoshiro::rand_core::SeedableRng;
use serde::{Deserialize, Serialize};

use super::blend::Anchor;
use crate::checked_fit::{Checks, checked_fit};
use crate::error::FusionError;
use crate::points::{rms_spread, seeded_subset};
use crate::warning::Warning;

/// At most this many points (or 50 per cluster) go into the k-means iterations.
const KMEANS_SAMPLE: usize = 2000;

/// One zone of a local registration: its centre, its registration and how well
/// that fits its own points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Zone {
    /// The centroid of the zone's registration points (source frame).
    pub center: Point3,
    /// The zone's registration, rigid part.
    #[serde(deserialize_with = "crate::strict_isometry::deserialize")]
    pub target_from_source: Isometry3,
    /// The zone's scale (1 for rigid estimators).
    pub scale: f64,
    /// Registration points in the zone.
    pub points: usize,
    /// RMS residual of the zone's fit over its own points.
    pub rms: f64,
    /// Largest residual of the zone's fit.
    pub max_residual: f64,
    /// RMS distance of the zone's points from its centre (its size).
    pub rms_spread: f64,
    /// The estimator's warnings for this zone, naming pairs by their index in
    /// the whole input.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<framereg_core::Warning>,
}

impl Zone {
    /// The zone as an [`Anchor`] for queries.
    pub fn anchor(&self) -> Anchor {
        Anchor::new(self.center, self.target_from_source).with_scale(self.scale)
    }
}

/// What to do with a zone that is too small or too degenerate to fit.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum SmallZones {
    /// Give its points to the nearest other zone (with a warning).
    #[default]
    Merge,
    /// Refuse the fit with [`FusionError::ZoneUnfit`].
    Refuse,
}

/// The settings [`fit_zones`] needs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ZoneSettings {
    pub min_points: usize,
    pub small_zones: SmallZones,
    pub kmeans_runs: usize,
}

/// Fitted zones and what happened on the way.
#[derive(Debug, Clone)]
pub(crate) struct ZoneFit {
    pub zones: Vec<Zone>,
    pub warnings: Vec<Warning>,
}

/// Clusters `pairs` into (at most) `k` zones by source position and fits each,
/// with the estimator's warnings for each zone under `Checks::Full` (none
/// under `Checks::Refusals`, the cross-validation folds).
///
/// `pairs` and `weights` must already be validated and free of zero weights.
pub(crate) fn fit_zones(
    problem: &Problem<'_>,
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    estimator: &dyn Estimator,
    k: usize,
    settings: &ZoneSettings,
    checks: Checks,
) -> Result<ZoneFit, FusionError> {
    let n = pairs.len();
    let k = k.clamp(1, n.max(1));
    let mut labels = cluster(pairs, k, settings.kmeans_runs, problem.seed())?;
    let mut active = vec![true; k];
    let mut warnings = Vec::new();
    let mut fitted: Vec<Option<Zone>> = vec![None; k];

    loop {
        let (centers, counts) = centers_and_counts(pairs, &labels, k);
        for zone in 0..k {
            if active[zone] && counts[zone] == 0 {
                active[zone] = false;
            }
        }
        // The smallest zone below the minimum goes first.
        let small = (0..k)
            .filter(|&z| active[z] && counts[z] < settings.min_points)
            .min_by_key(|&z| counts[z]);
        if let Some(zone) = small {
            let error = RegistrationError::TooFewPairs {
                required: settings.min_points,
                got: counts[zone],
            };
            merge_or_refuse(
                zone,
                counts[zone],
                error,
                settings,
                &mut active,
                &mut labels,
                pairs,
                &centers,
                &mut warnings,
            )?;
            fitted.iter_mut().for_each(|f| *f = None);
            continue;
        }
        let mut failure = None;
        for zone in (0..k).filter(|&z| active[z]) {
            if fitted[zone].is_some() {
                continue;
            }
            match fit_one(
                problem,
                pairs,
                weights,
                &labels,
                zone,
                centers[zone],
                estimator,
                checks,
            ) {
                Ok(fit) => fitted[zone] = Some(fit),
                Err(error) if is_mergeable(&error) => {
                    failure = Some((zone, counts[zone], error));
                    break;
                }
                Err(error) => return Err(FusionError::Registration(error)),
            }
        }
        match failure {
            Some((zone, points, error)) => {
                merge_or_refuse(
                    zone,
                    points,
                    error,
                    settings,
                    &mut active,
                    &mut labels,
                    pairs,
                    &centers,
                    &mut warnings,
                )?;
                fitted.iter_mut().for_each(|f| *f = None);
            }
            None => break,
        }
    }
    let zones = fitted
        .into_iter()
        .zip(&active)
        .filter(|(_, a)| **a)
        .filter_map(|(z, _)| z)
        .collect();
    Ok(ZoneFit { zones, warnings })
}

/// k-means labels of the source points (all zero for k = 1).
fn cluster(
    pairs: &[PointPair],
    k: usize,
    runs: usize,
    seed: u64,
) -> Result<Vec<usize>, FusionError> {
    if k == 1 {
        return Ok(vec![0; pairs.len()]);
    }
    let data = Array2::from_shape_fn((pairs.len(), 3), |(i, j)| pairs[i].source[j]);
    let spread = rms_spread(pairs.iter().map(|p| p.source));
    // Lloyd's iterations on a seeded sample of the points (k-means centroids of a
    // few thousand points in 3-D are as good as of all of them), then every point
    // assigned to its nearest centroid.
    let chosen = seeded_subset(pairs.len(), KMEANS_SAMPLE.max(50 * k), seed);
    let sample = Array2::from_shape_fn((chosen.len(), 3), |(i, j)| pairs[chosen[i]].source[j]);
    let model = KMeans::params_with_rng(k, Xoshiro256Plus::seed_from_u64(seed))
        .n_runs(runs.max(1))
        .tolerance((1e-6 * spread).max(f64::MIN_POSITIVE))
        .max_n_iterations(200)
        .fit(&DatasetBase::from(sample))
        .map_err(|e| FusionError::Clustering {
            reason: e.to_string(),
        })?;
    Ok(model.predict(&data).to_vec())
}

fn centers_and_counts(
    pairs: &[PointPair],
    labels: &[usize],
    k: usize,
) -> (Vec<Point3>, Vec<usize>) {
    let mut sums = vec![Vector3::zeros(); k];
    let mut counts = vec![0usize; k];
    for (pair, &label) in pairs.iter().zip(labels) {
        sums[label] += pair.source.coords;
        counts[label] += 1;
    }
    let centers = sums
        .iter()
        .zip(&counts)
        .map(|(s, &c)| Point3::from(s / c.max(1) as f64))
        .collect();
    (centers, counts)
}

fn is_mergeable(error: &RegistrationError) -> bool {
    matches!(
        error,
        RegistrationError::TooFewPairs { .. }
            | RegistrationError::Degenerate { .. }
            | RegistrationError::AllWeightsZero { .. }
            | RegistrationError::NoConsensus { .. }
    )
}

#[allow(clippy::too_many_arguments)]
fn merge_or_refuse(
    zone: usize,
    points: usize,
    error: RegistrationError,
    settings: &ZoneSettings,
    active: &mut [bool],
    labels: &mut [usize],
    pairs: &[PointPair],
    centers: &[Point3],
    warnings: &mut Vec<Warning>,
) -> Result<(), FusionError> {
    let others: Vec<usize> = (0..active.len())
        .filter(|&z| active[z] && z != zone)
        .collect();
    if settings.small_zones == SmallZones::Refuse || others.is_empty() {
        return Err(FusionError::ZoneUnfit {
            zone,
            points,
            source: error,
        });
    }
    active[zone] = false;
    for (pair, label) in pairs.iter().zip(labels.iter_mut()) {
        if *label == zone {
            *label = *others
                .iter()
                .min_by(|&&a, &&b| {
                    (pair.source - centers[a])
                        .norm_squared()
                        .total_cmp(&(pair.source - centers[b]).norm_squared())
                })
                .expect("others is not empty");
        }
    }
    warnings.push(Warning::ZoneMerged {
        zone,
        points,
        reason: error.to_string(),
    });
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn fit_one(
    problem: &Problem<'_>,
    pairs: &[PointPair],
    weights: Option<&[f64]>,
    labels: &[usize],
    zone: usize,
    center: Point3,
    estimator: &dyn Estimator,
    checks: Checks,
) -> Result<Zone, RegistrationError> {
    let members: Vec<usize> = (0..pairs.len()).filter(|&i| labels[i] == zone).collect();
    let zone_pairs: Vec<PointPair> = members.iter().map(|&i| pairs[i]).collect();
    let zone_weights: Option<Vec<f64>> = weights.map(|w| members.iter().map(|&i| w[i]).collect());
    let sub = problem.with_pairs(&zone_pairs, zone_weights.as_deref());
    let fit = checked_fit(estimator, &sub, checks)?;
    Ok(Zone {
        center,
        target_from_source: fit.target_from_source,
        scale: fit.scale,
        points: zone_pairs.len(),
        rms: fit.rms,
        max_residual: fit.max_residual,
        rms_spread: rms_spread(zone_pairs.iter().map(|p| p.source)),
        // Told in the input's pair indices, not the zone's.
        warnings: fit
            .warnings
            .into_iter()
            .map(|warning| warning.with_pairs_renumbered(|i| members[i]))
            .collect(),
    })
}
