//! The scenarios by name, for the command line and the data sets.

use crate::cells;
use crate::error::SimError;
use crate::laser_tracker;
use crate::paper;
use crate::scenario::Scenario;
use crate::variants;

/// A scenario's name, default seed and one-line summary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ScenarioInfo {
    /// The name (`"paper"`).
    pub name: &'static str,
    /// The seed of the committed data set.
    pub default_seed: u64,
    /// What it is.
    pub summary: &'static str,
}

/// Every scenario.
pub const SCENARIOS: [ScenarioInfo; 7] = [
    ScenarioInfo {
        name: "paper",
        default_seed: paper::DEFAULT_SEED,
        summary: "the NIST two-arm cell: R1 (7-DoF) and R2 (6-DoF), Short Hand, Long Hand and \
                  CoP registrations, 32 sites by motion capture, the six verification seats",
    },
    ScenarioInfo {
        name: "many-points",
        default_seed: paper::DEFAULT_SEED,
        summary: "the paper cell plus a grid of seats over the work volume, inserted under \
                  force control (least squares, local registrations)",
    },
    ScenarioInfo {
        name: "outliers",
        default_seed: paper::DEFAULT_SEED,
        summary: "many-points with one mis-docked seat and one pendant typo per robot",
    },
    ScenarioInfo {
        name: "dense-grid",
        default_seed: paper::DEFAULT_SEED,
        summary: "the paper cell with a grid of sites 100 mm apart instead of 32 random ones",
    },
    ScenarioInfo {
        name: "second-cell",
        default_seed: paper::DEFAULT_SEED,
        summary: "a second two-arm cell: bases at (450, 450) mm, R2 turned -120 deg, \
                  triangles along world X and Y, the plate and seats elsewhere",
    },
    ScenarioInfo {
        name: "planar-floor",
        default_seed: paper::DEFAULT_SEED,
        summary: "a floor-mounted UR10e and eight floor markers at one height \
                  (planar registration; z up)",
    },
    ScenarioInfo {
        name: "laser-tracker-m",
        default_seed: paper::DEFAULT_SEED,
        summary: "a robot-calibration cell in metres: both arms, 60 stations and 32 sites \
                  measured by a laser tracker (AT960 class)",
    },
];

/// Generates the scenario `name` for `seed`.
///
/// ```
/// let scenario = framereg_sim::scenarios::generate("paper", 3)?;
/// assert_eq!(scenario.seed, 3);
/// assert!(framereg_sim::scenarios::generate("nope", 3).is_err());
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
///
/// # Errors
/// [`SimError::UnknownScenario`] naming the known ones, or whatever the
/// generator fails with.
pub fn generate(name: &str, seed: u64) -> Result<Scenario, SimError> {
    match name {
        "paper" => paper::scenario(seed),
        "many-points" => variants::many_points(seed),
        "outliers" => variants::outliers(seed),
        "dense-grid" => variants::dense_grid(seed),
        "second-cell" => cells::second_cell(seed),
        "planar-floor" => cells::planar_floor(seed),
        "laser-tracker-m" => laser_tracker::laser_tracker_m(seed),
        _ => Err(SimError::UnknownScenario {
            name: name.to_string(),
            known: SCENARIOS
                .iter()
                .map(|s| s.name)
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

/// The `paper` scenario at its committed seed, generated in process (the
/// embedded data set behind `framereg demo`: no files needed).
///
/// # Errors
/// Only a generator bug; the committed seed is tested.
pub fn embedded_paper() -> Result<Scenario, SimError> {
    paper::scenario(paper::DEFAULT_SEED)
}
