//! [`LocalRegistrations`]: one registration per zone of the work volume, fitted
//! automatically, answering by the nearest zone or by a smooth blend.

use std::str::FromStr;

use framereg_core::{Estimator, Isometry3, Mapping, Point3, PointPair, Problem};
use serde::{Deserialize, Serialize};

use super::blend::{AnchoredMaps, QueryMode};
use super::select::{Selection, choose, cross_validate, maps_of};
use super::zones::{SmallZones, Zone, ZoneSettings, fit_zones};
use crate::checked_fit::Checks;
use crate::error::FusionError;
use crate::warning::Warning;

/// How many zones to fit.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum ZoneCount {
    /// Exactly this many k-means clusters (fewer zones if some are merged); at
    /// most the pairs of positive weight over `min_points` (an error beyond).
    Fixed(usize),
    /// Choose among 1..=`max` by cross-validation.
    Auto {
        /// The largest count tried.
        max: usize,
    },
}

impl FromStr for ZoneCount {
    type Err = FusionError;

    /// `"auto"` (up to 32 zones) or a whole number ≥ 1, as `--zones` takes it.
    ///
    /// ```
    /// use framereg_fusion::local::ZoneCount;
    /// assert_eq!("4".parse::<ZoneCount>()?, ZoneCount::Fixed(4));
    /// assert_eq!("auto".parse::<ZoneCount>()?, ZoneCount::Auto { max: 32 });
    /// assert!("0".parse::<ZoneCount>().is_err());
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    fn from_str(text: &str) -> Result<Self, FusionError> {
        let text = text.trim();
        if text.eq_ignore_ascii_case("auto") {
            return Ok(ZoneCount::Auto { max: 32 });
        }
        match text.parse::<usize>() {
            Ok(k) if k >= 1 => Ok(ZoneCount::Fixed(k)),
            _ => Err(FusionError::invalid_parameter(
                "zones",
                format!("`{text}` is not `auto` or a whole number >= 1"),
            )),
        }
    }
}

/// How wide the blend is.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum Bandwidth {
    /// `h = factor ×` the median distance between neighbouring zone centres.
    Relative(f64),
    /// `h` in the source length unit.
    Absolute(f64),
    /// The relative factor chosen by cross-validation among
    /// [`BANDWIDTH_FACTORS`](super::select::BANDWIDTH_FACTORS).
    CrossValidated,
}

/// Settings of [`LocalRegistrations::fit`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocalConfig {
    /// How many zones (default: chosen by cross-validation, up to 32).
    pub zones: ZoneCount,
    /// How the fitted model answers [`Mapping`] queries (default: nearest zone,
    /// the paper's re-centring). Both modes are always available.
    pub mode: QueryMode,
    /// The blend bandwidth (default: cross-validated).
    pub bandwidth: Bandwidth,
    /// Fewest pairs in a zone (default 6; never below the estimator's minimum).
    pub min_points: usize,
    /// What to do with a zone below `min_points` or too degenerate to fit
    /// (default: merge it into its neighbours).
    pub small_zones: SmallZones,
    /// Cross-validation folds (default 5).
    pub folds: usize,
    /// k-means restarts; the run with the lowest inertia is kept (default 3).
    pub kmeans_runs: usize,
}

impl LocalConfig {
    /// The defaults: zones and bandwidth by 5-fold cross-validation, nearest-zone
    /// queries, at least 6 pairs per zone, small zones merged.
    ///
    /// ```
    /// use framereg_fusion::local::{LocalConfig, QueryMode, ZoneCount};
    /// let config = LocalConfig::new().with_zones(ZoneCount::Fixed(4)).with_mode(QueryMode::Blended);
    /// assert_eq!(config.min_points, 6);
    /// ```
    pub fn new() -> Self {
        Self {
            zones: ZoneCount::Auto { max: 32 },
            mode: QueryMode::Nearest,
            bandwidth: Bandwidth::CrossValidated,
            min_points: 6,
            small_zones: SmallZones::Merge,
            folds: 5,
            kmeans_runs: 3,
        }
    }

    /// The same with another zone count.
    #[must_use]
    pub fn with_zones(mut self, zones: ZoneCount) -> Self {
        self.zones = zones;
        self
    }

