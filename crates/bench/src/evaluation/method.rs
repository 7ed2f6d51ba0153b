//! [`StudyMethod`]: anything that registers or maps, as a trait object built
//! from a [`MethodSpec`] by name.
//!
//! A study hands each method a robot's [`RobotInputs`] (its registration
//! cases and its verification seats) and gets back one [`Outcome`] per case:
//! a [`Mapping`] from the robot frame to the world, or why there is none. The
//! estimators answer with a [`Registration`](framereg_core::Registration), the
//! averagers with an [`Average`](framereg_fusion::average::Average) (the
//! element-wise one with its raw, non-rigid matrix, as the paper used it), the
//! local and field models and the seat re-centring with their fusion models.

use framereg_core::{Estimator, Mapping, PointPair, Problem};
use framereg_estimators::registry;
use framereg_fusion::average::{self, Averager, Sample};
use framereg_fusion::field::{ErrorFieldModel, GpConfig, RbfConfig};
use framereg_fusion::local::{
    LocalConfig, LocalRegistrations, QueryMode, Seat, SeatAnchor, SeatConfig, SeatCorrections,
    ZoneCount,
};

use super::config::{MethodKind, MethodSpec, PAPER_CASES};
use super::error::EvaluationError;

/// A map from the robot frame to the world that a study can share between
/// threads.
pub type SharedMapping = Box<dyn Mapping + Send + Sync>;

/// What one robot offers a method.
#[derive(Debug, Clone)]
pub struct RobotInputs {
    /// The robot's id (`"r1"`).
    pub robot: String,
    /// Its registration cases by report name (`"short-hand"`), in scenario
    /// order; source = robot frame, target = world.
    pub cases: Vec<(String, Vec<PointPair>)>,
    /// Its verification seats (for `recentre`).
    pub seats: Vec<Seat>,
    /// The study's seed (for the randomised methods).
    pub seed: u64,
}

impl RobotInputs {
    /// The pairs of case `name`; `pooled` is every case's pairs together.
    pub fn case(&self, name: &str) -> Option<Vec<PointPair>> {
        if name == "pooled" {
            return Some(
                self.cases
                    .iter()
                    .flat_map(|(_, p)| p.iter().copied())
                    .collect(),
            );
        }
        self.cases
            .iter()
            .find(|(case, _)| case == name)
            .map(|(_, pairs)| pairs.clone())
    }
}

/// One registration a method made (or could not make) for one case.
pub struct Outcome {
    /// The case's report name.
    pub case: String,
    /// The registration points used.
    pub n_pairs: usize,
    /// The mapping, or why there is none.
    pub mapping: Result<SharedMapping, String>,
    /// What the method warned about.
    pub warnings: Vec<String>,
}

impl std::fmt::Debug for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Outcome")
            .field("case", &self.case)
            .field("n_pairs", &self.n_pairs)
            .field("ok", &self.mapping.is_ok())
            .field("warnings", &self.warnings)
            .finish()
    }
}

/// A registration method under study.
pub trait StudyMethod: Send + Sync + std::fmt::Debug {
    /// The name in the reports.
    fn label(&self) -> &str;

    /// What kind of method it is.
    fn kind(&self) -> MethodKind;

    /// Its registrations of one robot, one per case it runs on.
    fn register(&self, robot: &RobotInputs) -> Vec<Outcome>;
}

