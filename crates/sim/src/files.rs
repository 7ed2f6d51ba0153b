//! A [`Scenario`] as plain files: CSV for the pairs, sites and verification
//! seats, JSON for the truth and the metadata (the layout of `datasets/`).
//!
//! | file | one row per | columns |
//! |---|---|---|
//! | `pairs.csv` | registration point | `robot,case,acquisition,label,source_x,source_y,source_z,target_x,target_y,target_z` |
//! | `sites.csv` | evaluation site and robot | `robot,index,distance`, then `x,y,z,roll,pitch,yaw` for each of `target`, `commanded`, `true`, `measured` |
//! | `verification.csv` | verification seat and robot | `robot,index`, then `x,y,z,roll,pitch,yaw` for `nominal` and `reported` |
//! | `truth.json` | — | each robot's `world_from_robot` (x, y, z, roll, pitch, yaw and the row-major 4×4 matrix) and error budget |
//! | `metadata.json` | — | name, description, seed, unit, frames, the files, the command that regenerates them |
//!
//! Poses are `x, y, z` in the scenario's unit and `roll, pitch, yaw` in
//! degrees, fixed X-Y-Z (`R = Rz(yaw) Ry(pitch) Rx(roll)`, framereg's
//! `xyzrpy` convention). `source`, `commanded` and `reported` are in the robot
//! base frame; `target`, `true`, `measured` and `nominal` in the world frame.
//! Numbers are written to a nanometre ([`decimals_for`]: six decimals in mm,
//! nine in m), so the files are the same bytes on every platform even where
//! the last bit of a sine differs.

use std::fmt::Write as _;

use serde_json::{Value, json};

use framereg_core::pose::{Pose, PoseConvention};
use framereg_core::{Isometry3, Point3};

use crate::scenario::Scenario;

/// Decimals written for every number of a millimetre scenario.
pub const DECIMALS: usize = 6;
/// Decimals written for every number of a metre scenario (the same nanometre).
pub const DECIMALS_IN_METRES: usize = 9;

/// The decimals written for a scenario in `unit`: a nanometre either way.
///
/// ```
/// assert_eq!(framereg_sim::files::decimals_for("mm"), 6);
/// assert_eq!(framereg_sim::files::decimals_for("m"), 9);
/// ```
pub fn decimals_for(unit: &str) -> usize {
    if unit == "m" {
        DECIMALS_IN_METRES
    } else {
        DECIMALS
    }
}

/// The names of the files [`render`] produces, in order.
pub const FILE_NAMES: [&str; 5] = [
    "pairs.csv",
    "sites.csv",
    "verification.csv",
    "truth.json",
    "metadata.json",
];

