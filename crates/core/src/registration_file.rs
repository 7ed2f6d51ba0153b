//! [`RegistrationFile`]: the one on-disk form of a registration, schema
//! `framereg-registration` version 1. Every framereg command that writes a
//! registration (`register -o`, `register --json`, `average`) writes it, and every
//! command and crate that reads one (`convert --registration`, `average`,
//! framereg-fusion's `Sample`) reads it through [`RegistrationFile::from_json`].
//!
//! # Schema (version 1)
//! ```json
//! {
//!   "schema": "framereg-registration",
//!   "version": 1,
//!   "method": "kabsch",
//!   "unit": "mm",
//!   "target_from_source": {
//!     "rotation": [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]],
//!     "translation": [x, y, z]
//!   },
//!   "scale": 1.0,
//!   "covariance": [[6 numbers], [6 numbers], [6 numbers], [6 numbers], [6 numbers], [6 numbers]],
//!   "...": "what the writer reports beside the map"
//! }
//! ```
//!
//! - `target_from_source` (required): the rigid part of the map, `H(N←R)` in the
//!   paper's notation. `rotation` is **row-major**: `rotation[i][j]` is row `i`,
//!   column `j`. The map is `target = scale · R · source + translation`.
//! - `scale` (default 1): the uniform scale, a positive finite number (1 for rigid
//!   methods).
//! - `method` (optional, `null` when unknown): the registry name of the method
//!   that produced the registration.
//! - `unit` (optional string such as `"mm"` or `"m"`; `null` when undeclared): the
//!   length unit of the translation (and of both frames' points).
//! - `covariance` (optional; absent when unknown): the 6×6 covariance of the
//!   tangent vector `ξ = [ω (rad); ν (length)]` of a **left** perturbation in the
//!   target frame, `T = Exp(ξ) · T̄` (framereg-fusion's convention), as six rows of
//!   six numbers. It must be symmetric (to [`COVARIANCE_SYMMETRY_TOLERANCE`]
//!   relative to its largest entry) with non-negative variances.
//! - The writer's report ([`RegistrationFile::report`]), the fields of
//!   [`REPORT_FIELDS`]: `register` writes `n_pairs`, `rms`, `max_residual`,
//!   `residual_stats`, `residuals`, `names`, `inliers`, `weights` and
//!   `diagnostics`; `average` writes `n_inputs`, `inputs`, `weights`,
//!   `iterations`, `spread`, `element_wise`, `extra` and `diagnostics`. A reader
//!   keeps them and needs none of them; what they hold is not checked.
//! - Any other top-level field is refused
//!   ([`RegistrationFileError::UnknownField`], with its line and column): a
//!   misspelt `covariance` or `scale` would otherwise be dropped in silence.
//!
//! Numbers are written in the shortest form that parses back to the same `f64`
//! (the workspace builds serde_json with `float_roundtrip`), so writing and
//! reading a file loses no bit. Non-finite numbers are refused on writing
//! ([`RegistrationFileError::NonFinite`]); JSON cannot hold them anyway.
//!
//! # Checks on reading
//! The rotation must be orthonormal with determinant +1: its orthogonality defect
//! `‖RᵀR − I‖_F` at most [`ROTATION_TOLERANCE`] (generous enough for matrices
//! written with 9–10 significant digits by other tools, far too small for a
//! scaled or sheared matrix) and `det R > 0`, or the file is refused
//! ([`RegistrationFileError::NotARotation`]). A matrix orthonormal to rounding
//! (defect at most [`ORTHONORMAL_TO_ROUNDING`], as framereg writes them) is
//! converted as it stands; any other accepted matrix is first replaced by its
//! nearest rotation in the Frobenius norm, the orthogonal polar factor `U Vᵀ` of
//! its SVD `U Σ Vᵀ` (Higham 1986, "Computing the polar decomposition"), so that
//! [`RegistrationFile::isometry`] is a proper rotation to rounding.
//!
//! # Versioning
//! `schema` names the format and `version` its revision. A writer of this crate
//! always writes `schema: "framereg-registration"` and `version: `[`VERSION`].
//! A reader
//! - reads a file without `schema` and `version` as **version 0**: the files
//!   `framereg register -o` wrote before the schema had a version. They have the
//!   same fields and load to the same bits;
//! - reads versions 0 to [`VERSION`];
//! - refuses a newer version with [`RegistrationFileError::UnsupportedVersion`]
//!   (it may mean something this build does not know) and another `schema` with
//!   [`RegistrationFileError::WrongSchema`].
//!
//! A new optional field does not change the version, but older readers refuse
//! it as unknown, so a writer adds one only with the readers (here,
//! [`REPORT_FIELDS`]); a change to the meaning or layout of an existing field
//! changes the version.
//!
//! # Example
//! ```
//! use framereg_core::{Isometry3, RegistrationFile, Vector3};
//! let world_from_robot = Isometry3::new(Vector3::new(600.0, 150.0, 20.0), Vector3::new(0.1, -0.2, 0.7));
//! let file = RegistrationFile::new(&world_from_robot, 1.0)
//!     .with_method("kabsch")
//!     .with_unit("mm");
//! let text = file.to_json()?;
//! assert!(text.contains("\"schema\": \"framereg-registration\""));
//! let back = RegistrationFile::from_json(&text)?;
//! assert_eq!(back, file);
//! assert_eq!(back.unit.as_deref(), Some("mm"));
//! let loaded = back.isometry()?;
//! assert_eq!(loaded.translation, world_from_robot.translation);
//! assert!(loaded.rotation.angle_to(&world_from_robot.rotation) < 1e-15);
//! # Ok::<(), framereg_core::RegistrationFileError>(())
//! ```

