//! The averaging registry: every method by its stable name, with its parameters,
//! so that the command line (`framereg average --method NAME`) and the evaluation
//! can list them and build one from text — the same shape as
//! `framereg_estimators::registry`, on the shared skeleton of
//! `framereg_core::method_info`.

use framereg_core::{ParamDeclaration, ParamKind, Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::{
    Averager, BiInvariant, Chordal, Convergence, CovarianceFusion, ElementWise, GeodesicMedian,
    Karcher, Markley, Workspace, WorkspaceMean,
};
use crate::error::FusionError;

// One parameter of a registered method: the registry skeleton's, shared with the
// estimator registry of `framereg-estimators`.
pub use framereg_core::ParamSpec;

/// What a listing says about an averaging method beyond its name and
/// parameters (flattened into [`MethodInfo`]'s JSON object).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct AveragerDetails {
    /// Whether every input must carry a covariance.
    pub needs_covariance: bool,
}

/// A registered averaging method: its `name` is the one [`create`] takes (and
/// the averager's [`name`](Averager::name)), its `params` those [`create`]
/// accepts, its `details` whether it needs covariances.
///
/// ```
/// use framereg_fusion::average::methods;
/// let covariance = methods().into_iter().find(|m| m.name == "covariance").unwrap();
/// assert!(covariance.details.needs_covariance);
/// ```
pub type MethodInfo = framereg_core::MethodInfo<AveragerDetails>;

struct Entry {
    name: &'static str,
    description: &'static str,
    params: &'static [ParamDeclaration],
    needs_covariance: bool,
    build: fn(&Values<'_>) -> Result<Box<dyn Averager>, FusionError>,
}

const ITERATION_PARAMS: &[ParamDeclaration] = &[
    ParamDeclaration {
        name: "max-iterations",
        kind: ParamKind::Count,
        default: "100",
        description: "most iterations before giving up (the best estimate is reported)",
    },
    ParamDeclaration {
        name: "tolerance",
        kind: ParamKind::Number,
        default: "1e-12",
        description: "converged when a step is below this (radians; relative to the largest translation)",
    },
];

const MEDIAN_PARAMS: &[ParamDeclaration] = &[
    ParamDeclaration {
        name: "max-iterations",
        kind: ParamKind::Count,
        default: "1000",
        description: "most Weiszfeld iterations (convergence is linear)",
    },
    ITERATION_PARAMS[1],
];

const WORKSPACE_PARAMS: &[ParamDeclaration] = &[
    ParamDeclaration {
        name: "center",
        kind: ParamKind::LengthVector,
        default: "0,0,0",
        description: "centre of the work volume in the source frame, x,y,z",
    },
    ParamDeclaration {
        name: "size",
        kind: ParamKind::LengthVector,
        default: "1,1,1",
        description: "edge lengths of the (box) work volume, x,y,z; equal edges about the source origin give the chordal mean",
    },
];

const ENTRIES: &[Entry] = &[
    Entry {
        name: ElementWise::NAME,
        description: "the paper's element-wise 4x4 mean (not rigid; its defect is reported) and its nearest rigid transform",
        params: &[],
        needs_covariance: false,
        build: |_| Ok(Box::new(ElementWise::new())),
    },
    Entry {
        name: Chordal::NAME,
        description: "chordal L2 mean: SVD projection of the mean rotation matrix, mean translation (closed form)",
        params: &[],
        needs_covariance: false,
        build: |_| Ok(Box::new(Chordal::new())),
    },
    Entry {
        name: Markley::NAME,
        description: "quaternion eigenvector mean (Markley et al. 2007); the same rotation as chordal",
        params: &[],
        needs_covariance: false,
        build: |_| Ok(Box::new(Markley::new())),
    },
    Entry {
        name: Karcher::NAME,
        description: "geodesic L2 (Karcher) mean of the rotations, mean translation",
        params: ITERATION_PARAMS,
        needs_covariance: false,
        build: |v| Ok(Box::new(Karcher::new().with_convergence(v.convergence()?))),
    },
    Entry {
        name: BiInvariant::NAME,
        description: "bi-invariant SE(3) mean (Arsigny/Pennec): independent of both frames' origins",
        params: ITERATION_PARAMS,
        needs_covariance: false,
        build: |v| {
            Ok(Box::new(
                BiInvariant::new().with_convergence(v.convergence()?),
            ))
        },
    },
    Entry {
        name: GeodesicMedian::NAME,
        description: "geodesic L1 median (Weiszfeld): robust to one bad registration among several",
        params: MEDIAN_PARAMS,
        needs_covariance: false,
        build: |v| {
            Ok(Box::new(
                GeodesicMedian::new().with_convergence(v.convergence()?),
            ))
        },
    },
    Entry {
        name: WorkspaceMean::NAME,
        description: "the rigid transform minimising the mapped-point disagreement over the work volume (closed form)",
        params: WORKSPACE_PARAMS,
        needs_covariance: false,
        build: |v| {
            let center = v.vector("center")?;
            let size = v.vector("size")?;
            if size.iter().any(|l| *l < 0.0) || size.iter().all(|l| *l == 0.0) {
                return Err(FusionError::invalid_parameter(
                    "size",
                    "edge lengths must be >= 0 and not all zero",
                ));
            }
            let half = size / 2.0;
            let workspace =
                Workspace::from_box(Point3::from(center - half), Point3::from(center + half));
            Ok(Box::new(WorkspaceMean::new(workspace)))
        },
    },
    Entry {
        name: CovarianceFusion::NAME,
        description: "maximum-likelihood fusion of registrations with 6x6 covariances (Barfoot & Furgale 2014)",
        params: ITERATION_PARAMS,
        needs_covariance: true,
        build: |v| {
            Ok(Box::new(
                CovarianceFusion::new().with_convergence(v.convergence()?),
            ))
        },
    },
];

/// Every registered averaging method, in a stable order (the paper's first).
///
/// ```
/// use framereg_fusion::average::methods;
/// let names: Vec<String> = methods().into_iter().map(|m| m.name).collect();
/// assert_eq!(
///     names,
///     ["elementwise", "chordal", "markley", "karcher", "biinvariant", "median", "workspace", "covariance"]
/// );
/// ```
pub fn methods() -> Vec<MethodInfo> {
    ENTRIES
        .iter()
        .map(|e| {
            MethodInfo::new(
                e.name,
                e.description,
                e.params,
                AveragerDetails {
                    needs_covariance: e.needs_covariance,
                },
            )
        })
        .collect()
}

/// Builds the averaging method called `name` with `params` (`(name, value)` pairs
/// as text; names matched ignoring ASCII case and surrounding spaces).
///
/// # Errors
/// [`FusionError::UnknownMethod`] listing the known names;
/// [`FusionError::InvalidParameter`] for a parameter the method does not have, one
/// given twice, or a value it cannot use.
///
/// ```
/// use framereg_fusion::FusionError;
/// use framereg_fusion::average::create;
/// let median = create("median", &[("max-iterations".into(), "50".into())])?;
/// assert_eq!(median.name(), "median");
/// let cell = create("workspace", &[("center".into(), "600, 0, 600".into()), ("size".into(), "1200,1200,1200".into())])?;
/// assert_eq!(cell.name(), "workspace");
/// assert!(matches!(create("mean", &[]), Err(FusionError::UnknownMethod { .. })));
/// assert!(matches!(create("chordal", &[("tolerance".into(), "1".into())]), Err(FusionError::InvalidParameter { .. })));
/// # Ok::<(), FusionError>(())
/// ```
pub fn create(name: &str, params: &[(String, String)]) -> Result<Box<dyn Averager>, FusionError> {
    let wanted = name.trim();
    let entry = ENTRIES
        .iter()
        .find(|e| e.name.eq_ignore_ascii_case(wanted))
        .ok_or_else(|| FusionError::UnknownMethod {
            name: name.to_string(),
            known: ENTRIES
                .iter()
                .map(|e| e.name)
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let mut given: Vec<(&'static str, &str)> = Vec::new();
    for (key, value) in params {
        let param = entry
            .params
            .iter()
            .find(|p| p.name.eq_ignore_ascii_case(key.trim()))
            .ok_or_else(|| {
                let known: Vec<&str> = entry.params.iter().map(|p| p.name).collect();
                FusionError::invalid_parameter(
                    key.trim(),
                    if known.is_empty() {
                        format!("`{}` takes no parameters", entry.name)
                    } else {
                        format!("`{}` takes {}", entry.name, known.join(", "))
                    },
                )
            })?;
        if given.iter().any(|(n, _)| *n == param.name) {
            return Err(FusionError::invalid_parameter(param.name, "given twice"));
        }
        given.push((param.name, value.trim()));
    }
    (entry.build)(&Values { entry, given })
}

/// Parameter values of one [`create`] call, defaults filled in.
struct Values<'a> {
    entry: &'static Entry,
    given: Vec<(&'static str, &'a str)>,
}

impl Values<'_> {
    fn text(&self, name: &str) -> &str {
        self.given
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .unwrap_or_else(|| {
                self.entry
                    .params
                    .iter()
                    .find(|p| p.name == name)
                    .map_or("", |p| p.default)
            })
    }

    fn number(&self, name: &str) -> Result<f64, FusionError> {
        let text = self.text(name);
        text.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                FusionError::invalid_parameter(name, format!("`{text}` is not a finite number"))
            })
    }

