//! The paper's metric: command each evaluation site through a registration
//! and measure where the tool went.
//!
//! At each site, the translation error is the L2 norm between the target and
//! the measured tool position (mm), the rotation error the angle of
//! `R_measured R_targetᵀ` (degrees); a case is summarised by the mean and the
//! (sample) standard deviation over the sites (PAPER.md, Table I).

use serde::{Deserialize, Serialize};

use framereg_core::Isometry3;
use rand::Rng;

use crate::acquisition::mocap::MotionCapture;
use crate::cell::SimulatedRobot;
use crate::error::SimError;
use crate::scenario::SiteRecord;

/// The error at one site.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SiteError {
    /// The site's index, 1-based.
    pub index: usize,
    /// The target's distance from the world origin, mm.
    pub distance_mm: f64,
    /// Translation error, mm.
    pub translation_mm: f64,
    /// Rotation error, degrees.
    pub rotation_deg: f64,
}

/// Mean and standard deviation of a case's site errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CaseSummary {
    /// Mean translation error, mm.
    pub translation_mean_mm: f64,
    /// Standard deviation of the translation error, mm.
    pub translation_std_mm: f64,
    /// Mean rotation error, degrees.
    pub rotation_mean_deg: f64,
    /// Standard deviation of the rotation error, degrees.
    pub rotation_std_deg: f64,
}

fn error_between(index: usize, target: &Isometry3, measured: &Isometry3) -> SiteError {
    SiteError {
        index,
        distance_mm: target.translation.vector.norm(),
        translation_mm: (measured.translation.vector - target.translation.vector).norm(),
        rotation_deg: (measured.rotation * target.rotation.inverse())
            .angle()
            .to_degrees(),
    }
}

/// The paper's procedure: each target (world frame) is commanded to the robot
/// as `estimate⁻¹ · target`, the robot plans it with its nominal model, and
/// the motion capture measures the true tool pose.
///
/// ```
/// use framereg_sim::acquisition::mocap::MotionCapture;
/// use framereg_sim::evaluate::{command_sites, summarise};
/// use framereg_sim::paper::PaperCell;
/// use rand::SeedableRng;
///
/// let cell = PaperCell::build(framereg_sim::paper::DEFAULT_SEED)?;
/// let r2 = &cell.robots[1];
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
/// // Even the true registration leaves the robot's own calibration error.
/// let errors = command_sites(r2, &r2.world_from_robot, &cell.site_targets, &MotionCapture::PAPER, &mut rng)?;
/// assert!(summarise(&errors).translation_mean_mm > 0.5);
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// A site that the registration sends out of reach.
pub fn command_sites<R: Rng + ?Sized>(
    robot: &SimulatedRobot,
    world_from_robot_estimate: &Isometry3,
    targets: &[Isometry3],
    mocap: &MotionCapture,
    rng: &mut R,
) -> Result<Vec<SiteError>, SimError> {
    let robot_from_world = world_from_robot_estimate.inverse();
    targets
        .iter()
        .enumerate()
        .map(|(i, target)| {
            let reached = robot.command(&(robot_from_world * target), rng)?;
            Ok(error_between(i + 1, target, &mocap.measure(&reached, rng)))
        })
        .collect()
}

/// The same metric from a data set's site records: the registration says the
/// tool is at `estimate · commanded_in_robot`, the motion capture saw it at
/// `measured_in_world`.
pub fn record_errors<'a>(
    sites: impl IntoIterator<Item = &'a SiteRecord>,
    world_from_robot_estimate: &Isometry3,
) -> Vec<SiteError> {
    sites
        .into_iter()
        .map(|site| {
            let predicted = world_from_robot_estimate * site.commanded_in_robot;
            let mut error = error_between(site.index, &predicted, &site.measured_in_world);
            error.distance_mm = site.target_in_world.translation.vector.norm();
            error
        })
        .collect()
}

/// Mean and sample standard deviation (0 for fewer than two sites).
pub fn summarise(errors: &[SiteError]) -> CaseSummary {
    let stats = |values: Vec<f64>| {
        let n = values.len() as f64;
        if values.is_empty() {
            return (0.0, 0.0);
        }
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        (mean, var.sqrt())
    };
    let (translation_mean_mm, translation_std_mm) =
        stats(errors.iter().map(|e| e.translation_mm).collect());
    let (rotation_mean_deg, rotation_std_deg) =
        stats(errors.iter().map(|e| e.rotation_deg).collect());
    CaseSummary {
        translation_mean_mm,
        translation_std_mm,
        rotation_mean_deg,
        rotation_std_deg,
    }
}
