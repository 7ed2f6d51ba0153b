//! The on-disk registration file: what `framereg register --json` prints and
//! `-o FILE` writes, and what `framereg convert --registration FILE` (and any
//! later subcommand that consumes registrations) reads.
//!
//! ```json
//! {
//!   "method": "kabsch",
//!   "n_pairs": 4,
//!   "target_from_source": {
//!     "rotation": [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]],
//!     "translation": [x, y, z]
//!   },
//!   "scale": 1.0,
//!   "rms": 0.0, "max_residual": 0.0,
//!   "residuals": [...], "inliers": null, "weights": null,
//!   "diagnostics": {...}
//! }
//! ```
//!
//! The rotation is row-major; the map is `target = scale · R · source + t`.
//! Numbers are written in the shortest form that parses back to the same `f64`.
//! When reading, only `target_from_source` is required; `scale` defaults to 1
//! and every other field is optional (so a hand-written file with just the
//! transform works).

use std::path::Path;

use serde::{Deserialize, Serialize};

use framereg::core::metrics::orthogonality_defect;
use framereg::core::{Isometry3, Matrix3, Registration, Translation3, Vector3};

use super::csv_input::display_name;
use super::error::{CliError, Location};
use super::json_input::read_json;

/// The largest orthogonality defect `‖RᵀR − I‖_F` accepted for a rotation read
/// from a file: generous enough for matrices written with 9–10 significant digits
/// by other tools, far too small for a scaled or sheared matrix.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// A rigid transform as JSON: a row-major 3×3 rotation and a translation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidTransform {
    /// Row-major rotation matrix: `rotation[i][j]` is row `i`, column `j`.
    pub rotation: [[f64; 3]; 3],
    /// Translation, the caller's length unit.
    pub translation: [f64; 3],
}

impl RigidTransform {
    /// The JSON form of an isometry.
    pub fn from_isometry(isometry: &Isometry3) -> Self {
        let matrix = isometry.rotation.to_rotation_matrix().into_inner();
        let t = isometry.translation.vector;
        Self {
            rotation: [0, 1, 2].map(|i| [0, 1, 2].map(|j| matrix[(i, j)])),
            translation: [t.x, t.y, t.z],
        }
    }

    /// The isometry, after checking that the rotation is a proper rotation and
    /// every number is finite.
    ///
    /// # Errors
    /// A message saying what is wrong.
    pub fn to_isometry(self) -> Result<Isometry3, String> {
        let matrix = Matrix3::from_fn(|i, j| self.rotation[i][j]);
        if matrix
            .iter()
            .chain(&self.translation)
            .any(|v| !v.is_finite())
        {
            return Err("target_from_source holds a non-finite number".to_string());
        }
        let defect = orthogonality_defect(&matrix);
        let determinant = matrix.determinant();
        if defect > ROTATION_TOLERANCE || determinant <= 0.0 {
            return Err(format!(
                "target_from_source.rotation is not a rotation matrix: |RᵀR − I| = {defect:.3e} \
                 (at most {ROTATION_TOLERANCE:e} allowed), determinant {determinant} (must be +1)"
            ));
        }
        let rotation = framereg::core::quaternion_of_rotation(&matrix);
        let translation = Translation3::from(Vector3::from(self.translation));
        Ok(Isometry3::from_parts(translation, rotation))
    }
}

/// A registration as written by `framereg register` (see the module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegistrationFile {
    /// The estimator's registry name.
    pub method: Option<String>,
    /// Number of point pairs used.
    pub n_pairs: Option<usize>,
    /// The rigid part of the map (`H(N←R)` in the paper's notation).
    pub target_from_source: RigidTransform,
    /// The uniform scale (1 for rigid methods, and when absent).
    #[serde(default = "unit_scale")]
    pub scale: f64,
    /// RMS residual.
    pub rms: Option<f64>,
    /// Largest residual.
    pub max_residual: Option<f64>,
    /// Per-pair residuals, input order.
    pub residuals: Option<Vec<f64>>,
    /// Inlier mask, input order (`null` when the method does not classify).
    pub inliers: Option<Vec<bool>>,
    /// The final per-pair weights a robust method settled on, input order
    /// (`null` for the closed-form methods).
    pub weights: Option<Vec<f64>>,
    /// The estimator's diagnostics (structured figures plus `warnings` as
    /// human-readable strings).
    pub diagnostics: Option<serde_json::Value>,
}

fn unit_scale() -> f64 {
    1.0
}

