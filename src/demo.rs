//! The built-in demonstration data set behind `framereg demo`: the `paper`
//! scenario of the digital-twin work cell ([`framereg_sim`]), generated in
//! process from a seed, so that no files are read.
//!
//! The cell is the NIST paper's (Marvel & Van Wyk): its robot R2, a 6-DoF arm
//! whose base is rotated 45° about the world Z axis, has true kinematics that
//! differ from the nominal model the controller plans with (link, joint-zero,
//! compliance and encoder errors, [`ErrorBudget`](framereg_sim::true_robot::ErrorBudget)), so the error of
//! a registration grows away from its points as on the real robot, not as white
//! noise around an exact transform.
//!
//! - **Registration seats**: the paper's hand-guided "Short Hand" triangle
//!   (150 mm legs), and its "Long Hand" triangle (300 mm legs). Pair: source =
//!   the position the robot reports once docked, target = the seat's world
//!   position.
//! - **Evaluation sites**: the paper's 32 random world poses reachable by both
//!   arms. Pair: source = the position commanded in the robot frame, target =
//!   where the tool really went, as the motion capture measured it
//!   ([`DemoDataSet::verification`]). They are never used to register.
//!
//! [`compare`] registers with every estimator of the registry on two cases — the
//! Short Hand seats alone, and both triangles together — and scores each against
//! the truth and at the evaluation sites. The whole study of the paper (its four
//! cases on both robots, Table I, the KS tests) is the evaluation harness's job.
//!
//! ```
//! use framereg::demo::{DemoDataSet, DEFAULT_SEED};
//! let data = DemoDataSet::generate(DEFAULT_SEED)?;
//! assert_eq!((data.seats.len(), data.extra_seats.len(), data.verification.len()), (3, 3, 32));
//! assert_eq!(data, DemoDataSet::generate(DEFAULT_SEED)?);
//! # Ok::<(), framereg_sim::SimError>(())
//! ```

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use framereg_core::metrics::{rotation_error, translation_error};
use framereg_core::{Isometry3, Point3, PointPair, Problem};
use framereg_estimators::registry;
use framereg_sim::SimError;
use framereg_sim::scenario::Scenario;

/// The seed `framereg demo` uses unless told otherwise (the committed
/// `datasets/paper` seed).
pub const DEFAULT_SEED: u64 = framereg_sim::paper::DEFAULT_SEED;

/// The robot of the paper's cell the demo registers: R2, the 6-DoF arm.
pub const ROBOT: &str = "r2";

/// The demonstration data set: the true transform and the measured point pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoDataSet {
    /// The seed it was generated from.
    pub seed: u64,
    /// The robot's id in the scenario (`"r2"`).
    pub robot: String,
    /// The truth: the robot base in the world frame (`H(N←R)`).
    pub world_from_robot: Isometry3,
    /// The three "Short Hand" seats: source = robot report, target = world
    /// position (p1, p2, p3).
    pub seats: Vec<PointPair>,
    /// The three "Long Hand" seats, paired the same way.
    pub extra_seats: Vec<PointPair>,
    /// The evaluation sites: source = the position commanded in the robot frame,
    /// target = the measured world position of where the tool went.
    pub verification: Vec<PointPair>,
}

impl DemoDataSet {
    /// Generates the data set from the `paper` scenario for `seed` (same seed,
    /// same bits).
    ///
    /// # Errors
    /// [`SimError`] when the scenario cannot be generated for this seed (a drawn
    /// site the arms cannot reach, say).
    ///
    /// ```
    /// use framereg::demo::DemoDataSet;
    /// let data = DemoDataSet::generate(7)?;
    /// for pair in &data.verification {
    ///     let distance = pair.target.coords.norm();
    ///     assert!(distance > 260.0 && distance < 1230.0);
    /// }
    /// # Ok::<(), framereg_sim::SimError>(())
    /// ```
    pub fn generate(seed: u64) -> Result<Self, SimError> {
        let scenario = framereg_sim::paper::scenario(seed)?;
        Ok(Self::from_scenario(&scenario, ROBOT))
    }

    /// The data set of `robot` in a paper-like `scenario` (its `short_hand` and
    /// `long_hand` cases and its sites).
    ///
    /// # Panics
    /// When the scenario lacks the robot or those cases (the `paper` scenario has
    /// both robots and all cases).
    pub fn from_scenario(scenario: &Scenario, robot: &str) -> Self {
        let record = scenario.robot(robot).expect("the scenario has the robot");
        let case = |name: &str| {
            scenario
                .case(robot, name)
                .expect("the scenario has the case")
                .point_pairs()
        };
        let verification = scenario
            .sites_of(robot)
            .map(|site| {
                PointPair::new(
                    Point3::from(site.commanded_in_robot.translation.vector),
                    Point3::from(site.measured_in_world.translation.vector),
                )
            })
            .collect();
        Self {
            seed: scenario.seed,
            robot: robot.to_string(),
            world_from_robot: record.world_from_robot,
            seats: case("short_hand"),
            extra_seats: case("long_hand"),
            verification,
        }
    }

