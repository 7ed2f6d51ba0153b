//! A [`Sample`] on disk: the registration file of framereg-core
//! ([`RegistrationFile`], schema `framereg-registration`), which `framereg
//! register -o` and `framereg average` write. The conversions both ways, and the
//! serde layouts `Sample` reads.
//!
//! A `Sample` serialises as a registration file of the current version (row-major
//! rotation, `scale`, `covariance` when it has one). It deserialises from
//! - a registration file of any version framereg-core reads, with its checks
//!   (proper rotation, positive scale, symmetric covariance; the covariance may
//!   also be nalgebra's flat column-major list of 36), or
//! - the layout `Sample` and [`Average`](super::Average) had before the schema,
//!   still what `Average` serialises to: `target_from_source` as nalgebra writes
//!   an isometry, `{"rotation": [x, y, z, w], "translation": [x, y, z]}` (a unit
//!   quaternion, scalar last), so that an average read back as a sample keeps its
//!   bits.
//!
//! Either way a key that is neither read nor one framereg writes beside the map
//! ([`is_report_key`]) is refused by name (issue 17), at the top and inside
//! `target_from_source`.

use framereg_core::registration_file::REPORT_FIELDS;
use framereg_core::{Isometry3, RegistrationFile, RegistrationFileError, RigidTransform};
use serde::Deserialize;

use super::sample::Sample;
use crate::se3::Matrix6;

impl From<&Sample> for RegistrationFile {
    /// The sample as a registration file of the current version (no method, no
    /// unit, no report).
    fn from(sample: &Sample) -> Self {
        let file = RegistrationFile::new(&sample.target_from_source, sample.scale);
        match &sample.covariance {
            Some(covariance) => file.with_covariance(rows(covariance)),
            None => file,
        }
    }
}

impl From<Sample> for RegistrationFile {
    fn from(sample: Sample) -> Self {
        RegistrationFile::from(&sample)
    }
}

impl TryFrom<&RegistrationFile> for Sample {
    type Error = RegistrationFileError;

    /// The checked transform, scale and covariance of a registration file.
    ///
    /// ```
    /// use framereg_core::{Isometry3, RegistrationFile};
    /// use framereg_fusion::average::Sample;
    /// let file = RegistrationFile::new(&Isometry3::translation(1.0, 2.0, 3.0), 1.5);
    /// let sample = Sample::try_from(&file)?;
    /// assert_eq!(sample.scale, 1.5);
    /// assert_eq!(sample.target_from_source, Isometry3::translation(1.0, 2.0, 3.0));
    /// # Ok::<(), framereg_core::RegistrationFileError>(())
    /// ```
    fn try_from(file: &RegistrationFile) -> Result<Self, RegistrationFileError> {
        file.validate()?;
        let sample = Sample::new(file.isometry()?).with_scale(file.scale);
        Ok(match &file.covariance {
            Some(covariance) => sample.with_covariance(Matrix6::from_fn(|i, j| covariance[i][j])),
            None => sample,
        })
    }
}

/// A 6×6 matrix row by row.
pub(crate) fn rows(matrix: &Matrix6) -> [[f64; 6]; 6] {
    [0, 1, 2, 3, 4, 5].map(|i| [0, 1, 2, 3, 4, 5].map(|j| matrix[(i, j)]))
}

/// The two ways a transform is laid out: the schema's matrix, or nalgebra's
/// quaternion (the layout before the schema). Both refuse a key beside
/// `rotation` and `translation`.
enum TransformLayout {
    Schema(RigidTransform),
    Quaternion(crate::strict_isometry::QuaternionIsometry),
}

