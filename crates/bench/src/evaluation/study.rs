//! [`Study`]: a scenario, a set of methods, and the paper's test method run
//! over every robot, case and method.

use std::sync::atomic::{AtomicUsize, Ordering};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use framereg_core::{Isometry3, Point3, UnitQuaternion, Vector3};
use framereg_fusion::local::Seat;
use framereg_sim::paper::PaperCell;
use framereg_sim::scenario::Scenario;

use super::config::StudyConfig;
use super::error::EvaluationError;
use super::measure::{Measurement, commanded_sites, recorded_sites, seat_checks, sites_of};
use super::method::{Outcome, RobotInputs, StudyMethod, build_method};
use super::results::{
    CaseResult, Correlation, ErrorMap, ErrorStats, Failure, KsComparison, StudyResults,
};
use crate::stats::{Alternative, KsMode, ks_2samp};

/// The KS tests' significance level, as in the paper.
pub const ALPHA: f64 = 0.05;

/// The side of the error map's grid.
pub const ERROR_MAP_CELLS: usize = 24;

/// A study ready to run.
#[derive(Debug)]
pub struct Study {
    scenario: Scenario,
    cell: Option<PaperCell>,
    seed: u64,
    methods: Vec<Box<dyn StudyMethod>>,
}

impl Study {
    /// A study of the built-in scenario `name` (see `framereg simulate
    /// --list`) generated for `seed`. The `paper` scenario is measured on its
    /// simulated cell ([`Measurement::Commanded`]); the others from their
    /// records.
    ///
    /// ```
    /// use framereg_bench::evaluation::{Study, StudyConfig};
    /// let study = Study::builtin("paper", framereg_sim::paper::DEFAULT_SEED, &StudyConfig::paper())?;
    /// let results = study.run(&|_, _| {});
    /// assert_eq!(results.results.len(), 8); // 2 robots × (3 cases + the average)
    /// # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
    /// ```
    ///
    /// # Errors
    /// An unknown scenario, or a method that cannot be built.
    pub fn builtin(name: &str, seed: u64, config: &StudyConfig) -> Result<Self, EvaluationError> {
        let (scenario, cell) = if name == "paper" {
            let cell = PaperCell::build(seed)?;
            (cell.scenario()?, Some(cell))
        } else {
            (framereg_sim::scenarios::generate(name, seed)?, None)
        };
        Self::assemble(scenario, cell, seed, config)
    }

    /// A study of a scenario read from files (`datasets/NAME`), measured from
    /// its records; `seed` drives the randomised methods.
    ///
    /// # Errors
    /// A method that cannot be built, or a scenario without sites.
    pub fn recorded(
        scenario: Scenario,
        seed: u64,
        config: &StudyConfig,
    ) -> Result<Self, EvaluationError> {
        Self::assemble(scenario, None, seed, config)
    }

