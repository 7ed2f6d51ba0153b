//! The rotations of a fusion model read from a file must be unit quaternions.
//!
//! nalgebra reads a `UnitQuaternion` (`[i, j, k, w]` in JSON) as written, without
//! normalising it: a zero or unnormalised quaternion read from a hand-edited
//! model would map every pose to NaN or to a scaled "rotation". [`FusionModel`]
//! therefore checks every `rotation` of four numbers after reading.

use serde_json::Value;

use crate::error::FusionError;
use crate::model::FusionModel;

/// How far from 1 the norm of a read quaternion may be (the rotation files'
/// orthonormality tolerance, 1e-6).
pub const UNIT_QUATERNION_TOLERANCE: f64 = 1e-6;

impl FusionModel {
    /// Checks that every rotation of the model (every `rotation` field of four
    /// numbers, nalgebra's `[i, j, k, w]`) is a unit quaternion to within
    /// [`UNIT_QUATERNION_TOLERANCE`], and that every number is finite.
    ///
    /// # Errors
    /// [`FusionError::InvalidParameter`] naming the field's path in the JSON
    /// (e.g. `zones[2].target_from_source.rotation`) and the norm found.
    ///
    /// ```
    /// use framereg_core::Isometry3;
    /// use framereg_fusion::FusionModel;
    /// use framereg_fusion::average::{Averager, Chordal, Sample};
    /// let mean = Chordal::new().average(&[Sample::new(Isometry3::translation(1.0, 2.0, 3.0))], None)?;
    /// let model = FusionModel::Average(mean);
    /// model.check_rotations()?;
    /// # Ok::<(), framereg_fusion::FusionError>(())
    /// ```
    pub fn check_rotations(&self) -> Result<(), FusionError> {
        let value = serde_json::to_value(self)
            .map_err(|e| FusionError::invalid_parameter("model", e.to_string()))?;
        check_value(&value, &mut String::new())
    }
}

fn check_value(value: &Value, path: &mut String) -> Result<(), FusionError> {
    match value {
        Value::Object(map) => {
            for (key, item) in map {
                let length = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
                if key == "rotation" {
                    check_quaternion(item, path)?;
                }
                check_value(item, path)?;
                path.truncate(length);
            }
        }
        Value::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                let length = path.len();
                path.push_str(&format!("[{index}]"));
                check_value(item, path)?;
                path.truncate(length);
            }
        }
        // serde_json writes a non-finite number as null: a model holding one
        // cannot have come from a finite fit.
        _ => {}
    }
    Ok(())
}

fn check_quaternion(value: &Value, path: &str) -> Result<(), FusionError> {
    let Value::Array(items) = value else {
        return Ok(());
    };
    if items.len() != 4 {
        return Ok(());
    }
    let numbers: Vec<f64> = items.iter().filter_map(Value::as_f64).collect();
    if numbers.len() != 4 {
        return Err(FusionError::invalid_parameter(
            path,
            "a rotation quaternion needs four finite numbers",
        ));
    }
    let norm = numbers.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !norm.is_finite() || (norm - 1.0).abs() > UNIT_QUATERNION_TOLERANCE {
        return Err(FusionError::invalid_parameter(
            path,
            format!(
                "the rotation quaternion [i, j, k, w] = {numbers:?} has norm {norm:e}, not 1 \
                 (within {UNIT_QUATERNION_TOLERANCE:e}): not a rotation"
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use framereg_core::Isometry3;

    use crate::average::{Averager, Chordal, Sample};
    use crate::model::FusionModel;

    /// A zero and an unnormalised quaternion typed into a model file are refused
    /// with the field named, not read into NaN or scaled poses.
    #[test]
    fn zero_and_unnormalised_quaternions_are_refused() {
        let mean = Chordal::new()
            .average(&[Sample::new(Isometry3::translation(1.0, 2.0, 3.0))], None)
            .unwrap();
        let mut value = serde_json::to_value(FusionModel::Average(mean)).unwrap();
        let mut with_rotation = |rotation: [f64; 4]| {
            *find_rotation(&mut value).expect("the model has a rotation") =
                serde_json::json!(rotation);
            FusionModel::from_json(&serde_json::to_string(&value).unwrap())
        };
        for bad in [[0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 2.0]] {
            let error = with_rotation(bad).unwrap_err().to_string();
            assert!(
                error.contains("rotation") && error.contains("norm"),
                "{error}"
            );
        }
        assert!(with_rotation([0.0, 0.0, 0.0, 1.0]).is_ok());
    }

    fn find_rotation(value: &mut serde_json::Value) -> Option<&mut serde_json::Value> {
        match value {
            serde_json::Value::Object(map) => {
                if map
                    .get("rotation")
                    .is_some_and(|r| r.as_array().is_some_and(|a| a.len() == 4))
                {
                    return map.get_mut("rotation");
                }
                map.values_mut().find_map(find_rotation)
            }
            serde_json::Value::Array(items) => items.iter_mut().find_map(find_rotation),
            _ => None,
        }
    }
}