impl<'de> Deserialize<'de> for TransformLayout {
    /// The layout by the rotation's shape (rows of numbers: the schema's matrix;
    /// otherwise the quaternion), then that layout's own error, which names an
    /// unknown key (an untagged enum would only say that neither layout fits).
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(deserializer)?;
        let rows = value
            .get("rotation")
            .and_then(serde_json::Value::as_array)
            .and_then(|rows| rows.first())
            .is_some_and(serde_json::Value::is_array);
        if rows {
            RigidTransform::deserialize(value)
                .map(TransformLayout::Schema)
                .map_err(D::Error::custom)
        } else {
            crate::strict_isometry::QuaternionIsometry::deserialize(value)
                .map(TransformLayout::Quaternion)
                .map_err(D::Error::custom)
        }
    }
}

/// Whether `key` is one a sample file may hold beside the ones it reads: what
/// framereg writes beside the map in a registration file (`register`'s and `average`'s
/// reports), in a serialised `Registration` and in an [`Average`](super::Average)
/// (whose fields are read back as a sample). Any other key is refused by name
/// (issue 17: a misspelt `scale` or `covariance` must not pass unnoticed).
pub(crate) fn is_report_key(key: &str) -> bool {
    // register's and average's reports, as the registration file lists them
    REPORT_FIELDS.contains(&key)
        // a serialised framereg_core::Registration, and an Average
        || SAMPLE_EXTRA_KEYS.contains(&key)
}

/// What a sample may hold beyond a registration file's report fields: a
/// serialised `Registration`'s `report`, an `Average`'s `warnings`, and the
/// schema's own fields that a sample does not use.
const SAMPLE_EXTRA_KEYS: [&str; 4] = ["report", "warnings", "method", "unit"];

/// Every key a sample file may hold, for the error message.
static KNOWN_KEYS: std::sync::LazyLock<Vec<&'static str>> = std::sync::LazyLock::new(|| {
    let mut keys = vec!["target_from_source", "scale"];
    keys.extend(REPORT_FIELDS);
    keys.extend(SAMPLE_EXTRA_KEYS);
    keys.extend(["schema", "version", "covariance"]);
    keys
});

/// The fields a sample reads; the other known keys (a registration's report,
/// [`is_report_key`]) are skipped, and any other key is refused by name.
#[derive(Deserialize)]
pub(crate) struct SampleFields {
    #[serde(default)]
    schema: Option<String>,
    #[serde(default)]
    version: Option<u64>,
    target_from_source: TransformLayout,
    #[serde(default = "unit_scale")]
    scale: f64,
    #[serde(default, with = "super::covariance_serde")]
    covariance: Option<Matrix6>,
    /// The other keys, checked against [`is_report_key`].
    #[serde(flatten)]
    others: std::collections::BTreeMap<String, serde::de::IgnoredAny>,
}

impl SampleFields {
    /// The first key that is neither read nor a known report key.
    fn unknown_key(&self) -> Option<&str> {
        self.others
            .keys()
            .map(String::as_str)
            .find(|key| !is_report_key(key))
    }
}

fn unit_scale() -> f64 {
    1.0
}

impl TryFrom<SampleFields> for Sample {
    type Error = RegistrationFileError;

    fn try_from(fields: SampleFields) -> Result<Self, RegistrationFileError> {
        if let Some(key) = fields.unknown_key() {
            // serde's own wording for an unknown field, naming the key.
            let error: serde_json::Error = serde::de::Error::unknown_field(key, &KNOWN_KEYS);
            return Err(RegistrationFileError::Json {
                line: 0,
                column: 0,
                message: error.to_string(),
            });
        }
        match fields.target_from_source {
            TransformLayout::Schema(target_from_source) => {
                let file = RegistrationFile {
                    schema: fields
                        .schema
                        .unwrap_or_else(|| framereg_core::registration_file::SCHEMA.to_string()),
                    version: fields.version.unwrap_or(0),
                    method: None,
                    unit: None,
                    target_from_source,
                    scale: fields.scale,
                    covariance: fields.covariance.as_ref().map(rows),
                    report: serde_json::Map::new(),
                };
                Sample::try_from(&file)
            }
            TransformLayout::Quaternion(target_from_source) => Ok(Sample {
                target_from_source: target_from_source.into(),
                scale: fields.scale,
                covariance: fields.covariance,
            }),
        }
    }
}

