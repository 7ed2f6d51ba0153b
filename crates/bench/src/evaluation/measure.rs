//! The paper's test method at one site (PAPER.md, "The experiment"): command
//! the robot to a world pose through a registration, measure where the tool
//! went, and take the translation error (L2, the data's unit) and the
//! rotation error (geodesic angle, degrees).
//!
//! Two ways to measure, and a study says which it used:
//!
//! - [`Measurement::Commanded`], on a simulated cell (the built-in `paper`
//!   scenario): the pose is mapped into the robot frame through the
//!   registration's inverse (the paper's Eq. 13), the simulated controller
//!   plans it with its nominal model, the true arm goes where its own
//!   kinematics put it, and the motion capture measures that. This is the
//!   paper's procedure, error sources and all.
//! - [`Measurement::Recorded`], on a data set read from files: the sites hold
//!   the pose the robot was commanded (through the true registration) and
//!   where the motion capture saw the tool. A registration `H` says the tool
//!   was at `H · commanded`; the error is the gap to the measurement. To first
//!   order in the registration error this is the commanded error of the same
//!   `H`: both are `δH · p + e(p)`, the registration's error at the site plus
//!   the arm's own.

use framereg_core::{Isometry3, Mapping, UnitQuaternion, Vector3};
use framereg_sim::paper::PaperCell;
use framereg_sim::scenario::{Scenario, SiteRecord, VerificationRecord};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// How the sites were measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Measurement {
    /// The simulated robot commanded through the registration and measured by
    /// the simulated motion capture.
    Commanded,
    /// The registration applied to the recorded commands, against the
    /// recorded measurements.
    Recorded,
}

/// The error of a registration at one evaluation site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SiteError {
    /// The site's index, 1-based.
    pub site: usize,
    /// The site's distance from the world origin, the data's unit.
    pub distance: f64,
    /// The site orientation's angle from the tool-down orientation in which
    /// every registration point was taken (a 180° roll), degrees: the
    /// "rotation distance" the rotation error is correlated with.
    pub rotation_distance_deg: f64,
    /// `‖p_measured − p_target‖`, the data's unit.
    pub translation_error: f64,
    /// The angle of `R_measured R_targetᵀ`, degrees.
    pub rotation_error_deg: f64,
}

/// One verification seat (Tables II–III): what the robot reports under the
/// registration, beside what the reference system measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SeatCheck {
    /// The seat's index, 1-based.
    pub seat: usize,
    /// The seat's distance from the world origin.
    pub distance: f64,
    /// The self-reported translation error: the registration applied to the
    /// pose the seated robot reports, against the seat's nominal pose.
    pub reported_translation_error: f64,
    /// The self-reported rotation error, degrees.
    pub reported_rotation_error_deg: f64,
    /// The reference measurement: the robot commanded to the seat through the
    /// registration, measured by the motion capture (only on a simulated cell).
    pub measured_translation_error: Option<f64>,
    /// The same for the rotation, degrees.
    pub measured_rotation_error_deg: Option<f64>,
}

fn tool_down() -> UnitQuaternion {
    UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
}

fn error_at(site: usize, target: &Isometry3, measured: &Isometry3) -> SiteError {
    SiteError {
        site,
        distance: target.translation.vector.norm(),
        rotation_distance_deg: tool_down().angle_to(&target.rotation).to_degrees(),
        translation_error: (measured.translation.vector - target.translation.vector).norm(),
        rotation_error_deg: measured.rotation.angle_to(&target.rotation).to_degrees(),
    }
}

/// A site's or seat's error is a finite number or the reason there is none.
fn finite(error: SiteError) -> Result<SiteError, String> {
    if error.translation_error.is_finite() && error.rotation_error_deg.is_finite() {
        Ok(error)
    } else {
        Err(format!(
            "the registration gives a non-finite pose at site {}",
            error.site
        ))
    }
}

