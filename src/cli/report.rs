//! Human-readable report formatting: fixed-point numbers, matrices and
//! right-aligned tables.

use framereg::core::{Isometry3, Matrix4, ResidualStats, Similarity3};
use framereg::pose::{Pose, PoseConvention};

/// The transform section of a readable report (`register`, `average`): the 4×4
/// matrix `target_from_source` with the scale folded into its rotation block, the
/// pose in `xyzrpy` (lengths in `unit`, e.g. "mm" or "input units"), and the
/// scale.
pub fn transform_block(target_from_source: &Isometry3, scale: f64, unit: &str) -> String {
    let mut out = String::from("target_from_source (world_from_robot, H(N<-R)), 4x4:\n");
    let matrix = Similarity3::from_isometry(*target_from_source, scale).to_homogeneous();
    out.push_str(&matrix4(&matrix, 9, "  "));
    if scale != 1.0 {
        out.push_str(&format!(
            "  (scale {scale} is included in the rotation block)\n"
        ));
    }
    let values: Vec<String> = Pose::from_isometry(*target_from_source)
        .to_values(PoseConvention::Xyzrpy)
        .iter()
        .map(|v| fixed(*v, 6))
        .collect();
    out.push_str(&format!(
        "\npose (xyzrpy: x, y, z {unit}; roll, pitch, yaw deg):\n  {}\n",
        values.join(", ")
    ));
    out.push_str(&format!("scale: {scale}\n"));
    out
}

/// How many rejected pairs a report names before it only counts the rest.
pub const REJECTED_NAMED: usize = 10;

/// evo's APE statistics of the fitted residuals, one line each.
pub fn residual_stats_block(
    stats: &ResidualStats,
    fitted: usize,
    unit: &str,
    decimals: usize,
) -> String {
    let plural = if fitted == 1 { "" } else { "s" };
    let mut table = Table::new(&["", ""]).left(0);
    for (name, value) in [
        ("rms", stats.rms),
        ("mean", stats.mean),
        ("median", stats.median),
        ("std", stats.std),
        ("min", stats.min),
        ("max", stats.max),
    ] {
        table.row(vec![name.to_string(), fixed(value, decimals)]);
    }
    let rendered = table.render("  ");
    // The empty header line of the table is dropped.
    let body: String = rendered.lines().skip(1).map(|l| format!("{l}\n")).collect();
    format!(
        "\nresidual statistics ({unit}; over the {fitted} fitted pair{plural}, as evo_ape \
         computes them: population std):\n{body}"
    )
}

/// "rejected: 3 pairs of 40: pair 2 \"s2\" (line 4), ..." (`what` is
/// "rejected" or e.g. "left out (weight 0)") naming the first
/// [`REJECTED_NAMED`] and counting the rest; nothing when none is left out.
pub fn rejected_pairs(inliers: &[bool], what: &str, describe: impl Fn(usize) -> String) -> String {
    let rejected: Vec<usize> = (0..inliers.len()).filter(|&i| !inliers[i]).collect();
    if rejected.is_empty() {
        return String::new();
    }
    let plural = if rejected.len() == 1 { "" } else { "s" };
    let mut named: Vec<String> = rejected
        .iter()
        .take(REJECTED_NAMED)
        .map(|&i| describe(i))
        .collect();
    if rejected.len() > REJECTED_NAMED {
        named.push(format!(
            "and {} more (the JSON's inliers mask has them all)",
            rejected.len() - REJECTED_NAMED
        ));
    }
    format!(
        "\n{what}: {} pair{plural} of {}: {}\n",
        rejected.len(),
        inliers.len(),
        named.join(", ")
    )
}

/// `value` with `decimals` digits after the point, never `-0.000`.
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_string()
    } else {
        text
    }
}

/// `value` rounded to `decimals` digits after the point, without trailing zeros
/// (`90`, `0.5`, `-12.125`), never `-0`.
pub fn rounded(value: f64, decimals: usize) -> String {
    let text = fixed(value, decimals);
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// Pose values as `"v1, v2, ..."`: rounded to `decimals` when given, otherwise
/// in the shortest form that reads back to the same `f64`.
pub fn pose_values(values: &[f64], decimals: Option<usize>) -> String {
    match decimals {
        Some(decimals) => values
            .iter()
            .map(|v| rounded(*v, decimals))
            .collect::<Vec<_>>()
            .join(", "),
        None => framereg::pose::format_values(values),
    }
}

/// A 4×4 matrix, one row per line, columns aligned, each line indented.
pub fn matrix4(matrix: &Matrix4, decimals: usize, indent: &str) -> String {
    let cells: Vec<Vec<String>> = (0..4)
        .map(|i| (0..4).map(|j| fixed(matrix[(i, j)], decimals)).collect())
        .collect();
    let width = cells.iter().flatten().map(String::len).max().unwrap_or(0);
    let mut out = String::new();
    for row in cells {
        out.push_str(indent);
        let line: Vec<String> = row.iter().map(|c| format!("{c:>width$}")).collect();
        out.push_str(&line.join("  "));
        out.push('\n');
    }
    out
}

/// A table with a header row; every column right-aligned except those listed in
/// `left`.
#[derive(Debug, Clone, Default)]
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    left: Vec<usize>,
}

