//! `framereg ks`: the two-sample Kolmogorov–Smirnov test on one column of two
//! CSV files, two columns of one file, or the two groups of a long-format file.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use framereg::stats::{Alternative, KsMode, KsResult, ks_2samp};

use super::args::UnitArgs;
use super::csv_input::{
    ColumnData, column_from_table, display_name, is_stdin, parse_table, read_column, read_text,
};
use super::error::CliError;
use super::error::Location;
use super::output::{print, to_json, warn};
use super::report::Table;

/// The significance level the readable report judges the p-value against.
pub const ALPHA: f64 = 0.05;

pub const LONG_ABOUT: &str = "\
The two-sample Kolmogorov-Smirnov test: do two samples (e.g. the translation \
errors of two registration methods at the same sites) come from the same \
distribution? It gives the same statistic and p-value as SciPy's \
scipy.stats.ks_2samp(a, b, alternative, method).

Each file is CSV with a header line; lines starting with `#` are comments and \
blank lines are ignored. The samples are:
- with two files: the column named by --column in both files (or the first \
column of each when none is named), or with --column a,b column a of A.csv and \
column b of B.csv;
- with one file and --column a,b: its columns a and b;
- with one file and --by GROUP (the long format): the values of --column (or of \
the first column other than GROUP) split by the label in column GROUP, which \
must hold exactly two labels (sample A is the first to appear).
Every value used must be a finite number. Testing a sample against itself (the \
same file and column twice) gives D = 0 and p = 1 and is warned about.

--alternative: two-sided (the CDFs differ), less (the CDF of A is below that of B \
somewhere: A tends to be larger), greater (A tends to be smaller). --mode: exact \
(the exact null distribution), asymp (the asymptotic one), auto (exact unless a \
sample has more than 10000 values). Where the exact p-value is attempted but \
impossible (sizes whose lcm reaches 2^31 - 1, a one-sided path count that \
overflows, a probability that rounds outside [0, 1]), the asymptotic p-value is \
used, \"mode\" says \"asymp\", and a `warning: ...` line on standard error says why \
(SciPy's RuntimeWarning). The statistic is SciPy's, bit for bit: the \
floating-point difference of the two empirical CDFs in asymp mode, the exact \
lattice value h/lcm(n_a, n_b) where the exact p-value is attempted. The readable \
report also says whether the samples differ at alpha = 0.05.";

const AFTER_HELP: &str = "\
Examples:
  framereg ks short_hand.csv long_hand.csv
  framereg ks r1.csv r2.csv --column translation_error_mm --alternative greater
  framereg ks a.csv b.csv --mode asymp --json
  framereg ks errors.csv --column kabsch,three_point      # two columns of one file
  framereg ks errors.csv --by method --column error        # long format

The readable report prints the p-value in scientific notation below 1e-4 \
(4.136e-92); the JSON has the full number.

JSON: {unit (--unit, or null), statistic, pvalue, mode (\"exact\" or \"asymp\", the method actually used), \
n_a, n_b, alternative}.";

/// `--alternative` values (SciPy's names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlternativeArg {
    /// The CDFs of A and B differ (statistic D = sup |F_a - F_b|)
    TwoSided,
    /// The CDF of A is below B's somewhere: A tends to be larger (D- = sup (F_b - F_a))
    Less,
    /// The CDF of A is above B's somewhere: A tends to be smaller (D+ = sup (F_a - F_b))
    Greater,
}

impl From<AlternativeArg> for Alternative {
    fn from(value: AlternativeArg) -> Self {
        match value {
            AlternativeArg::TwoSided => Alternative::TwoSided,
            AlternativeArg::Less => Alternative::Less,
            AlternativeArg::Greater => Alternative::Greater,
        }
    }
}

/// `--mode` values (SciPy's `method` names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModeArg {
    /// Exact unless a sample has more than 10000 values
    Auto,
    /// The exact null distribution (falls back to asymp when impossible)
    Exact,
    /// The asymptotic distribution
    Asymp,
}

impl From<ModeArg> for KsMode {
    fn from(value: ModeArg) -> Self {
        match value {
            ModeArg::Auto => KsMode::Auto,
            ModeArg::Exact => KsMode::Exact,
            ModeArg::Asymp => KsMode::Asymp,
        }
    }
}

/// Arguments of `framereg ks`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct KsArgs {
    /// First sample's CSV file (`-` reads standard input).
    #[arg(value_name = "A.csv")]
    pub a: PathBuf,

    /// Second sample's CSV file (`-` reads standard input); without it, the two
    /// samples come from A.csv (--column a,b or --by).
    #[arg(value_name = "B.csv")]
    pub b: Option<PathBuf>,

    /// Column to test, in both files (default: the first column of each); or
    /// `a,b`: column a for sample A and column b for sample B.
    #[arg(short, long, value_name = "NAME[,NAME]")]
    pub column: Option<String>,

    /// Long format: the column whose two labels split the values into the two
    /// samples (one file only).
    #[arg(long, value_name = "GROUP")]
    pub by: Option<String>,

    /// Alternative hypothesis.
    #[arg(long, value_enum, value_name = "WHICH", default_value = "two-sided")]
    pub alternative: AlternativeArg,

    /// How the p-value is computed.
    #[arg(long, value_enum, value_name = "MODE", default_value = "auto")]
    pub mode: ModeArg,

    /// Print a JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,

    #[command(flatten)]
    pub unit: UnitArgs,
}