/// Builds the method `spec` (the `index`-th of its configuration).
///
/// ```
/// use framereg_bench::evaluation::{MethodKind, MethodSpec, build_method};
/// let method = build_method(&MethodSpec::new(MethodKind::Estimator, "kabsch"), 0)?;
/// assert_eq!(method.label(), "kabsch");
/// assert!(build_method(&MethodSpec::new(MethodKind::Estimator, "icp"), 1).is_err());
/// # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
/// ```
///
/// # Errors
/// [`EvaluationError::Method`]: an unknown name or a bad parameter.
pub fn build_method(
    spec: &MethodSpec,
    index: usize,
) -> Result<Box<dyn StudyMethod>, EvaluationError> {
    let label = spec.label();
    let fail = |message: String| EvaluationError::Method {
        index,
        label: label.clone(),
        message,
    };
    let estimator = |name: &str, params: &[(String, String)]| {
        registry::create(name, params).map_err(|e| fail(e.to_string()))
    };
    let inner = || estimator(spec.inner_estimator(), &spec.estimator_param_pairs());
    let cases = spec.cases.clone();
    Ok(match spec.kind {
        MethodKind::Estimator => {
            if spec.estimator.is_some() || !spec.estimator_params.is_empty() {
                return Err(fail(
                    "an estimator takes `params`, not `estimator`/`estimator-params`".to_string(),
                ));
            }
            Box::new(EstimatorMethod {
                label: label.clone(),
                estimator: estimator(&spec.name, &spec.param_pairs())?,
                cases,
            })
        }
        MethodKind::Average => Box::new(AverageMethod {
            label: label.clone(),
            averager: average::create(&spec.name, &spec.param_pairs())
                .map_err(|e| fail(e.to_string()))?,
            estimator: inner()?,
            sources: if cases.is_empty() {
                PAPER_CASES.iter().map(|c| (*c).to_string()).collect()
            } else {
                cases
            },
            output_case: spec
                .output_case
                .clone()
                .unwrap_or_else(|| "average".to_string()),
        }),
        MethodKind::Local => {
            if spec.name != "local" {
                return Err(fail(format!(
                    "a `local` method is named \"local\", not {:?}",
                    spec.name
                )));
            }
            let mut config = LocalConfig::new();
            for (key, value) in spec.param_pairs() {
                config = match key.as_str() {
                    "zones" => config.with_zones(
                        value
                            .parse::<ZoneCount>()
                            .map_err(|e| fail(e.to_string()))?,
                    ),
                    "mode" => config.with_mode(query_mode(&value).map_err(&fail)?),
                    _ => return Err(fail(format!("unknown parameter {key:?} (zones, mode)"))),
                };
            }
            Box::new(LocalMethod {
                label: label.clone(),
                estimator: inner()?,
                config,
                cases,
            })
        }
        MethodKind::Field => {
            if let Some((key, _)) = spec.params.iter().next() {
                return Err(fail(format!(
                    "unknown parameter {key:?} (a field takes none)"
                )));
            }
            let fitter = match spec.name.as_str() {
                "gp" => FieldFitter::Gp(GpConfig::new()),
                "tps" => FieldFitter::Tps(RbfConfig::new()),
                other => return Err(fail(format!("unknown field {other:?} (gp, tps)"))),
            };
            Box::new(FieldMethod {
                label: label.clone(),
                estimator: inner()?,
                fitter,
                cases,
            })
        }
        MethodKind::Recentre => {
            if spec.name != "recentre" {
                return Err(fail(format!(
                    "a `recentre` method is named \"recentre\", not {:?}",
                    spec.name
                )));
            }
            let mut config = SeatConfig::new();
            for (key, value) in spec.param_pairs() {
                config = match key.as_str() {
                    "anchor" => config.with_anchor(match value.as_str() {
                        "position" => SeatAnchor::Position,
                        "pose" => SeatAnchor::Pose,
                        other => return Err(fail(format!("anchor {other:?}: position or pose"))),
                    }),
                    "mode" => config.with_mode(query_mode(&value).map_err(&fail)?),
                    _ => return Err(fail(format!("unknown parameter {key:?} (anchor, mode)"))),
                };
            }
            Box::new(RecentreMethod {
                label: label.clone(),
                estimator: inner()?,
                config,
                cases,
            })
        }
    })
}

fn query_mode(text: &str) -> Result<QueryMode, String> {
    match text {
        "nearest" => Ok(QueryMode::Nearest),
        "blended" => Ok(QueryMode::Blended),
        other => Err(format!("mode {other:?}: nearest or blended")),
    }
}

