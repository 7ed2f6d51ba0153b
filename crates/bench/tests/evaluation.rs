//! The evaluation harness end to end: the paper's study on the digital twin,
//! its statistics recomputed by hand, every method kind from a configuration,
//! and the report folder.

#![cfg(feature = "evaluation")]

use framereg_bench::evaluation::{
    EvaluationError, MethodKind, Study, StudyConfig, StudyResults, report, run_builtin,
};
use framereg_bench::stats::{Alternative, KsMode, ks_2samp};

const SEED: u64 = framereg_sim::paper::DEFAULT_SEED;

fn paper() -> StudyResults {
    run_builtin("paper", SEED, &StudyConfig::paper()).unwrap()
}

#[test]
fn the_same_seed_gives_the_same_bits_on_any_number_of_threads() {
    let study = Study::builtin("paper", SEED, &StudyConfig::demo()).unwrap();
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| study.run(&|_, _| {}))
    };
    let one = on(1);
    assert_eq!(one, on(3));
    assert_ne!(
        one.results,
        run_builtin("paper", SEED + 1, &StudyConfig::demo())
            .unwrap()
            .results
    );
}

#[test]
fn the_paper_study_has_table_one_layout_and_its_statistics_recompute() {
    let results = paper();
    assert_eq!((results.unit.as_str(), results.results.len()), ("mm", 8));
    assert!(results.failures.is_empty(), "{:?}", results.failures);
    for r in &results.results {
        assert_eq!(r.n_sites, 32, "{}", r.key());
        assert_eq!(r.n_pairs, if r.case == "average" { 9 } else { 3 });
        let errors: Vec<f64> = r.sites.iter().map(|s| s.translation_error).collect();
        let n = errors.len() as f64;
        let mean = errors.iter().sum::<f64>() / n;
        let sample_std =
            (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        assert!((r.translation.mean - mean).abs() < 1e-12 * mean);
        assert!(
            (r.translation.std - sample_std).abs() < 1e-12 * sample_std,
            "sample std, n - 1"
        );
        assert_eq!(
            r.translation.max,
            errors.iter().copied().fold(0.0, f64::max)
        );
        assert!(
            r.sites
                .iter()
                .all(|s| (264.0..1224.0).contains(&s.distance))
        );
        assert_eq!(r.seats.len(), 6);
        assert!(
            r.seats
                .iter()
                .all(|s| s.measured_translation_error.is_some())
        );
    }
    // Every pair of a robot's four cases, both quantities, SciPy's test.
    assert_eq!(results.ks.len(), 12);
    assert_eq!(results.ks_rotation.len(), 12);
    for k in &results.ks {
        let sample = |key: &str| -> Vec<f64> {
            let r = results
                .results
                .iter()
                .find(|r| r.robot == k.robot && r.key() == key)
                .unwrap();
            r.sites.iter().map(|s| s.translation_error).collect()
        };
        let again = ks_2samp(
            &sample(&k.a),
            &sample(&k.b),
            Alternative::TwoSided,
            KsMode::Auto,
        )
        .unwrap();
        assert_eq!((k.statistic, k.pvalue), (again.statistic, again.pvalue));
        assert_eq!(k.significant, k.pvalue < 0.05);
    }
}

#[test]
fn the_twin_reproduces_the_papers_trends() {
    let results = paper();
    // R1's translation error grows with distance from the world origin.
    for case in ["short-hand", "long-hand", "average"] {
        let method = if case == "average" {
            "elementwise"
        } else {
            "three-point"
        };
        let r = results.find("R1", case, method).unwrap();
        assert!(r.correlation_with_distance.pearson.unwrap() > 0.8, "{case}");
        assert!(
            r.correlation_with_distance.spearman.unwrap() > 0.8,
            "{case}"
        );
    }
    // On R2 the Long Hand (the wider triangle) is the best of the three
    // registrations, as in the paper.
    let mean = |case: &str| {
        results
            .find("R2", case, "three-point")
            .unwrap()
            .translation
            .mean
    };
    assert!(mean("long-hand") < mean("short-hand"));
    assert!(mean("long-hand") < mean("cop"));
    // R2, the calibrated arm, errs less than R1 in every case.
    for r2 in results.results.iter().filter(|r| r.robot == "R2") {
        let r1 = results.find("R1", &r2.case, &r2.method).unwrap();
        assert!(r2.translation.mean < r1.translation.mean, "{}", r2.key());
    }
}

/// The paper's KS findings at the committed seed (its Table I and "Findings"):
/// on R2 the 150 mm triangle registers significantly worse than the 300 mm
/// one, and Long Hand is the best of the four cases and differs from CoP; on
/// R1, whose own error dwarfs the registrations', Short and Long Hand do not
/// differ. This fails if the twin's calibration (the operator's push shared
/// by the hand-guided cases, the plate's placement) regresses.
#[test]
fn the_twin_reproduces_the_papers_significant_differences_at_the_committed_seed() {
    let results = paper();
    let short = "short-hand/three-point";
    let long = "long-hand/three-point";
    let short_long = results.ks_between("R2", short, long).unwrap();
    assert!(short_long.significant, "{short_long:?}");
    let long_cop = results.ks_between("R2", long, "cop/three-point").unwrap();
    assert!(long_cop.significant, "{long_cop:?}");
    let r2: Vec<_> = results.results.iter().filter(|r| r.robot == "R2").collect();
    assert_eq!(r2.len(), 4);
    let best = r2
        .iter()
        .min_by(|a, b| a.translation.mean.total_cmp(&b.translation.mean))
        .unwrap();
    assert_eq!(best.key(), long);
    let r1_short_long = results.ks_between("R1", short, long).unwrap();
    assert!(!r1_short_long.significant, "{r1_short_long:?}");
}

#[test]
fn seat_recentring_beats_the_global_registration_significantly() {
    let results = run_builtin("paper", SEED, &StudyConfig::demo()).unwrap();
    for robot in ["R1", "R2"] {
        let global = results.find(robot, "long-hand", "three-point").unwrap();
        let recentred = results.find(robot, "long-hand", "recentre").unwrap();
        assert!(
            recentred.translation.mean < 0.7 * global.translation.mean,
            "{robot}"
        );
        let ks = results
            .ks_between(robot, &global.key(), &recentred.key())
            .unwrap();
        assert!(ks.significant, "{robot}: {ks:?}");
    }
}

const EVERY_KIND: &str = r#"
[[method]]
kind = "estimator"
name = "kabsch"
cases = ["seat-grid"]

[[method]]
kind = "estimator"
name = "ransac"
cases = ["seat-grid"]

[[method]]
kind = "average"
name = "chordal"
cases = ["short-hand", "long-hand", "cop"]

[[method]]
kind = "local"
name = "local"
params = { zones = 2, mode = "blended" }
cases = ["seat-grid"]

[[method]]
kind = "field"
name = "gp"
cases = ["seat-grid"]

[[method]]
kind = "recentre"
name = "recentre"
cases = ["long-hand"]
"#;

#[test]
fn every_kind_of_method_runs_from_a_configuration() {
    let config = StudyConfig::from_toml(EVERY_KIND, "every-kind.toml").unwrap();
    let results = run_builtin("many-points", SEED, &config).unwrap();
    assert!(results.failures.is_empty(), "{:?}", results.failures);
    let kinds: Vec<MethodKind> = results.results.iter().map(|r| r.kind).collect();
    for kind in [
        MethodKind::Estimator,
        MethodKind::Average,
        MethodKind::Local,
        MethodKind::Field,
        MethodKind::Recentre,
    ] {
        assert!(kinds.contains(&kind), "{kind:?}");
    }
    // Beyond the paper: a model of the error field over the seat grid beats
    // one global least-squares registration of the same points.
    for robot in ["R1", "R2"] {
        let global = results
            .find(robot, "seat-grid", "kabsch")
            .unwrap()
            .translation
            .mean;
        let field = results
            .find(robot, "seat-grid", "gp")
            .unwrap()
            .translation
            .mean;
        let local = results
            .find(robot, "seat-grid", "local")
            .unwrap()
            .translation
            .mean;
        assert!(
            field < global && local < global,
            "{robot}: kabsch {global}, gp {field}, local {local}"
        );
    }
}

#[test]
fn a_method_that_cannot_run_is_a_failure_not_a_silent_gap() {
    let text = "[[method]]\nkind = \"estimator\"\nname = \"kabsch\"\ncases = [\"short-hand\", \"no-such-case\"]\n";
    let results = run_builtin("paper", SEED, &StudyConfig::from_toml(text, "x").unwrap()).unwrap();
    assert_eq!(results.results.len(), 2);
    assert_eq!(results.failures.len(), 2);
    assert!(
        results.failures[0].reason.contains("no case"),
        "{:?}",
        results.failures
    );
    let unknown = "[[method]]\nkind = \"estimator\"\nname = \"icp\"\n";
    let error = Study::builtin(
        "paper",
        SEED,
        &StudyConfig::from_toml(unknown, "x").unwrap(),
    )
    .unwrap_err();
    assert!(
        matches!(error, EvaluationError::Method { index: 0, .. }),
        "{error}"
    );
}

#[test]
fn a_recorded_scenario_agrees_with_the_commanded_one_to_first_order() {
    let scenario = framereg_sim::paper::scenario(SEED).unwrap();
    let recorded = Study::recorded(scenario, SEED, &StudyConfig::paper())
        .unwrap()
        .run(&|_, _| {});
    let commanded = paper();
    for (a, b) in recorded.results.iter().zip(&commanded.results) {
        assert_eq!(a.key(), b.key());
        let gap = (a.translation.mean - b.translation.mean).abs() / b.translation.mean;
        assert!(
            gap < 0.1,
            "{}: recorded {} vs commanded {}",
            a.key(),
            a.translation.mean,
            b.translation.mean
        );
    }
}

#[test]
fn the_report_folder_holds_every_file_it_links() {
    let results = run_builtin("paper", SEED, &StudyConfig::demo()).unwrap();
    let folder = std::env::temp_dir().join(format!("framereg-eval-report-{}", std::process::id()));
    let written = report::write(&results, &folder).unwrap();
    let index = std::fs::read_to_string(folder.join("index.md")).unwrap();
    for file in &written.files {
        let path = folder.join(file);
        assert!(path.metadata().unwrap().len() > 100, "{file}");
        if file.ends_with(".svg") {
            assert!(
                std::fs::read_to_string(&path).unwrap().contains("<svg"),
                "{file}"
            );
            assert!(
                index.contains(file.as_str()),
                "index.md does not link {file}"
            );
        }
    }
    for figure in [
        "error_vs_distance_R1.svg",
        "site_errors_R2.svg",
        "error_map_R2.svg",
    ] {
        assert!(written.files.iter().any(|f| f == figure), "{figure}");
    }
    let sites = std::fs::read_to_string(written.sites_csv()).unwrap();
    let mut lines = sites.lines();
    assert_eq!(
        lines.next(),
        Some("robot,case,method,site,distance,translation_error,rotation_error_deg")
    );
    assert_eq!(
        lines.count(),
        results.results.iter().map(|r| r.n_sites).sum::<usize>()
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(folder.join("results.json")).unwrap())
            .unwrap();
    for key in ["scenario", "seed", "unit", "results", "ks", "sites_csv"] {
        assert!(!json[key].is_null(), "{key}");
    }
    let row = &json["results"][0];
    for pointer in [
        "/translation/mean",
        "/translation/std",
        "/translation/max",
        "/rotation_deg/max",
        "/correlation_with_distance/pearson",
    ] {
        assert!(
            row.pointer(pointer)
                .and_then(serde_json::Value::as_f64)
                .is_some(),
            "{pointer}"
        );
    }
    assert!(
        index.contains("sample"),
        "index.md says which standard deviation"
    );
    assert!(!folder.read_dir().unwrap().any(|e| {
        e.unwrap()
            .file_name()
            .to_string_lossy()
            .contains("framereg-tmp")
    }));
    std::fs::remove_dir_all(&folder).unwrap();
}

#[test]
fn robust_methods_with_their_defaults_beat_least_squares_on_the_outlier_scenario() {
    let config =
        StudyConfig::from_toml(include_str!("../studies/robust.toml"), "robust.toml").unwrap();
    let results = run_builtin("outliers", SEED, &config).unwrap();
    assert!(results.failures.is_empty(), "{:?}", results.failures);
    for robot in ["R1", "R2"] {
        let kabsch = results.find(robot, "seat-grid", "kabsch").unwrap();
        for method in ["ransac", "gnc", "irls", "l1"] {
            let robust = results.find(robot, "seat-grid", method).unwrap();
            assert!(
                robust.translation.mean < 0.2 * kabsch.translation.mean,
                "{robot} {method}"
            );
            assert!(
                results
                    .ks_between(robot, &kabsch.key(), &robust.key())
                    .unwrap()
                    .significant
            );
        }
    }
}

#[test]
fn the_shipped_study_files_parse() {
    for (name, text) in [
        (
            "beyond-the-paper.toml",
            include_str!("../studies/beyond-the-paper.toml"),
        ),
        ("robust.toml", include_str!("../studies/robust.toml")),
    ] {
        let config = StudyConfig::from_toml(text, name).unwrap();
        for (index, spec) in config.methods.iter().enumerate() {
            framereg_bench::evaluation::build_method(spec, index).unwrap();
        }
    }
}
