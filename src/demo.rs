//! The built-in demonstration data set behind `framereg demo`.
//!
//! A small, deterministic copy of the NIST paper's set-up (Marvel & Van Wyk), made
//! in code from a seed — no files are read:
//!
//! - **The robot**: the paper's R2, its base rotated 45° about the world Z axis
//!   and shifted in X and Y. Here `world_from_robot` is a rotation of 45° about Z
//!   and a translation of ([`ROBOT_BASE_IN_WORLD`]) = (600, 150, 0) mm
//!   ([`DemoDataSet::world_from_robot`]).
//! - **Registration seats** (the paper's "Short Hand" case): three seats at known
//!   world positions laid out as an isosceles right triangle with 150 mm legs
//!   ([`SHORT_HAND_SEATS`]: the right angle at (450, −75, 10), one leg along world
//!   +X, the other along +Y). The robot is hand-guided into each seat and reports
//!   where its tool is; the tool docks off-centre by an isotropic Gaussian error
//!   of [`DOCKING_NOISE_MM`] per axis (≈ 0.5 mm RMS in 3-D).
//!   Pair: source = the robot-reported position, target = the seat's nominal
//!   world position.
//! - **Extra seats**: the six collared seats of the paper's Table II
//!   ([`TABLE_II_SEATS`]), docked with the same error. They give the least-squares
//!   methods a wider spread of registration points.
//! - **Verification points**: [`VERIFICATION_POINTS`] world points spread over the
//!   work volume at distances from 264 to 1223 mm from the world origin (the range
//!   of the paper's 32 evaluation poses), evenly spaced in distance, at random
//!   azimuth (−60° to 60°) and height. The robot reports each position exactly;
//!   a motion-capture system measures it in the world frame with an isotropic
//!   Gaussian error of [`MEASUREMENT_NOISE_MM`] per axis. Pair: source = robot
//!   report, target = measured world position. They are never used to register.
//!
//! Randomness comes from a SplitMix64 generator (Steele, Lea & Flood 2014) seeded
//! with the seed, and Gaussian draws from the Box–Muller transform, so the data set
//! is the same bits on every platform for a given seed.
//!
//! [`compare`] registers with every estimator of the registry on two cases — the
//! three seats alone, and the three seats plus the six Table II seats — and scores
//! each against the truth and on the verification points.
//!
//! ```
//! use framereg::demo::{DemoDataSet, DEFAULT_SEED};
//! let data = DemoDataSet::generate(DEFAULT_SEED);
//! assert_eq!(data.seats.len(), 3);
//! assert_eq!(data, DemoDataSet::generate(DEFAULT_SEED));
//! ```

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use framereg_core::metrics::{rotation_error, translation_error};
use framereg_core::{Isometry3, Point3, PointPair, Problem, Vector3};
use framereg_estimators::registry;

/// The seed `framereg demo` uses unless told otherwise.
pub const DEFAULT_SEED: u64 = 20_240_601;
/// Where the robot base sits in the world frame, mm (the rotation is 45° about Z).
pub const ROBOT_BASE_IN_WORLD: [f64; 3] = [600.0, 150.0, 0.0];
/// The base's rotation about the world Z axis, degrees (the paper's R2).
pub const ROBOT_BASE_YAW_DEG: f64 = 45.0;
/// The three "Short Hand" seats in the world frame, mm: p1 at the right angle,
/// p2 150 mm along +X, p3 150 mm along +Y.
pub const SHORT_HAND_SEATS: [[f64; 3]; 3] = [
    [450.0, -75.0, 10.0],
    [600.0, -75.0, 10.0],
    [450.0, 75.0, 10.0],
];
/// The six seats of the paper's Table II in the world frame, mm.
pub const TABLE_II_SEATS: [[f64; 3]; 6] = [
    [50.0, -400.0, 10.0],
    [575.0, -525.0, 10.0],
    [1175.0, -400.0, 10.0],
    [1175.0, 425.0, 10.0],
    [575.0, 550.0, 10.0],
    [50.0, 425.0, 10.0],
];
/// Standard deviation per axis of the seat docking error, mm.
pub const DOCKING_NOISE_MM: f64 = 0.3;
/// Standard deviation per axis of the motion-capture measurement error, mm.
pub const MEASUREMENT_NOISE_MM: f64 = 0.3;
/// Number of verification points.
pub const VERIFICATION_POINTS: usize = 8;
/// Distance of the nearest verification point from the world origin, mm.
pub const VERIFICATION_MIN_DISTANCE_MM: f64 = 264.0;
/// Distance of the farthest verification point from the world origin, mm.
pub const VERIFICATION_MAX_DISTANCE_MM: f64 = 1223.0;

/// SplitMix64 (Steele, Lea & Flood 2014): tiny, fast, and fully determined by its
/// seed, which is all a demo data set needs.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [low, high).
    fn between(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.uniform()
    }

    /// Standard normal (Box–Muller; one of the pair is used).
    fn gaussian(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// An isotropic Gaussian 3-vector with standard deviation `sigma` per axis.
    fn gaussian_vector(&mut self, sigma: f64) -> Vector3 {
        Vector3::new(self.gaussian(), self.gaussian(), self.gaussian()) * sigma
    }
}

/// The demonstration data set: the true transform and the measured point pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DemoDataSet {
    /// The seed it was generated from.
    pub seed: u64,
    /// The truth: the robot base in the world frame (`H(N←R)`).
    pub world_from_robot: Isometry3,
    /// The three "Short Hand" seats: source = robot report, target = nominal
    /// world position (in [`SHORT_HAND_SEATS`] order: p1, p2, p3).
    pub seats: Vec<PointPair>,
    /// The six Table II seats, paired the same way.
    pub extra_seats: Vec<PointPair>,
    /// Held-out verification points: source = robot report, target = measured
    /// world position (nearest first).
    pub verification: Vec<PointPair>,
}

