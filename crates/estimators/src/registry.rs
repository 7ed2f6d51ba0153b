//! The registry: every shipped estimator by a stable kebab-case name, with its
//! parameters, so that tools (the command line, benchmarks, configuration files)
//! can list the methods and build one from text.
//!
//! ```
//! use framereg_estimators::registry::{create, methods};
//! for method in methods() {
//!     println!("{:<12} {}", method.name, method.description);
//!     for param in &method.params {
//!         println!("    {}={} ({})", param.name, param.default, param.description);
//!     }
//! }
//! let estimator = create("three-point", &[("triple".into(), "best".into())])?;
//! assert_eq!(estimator.name(), "three-point");
//! # Ok::<(), framereg_core::RegistrationError>(())
//! ```
//!
//! Names and parameters are matched ignoring ASCII case and surrounding
//! whitespace, and a parameter's `-` may be written `_` (`max_iterations` names
//! `max-iterations`); [`create`] rejects an unknown name, an unknown parameter, a
//! parameter given twice and a value the method cannot use, each with a
//! [`RegistrationError`] that says what is allowed.

use serde::de::IntoDeserializer;
use serde::de::value::{Error as ValueError, StrDeserializer};
use serde::{Deserialize, Serialize};

use framereg_core::{Estimator, ParamDeclaration, ParamKind, RegistrationError};

use crate::robust::{
    Clique, CliqueParams, Gnc, GncParams, Irls, IrlsParams, Kernel, MinimalMethod, NoiseBound,
    Ransac, RansacParams, Scale, Surrogate,
};
#[cfg(feature = "convex")]
use crate::robust::{L1, Minimax, SocpParams};
use crate::{Horn, Kabsch, ThreePoint, TripleChoice, Umeyama};

// One parameter of a registered method: the registry skeleton's, shared with the
// averaging registry of `framereg-fusion`.
pub use framereg_core::ParamSpec;

/// What a listing says about an estimator beyond its name and parameters
/// (flattened into [`MethodInfo`]'s JSON object).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EstimatorDetails {
    /// Whether the method estimates a scale (with its default parameters).
    pub estimates_scale: bool,
    /// The fewest pairs the method accepts (with its default parameters).
    pub min_pairs: usize,
}

/// A registered method: what [`methods`] lists. Its `name` is the stable
/// kebab-case name [`create`] takes (and the estimator's
/// [`name`](Estimator::name)); its `details` say whether it estimates a scale
/// and how many pairs it needs.
///
/// ```
/// use framereg_estimators::registry::methods;
/// let names: Vec<String> = methods().into_iter().map(|m| m.name).collect();
/// let mut expected =
///     vec!["three-point", "kabsch", "umeyama", "horn", "ransac", "gnc", "irls", "clique"];
/// if cfg!(feature = "convex") {
///     expected.extend(["minimax", "l1"]);
/// }
/// assert_eq!(names, expected);
/// ```
pub type MethodInfo = framereg_core::MethodInfo<EstimatorDetails>;

/// Every registered method, in a stable order (the paper's method first).
///
/// ```
/// use framereg_estimators::registry::methods;
/// let umeyama = methods().into_iter().find(|m| m.name == "umeyama").unwrap();
/// assert!(umeyama.details.estimates_scale);
/// assert_eq!(umeyama.details.min_pairs, 3);
/// let three_point = methods().into_iter().find(|m| m.name == "three-point").unwrap();
/// let triple = &three_point.params[0];
/// assert_eq!((triple.name.as_str(), triple.default.as_str()), ("triple", "first"));
/// assert_eq!(triple.unit, None);
/// assert_eq!(triple.kind, framereg_core::ParamKind::Choice);
/// let ransac = methods().into_iter().find(|m| m.name == "ransac").unwrap();
/// let lengths: Vec<&str> =
///     ransac.params.iter().filter(|p| p.is_length()).map(|p| p.name.as_str()).collect();
/// assert_eq!(lengths, ["threshold"]);
/// ```
pub fn methods() -> Vec<MethodInfo> {
    ENTRIES.iter().map(Entry::info).collect()
}

