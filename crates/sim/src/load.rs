//! Reading a [`Scenario`] back from the files [`files::render`](crate::files::render)
//! writes (a `datasets/NAME` folder, or one a user wrote in the same layout).
//!
//! Columns are found by their header names, in any order; extra columns are
//! ignored. Poses are `x, y, z` and `roll, pitch, yaw` in degrees (framereg's
//! `xyzrpy` convention), as [`files`](crate::files) documents. Because the files
//! hold a nanometre's worth of decimals, a scenario read back agrees with the
//! generated one to that rounding, not bit for bit.
//!
//! ```
//! let scenario = framereg_sim::paper::scenario(framereg_sim::paper::DEFAULT_SEED)?;
//! let folder = std::env::temp_dir().join(format!("framereg-load-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&folder).unwrap();
//! for (name, text) in framereg_sim::files::render(&scenario) {
//!     std::fs::write(folder.join(name), text).unwrap();
//! }
//! let back = framereg_sim::load::load_dir(&folder)?;
//! assert_eq!((back.name.as_str(), back.cases.len(), back.sites.len()), ("paper", 6, 64));
//! std::fs::remove_dir_all(&folder).unwrap();
//! # Ok::<(), framereg_sim::SimError>(())
//! ```

use std::collections::HashMap;
use std::path::Path;

use serde_json::Value;

use framereg_core::pose::{Pose, PoseConvention};
use framereg_core::{Isometry3, Point3};

use crate::error::SimError;
use crate::scenario::{
    LabelledPair, RegistrationCase, RobotRecord, Scenario, SiteRecord, VerificationRecord,
};
use crate::true_robot::ErrorBudget;

/// Reads the scenario in `folder` (`pairs.csv`, `sites.csv`,
/// `verification.csv`, `truth.json`, `metadata.json`).
///
/// # Errors
/// [`SimError::DataSet`] naming the file, the line and what is wrong: a missing
/// file or column, a field that is not a finite number, a robot of the CSV files
/// that `truth.json` does not know.
pub fn load_dir(folder: &Path) -> Result<Scenario, SimError> {
    let read = |name: &str| {
        let path = folder.join(name);
        std::fs::read_to_string(&path).map_err(|error| SimError::DataSet {
            file: path.display().to_string(),
            line: 0,
            message: format!("cannot read it: {error}"),
        })
    };
    let file = |name: &str| folder.join(name).display().to_string();
    let metadata = json(&read("metadata.json")?, &file("metadata.json"))?;
    let truth = json(&read("truth.json")?, &file("truth.json"))?;
    let unit = text_field(&metadata, "unit", &file("metadata.json"))?;
    let robots = robots(&truth, &file("truth.json"))?;

    let mut cases: Vec<RegistrationCase> = Vec::new();
    let pairs_file = file("pairs.csv");
    for row in Table::parse(&read("pairs.csv")?, &pairs_file)?.rows() {
        let robot = row.text("robot")?;
        let case = row.text("case")?;
        let pair = LabelledPair {
            label: row.text("label")?.to_string(),
            source: row.point("source")?,
            target: row.point("target")?,
        };
        known_robot(&robots, robot, &pairs_file, row.line)?;
        match cases
            .iter_mut()
            .find(|c| c.robot == robot && c.case == case)
        {
            Some(existing) => existing.pairs.push(pair),
            None => cases.push(RegistrationCase {
                robot: robot.to_string(),
                case: case.to_string(),
                acquisition: row.text("acquisition")?.to_string(),
                pairs: vec![pair],
            }),
        }
    }

    let sites_file = file("sites.csv");
    let mut sites = Vec::new();
    for row in Table::parse(&read("sites.csv")?, &sites_file)?.rows() {
        let robot = row.text("robot")?;
        known_robot(&robots, robot, &sites_file, row.line)?;
        sites.push(SiteRecord {
            robot: robot.to_string(),
            index: row.index("index")?,
            target_in_world: row.pose("target")?,
            commanded_in_robot: row.pose("commanded")?,
            true_in_world: row.pose("true")?,
            measured_in_world: row.pose("measured")?,
        });
    }

    let verification_file = file("verification.csv");
    let mut verification = Vec::new();
    for row in Table::parse(&read("verification.csv")?, &verification_file)?.rows() {
        let robot = row.text("robot")?;
        known_robot(&robots, robot, &verification_file, row.line)?;
        verification.push(VerificationRecord {
            robot: robot.to_string(),
            index: row.index("index")?,
            nominal_in_world: row.pose("nominal")?,
            reported_in_robot: row.pose("reported")?,
        });
    }

    let known_keys = [
        "name",
        "description",
        "seed",
        "unit",
        "angles",
        "frames",
        "files",
        "regenerate",
    ];
    let extra_metadata = metadata
        .as_object()
        .map(|entries| {
            entries
                .iter()
                .filter(|(key, _)| !known_keys.contains(&key.as_str()))
                .map(|(key, value)| (key.clone(), value.clone()))
                .collect()
        })
        .unwrap_or_default();
    Ok(Scenario {
        name: text_field(&metadata, "name", &file("metadata.json"))?,
        description: metadata["description"].as_str().unwrap_or("").to_string(),
        seed: metadata["seed"].as_u64().unwrap_or(0),
        unit,
        robots,
        cases,
        sites,
        verification,
        extra_metadata,
    })
}