/// The cases a method runs on: those it names, or every case of the robot.
fn selected_cases(robot: &RobotInputs, wanted: &[String]) -> Vec<(String, Option<Vec<PointPair>>)> {
    if wanted.is_empty() {
        robot
            .cases
            .iter()
            .map(|(name, pairs)| (name.clone(), Some(pairs.clone())))
            .collect()
    } else {
        wanted
            .iter()
            .map(|name| (name.clone(), robot.case(name)))
            .collect()
    }
}

/// What a fit of one case gives: the mapping or why not, and the warnings.
type Fitted = (Result<SharedMapping, String>, Vec<String>);

/// Runs `fit` on each case the method runs on, a missing case recorded as such.
fn each_case(
    robot: &RobotInputs,
    wanted: &[String],
    fit: impl Fn(&[PointPair]) -> Fitted,
) -> Vec<Outcome> {
    selected_cases(robot, wanted)
        .into_iter()
        .map(|(case, pairs)| {
            let Some(pairs) = pairs else {
                return missing(case);
            };
            let (mapping, warnings) = fit(&pairs);
            Outcome {
                case,
                n_pairs: pairs.len(),
                mapping,
                warnings,
            }
        })
        .collect()
}

fn missing(case: String) -> Outcome {
    Outcome {
        mapping: Err(format!("the scenario has no case {case:?} for this robot")),
        case,
        n_pairs: 0,
        warnings: Vec::new(),
    }
}

fn estimate(
    estimator: &dyn Estimator,
    pairs: &[PointPair],
    seed: u64,
) -> Result<framereg_core::Registration, String> {
    if pairs.len() < estimator.min_pairs() {
        return Err(format!(
            "needs at least {} pairs, the case has {}",
            estimator.min_pairs(),
            pairs.len()
        ));
    }
    estimator
        .estimate(&Problem::new(pairs).with_seed(seed))
        .map_err(|e| e.to_string())
}

fn warnings_of(registration: &framereg_core::Registration) -> Vec<String> {
    registration
        .diagnostics
        .warnings
        .iter()
        .map(ToString::to_string)
        .collect()
}

#[derive(Debug)]
struct EstimatorMethod {
    label: String,
    estimator: Box<dyn Estimator>,
    cases: Vec<String>,
}

impl StudyMethod for EstimatorMethod {
    fn label(&self) -> &str {
        &self.label
    }

    fn kind(&self) -> MethodKind {
        MethodKind::Estimator
    }

    fn register(&self, robot: &RobotInputs) -> Vec<Outcome> {
        each_case(robot, &self.cases, |pairs| {
            let outcome = estimate(self.estimator.as_ref(), pairs, robot.seed);
            let warnings = outcome.as_ref().map(warnings_of).unwrap_or_default();
            (outcome.map(|r| Box::new(r) as SharedMapping), warnings)
        })
    }
}

#[derive(Debug)]
struct AverageMethod {
    label: String,
    averager: Box<dyn Averager>,
    estimator: Box<dyn Estimator>,
    sources: Vec<String>,
    output_case: String,
}

impl StudyMethod for AverageMethod {
    fn label(&self) -> &str {
        &self.label
    }

    fn kind(&self) -> MethodKind {
        MethodKind::Average
    }

