//! `framereg ks`: the two-sample Kolmogorov–Smirnov test on one column of two
//! CSV files.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use framereg::stats::{Alternative, KsMode, KsResult, ks_2samp};

use super::csv_input::{ColumnData, is_stdin, read_column};
use super::error::CliError;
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
blank lines are ignored. The test uses the column named by --column in both files, \
or the first column of each when none is named. Every value of that column must be \
a finite number.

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

JSON: {statistic, pvalue, mode (\"exact\" or \"asymp\", the method actually used), \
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

    /// Second sample's CSV file (`-` reads standard input).
    #[arg(value_name = "B.csv")]
    pub b: PathBuf,

    /// Column to test, in both files (default: the first column of each).
    #[arg(short, long, value_name = "NAME")]
    pub column: Option<String>,

    /// Alternative hypothesis.
    #[arg(long, value_enum, value_name = "WHICH", default_value = "two-sided")]
    pub alternative: AlternativeArg,

    /// How the p-value is computed.
    #[arg(long, value_enum, value_name = "MODE", default_value = "auto")]
    pub mode: ModeArg,

    /// Print a JSON object instead of the readable report.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
struct KsJson {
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
    if is_stdin(&args.a) && is_stdin(&args.b) {
        return Err(CliError::usage(
            "only one of A.csv and B.csv can be `-` (standard input)",
        ));
    }
    let a = read_column(&args.a, args.column.as_deref())?;
    let b = read_column(&args.b, args.column.as_deref())?;
    let result = ks_2samp(
        &a.values,
        &b.values,
        args.alternative.into(),
        args.mode.into(),
    )
    .map_err(|e| CliError::Failed(format!("KS test on {} and {}: {e}", a.file, b.file)))?;
    let warnings = fallback_warning(&result).into_iter().collect::<Vec<_>>();
    warn(&warnings);
    if args.json {
        let json = KsJson {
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
        "two-sample Kolmogorov-Smirnov test ({}, {} p-value)\n\n",
        result.alternative, result.mode
    );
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
        result.pvalue,
        if warnings.is_empty() {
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
