//! Inputs the fuzzer (`fuzz/`, target `averagers`) found, kept as ordinary
//! tests: each once made an averager return a non-finite result.
//! RELIABILITY.md lists them.

use framereg_core::{Isometry3, Point3, UnitQuaternion, Vector3};
use framereg_fusion::average::{Averager, Sample, Workspace, WorkspaceMean};

/// One registration of scale 1e150 over a work volume 1e120 wide: the workspace
/// mean's scale overflowed the raw product `tr(Rᵀ A S)` into a NaN translation,
/// and its RMS figure overflowed (crash-70c85cd0).
#[test]
fn workspace_mean_of_a_huge_scale_over_a_huge_volume_is_finite() {
    let rotation =
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(35.0, -11.0, -11.0, -1e-300));
    let sample = Sample::new(Isometry3::from_parts(
        Vector3::new(-1e-300, 1e120, -18.0).into(),
        rotation,
    ))
    .with_scale(1e150);
    let center = Point3::new(-11.0, -11.0, -1e-300);
    let size = Vector3::new(1e-300, 1e120, 18.0);
    let workspace = Workspace::from_box(center - size / 2.0, center + size / 2.0);
    let mean = WorkspaceMean::new(workspace)
        .average(&[sample], None)
        .unwrap();
    let t = mean.target_from_source.translation.vector;
    assert!(t.iter().all(|c| c.is_finite()), "{t:?}");
    assert!(mean.target_from_source.rotation.angle_to(&rotation) < 1e-12);
    assert!((mean.scale / 1e150 - 1.0).abs() < 1e-12, "{}", mean.scale);
    // The mean of one sample is the sample, to the rounding of the points it
    // maps (about 1e150 times the centre's distance).
    let tolerance = 1e-12 * 1e150 * center.coords.norm();
    assert!(
        (t - Vector3::new(-1e-300, 1e120, -18.0)).norm() <= tolerance,
        "{t:?}"
    );
    let rms = mean.extra["workspace-rms"];
    assert!(rms.is_finite() && rms >= 0.0, "{rms}");
}

/// One registration with a subnormal scale (6.6e-315): the element-wise
/// mean's nearest scale came out negative (crash-d463395e).
#[test]
fn element_wise_mean_of_a_subnormal_scale_is_positive() {
    use framereg_fusion::average::ElementWise;
    let rotation =
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(-6.0, 1e-3, -44.0, 1e-150));
    let scale = f64::from_bits(0x0000_0000_500A_0AFF);
    assert!(scale > 0.0 && !scale.is_normal());
    let sample = Sample::new(Isometry3::from_parts(
        Vector3::new(-44.0, -44.0, 150.0).into(),
        rotation,
    ))
    .with_scale(scale);
    let mean = ElementWise::new().average(&[sample], None).unwrap();
    assert!(mean.scale > 0.0 && mean.scale.is_finite(), "{}", mean.scale);
    assert!(
        (mean.scale / scale - 1.0).abs() < 1e-6,
        "{} vs {scale}",
        mean.scale
    );
    assert!(mean.target_from_source.rotation.angle_to(&rotation) < 1e-12);
}

/// Registrations with the smallest subnormal scale: the workspace mean
/// returned a scale of 0 (crash-19bde938). Now a positive scale or a typed
/// error.
#[test]
fn workspace_mean_of_subnormal_scales_is_positive_or_an_error() {
    let workspace = Workspace::from_box(Point3::new(-1.0, -1.0, -1.0), Point3::new(1.0, 1.0, 1.0));
    for scale in [5e-324, 1e-320, f64::from_bits(0x0000_0000_500A_0AFF)] {
        let rotation =
            UnitQuaternion::new_normalize(nalgebra::Quaternion::new(-6.0, 1e-3, -44.0, 1e-150));
        let sample = Sample::new(Isometry3::from_parts(
            Vector3::new(-44.0, -44.0, 150.0).into(),
            rotation,
        ))
        .with_scale(scale);
        if let Ok(mean) = WorkspaceMean::new(workspace).average(&[sample], None) {
            assert!(
                mean.scale > 0.0 && mean.scale.is_finite(),
                "{scale:e}: {}",
                mean.scale
            );
        }
    }
}

/// Two registrations of scale 1e300 a quarter turn apart, over a work volume
/// 1e300 from the origin: the workspace mean's translation `b + (A − sR) c`
/// overflowed to infinity and was returned as a result (found by fuzzing the
/// averagers, crash-cb871c2e). It is a typed error now, or a finite mean.
#[test]
fn workspace_mean_whose_translation_overflows_is_an_error_not_infinite() {
    let quarter_turn =
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
    let samples = [
        Sample::new(Isometry3::identity()).with_scale(1e300),
        Sample::new(Isometry3::from_parts(Vector3::zeros().into(), quarter_turn)).with_scale(1e300),
    ];
    let center = Point3::new(1e300, 1e300, 0.0);
    let size = Vector3::new(1.0, 1.0, 1.0);
    let workspace = Workspace::from_box(center - size / 2.0, center + size / 2.0);
    match WorkspaceMean::new(workspace).average(&samples, None) {
        Ok(mean) => {
            let t = mean.target_from_source.translation.vector;
            assert!(t.iter().all(|c| c.is_finite()), "a non-finite mean: {t:?}");
        }
        Err(error) => assert!(error.to_string().contains("workspace mean"), "{error}"),
    }
}