    /// The registration cases [`compare`] runs, in order.
    pub fn cases(&self) -> Vec<DemoCase> {
        let mut all = self.seats.clone();
        all.extend_from_slice(&self.extra_seats);
        vec![
            DemoCase {
                name: "short-hand".to_string(),
                description: "the three Short Hand seats (150 mm legs), as in the paper"
                    .to_string(),
                pairs: self.seats.clone(),
            },
            DemoCase {
                name: "short-hand+long-hand".to_string(),
                description: "the Short Hand seats, then the three Long Hand seats (300 mm \
                              legs); the three-point method uses only the first three pairs, \
                              least squares all six"
                    .to_string(),
                pairs: all,
            },
        ]
    }
}

/// One set of registration points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoCase {
    /// Short name for tables.
    pub name: String,
    /// What the points are.
    pub description: String,
    /// The pairs, source = robot, target = world.
    pub pairs: Vec<PointPair>,
}

/// Mean, standard deviation and maximum of a set of errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorSummary {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (divides by n − 1; 0 for one value).
    pub std: f64,
    /// Largest.
    pub max: f64,
}

impl ErrorSummary {
    /// The summary of `errors` (all zeros when empty).
    ///
    /// ```
    /// let s = framereg::demo::ErrorSummary::of(&[1.0, 2.0, 3.0]);
    /// assert_eq!((s.mean, s.std, s.max), (2.0, 1.0, 3.0));
    /// ```
    pub fn of(errors: &[f64]) -> Self {
        if errors.is_empty() {
            return Self {
                mean: 0.0,
                std: 0.0,
                max: 0.0,
            };
        }
        let n = errors.len() as f64;
        let mean = errors.iter().sum::<f64>() / n;
        let squares = errors.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>();
        let std = if errors.len() > 1 {
            (squares / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        let max = errors.iter().copied().fold(0.0, f64::max);
        Self { mean, std, max }
    }
}

/// How an estimate fared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoScore {
    /// Distance between the estimated and the true translation, mm.
    pub translation_error_mm: f64,
    /// Angle between the estimated and the true rotation, degrees.
    pub rotation_error_deg: f64,
    /// Distance between mapped robot reports and measured world positions at the
    /// verification points, mm.
    pub verification_mm: ErrorSummary,
    /// RMS residual over the registration pairs, mm.
    pub rms_mm: f64,
    /// Median wall-clock time of one `estimate` call, seconds.
    pub seconds_per_call: f64,
    /// How many calls were timed.
    pub timed_calls: usize,
    /// The estimate's warnings.
    pub warnings: Vec<String>,
}

/// One row of the comparison: a method on a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoRow {
    /// The case's name.
    pub case: String,
    /// The method's registry name.
    pub method: String,
    /// Number of registration pairs offered.
    pub n_pairs: usize,
    /// Why the method was not run (it needs more pairs than the case has).
    pub skipped: Option<String>,
    /// The score (`None` when the method was skipped or failed).
    pub score: Option<DemoScore>,
    /// Why the method failed (`None` when it succeeded).
    pub error: Option<String>,
}

/// How long to time each method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TimingBudget {
    /// Stop timing after this much time has been spent on one method and case...
    pub max_time: Duration,
    /// ... or after this many calls, whichever comes first (at least one call).
    pub max_calls: usize,
}

impl Default for TimingBudget {
    /// 2 ms or 2000 calls per method and case.
    fn default() -> Self {
        Self {
            max_time: Duration::from_millis(2),
            max_calls: 2000,
        }
    }
}

/// Registers every estimator of the registry (with default parameters) on every
/// case of `data` and scores each result against the truth and at the evaluation
/// sites. A method that needs more pairs than a case has is skipped for it; a
/// method that fails keeps its error message.
///
/// ```
/// use framereg::demo::{compare, DemoDataSet, TimingBudget};
/// let data = DemoDataSet::generate(1)?;
/// let rows = compare(&data, TimingBudget { max_calls: 1, ..TimingBudget::default() });
/// assert!(rows.iter().any(|row| row.method == "kabsch"));
/// # Ok::<(), framereg::sim::SimError>(())
/// ```
pub fn compare(data: &DemoDataSet, timing: TimingBudget) -> Vec<DemoRow> {
    let mut rows = Vec::new();
    for case in data.cases() {
        for info in registry::methods() {
            if info.details.min_pairs > case.pairs.len() {
                rows.push(DemoRow {
                    case: case.name.clone(),
                    method: info.name.to_string(),
                    n_pairs: case.pairs.len(),
                    skipped: Some(format!("needs at least {} pairs", info.details.min_pairs)),
                    score: None,
                    error: None,
                });
                continue;
            }
            let outcome = registry::create(&info.name, &[])
                .map_err(|e| e.to_string())
                .and_then(|estimator| {
                    let problem = Problem::new(&case.pairs);
                    let registration = estimator.estimate(&problem).map_err(|e| e.to_string())?;
                    let (seconds_per_call, timed_calls) = time_calls(timing, || {
                        let _ = std::hint::black_box(estimator.estimate(&problem));
                    });
                    Ok(score(data, &registration, seconds_per_call, timed_calls))
                });
            let (score, error) = match outcome {
                Ok(score) => (Some(score), None),
                Err(error) => (None, Some(error)),
            };
            rows.push(DemoRow {
                case: case.name.clone(),
                method: info.name.to_string(),
                n_pairs: case.pairs.len(),
                skipped: None,
                score,
                error,
            });
        }
    }
    rows
}