use serde::{Deserialize, Serialize};

use crate::math::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use crate::matrix_to_quaternion::quaternion_of_rotation;
use crate::metrics::orthogonality_defect;

/// The `schema` field of a registration file.
pub const SCHEMA: &str = "framereg-registration";

/// The schema version this crate writes, and the newest it reads.
pub const VERSION: u32 = 1;

/// The largest orthogonality defect `‖RᵀR − I‖_F` accepted for a rotation read
/// from a file.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Up to this orthogonality defect a rotation read from a file counts as
/// orthonormal to rounding and is converted without projecting it first (8 ulps
/// of 1: the matrices framereg writes from unit quaternions are within it).
pub const ORTHONORMAL_TO_ROUNDING: f64 = 8.0 * f64::EPSILON;

/// How far a covariance may be from symmetric, relative to its largest entry.
pub const COVARIANCE_SYMMETRY_TOLERANCE: f64 = 1e-9;

/// The fields of the schema itself, which a report may not reuse.
const RESERVED_FIELDS: [&str; 7] = [
    "schema",
    "version",
    "method",
    "unit",
    "target_from_source",
    "scale",
    "covariance",
];

/// The report fields framereg's writers put beside the map (`register`,
/// `average`; see the [module docs](self)). Every version-0 file that
/// `framereg register -o` and `average -o` wrote holds only these and the
/// schema's fields.
pub const REPORT_FIELDS: [&str; 15] = [
    "n_pairs",
    "rms",
    "max_residual",
    "residual_stats",
    "residuals",
    "names",
    "inliers",
    "weights",
    "diagnostics",
    "n_inputs",
    "inputs",
    "iterations",
    "spread",
    "element_wise",
    "extra",
];

/// Whether `key` may stand at the top level of a registration file.
fn is_known_field(key: &str) -> bool {
    RESERVED_FIELDS.contains(&key) || REPORT_FIELDS.contains(&key)
}

/// What is wrong with a registration file, or with a registration that cannot be
/// written as one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RegistrationFileError {
    /// Not JSON, or JSON of the wrong shape (a missing `target_from_source`, a
    /// rotation of 2 rows, a string for a number): serde_json's message and
    /// position (line and column from 1; 0 when it gives none).
    #[error("{}{message}", position(*line, *column))]
    Json {
        /// Line of the error, from 1 (0: unknown).
        line: usize,
        /// Column of the error, from 1 (0: unknown).
        column: usize,
        /// serde_json's description, without its position.
        message: String,
    },
    /// The `schema` field names another format.
    #[error("the schema is {found:?}, not {SCHEMA:?}")]
    WrongSchema {
        /// The `schema` the file gives.
        found: String,
    },
    /// The file was written in a newer version of the schema than this build reads.
    #[error(
        "schema version {found} is newer than this framereg reads (versions 0 to \
         {supported}); read it with a newer framereg"
    )]
    UnsupportedVersion {
        /// The `version` the file gives.
        found: u64,
        /// The newest version this build reads ([`VERSION`]).
        supported: u32,
    },
    /// A top-level field that neither the schema nor framereg's writers define
    /// ([`REPORT_FIELDS`]), e.g. a misspelt `covariance`.
    #[error(
        "{}unknown field `{}` (a registration file holds the schema's fields and the \
         report fields framereg writes, nothing else)",
        position(*line, *column),
        crate::quote::name(key)
    )]
    UnknownField {
        /// The field's name.
        key: String,
        /// Line of the field, from 1 (0: unknown, e.g. a file built in memory).
        line: usize,
        /// Column just after the field's name, from 1 (0: unknown).
        column: usize,
    },
    /// `target_from_source.rotation` is not a proper rotation matrix.
    #[error(
        "target_from_source.rotation is not a rotation matrix: |RᵀR − I| = {defect:.3e} \
         (at most {tolerance:e} allowed), determinant {determinant} (must be +1)"
    )]
    NotARotation {
        /// `‖RᵀR − I‖_F`.
        defect: f64,
        /// `det R`.
        determinant: f64,
        /// [`ROTATION_TOLERANCE`].
        tolerance: f64,
    },
    /// `scale` is not a positive finite number.
    #[error("scale must be a positive finite number, got {scale}")]
    InvalidScale {
        /// The scale given.
        scale: f64,
    },
    /// The covariance is not symmetric or has a negative variance.
    #[error("covariance row {row}, column {column}: {reason}")]
    InvalidCovariance {
        /// Row of the offending entry (from 0, order `[ω, ν]`).
        row: usize,
        /// Column of the offending entry (from 0).
        column: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A number to be written is NaN or infinite (JSON cannot hold it, and a file
    /// must not pretend it is a result).
    #[error("{field} is not finite ({value}); a registration file holds finite numbers only")]
    NonFinite {
        /// Which field (`target_from_source.translation[2]`, `scale`, …).
        field: String,
        /// The value.
        value: f64,
    },
    /// A writer's report that is not a JSON object, or that reuses a field of the
    /// schema.
    #[error("the report {reason}")]
    InvalidReport {
        /// What is wrong with it.
        reason: String,
    },
}

fn position(line: usize, column: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!("line {line}, column {column}: ")
    }
}

