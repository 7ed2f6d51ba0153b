//! The report folder of a study: `index.md` linking everything, the tables in
//! Markdown, the same figures as JSON, the per-site and per-seat CSV, and SVG
//! figures (plotters).
//!
//! | file | what |
//! |---|---|
//! | `index.md` | Table I's layout per robot (beside the paper's values on the `paper` scenario), the KS matrices, the correlations, the verification seats (Tables II–III), the failures, links to the rest |
//! | `results.json` | [`json::report_json`]: the object `framereg evaluate --json` prints |
//! | `sites.csv` | one row per robot, case, method and site: `robot,case,method,site,distance,translation_error,rotation_error_deg` |
//! | `seats.csv` | one row per verification seat and result |
//! | `error_vs_distance_R1.svg`, `rotation_vs_distance_R1.svg` | the paper's Figs 7–8: error against distance from the world origin, one series per result |
//! | `site_errors_R1.svg` | the translation error per site, one bar per result |
//! | `error_map_R1.svg` | the true error of the robot's best result over a slice of the work volume (simulated cells only) |
//!
//! Every file is written to a temporary name in the folder and renamed into
//! place, so an interrupted run leaves whole files or none.

pub mod csv;
pub mod json;
pub mod markdown;
pub mod plots;
pub mod table_one;

use std::path::{Path, PathBuf};

use super::error::EvaluationError;
use super::results::StudyResults;

/// The files a report wrote, relative to its folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFiles {
    /// The folder.
    pub folder: PathBuf,
    /// Every file written, in order (`index.md` last).
    pub files: Vec<String>,
}

impl ReportFiles {
    /// The per-site CSV's path.
    pub fn sites_csv(&self) -> PathBuf {
        self.folder.join(csv::SITES_FILE)
    }
}

/// Writes the report of `results` into `folder` (created if missing).
///
/// ```
/// use framereg_bench::evaluation::{Study, StudyConfig, report};
/// let results = Study::builtin("paper", 1, &StudyConfig::paper())?.run(&|_, _| {});
/// let folder = std::env::temp_dir().join(format!("framereg-report-doc-{}", std::process::id()));
/// let written = report::write(&results, &folder)?;
/// assert!(written.files.contains(&"index.md".to_string()));
/// assert!(std::fs::read_to_string(folder.join("sites.csv")).unwrap().starts_with("robot,case,method,site,"));
/// std::fs::remove_dir_all(&folder).unwrap();
/// # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
/// ```
///
/// # Errors
/// [`EvaluationError::Write`] naming the file that could not be written.
pub fn write(results: &StudyResults, folder: &Path) -> Result<ReportFiles, EvaluationError> {
    std::fs::create_dir_all(folder).map_err(|e| write_error(folder, &e))?;
    let mut files = Vec::new();
    let mut put = |name: String, text: String| -> Result<(), EvaluationError> {
        write_whole(&folder.join(&name), text.as_bytes())?;
        files.push(name);
        Ok(())
    };
    let sites_path = folder.join(csv::SITES_FILE);
    put(csv::SITES_FILE.to_string(), csv::sites(results))?;
    put(csv::SEATS_FILE.to_string(), csv::seats(results))?;
    let json = json::report_json(results, Some(&sites_path));
    put(
        json::RESULTS_FILE.to_string(),
        serde_json::to_string_pretty(&json).unwrap_or_default() + "\n",
    )?;
    let mut figures = Vec::new();
    for (name, svg) in plots::all(results) {
        put(name.clone(), svg)?;
        figures.push(name);
    }
    put(
        markdown::INDEX_FILE.to_string(),
        markdown::index(results, &figures),
    )?;
    Ok(ReportFiles {
        folder: folder.to_path_buf(),
        files,
    })
}

fn write_error(path: &Path, error: &std::io::Error) -> EvaluationError {
    EvaluationError::Write {
        path: path.display().to_string(),
        message: error.to_string(),
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a
/// rename, so that `path` is either the old file or the whole new one.
fn write_whole(path: &Path, bytes: &[u8]) -> Result<(), EvaluationError> {
    use std::io::Write as _;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.framereg-tmp-{}", std::process::id()));
    let result = std::fs::File::create(&temporary)
        .and_then(|mut file| {
            file.write_all(bytes)?;
            file.sync_all()
        })
        .and_then(|()| std::fs::rename(&temporary, path));
    result.map_err(|error| {
        let _ = std::fs::remove_file(&temporary);
        write_error(path, &error)
    })
}