    fn assemble(
        scenario: Scenario,
        cell: Option<PaperCell>,
        seed: u64,
        config: &StudyConfig,
    ) -> Result<Self, EvaluationError> {
        if scenario.sites.is_empty() {
            return Err(EvaluationError::NoSites {
                name: scenario.name.clone(),
            });
        }
        let methods = config
            .methods
            .iter()
            .enumerate()
            .map(|(index, spec)| build_method(spec, index))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            scenario,
            cell,
            seed,
            methods,
        })
    }

    /// The scenario under study.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// How the sites are measured.
    pub fn measurement(&self) -> Measurement {
        if self.cell.is_some() {
            Measurement::Commanded
        } else {
            Measurement::Recorded
        }
    }

    /// How many (robot, method) jobs [`run`](Self::run) reports progress over.
    pub fn job_count(&self) -> usize {
        self.robot_ids().len() * self.methods.len()
    }

    fn robot_ids(&self) -> Vec<String> {
        self.scenario
            .robots
            .iter()
            .filter(|r| self.scenario.sites.iter().any(|s| s.robot == r.id))
            .map(|r| r.id.clone())
            .collect()
    }

    fn inputs(&self, robot: &str) -> RobotInputs {
        RobotInputs {
            robot: robot.to_string(),
            cases: self
                .scenario
                .cases
                .iter()
                .filter(|c| c.robot == robot)
                .map(|c| (c.case.replace('_', "-"), c.point_pairs()))
                .collect(),
            seats: self
                .scenario
                .verification
                .iter()
                .filter(|v| v.robot == robot)
                .map(|v| {
                    Seat::new(v.nominal_in_world, v.reported_in_robot)
                        .named(format!("seat_{}", v.index))
                })
                .collect(),
            seed: self.seed,
        }
    }

    /// Runs every method on every robot (in parallel; the same bits for a
    /// seed whatever the number of threads), measures each registration at the
    /// sites and the verification seats, and compares the results.
    /// `progress(done, total)` is called after each (robot, method) job.
    pub fn run(&self, progress: &(dyn Fn(usize, usize) + Sync)) -> StudyResults {
        let robots = self.robot_ids();
        let jobs: Vec<(usize, usize)> = (0..robots.len())
            .flat_map(|r| (0..self.methods.len()).map(move |m| (r, m)))
            .collect();
        // Each robot's cases and seats, built once and shared by its jobs.
        let inputs: Vec<RobotInputs> = robots.iter().map(|robot| self.inputs(robot)).collect();
        let done = AtomicUsize::new(0);
        let measured: Vec<Vec<Measured>> = jobs
            .par_iter()
            .map(|&(r, m)| {
                let outcomes = self.methods[m].register(&inputs[r]);
                let measured = outcomes
                    .into_iter()
                    .map(|outcome| self.measure(&robots[r], m, outcome))
                    .collect();
                progress(done.fetch_add(1, Ordering::SeqCst) + 1, jobs.len());
                measured
            })
            .collect();
        let mut results = Vec::new();
        let mut failures = Vec::new();
        let mut mappings = Vec::new();
        for job in measured {
            for entry in job {
                match entry {
                    Measured::Ok(result, mapping) => {
                        mappings.push(mapping);
                        results.push(*result);
                    }
                    Measured::Failed(failure) => failures.push(failure),
                }
            }
        }
        let error_maps = self.error_maps(&results, &mappings);
        let (ks, ks_rotation) = ks_tests(&results);
        StudyResults {
            scenario: self.scenario.name.clone(),
            seed: self.seed,
            unit: self.scenario.unit.clone(),
            measurement: self.measurement(),
            alpha: ALPHA,
            results,
            ks,
            ks_rotation,
            failures,
            error_maps,
        }
    }

    fn robot_index(&self, robot: &str) -> Option<usize> {
        self.cell
            .as_ref()
            .and_then(|cell| cell.robots.iter().position(|r| r.id == robot))
    }

    fn measure(&self, robot: &str, method: usize, outcome: Outcome) -> Measured {
        let label = self.methods[method].label().to_string();
        let failed = |reason: String| {
            Measured::Failed(Failure {
                robot: robot.to_uppercase(),
                case: outcome.case.clone(),
                method: label.clone(),
                reason,
            })
        };
        let mapping = match &outcome.mapping {
            Ok(mapping) => mapping.as_ref(),
            Err(reason) => return failed(reason.clone()),
        };
        let mut rng =
            ChaCha8Rng::seed_from_u64(stream_seed(self.seed, robot, &outcome.case, &label));
        // The simulated cell and the robot's place in it, when the sites are
        // commanded (the built-in scenarios); recorded otherwise.
        let commanded = self.cell.as_ref().zip(self.robot_index(robot));
        let sites = match commanded {
            Some((cell, index)) => commanded_sites(cell, index, mapping, &mut rng),
            None => recorded_sites(&sites_of(&self.scenario, robot), mapping),
        };
        let sites = match sites {
            Ok(sites) => sites,
            Err(reason) => return failed(reason),
        };
        let seats: Vec<_> = self
            .scenario
            .verification
            .iter()
            .filter(|v| v.robot == robot)
            .collect();
        let seats = match commanded {
            Some((cell, index)) => seat_checks(&seats, mapping, Some((cell, index, &mut rng))),
            None => seat_checks(&seats, mapping, None),
        };
        let column =
            |f: fn(&super::measure::SiteError) -> f64| sites.iter().map(f).collect::<Vec<f64>>();
        let translation = column(|s| s.translation_error);
        let rotation = column(|s| s.rotation_error_deg);
        let (Some(translation_stats), Some(rotation_stats)) =
            (ErrorStats::of(&translation), ErrorStats::of(&rotation))
        else {
            return failed("no site could be measured".to_string());
        };
        let result = CaseResult {
            robot: robot.to_uppercase(),
            case: outcome.case.clone(),
            method: label.clone(),
            kind: self.methods[method].kind(),
            n_pairs: outcome.n_pairs,
            n_sites: sites.len(),
            translation: translation_stats,
            rotation_deg: rotation_stats,
            correlation_with_distance: Correlation::of(&column(|s| s.distance), &translation),
            rotation_correlation_with_rotation_distance: Correlation::of(
                &column(|s| s.rotation_distance_deg),
                &rotation,
            ),
            sites,
            seats,
            warnings: outcome.warnings,
        };
        match outcome.mapping {
            Ok(mapping) => Measured::Ok(Box::new(result), mapping),
            Err(reason) => failed(reason),
        }
    }

    /// The true error of each robot's best result (lowest mean translation
    /// error) over a horizontal slice through the sites, on a simulated cell.
    fn error_maps(
        &self,
        results: &[CaseResult],
        mappings: &[super::method::SharedMapping],
    ) -> Vec<ErrorMap> {
        let Some(cell) = &self.cell else {
            return Vec::new();
        };
        let mut maps = Vec::new();
        for (index, arm) in cell.robots.iter().enumerate() {
            let robot = arm.id.to_uppercase();
            let Some((best, result)) = results
                .iter()
                .enumerate()
                .filter(|(_, r)| r.robot == robot)
                .min_by(|a, b| a.1.translation.mean.total_cmp(&b.1.translation.mean))
            else {
                continue;
            };
            let targets = &cell.site_targets;
            let bounds = |k: usize| {
                targets
                    .iter()
                    .map(|t| t.translation.vector[k])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let ((x0, x1), (y0, y1)) = (bounds(0), bounds(1));
            let mut heights: Vec<f64> = targets.iter().map(|t| t.translation.vector.z).collect();
            heights.sort_by(f64::total_cmp);
            let z = heights[heights.len() / 2];
            let axis = |lo: f64, hi: f64| -> Vec<f64> {
                (0..ERROR_MAP_CELLS)
                    .map(|i| lo + (hi - lo) * (i as f64 + 0.5) / ERROR_MAP_CELLS as f64)
                    .collect()
            };
            let (xs, ys) = (axis(x0, x1), axis(y0, y1));
            let mapping = mappings[best].as_ref();
            let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(
                self.seed,
                &arm.id,
                "error-map",
                &result.method,
            ));
            let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
            let errors = ys
                .iter()
                .map(|&y| {
                    xs.iter()
                        .map(|&x| {
                            let target = Isometry3::from_parts(Point3::new(x, y, z).into(), down);
                            let commanded = mapping.inverse_map_pose(&target)?;
                            let reached = cell.robots[index].command(&commanded, &mut rng).ok()?;
                            Some((reached.translation.vector - target.translation.vector).norm())
                        })
                        .collect()
                })
                .collect();
            maps.push(ErrorMap {
                robot,
                result: result.key(),
                z,
                x: xs,
                y: ys,
                errors,
            });
        }
        maps
    }
}

