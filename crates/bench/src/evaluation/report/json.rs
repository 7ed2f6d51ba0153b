//! The report's JSON: the object `framereg evaluate --json` prints.
//!
//! ```text
//! {"scenario": "paper", "seed": 20240601, "unit": "mm", "measurement": "commanded",
//!  "std": "sample (n - 1)", "alpha": 0.05,
//!  "results": [{"robot": "R1", "case": "short-hand", "method": "three-point", "kind": "estimator",
//!               "n_pairs": 3, "n_sites": 32,
//!               "translation": {"mean", "std", "max"}, "rotation_deg": {"mean", "std", "max"},
//!               "correlation_with_distance": {"pearson", "spearman"},
//!               "rotation_correlation_with_rotation_distance": {"pearson", "spearman"},
//!               "seats": [...], "warnings": [...]}],
//!  "ks": [{"robot", "a": "CASE/METHOD", "b": "CASE/METHOD", "statistic", "pvalue", "significant"}],
//!  "ks_rotation": [...], "failures": [{"robot", "case", "method", "reason"}],
//!  "sites_csv": "PATH"}
//! ```
//!
//! The per-site errors are in the CSV at `sites_csv` (`null` when no report
//! folder was written), not repeated here. A correlation that cannot be
//! computed (a constant sample) is `null`.

use std::path::Path;

use serde_json::{Value, json};

use crate::evaluation::results::StudyResults;

/// The JSON file's name in a report folder.
pub const RESULTS_FILE: &str = "results.json";

/// The report object (see the module docs).
pub fn report_json(results: &StudyResults, sites_csv: Option<&Path>) -> Value {
    let rows: Vec<Value> = results
        .results
        .iter()
        .map(|r| {
            json!({
                "robot": r.robot,
                "case": r.case,
                "method": r.method,
                "kind": r.kind,
                "n_pairs": r.n_pairs,
                "n_sites": r.n_sites,
                "translation": r.translation,
                "rotation_deg": r.rotation_deg,
                "correlation_with_distance": r.correlation_with_distance,
                "rotation_correlation_with_rotation_distance": r.rotation_correlation_with_rotation_distance,
                "seats": r.seats,
                "warnings": r.warnings,
            })
        })
        .collect();
    json!({
        "scenario": results.scenario,
        "seed": results.seed,
        "unit": results.unit,
        "measurement": results.measurement,
        "std": "sample (n - 1)",
        "alpha": results.alpha,
        "results": rows,
        "ks": results.ks,
        "ks_rotation": results.ks_rotation,
        "failures": results.failures,
        "sites_csv": sites_csv.map(|p| p.display().to_string()),
    })
}