    /// The same with another query mode.
    #[must_use]
    pub fn with_mode(mut self, mode: QueryMode) -> Self {
        self.mode = mode;
        self
    }

    /// The same with another bandwidth rule.
    #[must_use]
    pub fn with_bandwidth(mut self, bandwidth: Bandwidth) -> Self {
        self.bandwidth = bandwidth;
        self
    }

    /// The same with another minimum zone size.
    #[must_use]
    pub fn with_min_points(mut self, min_points: usize) -> Self {
        self.min_points = min_points;
        self
    }

    /// The same with another policy for small zones.
    #[must_use]
    pub fn with_small_zones(mut self, small_zones: SmallZones) -> Self {
        self.small_zones = small_zones;
        self
    }

    /// The same with another number of folds.
    #[must_use]
    pub fn with_folds(mut self, folds: usize) -> Self {
        self.folds = folds;
        self
    }

    /// The same with another number of k-means restarts.
    #[must_use]
    pub fn with_kmeans_runs(mut self, kmeans_runs: usize) -> Self {
        self.kmeans_runs = kmeans_runs;
        self
    }

    fn validate(&self) -> Result<(), FusionError> {
        match self.zones {
            ZoneCount::Fixed(0) | ZoneCount::Auto { max: 0 } => {
                return Err(FusionError::invalid_parameter("zones", "must be >= 1"));
            }
            _ => {}
        }
        match self.bandwidth {
            Bandwidth::Relative(h) | Bandwidth::Absolute(h) if !(h.is_finite() && h > 0.0) => {
                return Err(FusionError::invalid_parameter(
                    "bandwidth",
                    format!("must be finite and > 0, got {h}"),
                ));
            }
            _ => {}
        }
        if self.folds < 2 {
            return Err(FusionError::invalid_parameter(
                "folds",
                format!("must be >= 2, got {}", self.folds),
            ));
        }
        Ok(())
    }
}

impl Default for LocalConfig {
    fn default() -> Self {
        Self::new()
    }
}

/// Local registrations: the registration points clustered into zones by position,
/// one registration per zone, queried by nearest zone or by a smooth blend (see
/// [`blend`](super::blend) for the formulas).
///
/// Serialises to JSON (zones, bandwidth, mode, the cross-validation scores) and
/// loads back to the same answers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "LocalData", into = "LocalData")]
pub struct LocalRegistrations {
    method: String,
    zones: Vec<Zone>,
    selection: Option<Selection>,
    warnings: Vec<Warning>,
    maps: AnchoredMaps,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LocalData {
    method: String,
    mode: QueryMode,
    bandwidth: f64,
    zones: Vec<Zone>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    selection: Option<Selection>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    warnings: Vec<Warning>,
}

impl TryFrom<LocalData> for LocalRegistrations {
    type Error = FusionError;