fn json(text: &str, file: &str) -> Result<Value, SimError> {
    serde_json::from_str(text).map_err(|error| SimError::DataSet {
        file: file.to_string(),
        line: error.line(),
        message: error.to_string(),
    })
}

fn text_field(value: &Value, key: &str, file: &str) -> Result<String, SimError> {
    value[key]
        .as_str()
        .map(str::to_string)
        .ok_or_else(|| SimError::DataSet {
            file: file.to_string(),
            line: 0,
            message: format!("no string field {key:?}"),
        })
}

fn robots(truth: &Value, file: &str) -> Result<Vec<RobotRecord>, SimError> {
    let bad = |message: String| SimError::DataSet {
        file: file.to_string(),
        line: 0,
        message,
    };
    let list = truth["robots"]
        .as_array()
        .ok_or_else(|| bad("no array \"robots\"".to_string()))?;
    list.iter()
        .enumerate()
        .map(|(k, robot)| {
            let id = robot["id"]
                .as_str()
                .ok_or_else(|| bad(format!("robot {k} has no \"id\"")))?;
            let matrix: Vec<f64> = robot["world_from_robot"]["matrix_row_major"]
                .as_array()
                .map(|values| values.iter().filter_map(Value::as_f64).collect())
                .unwrap_or_default();
            if matrix.len() != 16 {
                return Err(bad(format!(
                    "robot {id}: world_from_robot.matrix_row_major must hold 16 numbers"
                )));
            }
            let world_from_robot = *Pose::from_values(PoseConvention::Matrix, &matrix)
                .map_err(|e| bad(format!("robot {id}: world_from_robot: {e}")))?
                .as_isometry();
            let budget: ErrorBudget = serde_json::from_value(robot["budget"].clone())
                .map_err(|e| bad(format!("robot {id}: budget: {e}")))?;
            Ok(RobotRecord {
                id: id.to_string(),
                model: robot["model"].as_str().unwrap_or("").to_string(),
                world_from_robot,
                budget,
            })
        })
        .collect()
}

fn known_robot(
    robots: &[RobotRecord],
    robot: &str,
    file: &str,
    line: usize,
) -> Result<(), SimError> {
    if robots.iter().any(|r| r.id == robot) {
        Ok(())
    } else {
        Err(SimError::DataSet {
            file: file.to_string(),
            line,
            message: format!("robot {robot:?} is not in truth.json"),
        })
    }
}

/// A CSV table with a header row, columns found by name.
struct Table<'a> {
    file: &'a str,
    columns: HashMap<&'a str, usize>,
    lines: Vec<(usize, Vec<&'a str>)>,
}

struct Row<'t, 'a> {
    table: &'t Table<'a>,
    line: usize,
    fields: &'t [&'a str],
}

impl<'a> Table<'a> {
    fn parse(text: &'a str, file: &'a str) -> Result<Self, SimError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, line)| (i + 1, line.trim_end_matches('\r')))
            .filter(|(_, line)| !line.trim().is_empty() && !line.starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| SimError::DataSet {
            file: file.to_string(),
            line: 0,
            message: "the file is empty (no header row)".to_string(),
        })?;
        let columns = header
            .split(',')
            .enumerate()
            .map(|(i, name)| (name.trim(), i))
            .collect();
        let lines = lines
            .map(|(number, line)| (number, line.split(',').map(str::trim).collect()))
            .collect();
        Ok(Self {
            file,
            columns,
            lines,
        })
    }

    fn rows(&self) -> impl Iterator<Item = Row<'_, 'a>> {
        self.lines.iter().map(move |(line, fields)| Row {
            table: self,
            line: *line,
            fields,
        })
    }
}