impl RegistrationFileError {
    fn json(error: &serde_json::Error) -> Self {
        // serde_json appends the position, which the fields already carry.
        let message = error.to_string();
        let suffix = format!(" at line {} column {}", error.line(), error.column());
        let message = message.strip_suffix(&suffix).unwrap_or(&message);
        Self::Json {
            line: error.line(),
            column: error.column(),
            message: message.to_string(),
        }
    }
}

/// A rigid transform as the schema writes it: a row-major 3×3 rotation and a
/// translation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidTransform {
    /// Row-major rotation matrix: `rotation[i][j]` is row `i`, column `j`.
    pub rotation: [[f64; 3]; 3],
    /// Translation, in the file's `unit`.
    pub translation: [f64; 3],
}

impl RigidTransform {
    /// The file form of an isometry: its rotation matrix row by row.
    ///
    /// ```
    /// use framereg_core::{Isometry3, RigidTransform};
    /// let json = RigidTransform::from_isometry(&Isometry3::translation(1.0, 2.0, 3.0));
    /// assert_eq!(json.rotation[1], [0.0, 1.0, 0.0]);
    /// assert_eq!(json.translation, [1.0, 2.0, 3.0]);
    /// ```
    pub fn from_isometry(isometry: &Isometry3) -> Self {
        let matrix = isometry.rotation.to_rotation_matrix().into_inner();
        let t = isometry.translation.vector;
        Self {
            rotation: [0, 1, 2].map(|i| [0, 1, 2].map(|j| matrix[(i, j)])),
            translation: [t.x, t.y, t.z],
        }
    }

    /// The isometry, after the rotation checks of the [module docs](self): a
    /// proper rotation within [`ROTATION_TOLERANCE`], projected onto the nearest
    /// rotation when it is not orthonormal to rounding.
    ///
    /// # Errors
    /// [`RegistrationFileError::NonFinite`] for a NaN or infinity (possible only in
    /// a transform built in code), [`RegistrationFileError::NotARotation`].
    pub fn to_isometry(&self) -> Result<Isometry3, RegistrationFileError> {
        self.check_finite()?;
        let matrix = Matrix3::from_fn(|i, j| self.rotation[i][j]);
        let defect = orthogonality_defect(&matrix);
        let determinant = matrix.determinant();
        if !(defect <= ROTATION_TOLERANCE && determinant > 0.0) {
            return Err(RegistrationFileError::NotARotation {
                defect,
                determinant,
                tolerance: ROTATION_TOLERANCE,
            });
        }
        let rotation = if defect <= ORTHONORMAL_TO_ROUNDING {
            quaternion_of_rotation(&matrix)
        } else {
            UnitQuaternion::new_normalize(
                quaternion_of_rotation(&nearest_rotation(&matrix)).into_inner(),
            )
        };
        let translation = Translation3::from(Vector3::from(self.translation));
        Ok(Isometry3::from_parts(translation, rotation))
    }

    fn check_finite(&self) -> Result<(), RegistrationFileError> {
        for (i, row) in self.rotation.iter().enumerate() {
            for (j, &value) in row.iter().enumerate() {
                finite(&format!("target_from_source.rotation[{i}][{j}]"), value)?;
            }
        }
        for (i, &value) in self.translation.iter().enumerate() {
            finite(&format!("target_from_source.translation[{i}]"), value)?;
        }
        Ok(())
    }
}

/// The orthogonal polar factor `U Vᵀ` of `matrix = U Σ Vᵀ`: the rotation nearest
/// to it in the Frobenius norm when `det matrix > 0` (Higham 1986).
fn nearest_rotation(matrix: &Matrix3) -> Matrix3 {
    let svd = matrix.svd(true, true);
    match (svd.u, svd.v_t) {
        (Some(u), Some(v_t)) => u * v_t,
        // nalgebra computes both factors when asked; keep the matrix otherwise.
        _ => *matrix,
    }
}

fn finite(field: &str, value: f64) -> Result<(), RegistrationFileError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(RegistrationFileError::NonFinite {
            field: field.to_string(),
            value,
        })
    }
}

fn unit_scale() -> f64 {
    1.0
}

/// A registration file (see the [module docs](self) for the schema, its checks
/// and its versioning rule).
///
/// It serialises (with any serde format) only after [`validate`](Self::validate)
/// passes, so that no serde path writes a NaN or a reflection, and deserialises
/// with the same checks as [`from_json`](Self::from_json).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "FileFields")]
pub struct RegistrationFile {
    /// Always [`SCHEMA`] once read or built (a version-0 file has none).
    pub schema: String,
    /// The schema version the file was written in (0: before versions; this crate
    /// writes [`VERSION`]).
    pub version: u64,
    /// The registry name of the method, when known.
    pub method: Option<String>,
    /// The length unit (`"mm"`, `"m"`, …), `None` when undeclared.
    pub unit: Option<String>,
    /// The rigid part of the map, as written (see
    /// [`isometry`](Self::isometry) for the checked transform).
    pub target_from_source: RigidTransform,
    /// The uniform scale (1 for rigid registrations).
    pub scale: f64,
    /// Covariance of `ξ = [ω; ν]`, left perturbation in the target frame, row by
    /// row.
    pub covariance: Option<[[f64; 6]; 6]>,
    /// Everything else the writer reported (residuals, diagnostics, spread, …).
    pub report: serde_json::Map<String, serde_json::Value>,
}

