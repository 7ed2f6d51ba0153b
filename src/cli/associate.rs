//! `framereg associate`: point pairs from two pose streams (TUM or KITTI files),
//! matched by timestamp or line by line.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde::Serialize;

use framereg_acquire::associate::{
    Association, AssociationMethod, AssociationParams, DropReason, associate,
};
use framereg_acquire::stream::StreamReport;
use framereg_acquire::trajectory::{Trajectory, TrajectoryFormat};
use framereg_acquire::{AcquireError, Stream};

use framereg::core::LengthUnit;

use super::args::{UnitArgs, parse_finite, parse_non_negative};
use super::csv_input::{declared_unit_in_text, display_name, read_text};
use super::error::CliError;
use super::output::check_files;
use super::output::{print, to_json, write_atomically};
use super::pairs_output::named_pairs_csv;
use super::report::rounded;
use super::unit::resolve;
use super::warnings::report_warnings;

/// At most this many dropped samples get a warning line of their own; the rest
/// are counted in one more line (and all are in the JSON).
pub const DROPPED_WARNING_LIMIT: usize = 10;

pub const LONG_ABOUT: &str = "\
Point pairs for `framereg register` from two pose streams: EST (the estimate, \
e.g. the robot's own pose log) and REF (the reference, e.g. a motion-capture or \
laser-tracker log) of the same motion. Each pair's source is an EST position and \
its destination the matched REF position, so `framereg register` on the pairs \
estimates ref_from_est.

TUM files (--format tum, the default): `timestamp tx ty tz qx qy qz qw` a line \
(seconds; the quaternion scalar last), separated by spaces or tabs, `#` comments. \
Timestamps must not decrease. The streams are matched by time: the EST times are \
shifted by --offset (t_est + offset is compared with t_ref) and each sample of the \
stream with fewer samples takes the nearest unused sample of the other stream \
with |t_ref - (t_est + offset)| <= --max-diff (inclusive; of two equally near, the \
earlier), as evo's associate_trajectories does, except that no sample is used \
twice. A sample with no partner is dropped.

KITTI files (--format kitti): 12 numbers a line, the top three rows of the 4x4 \
pose matrix. They have no timestamps: line i of EST is paired with line i of REF, \
the files must have the same number of poses, and --max-diff and --offset do not \
apply.

