//! Property tests for the registration file: every number written reads back to
//! the same `f64` bits (whatever its magnitude), the transform read back is the
//! one written to rounding, and a matrix perturbed within the tolerance is
//! accepted and made orthonormal while one beyond it is refused.

use framereg_core::metrics::orthogonality_defect;
use framereg_core::registration_file::{ORTHONORMAL_TO_ROUNDING, ROTATION_TOLERANCE};
use framereg_core::{Isometry3, Matrix3, RegistrationFile, RegistrationFileError, Vector3};
use proptest::prelude::*;

/// Any finite `f64`, from subnormals to the largest, either sign.
fn any_finite() -> impl Strategy<Value = f64> {
    any::<f64>().prop_filter("finite", |v| v.is_finite())
}

fn rotation_vector() -> impl Strategy<Value = Vector3> {
    (-3.2f64..3.2, -3.2f64..3.2, -3.2f64..3.2).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #[test]
    fn every_number_reads_back_to_the_same_bits(
        axis_angle in rotation_vector(),
        translation in [any_finite(), any_finite(), any_finite()],
        scale in any_finite().prop_filter("positive", |s| *s > 0.0),
        variance in any_finite().prop_map(f64::abs),
        rms in any_finite(),
    ) {
        let isometry = Isometry3::new(Vector3::from(translation), axis_angle);
        let mut covariance = [[0.0; 6]; 6];
        for (i, row) in covariance.iter_mut().enumerate() {
            row[i] = variance;
        }
        let file = RegistrationFile::new(&isometry, scale)
            .with_covariance(covariance)
            .with_unit("mm")
            .with_report(&serde_json::json!({ "rms": rms }))
            .unwrap();
        let back = RegistrationFile::from_json(&file.to_json().unwrap()).unwrap();
        let bits = |file: &RegistrationFile| {
            let t = &file.target_from_source;
            t.rotation
                .iter()
                .flatten()
                .chain(&t.translation)
                .chain(std::iter::once(&file.scale))
                .chain(file.covariance.iter().flatten().flatten())
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        prop_assert_eq!(bits(&back), bits(&file));
        prop_assert_eq!(back.report["rms"].as_f64().unwrap().to_bits(), rms.to_bits());
        let loaded = back.isometry().unwrap();
        prop_assert_eq!(loaded.translation, isometry.translation);
        prop_assert!(loaded.rotation.angle_to(&isometry.rotation) < 1e-15);
    }

    #[test]
    fn small_defects_are_projected_and_large_ones_refused(
        axis_angle in rotation_vector(),
        perturbation in prop::array::uniform9(-1.0f64..1.0),
        size in -12.0f64..-3.0,
    ) {
        let rotation = Isometry3::new(Vector3::zeros(), axis_angle).rotation;
        let exact = rotation.to_rotation_matrix().into_inner();
        let noise = Matrix3::from_row_slice(&perturbation) * 10f64.powf(size);
        let matrix = exact + noise;
        let text = format!(
            r#"{{"target_from_source": {{"rotation": {:?}, "translation": [0, 0, 0]}}}}"#,
            [0, 1, 2].map(|i| [0, 1, 2].map(|j| matrix[(i, j)]))
        );
        let defect = orthogonality_defect(&matrix);
        match RegistrationFile::from_json(&text) {
            Ok(file) => {
                prop_assert!(defect <= ROTATION_TOLERANCE);
                let loaded = file.isometry().unwrap().rotation;
                let reloaded = loaded.to_rotation_matrix().into_inner();
                prop_assert!(orthogonality_defect(&reloaded) <= ORTHONORMAL_TO_ROUNDING);
                // The nearest rotation is within the perturbation of the exact one.
                prop_assert!(loaded.angle_to(&rotation) <= 3.0 * noise.norm() + 1e-15);
            }
            Err(RegistrationFileError::NotARotation { defect: reported, .. }) => {
                prop_assert!(defect > ROTATION_TOLERANCE);
                prop_assert_eq!(reported, defect);
            }
            Err(other) => prop_assert!(false, "{other}"),
        }
    }
}