/// The fields as they go into JSON, after the checks.
#[derive(Serialize)]
#[serde(rename = "RegistrationFile")]
struct FileFieldsOut<'a> {
    schema: &'a str,
    version: u64,
    method: &'a Option<String>,
    unit: &'a Option<String>,
    target_from_source: &'a RigidTransform,
    scale: f64,
    #[serde(skip_serializing_if = "no_covariance")]
    covariance: &'a Option<[[f64; 6]; 6]>,
    #[serde(flatten)]
    report: &'a serde_json::Map<String, serde_json::Value>,
}

fn no_covariance(covariance: &&Option<[[f64; 6]; 6]>) -> bool {
    covariance.is_none()
}

impl Serialize for RegistrationFile {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.validate().map_err(serde::ser::Error::custom)?;
        FileFieldsOut {
            schema: &self.schema,
            version: self.version,
            method: &self.method,
            unit: &self.unit,
            target_from_source: &self.target_from_source,
            scale: self.scale,
            covariance: &self.covariance,
            report: &self.report,
        }
        .serialize(serializer)
    }
}

/// The fields as they come out of JSON, before the checks.
#[derive(Deserialize)]
#[serde(rename = "RegistrationFile")]
struct FileFields {
    #[serde(default)]
    schema: Option<String>,
    #[serde(default)]
    version: Option<u64>,
    #[serde(default)]
    method: Option<String>,
    #[serde(default)]
    unit: Option<String>,
    target_from_source: RigidTransform,
    #[serde(default = "unit_scale")]
    scale: f64,
    #[serde(default)]
    covariance: Option<[[f64; 6]; 6]>,
    #[serde(flatten)]
    report: serde_json::Map<String, serde_json::Value>,
}

/// Just the fields that say which format and version a file is in, read before
/// anything else so that a newer file is refused for its version and not for a
/// layout this build does not know.
#[derive(Deserialize)]
#[serde(rename = "RegistrationFile")]
struct Header {
    #[serde(default)]
    schema: Option<serde_json::Value>,
    #[serde(default)]
    version: Option<serde_json::Value>,
}

impl Header {
    fn check(&self) -> Result<(), RegistrationFileError> {
        match &self.schema {
            None | Some(serde_json::Value::Null) => {}
            Some(serde_json::Value::String(name)) if name == SCHEMA => {}
            Some(other) => {
                return Err(RegistrationFileError::WrongSchema {
                    found: match other {
                        serde_json::Value::String(name) => name.clone(),
                        value => value.to_string(),
                    },
                });
            }
        }
        if let Some(found) = self.version.as_ref().and_then(serde_json::Value::as_u64)
            && found > u64::from(VERSION)
        {
            return Err(RegistrationFileError::UnsupportedVersion {
                found,
                supported: VERSION,
            });
        }
        Ok(())
    }
}

impl TryFrom<FileFields> for RegistrationFile {
    type Error = RegistrationFileError;

    fn try_from(fields: FileFields) -> Result<Self, RegistrationFileError> {
        Header {
            schema: fields.schema.clone().map(serde_json::Value::String),
            version: fields.version.map(serde_json::Value::from),
        }
        .check()?;
        let file = Self {
            schema: SCHEMA.to_string(),
            version: fields.version.unwrap_or(0),
            method: fields.method,
            unit: fields.unit,
            target_from_source: fields.target_from_source,
            scale: fields.scale,
            covariance: fields.covariance,
            report: fields.report,
        };
        file.validate()?;
        Ok(file)
    }
}

impl RegistrationFile {
    /// A file for `target_from_source` and `scale` in the current version, with
    /// no method, unit, covariance or report yet.
    ///
    /// ```
    /// use framereg_core::{Isometry3, RegistrationFile};
    /// let file = RegistrationFile::new(&Isometry3::identity(), 1.0);
    /// assert_eq!(file.version, 1);
    /// assert!(file.unit.is_none() && file.covariance.is_none());
    /// ```
    pub fn new(target_from_source: &Isometry3, scale: f64) -> Self {
        Self {
            schema: SCHEMA.to_string(),
            version: u64::from(VERSION),
            method: None,
            unit: None,
            target_from_source: RigidTransform::from_isometry(target_from_source),
            scale,
            covariance: None,
            report: serde_json::Map::new(),
        }
    }

    /// The same file naming the method that produced it.
    #[must_use]
    pub fn with_method(mut self, method: impl Into<String>) -> Self {
        self.method = Some(method.into());
        self
    }

    /// The same file declaring its length unit (`"mm"`, `"m"`, …).
    #[must_use]
    pub fn with_unit(mut self, unit: impl Into<String>) -> Self {
        self.unit = Some(unit.into());
        self
    }

    /// The declared unit as a [`LengthUnit`](crate::LengthUnit): `Ok(None)` when undeclared, an
    /// error for a unit framereg does not know.
    ///
    /// ```
    /// use framereg_core::{Isometry3, LengthUnit, RegistrationFile};
    /// let file = RegistrationFile::new(&Isometry3::identity(), 1.0).with_unit("m");
    /// assert_eq!(file.length_unit(), Ok(Some(LengthUnit::Metre)));
    /// ```
    ///
    /// # Errors
    /// A `unit` that is not `mm`, `m`, `um`, `in` or one of their names.
    pub fn length_unit(&self) -> Result<Option<crate::LengthUnit>, crate::unit::UnknownUnit> {
        self.unit.as_deref().map(str::parse).transpose()
    }