PAIRS.csv is written atomically with the header src_x,src_y,src_z,dst_x,dst_y,dst_z \
(after a `name` column with --names: the estimate timestamps, or KITTI lines; and \
after a `# unit: ...` line when --unit or a `# unit:` line in either file declares \
one) and every number in its shortest round-trip form, so `framereg register` reads back \
exactly the positions of the streams. A summary (pairs matched, samples dropped \
and unused, each stream's rate) goes to standard output, or one JSON object with \
--json. Each dropped sample (up to 10, then a count) and each stream health \
finding (unsteady rate, gaps, stale values that repeat the previous pose exactly, \
repeated timestamps) goes to standard error as a `warning: ...` line and into the \
JSON's warnings.";

const AFTER_HELP: &str = "\
Examples:
  framereg associate robot.tum tracker.tum -o pairs.csv
  framereg associate robot.tum tracker.tum --max-diff 0.02 --offset -0.5 -o pairs.csv
  framereg associate est.txt gt.txt --format kitti -o pairs.csv --json
  framereg register pairs.csv

A TUM file:
  # timestamp tx ty tz qx qy qz qw
  0.000 100.0 0.0 50.0 0 0 0 1
  0.010 101.5 0.2 50.0 0 0 0 1

JSON fields: n_pairs, first_timestamp, last_timestamp (the EST times of the first \
and last pair; null for KITTI), dropped, dropped_partners_taken, unused, walked \
(\"estimate\" or \"reference\": the stream with fewer samples, whose samples are \
dropped), matched_by (\"timestamps\" or \"lines\"), format, estimate, reference, \
output, estimate_samples, reference_samples, max_diff, offset, max_abs_time_diff, \
mean_abs_time_diff (seconds), estimate_stream and reference_stream (samples, \
rate_hz, jitter, gaps, stale_samples, ...), dropped_samples [{stream, index, line, \
time, reason}], warnings.";

/// `--format` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// timestamp tx ty tz qx qy qz qw a line; matched by timestamp
    Tum,
    /// 12 numbers a line (the top 3x4 of the pose matrix); matched line by line
    Kitti,
}

impl From<FormatArg> for TrajectoryFormat {
    fn from(value: FormatArg) -> Self {
        match value {
            FormatArg::Tum => TrajectoryFormat::Tum,
            FormatArg::Kitti => TrajectoryFormat::Kitti,
        }
    }
}

/// Arguments of `framereg associate`.
#[derive(Debug, Args)]
#[command(long_about = LONG_ABOUT, after_long_help = AFTER_HELP)]
pub struct AssociateArgs {
    /// The estimate stream: the pairs' source points (`-` reads standard input).
    #[arg(value_name = "EST")]
    pub estimate: PathBuf,

    /// The reference stream: the pairs' destination points (`-` reads standard
    /// input).
    #[arg(value_name = "REF")]
    pub reference: PathBuf,

    /// The format of both files.
    #[arg(long, value_enum, value_name = "FORMAT", default_value = "tum")]
    pub format: FormatArg,

    /// Largest |t_ref - (t_est + offset)| of a pair, seconds (inclusive; TUM
    /// only) [default: 0.01].
    #[arg(long, value_name = "SECONDS", value_parser = parse_non_negative)]
    pub max_diff: Option<f64>,

    /// Seconds added to every EST timestamp before matching (TUM only)
    /// [default: 0].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true, value_parser = parse_finite)]
    pub offset: Option<f64>,

    /// The point-pair CSV file to write (atomically).
    #[arg(short, long, value_name = "PAIRS.csv")]
    pub output: PathBuf,

    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    pub json: bool,

    /// Write a `name` column: each pair's estimate timestamp as written (TUM),
    /// or `line_N`, the line of the estimate's pose (KITTI).
    #[arg(long)]
    pub names: bool,

    #[command(flatten)]
    pub unit: UnitArgs,
}

#[derive(Debug, Serialize)]
struct DroppedJson {
    stream: Stream,
    index: usize,
    line: Option<usize>,
    time: f64,
    reason: DropReason,
}

#[derive(Debug, Serialize)]
struct AssociateJson<'a> {
    n_pairs: usize,
    first_timestamp: Option<f64>,
    last_timestamp: Option<f64>,
    dropped: usize,
    dropped_partners_taken: usize,
    unused: usize,
    walked: Stream,
    matched_by: &'static str,
    format: &'static str,
    estimate: &'a str,
    reference: &'a str,
    output: String,
    estimate_samples: usize,
    reference_samples: usize,
    max_diff: Option<f64>,
    offset: Option<f64>,
    max_abs_time_diff: Option<f64>,
    mean_abs_time_diff: Option<f64>,
    estimate_stream: &'a StreamReport,
    reference_stream: &'a StreamReport,
    dropped_samples: Vec<DroppedJson>,
    warnings: &'a [String],
}

/// The two streams with their display names.
struct Streams {
    estimate: Trajectory,
    reference: Trajectory,
    estimate_name: String,
    reference_name: String,
}

impl Streams {
    fn name(&self, stream: Stream) -> &str {
        match stream {
            Stream::Estimate => &self.estimate_name,
            Stream::Reference => &self.reference_name,
        }
    }

    fn trajectory(&self, stream: Stream) -> &Trajectory {
        match stream {
            Stream::Estimate => &self.estimate,
            Stream::Reference => &self.reference,
        }
    }
}

/// The other stream.
fn other(stream: Stream) -> Stream {
    match stream {
        Stream::Estimate => Stream::Reference,
        Stream::Reference => Stream::Estimate,
    }
}