/// Times single calls until the budget is spent; returns the median time of one
/// call (robust to the odd preempted or cold call) and the number of calls.
fn time_calls(budget: TimingBudget, mut call: impl FnMut()) -> (f64, usize) {
    let start = Instant::now();
    let mut times = Vec::new();
    loop {
        let before = Instant::now();
        call();
        times.push(before.elapsed().as_secs_f64());
        if times.len() >= budget.max_calls.max(1) || start.elapsed() >= budget.max_time {
            break;
        }
    }
    times.sort_by(f64::total_cmp);
    let middle = times.len() / 2;
    let median = if times.len() % 2 == 0 {
        0.5 * (times[middle - 1] + times[middle])
    } else {
        times[middle]
    };
    (median, times.len())
}

fn score(
    data: &DemoDataSet,
    registration: &framereg_core::Registration,
    seconds_per_call: f64,
    timed_calls: usize,
) -> DemoScore {
    let estimate = registration.target_from_source;
    let errors: Vec<f64> = data
        .verification
        .iter()
        .map(|pair| {
            let mapped = estimate.rotation * (pair.source.coords * registration.scale)
                + estimate.translation.vector;
            (mapped - pair.target.coords).norm()
        })
        .collect();
    DemoScore {
        translation_error_mm: translation_error(&estimate, &data.world_from_robot),
        rotation_error_deg: rotation_error(&estimate, &data.world_from_robot).to_degrees(),
        verification_mm: ErrorSummary::of(&errors),
        rms_mm: registration.rms(),
        seconds_per_call,
        timed_calls,
        warnings: registration
            .diagnostics
            .warnings
            .iter()
            .map(ToString::to_string)
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_is_deterministic_and_seed_dependent() {
        let data = DemoDataSet::generate(DEFAULT_SEED).unwrap();
        assert_eq!(data, DemoDataSet::generate(DEFAULT_SEED).unwrap());
        assert_ne!(
            data.seats,
            DemoDataSet::generate(DEFAULT_SEED + 1).unwrap().seats
        );
    }

    #[test]
    fn seats_form_the_hand_guided_triangles() {
        let data = DemoDataSet::generate(DEFAULT_SEED).unwrap();
        for (seats, leg) in [(&data.seats, 150.0), (&data.extra_seats, 300.0)] {
            let [p1, p2, p3] = [0, 1, 2].map(|i| seats[i].target);
            assert!(((p2 - p1).norm() - leg).abs() < 1e-9);
            assert!(((p3 - p1).norm() - leg).abs() < 1e-9);
            assert!((p2 - p1).dot(&(p3 - p1)).abs() < 1e-6);
        }
    }

    #[test]
    fn robot_reports_carry_the_robots_error_not_white_noise() {
        // Through the truth, the reports land within the arm's error budget of
        // the world positions (R2: a few millimetres), and not exactly.
        let data = DemoDataSet::generate(DEFAULT_SEED).unwrap();
        let errors: Vec<f64> = data
            .seats
            .iter()
            .chain(&data.extra_seats)
            .chain(&data.verification)
            .map(|pair| (data.world_from_robot * pair.source - pair.target).norm())
            .collect();
        assert!(errors.iter().all(|&e| e < 15.0), "{errors:?}");
        assert!(errors.iter().any(|&e| e > 0.5), "{errors:?}");
    }

    #[test]
    fn verification_sites_span_the_papers_range() {
        let data = DemoDataSet::generate(DEFAULT_SEED).unwrap();
        let distances: Vec<f64> = data
            .verification
            .iter()
            .map(|pair| pair.target.coords.norm())
            .collect();
        assert_eq!(distances.len(), 32);
        assert!(distances.iter().all(|&d| (250.0..1250.0).contains(&d)));
        let spread = distances.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - distances.iter().copied().fold(f64::INFINITY, f64::min);
        assert!(spread > 500.0, "{distances:?}");
    }
}
