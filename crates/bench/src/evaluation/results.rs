//! [`StudyResults`]: everything a study measured, as plain serde data (the
//! report's JSON is built from it).

use serde::{Deserialize, Serialize};

use super::config::MethodKind;
use super::measure::{Measurement, SeatCheck, SiteError};

/// Mean, sample standard deviation (divides by n − 1) and maximum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// The mean.
    pub mean: f64,
    /// The sample standard deviation, n − 1 (0 for one value), as the paper's
    /// Table I.
    pub std: f64,
    /// The largest.
    pub max: f64,
}

impl ErrorStats {
    /// The statistics of `values` (`None` when empty).
    ///
    /// ```
    /// let stats = framereg_bench::evaluation::ErrorStats::of(&[1.0, 2.0, 3.0]).unwrap();
    /// assert_eq!((stats.mean, stats.std, stats.max), (2.0, 1.0, 3.0));
    /// ```
    pub fn of(values: &[f64]) -> Option<Self> {
        let summary = crate::stats::Summary::of(values).ok()?;
        Some(Self {
            mean: summary.mean,
            std: summary.std_sample.unwrap_or(0.0),
            max: summary.max,
        })
    }
}

/// Pearson's and Spearman's correlation coefficients (`None` where a sample is
/// constant or too short).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    /// Pearson's r.
    pub pearson: Option<f64>,
    /// Spearman's ρ.
    pub spearman: Option<f64>,
}

impl Correlation {
    /// The correlation of `a` with `b`.
    ///
    /// ```
    /// let c = framereg_bench::evaluation::Correlation::of(&[1.0, 2.0, 3.0], &[2.0, 4.0, 7.0]);
    /// assert_eq!(c.spearman, Some(1.0));
    /// ```
    pub fn of(a: &[f64], b: &[f64]) -> Self {
        Self {
            pearson: crate::stats::pearson(a, b).ok(),
            spearman: crate::stats::spearman(a, b).ok(),
        }
    }
}

/// One method on one case of one robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The robot, as the paper names it (`"R1"`).
    pub robot: String,
    /// The registration case (`"short-hand"`).
    pub case: String,
    /// The method's label (`"three-point"`).
    pub method: String,
    /// The method's kind.
    pub kind: MethodKind,
    /// The registration points it used.
    pub n_pairs: usize,
    /// The evaluation sites measured.
    pub n_sites: usize,
    /// The translation error at the sites, the data's unit.
    pub translation: ErrorStats,
    /// The rotation error at the sites, degrees.
    pub rotation_deg: ErrorStats,
    /// The translation error's correlation with the site's distance from the
    /// world origin.
    pub correlation_with_distance: Correlation,
    /// The rotation error's correlation with the site's rotation distance (its
    /// angle from the tool-down orientation of the registration points).
    pub rotation_correlation_with_rotation_distance: Correlation,
    /// The error at each site.
    pub sites: Vec<SiteError>,
    /// The verification seats (Tables II–III).
    pub seats: Vec<SeatCheck>,
    /// What the method warned about.
    pub warnings: Vec<String>,
}

impl CaseResult {
    /// `"case/method"`, the name of the result in the KS tables.
    pub fn key(&self) -> String {
        format!("{}/{}", self.case, self.method)
    }
}

/// A two-sample Kolmogorov–Smirnov test between two results of one robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KsComparison {
    /// The robot.
    pub robot: String,
    /// `"case/method"` of the first result.
    pub a: String,
    /// `"case/method"` of the second.
    pub b: String,
    /// The KS statistic D.
    pub statistic: f64,
    /// SciPy's two-sided p-value (exact for these sizes).
    pub pvalue: f64,
    /// `pvalue < alpha`.
    pub significant: bool,
}

/// A method that could not register a case, or whose registration could not
/// be measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// The robot.
    pub robot: String,
    /// The case.
    pub case: String,
    /// The method.
    pub method: String,
    /// Why.
    pub reason: String,
}

/// The true error of one registration over a horizontal slice of the work
/// volume (only on a simulated cell).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorMap {
    /// The robot.
    pub robot: String,
    /// `"case/method"` of the mapped result.
    pub result: String,
    /// The slice's height, the data's unit.
    pub z: f64,
    /// The grid's x coordinates.
    pub x: Vec<f64>,
    /// The grid's y coordinates.
    pub y: Vec<f64>,
    /// `errors[j][i]` at `(x[i], y[j])`: the translation error, or `None` where
    /// the arm cannot reach.
    pub errors: Vec<Vec<Option<f64>>>,
}

/// Everything one study measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyResults {
    /// The scenario's name.
    pub scenario: String,
    /// The seed.
    pub seed: u64,
    /// The length unit of every translation figure.
    pub unit: String,
    /// How the sites were measured.
    pub measurement: Measurement,
    /// The KS tests' significance level.
    pub alpha: f64,
    /// Every result, robot by robot, in configuration order.
    pub results: Vec<CaseResult>,
    /// KS tests of the translation errors, every pair of results of a robot.
    pub ks: Vec<KsComparison>,
    /// KS tests of the rotation errors, the same pairs.
    pub ks_rotation: Vec<KsComparison>,
    /// What could not be registered or measured.
    pub failures: Vec<Failure>,
    /// Error maps of each robot's best result (on a simulated cell).
    pub error_maps: Vec<ErrorMap>,
}

impl StudyResults {
    /// The result of `method` on `case` of `robot` (`"R1"`).
    pub fn find(&self, robot: &str, case: &str, method: &str) -> Option<&CaseResult> {
        self.results
            .iter()
            .find(|r| r.robot == robot && r.case == case && r.method == method)
    }

    /// The KS test (translation) between two results of `robot`, either order.
    pub fn ks_between(&self, robot: &str, a: &str, b: &str) -> Option<&KsComparison> {
        self.ks
            .iter()
            .find(|k| k.robot == robot && ((k.a == a && k.b == b) || (k.a == b && k.b == a)))
    }

    /// The robots, in order.
    pub fn robots(&self) -> Vec<String> {
        let mut robots: Vec<String> = Vec::new();
        for result in &self.results {
            if !robots.contains(&result.robot) {
                robots.push(result.robot.clone());
            }
        }
        robots
    }
}