/// The layout that model files (`FusionModel`: seats, error fields) keep for the
/// registration they embed: nalgebra's quaternion layout, as before the schema,
/// because a rotation matrix written and read back is not the same quaternion to
/// the bit, and a model must load back to the same answers. Reading accepts both
/// layouts, as [`Sample`] does.
pub(crate) mod quaternion_layout {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::{Isometry3, Matrix6, Sample};

    #[derive(Serialize)]
    struct QuaternionFields<'a> {
        target_from_source: &'a Isometry3,
        #[serde(skip_serializing_if = "is_unit")]
        scale: f64,
        #[serde(
            with = "crate::average::covariance_serde",
            skip_serializing_if = "Option::is_none"
        )]
        covariance: Option<Matrix6>,
    }

    fn is_unit(scale: &f64) -> bool {
        *scale == 1.0
    }

    /// Writes `sample` with its unit quaternion; refuses a non-finite number.
    pub(crate) fn serialize<S: Serializer>(
        sample: &Sample,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        let t = &sample.target_from_source;
        let finite = t
            .rotation
            .coords
            .iter()
            .chain(t.translation.vector.iter())
            .chain(std::iter::once(&sample.scale))
            .chain(sample.covariance.iter().flat_map(|c| c.iter()))
            .all(|v| v.is_finite());
        if !finite {
            return Err(serde::ser::Error::custom(
                "the registration holds a non-finite number; a model file holds finite numbers only",
            ));
        }
        QuaternionFields {
            target_from_source: t,
            scale: sample.scale,
            covariance: sample.covariance,
        }
        .serialize(serializer)
    }

    /// Reads either layout (see [`Sample`]).
    pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Sample, D::Error> {
        Sample::deserialize(deserializer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use framereg_core::Vector3;

    #[test]
    fn a_sample_is_written_as_a_registration_file_and_read_back() {
        let mut covariance = Matrix6::identity() * 1e-6;
        covariance[(0, 3)] = 2e-7;
        covariance[(3, 0)] = 2e-7;
        let sample = Sample::new(Isometry3::new(
            Vector3::new(600.0, -150.0, 20.0),
            Vector3::new(0.1, -0.2, 0.7),
        ))
        .with_scale(1.25)
        .with_covariance(covariance);
        let text = serde_json::to_string(&sample).unwrap();
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["schema"], "framereg-registration");
        assert_eq!(value["version"], 1);
        assert_eq!(
            value["target_from_source"]["rotation"][2]
                .as_array()
                .unwrap()
                .len(),
            3
        );
        assert_eq!(value["covariance"][0][3], 2e-7);
        let file = RegistrationFile::from_json(&text).unwrap();
        let back: Sample = serde_json::from_str(&text).unwrap();
        assert_eq!(back, Sample::try_from(&file).unwrap());
        assert_eq!(back.scale, 1.25);
        assert_eq!(back.covariance, Some(covariance));
        assert_eq!(
            back.target_from_source.translation,
            sample.target_from_source.translation
        );
        assert!(
            back.target_from_source
                .rotation
                .angle_to(&sample.target_from_source.rotation)
                < 1e-15
        );
    }

    #[test]
    fn a_sample_refuses_what_the_registration_file_refuses() {
        let mirror = r#"{"target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, -1]],
                         "translation": [0, 0, 0]}}"#;
        let error = serde_json::from_str::<Sample>(mirror).unwrap_err();
        assert!(error.to_string().contains("not a rotation"), "{error}");
        let newer = r#"{"schema": "framereg-registration", "version": 9,
                        "target_from_source": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
                         "translation": [0, 0, 0]}}"#;
        let error = serde_json::from_str::<Sample>(newer).unwrap_err();
        assert!(error.to_string().contains("version 9"), "{error}");
        let mut sample = Sample::new(Isometry3::identity());
        sample.scale = f64::NAN;
        assert!(serde_json::to_string(&sample).is_err());
    }
}
