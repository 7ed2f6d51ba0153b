//! Registration files on the command line: reading one with errors that name the
//! file (and the line and column), writing one, and mapping poses through it.
//!
//! The schema itself (`framereg-registration`, versioned, row-major rotation,
//! translation, scale, optional `[ω, ν]` covariance, method, unit) is defined once,
//! in framereg-core's [`registration_file`](framereg::core::registration_file)
//! module; `register -o`, `register --json` and `average` write it, and `convert
//! --registration` and `average` read it through [`load`].

use std::path::Path;

use framereg::core::quote;
use framereg::core::{Isometry3, RegistrationFile, RegistrationFileError, Translation3};

use super::csv_input::{display_name, read_text};
use super::error::{CliError, Location};

pub use framereg::core::RigidTransform;

/// Reads and checks a registration file (`-` for standard input): any version
/// framereg-core reads, the rotation proper, the scale positive.
///
/// # Errors
/// An unreadable file; malformed JSON or a missing `target_from_source` (at the
/// line and column); a newer schema version, a rotation that is not a rotation, a
/// bad scale or covariance (the file named).
pub fn load(path: &Path) -> Result<LoadedRegistration, CliError> {
    let name = display_name(path);
    let text = read_text(path)?;
    let file = RegistrationFile::from_json(&text).map_err(|e| located(&name, &e))?;
    let target_from_source = file.isometry().map_err(|e| located(&name, &e))?;
    Ok(LoadedRegistration {
        target_from_source,
        scale: file.scale,
        file,
    })
}

/// A registration file error as a located input error of the file `name`.
pub fn located(name: &str, error: &RegistrationFileError) -> CliError {
    match error {
        RegistrationFileError::Json {
            line,
            column,
            message,
        } => {
            let location = if *line > 0 {
                Location::field(name, *line, *column, "")
            } else {
                Location::file(name)
            };
            CliError::input(
                location,
                format!("not a registration file: {}", quote::message(message)),
            )
        }
        other => CliError::input(Location::file(name), quote::message(&other.to_string())),
    }
}

/// The file as the text written to disk or standard output (pretty JSON and a
/// final newline).
///
/// # Errors
/// A registration that the schema refuses (a non-finite number): the command
/// failed, nothing is written.
pub fn render(file: &RegistrationFile) -> Result<String, CliError> {
    let text = file
        .to_json()
        .map_err(|e| CliError::Failed(format!("cannot write the registration file: {e}")))?;
    Ok(format!("{text}\n"))
}

/// A registration file that passed its checks.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedRegistration {
    /// The file as read.
    pub file: RegistrationFile,
    /// The rigid part, checked (and made orthonormal).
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
    use framereg::core::Vector3;

    #[test]
    fn json_errors_are_located_and_others_name_the_file() {
        let error = RegistrationFile::from_json("{\n  \"target_from_source\": 5\n}").unwrap_err();
        let message = located("cell.json", &error).to_string();
        assert!(
            message.contains("cell.json, line 2") && message.contains("not a registration file"),
            "{message}"
        );
        let error = RegistrationFileError::InvalidScale { scale: 0.0 };
        let message = located("cell.json", &error).to_string();
        assert!(
            message.contains("cell.json") && message.contains("scale"),
            "{message}"
        );
    }

    #[test]
    fn pose_mapping_inverts() {
        let target_from_source =
            Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.3, -0.2, 0.1));
        let loaded = LoadedRegistration {
            file: RegistrationFile::new(&target_from_source, 2.0),
            target_from_source,
            scale: 2.0,
        };
        let pose = Isometry3::new(Vector3::new(10.0, -5.0, 7.0), Vector3::new(1.0, 0.5, 0.25));
        let back = loaded.inverse_map_pose(&loaded.map_pose(&pose));
        assert!((back.translation.vector - pose.translation.vector).norm() < 1e-12);
        assert!(back.rotation.angle_to(&pose.rotation) < 1e-12);
    }
}