/// Runs `framereg associate`.
///
/// # Errors
/// Malformed files (file, line and column), streams that cannot be matched,
/// options that do not apply, an unwritable output file.
pub fn run(args: &AssociateArgs) -> Result<(), CliError> {
    check_files(
        &[("EST", &args.estimate), ("REF", &args.reference)],
        Some(&args.output),
    )?;
    let format = TrajectoryFormat::from(args.format);
    if format == TrajectoryFormat::Kitti {
        let given: Vec<&str> = [
            ("--max-diff", args.max_diff.is_some()),
            ("--offset", args.offset.is_some()),
        ]
        .iter()
        .filter(|(_, given)| *given)
        .map(|(flag, _)| *flag)
        .collect();
        if !given.is_empty() {
            return Err(CliError::usage(format!(
                "{} cannot be used with --format kitti: KITTI files have no timestamps and \
                 are matched line by line",
                given.join(" and ")
            )));
        }
    }
    type Read = (Trajectory, String, Option<LengthUnit>);
    let read = |path: &PathBuf| -> Result<Read, CliError> {
        let name = display_name(path);
        let text = read_text(path)?;
        let unit = resolve(
            args.unit.unit(),
            declared_unit_in_text(&name, &text)?,
            &name,
        )?;
        let trajectory =
            Trajectory::parse(format, &text).map_err(|e| CliError::parse(&name, &e))?;
        Ok((trajectory, name, unit))
    };
    let (estimate, estimate_name, estimate_unit) = read(&args.estimate)?;
    let (reference, reference_name, reference_unit) = read(&args.reference)?;
    if let (Some(e), Some(r)) = (estimate_unit, reference_unit)
        && e != r
    {
        return Err(CliError::usage(format!(
            "{estimate_name} declares the unit {e} and {reference_name} {r}; the streams must \
             be in one unit"
        )));
    }
    let unit = estimate_unit.or(reference_unit);
    let streams = Streams {
        estimate,
        reference,
        estimate_name,
        reference_name,
    };

    let mut params = AssociationParams::new();
    if let Some(max_diff) = args.max_diff {
        params = params.with_max_diff(max_diff)?;
    }
    if let Some(offset) = args.offset {
        params = params.with_offset(offset)?;
    }
    let association = associate(&streams.estimate, &streams.reference, &params)
        .map_err(|e| explain(e, &streams))?;

    let warnings = warnings(&association, &streams);
    let names: Option<Vec<String>> = args.names.then(|| pair_names(&association, &streams));
    let csv = named_pairs_csv(&association.pairs, names.as_deref(), unit);
    write_atomically(&args.output, csv.as_bytes())?;

    let summary = association.summary();
    if args.json {
        let json = AssociateJson {
            n_pairs: summary.n_pairs,
            first_timestamp: summary.first_timestamp,
            last_timestamp: summary.last_timestamp,
            dropped: summary.dropped,
            dropped_partners_taken: summary.dropped_partners_taken,
            unused: summary.unused,
            walked: summary.walked,
            matched_by: matched_by(&association),
            format: format.name(),
            estimate: &streams.estimate_name,
            reference: &streams.reference_name,
            output: args.output.display().to_string(),
            estimate_samples: summary.estimate_samples,
            reference_samples: summary.reference_samples,
            max_diff: summary.max_diff,
            offset: summary.offset,
            max_abs_time_diff: summary.max_abs_time_diff,
            mean_abs_time_diff: summary.mean_abs_time_diff,
            estimate_stream: &association.estimate_report,
            reference_stream: &association.reference_report,
            dropped_samples: association
                .dropped
                .iter()
                .map(|d| DroppedJson {
                    stream: d.stream,
                    index: d.index,
                    line: streams.trajectory(d.stream).line(d.index),
                    time: d.time,
                    reason: d.reason,
                })
                .collect(),
            warnings: &warnings,
        };
        report_warnings(&warnings, None);
        print(&to_json(&json)?)
    } else {
        let mut text = readable(&association, &streams, &args.output);
        report_warnings(&warnings, Some(&mut text));
        print(&text)
    }
}

/// The name of each pair: the estimate's timestamp as written (shortest
/// round-trip form), or `line_N` for a KITTI pose.
fn pair_names(association: &Association, streams: &Streams) -> Vec<String> {
    association
        .matches
        .iter()
        .map(|m| match m.estimate_time {
            Some(time) => time.to_string(),
            None => streams.estimate.line(m.estimate_index).map_or_else(
                || format!("pose_{}", m.estimate_index + 1),
                |line| format!("line_{line}"),
            ),
        })
        .collect()
}

fn matched_by(association: &Association) -> &'static str {
    match association.method {
        AssociationMethod::Timestamps { .. } => "timestamps",
        AssociationMethod::Index => "lines",
        _ => "another rule",
    }
}

/// Seconds, rounded for reading (`0.02`, not `0.020000000000000018`).
fn seconds(value: f64) -> String {
    rounded(value, 6)
}

/// An association error in the terms of the two files.
fn explain(error: AcquireError, streams: &Streams) -> CliError {
    let (est, reference) = (&streams.estimate_name, &streams.reference_name);
    match error {
        AcquireError::LengthMismatch {
            estimate,
            reference: ref_len,
        } => CliError::Failed(format!(
            "{est} has {estimate} poses and {reference} has {ref_len}: KITTI files are matched \
             line by line and need the same number of poses"
        )),
        error @ AcquireError::NoMatches { .. } => CliError::Failed(format!(
            "{est} and {reference}: {error}; check --offset (the difference between the two \
             clocks) or raise --max-diff"
        )),
        other => CliError::acquire_in(&format!("{est} and {reference}"), other),
    }
}