    fn vector(&self, name: &str) -> Result<Vector3, FusionError> {
        let text = self.text(name);
        let parts: Vec<f64> = text
            .split(',')
            .map(|p| p.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| {
                FusionError::invalid_parameter(name, format!("`{text}` is not three numbers x,y,z"))
            })?;
        match parts.as_slice() {
            [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vector3::new(*x, *y, *z)),
            _ => Err(FusionError::invalid_parameter(
                name,
                format!("`{text}` is not three finite numbers x,y,z"),
            )),
        }
    }

    fn convergence(&self) -> Result<Convergence, FusionError> {
        let iterations = self.number("max-iterations")?;
        if iterations < 1.0 || iterations.fract() != 0.0 {
            return Err(FusionError::invalid_parameter(
                "max-iterations",
                format!("must be a whole number >= 1, got {iterations}"),
            ));
        }
        let convergence = Convergence::new()
            .with_max_iterations(iterations as usize)
            .with_tolerance(self.number("tolerance")?);
        convergence.validate()?;
        Ok(convergence)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_work_volume_parameters_are_lengths() {
        let mut lengths = Vec::new();
        for info in methods() {
            for param in &info.params {
                assert_eq!(
                    param.unit.as_deref() == Some("length"),
                    param.is_length(),
                    "{} {}",
                    info.name,
                    param.name
                );
                if param.is_length() {
                    lengths.push(format!("{} {}", info.name, param.name));
                }
            }
        }
        assert_eq!(lengths, ["workspace center", "workspace size"]);
    }

    #[test]
    fn the_json_listing_flattens_the_covariance_need() {
        let listing = serde_json::to_value(methods()).unwrap();
        let needing: Vec<&str> = listing
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["needs_covariance"] == true)
            .map(|m| m["name"].as_str().unwrap())
            .collect();
        assert_eq!(needing, ["covariance"]);
        assert_eq!(listing[0]["params"].as_array().map(Vec::len), Some(0));
        assert_eq!(listing[3]["params"][0]["kind"], "count");
    }
}