    /// The same file with a 6×6 covariance of `ξ = [ω; ν]` (left perturbation in
    /// the target frame), row by row.
    #[must_use]
    pub fn with_covariance(mut self, covariance: [[f64; 6]; 6]) -> Self {
        self.covariance = Some(covariance);
        self
    }

    /// The same file with the fields of `report` (which must serialise to a JSON
    /// object) added to its report.
    ///
    /// # Errors
    /// [`RegistrationFileError::InvalidReport`] when `report` is not an object or
    /// one of its fields is a field of the schema (`scale`, `unit`, …);
    /// [`RegistrationFileError::UnknownField`] for a field that is not one of
    /// [`REPORT_FIELDS`] (readers would refuse the file).
    ///
    /// ```
    /// use framereg_core::{Isometry3, RegistrationFile};
    /// let file = RegistrationFile::new(&Isometry3::identity(), 1.0)
    ///     .with_report(&serde_json::json!({ "rms": 0.01 }))?;
    /// assert_eq!(file.report["rms"], 0.01);
    /// # Ok::<(), framereg_core::RegistrationFileError>(())
    /// ```
    pub fn with_report<T: Serialize + ?Sized>(
        mut self,
        report: &T,
    ) -> Result<Self, RegistrationFileError> {
        let value =
            serde_json::to_value(report).map_err(|e| RegistrationFileError::InvalidReport {
                reason: format!("cannot be written as JSON: {e}"),
            })?;
        let serde_json::Value::Object(fields) = value else {
            return Err(RegistrationFileError::InvalidReport {
                reason: "is not a JSON object".to_string(),
            });
        };
        for (key, value) in fields {
            if RESERVED_FIELDS.contains(&key.as_str()) {
                return Err(RegistrationFileError::InvalidReport {
                    reason: format!("has a field {key:?}, which the schema defines"),
                });
            }
            if !REPORT_FIELDS.contains(&key.as_str()) {
                return Err(RegistrationFileError::UnknownField {
                    key,
                    line: 0,
                    column: 0,
                });
            }
            self.report.insert(key, value);
        }
        Ok(self)
    }

    /// Reads a registration file: its fields, then the checks of the
    /// [module docs](self). When the fields do not have the shape of this version,
    /// the header is looked at first, so that a newer version or another schema
    /// is refused for what it is and not for a layout this build does not know.
    ///
    /// # Errors
    /// [`RegistrationFileError::Json`] (with line and column) for text that is not
    /// JSON or has the wrong shape; [`WrongSchema`](RegistrationFileError::WrongSchema),
    /// [`UnsupportedVersion`](RegistrationFileError::UnsupportedVersion),
    /// [`NotARotation`](RegistrationFileError::NotARotation),
    /// [`InvalidScale`](RegistrationFileError::InvalidScale),
    /// [`InvalidCovariance`](RegistrationFileError::InvalidCovariance),
    /// [`UnknownField`](RegistrationFileError::UnknownField) (with its line and
    /// column).
    ///
    /// ```
    /// use framereg_core::{RegistrationFile, RegistrationFileError};
    /// let misspelt = "{\n  \"target_from_source\": {\"rotation\": [[1,0,0],[0,1,0],[0,0,1]], \
    ///                 \"translation\": [0,0,0]},\n  \"covariances\": null\n}";
    /// assert!(matches!(
    ///     RegistrationFile::from_json(misspelt),
    ///     Err(RegistrationFileError::UnknownField { ref key, line: 3, .. }) if key == "covariances"
    /// ));
    /// let newer = r#"{"schema": "framereg-registration", "version": 7}"#;
    /// assert!(matches!(
    ///     RegistrationFile::from_json(newer),
    ///     Err(RegistrationFileError::UnsupportedVersion { found: 7, .. })
    /// ));
    /// let truncated = "{\n  \"target_from_source\": {\n";
    /// let error = RegistrationFile::from_json(truncated).unwrap_err();
    /// assert!(matches!(error, RegistrationFileError::Json { line: 3, .. }), "{error}");
    /// ```
    pub fn from_json(text: &str) -> Result<Self, RegistrationFileError> {
        match serde_json::from_str::<FileFields>(text) {
            Ok(fields) => {
                Header {
                    schema: fields.schema.clone().map(serde_json::Value::String),
                    version: fields.version.map(serde_json::Value::from),
                }
                .check()?;
                if let Some(key) = fields.report.keys().find(|key| !is_known_field(key)) {
                    return Err(unknown_field_at(text, key));
                }
                Self::try_from(fields)
            }
            Err(error) if error.is_data() => {
                if let Ok(header) = serde_json::from_str::<Header>(text) {
                    header.check()?;
                }
                Err(RegistrationFileError::json(&error))
            }
            Err(error) => Err(RegistrationFileError::json(&error)),
        }
    }