    fn try_from(data: LocalData) -> Result<Self, FusionError> {
        let maps = AnchoredMaps::new(
            data.zones.iter().map(Zone::anchor).collect(),
            data.bandwidth,
            data.mode,
        )?;
        Ok(Self {
            method: data.method,
            zones: data.zones,
            selection: data.selection,
            warnings: data.warnings,
            maps,
        })
    }
}

impl From<LocalRegistrations> for LocalData {
    fn from(model: LocalRegistrations) -> Self {
        Self {
            method: model.method,
            mode: model.maps.mode(),
            bandwidth: model.maps.bandwidth(),
            zones: model.zones,
            selection: model.selection,
            warnings: model.warnings,
        }
    }
}

impl LocalRegistrations {
    /// Clusters the problem's pairs into zones by source position (k-means,
    /// seeded by the problem's seed), fits each zone with `estimator`, merges or
    /// refuses zones too small or degenerate to fit, and chooses the zone count and
    /// the blend bandwidth by cross-validation where `config` asks for it.
    ///
    /// Pairs with zero weight are left out; the weights of the others are passed
    /// to each zone's fit.
    ///
    /// # Errors
    /// The problem's own validation error (too few pairs, a NaN and where);
    /// [`FusionError::ZoneUnfit`] when a zone cannot be fitted and may not be
    /// merged (or is the last one); [`FusionError::Clustering`];
    /// [`FusionError::InvalidParameter`] for a bad `config`, or a
    /// [`ZoneCount::Fixed`] above the pairs over `min_points`.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3, PointPair, Problem, Vector3};
    /// use framereg_estimators::Kabsch;
    /// use framereg_fusion::local::{LocalConfig, LocalRegistrations, QueryMode, ZoneCount};
    /// // A robot whose error bends with x: two zones fit it better than one.
    /// let truth = |p: &Point3| Point3::new(p.x, p.y + 1e-5 * p.x * p.x, p.z);
    /// let pairs: Vec<PointPair> = (0..200)
    ///     .map(|i| {
    ///         let p = Point3::new((i % 20) as f64 * 50.0, (i / 20) as f64 * 40.0, ((i * 7) % 11) as f64 * 30.0);
    ///         PointPair::new(p, truth(&p))
    ///     })
    ///     .collect();
    /// let config = LocalConfig::new().with_zones(ZoneCount::Fixed(4)).with_mode(QueryMode::Blended);
    /// let model = LocalRegistrations::fit(&Problem::new(&pairs), &Kabsch::new(), &config)?;
    /// assert_eq!(model.zones().len(), 4);
    /// let query = Point3::new(820.0, 100.0, 50.0);
    /// assert!((model.map_point(&query) - truth(&query)).norm() < 0.5);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn fit(
        problem: &Problem<'_>,
        estimator: &dyn Estimator,
        config: &LocalConfig,
    ) -> Result<Self, FusionError> {
        config.validate()?;
        let min_points = config.min_points.max(estimator.min_pairs());
        problem.validate(estimator.min_pairs())?;
        let (pairs, weights) = positive_pairs(problem);
        let settings = ZoneSettings {
            min_points,
            small_zones: config.small_zones,
            kmeans_runs: config.kmeans_runs,
        };
        let sub = problem.with_pairs(&pairs, weights.as_deref());

        let candidates: Vec<usize> = match config.zones {
            ZoneCount::Fixed(k) => {
                // More zones than the data can give `min_points` each would only be
                // merged away, after a k-means pass whose cost grows with k × n.
                let most = (pairs.len() / min_points).max(1);
                if k > most {
                    return Err(FusionError::invalid_parameter(
                        "zones",
                        format!(
                            "{k} zones of at least {min_points} pairs need {} pairs of positive \
                             weight, and there are {}: ask for at most {most}, or `auto`",
                            k.saturating_mul(min_points),
                            pairs.len()
                        ),
                    ));
                }
                vec![k]
            }
            ZoneCount::Auto { max } => {
                // Each training fold holds (F − 1)/F of the pairs; more zones than
                // that supports would only be merged away.
                let train = pairs.len() * (config.folds - 1) / config.folds;
                let most = (train / min_points).clamp(1, max);
                candidate_counts(most)
            }
        };
        let needs_selection = matches!(config.zones, ZoneCount::Auto { .. })
            || config.bandwidth == Bandwidth::CrossValidated;
        let (zones_wanted, factor, selection) = if needs_selection && pairs.len() >= 2 * min_points
        {
            let scores = cross_validate(
                &sub,
                &pairs,
                weights.as_deref(),
                estimator,
                &candidates,
                config.folds,
                &settings,
            )?;
            let (k, factor) = choose(&scores, config.mode).unwrap_or((candidates[0], 0.5));
            (
                k,
                factor,
                Some(Selection {
                    folds: config.folds,
                    scores,
                    zones: k,
                    bandwidth_factor: factor,
                }),
            )
        } else {
            (candidates[0], 0.5, None)
        };

        let fit = fit_zones(
            &sub,
            &pairs,
            weights.as_deref(),
            estimator,
            zones_wanted,
            &settings,
            Checks::Full,
        )?;
        let maps = match config.bandwidth {
            Bandwidth::Absolute(h) => {
                AnchoredMaps::new(fit.zones.iter().map(Zone::anchor).collect(), h, config.mode)?
            }
            Bandwidth::Relative(f) => maps_of(&fit.zones, f, config.mode)?,
            Bandwidth::CrossValidated => maps_of(&fit.zones, factor, config.mode)?,
        };
        let mut warnings = fit.warnings;
        let top = candidates.last().copied().unwrap_or(1);
        if matches!(config.zones, ZoneCount::Auto { .. })
            && selection.is_some()
            && candidates.len() > 1
            && zones_wanted == top
        {
            warnings.push(Warning::ZoneCountAtTop {
                zones: zones_wanted,
                top,
            });
        }
        Ok(Self {
            method: estimator.name().to_string(),
            zones: fit.zones,
            selection,
            warnings,
            maps,
        })
    }