impl<'a> Row<'_, 'a> {
    fn error(&self, message: String) -> SimError {
        SimError::DataSet {
            file: self.table.file.to_string(),
            line: self.line,
            message,
        }
    }

    fn text(&self, column: &str) -> Result<&'a str, SimError> {
        let index = *self
            .table
            .columns
            .get(column)
            .ok_or_else(|| self.error(format!("the header has no column {column:?}")))?;
        self.fields
            .get(index)
            .copied()
            .ok_or_else(|| self.error(format!("the row has no field for column {column:?}")))
    }

    fn number(&self, column: &str) -> Result<f64, SimError> {
        let field = self.text(column)?;
        match field.parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(value),
            _ => Err(self.error(format!(
                "column {column:?}: {:?} is not a finite number",
                field.chars().take(40).collect::<String>()
            ))),
        }
    }

    fn index(&self, column: &str) -> Result<usize, SimError> {
        let field = self.text(column)?;
        field.parse::<usize>().map_err(|_| {
            self.error(format!(
                "column {column:?}: {:?} is not a whole number",
                field.chars().take(40).collect::<String>()
            ))
        })
    }

    fn point(&self, prefix: &str) -> Result<Point3, SimError> {
        Ok(Point3::new(
            self.number(&format!("{prefix}_x"))?,
            self.number(&format!("{prefix}_y"))?,
            self.number(&format!("{prefix}_z"))?,
        ))
    }

    fn pose(&self, prefix: &str) -> Result<Isometry3, SimError> {
        let values = ["x", "y", "z", "roll", "pitch", "yaw"]
            .iter()
            .map(|c| self.number(&format!("{prefix}_{c}")))
            .collect::<Result<Vec<f64>, SimError>>()?;
        Pose::from_values(PoseConvention::Xyzrpy, &values)
            .map(|pose| *pose.as_isometry())
            .map_err(|e| self.error(format!("{prefix} pose: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(scenario: &Scenario, tag: &str) -> std::path::PathBuf {
        let folder =
            std::env::temp_dir().join(format!("framereg-load-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        for (name, text) in crate::files::render(scenario) {
            std::fs::write(folder.join(name), text).unwrap();
        }
        folder
    }

    #[test]
    fn a_rendered_scenario_reads_back_to_the_files_rounding() {
        let scenario = crate::paper::scenario(crate::paper::DEFAULT_SEED).unwrap();
        let folder = write(&scenario, "roundtrip");
        let back = load_dir(&folder).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
        assert_eq!(back.name, scenario.name);
        assert_eq!(back.unit, scenario.unit);
        assert_eq!(back.cases.len(), scenario.cases.len());
        for (a, b) in back.cases.iter().zip(&scenario.cases) {
            assert_eq!(
                (&a.robot, &a.case, a.pairs.len()),
                (&b.robot, &b.case, b.pairs.len())
            );
            for (p, q) in a.pairs.iter().zip(&b.pairs) {
                assert!((p.source - q.source).norm() < 2e-6);
                assert!((p.target - q.target).norm() < 2e-6);
            }
        }
        for (a, b) in back.sites.iter().zip(&scenario.sites) {
            let gap = a.commanded_in_robot.inverse() * b.commanded_in_robot;
            assert!(gap.translation.vector.norm() < 1e-4, "{gap}");
            assert!(gap.rotation.angle() < 1e-7);
        }
        for (a, b) in back.robots.iter().zip(&scenario.robots) {
            let gap = a.world_from_robot.inverse() * b.world_from_robot;
            assert!(gap.translation.vector.norm() < 1e-5 && gap.rotation.angle() < 1e-6);
            assert_eq!(a.budget, b.budget);
        }
        assert_eq!(back.verification.len(), scenario.verification.len());
    }

    #[test]
    fn columns_are_found_by_name_and_a_bad_field_is_named_by_line() {
        let scenario = crate::paper::scenario(crate::paper::DEFAULT_SEED).unwrap();
        let folder = write(&scenario, "columns");
        // Swap two columns of pairs.csv: read by name, the same scenario.
        let pairs = std::fs::read_to_string(folder.join("pairs.csv")).unwrap();
        let swapped: String = pairs
            .lines()
            .map(|line| {
                let mut fields: Vec<&str> = line.split(',').collect();
                fields.swap(4, 7);
                fields.join(",") + "\n"
            })
            .collect();
        std::fs::write(folder.join("pairs.csv"), &swapped).unwrap();
        let back = load_dir(&folder).unwrap();
        assert!((back.cases[0].pairs[0].source - scenario.cases[0].pairs[0].source).norm() < 2e-6);
        // A non-number on line 3 is named.
        let broken = swapped.replacen("seat_2,", "seat_2,oops", 1);
        std::fs::write(folder.join("pairs.csv"), broken).unwrap();
        let error = load_dir(&folder).unwrap_err();
        std::fs::remove_dir_all(&folder).unwrap();
        match error {
            SimError::DataSet { line, message, .. } => {
                assert_eq!(line, 3, "{message}");
                assert!(message.contains("not a finite number"), "{message}");
            }
            other => panic!("{other}"),
        }
    }
}