enum Measured {
    Ok(Box<CaseResult>, super::method::SharedMapping),
    Failed(Failure),
}

/// A random stream per (robot, case, method), independent of the order in
/// which threads run the jobs: FNV-1a over the names, mixed with the seed.
fn stream_seed(seed: u64, robot: &str, case: &str, method: &str) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in robot
        .bytes()
        .chain([0])
        .chain(case.bytes())
        .chain([0])
        .chain(method.bytes())
    {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash ^ seed.rotate_left(17)
}

fn ks_tests(results: &[CaseResult]) -> (Vec<KsComparison>, Vec<KsComparison>) {
    let mut translation = Vec::new();
    let mut rotation = Vec::new();
    for (i, a) in results.iter().enumerate() {
        for b in results[i + 1..].iter().filter(|b| b.robot == a.robot) {
            let test = |f: fn(&super::measure::SiteError) -> f64| {
                let xa: Vec<f64> = a.sites.iter().map(f).collect();
                let xb: Vec<f64> = b.sites.iter().map(f).collect();
                ks_2samp(&xa, &xb, Alternative::TwoSided, KsMode::Auto)
                    .ok()
                    .map(|ks| KsComparison {
                        robot: a.robot.clone(),
                        a: a.key(),
                        b: b.key(),
                        statistic: ks.statistic,
                        pvalue: ks.pvalue,
                        significant: ks.pvalue < ALPHA,
                    })
            };
            translation.extend(test(|s| s.translation_error));
            rotation.extend(test(|s| s.rotation_error_deg));
        }
    }
    (translation, rotation)
}

/// The results of `config` on `scenario`.
///
/// A shorthand for [`Study::builtin`] then [`Study::run`] without progress.
///
/// # Errors
/// As [`Study::builtin`].
pub fn run_builtin(
    name: &str,
    seed: u64,
    config: &StudyConfig,
) -> Result<StudyResults, EvaluationError> {
    Ok(Study::builtin(name, seed, config)?.run(&|_, _| {}))
}