    /// The same model answering [`Mapping`] queries in another mode.
    #[must_use]
    pub fn with_mode(mut self, mode: QueryMode) -> Self {
        self.maps = self.maps.with_mode(mode);
        self
    }

    /// The same model with another blend bandwidth (source length unit).
    ///
    /// # Errors
    /// [`FusionError::InvalidParameter`] unless finite and positive.
    pub fn with_bandwidth(mut self, bandwidth: f64) -> Result<Self, FusionError> {
        self.maps = self.maps.with_bandwidth(bandwidth)?;
        Ok(self)
    }

    /// The registry name of the estimator the zones were fitted with.
    pub fn method(&self) -> &str {
        &self.method
    }

    /// The zones, in order.
    pub fn zones(&self) -> &[Zone] {
        &self.zones
    }

    /// The mode [`Mapping`] answers in.
    pub fn mode(&self) -> QueryMode {
        self.maps.mode()
    }

    /// The blend bandwidth (source length unit).
    pub fn bandwidth(&self) -> f64 {
        self.maps.bandwidth()
    }

    /// The cross-validation scores, when the zone count or bandwidth was chosen.
    pub fn selection(&self) -> Option<&Selection> {
        self.selection.as_ref()
    }

    /// Zones merged on the way, and similar findings.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// The zones as anchored maps (nearest and blended queries).
    pub fn maps(&self) -> &AnchoredMaps {
        &self.maps
    }

    /// The zone serving `point_in_source` in nearest mode.
    pub fn zone_of(&self, point_in_source: &Point3) -> usize {
        self.maps.nearest(point_in_source)
    }

    /// The point mapped by its nearest zone (the paper's re-centring).
    pub fn map_point_nearest(&self, point_in_source: &Point3) -> Point3 {
        self.maps.map_point_nearest(point_in_source)
    }

    /// The point mapped by the blend of all zones (continuous).
    pub fn map_point_blended(&self, point_in_source: &Point3) -> Point3 {
        self.maps.map_point_blended(point_in_source)
    }

    /// Maps many points in parallel (rayon), in the model's mode.
    pub fn map_points(&self, points_in_source: &[Point3]) -> Vec<Point3> {
        self.maps.map_points(points_in_source)
    }
}

impl Mapping for LocalRegistrations {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        self.maps.map_point(point_in_source)
    }

    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        self.maps.map_pose(pose_in_source)
    }

    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        self.maps.inverse_map_point(point_in_target)
    }

    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        self.maps.inverse_map_pose(pose_in_target)
    }
}

/// The zone counts cross-validation tries up to `most`: every count to 8, then
/// steps of about 20 % (1, …, 8, 10, 12, 15, 18, 22, 27, 32, …), and `most`.
fn candidate_counts(most: usize) -> Vec<usize> {
    let mut counts: Vec<usize> = (1..=most.min(8)).collect();
    let mut k = 8usize;
    while k < most {
        k = ((k as f64 * 1.2).ceil() as usize).min(most);
        counts.push(k);
    }
    counts
}

/// The pairs with positive weight, and their weights.
fn positive_pairs(problem: &Problem<'_>) -> (Vec<PointPair>, Option<Vec<f64>>) {
    match problem.weights() {
        None => (problem.pairs().to_vec(), None),
        Some(weights) => {
            let keep: Vec<usize> = (0..problem.len()).filter(|&i| weights[i] > 0.0).collect();
            (
                keep.iter().map(|&i| problem.pairs()[i]).collect(),
                Some(keep.iter().map(|&i| weights[i]).collect()),
            )
        }
    }
}