/// The warning lines: each stream's health findings, then the dropped samples.
fn warnings(association: &Association, streams: &Streams) -> Vec<String> {
    let mut out: Vec<String> = association
        .warnings()
        .iter()
        .map(|(stream, warning)| format!("{stream} stream {}: {warning}", streams.name(*stream)))
        .collect();
    let max_diff = match association.method {
        AssociationMethod::Timestamps { max_diff, .. } => max_diff,
        AssociationMethod::Index => 0.0,
        _ => 0.0,
    };
    for dropped in association.dropped.iter().take(DROPPED_WARNING_LIMIT) {
        let name = streams.name(dropped.stream);
        let place = match streams.trajectory(dropped.stream).line(dropped.index) {
            Some(line) => format!("{name} line {line}"),
            None => name.to_string(),
        };
        let partner = other(dropped.stream);
        let why = match dropped.reason {
            DropReason::NoPartnerWithinTolerance { nearest_diff } => format!(
                "no {partner} sample within {} s (the nearest is {} s away)",
                seconds(max_diff),
                seconds(nearest_diff)
            ),
            DropReason::PartnersTaken { candidates } => {
                let plural = if candidates == 1 { "" } else { "s" };
                format!(
                    "the {candidates} {partner} sample{plural} within {} s already paired with \
                     earlier samples",
                    seconds(max_diff)
                )
            }
            _ => format!("no {partner} sample paired with it"),
        };
        out.push(format!(
            "dropped {} sample {} ({place}, t = {} s): {why}",
            dropped.stream, dropped.index, dropped.time
        ));
    }
    let more = association
        .dropped
        .len()
        .saturating_sub(DROPPED_WARNING_LIMIT);
    if more > 0 {
        let plural = if more == 1 { "" } else { "s" };
        out.push(format!(
            "... and {more} more dropped sample{plural} (all are listed in the --json output's \
             dropped_samples)"
        ));
    }
    out
}

fn rate(report: &StreamReport) -> String {
    match report.rate_hz {
        Some(hz) => format!(", {} Hz", rounded(hz, 3)),
        None => String::new(),
    }
}

fn readable(association: &Association, streams: &Streams, output: &std::path::Path) -> String {
    let summary = association.summary();
    let n = summary.n_pairs;
    let plural = if n == 1 { "" } else { "s" };
    let mut out = match association.method {
        AssociationMethod::Timestamps { max_diff, offset } => format!(
            "matched {n} pair{plural} by timestamp (|t_ref - (t_est + offset)| <= {} s, offset \
             {} s)\n",
            seconds(max_diff),
            seconds(offset)
        ),
        AssociationMethod::Index => format!("matched {n} pair{plural} line by line\n"),
        _ => format!("matched {n} pair{plural}\n"),
    };
    out.push_str(&format!(
        "  estimate  {}: {} samples{}\n  reference {}: {} samples{}\n",
        streams.estimate_name,
        summary.estimate_samples,
        rate(&association.estimate_report),
        streams.reference_name,
        summary.reference_samples,
        rate(&association.reference_report),
    ));
    let walked = summary.walked;
    let walked_samples = streams.trajectory(walked).len();
    let taken = if summary.dropped_partners_taken > 0 {
        format!(
            " ({} because every partner was taken)",
            summary.dropped_partners_taken
        )
    } else {
        String::new()
    };
    out.push_str(&format!(
        "  dropped:  {} of the {walked_samples} {walked} samples{taken}\n",
        summary.dropped
    ));
    let unused_of = streams.trajectory(other(walked)).len();
    out.push_str(&format!(
        "  unused:   {} of the {unused_of} {} samples\n",
        summary.unused,
        other(walked)
    ));
    if let (Some(first), Some(last)) = (summary.first_timestamp, summary.last_timestamp) {
        out.push_str(&format!(
            "  pairs from t = {first} s to t = {last} s (estimate time)"
        ));
        if let (Some(mean), Some(max)) = (summary.mean_abs_time_diff, summary.max_abs_time_diff) {
            out.push_str(&format!(
                "; |dt| mean {} s, max {} s",
                seconds(mean),
                seconds(max)
            ));
        }
        out.push('\n');
    }
    out.push_str(&format!(
        "pairs written to {} (source = estimate positions, destination = reference positions)\n",
        output.display()
    ));
    out
}