impl DemoDataSet {
    /// The true `world_from_robot`: 45° about Z, then (600, 150, 0) mm.
    ///
    /// ```
    /// let truth = framereg::demo::DemoDataSet::true_world_from_robot();
    /// let x_axis = truth.rotation * framereg::core::Vector3::x();
    /// assert!((x_axis.y - x_axis.x).abs() < 1e-15); // 45 degrees
    /// ```
    pub fn true_world_from_robot() -> Isometry3 {
        Isometry3::new(
            Vector3::from(ROBOT_BASE_IN_WORLD),
            Vector3::z() * ROBOT_BASE_YAW_DEG.to_radians(),
        )
    }

    /// Generates the data set for `seed` (same seed, same bits).
    ///
    /// ```
    /// use framereg::demo::DemoDataSet;
    /// let data = DemoDataSet::generate(7);
    /// for pair in &data.verification {
    ///     let distance = pair.target.coords.norm();
    ///     assert!(distance > 260.0 && distance < 1230.0);
    /// }
    /// ```
    pub fn generate(seed: u64) -> Self {
        let mut rng = SplitMix64(seed);
        let world_from_robot = Self::true_world_from_robot();
        let robot_from_world = world_from_robot.inverse();
        let mut dock = |seat: &[f64; 3]| {
            let nominal = Point3::from(*seat);
            let docked = nominal + rng.gaussian_vector(DOCKING_NOISE_MM);
            PointPair::new(robot_from_world * docked, nominal)
        };
        let seats: Vec<PointPair> = SHORT_HAND_SEATS.iter().map(&mut dock).collect();
        let extra_seats: Vec<PointPair> = TABLE_II_SEATS.iter().map(&mut dock).collect();
        let step = (VERIFICATION_MAX_DISTANCE_MM - VERIFICATION_MIN_DISTANCE_MM)
            / (VERIFICATION_POINTS - 1) as f64;
        let verification = (0..VERIFICATION_POINTS)
            .map(|k| {
                let distance = VERIFICATION_MIN_DISTANCE_MM + step * k as f64;
                let azimuth = rng.between(-60.0, 60.0).to_radians();
                let height = distance * rng.between(0.05, 0.4);
                let radius = (distance * distance - height * height).sqrt();
                let truth = Point3::new(radius * azimuth.cos(), radius * azimuth.sin(), height);
                let measured = truth + rng.gaussian_vector(MEASUREMENT_NOISE_MM);
                PointPair::new(robot_from_world * truth, measured)
            })
            .collect();
        Self {
            seed,
            world_from_robot,
            seats,
            extra_seats,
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
                name: "short-hand+table-ii".to_string(),
                description: "the three seats, then the six Table II seats; the three-point \
                              method uses only the first three pairs, least squares all nine"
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
/// case of `data` and scores each result against the truth and the verification
/// points. A method that needs more pairs than a case has is skipped for it; a
/// method that fails keeps its error message.
///
/// ```
/// use framereg::demo::{compare, DemoDataSet, TimingBudget};
/// let data = DemoDataSet::generate(1);
/// let rows = compare(&data, TimingBudget { max_calls: 1, ..TimingBudget::default() });
/// assert!(rows.iter().any(|row| row.method == "kabsch"));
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
        assert_eq!(DemoDataSet::generate(3), DemoDataSet::generate(3));
        assert_ne!(DemoDataSet::generate(3), DemoDataSet::generate(4));
    }

    #[test]
    fn seats_form_the_short_hand_triangle() {
        let data = DemoDataSet::generate(DEFAULT_SEED);
        let [p1, p2, p3] = [0, 1, 2].map(|i| data.seats[i].target);
        assert_eq!((p2 - p1).norm(), 150.0);
        assert_eq!((p3 - p1).norm(), 150.0);
        assert_eq!((p2 - p1).dot(&(p3 - p1)), 0.0);
    }

    #[test]
    fn robot_reports_match_the_truth_within_the_noise() {
        let data = DemoDataSet::generate(DEFAULT_SEED);
        for pair in data
            .seats
            .iter()
            .chain(&data.extra_seats)
            .chain(&data.verification)
        {
            let error = (data.world_from_robot * pair.source - pair.target).norm();
            assert!(
                error < 6.0 * DOCKING_NOISE_MM.max(MEASUREMENT_NOISE_MM),
                "{error}"
            );
        }
    }

    #[test]
    fn verification_points_span_the_work_volume() {
        let data = DemoDataSet::generate(DEFAULT_SEED);
        let distances: Vec<f64> = data
            .verification
            .iter()
            .map(|pair| (data.world_from_robot * pair.source).coords.norm())
            .collect();
        assert!((distances[0] - VERIFICATION_MIN_DISTANCE_MM).abs() < 1e-9);
        assert!((distances[VERIFICATION_POINTS - 1] - VERIFICATION_MAX_DISTANCE_MM).abs() < 1e-9);
    }

    #[test]
    fn gaussian_has_unit_variance() {
        let mut rng = SplitMix64(11);
        let draws: Vec<f64> = (0..20_000).map(|_| rng.gaussian()).collect();
        let summary = ErrorSummary::of(&draws);
        assert!(summary.mean.abs() < 0.03, "{}", summary.mean);
        assert!((summary.std - 1.0).abs() < 0.03, "{}", summary.std);
    }
}