    fn register(&self, robot: &RobotInputs) -> Vec<Outcome> {
        let mut samples = Vec::new();
        let mut warnings = Vec::new();
        let mut n_pairs = 0;
        for case in &self.sources {
            let Some(pairs) = robot.case(case) else {
                return vec![missing(case.clone())];
            };
            match estimate(self.estimator.as_ref(), &pairs, robot.seed) {
                Ok(registration) => {
                    warnings.extend(
                        warnings_of(&registration)
                            .into_iter()
                            .map(|w| format!("{case}: {w}")),
                    );
                    samples.push(Sample::from(&registration));
                    n_pairs += pairs.len();
                }
                Err(error) => {
                    return vec![Outcome {
                        case: self.output_case.clone(),
                        n_pairs,
                        mapping: Err(format!("registering {case}: {error}")),
                        warnings,
                    }];
                }
            }
        }
        let mapping = self
            .averager
            .average(&samples, None)
            .map_err(|e| e.to_string())
            .map(|mean| match &mean.element_wise {
                // The paper's "Average": the raw mean matrix, not a rigid transform.
                Some(report) => Box::new(report.mapping()) as SharedMapping,
                None => {
                    warnings.extend(mean.warnings.iter().map(ToString::to_string));
                    Box::new(mean) as SharedMapping
                }
            });
        vec![Outcome {
            case: self.output_case.clone(),
            n_pairs,
            mapping,
            warnings,
        }]
    }
}

#[derive(Debug)]
struct LocalMethod {
    label: String,
    estimator: Box<dyn Estimator>,
    config: LocalConfig,
    cases: Vec<String>,
}

impl StudyMethod for LocalMethod {
    fn label(&self) -> &str {
        &self.label
    }

    fn kind(&self) -> MethodKind {
        MethodKind::Local
    }

    fn register(&self, robot: &RobotInputs) -> Vec<Outcome> {
        each_case(robot, &self.cases, |pairs| {
            let problem = Problem::new(pairs).with_seed(robot.seed);
            match LocalRegistrations::fit(&problem, self.estimator.as_ref(), &self.config) {
                Ok(model) => {
                    let warnings = model.warnings().iter().map(ToString::to_string).collect();
                    (Ok(Box::new(model) as SharedMapping), warnings)
                }
                Err(error) => (Err(error.to_string()), Vec::new()),
            }
        })
    }
}

#[derive(Debug)]
enum FieldFitter {
    Gp(GpConfig),
    Tps(RbfConfig),
}

#[derive(Debug)]
struct FieldMethod {
    label: String,
    estimator: Box<dyn Estimator>,
    fitter: FieldFitter,
    cases: Vec<String>,
}

impl StudyMethod for FieldMethod {
    fn label(&self) -> &str {
        &self.label
    }

    fn kind(&self) -> MethodKind {
        MethodKind::Field
    }

    fn register(&self, robot: &RobotInputs) -> Vec<Outcome> {
        each_case(robot, &self.cases, |pairs| {
            let problem = Problem::new(pairs).with_seed(robot.seed);
            let estimator = self.estimator.as_ref();
            let mapping = match &self.fitter {
                FieldFitter::Gp(config) => ErrorFieldModel::fit(&problem, estimator, config)
                    .map(|m| Box::new(m) as SharedMapping),
                FieldFitter::Tps(config) => ErrorFieldModel::fit(&problem, estimator, config)
                    .map(|m| Box::new(m) as SharedMapping),
            };
            (mapping.map_err(|e| e.to_string()), Vec::new())
        })
    }
}

#[derive(Debug)]
struct RecentreMethod {
    label: String,
    estimator: Box<dyn Estimator>,
    config: SeatConfig,
    cases: Vec<String>,
}

impl StudyMethod for RecentreMethod {
    fn label(&self) -> &str {
        &self.label
    }

    fn kind(&self) -> MethodKind {
        MethodKind::Recentre
    }

    fn register(&self, robot: &RobotInputs) -> Vec<Outcome> {
        each_case(robot, &self.cases, |pairs| {
            let outcome = estimate(self.estimator.as_ref(), pairs, robot.seed);
            let warnings = outcome.as_ref().map(warnings_of).unwrap_or_default();
            let mapping = outcome.and_then(|global| {
                if robot.seats.is_empty() {
                    return Err("the robot has no verification seats to re-centre at".to_string());
                }
                SeatCorrections::new(&global, &robot.seats, &self.config)
                    .map(|m| Box::new(m) as SharedMapping)
                    .map_err(|e| e.to_string())
            });
            (mapping, warnings)
        })
    }
}
