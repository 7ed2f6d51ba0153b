//! An isometry in nalgebra's quaternion layout,
//! `{"rotation": [x, y, z, w], "translation": [x, y, z]}`, read strictly: a key
//! beside those two is refused by name (issue 17), where nalgebra's own
//! deserialiser ignores it. The numbers are nalgebra's, to the bit (the
//! quaternion as written, not renormalised; the model checks do that).

use framereg_core::{Isometry3, Translation3, UnitQuaternion};
use serde::{Deserialize, Deserializer};

/// The two fields, and nothing else.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct QuaternionIsometry {
    rotation: UnitQuaternion,
    translation: Translation3,
}

impl From<QuaternionIsometry> for Isometry3 {
    fn from(fields: QuaternionIsometry) -> Self {
        Isometry3::from_parts(fields.translation, fields.rotation)
    }
}

/// `#[serde(deserialize_with = "crate::strict_isometry::deserialize")]` for an
/// [`Isometry3`] field.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Isometry3, D::Error> {
    QuaternionIsometry::deserialize(deserializer).map(Isometry3::from)
}