impl Table {
    /// A table with these column headings.
    pub fn new(header: &[&str]) -> Self {
        Self {
            header: header.iter().map(ToString::to_string).collect(),
            ..Self::default()
        }
    }

    /// Left-aligns column `index`.
    #[must_use]
    pub fn left(mut self, index: usize) -> Self {
        self.left.push(index);
        self
    }

    /// Adds a row (missing cells are empty).
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// The table as text, each line indented by `indent`.
    pub fn render(&self, indent: &str) -> String {
        let columns = self.header.len();
        let widths: Vec<usize> = (0..columns)
            .map(|c| {
                self.rows
                    .iter()
                    .filter_map(|r| r.get(c))
                    .chain(std::iter::once(&self.header[c]))
                    .map(|s| s.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let mut out = String::new();
        for cells in std::iter::once(&self.header).chain(&self.rows) {
            let line: Vec<String> = (0..columns)
                .map(|c| {
                    let cell = cells.get(c).map_or("", String::as_str);
                    let pad = widths[c].saturating_sub(cell.chars().count());
                    if self.left.contains(&c) {
                        format!("{cell}{}", " ".repeat(pad))
                    } else {
                        format!("{}{cell}", " ".repeat(pad))
                    }
                })
                .collect();
            out.push_str(indent);
            out.push_str(line.join("  ").trim_end());
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_never_prints_negative_zero() {
        assert_eq!(fixed(-0.0000001, 3), "0.000");
        assert_eq!(fixed(-0.0, 2), "0.00");
        assert_eq!(fixed(-1.5, 1), "-1.5");
        assert_eq!(fixed(2.0, 0), "2");
    }

    #[test]
    fn rounded_trims_zeros() {
        assert_eq!(rounded(89.999_999_999_999_99, 6), "90");
        assert_eq!(rounded(0.5, 3), "0.5");
        assert_eq!(rounded(-0.000_000_1, 3), "0");
        assert_eq!(rounded(1234.0, 0), "1234");
        assert_eq!(
            pose_values(&[1.0, 0.1 + 0.2], None),
            "1, 0.30000000000000004"
        );
        assert_eq!(pose_values(&[1.0, 0.1 + 0.2], Some(3)), "1, 0.3");
    }

    #[test]
    fn rejected_pairs_are_named_then_counted() {
        let mut inliers = vec![true; 30];
        assert_eq!(
            rejected_pairs(&inliers, "rejected", |i| format!("p{i}")),
            ""
        );
        inliers[3] = false;
        assert_eq!(
            rejected_pairs(&inliers, "rejected", |i| format!("p{i}")),
            "\nrejected: 1 pair of 30: p3\n"
        );
        for flag in inliers.iter_mut().skip(10).take(12) {
            *flag = false;
        }
        let text = rejected_pairs(&inliers, "rejected", |i| format!("p{i}"));
        assert!(
            text.starts_with("\nrejected: 13 pairs of 30: p3, p10, "),
            "{text}"
        );
        assert!(text.contains("p18, and 3 more"), "{text}");
    }

    #[test]
    fn statistics_are_listed_with_their_unit() {
        let stats = ResidualStats::of(&[1.0, 3.0]).unwrap();
        let text = residual_stats_block(&stats, 2, "m", 6);
        assert!(text.contains("(m; over the 2 fitted pairs"), "{text}");
        assert!(text.contains("  median  2.000000\n"), "{text}");
        assert!(text.contains("  std     1.000000\n"), "{text}");
    }

    #[test]
    fn tables_align() {
        let mut table = Table::new(&["name", "value"]).left(0);
        table.row(vec!["a".into(), "1.5".into()]);
        table.row(vec!["long".into(), "10.25".into()]);
        assert_eq!(table.render(""), "name  value\na       1.5\nlong  10.25\n");
    }
}
