//! The rows of Table I (the paper's layout: case, method, translation error
//! mean, std and max, rotation error mean, std and max), with the published
//! row beside each of the paper's own cases. One row model, so that the
//! Markdown report and the command line's text render the same rows.

use crate::evaluation::paper_table::{PublishedRow, published};
use crate::evaluation::results::{CaseResult, StudyResults};

/// One row of Table I: a study result, and the paper's row for the same robot
/// and case when the result is the paper's own method for it.
#[derive(Debug, Clone, Copy)]
pub struct TableOneRow<'a> {
    /// The study's result.
    pub result: &'a CaseResult,
    /// The published row, when asked for and the paper has one.
    pub paper: Option<PublishedRow>,
}

impl TableOneRow<'_> {
    /// The six figures, in the table's column order: translation mean, std,
    /// max (the data's unit), then rotation mean, std, max (degrees).
    pub fn figures(&self) -> [f64; 6] {
        let (t, r) = (&self.result.translation, &self.result.rotation_deg);
        [t.mean, t.std, t.max, r.mean, r.std, r.max]
    }
}

/// The rows of `robot`'s Table I, in the study's order. With `with_paper`,
/// each of the paper's own cases carries its published row.
///
/// ```
/// use framereg_bench::evaluation::{Study, StudyConfig, report::table_one::table_one_rows};
/// let results = Study::builtin("paper", 1, &StudyConfig::paper())?.run(&|_, _| {});
/// let rows = table_one_rows(&results, "R2", true);
/// let long_hand = rows.iter().find(|row| row.result.case == "long-hand").unwrap();
/// assert_eq!(long_hand.paper.unwrap().translation_mean_mm, 2.711);
/// assert!(long_hand.figures().iter().all(|figure| figure.is_finite()));
/// # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
/// ```
pub fn table_one_rows<'a>(
    results: &'a StudyResults,
    robot: &str,
    with_paper: bool,
) -> Vec<TableOneRow<'a>> {
    results
        .results
        .iter()
        .filter(|result| result.robot == robot)
        .map(|result| TableOneRow {
            result,
            paper: if with_paper && is_paper_method(result) {
                published(robot, &result.case)
            } else {
                None
            },
        })
        .collect()
}

/// Whether `result` is the paper's own method for its case (the three-point
/// method, or the element-wise average).
pub fn is_paper_method(result: &CaseResult) -> bool {
    matches!(
        (result.case.as_str(), result.method.as_str()),
        ("short-hand" | "long-hand" | "cop", "three-point") | ("average", "elementwise")
    )
}
