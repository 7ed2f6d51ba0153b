//! [`Warning`]: what is suspicious about a result but does not stop it.

use std::fmt;

use serde::{Deserialize, Serialize};

/// Something a human should know about an average or a fitted model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Warning {
    /// Some input rotation lies more than π/2 from the mean: the geodesic means are
    /// then not guaranteed unique, and an iterative mean may have found a local
    /// minimum (Hartley, Trumpf, Dai & Li 2013, §6).
    WideSpread {
        /// The largest angle between the mean and an input, radians.
        max_rotation: f64,
    },
    /// The matrix projected onto SO(3) was nearly rank-deficient, so the nearest
    /// rotation is not unique (inputs spread around a great circle, or a workspace
    /// that is a line).
    NonUniqueProjection {
        /// Its singular values σ₁ ≥ σ₂ ≥ σ₃.
        singular_values: [f64; 3],
    },
    /// The two largest eigenvalues of Markley's quaternion matrix are nearly equal:
    /// the mean rotation is poorly determined.
    NearlyEqualEigenvalues {
        /// λ₂/λ₁.
        ratio: f64,
    },
    /// A kernel matrix was not numerically positive definite; a diagonal jitter
    /// was added before factorising it.
    Jitter {
        /// Which matrix, e.g. `"gaussian-process kernel"`.
        what: String,
        /// The jitter added to the diagonal, relative to the matrix's largest
        /// diagonal entry.
        relative_jitter: f64,
    },
    /// A zone of a local registration was too small or degenerate to fit and its
    /// points were given to the nearest other zone.
    ZoneMerged {
        /// The zone's index in the clustering (before merging).
        zone: usize,
        /// Points it had.
        points: usize,
        /// Why it could not be fitted.
        reason: String,
    },
    /// `local --zones auto` chose the largest zone count it tried: more zones
    /// might fit better still.
    ZoneCountAtTop {
        /// The zone count chosen.
        zones: usize,
        /// The largest count of the search (the top of its range).
        top: usize,
    },
    /// The hyper-parameter search stopped at the edge of its range: the optimum
    /// may lie outside it.
    AtSearchBoundary {
        /// The parameter, e.g. `"length-scale"`.
        parameter: String,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::WideSpread { max_rotation } => write!(
                f,
                "an input rotation lies {:.1} deg from the mean (more than 90 deg): the mean may \
                 not be unique",
                max_rotation.to_degrees()
            ),
            Warning::NonUniqueProjection {
                singular_values: [a, b, c],
            } => write!(
                f,
                "the projection onto SO(3) is not unique (singular values {a:.3e}, {b:.3e}, {c:.3e})"
            ),
            Warning::NearlyEqualEigenvalues { ratio } => write!(
                f,
                "the two largest eigenvalues of the quaternion matrix are nearly equal \
                 (ratio {ratio:.6}): the mean rotation is poorly determined"
            ),
            Warning::Jitter {
                what,
                relative_jitter,
            } => write!(
                f,
                "{what}: not numerically positive definite; added {relative_jitter:.1e} (relative) \
                 to the diagonal"
            ),
            Warning::ZoneMerged {
                zone,
                points,
                reason,
            } => {
                write!(
                    f,
                    "zone {zone} ({points} points) merged into its neighbours: {reason}"
                )
            }
            Warning::ZoneCountAtTop { zones, top } => write!(
                f,
                "cross-validation chose {zones} zones, the most it tried (1 to {top}, as \
                 many as the pairs and the smallest zone allow, at most 32): more zones \
                 might fit better; give --zones N to fit more"
            ),
            Warning::AtSearchBoundary { parameter, value } => write!(
                f,
                "the {parameter} search ended at the edge of its range ({value:.4e}); the optimum \
                 may lie outside it"
            ),
        }
    }
}