/// The recorded errors of `mapping` at `sites`.
pub(crate) fn recorded_sites(
    sites: &[&SiteRecord],
    mapping: &dyn Mapping,
) -> Result<Vec<SiteError>, String> {
    sites
        .iter()
        .map(|site| {
            let predicted = mapping.map_pose(&site.commanded_in_robot);
            let mut error = error_at(site.index, &site.measured_in_world, &predicted);
            error.distance = site.target_in_world.translation.vector.norm();
            error.rotation_distance_deg = tool_down()
                .angle_to(&site.target_in_world.rotation)
                .to_degrees();
            finite(error)
        })
        .collect()
}

/// The commanded errors of `mapping` at the cell's sites, for robot `robot`
/// of `cell` (its index).
pub(crate) fn commanded_sites(
    cell: &PaperCell,
    robot: usize,
    mapping: &dyn Mapping,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<SiteError>, String> {
    let arm = &cell.robots[robot];
    cell.site_targets
        .iter()
        .enumerate()
        .map(|(i, target)| {
            let commanded = mapping
                .inverse_map_pose(target)
                .ok_or_else(|| format!("the registration cannot be inverted at site {}", i + 1))?;
            let reached = arm
                .command(&commanded, rng)
                .map_err(|e| format!("site {}: {e}", i + 1))?;
            finite(error_at(i + 1, target, &cell.mocap.measure(&reached, rng)))
        })
        .collect()
}

/// The verification seats of one robot under `mapping`; the reference
/// measurement when a cell is at hand.
pub(crate) fn seat_checks(
    seats: &[&VerificationRecord],
    mapping: &dyn Mapping,
    cell: Option<(&PaperCell, usize, &mut ChaCha8Rng)>,
) -> Vec<SeatCheck> {
    let mut cell = cell;
    seats
        .iter()
        .map(|seat| {
            let nominal = &seat.nominal_in_world;
            let reported = error_at(
                seat.index,
                nominal,
                &mapping.map_pose(&seat.reported_in_robot),
            );
            let measured = cell.as_mut().and_then(|(cell, robot, rng)| {
                let commanded = mapping.inverse_map_pose(nominal)?;
                let reached = cell.robots[*robot].command(&commanded, *rng).ok()?;
                Some(error_at(
                    seat.index,
                    nominal,
                    &cell.mocap.measure(&reached, *rng),
                ))
            });
            SeatCheck {
                seat: seat.index,
                distance: nominal.translation.vector.norm(),
                reported_translation_error: reported.translation_error,
                reported_rotation_error_deg: reported.rotation_error_deg,
                measured_translation_error: measured.map(|m| m.translation_error),
                measured_rotation_error_deg: measured.map(|m| m.rotation_error_deg),
            }
        })
        .collect()
}

/// The sites of robot `robot` in `scenario`, in index order.
pub(crate) fn sites_of<'a>(scenario: &'a Scenario, robot: &str) -> Vec<&'a SiteRecord> {
    let mut sites: Vec<&SiteRecord> = scenario.sites.iter().filter(|s| s.robot == robot).collect();
    sites.sort_by_key(|s| s.index);
    sites
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_fusion::average::AffineMap;

    #[test]
    fn the_true_registration_leaves_only_the_arms_own_error_when_recorded() {
        let scenario = framereg_sim::paper::scenario(framereg_sim::paper::DEFAULT_SEED).unwrap();
        let truth = scenario.robot("r2").unwrap().world_from_robot;
        let mapping = AffineMap::new(truth.to_homogeneous());
        let sites = sites_of(&scenario, "r2");
        let errors = recorded_sites(&sites, &mapping).unwrap();
        assert_eq!(errors.len(), 32);
        for (error, site) in errors.iter().zip(&sites) {
            // Through the truth, H · commanded is the target itself.
            let expected = (site.measured_in_world.translation.vector
                - site.target_in_world.translation.vector)
                .norm();
            assert!((error.translation_error - expected).abs() < 1e-9);
            // The angle from tool-down: the site's tilt and its turn about the tool axis.
            assert!((0.0..=180.0).contains(&error.rotation_distance_deg));
        }
    }
}
