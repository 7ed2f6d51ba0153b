//! The report's `index.md`: every table of a study in Markdown, and links to
//! the other files.

use std::fmt::Write as _;

use crate::evaluation::measure::Measurement;
use crate::evaluation::paper_table::published_seat;
use crate::evaluation::results::{CaseResult, Correlation, KsComparison, StudyResults};

use super::csv::{SEATS_FILE, SITES_FILE};
use super::json::RESULTS_FILE;
use super::table_one::table_one_rows;

/// The index file's name.
pub const INDEX_FILE: &str = "index.md";

/// A number with `decimals` decimals.
fn fixed(value: f64, decimals: usize) -> String {
    format!("{value:.decimals$}")
}

/// A p-value: fixed above 1e-3, scientific below.
pub fn pvalue(value: f64) -> String {
    if value >= 1e-3 {
        format!("{value:.4}")
    } else {
        format!("{value:.3e}")
    }
}

fn correlation(value: Option<f64>) -> String {
    value.map_or_else(|| "n/a".to_string(), |v| fixed(v, 3))
}

/// Table I's layout for one robot's results, with the paper's values beside
/// each case the paper has (on the `paper` scenario).
pub fn table_one(results: &StudyResults, robot: &str) -> String {
    let unit = &results.unit;
    let with_paper = results.scenario == "paper";
    let mut text = format!(
        "| case | method | pairs | translation mean, {unit} | std | max | rotation mean, deg | std | max |{}\n\
         |---|---|---|---|---|---|---|---|---|{}\n",
        if with_paper {
            " paper: translation mean, std | paper: rotation mean, std |"
        } else {
            ""
        },
        if with_paper { "---|---|" } else { "" },
    );
    for row in table_one_rows(results, robot, with_paper) {
        let r = row.result;
        let _ = write!(text, "| {} | {} | {} |", r.case, r.method, r.n_pairs);
        for figure in row.figures() {
            let _ = write!(text, " {} |", fixed(figure, 3));
        }
        if with_paper {
            match row.paper {
                Some(p) => {
                    let _ = write!(
                        text,
                        " {:.3}, {:.3} | {:.3}, {:.3} |",
                        p.translation_mean_mm,
                        p.translation_std_mm,
                        p.rotation_mean_deg,
                        p.rotation_std_deg
                    );
                }
                None => text.push_str(" | |"),
            }
        }
        text.push('\n');
    }
    text
}

/// The KS matrix of one robot: p-values, `*` where significant.
pub fn ks_matrix(tests: &[KsComparison], results: &StudyResults, robot: &str) -> String {
    let keys: Vec<String> = results
        .results
        .iter()
        .filter(|r| r.robot == robot)
        .map(CaseResult::key)
        .collect();
    let mut text = format!(
        "| | {} |\n|---|{}\n",
        keys.join(" | "),
        "---|".repeat(keys.len())
    );
    for a in &keys {
        let _ = write!(text, "| {a} |");
        for b in &keys {
            let cell = if a == b {
                "—".to_string()
            } else {
                tests
                    .iter()
                    .find(|k| {
                        k.robot == robot && ((&k.a == a && &k.b == b) || (&k.a == b && &k.b == a))
                    })
                    .map_or_else(
                        || "n/a".to_string(),
                        |k| {
                            format!(
                                "{}{}",
                                pvalue(k.pvalue),
                                if k.significant { " *" } else { "" }
                            )
                        },
                    )
            };
            let _ = write!(text, " {cell} |");
        }
        text.push('\n');
    }
    text
}

fn correlations(results: &StudyResults, robot: &str) -> String {
    let mut text = String::from(
        "| case/method | translation vs distance: Pearson | Spearman | rotation vs rotation distance: Pearson | Spearman |\n|---|---|---|---|---|\n",
    );
    for r in results.results.iter().filter(|r| r.robot == robot) {
        let Correlation { pearson, spearman } = r.correlation_with_distance;
        let rotation = r.rotation_correlation_with_rotation_distance;
        let _ = writeln!(
            text,
            "| {} | {} | {} | {} | {} |",
            r.key(),
            correlation(pearson),
            correlation(spearman),
            correlation(rotation.pearson),
            correlation(rotation.spearman)
        );
    }
    text
}