fn number(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    // −0.000000 and 0.000000 are the same number: write one of them.
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

fn rounded(value: f64, decimals: usize) -> Value {
    // Round through the same text the CSV holds.
    json!(number(value, decimals).parse::<f64>().unwrap_or(0.0))
}

fn pose_values(pose: &Isometry3) -> Vec<f64> {
    Pose::from_isometry(*pose).to_values(PoseConvention::Xyzrpy)
}

fn push_point(line: &mut String, point: &Point3, decimals: usize) {
    for c in point.iter() {
        let _ = write!(line, ",{}", number(*c, decimals));
    }
}

fn push_pose(line: &mut String, pose: &Isometry3, decimals: usize) {
    for v in pose_values(pose) {
        let _ = write!(line, ",{}", number(v, decimals));
    }
}

fn pose_header(prefix: &str) -> String {
    ["x", "y", "z", "roll", "pitch", "yaw"]
        .iter()
        .map(|c| format!(",{prefix}_{c}"))
        .collect()
}

fn pose_json(pose: &Isometry3, d: usize) -> Value {
    let v = pose_values(pose);
    let m = pose.to_homogeneous();
    let matrix: Vec<Value> = (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .map(|(r, c)| rounded(m[(r, c)], d))
        .collect();
    json!({
        "x": rounded(v[0], d), "y": rounded(v[1], d), "z": rounded(v[2], d),
        "roll_deg": rounded(v[3], d), "pitch_deg": rounded(v[4], d), "yaw_deg": rounded(v[5], d),
        "matrix_row_major": matrix,
    })
}

/// The scenario's files: `(file name, contents)` in [`FILE_NAMES`] order.
///
/// ```
/// let scenario = framereg_sim::paper::scenario(1)?;
/// let files = framereg_sim::files::render(&scenario);
/// assert_eq!(files[0].0, "pairs.csv");
/// assert!(files[0].1.starts_with("robot,case,acquisition,label,source_x"));
/// # Ok::<(), framereg_sim::SimError>(())
/// ```
pub fn render(scenario: &Scenario) -> Vec<(&'static str, String)> {
    let d = decimals_for(&scenario.unit);
    let mut pairs = String::from(
        "robot,case,acquisition,label,source_x,source_y,source_z,target_x,target_y,target_z\n",
    );
    for case in &scenario.cases {
        for pair in &case.pairs {
            let mut line = format!(
                "{},{},{},{}",
                case.robot, case.case, case.acquisition, pair.label
            );
            push_point(&mut line, &pair.source, d);
            push_point(&mut line, &pair.target, d);
            pairs.push_str(&line);
            pairs.push('\n');
        }
    }

    let mut sites = format!(
        "robot,index,distance{}{}{}{}\n",
        pose_header("target"),
        pose_header("commanded"),
        pose_header("true"),
        pose_header("measured")
    );
    for site in &scenario.sites {
        let mut line = format!(
            "{},{},{}",
            site.robot,
            site.index,
            number(site.target_in_world.translation.vector.norm(), d)
        );
        for pose in [
            &site.target_in_world,
            &site.commanded_in_robot,
            &site.true_in_world,
            &site.measured_in_world,
        ] {
            push_pose(&mut line, pose, d);
        }
        sites.push_str(&line);
        sites.push('\n');
    }

    let mut verification = format!(
        "robot,index{}{}\n",
        pose_header("nominal"),
        pose_header("reported")
    );
    for seat in &scenario.verification {
        let mut line = format!("{},{}", seat.robot, seat.index);
        push_pose(&mut line, &seat.nominal_in_world, d);
        push_pose(&mut line, &seat.reported_in_robot, d);
        verification.push_str(&line);
        verification.push('\n');
    }

    let truth = json!({
        "unit": scenario.unit,
        "robots": scenario.robots.iter().map(|r| json!({
            "id": r.id,
            "model": r.model,
            "world_from_robot": pose_json(&r.world_from_robot, d),
            "budget": {
                "link_std_mm": r.budget.link_std_mm,
                "twist_std_deg": r.budget.twist_std_deg,
                "joint_zero_std_deg": r.budget.joint_zero_std_deg,
                "stiffness_nm_per_rad": r.budget.stiffness_nm_per_rad,
                "payload_kg": r.budget.payload_kg,
                "encoder_bits": r.budget.encoder_bits,
                "repeatability_mm": r.budget.repeatability_mm,
            },
        })).collect::<Vec<_>>(),
    });

    let mut metadata = json!({
        "name": scenario.name,
        "description": scenario.description,
        "seed": scenario.seed,
        "unit": scenario.unit,
        "angles": "degrees, roll-pitch-yaw fixed X-Y-Z: R = Rz(yaw) Ry(pitch) Rx(roll)",
        "frames": {
            "robot": "each robot's base frame R: source, commanded, reported",
            "world": "the world frame N: target, true, measured, nominal",
        },
        "files": FILE_NAMES,
        "regenerate": format!(
            "framereg simulate --scenario {} --seed {} -o datasets/{}",
            scenario.name, scenario.seed, scenario.name
        ),
    });

    if let Value::Object(entries) = &mut metadata {
        for (key, value) in &scenario.extra_metadata {
            entries.insert(key.clone(), value.clone());
        }
    }

    let pretty = |value: &Value| {
        let mut text = serde_json::to_string_pretty(value).unwrap_or_default();
        text.push('\n');
        text
    };
    vec![
        ("pairs.csv", pairs),
        ("sites.csv", sites),
        ("verification.csv", verification),
        ("truth.json", pretty(&truth)),
        ("metadata.json", pretty(&metadata)),
    ]
}