    /// The file as pretty-printed JSON (no final newline), numbers in the shortest
    /// form that reads back to the same `f64`.
    ///
    /// # Errors
    /// [`RegistrationFileError::NonFinite`] naming the first NaN or infinity, and
    /// the other checks of [`from_json`](Self::from_json), so that what is written
    /// reads back.
    pub fn to_json(&self) -> Result<String, RegistrationFileError> {
        self.validate()?;
        serde_json::to_string_pretty(self).map_err(|e| RegistrationFileError::InvalidReport {
            reason: format!("cannot be written as JSON: {e}"),
        })
    }

    /// The checked rigid part: see [`RigidTransform::to_isometry`].
    ///
    /// # Errors
    /// As [`RigidTransform::to_isometry`].
    pub fn isometry(&self) -> Result<Isometry3, RegistrationFileError> {
        self.target_from_source.to_isometry()
    }

    /// Every check of the schema, as on reading and writing: the schema and
    /// version, the rotation, the scale, the covariance, finite numbers, and a
    /// report that does not reuse a field of the schema.
    ///
    /// # Errors
    /// The first check that fails, as [`from_json`](Self::from_json) and
    /// [`to_json`](Self::to_json) report it.
    pub fn validate(&self) -> Result<(), RegistrationFileError> {
        Header {
            schema: Some(serde_json::Value::String(self.schema.clone())),
            version: Some(serde_json::Value::from(self.version)),
        }
        .check()?;
        self.isometry()?;
        finite("scale", self.scale)?;
        if self.scale <= 0.0 {
            return Err(RegistrationFileError::InvalidScale { scale: self.scale });
        }
        if let Some(covariance) = &self.covariance {
            check_covariance(covariance)?;
        }
        if let Some(key) = self
            .report
            .keys()
            .find(|key| RESERVED_FIELDS.contains(&key.as_str()))
        {
            return Err(RegistrationFileError::InvalidReport {
                reason: format!("has a field {key:?}, which the schema defines"),
            });
        }
        if let Some(key) = self.report.keys().find(|key| !is_known_field(key)) {
            return Err(RegistrationFileError::UnknownField {
                key: key.clone(),
                line: 0,
                column: 0,
            });
        }
        Ok(())
    }
}

/// [`RegistrationFileError::UnknownField`] for `key`, at the line and column
/// where the top level of `text` names it: a second pass over the top-level
/// keys ([`KnownKeys`]) stops there, and serde_json knows the position.
fn unknown_field_at(text: &str, key: &str) -> RegistrationFileError {
    let (line, column) = match serde_json::from_str::<KnownKeys>(text) {
        Err(error) => (error.line(), error.column()),
        Ok(KnownKeys) => (0, 0),
    };
    RegistrationFileError::UnknownField {
        key: key.to_string(),
        line,
        column,
    }
}

/// The top-level keys of a file, read past their values ([`IgnoredAny`](serde::de::IgnoredAny))
/// until the first one that is not [`is_known_field`], where it stops with an
/// error: serde_json then gives the position just after that key.
struct KnownKeys;

impl<'de> Deserialize<'de> for KnownKeys {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Keys;
        impl<'de> serde::de::Visitor<'de> for Keys {
            type Value = KnownKeys;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a registration file (a JSON object)")
            }

            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<KnownKeys, A::Error> {
                while let Some(key) = map.next_key::<String>()? {
                    if !is_known_field(&key) {
                        return Err(serde::de::Error::custom("unknown field"));
                    }
                    map.next_value::<serde::de::IgnoredAny>()?;
                }
                Ok(KnownKeys)
            }
        }
        deserializer.deserialize_map(Keys)
    }
}

