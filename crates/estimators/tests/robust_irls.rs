//! `Irls`: conformance with every kernel, the accuracy set of the issue (Cauchy and
//! Geman–McClure within 1e-4 rad and 0.1 mm of Kabsch-on-inliers up to 30 %
//! outliers), the fixed scale, the L1 kernel against the cone-program `L1`, and
//! the error paths.

mod robust_support;

use framereg_core::testkit::conformance;
use framereg_core::{Estimator, RegistrationError};
use framereg_estimators::registry::create;
#[cfg(feature = "convex")]
use framereg_estimators::robust::L1;
use framereg_estimators::robust::{Irls, IrlsParams, Kernel, Scale};
use robust_support::{Contaminated, NOISE, distance};

fn irls(kernel: Kernel) -> Irls {
    Irls::new(IrlsParams::default().with_kernel(kernel)).unwrap()
}

#[test]
fn conformance_with_every_kernel_and_a_fixed_scale() {
    for kernel in Kernel::ALL {
        conformance(&irls(kernel));
    }
    conformance(&Irls::new(IrlsParams::default().with_scale(Scale::Fixed(0.5))).unwrap());
}

#[test]
fn cauchy_and_geman_mcclure_hold_up_to_thirty_percent() {
    for (k, ratio) in [0.1, 0.3].into_iter().enumerate() {
        let data = Contaminated::new(1000, ratio, 200 + k as u64);
        let reference = data.reference();
        for kernel in [Kernel::Cauchy, Kernel::GemanMcClure] {
            let registration = irls(kernel).estimate(&data.problem()).unwrap();
            let (rotation, translation) = distance(
                &registration.target_from_source,
                &reference.target_from_source,
            );
            assert!(
                rotation < 1e-4 && translation < 0.1,
                "{kernel} at {ratio}: {rotation:e} rad, {translation:e} mm"
            );
            // The scale estimates the per-axis noise (over-estimating it as the
            // outliers push the median up the inliers' distribution).
            let scale = registration.extra()["scale"];
            assert!(
                scale > 0.8 * NOISE && scale < 1.5 * NOISE,
                "{kernel} at {ratio}: scale {scale}"
            );
            // Every true outlier is flagged and weighted down to nothing.
            let mask = registration.inliers.as_ref().unwrap();
            let weights = registration.weights.as_ref().unwrap();
            for i in 0..data.pairs.len() {
                if !data.inliers[i] {
                    assert!(
                        !mask[i] && weights[i] < 1e-3,
                        "{kernel} at {ratio}: pair {i}"
                    );
                }
            }
            assert!(registration.iterations().unwrap() < 100);
        }
    }
}

#[test]
fn a_fixed_scale_is_used_as_given() {
    let data = Contaminated::new(300, 0.2, 5);
    let fixed = Irls::new(IrlsParams::default().with_scale(Scale::Fixed(NOISE))).unwrap();
    let registration = fixed.estimate(&data.problem()).unwrap();
    assert_eq!(registration.extra()["scale"], NOISE);
    let (rotation, translation) = distance(
        &registration.target_from_source,
        &data.reference().target_from_source,
    );
    assert!(
        rotation < 1e-4 && translation < 0.1,
        "{rotation:e} {translation:e}"
    );
}

#[cfg(feature = "convex")] // the cone-program `L1` is behind the default-on feature
#[test]
fn the_l1_kernel_reaches_the_cone_program_optimum() {
    let data = Contaminated::new(150, 0.2, 11);
    let reweighted = Irls::new(
        IrlsParams::default()
            .with_kernel(Kernel::L1)
            .with_max_iterations(2000)
            .with_tolerance(1e-13)
            // The M-estimate itself, not the least-squares refit on its inliers.
            .with_refit(false),
    )
    .unwrap()
    .estimate(&data.problem())
    .unwrap();
    let conic = L1::default().estimate(&data.problem()).unwrap();
    let (rotation, translation) =
        distance(&reweighted.target_from_source, &conic.target_from_source);
    assert!(
        rotation < 1e-6 && translation < 1e-3,
        "{rotation:e} rad, {translation:e} mm"
    );
    let sum = |r: &framereg_core::Registration| r.residuals.iter().sum::<f64>();
    let relative = (sum(&reweighted) - sum(&conic)).abs() / sum(&conic);
    assert!(relative < 1e-8, "sums of distances differ by {relative:e}");
}

#[test]
fn running_out_of_iterations_keeps_the_best_estimate() {
    let data = Contaminated::new(200, 0.3, 3);
    let one = Irls::new(IrlsParams::default().with_max_iterations(1)).unwrap();
    match one.estimate(&data.problem()) {
        Err(RegistrationError::NotConverged { iterations, best }) => {
            assert_eq!(iterations, 1);
            assert_eq!(best.inliers.as_ref().map(Vec::len), Some(200));
            assert_eq!(best.weights.as_ref().map(Vec::len), Some(200));
            assert_eq!(best.iterations(), Some(1));
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn parameters_are_checked_on_construction_and_in_the_registry() {
    for params in [
        IrlsParams::default().with_max_iterations(0),
        IrlsParams::default().with_tolerance(0.0),
        IrlsParams::default().with_kernel_constant(-1.0),
        IrlsParams::default().with_scale(Scale::Fixed(f64::INFINITY)),
        IrlsParams::default().with_inlier_bound(f64::NAN),
    ] {
        assert!(
            matches!(
                Irls::new(params),
                Err(RegistrationError::InvalidParameter { .. })
            ),
            "{params:?}"
        );
    }
    let given = |list: &[(&str, &str)]| -> Vec<(String, String)> {
        list.iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect()
    };
    for kernel in ["huber", "cauchy", "gm", "tukey", "welsch", "l1", "GM"] {
        assert!(
            create("irls", &given(&[("kernel", kernel)])).is_ok(),
            "{kernel}"
        );
    }
    assert!(
        create(
            "irls",
            &given(&[("scale", "0.25"), ("max_iterations", "20")])
        )
        .is_ok()
    );
    for (name, value) in [
        ("kernel", "l2"),
        ("scale", "-1"),
        ("scale", "median"),
        ("max-iterations", "0"),
    ] {
        let error = create("irls", &given(&[(name, value)])).unwrap_err();
        assert!(
            matches!(error, RegistrationError::InvalidParameter { .. }),
            "{name}={value}: {error}"
        );
    }
}
