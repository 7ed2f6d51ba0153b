//! # framereg-sim
//!
//! A digital twin of the NIST two-arm registration cell (Marvel & Van Wyk,
//! "Simplified Framework for Robot Coordinate Registration for Manufacturing
//! Applications"): data whose truth is known and whose errors behave like the
//! paper's, so that registration methods can be compared honestly.
//!
//! ## Why not Gaussian noise around an exact transform?
//! Because then every method looks alike. In the real cell the dominant error
//! is not the measurement of the registration points but the robot itself: its
//! controller plans with a nominal kinematic model, while the tool goes where
//! the *true* (slightly different, slightly compliant) arm puts it. That error
//! varies smoothly over the work volume, so a registration fitted on a small
//! triangle of seats tilts, and the error grows with distance from the seats —
//! the paper's R1 finding. A well-calibrated arm (R2) has a smaller, flatter
//! error field, and there a wider triangle registers better — the paper's Long
//! Hand finding.
//!
//! ## The pieces
//!
//! | module | what it models |
//! |---|---|
//! | [`arm`] | a revolute serial arm in standard DH form: forward kinematics, geometric Jacobian, gravity torques |
//! | [`robots`] | the nominal UR10e (6-DoF, R2) and LBR iiwa 14 (7-DoF, R1) from published DH tables |
//! | [`ik`] | damped-least-squares inverse kinematics on the nominal model, seeded, with locked joints for redundancy |
//! | [`true_robot`] | the robot as built: link and twist errors, joint zero offsets, gravity compliance, encoder resolution, repeatability; each switchable and scalable |
//! | [`acquisition`] | one error model per way of getting points: seat docking, pendant transcription, controller pose stream, force-plate centre of pressure, motion capture, laser spiral search |
//! | [`sampling`] | the seeded draws they share |
//! | [`layout`] | a cell's layout: robots and their placement, seat cases, plate, site region, verification seats |
//! | [`paper`], [`variants`], [`scenarios`] | the paper's cell, the scenarios built on it, and every scenario by name |
//! | [`cells`], [`laser_tracker`] | the other cells: `second-cell`, `planar-floor`, and `laser-tracker-m` in metres |
//! | [`scenario`], [`files`] | a scenario as plain data, and as the CSV/JSON files of `datasets/` |
//! | [`evaluate`] | the paper's metric: command each site through a registration and measure |
//! | [`cell`] | a robot placed in the world: command, hand-guide, dock |
//!
//! ## Frames and units
//! Millimetres (the `laser-tracker-m` scenario is converted to metres as its
//! last step), radians in the API, degrees in files and reports; transforms
//! are named `b_from_a` as everywhere in framereg. Every robot reports and
//! accepts poses in its base frame `R`; the truth is `world_from_robot`
//! (`H(N←R)`).
//!
//! ## Example: a calibration error seen by the controller
//! ```
//! use framereg_sim::robots::{home, locked_joints, ur10e};
//! use framereg_sim::true_robot::{ErrorBudget, ErrorScales, TrueRobot};
//! use rand::SeedableRng;
//!
//! let budget = ErrorBudget::new(0.3, 0.03, vec![0.2], vec![1e5], 1.0, 20, 0.05)?;
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(42);
//! let robot = TrueRobot::sample(ur10e(), &budget, ErrorScales::ALL, &mut rng);
//! let q = home(&robot.nominal);
//! let reported = robot.reported_pose(&q)?;
//! let truth = robot.true_tool_pose(&q, &mut rng)?;
//! let error_mm = (truth.translation.vector - reported.translation.vector).norm();
//! assert!(error_mm > 0.1 && error_mm < 20.0, "{error_mm}");
//! # Ok::<(), framereg_sim::SimError>(())
//! ```

pub mod acquisition;
pub mod arm;
pub mod cell;
pub mod cells;
pub mod error;
pub mod evaluate;
pub mod files;
pub mod ik;
pub mod laser_tracker;
pub mod layout;
pub mod load;
pub mod paper;
pub mod robots;
pub mod sampling;
pub mod scenario;
pub mod scenarios;
pub mod true_robot;
pub mod variants;

pub use error::SimError;
