//! The per-site and per-seat CSV files of a report.

use std::fmt::Write as _;

use crate::evaluation::results::StudyResults;

/// The per-site file's name.
pub const SITES_FILE: &str = "sites.csv";
/// The per-seat file's name.
pub const SEATS_FILE: &str = "seats.csv";

/// One row per robot, case, method and site:
/// `robot,case,method,site,distance,translation_error,rotation_error_deg`
/// (lengths in the study's unit, full precision).
pub fn sites(results: &StudyResults) -> String {
    let mut text =
        String::from("robot,case,method,site,distance,translation_error,rotation_error_deg\n");
    for result in &results.results {
        for site in &result.sites {
            let _ = writeln!(
                text,
                "{},{},{},{},{},{},{}",
                result.robot,
                result.case,
                result.method,
                site.site,
                site.distance,
                site.translation_error,
                site.rotation_error_deg
            );
        }
    }
    text
}

/// One row per verification seat and result: the self-reported errors and,
/// on a simulated cell, the reference measurement (empty otherwise).
pub fn seats(results: &StudyResults) -> String {
    let mut text = String::from(
        "robot,case,method,seat,distance,reported_translation_error,reported_rotation_error_deg,\
         measured_translation_error,measured_rotation_error_deg\n",
    );
    let optional = |value: Option<f64>| value.map(|v| v.to_string()).unwrap_or_default();
    for result in &results.results {
        for seat in &result.seats {
            let _ = writeln!(
                text,
                "{},{},{},{},{},{},{},{},{}",
                result.robot,
                result.case,
                result.method,
                seat.seat,
                seat.distance,
                seat.reported_translation_error,
                seat.reported_rotation_error_deg,
                optional(seat.measured_translation_error),
                optional(seat.measured_rotation_error_deg)
            );
        }
    }
    text
}