/// Finite, symmetric to [`COVARIANCE_SYMMETRY_TOLERANCE`] of the largest entry,
/// non-negative variances.
fn check_covariance(covariance: &[[f64; 6]; 6]) -> Result<(), RegistrationFileError> {
    for (i, row) in covariance.iter().enumerate() {
        for (j, &value) in row.iter().enumerate() {
            finite(&format!("covariance[{i}][{j}]"), value)?;
        }
    }
    let largest = covariance
        .iter()
        .flatten()
        .fold(0.0f64, |most, value| most.max(value.abs()));
    for i in 0..6 {
        if covariance[i][i] < 0.0 {
            return Err(RegistrationFileError::InvalidCovariance {
                row: i,
                column: i,
                reason: format!("the variance {} is negative", covariance[i][i]),
            });
        }
        for j in i + 1..6 {
            let (upper, lower) = (covariance[i][j], covariance[j][i]);
            if (upper - lower).abs() > COVARIANCE_SYMMETRY_TOLERANCE * largest {
                return Err(RegistrationFileError::InvalidCovariance {
                    row: i,
                    column: j,
                    reason: format!("not symmetric: {upper} here, {lower} at row {j}, column {i}"),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_transform() -> Isometry3 {
        Isometry3::new(Vector3::new(600.0, 150.0, 0.1), Vector3::new(0.1, 0.2, 0.7))
    }

    #[test]
    fn a_file_round_trips_to_the_same_bits() {
        let mut covariance = [[0.0; 6]; 6];
        for i in 0..6 {
            covariance[i][i] = 1e-6 * (i + 1) as f64 / 3.0;
        }
        covariance[0][4] = 1e-9 / 7.0;
        covariance[4][0] = 1e-9 / 7.0;
        let file = RegistrationFile::new(&sample_transform(), 1.0 + 1.0 / 3.0 * 1e-3)
            .with_method("umeyama")
            .with_unit("mm")
            .with_covariance(covariance)
            .with_report(&serde_json::json!({ "rms": 0.1 / 3.0, "residuals": [1.0 / 7.0] }))
            .unwrap();
        let text = file.to_json().unwrap();
        let back = RegistrationFile::from_json(&text).unwrap();
        assert_eq!(back, file);
        assert_eq!(back.scale.to_bits(), file.scale.to_bits());
        assert_eq!(
            back.report["rms"].as_f64().unwrap().to_bits(),
            (0.1f64 / 3.0).to_bits()
        );
        let again = back.isometry().unwrap();
        assert!(again.rotation.angle_to(&sample_transform().rotation) < 1e-15);
        assert_eq!(again.translation, sample_transform().translation);
    }

    #[test]
    fn an_undeclared_unit_is_written_as_null() {
        let text = RegistrationFile::new(&Isometry3::identity(), 1.0)
            .to_json()
            .unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["unit"], serde_json::Value::Null);
        assert_eq!(value["method"], serde_json::Value::Null);
        assert_eq!(value["version"], 1);
        assert!(value.get("covariance").is_none());
    }

    #[test]
    fn a_file_without_schema_or_version_is_version_zero() {
        let file = RegistrationFile::from_json(
            r#"{"target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                "translation": [1, 2, 3]}, "rms": 0.5}"#,
        )
        .unwrap();
        assert_eq!((file.version, file.scale), (0, 1.0));
        assert_eq!(file.schema, SCHEMA);
        assert_eq!(file.report["rms"], 0.5);
        assert_eq!(
            file.isometry().unwrap(),
            Isometry3::translation(1.0, 2.0, 3.0)
        );
    }

    #[test]
    fn newer_versions_and_other_schemas_are_refused_before_their_layout() {
        // A version-2 file may lay the rotation out differently: the version is
        // what the reader complains about.
        let newer = r#"{"schema": "framereg-registration", "version": 2,
                        "target_from_source": {"rotation": [1, 0, 0, 0]}}"#;
        assert_eq!(
            RegistrationFile::from_json(newer).unwrap_err(),
            RegistrationFileError::UnsupportedVersion {
                found: 2,
                supported: 1
            }
        );
        let model = r#"{"schema": "framereg-model", "version": 1}"#;
        let error = RegistrationFile::from_json(model).unwrap_err();
        assert_eq!(
            error,
            RegistrationFileError::WrongSchema {
                found: "framereg-model".to_string()
            }
        );
        assert!(error.to_string().contains("framereg-registration"));
    }

    #[test]
    fn shape_errors_give_line_and_column() {
        let text = "{\n  \"target_from_source\": {\n    \"rotation\": 5\n  }\n}";
        let error = RegistrationFile::from_json(text).unwrap_err();
        let RegistrationFileError::Json { line, column, .. } = &error else {
            panic!("{error:?}");
        };
        assert_eq!((*line, *column), (3, 17));
        assert!(
            error.to_string().starts_with("line 3, column 17: "),
            "{error}"
        );
        let missing = RegistrationFile::from_json(r#"{"method": "kabsch"}"#).unwrap_err();
        assert!(
            missing.to_string().contains("target_from_source"),
            "{missing}"
        );
    }

    #[test]
    fn reflections_shears_and_bad_scales_are_refused() {
        let with_rotation = |rotation: &str| {
            format!(
                r#"{{"target_from_source": {{"rotation": {rotation}, "translation": [0, 0, 0]}}}}"#
            )
        };
        let mirror = with_rotation("[[1, 0, 0], [0, 1, 0], [0, 0, -1]]");
        assert!(matches!(
            RegistrationFile::from_json(&mirror),
            Err(RegistrationFileError::NotARotation { determinant, .. }) if determinant == -1.0
        ));
        let stretched = with_rotation("[[1.1, 0, 0], [0, 1, 0], [0, 0, 1]]");
        assert!(matches!(
            RegistrationFile::from_json(&stretched),
            Err(RegistrationFileError::NotARotation { .. })
        ));
        let identity = with_rotation("[[1, 0, 0], [0, 1, 0], [0, 0, 1]]");
        let shrunk = identity.replacen('}', "}, \"scale\": -2", 1);
        assert_eq!(
            RegistrationFile::from_json(&shrunk).unwrap_err(),
            RegistrationFileError::InvalidScale { scale: -2.0 }
        );
    }

    #[test]
    fn a_rotation_with_ten_digits_is_made_orthonormal() {
        let exact = sample_transform();
        let mut transform = RigidTransform::from_isometry(&exact);
        for row in &mut transform.rotation {
            for value in row {
                *value = format!("{value:.9}").parse().unwrap();
            }
        }
        let matrix = Matrix3::from_fn(|i, j| transform.rotation[i][j]);
        assert!(orthogonality_defect(&matrix) > ORTHONORMAL_TO_ROUNDING);
        let loaded = transform.to_isometry().unwrap();
        assert!((loaded.rotation.norm() - 1.0).abs() < 4.0 * f64::EPSILON);
        let reloaded = loaded.rotation.to_rotation_matrix().into_inner();
        assert!(orthogonality_defect(&reloaded) < ORTHONORMAL_TO_ROUNDING);
        // The nearest rotation is within the rounding of the digits.
        assert!(loaded.rotation.angle_to(&exact.rotation) < 1e-9);
    }

    #[test]
    fn non_finite_numbers_are_never_written() {
        let mut file = RegistrationFile::new(&sample_transform(), 1.0);
        file.target_from_source.translation[2] = f64::NAN;
        let error = file.to_json().unwrap_err();
        assert!(
            matches!(&error, RegistrationFileError::NonFinite { field, .. }
                if field == "target_from_source.translation[2]"),
            "{error:?}"
        );
        let mut scaled = RegistrationFile::new(&sample_transform(), f64::INFINITY);
        assert!(matches!(
            scaled.to_json(),
            Err(RegistrationFileError::NonFinite { .. })
        ));
        scaled.scale = 1.0;
        let mut covariance = [[0.0; 6]; 6];
        covariance[3][3] = f64::NAN;
        let with_nan = scaled.with_covariance(covariance);
        let error = with_nan.to_json().unwrap_err();
        assert!(error.to_string().contains("covariance[3][3]"), "{error}");
        // Through serde too: no path writes it (serde_json would write `null`).
        let error = serde_json::to_string(&with_nan).unwrap_err();
        assert!(error.to_string().contains("covariance[3][3]"), "{error}");
    }

    #[test]
    fn covariances_must_be_symmetric_with_non_negative_variances() {
        let mut covariance = [[0.0; 6]; 6];
        for (i, row) in covariance.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        covariance[1][5] = 0.5;
        let file = RegistrationFile::new(&Isometry3::identity(), 1.0).with_covariance(covariance);
        assert!(matches!(
            file.to_json(),
            Err(RegistrationFileError::InvalidCovariance {
                row: 1,
                column: 5,
                ..
            })
        ));
        covariance[5][1] = 0.5;
        covariance[2][2] = -1.0;
        let file = file.with_covariance(covariance);
        assert!(matches!(
            file.to_json(),
            Err(RegistrationFileError::InvalidCovariance {
                row: 2,
                column: 2,
                ..
            })
        ));
    }

    #[test]
    fn a_report_may_not_redefine_the_schema() {
        let file = RegistrationFile::new(&Isometry3::identity(), 1.0);
        assert!(matches!(
            file.clone()
                .with_report(&serde_json::json!({ "scale": 2.0 })),
            Err(RegistrationFileError::InvalidReport { .. })
        ));
        assert!(matches!(
            file.with_report(&[1.0, 2.0]),
            Err(RegistrationFileError::InvalidReport { .. })
        ));
    }

    /// Issue 17: a misspelt or foreign top-level key was kept in the report in
    /// silence (a `covariances` left the file without its covariance).
    #[test]
    fn an_unknown_top_level_key_is_refused_with_its_position() {
        let text = RegistrationFile::new(&sample_transform(), 1.0)
            .to_json()
            .unwrap();
        let misspelt = text.replacen("\"scale\"", "\"colour\": \"red\",\n  \"scale\"", 1);
        let line = 1 + misspelt[..misspelt.find("colour").unwrap()]
            .matches('\n')
            .count();
        match RegistrationFile::from_json(&misspelt).unwrap_err() {
            RegistrationFileError::UnknownField {
                key,
                line: at,
                column,
            } => {
                assert_eq!(key, "colour");
                assert_eq!(at, line);
                // Just after the name: two spaces of indentation, the quoted name.
                assert_eq!(column, 2 + "\"colour\"".len(), "{misspelt}");
            }
            other => panic!("{other:?}"),
        }
        let message = RegistrationFile::from_json(&misspelt)
            .unwrap_err()
            .to_string();
        assert!(
            message.starts_with(&format!("line {line}, column 10: unknown field `colour`")),
            "{message}"
        );
        // A key nested in a report field is the writer's and is not checked.
        let nested = text.replacen(
            "\"scale\"",
            "\"diagnostics\": {\"anything\": 1},\n  \"scale\"",
            1,
        );
        assert!(RegistrationFile::from_json(&nested).is_ok());
        // Every report field framereg writes reads back.
        for key in REPORT_FIELDS {
            let with = text.replacen("\"scale\"", &format!("\"{key}\": null,\n  \"scale\""), 1);
            assert!(RegistrationFile::from_json(&with).is_ok(), "{key}");
        }
    }

    #[test]
    fn a_newer_version_is_refused_for_its_version_not_its_new_keys() {
        let text = "{\"schema\": \"framereg-registration\", \"version\": 2, \"new_field\": 1, \
                    \"target_from_source\": {\"rotation\": [[1,0,0],[0,1,0],[0,0,1]], \"translation\": [0,0,0]}}";
        assert!(matches!(
            RegistrationFile::from_json(text),
            Err(RegistrationFileError::UnsupportedVersion { found: 2, .. })
        ));
    }

    #[test]
    fn a_report_field_no_reader_knows_is_refused_on_writing() {
        let file = RegistrationFile::new(&Isometry3::identity(), 1.0);
        assert!(matches!(
            file.clone().with_report(&serde_json::json!({ "colour": 1 })),
            Err(RegistrationFileError::UnknownField { ref key, line: 0, .. }) if key == "colour"
        ));
        let mut built = file;
        built.report.insert("colour".into(), serde_json::json!(1));
        assert!(matches!(
            built.to_json(),
            Err(RegistrationFileError::UnknownField { .. })
        ));
    }
}
