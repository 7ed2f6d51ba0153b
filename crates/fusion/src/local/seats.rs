//! Seat re-centring (the paper's Tables II–III): local corrections anchored at
//! verification seats.
//!
//! A seat is a collared fixture at a known (nominal) world pose `Nₛ`. Seated
//! under force control, the robot reports its own pose `Pₛ` (robot frame). With
//! the global registration `T`, the seat's **self-reported error** is the gap
//! between `T Pₛ` and `Nₛ` — what the paper tabulates against motion capture. The
//! same pair `(Pₛ, Nₛ)` is also registration data: a local registration anchored
//! at the seat that is exact there,
//!
//! ```text
//! Pose anchor:      Tₛ = Nₛ Pₛ⁻¹                       (all six degrees of freedom)
//! Position anchor:  Tₛ = (R, pₙ − s R pₚ)               (the global rotation R kept,
//!                                                        the translation re-centred)
//! ```
//!
//! (`pₙ`, `pₚ` the positions of `Nₛ` and `Pₛ`, `s` the global scale.) The pose
//! anchor also corrects orientation but trusts the seated orientation, whose error
//! (the paper's 0.4–1°) becomes a position error growing with the distance from the
//! seat; the position anchor only re-centres, which is the paper's
//! "re-centering". A query is served by the nearest seat (in the source frame, by
//! distance to `pₚ`) or by the partition-of-unity blend of
//! [`blend`](super::blend).

use framereg_core::metrics::rotation_angle;
use framereg_core::{Isometry3, Mapping, Point3, Translation3};
use serde::{Deserialize, Serialize};

use super::blend::{Anchor, AnchoredMaps, QueryMode, median_neighbour_distance};
use crate::average::Sample;
use crate::error::FusionError;

/// One verification seat: where it is, and where the robot says it is when seated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Seat {
    /// A label for reports (e.g. `"seat 3"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The seat's nominal pose in the target (world) frame, `Nₛ`.
    #[serde(deserialize_with = "crate::strict_isometry::deserialize")]
    pub nominal_in_target: Isometry3,
    /// The pose the robot reports when seated, source (robot) frame, `Pₛ`.
    #[serde(deserialize_with = "crate::strict_isometry::deserialize")]
    pub reported_in_source: Isometry3,
}

impl Seat {
    /// A seat from its nominal world pose and the robot's seated report.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_fusion::local::Seat;
    /// let seat = Seat::new(Isometry3::translation(50.0, -400.0, 10.0), Isometry3::translation(-450.0, -800.0, 10.0));
    /// assert!(seat.name.is_none());
    /// ```
    pub fn new(nominal_in_target: Isometry3, reported_in_source: Isometry3) -> Self {
        Self {
            name: None,
            nominal_in_target,
            reported_in_source,
        }
    }

    /// The same seat with a label.
    #[must_use]
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }
}

/// How much of the seat's pose a seat anchor takes over.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename_all = "kebab-case")]
pub enum SeatAnchor {
    /// Re-centre the translation, keep the global rotation (the default).
    #[default]
    Position,
    /// Take the full seat pose: `Tₛ = Nₛ Pₛ⁻¹`.
    Pose,
}

/// The gap between a seat's nominal pose and the global registration's image of
/// the seated pose (the paper's self-reported registration error).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatError {
    /// `‖T pₚ − pₙ‖`, the caller's length unit.
    pub translation: f64,
    /// The angle between `T Pₛ` and `Nₛ`, radians.
    pub rotation: f64,
    /// The seat's distance from the target origin, `‖pₙ‖` (the paper's
    /// "world dist").
    pub distance_from_origin: f64,
}

/// Settings of [`SeatCorrections::new`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatConfig {
    /// Position or full-pose anchors (default: position).
    pub anchor: SeatAnchor,
    /// How [`Mapping`] answers (default: nearest seat).
    pub mode: QueryMode,
    /// Blend bandwidth relative to the median distance between neighbouring seats
    /// (default 0.5).
    pub relative_bandwidth: f64,
}

impl SeatConfig {
    /// Position anchors, nearest-seat queries, bandwidth 0.5 × seat spacing.
    ///
    /// ```
    /// use framereg_fusion::local::{QueryMode, SeatAnchor, SeatConfig};
    /// let config = SeatConfig::new().with_anchor(SeatAnchor::Pose).with_mode(QueryMode::Blended);
    /// assert_eq!(config.relative_bandwidth, 0.5);
    /// ```
    pub fn new() -> Self {
        Self {
            anchor: SeatAnchor::Position,
            mode: QueryMode::Nearest,
            relative_bandwidth: 0.5,
        }
    }

    /// The same with another anchor kind.
    #[must_use]
    pub fn with_anchor(mut self, anchor: SeatAnchor) -> Self {
        self.anchor = anchor;
        self
    }

    /// The same with another query mode.
    #[must_use]
    pub fn with_mode(mut self, mode: QueryMode) -> Self {
        self.mode = mode;
        self
    }

    /// The same with another relative bandwidth.
    #[must_use]
    pub fn with_relative_bandwidth(mut self, relative_bandwidth: f64) -> Self {
        self.relative_bandwidth = relative_bandwidth;
        self
    }
}

impl Default for SeatConfig {
    fn default() -> Self {
        Self::new()
    }
}

