//! The registry: every name builds, names round-trip, bad names and parameters
//! are typed errors.

use framereg_core::testkit::{pairs_through, random_isometry, random_points};
use framereg_core::{Point3, Problem, RegistrationError};
use framereg_estimators::registry::{create, methods};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn params(list: &[(&str, &str)]) -> Vec<(String, String)> {
    list.iter()
        .map(|(name, value)| (name.to_string(), value.to_string()))
        .collect()
}

#[test]
fn lists_the_shipped_methods_in_a_stable_order() {
    let names: Vec<String> = methods().into_iter().map(|m| m.name).collect();
    let mut expected = vec![
        "three-point",
        "kabsch",
        "umeyama",
        "horn",
        "ransac",
        "gnc",
        "irls",
        "clique",
    ];
    // The cone-program methods, behind the default-on `convex` feature.
    if cfg!(feature = "convex") {
        expected.extend(["minimax", "l1"]);
    }
    assert_eq!(names, expected);
}

#[test]
fn every_method_creates_round_trips_its_name_and_estimates() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let truth = random_isometry(&mut rng, 500.0);
    let pairs = pairs_through(
        &truth,
        1.0,
        &random_points(&mut rng, 8, Point3::origin(), 500.0),
    );
    for info in methods() {
        let estimator = create(&info.name, &[]).unwrap();
        assert_eq!(estimator.name(), info.name);
        assert_eq!(estimator.min_pairs(), info.details.min_pairs);
        assert_eq!(estimator.estimates_scale(), info.details.estimates_scale);
        let registration = estimator.estimate(&Problem::new(&pairs)).unwrap();
        assert_eq!(registration.method, info.name);
        assert!(registration.max_residual() < 1e-9, "{}", info.name);

        // Naming every parameter with its default builds the same estimator.
        let defaults: Vec<(String, String)> = info
            .params
            .iter()
            .map(|p| (p.name.clone(), p.default.clone()))
            .collect();
        let explicit = create(&info.name, &defaults).unwrap();
        assert_eq!(
            format!("{explicit:?}"),
            format!("{estimator:?}"),
            "{}",
            info.name
        );
    }
}

#[test]
fn metadata_is_one_line_and_kebab_case() {
    let kebab = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    };
    for info in methods() {
        assert!(kebab(&info.name), "{}", info.name);
        assert!(!info.description.is_empty() && !info.description.contains('\n'));
        for param in &info.params {
            assert!(kebab(&param.name), "{}", param.name);
            assert!(!param.description.contains('\n'), "{}", param.name);
            assert!(!param.default.is_empty());
        }
    }
}

#[test]
fn three_point_takes_the_triple_choice() {
    for value in ["first", "best", "BEST", " best-conditioned "] {
        let estimator = create("three-point", &params(&[("triple", value)])).unwrap();
        assert_eq!(estimator.name(), "three-point");
    }
    let first = format!("{:?}", create("three-point", &[]).unwrap());
    let best = format!(
        "{:?}",
        create("three-point", &params(&[("triple", "best")])).unwrap()
    );
    assert!(
        first.contains("First") && best.contains("BestConditioned"),
        "{first} {best}"
    );
}

#[test]
fn svd_methods_take_the_parallelism() {
    for name in ["kabsch", "umeyama"] {
        for value in ["auto", "sequential", "Parallel"] {
            assert!(
                create(name, &params(&[("parallelism", value)])).is_ok(),
                "{name} {value}"
            );
        }
    }
}

#[test]
fn names_ignore_case_and_surrounding_space() {
    assert_eq!(create(" Kabsch ", &[]).unwrap().name(), "kabsch");
    assert_eq!(
        create("THREE-POINT", &params(&[(" Triple", "best")]))
            .unwrap()
            .name(),
        "three-point"
    );
}

#[test]
fn unknown_method_lists_the_known_ones() {
    let error = create("icp", &[]).unwrap_err();
    let RegistrationError::UnknownMethod { name, known } = &error else {
        panic!("{error:?}")
    };
    assert_eq!(name, "icp");
    let expected = if cfg!(feature = "convex") {
        "three-point, kabsch, umeyama, horn, ransac, gnc, irls, clique, minimax, l1"
    } else {
        "three-point, kabsch, umeyama, horn, ransac, gnc, irls, clique"
    };
    assert_eq!(known, expected);
    assert!(error.to_string().contains("kabsch"));
}

#[test]
fn bad_parameters_are_invalid_parameter_errors_naming_them() {
    let invalid = |method: &str, list: &[(&str, &str)], expected: &str| {
        let error = create(method, &params(list)).unwrap_err();
        match &error {
            RegistrationError::InvalidParameter { name, reason } => {
                assert_eq!(name, expected, "{error}");
                assert!(!reason.is_empty());
            }
            other => panic!("{method} {list:?}: expected InvalidParameter, got {other:?}"),
        }
        error.to_string()
    };
    let message = invalid("three-point", &[("triple", "worst")], "triple");
    assert!(
        message.contains("first") && message.contains("best"),
        "{message}"
    );
    let message = invalid("three-point", &[("threshold", "1.0")], "threshold");
    assert!(
        message.contains("triple"),
        "lists the parameters it takes: {message}"
    );
    let message = invalid("horn", &[("threshold", "1.0")], "threshold");
    assert!(message.contains("takes no parameters"), "{message}");
    invalid(
        "three-point",
        &[("triple", "first"), ("triple", "best")],
        "triple",
    );
    invalid("kabsch", &[("parallelism", "sometimes")], "parallelism");
    invalid("three-point", &[("triple", "")], "triple");
}

#[test]
fn the_length_parameters_are_the_thresholds_noise_bounds_and_scales() {
    let mut lengths = Vec::new();
    for info in methods() {
        for param in &info.params {
            // A listing's unit says "length" exactly for the length kinds.
            assert_eq!(
                param.unit.as_deref() == Some("length"),
                param.is_length(),
                "{} {}",
                info.name,
                param.name
            );
            if param.is_length() {
                lengths.push(format!("{} {}", info.name, param.name));
            }
        }
    }
    assert_eq!(
        lengths,
        [
            "ransac threshold",
            "gnc noise-bound",
            "irls scale",
            "clique noise-bound"
        ]
    );
}

#[test]
fn the_json_listing_flattens_the_details_and_names_each_kind() {
    let listing = serde_json::to_value(methods()).unwrap();
    let ransac = listing
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "ransac")
        .unwrap();
    assert_eq!(ransac["min_pairs"], 3);
    assert_eq!(ransac["estimates_scale"], false);
    let kind_of = |name: &str| {
        ransac["params"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == name)
            .map(|p| p["kind"].clone())
            .unwrap()
    };
    assert_eq!(kind_of("threshold"), "length");
    assert_eq!(kind_of("confidence"), "number");
    assert_eq!(kind_of("max-iterations"), "count");
    assert_eq!(kind_of("known-inliers"), "indices");
    assert_eq!(kind_of("minimal"), "choice");
}
