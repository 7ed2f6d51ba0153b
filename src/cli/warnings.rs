//! Where a command's warnings go: each is printed once in a terminal session.
//!
//! Warnings go to standard error as `warning: ...` lines, and a readable report
//! ends with them too, so that a report redirected to a file keeps them. When
//! standard output and standard error are both the terminal, that would show
//! every warning twice: then only the report has them.

use std::io::IsTerminal;

use super::output::{warn, warnings_section};

/// Where the warnings of one run are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WarningStreams {
    /// As `warning: ...` lines on standard error.
    pub stderr: bool,
    /// At the end of the readable report on standard output.
    pub report: bool,
}

impl WarningStreams {
    /// The streams for a run that prints a readable report on standard output
    /// (`report`) or not, with standard output and standard error a terminal
    /// or not.
    pub fn choose(report: bool, stdout_terminal: bool, stderr_terminal: bool) -> Self {
        Self {
            stderr: !(report && stdout_terminal && stderr_terminal),
            report,
        }
    }
}

/// Writes `warnings` once per terminal ([`WarningStreams::choose`]): to standard
/// error, and to the end of `report` when there is one.
pub fn report_warnings(warnings: &[String], report: Option<&mut String>) {
    let streams = WarningStreams::choose(
        report.is_some(),
        std::io::stdout().is_terminal(),
        std::io::stderr().is_terminal(),
    );
    if streams.stderr {
        warn(warnings);
    }
    if let Some(report) = report {
        report.push_str(&report_section(warnings, streams.stderr));
    }
}

/// The end of a readable report: every warning; "(also on standard error)"
/// when they went there too.
fn report_section(warnings: &[String], also_on_stderr: bool) -> String {
    let section = warnings_section(warnings);
    if also_on_stderr {
        section
    } else {
        section.replace(" (also on standard error):", ":")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_terminal_sees_each_warning_once() {
        // Report and standard error on the same terminal: the report only.
        assert_eq!(
            WarningStreams::choose(true, true, true),
            WarningStreams {
                stderr: false,
                report: true
            }
        );
        // The report redirected (or standard error): both, one of them a file.
        for (stdout, stderr) in [(false, true), (true, false), (false, false)] {
            assert_eq!(
                WarningStreams::choose(true, stdout, stderr),
                WarningStreams {
                    stderr: true,
                    report: true
                }
            );
        }
        // No readable report (--json): standard error only.
        assert_eq!(
            WarningStreams::choose(false, true, true),
            WarningStreams {
                stderr: true,
                report: false
            }
        );
    }

    #[test]
    fn the_section_says_where_else_they_went() {
        let warnings = ["w".to_string()];
        assert!(report_section(&warnings, true).contains("(also on standard error)"));
        let alone = report_section(&warnings, false);
        assert!(alone.contains("1 warning:\n  - w"), "{alone}");
        assert_eq!(report_section(&[], false), "");
    }
}