/// A global registration re-centred at verification seats.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatCorrections {
    /// The global registration the seats correct.
    #[serde(with = "crate::average::sample_file::quaternion_layout")]
    pub global: Sample,
    /// The seats, in input order.
    pub seats: Vec<Seat>,
    /// Each seat's self-reported error under the global registration.
    pub errors: Vec<SeatError>,
    /// The anchor kind used.
    pub anchor: SeatAnchor,
    /// The seat-anchored local registrations.
    pub maps: AnchoredMaps,
}

impl SeatCorrections {
    /// Local corrections of `global` anchored at `seats`.
    ///
    /// # Errors
    /// [`FusionError::Empty`] without seats; [`FusionError::NonFinite`] naming a
    /// seat with a NaN; [`FusionError::InvalidParameter`] for a bad bandwidth or a
    /// global registration with a non-positive scale.
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3, Vector3};
    /// use framereg_fusion::local::{Seat, SeatConfig, SeatCorrections};
    /// let global = Isometry3::translation(500.0, 400.0, 0.0);
    /// // The robot's real base sits 3 mm further in x than the registration says.
    /// let truth = Isometry3::translation(503.0, 400.0, 0.0);
    /// let seats: Vec<Seat> = [[50.0, -400.0, 10.0], [1175.0, 425.0, 10.0]]
    ///     .iter()
    ///     .map(|&p| {
    ///         let nominal = Isometry3::translation(p[0], p[1], p[2]);
    ///         Seat::new(nominal, truth.inverse() * nominal)
    ///     })
    ///     .collect();
    /// let corrected = SeatCorrections::new(global, &seats, &SeatConfig::new())?;
    /// assert!((corrected.errors[0].translation - 3.0).abs() < 1e-9);
    /// let robot_point = truth.inverse() * Point3::new(600.0, 0.0, 10.0);
    /// assert!((corrected.map_point(&robot_point) - Point3::new(600.0, 0.0, 10.0)).norm() < 1e-9);
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn new(
        global: impl Into<Sample>,
        seats: &[Seat],
        config: &SeatConfig,
    ) -> Result<Self, FusionError> {
        let global = global.into();
        if seats.is_empty() {
            return Err(FusionError::empty("seats"));
        }
        if !(global.scale.is_finite() && global.scale > 0.0) {
            return Err(FusionError::invalid_parameter(
                "scale",
                "the global scale must be finite and > 0",
            ));
        }
        let mut anchors = Vec::with_capacity(seats.len());
        let mut errors = Vec::with_capacity(seats.len());
        let t = global.target_from_source;
        let s = global.scale;
        for (index, seat) in seats.iter().enumerate() {
            let finite = [seat.nominal_in_target, seat.reported_in_source]
                .iter()
                .all(|p| {
                    p.translation
                        .vector
                        .iter()
                        .chain(p.rotation.coords.iter())
                        .all(|c| c.is_finite())
                });
            if !finite {
                return Err(FusionError::non_finite("seat", index));
            }
            let reported = seat.reported_in_source.translation.vector;
            let nominal = seat.nominal_in_target.translation.vector;
            let mapped = t.rotation * (reported * s) + t.translation.vector;
            let mapped_rotation = t.rotation * seat.reported_in_source.rotation;
            errors.push(SeatError {
                translation: (mapped - nominal).norm(),
                rotation: rotation_angle(
                    &(mapped_rotation.inverse() * seat.nominal_in_target.rotation),
                ),
                distance_from_origin: nominal.norm(),
            });
            let rotation = match config.anchor {
                SeatAnchor::Position => t.rotation,
                SeatAnchor::Pose => {
                    seat.nominal_in_target.rotation * seat.reported_in_source.rotation.inverse()
                }
            };
            let translation = nominal - rotation * (reported * s);
            let local = Isometry3::from_parts(Translation3::from(translation), rotation);
            anchors.push(Anchor::new(Point3::from(reported), local).with_scale(s));
        }
        if !(config.relative_bandwidth.is_finite() && config.relative_bandwidth > 0.0) {
            return Err(FusionError::invalid_parameter(
                "relative-bandwidth",
                format!("must be finite and > 0, got {}", config.relative_bandwidth),
            ));
        }
        let spacing = seat_spacing(&anchors);
        let maps = AnchoredMaps::new(anchors, config.relative_bandwidth * spacing, config.mode)?;
        Ok(Self {
            global,
            seats: seats.to_vec(),
            errors,
            anchor: config.anchor,
            maps,
        })
    }

    /// The same corrections answering in another mode.
    #[must_use]
    pub fn with_mode(mut self, mode: QueryMode) -> Self {
        self.maps = self.maps.with_mode(mode);
        self
    }

    /// The seat serving `point_in_source` in nearest mode.
    pub fn seat_of(&self, point_in_source: &Point3) -> usize {
        self.maps.nearest(point_in_source)
    }
}

impl Mapping for SeatCorrections {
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

/// Median distance between neighbouring seats (1 for a single seat).
fn seat_spacing(anchors: &[Anchor]) -> f64 {
    let centers: Vec<Point3> = anchors.iter().map(|a| a.center).collect();
    median_neighbour_distance(&centers).unwrap_or(1.0)
}
