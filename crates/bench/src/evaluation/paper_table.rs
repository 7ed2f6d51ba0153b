//! The paper's published figures (Marvel & Van Wyk, Table I), to print beside
//! a reproduction.

/// One row of Table I: mean and standard deviation over the 32 sites.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PublishedRow {
    /// `"R1"` or `"R2"`.
    pub robot: &'static str,
    /// The case, as the harness names it (`"short-hand"`, `"long-hand"`,
    /// `"cop"`, `"average"`).
    pub case: &'static str,
    /// Translation error mean, mm.
    pub translation_mean_mm: f64,
    /// Translation error standard deviation, mm.
    pub translation_std_mm: f64,
    /// Orientation error mean, degrees.
    pub rotation_mean_deg: f64,
    /// Orientation error standard deviation, degrees.
    pub rotation_std_deg: f64,
}

const fn row(robot: &'static str, case: &'static str, t: [f64; 2], r: [f64; 2]) -> PublishedRow {
    PublishedRow {
        robot,
        case,
        translation_mean_mm: t[0],
        translation_std_mm: t[1],
        rotation_mean_deg: r[0],
        rotation_std_deg: r[1],
    }
}

/// Table I of the paper, in its order (R1 and R2 per case).
pub const TABLE_I: [PublishedRow; 8] = [
    row("R1", "short-hand", [8.824, 4.851], [1.566, 0.797]),
    row("R2", "short-hand", [4.639, 1.226], [0.893, 0.585]),
    row("R1", "long-hand", [11.478, 6.242], [1.684, 0.992]),
    row("R2", "long-hand", [2.711, 0.943], [0.744, 0.443]),
    row("R1", "cop", [9.771, 5.274], [1.568, 0.878]),
    row("R2", "cop", [3.011, 1.105], [0.773, 0.448]),
    row("R1", "average", [10.000, 4.822], [1.515, 0.895]),
    row("R2", "average", [3.198, 1.064], [0.786, 0.492]),
];

/// The published row of `robot` and `case`, if the paper has one.
///
/// ```
/// let row = framereg_bench::evaluation::paper_table::published("R2", "long-hand").unwrap();
/// assert_eq!(row.translation_mean_mm, 2.711);
/// ```
pub fn published(robot: &str, case: &str) -> Option<PublishedRow> {
    TABLE_I
        .iter()
        .find(|row| row.robot == robot && row.case == case)
        .copied()
}