fn seats(results: &StudyResults, robot: &str) -> String {
    let unit = &results.unit;
    let Some(result) = results
        .results
        .iter()
        .filter(|r| r.robot == robot && !r.seats.is_empty())
        .find(|r| r.case == "long-hand")
        .or_else(|| {
            results
                .results
                .iter()
                .find(|r| r.robot == robot && !r.seats.is_empty())
        })
    else {
        return "No verification seats.\n".to_string();
    };
    let with_paper = results.scenario == "paper" && result.key() == "long-hand/three-point";
    let mut text = format!(
        "Under `{}` (every result's seats are in `{SEATS_FILE}`):\n\n\
         | seat | distance, {unit} | self-reported translation, {unit} | measured translation, {unit} | self-reported rotation, deg | measured rotation, deg |{}\n\
         |---|---|---|---|---|---|{}\n",
        result.key(),
        if with_paper {
            " paper (Tables II–III): translation, rotation |"
        } else {
            ""
        },
        if with_paper { "---|" } else { "" },
    );
    let optional = |v: Option<f64>| v.map_or_else(|| "n/a".to_string(), |v| fixed(v, 3));
    for seat in &result.seats {
        let _ = write!(
            text,
            "| {} | {} | {} | {} | {} | {} |",
            seat.seat,
            fixed(seat.distance, 2),
            fixed(seat.reported_translation_error, 3),
            optional(seat.measured_translation_error),
            fixed(seat.reported_rotation_error_deg, 3),
            optional(seat.measured_rotation_error_deg)
        );
        if with_paper {
            match published_seat(robot, seat.seat) {
                Some([t, r]) => {
                    let _ = write!(text, " {t:.2}, {r:.2} |");
                }
                None => text.push_str(" |"),
            }
        }
        text.push('\n');
    }
    text
}

/// The whole `index.md`; `figures` are the SVG files written beside it.
pub fn index(results: &StudyResults, figures: &[String]) -> String {
    let measurement = match results.measurement {
        Measurement::Commanded => {
            "each robot commanded to each site through the registration on the simulated cell, \
             the tool measured by the simulated motion capture"
        }
        _ => "the registration applied to the recorded commands, against the recorded measurements",
    };
    let mut text = format!(
        "# Evaluation: scenario `{}`, seed {}\n\n\
         - Lengths in **{}**; rotations in degrees (geodesic angle).\n\
         - Sites measured: {measurement}.\n\
         - Standard deviations are **sample** ones (n − 1), as the paper's Table I.\n\
         - KS: SciPy's two-sample Kolmogorov–Smirnov test, two-sided, α = {}; `*` marks a significant difference.\n\n\
         Files: [`{RESULTS_FILE}`]({RESULTS_FILE}) (the tables as JSON), [`{SITES_FILE}`]({SITES_FILE}) (every site), \
         [`{SEATS_FILE}`]({SEATS_FILE}) (every verification seat).\n",
        results.scenario, results.seed, results.unit, results.alpha
    );
    for robot in results.robots() {
        let _ = write!(
            text,
            "\n## {robot}\n\n### Errors at the sites (Table I)\n\n{}\n### Kolmogorov–Smirnov p-values, translation error\n\n{}\n\
             ### Kolmogorov–Smirnov p-values, rotation error\n\n{}\n### Correlations\n\n{}\n### Verification seats (Tables II–III)\n\n{}",
            table_one(results, &robot),
            ks_matrix(&results.ks, results, &robot),
            ks_matrix(&results.ks_rotation, results, &robot),
            correlations(results, &robot),
            seats(results, &robot),
        );
        let own: Vec<&String> = figures
            .iter()
            .filter(|f| f.contains(&format!("_{robot}.")))
            .collect();
        if !own.is_empty() {
            text.push_str("\n### Figures\n\n");
            for figure in own {
                let _ = writeln!(text, "![{figure}]({figure})\n");
            }
        }
    }
    if !results.failures.is_empty() {
        text.push_str("\n## Not evaluated\n\n| robot | case | method | why |\n|---|---|---|---|\n");
        for f in &results.failures {
            let _ = writeln!(
                text,
                "| {} | {} | {} | {} |",
                f.robot,
                f.case,
                f.method,
                f.reason.replace('|', "\\|")
            );
        }
    }
    let warned: Vec<&CaseResult> = results
        .results
        .iter()
        .filter(|r| !r.warnings.is_empty())
        .collect();
    if !warned.is_empty() {
        text.push_str("\n## Warnings\n\n");
        for r in warned {
            for w in &r.warnings {
                let _ = writeln!(text, "- {} {}: {w}", r.robot, r.key());
            }
        }
    }
    text
}