#[derive(Debug, Serialize)]
struct KsJson {
    unit: Option<framereg::core::LengthUnit>,
    statistic: f64,
    pvalue: f64,
    mode: KsMode,
    n_a: usize,
    n_b: usize,
    alternative: Alternative,
}

/// Runs `framereg ks`.
///
/// # Errors
/// Unreadable files, bad CSV (with file, line and column), an unknown column,
/// or both samples from standard input.
pub fn run(args: &KsArgs) -> Result<(), CliError> {
    let [a, b] = samples(args)?;
    let mut warnings: Vec<String> = same_sample_warning(args, &a, &b).into_iter().collect();
    let result = ks_2samp(
        &a.values,
        &b.values,
        args.alternative.into(),
        args.mode.into(),
    )
    .map_err(|e| CliError::Failed(format!("KS test on {} and {}: {e}", a.file, b.file)))?;
    let fallback = fallback_warning(&result);
    let fell_back = fallback.is_some();
    warnings.extend(fallback);
    warn(&warnings);
    if args.json {
        let json = KsJson {
            unit: args.unit.unit(),
            statistic: result.statistic,
            pvalue: result.pvalue,
            mode: result.mode,
            n_a: result.n_a,
            n_b: result.n_b,
            alternative: result.alternative,
        };
        return print(&to_json(&json)?);
    }
    let mut out = format!(
        "two-sample Kolmogorov-Smirnov test ({}, {} p-value)\n",
        result.alternative, result.mode
    );
    if let Some(unit) = args.unit.unit() {
        out.push_str(&format!("values in {unit}\n"));
    }
    out.push('\n');
    let mut table = Table::new(&["sample", "file", "column", "n"])
        .left(0)
        .left(1)
        .left(2);
    for (label, data) in [("A", &a), ("B", &b)] {
        table.row(sample_row(label, data));
    }
    out.push_str(&table.render("  "));
    // `+ 0.0` shows SciPy's -0.0 (an absent one-sided difference) as 0.
    out.push_str(&format!(
        "\n  statistic: {}\n  p-value:   {}{}\n\n",
        result.statistic + 0.0,
        pvalue_text(result.pvalue),
        if !fell_back {
            ""
        } else {
            " (asymptotic: the exact p-value was not possible, see the warning)"
        }
    ));
    let verdict = if result.pvalue < ALPHA {
        "the samples differ significantly"
    } else {
        "no significant difference"
    };
    out.push_str(&format!("at alpha = {ALPHA}: {verdict}\n"));
    print(&out)
}

/// The column names of `--column`: none, one (both samples) or two (`a,b`).
fn column_names(column: Option<&str>) -> Result<Vec<&str>, CliError> {
    let Some(column) = column else {
        return Ok(Vec::new());
    };
    let names: Vec<&str> = column.split(',').map(str::trim).collect();
    if names.len() > 2 || names.iter().any(|name| name.is_empty()) {
        return Err(CliError::usage(format!(
            "--column takes one column name or two separated by a comma (a,b), got {column:?}"
        )));
    }
    Ok(names)
}

/// The two samples the arguments name.
fn samples(args: &KsArgs) -> Result<[ColumnData; 2], CliError> {
    let names = column_names(args.column.as_deref())?;
    if let Some(by) = &args.by {
        if args.b.is_some() {
            return Err(CliError::usage(
                "--by splits one long-format file into the two samples; give only A.csv",
            ));
        }
        let value = match names[..] {
            [] => None,
            [value] => Some(value),
            _ => {
                return Err(CliError::usage(
                    "with --by, --column names the one column of values (or leave it out for \
                     the first column other than the group's)",
                ));
            }
        };
        return long_format(&args.a, by, value);
    }
    match (&args.b, &names[..]) {
        (Some(b), names) => {
            if is_stdin(&args.a) && is_stdin(b) {
                return Err(CliError::usage(
                    "only one of A.csv and B.csv can be `-` (standard input)",
                ));
            }
            let (column_a, column_b) = match names {
                [] => (None, None),
                [both] => (Some(*both), Some(*both)),
                [a, b, ..] => (Some(*a), Some(*b)),
            };
            Ok([read_column(&args.a, column_a)?, read_column(b, column_b)?])
        }
        (None, [a, b]) => {
            let table = parse_table(&display_name(&args.a), &read_text(&args.a)?, "value")?;
            Ok([
                column_from_table(&table, Some(a))?,
                column_from_table(&table, Some(b))?,
            ])
        }
        (None, _) => Err(CliError::usage(
            "with one file, name its two columns (--column a,b) or the column that splits it \
             into two samples (--by GROUP); or give B.csv",
        )),
    }
}

