//! The readable summary of an evaluation study, shared by `framereg evaluate`
//! and `framereg demo`: Table I per robot (beside the paper's published values
//! where the paper has them), and what differs significantly.

use framereg::bench::evaluation::report::markdown::pvalue;
use framereg::bench::evaluation::report::table_one::table_one_rows;
use framereg::bench::evaluation::{CaseResult, Measurement, StudyResults};

use super::report::{Table, fixed};

/// Table I of one robot: the study's figures, and the paper's beside its own
/// cases when `with_paper`.
pub fn table_one(results: &StudyResults, robot: &str, with_paper: bool) -> String {
    let unit = &results.unit;
    let mut header = vec![
        "case".to_string(),
        "method".to_string(),
        format!("trans mean {unit}"),
        "std".to_string(),
        "max".to_string(),
        "rot mean deg".to_string(),
        "std".to_string(),
        "max".to_string(),
    ];
    if with_paper {
        header.extend(["paper trans".to_string(), "paper rot".to_string()]);
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut table = Table::new(&header).left(0).left(1);
    for row in table_one_rows(results, robot, with_paper) {
        let mut cells = vec![row.result.case.clone(), row.result.method.clone()];
        cells.extend(row.figures().map(|figure| fixed(figure, 3)));
        if with_paper {
            match row.paper {
                Some(p) => cells.extend([
                    format!("{:.3} ± {:.3}", p.translation_mean_mm, p.translation_std_mm),
                    format!("{:.3} ± {:.3}", p.rotation_mean_deg, p.rotation_std_deg),
                ]),
                None => cells.extend([String::new(), String::new()]),
            }
        }
        table.row(cells);
    }
    table.render("  ")
}

/// The header lines of a summary.
pub fn preamble(results: &StudyResults) -> String {
    let how = match results.measurement {
        Measurement::Commanded => {
            "each robot commanded to each site through its registration, measured by the simulated motion capture"
        }
        _ => {
            "the registrations applied to the recorded commands, against the recorded measurements"
        }
    };
    format!(
        "scenario {} (seed {}); lengths in {}; {how}.\n\
         mean, sample std (n - 1) and max over the sites; KS: two-sample, two-sided, alpha = {}.\n",
        results.scenario, results.seed, results.unit, results.alpha
    )
}

/// One robot's significance summary: the pairs of results that differ
/// (translation error, KS), and the trend with distance.
pub fn findings(results: &StudyResults, robot: &str) -> String {
    let own: Vec<&CaseResult> = results
        .results
        .iter()
        .filter(|r| r.robot == robot)
        .collect();
    let tests: Vec<_> = results.ks.iter().filter(|k| k.robot == robot).collect();
    let significant: Vec<_> = tests.iter().filter(|k| k.significant).collect();
    let mut text = format!(
        "  {} of {} pairs of results differ significantly (translation error):\n",
        significant.len(),
        tests.len()
    );
    const SHOWN: usize = 8;
    if significant.len() > SHOWN {
        text.push_str(&format!(
            "    (the {SHOWN} smallest p-values; the report's index.md has every test)\n"
        ));
    }
    let mut significant = significant;
    significant.sort_by(|a, b| a.pvalue.total_cmp(&b.pvalue));
    for k in significant.iter().take(SHOWN) {
        text.push_str(&format!(
            "    {} vs {}: D = {:.3}, p = {}\n",
            k.a,
            k.b,
            k.statistic,
            pvalue(k.pvalue)
        ));
    }
    if let Some(best) = own
        .iter()
        .min_by(|a, b| a.translation.mean.total_cmp(&b.translation.mean))
    {
        text.push_str(&format!(
            "  lowest mean translation error: {} ({} {})\n",
            best.key(),
            fixed(best.translation.mean, 3),
            results.unit
        ));
    }
    text
}

/// The results that could not be evaluated, one line each (empty when none).
pub fn failures(results: &StudyResults) -> String {
    if results.failures.is_empty() {
        return String::new();
    }
    let mut text = String::from("\nnot evaluated:\n");
    for f in &results.failures {
        text.push_str(&format!(
            "  {} {}/{}: {}\n",
            f.robot, f.case, f.method, f.reason
        ));
    }
    text
}