/// Builds the method called `name` with `params` (`(name, value)` pairs, as text;
/// parameters not given take their defaults).
///
/// # Errors
/// - [`RegistrationError::UnknownMethod`] listing the known names;
/// - [`RegistrationError::InvalidParameter`] for a parameter the method does not
///   have, one given twice, or a value it cannot use.
///
/// ```
/// use framereg_core::RegistrationError;
/// use framereg_estimators::registry::create;
/// let kabsch = create("kabsch", &[])?;
/// assert_eq!(kabsch.name(), "kabsch");
///
/// let unknown = create("icp", &[]).unwrap_err();
/// assert!(matches!(unknown, RegistrationError::UnknownMethod { .. }));
/// let bad = create("three-point", &[("triple".into(), "worst".into())]).unwrap_err();
/// assert!(matches!(bad, RegistrationError::InvalidParameter { .. }));
/// # Ok::<(), RegistrationError>(())
/// ```
pub fn create(
    name: &str,
    params: &[(String, String)],
) -> Result<Box<dyn Estimator>, RegistrationError> {
    let wanted = name.trim();
    let entry = ENTRIES
        .iter()
        .find(|entry| entry.name.eq_ignore_ascii_case(wanted))
        .ok_or_else(|| RegistrationError::UnknownMethod {
            name: name.to_string(),
            known: ENTRIES
                .iter()
                .map(|entry| entry.name)
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    (entry.build)(&Params::resolve(entry, params)?)
}

/// A method's entry: how to list it and how to build it. Adding a method is one
/// more element of [`ENTRIES`]: its parameters with their defaults, and a `build`
/// that reads each value with [`Params::choice`] (an enum, by its serde name) or
/// [`Params::get`] (the text, to parse and report with
/// [`RegistrationError::invalid_parameter`]).
struct Entry {
    name: &'static str,
    description: &'static str,
    params: &'static [ParamDeclaration],
    build: fn(&Params<'_>) -> Result<Box<dyn Estimator>, RegistrationError>,
}

/// The speed-only option of the SVD methods
/// ([`Parallelism`](crate::parallel::Parallelism)).
const PARALLELISM: ParamDeclaration = ParamDeclaration {
    name: "parallelism",
    kind: ParamKind::Choice,
    default: "auto",
    description: "whether the pass over the pairs may use the thread pool: `auto` (parallel for many \
                  pairs), `sequential` or `parallel`; the result is the same bits",
};

const ENTRIES: &[Entry] = &[
    Entry {
        name: ThreePoint::NAME,
        description: "the paper's exact 3-point frame construction (NIST): minimal, fits three \
                      pairs exactly, the others only verify",
        params: &[ParamDeclaration {
            name: "triple",
            kind: ParamKind::Choice,
            default: "first",
            description: "which three pairs: `first` (the paper: p1, p2, p3 as numbered) or \
                          `best` (the best-conditioned triple)",
        }],
        build: |params| {
            let triple: TripleChoice = params.choice("triple")?;
            Ok(Box::new(ThreePoint::new().with_triple(triple)))
        },
    },
    Entry {
        name: crate::kabsch::NAME,
        description: "weighted least-squares rigid fit by SVD (Kabsch 1976, Arun et al. 1987): \
                      the default for noisy data",
        params: &[PARALLELISM],
        build: |params| {
            Ok(Box::new(
                Kabsch::new().with_parallelism(params.choice("parallelism")?),
            ))
        },
    },
    Entry {
        name: crate::umeyama::NAME,
        description: "weighted least-squares similarity fit, rotation, translation and one scale \
                      (Umeyama 1991): for frames of unknown or mismatched units",
        params: &[PARALLELISM],
        build: |params| {
            Ok(Box::new(
                Umeyama::new().with_parallelism(params.choice("parallelism")?),
            ))
        },
    },
    Entry {
        name: Horn::NAME,
        description: "weighted least-squares rigid fit by unit quaternion (Horn 1987): an \
                      independent check on kabsch",
        params: &[],
        build: |_| Ok(Box::new(Horn::new())),
    },
    Entry {
        name: crate::robust::ransac::NAME,
        description: "random sample consensus with MSAC scoring, local optimisation and a \
                      least-squares refit on the inliers (Fischler & Bolles 1981; Torr & Zisserman \
                      2000; Chum et al. 2003): for data with gross outliers; the threshold from \
                      the data unless given",
        params: &[
            ParamDeclaration {
                name: "threshold",
                kind: ParamKind::Length,
                default: "auto",
                description: "inlier distance: a pair is an inlier when its residual is at most \
                              this; `auto` takes ten robust sigmas from the data (heavy-tailed \
                              inlier errors reach five)",
            },
            ParamDeclaration {
                name: "confidence",
                kind: ParamKind::Number,
                default: "0.999",
                description: "probability that the samples tried include an all-inlier one, in \
                              (0, 1]; 1 draws max-iterations samples",
            },
            ParamDeclaration {
                name: "max-iterations",
                kind: ParamKind::Count,
                default: "10000",
                description: "the most hypotheses drawn; running out before the confidence is \
                              reached is a not-converged error carrying the best fit",
            },
            ParamDeclaration {
                name: "seed",
                kind: ParamKind::Count,
                default: "problem",
                description: "the sampler's seed: `problem` (the problem's seed, e.g. --seed) or \
                              an integer",
            },
            ParamDeclaration {
                name: "local-iterations",
                kind: ParamKind::Count,
                default: "10",
                description: "local-optimisation refits per new best hypothesis (0 disables)",
            },
            ParamDeclaration {
                name: "min-inliers",
                kind: ParamKind::Count,
                default: "3",
                description: "fewest inliers a consensus needs (at least 3), else a no-consensus \
                              error",
            },
            ParamDeclaration {
                name: "exhaustive-limit",
                kind: ParamKind::Count,
                default: "5000",
                description: "try every triple instead of sampling when there are at most this \
                              many (5000: up to 32 pairs; 0 never)",
            },
            ParamDeclaration {
                name: "known-inliers",
                kind: ParamKind::Indices,
                default: "none",
                description: "pairs always trusted (e.g. reference seats): 0-based indices in \
                              input order separated by `,` or `;`, or `none`",
            },
            ParamDeclaration {
                name: "minimal",
                kind: ParamKind::Choice,
                default: "kabsch",
                description: "the hypothesis solver: `kabsch` on three pairs or `three-point` \
                              (the paper's frame)",
            },
            ParamDeclaration {
                name: "parallelism",
                kind: ParamKind::Choice,
                default: "auto",
                description: "whether hypotheses may be evaluated on the thread pool: `auto`, \
                              `sequential` or `parallel`; the result is the same bits",
            },
            ParamDeclaration {
                name: "prune",
                kind: ParamKind::Choice,
                default: "none",
                description: "`clique`: first keep only the maximum clique of pairs whose \
                              distances agree between the frames (noise bound from the data); \
                              `none`: every pair",
            },
        ],
        build: |params| {
            let seed = match params.get("seed").trim() {
                text if text.eq_ignore_ascii_case("problem") => None,
                _ => Some(params.integer("seed")?),
            };
            let ransac_params = RansacParams {
                threshold: match params.get("threshold").trim() {
                    text if text.eq_ignore_ascii_case("auto") => None,
                    _ => Some(params.number("threshold")?),
                },
                confidence: params.number("confidence")?,
                max_iterations: params.count("max-iterations")?,
                seed,
                local_iterations: params.count("local-iterations")?,
                min_inliers: params.count("min-inliers")?,
                exhaustive_limit: params.integer("exhaustive-limit")?,
                known_inliers: params.indices("known-inliers")?,
                minimal_solver: params.choice::<MinimalMethod>("minimal")?,
                parallelism: params.choice("parallelism")?,
            };
            Ok(Box::new(
                Ransac::new(ransac_params)?.with_prune(params.choice("prune")?),
            ))
        },
    },
    Entry {
        name: crate::robust::gnc::NAME,
        description: "graduated non-convexity with the truncated-least-squares or Geman-McClure \
                      loss (Yang, Antonante, Tzoumas & Carlone 2020): deterministic outlier \
                      rejection with a known noise bound",
        params: &[
            ParamDeclaration {
                name: "noise-bound",
                kind: ParamKind::Length,
                default: "auto",
                description: "the largest residual of an inlier; a pair is an inlier when its final \
                              weight is at least 0.5; `auto` takes ten robust sigmas from the data",
            },
            ParamDeclaration {
                name: "surrogate",
                kind: ParamKind::Choice,
                default: "tls",
                description: "the loss: `tls` (truncated least squares, binary weights) or `gm` \
                              (Geman-McClure)",
            },
            ParamDeclaration {
                name: "mu-factor",
                kind: ParamKind::Number,
                default: "1.4",
                description: "the factor the control parameter mu changes by per step (> 1)",
            },
            ParamDeclaration {
                name: "max-iterations",
                kind: ParamKind::Count,
                default: "100",
                description: "the most weighted least-squares steps",
            },
            ParamDeclaration {
                name: "cost-tolerance",
                kind: ParamKind::Number,
                default: "1e-6",
                description: "stop when the weighted cost changes by less than this times \
                              noise-bound squared",
            },
            ParamDeclaration {
                name: "weight-tolerance",
                kind: ParamKind::Number,
                default: "1e-4",
                description: "tls: stop when every weight is within this of 0 or 1",
            },
            ParamDeclaration {
                name: "prune",
                kind: ParamKind::Choice,
                default: "none",
                description: "`clique`: first keep only the maximum clique of pairs whose \
                              distances agree between the frames (noise bound from the data); \
                              `none`: every pair",
            },
        ],
        build: |params| {
            let gnc_params = GncParams {
                noise_bound: match params.get("noise-bound").trim() {
                    text if text.eq_ignore_ascii_case("auto") => None,
                    _ => Some(params.number("noise-bound")?),
                },
                surrogate: params.choice::<Surrogate>("surrogate")?,
                mu_factor: params.number("mu-factor")?,
                max_iterations: params.count("max-iterations")?,
                cost_tolerance: params.number("cost-tolerance")?,
                weight_tolerance: params.number("weight-tolerance")?,
            };
            Ok(Box::new(
                Gnc::new(gnc_params)?.with_prune(params.choice("prune")?),
            ))
        },
    },
    Entry {
        name: crate::robust::irls::NAME,
        description: "M-estimation by iteratively reweighted least squares with a robust kernel \
                      (Holland & Welsch 1977; Huber 1981), scale from the median residual: soft \
                      weights, no noise level needed",
        params: &[
            ParamDeclaration {
                name: "kernel",
                kind: ParamKind::Choice,
                default: "cauchy",
                description: "the loss: `huber`, `cauchy`, `gm` (Geman-McClure), `tukey`, `welsch` \
                              or `l1`",
            },
            ParamDeclaration {
                name: "kernel-constant",
                kind: ParamKind::Number,
                default: "auto",
                description: "the kernel's tuning constant in scales, or `auto` (1.345, 2.3849, \
                              2.5, 4.6851, 2.9846 in the order above)",
            },
            ParamDeclaration {
                name: "scale",
                kind: ParamKind::Length,
                default: "mad",
                description: "the residual scale: `mad` (median residual / 1.5382, re-estimated \
                              every step) or a fixed length",
            },
            ParamDeclaration {
                name: "max-iterations",
                kind: ParamKind::Count,
                default: "100",
                description: "the most reweighting steps; running out is a not-converged error \
                              carrying the last fit",
            },
            ParamDeclaration {
                name: "tolerance",
                kind: ParamKind::Number,
                default: "1e-10",
                description: "converged when a step moves the fit less than this (radians plus \
                              centroid displacement over the RMS spread)",
            },
            ParamDeclaration {
                name: "inlier-bound",
                kind: ParamKind::Number,
                default: "10",
                description: "a pair is reported as an inlier when its residual is at most this \
                              many scales (10: heavy-tailed inlier errors reach five)",
            },
            ParamDeclaration {
                name: "refit",
                kind: ParamKind::Choice,
                default: "true",
                description: "return the least-squares refit on the inliers (`true`) or the \
                              M-estimate (`false`)",
            },
            ParamDeclaration {
                name: "prune",
                kind: ParamKind::Choice,
                default: "none",
                description: "`clique`: first keep only the maximum clique of pairs whose \
                              distances agree between the frames (noise bound from the data); \
                              `none`: every pair",
            },
        ],
        build: |params| {
            let kernel_constant = match params.get("kernel-constant").trim() {
                text if text.eq_ignore_ascii_case("auto") => None,
                _ => Some(params.number("kernel-constant")?),
            };
            let irls_params = IrlsParams {
                kernel: params.choice::<Kernel>("kernel")?,
                kernel_constant,
                scale: params.get("scale").parse::<Scale>()?,
                max_iterations: params.count("max-iterations")?,
                tolerance: params.number("tolerance")?,
                inlier_bound: params.number("inlier-bound")?,
                refit: match params.get("refit").trim().to_ascii_lowercase().as_str() {
                    "true" | "yes" | "1" => true,
                    "false" | "no" | "0" => false,
                    other => {
                        return Err(RegistrationError::invalid_parameter(
                            "refit",
                            format!("expected `true` or `false`, got `{other}`"),
                        ));
                    }
                },
            };
            Ok(Box::new(
                Irls::new(irls_params)?.with_prune(params.choice("prune")?),
            ))
        },
    },
    Entry {
        name: crate::robust::clique::NAME,
        description: "maximum-clique pruning of pairs whose distances agree between the frames \
                      (TEASER, Yang, Shi & Carlone 2021), then GNC-TLS and a least-squares \
                      refit: survives 99 % outliers",
        params: &[
            ParamDeclaration {
                name: "noise-bound",
                kind: ParamKind::Length,
                default: "auto",
                description: "the largest distance of an inlier's measurement from the truth \
                              (pairs are consistent when their distances agree within twice \
                              it), or `auto`: from the data (6 sigma of the clique of a coarse \
                              graph)",
            },
            ParamDeclaration {
                name: "max-nodes",
                kind: ParamKind::Count,
                default: "1000000",
                description: "the most branch-and-bound nodes per clique search; beyond it the \
                              best clique found is used and reported as not proven maximum",
            },
            ParamDeclaration {
                name: "search",
                kind: ParamKind::Choice,
                default: "sampled",
                description: "`sampled`: a seeded random subgraph first, whose clique's motion \
                              keeps every pair within the bound (not proven maximum), the full \
                              graph only when it cannot decide; `full`: always the full graph",
            },
        ],
        build: |params| {
            let clique_params = CliqueParams {
                noise_bound: params.get("noise-bound").parse::<NoiseBound>()?,
                max_nodes: params.integer("max-nodes")?,
                search: params
                    .get("search")
                    .parse::<crate::robust::prune::CliqueSearch>()?,
            };
            Ok(Box::new(Clique::new(clique_params)?))
        },
    },
    #[cfg(feature = "convex")]
    Entry {
        name: crate::robust::minimax::NAME,
        description: "the rigid fit with the smallest worst residual, by second-order-cone \
                      programs (clarabel) from the Kabsch fit: for tolerance-driven cells",
        params: SOCP_PARAMS,
        build: |params| Ok(Box::new(Minimax::new(params.socp()?)?)),
    },
    #[cfg(feature = "convex")]
    Entry {
        name: crate::robust::l1::NAME,
        description: "the rigid fit with the smallest sum of distances, by second-order-cone \
                      programs (clarabel): an independent check of irls with kernel=l1",
        params: SOCP_PARAMS,
        build: |params| Ok(Box::new(L1::new(params.socp()?)?)),
    },
];

/// The parameters of the cone-program methods (`minimax`, `l1`).
#[cfg(feature = "convex")]
const SOCP_PARAMS: &[ParamDeclaration] = &[
    ParamDeclaration {
        name: "max-iterations",
        kind: ParamKind::Count,
        default: "50",
        description: "the most cone programs solved; running out is a not-converged error \
                      carrying the best fit",
    },
    ParamDeclaration {
        name: "tolerance",
        kind: ParamKind::Number,
        default: "1e-9",
        description: "stop when the objective, or the linearised problem's prediction of it, \
                      falls by less than this fraction",
    },
    ParamDeclaration {
        name: "trust-radius",
        kind: ParamKind::Angle,
        default: "0.1",
        description: "the initial trust radius on the rotation step",
    },
];

impl Entry {
    fn info(&self) -> MethodInfo {
        let defaults = Params::defaults(self);
        // The defaults are this file's constants; a test builds every entry with them.
        let estimator = (self.build)(&defaults).expect("registry defaults must build");
        MethodInfo::new(
            self.name,
            self.description,
            self.params,
            EstimatorDetails {
                estimates_scale: estimator.estimates_scale(),
                min_pairs: estimator.min_pairs(),
            },
        )
    }
}

/// One `create` call's parameters, checked against the entry and completed with
/// the defaults: one value per declared parameter.
struct Params<'a> {
    values: Vec<(&'static str, &'a str)>,
}

impl<'a> Params<'a> {
    fn defaults(entry: &Entry) -> Params<'static> {
        Params {
            values: entry
                .params
                .iter()
                .map(|param| (param.name, param.default))
                .collect(),
        }
    }

    fn resolve(entry: &Entry, given: &'a [(String, String)]) -> Result<Self, RegistrationError> {
        let mut values: Vec<(&'static str, Option<&'a str>)> = entry
            .params
            .iter()
            .map(|param| (param.name, None))
            .collect();
        for (name, value) in given {
            let wanted = name.trim();
            let Some(slot) = values
                .iter_mut()
                .find(|(known, _)| same_name(known, wanted))
            else {
                let reason = if entry.params.is_empty() {
                    format!("`{}` takes no parameters", entry.name)
                } else {
                    let known: Vec<&str> = entry.params.iter().map(|param| param.name).collect();
                    format!(
                        "`{}` has no such parameter; it takes: {}",
                        entry.name,
                        known.join(", ")
                    )
                };
                return Err(RegistrationError::invalid_parameter(name.clone(), reason));
            };
            if slot.1.replace(value.as_str()).is_some() {
                return Err(RegistrationError::invalid_parameter(
                    slot.0,
                    format!("given more than once for `{}`", entry.name),
                ));
            }
        }
        let values = values
            .into_iter()
            .zip(entry.params)
            .map(|((name, value), param)| (name, value.unwrap_or(param.default)))
            .collect();
        Ok(Self { values })
    }

    /// The value of a declared parameter (its default when not given).
    ///
    /// # Panics
    /// When the entry does not declare `name` (a mistake in this file, caught by
    /// the registry tests).
    fn get(&self, name: &str) -> &'a str {
        self.values
            .iter()
            .find(|(known, _)| *known == name)
            .map(|(_, value)| *value)
            .unwrap_or_else(|| panic!("registry entry reads undeclared parameter `{name}`"))
    }

    /// The value of a declared parameter as a finite number.
    fn number(&self, name: &'static str) -> Result<f64, RegistrationError> {
        let text = self.get(name).trim();
        match text.parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(value),
            _ => Err(RegistrationError::invalid_parameter(
                name,
                format!("expected a finite number, got `{text}`"),
            )),
        }
    }

    /// The value of a declared parameter as a non-negative integer.
    fn integer(&self, name: &'static str) -> Result<u64, RegistrationError> {
        let text = self.get(name).trim();
        text.parse::<u64>().map_err(|_| {
            RegistrationError::invalid_parameter(
                name,
                format!("expected a non-negative integer, got `{text}`"),
            )
        })
    }

    /// The value of a declared parameter as a count.
    fn count(&self, name: &'static str) -> Result<usize, RegistrationError> {
        let value = self.integer(name)?;
        usize::try_from(value).map_err(|_| {
            RegistrationError::invalid_parameter(name, format!("{value} is too large"))
        })
    }

    /// The value of a declared parameter as a list of pair indices (`none`, or
    /// integers separated by `,`, `;` or spaces).
    fn indices(&self, name: &'static str) -> Result<Vec<usize>, RegistrationError> {
        let text = self.get(name).trim();
        if text.eq_ignore_ascii_case("none") || text.is_empty() {
            return Ok(Vec::new());
        }
        text.split([',', ';', ' '])
            .filter(|part| !part.trim().is_empty())
            .map(|part| {
                part.trim().parse::<usize>().map_err(|_| {
                    RegistrationError::invalid_parameter(
                        name,
                        format!("expected pair indices separated by `,` or `none`, got `{part}`"),
                    )
                })
            })
            .collect()
    }

    /// The parameters of a cone-program method.
    #[cfg(feature = "convex")]
    fn socp(&self) -> Result<SocpParams, RegistrationError> {
        Ok(SocpParams {
            max_iterations: self.count("max-iterations")?,
            tolerance: self.number("tolerance")?,
            trust_radius: self.number("trust-radius")?,
        })
    }

    /// The value of a declared parameter as an enum, matched against its serde
    /// names ignoring ASCII case; an [`RegistrationError::InvalidParameter`]
    /// listing the choices when it is none of them.
    fn choice<T: for<'de> Deserialize<'de>>(
        &self,
        name: &'static str,
    ) -> Result<T, RegistrationError> {
        let value = self.get(name).trim().to_ascii_lowercase();
        let deserializer: StrDeserializer<'_, ValueError> = value.as_str().into_deserializer();
        T::deserialize(deserializer)
            .map_err(|error| RegistrationError::invalid_parameter(name, error.to_string()))
    }
}

/// Whether a given parameter name matches a declared one: ignoring ASCII case, and
/// with `_` for `-` (so `max_iterations` names `max-iterations`).
fn same_name(declared: &str, given: &str) -> bool {
    declared.len() == given.len()
        && declared.bytes().zip(given.bytes()).all(|(a, b)| {
            let normal = |c: u8| {
                if c == b'_' {
                    b'-'
                } else {
                    c.to_ascii_lowercase()
                }
            };
            normal(a) == normal(b)
        })
}