impl RegistrationFile {
    /// The file form of a registration, with the diagnostics already rendered.
    pub fn from_registration(registration: &Registration, diagnostics: serde_json::Value) -> Self {
        Self {
            method: Some(registration.method.clone()),
            n_pairs: Some(registration.residuals.len()),
            target_from_source: RigidTransform::from_isometry(&registration.target_from_source),
            scale: registration.scale,
            rms: Some(registration.rms()),
            max_residual: Some(registration.max_residual()),
            residuals: Some(registration.residuals.clone()),
            inliers: registration.inliers.clone(),
            weights: registration.weights.clone(),
            diagnostics: Some(diagnostics),
        }
    }

    /// Reads and checks a registration file (`-` for standard input).
    ///
    /// # Errors
    /// An unreadable file, malformed JSON (with line and column), a missing
    /// `target_from_source`, a rotation that is not a rotation, or a scale that is
    /// not a positive finite number.
    pub fn load(path: &Path) -> Result<LoadedRegistration, CliError> {
        let name = display_name(path);
        let file: RegistrationFile = read_json(path, "a registration file")?;
        let target_from_source = file
            .target_from_source
            .to_isometry()
            .map_err(|message| CliError::input(Location::file(&name), message))?;
        if !(file.scale.is_finite() && file.scale > 0.0) {
            return Err(CliError::input(
                Location::file(&name),
                format!("scale must be a positive finite number, got {}", file.scale),
            ));
        }
        Ok(LoadedRegistration {
            target_from_source,
            scale: file.scale,
            file,
        })
    }
}

/// A registration file that passed its checks.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedRegistration {
    /// The file as read.
    pub file: RegistrationFile,
    /// The rigid part, checked.
    pub target_from_source: Isometry3,
    /// The scale, checked (> 0).
    pub scale: f64,
}

impl LoadedRegistration {
    /// Maps a source-frame pose into the target frame (paper, Eq. 12):
    /// position `s R p + t`, orientation `R · r`.
    pub fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        let rotation = self.target_from_source.rotation;
        let position = rotation * (pose_in_source.translation.vector * self.scale)
            + self.target_from_source.translation.vector;
        Isometry3::from_parts(
            Translation3::from(position),
            rotation * pose_in_source.rotation,
        )
    }

    /// Maps a target-frame pose back into the source frame (paper, Eq. 13):
    /// position `Rᵀ (q − t) / s`, orientation `Rᵀ · r`.
    pub fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Isometry3 {
        let inverse = self.target_from_source.rotation.inverse();
        let position = inverse
            * (pose_in_target.translation.vector - self.target_from_source.translation.vector)
            / self.scale;
        Isometry3::from_parts(
            Translation3::from(position),
            inverse * pose_in_target.rotation,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_transform_round_trips_through_json_exactly() {
        let isometry = Isometry3::new(Vector3::new(600.0, 150.0, 0.1), Vector3::new(0.1, 0.2, 0.7));
        let json = RigidTransform::from_isometry(&isometry);
        let text = serde_json::to_string(&json).unwrap();
        let back: RigidTransform = serde_json::from_str(&text).unwrap();
        assert_eq!(back, json);
        let again = back.to_isometry().unwrap();
        assert!((again.rotation.angle_to(&isometry.rotation)) < 1e-15);
        assert_eq!(again.translation, isometry.translation);
    }

    #[test]
    fn rejects_reflections_and_non_rotations() {
        let mirror = RigidTransform {
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
            translation: [0.0; 3],
        };
        assert!(mirror.to_isometry().unwrap_err().contains("determinant"));
        let stretched = RigidTransform {
            rotation: [[1.1, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            translation: [0.0; 3],
        };
        assert!(stretched.to_isometry().is_err());
    }

    #[test]
    fn pose_mapping_inverts() {
        let loaded = LoadedRegistration {
            file: RegistrationFile {
                method: None,
                n_pairs: None,
                target_from_source: RigidTransform::from_isometry(&Isometry3::identity()),
                scale: 2.0,
                rms: None,
                max_residual: None,
                residuals: None,
                inliers: None,
                weights: None,
                diagnostics: None,
            },
            target_from_source: Isometry3::new(
                Vector3::new(1.0, 2.0, 3.0),
                Vector3::new(0.3, -0.2, 0.1),
            ),
            scale: 2.0,
        };
        let pose = Isometry3::new(Vector3::new(10.0, -5.0, 7.0), Vector3::new(1.0, 0.5, 0.25));
        let back = loaded.inverse_map_pose(&loaded.map_pose(&pose));
        assert!((back.translation.vector - pose.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
    }
}
