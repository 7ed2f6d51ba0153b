//! # framereg-acquire
//!
//! A registration is only as good as its points. This crate turns raw
//! measurements into [`PointPair`](framereg_core::PointPair)s with an honest
//! uncertainty attached, along the routes the NIST paper (Marvel & Van Wyk,
//! "Simplified Framework for Robot Coordinate Registration for Manufacturing
//! Applications") lists under "where the points come from":
//!
//! | route | modules | what comes out |
//! |---|---|---|
//! | force/torque centre of pressure (CoP) | [`wrench`], [`plane`], [`cop`], [`contact`], [`noise`], [`mounting`] | contact points with covariances |
//! | repeated readings | [`repeated`] | a robust mean, the rejected readings, the spread, the covariance |
//! | time-stamped streams | [`trajectory`], [`associate`], [`stream`] | pairs matched by time, what was dropped and why, rate and staleness warnings |
//! | pendant transcriptions and tool poses | [`tool_pose`] | pairs `robot_from_flange * tcp_offset` ↔ world point |
//!
//! ## Units
//! Lengths are in the caller's unit; the project, its data sets and this
//! documentation use **millimetres**. Forces are in **newtons**. Moments are in
//! **newton × the length unit**, N·mm when points are in mm: the contact point
//! is a moment divided by a force, so its unit is the moment's length unit. A
//! sensor that reports N·m gives points in metres; multiply its moments by 1000
//! ([`Wrench::scale_moment`](wrench::Wrench::scale_moment)) to get millimetres,
//! and give the plate offset in the same unit. Times are in seconds. Angles are
//! radians in the API, except where a parameter or an error field says degrees.
//!
//! ## Centre of pressure in one paragraph (Eqs 14–15)
//! The tool presses the plate at `p` with force `F`; the sensor measures `F`
//! and the moment about its origin `M = p × F`. That system has rank 2 (any
//! point on the force's line of action gives the same moment), so the plate's
//! plane `n · p = d` supplies the third equation. On a plate `z = d`:
//!
//! ```text
//! px = (d·Fx − My) / Fz,    py = (Mx + d·Fy) / Fz
//! ```
//!
//! With numbers: a 20 N press straight down, `F = (0, 0, −20)` N, measured as
//! `M = (800, 600, 0)` N·mm on the plate `z = 10` mm, is at
//! `px = (0 − 600)/(−20) = 30` mm, `py = (800 + 0)/(−20) = −40` mm. A moment
//! error of 20 N·mm (0.02 N·m) at that force moves the point by
//! `20/20 = 1` mm; averaging 400 independent samples brings that to 0.05 mm.
//! [`cop`] has the general plane, the line-of-action form
//! `p = F × M/|F|² + λF`, their Jacobians, and a note on a sign slip in the
//! paper's printed matrix; [`contact`] has the multi-sample least squares and
//! its covariance.
//!
//! ```
//! use framereg_acquire::contact::CopEstimator;
//! use framereg_acquire::cop::CopSolver;
//! use framereg_acquire::noise::SensorNoise;
//! use framereg_acquire::plane::ContactPlane;
//! use framereg_acquire::wrench::parse_wrench_csv;
//!
//! let log = "t,fx,fy,fz,mx,my,mz\n".to_string()
//!     + &(0..400)
//!         .map(|i| {
//!             let t = i as f64 * 0.002; // 500 Hz
//!             let fz = if (0.1..0.7).contains(&t) { -20.0 } else { 0.0 };
//!             format!("{t},0,0,{fz},{},{},0\n", -40.0 * fz, -30.0 * fz)
//!         })
//!         .collect::<String>();
//! let samples = parse_wrench_csv(&log)?;
//! let estimator = CopEstimator::new(
//!     CopSolver::new(ContactPlane::horizontal(10.0)?),
//!     SensorNoise::new(0.05, 20.0)?, // 0.05 N, 20 N·mm per sample
//! );
//! for outcome in estimator.estimate_all(&samples)? {
//!     let fit = outcome.result?.fit;
//!     assert!((fit.point.x - 30.0).abs() < 1e-9 && (fit.point.y + 40.0).abs() < 1e-9);
//!     println!("contact at {:?} ± {:?} mm", fit.point, fit.std());
//! }
//! # Ok::<(), framereg_acquire::AcquireError>(())
//! ```
//!
//! ## Frames and 6-vectors
//! Transforms are named `b_from_a` (`world_from_sensor`, `robot_from_flange`),
//! as everywhere in framereg. A wrench as a 6-vector, and every 6×6 wrench
//! covariance, is ordered `[moment M, force F]`, the dual of framereg's tangent
//! order `[rotation ω, translation ν]`; a pose covariance is `[ω, ν]`.
//!
//! ## Errors
//! Malformed text is a [`ParseError`] with the 1-based line, the 1-based column
//! (field number) and the column's name. Everything else a computation refuses
//! is an [`AcquireError`] carrying the numbers (the force, the angle in
//! degrees, the sample index, the time range). Nothing panics on user data.
//!
//! ## For the command line
//! - `framereg associate EST REF [--format tum|kitti] [--max-diff] [--offset]`:
//!   [`Trajectory::parse`](trajectory::Trajectory::parse) on both files,
//!   [`associate::associate`] with [`AssociationParams`](associate::AssociationParams),
//!   then [`Association::pairs`](associate::Association::pairs) for the CSV and
//!   [`Association::summary`](associate::Association::summary) for the printout
//!   or `--json`.
//! - `framereg cop WRENCH.csv --plane nx,ny,nz,d [--sensor-pose ...]`:
//!   [`wrench::parse_wrench_csv`], [`ContactPlane::parse`](plane::ContactPlane::parse)
//!   (the plane in the sensor frame),
//!   [`CopEstimator::estimate_all`](contact::CopEstimator::estimate_all) (with
//!   [`SensorMounting`](mounting::SensorMounting) built from the parsed sensor
//!   pose), printing each [`CopFit`](contact::CopFit)'s point and
//!   [`std`](contact::CopFit::std).
//! - `framereg pairs --robot POSES.csv --convention NAME --world POINTS.csv [--tcp x,y,z]`:
//!   [`RobotPoses::parse`](tool_pose::RobotPoses::parse),
//!   [`WorldPoints::parse`](tool_pose::WorldPoints::parse),
//!   [`parse_tcp_offset`](tool_pose::parse_tcp_offset),
//!   [`pair_tool_points`](tool_pose::pair_tool_points).

pub mod associate;
pub mod contact;
pub mod cop;
pub mod csv_record;
pub mod error;
pub mod measured;
pub mod mounting;
pub mod noise;
pub mod plane;
pub mod repeated;
mod robust;
pub mod stream;
mod table;
pub mod tool_pose;
pub mod trajectory;
mod unused;
pub mod wrench;

pub use error::{AcquireError, ParseError, ParseErrorKind, Stream};

/// Compile-time check that the public data types can cross threads.
const _: () = {
    const fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<AcquireError>();
    assert_send_sync::<contact::CopEstimator>();
    assert_send_sync::<contact::ContactOutcome>();
    assert_send_sync::<associate::Association>();
    assert_send_sync::<trajectory::Trajectory>();
    assert_send_sync::<repeated::RepeatedReading>();
    assert_send_sync::<tool_pose::ToolPairs>();
};
