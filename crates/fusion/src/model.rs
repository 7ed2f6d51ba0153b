//! [`FusionModel`]: any model of this crate in one serialisable type, so a file
//! written by one command (`framereg local -o MODEL.json`) can be loaded by
//! another (`framereg convert --model MODEL.json`) without knowing which kind it
//! holds.

use framereg_core::{Isometry3, Mapping, Point3};
use serde::{Deserialize, Serialize};

use crate::average::Average;
use crate::error::FusionError;
use crate::field::{GpModel, RbfModel};
use crate::local::{LocalRegistrations, SeatCorrections};

/// A fitted model of any kind, tagged by `"kind"` in JSON.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum FusionModel {
    /// An averaged registration.
    Average(Average),
    /// Local registrations (zones).
    Local(LocalRegistrations),
    /// Seat re-centring.
    Seats(SeatCorrections),
    /// A global registration corrected by a Gaussian process.
    GaussianProcess(GpModel),
    /// A global registration corrected by a thin-plate spline.
    ThinPlateSpline(RbfModel),
}

impl FusionModel {
    /// The model as JSON (pretty-printed).
    ///
    /// # Errors
    /// [`FusionError::InvalidParameter`] if serde_json cannot render it (a
    /// non-finite number).
    ///
    /// ```
    /// use framereg_core::{Isometry3, Mapping, Point3};
    /// use framereg_fusion::FusionModel;
    /// use framereg_fusion::average::{Averager, Chordal, Sample};
    /// let mean = Chordal::new().average(&[Sample::new(Isometry3::translation(1.0, 2.0, 3.0))], None)?;
    /// let text = FusionModel::Average(mean).to_json()?;
    /// let back = FusionModel::from_json(&text)?;
    /// assert_eq!(back.map_point(&Point3::origin()), Point3::new(1.0, 2.0, 3.0));
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn to_json(&self) -> Result<String, FusionError> {
        serde_json::to_string_pretty(self)
            .map_err(|e| FusionError::invalid_parameter("model", e.to_string()))
    }

    /// A model from JSON written by [`to_json`](Self::to_json).
    ///
    /// # Errors
    /// [`FusionError::UnknownKey`] for a key the model's kind does not have (at
    /// any depth, naming it); [`FusionError::InvalidParameter`] with serde_json's
    /// message (which names the line and column) for any other malformed file,
    /// or naming a rotation that is not a unit quaternion
    /// ([`check_rotations`](Self::check_rotations)).
    ///
    /// ```
    /// use framereg_fusion::{FusionError, FusionModel};
    /// let misspelt = r#"{"kind": "average", "method": "chordal", "scael": 1.0}"#;
    /// let error = FusionModel::from_json(misspelt).unwrap_err();
    /// assert!(matches!(error, FusionError::UnknownKey { ref key, .. } if key == "scael"));
    /// ```
    pub fn from_json(text: &str) -> Result<Self, FusionError> {
        let model: Self = serde_json::from_str(text).map_err(|e| model_file_error(&e))?;
        model.check_rotations()?;
        Ok(model)
    }

    /// The kind's tag, as written in `"kind"`.
    pub fn kind(&self) -> &'static str {
        match self {
            FusionModel::Average(_) => "average",
            FusionModel::Local(_) => "local",
            FusionModel::Seats(_) => "seats",
            FusionModel::GaussianProcess(_) => "gaussian-process",
            FusionModel::ThinPlateSpline(_) => "thin-plate-spline",
        }
    }

    fn mapping(&self) -> &dyn Mapping {
        match self {
            FusionModel::Average(m) => m,
            FusionModel::Local(m) => m,
            FusionModel::Seats(m) => m,
            FusionModel::GaussianProcess(m) => m,
            FusionModel::ThinPlateSpline(m) => m,
        }
    }
}

/// serde's "unknown field `key`" as [`FusionError::UnknownKey`], anything else as
/// [`FusionError::InvalidParameter`] with serde_json's message.
fn model_file_error(error: &serde_json::Error) -> FusionError {
    let message = error.to_string();
    let key = message
        .strip_prefix("unknown field `")
        .and_then(|rest| rest.split_once('`'))
        .map(|(key, _)| key.to_string());
    match key {
        Some(key) => FusionError::UnknownKey {
            key,
            line: error.line(),
            column: error.column(),
        },
        None => FusionError::invalid_parameter("model", message),
    }
}

impl Mapping for FusionModel {
    fn map_point(&self, point_in_source: &Point3) -> Point3 {
        self.mapping().map_point(point_in_source)
    }

    fn map_pose(&self, pose_in_source: &Isometry3) -> Isometry3 {
        self.mapping().map_pose(pose_in_source)
    }

    fn inverse_map_point(&self, point_in_target: &Point3) -> Option<Point3> {
        self.mapping().inverse_map_point(point_in_target)
    }

    fn inverse_map_pose(&self, pose_in_target: &Isometry3) -> Option<Isometry3> {
        self.mapping().inverse_map_pose(pose_in_target)
    }
}

impl From<Average> for FusionModel {
    fn from(model: Average) -> Self {
        FusionModel::Average(model)
    }
}

impl From<LocalRegistrations> for FusionModel {
    fn from(model: LocalRegistrations) -> Self {
        FusionModel::Local(model)
    }
}

impl From<SeatCorrections> for FusionModel {
    fn from(model: SeatCorrections) -> Self {
        FusionModel::Seats(model)
    }
}

impl From<GpModel> for FusionModel {
    fn from(model: GpModel) -> Self {
        FusionModel::GaussianProcess(model)
    }
}

impl From<RbfModel> for FusionModel {
    fn from(model: RbfModel) -> Self {
        FusionModel::ThinPlateSpline(model)
    }
}