/// The two samples of a long-format file: the values of `value` (or the first
/// column other than `by`) split by the two labels of column `by`.
fn long_format(
    path: &std::path::Path,
    by: &str,
    value: Option<&str>,
) -> Result<[ColumnData; 2], CliError> {
    let table = parse_table(&display_name(path), &read_text(path)?, "value")?;
    let header = Location::line(&table.file, table.header_line);
    let no_column = |name: &str| {
        CliError::input(
            header.clone(),
            format!(
                "no column named {name:?}; the columns are {}",
                table.columns.join(",")
            ),
        )
    };
    let group = table.column_index(by).ok_or_else(|| no_column(by))?;
    let values = match value {
        Some(name) => table.column_index(name).ok_or_else(|| no_column(name))?,
        None => (0..table.columns.len())
            .find(|&index| index != group)
            .ok_or_else(|| {
                CliError::input(
                    header.clone(),
                    format!("--by {by}: the file has no other column to hold the values"),
                )
            })?,
    };
    let mut labels: Vec<String> = Vec::new();
    let mut samples: Vec<Vec<f64>> = Vec::new();
    for (index, row) in table.rows.iter().enumerate() {
        let label = &row.fields[group];
        let slot = match labels.iter().position(|known| known == label) {
            Some(slot) => slot,
            None => {
                labels.push(label.clone());
                samples.push(Vec::new());
                labels.len() - 1
            }
        };
        samples[slot].push(table.number(row, values, &format!("value {index}"))?);
    }
    if labels.len() != 2 {
        return Err(CliError::input(
            Location::file(&table.file),
            format!(
                "--by {by}: the column holds {} label{} ({}); the long format needs exactly two",
                labels.len(),
                if labels.len() == 1 { "" } else { "s" },
                labels
                    .iter()
                    .map(|l| format!("{l:?}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    let column = |label: &str| {
        format!(
            "{} ({} = {label})",
            table.columns[values], table.columns[group]
        )
    };
    let mut samples = samples.into_iter();
    let a = samples.next().unwrap_or_default();
    let b = samples.next().unwrap_or_default();
    Ok([
        ColumnData {
            file: table.file.clone(),
            column: column(&labels[0]),
            values: a,
        },
        ColumnData {
            file: table.file.clone(),
            column: column(&labels[1]),
            values: b,
        },
    ])
}

/// A warning when both samples are one column of one file: the test then
/// compares a sample with itself.
fn same_sample_warning(args: &KsArgs, a: &ColumnData, b: &ColumnData) -> Option<String> {
    let b_path = args.b.as_deref().unwrap_or(&args.a);
    let same_file = args.b.is_none()
        || match (args.a.canonicalize(), b_path.canonicalize()) {
            (Ok(x), Ok(y)) => x == y,
            _ => args.a == b_path,
        };
    (same_file && a.column.eq_ignore_ascii_case(&b.column)).then(|| {
        format!(
            "KS test: both samples are column {:?} of {}: the test compares a sample with \
             itself (D = 0, p = 1); name two files or two columns",
            a.column, a.file
        )
    })
}

/// A p-value as the report prints it: scientific notation below 1e-4
/// (`4.136e-92`, not ninety zeros), else the shortest round-trip form.
fn pvalue_text(pvalue: f64) -> String {
    if pvalue != 0.0 && pvalue.abs() < 1e-4 {
        format!("{pvalue:.3e}")
    } else {
        pvalue.to_string()
    }
}

/// The warning for an exact p-value that was attempted but impossible
/// (where SciPy's `ks_2samp` emits a `RuntimeWarning`), if any.
fn fallback_warning(result: &KsResult) -> Option<String> {
    result.exact_fallback.as_ref().map(|reason| {
        format!(
            "KS test: the exact p-value is not possible for samples of {} and {} values \
             ({reason}); the asymptotic p-value was used (mode \"asymp\")",
            result.n_a, result.n_b
        )
    })
}

fn sample_row(label: &str, data: &ColumnData) -> Vec<String> {
    vec![
        label.to_string(),
        data.file.clone(),
        data.column.clone(),
        data.values.len().to_string(),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_p_values_are_scientific() {
        assert_eq!(pvalue_text(4.136_123e-92), "4.136e-92");
        assert_eq!(pvalue_text(0.031), "0.031");
        assert_eq!(pvalue_text(0.0), "0");
        assert_eq!(pvalue_text(1.0), "1");
    }

    #[test]
    fn columns_are_one_or_two_names() {
        assert_eq!(column_names(None).unwrap(), Vec::<&str>::new());
        assert_eq!(column_names(Some("a, b")).unwrap(), ["a", "b"]);
        assert!(column_names(Some("a,b,c")).is_err());
        assert!(column_names(Some("a,")).is_err());
    }
}
