//! [`StudyConfig`]: which methods a study runs, by name and parameters, from a
//! TOML or JSON file.
//!
//! ```toml
//! # The paper's four cases.
//! [[method]]
//! kind = "estimator"
//! name = "three-point"
//! cases = ["short-hand", "long-hand", "cop"]
//!
//! [[method]]
//! kind = "average"            # the paper's "Average" case
//! name = "elementwise"        # any averager of framereg-fusion's registry
//! estimator = "three-point"   # how each source case is registered
//! cases = ["short-hand", "long-hand", "cop"]
//! ```
//!
//! Every entry has a `kind`:
//!
//! | kind | `name` | what it produces | `cases` |
//! |---|---|---|---|
//! | `estimator` | any estimator of the registry (`framereg methods`) | one registration per case | the cases to register (all when empty) |
//! | `average` | any averager (`elementwise`, `chordal`, `workspace`, …) | one mean of the cases' registrations, reported as case `average` (or `output-case`) | the source cases (default: `short-hand`, `long-hand`, `cop`) |
//! | `local` | `local` | k-means zones, one registration each (`zones = "4"` or `"auto"`, `mode = "nearest"`/`"blended"`) | the cases to fit (all with enough pairs when empty) |
//! | `field` | `gp` or `tps` | a global registration plus a learned error field | as `local` |
//! | `recentre` | `recentre` | the global registration re-centred at the robot's verification seats (`anchor = "position"`/`"pose"`, `mode`) | the cases whose registration is re-centred |
//!
//! `estimator` and `estimator-params` name the inner estimator of the other
//! kinds (default `three-point` for `average` and `recentre`, `kabsch` for
//! `local` and `field`). `params` are the method's own, as `framereg methods`
//! lists them; values may be strings, numbers or booleans. The case name
//! `pooled` is every registration point of the robot at once (least squares
//! over more points). A case is named as the scenario names it, with `-` for
//! `_` (`short-hand`, `long-hand`, `cop`, `seat-grid`). `label` names the
//! method in the reports (default: its name, with the inner estimator in
//! parentheses when that is not the default).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::error::EvaluationError;

/// The methods of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyConfig {
    /// The methods, in report order.
    #[serde(rename = "method", alias = "methods")]
    pub methods: Vec<MethodSpec>,
}

/// What a configured method is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum MethodKind {
    /// An estimator of the registry, on each case.
    Estimator,
    /// An averager over the registrations of several cases.
    Average,
    /// Local registrations (k-means zones).
    Local,
    /// A global registration plus an error-field model.
    Field,
    /// Seat re-centring of a registration.
    Recentre,
}

/// A parameter value as written in the file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A boolean.
    Bool(bool),
    /// A whole number.
    Integer(i64),
    /// A number.
    Number(f64),
    /// Text.
    Text(String),
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Bool(value) => write!(f, "{value}"),
            Self::Integer(value) => write!(f, "{value}"),
            Self::Number(value) => write!(f, "{value}"),
            Self::Text(value) => f.write_str(value),
        }
    }
}

/// One configured method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct MethodSpec {
    /// What it is.
    pub kind: MethodKind,
    /// Its registry name (see the module docs for each kind).
    pub name: String,
    /// Its name in the reports (default: derived from `name`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    /// Its own parameters.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub params: BTreeMap<String, ParamValue>,
    /// The inner estimator (kinds other than `estimator`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimator: Option<String>,
    /// The inner estimator's parameters.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub estimator_params: BTreeMap<String, ParamValue>,
    /// The cases it runs on (see the module docs).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cases: Vec<String>,
    /// The case name of an average's result (default `"average"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_case: Option<String>,
}

/// The paper's three registration cases, the sources of its "Average".
pub const PAPER_CASES: [&str; 3] = ["short-hand", "long-hand", "cop"];

impl MethodSpec {
    /// A method of `kind` named `name`, with defaults for everything else.
    ///
    /// ```
    /// use framereg_bench::evaluation::{MethodKind, MethodSpec};
    /// let spec = MethodSpec::new(MethodKind::Estimator, "kabsch").on_cases(&["long-hand"]);
    /// assert_eq!(spec.label(), "kabsch");
    /// ```
    pub fn new(kind: MethodKind, name: &str) -> Self {
        Self {
            kind,
            name: name.to_string(),
            label: None,
            params: BTreeMap::new(),
            estimator: None,
            estimator_params: BTreeMap::new(),
            cases: Vec::new(),
            output_case: None,
        }
    }

    /// The same method restricted to `cases`.
    #[must_use]
    pub fn on_cases(mut self, cases: &[&str]) -> Self {
        self.cases = cases.iter().map(|c| (*c).to_string()).collect();
        self
    }

    /// The same method with inner estimator `estimator`.
    #[must_use]
    pub fn with_estimator(mut self, estimator: &str) -> Self {
        self.estimator = Some(estimator.to_string());
        self
    }

    /// The same method with parameter `key = value`.
    #[must_use]
    pub fn with_param(mut self, key: &str, value: &str) -> Self {
        self.params
            .insert(key.to_string(), ParamValue::Text(value.to_string()));
        self
    }

    /// The same method under the report name `label`.
    #[must_use]
    pub fn labelled(mut self, label: &str) -> Self {
        self.label = Some(label.to_string());
        self
    }

    /// The inner estimator's name (its default for the kind when not given).
    pub fn inner_estimator(&self) -> &str {
        match (&self.estimator, self.kind) {
            (Some(name), _) => name,
            (None, MethodKind::Average | MethodKind::Recentre) => "three-point",
            (None, _) => "kabsch",
        }
    }

    /// The name in the reports.
    pub fn label(&self) -> String {
        if let Some(label) = &self.label {
            return label.clone();
        }
        let default_inner = match self.kind {
            MethodKind::Estimator => return self.name.clone(),
            MethodKind::Average | MethodKind::Recentre => "three-point",
            MethodKind::Local | MethodKind::Field => "kabsch",
        };
        match &self.estimator {
            Some(inner) if inner != default_inner => format!("{}({inner})", self.name),
            _ => self.name.clone(),
        }
    }
}

fn pairs_of(map: &BTreeMap<String, ParamValue>) -> Vec<(String, String)> {
    map.iter()
        .map(|(k, v)| (k.clone(), v.to_string()))
        .collect()
}

impl MethodSpec {
    /// The method's own parameters as `(key, value)` text.
    pub fn param_pairs(&self) -> Vec<(String, String)> {
        pairs_of(&self.params)
    }

    /// The inner estimator's parameters as `(key, value)` text.
    pub fn estimator_param_pairs(&self) -> Vec<(String, String)> {
        pairs_of(&self.estimator_params)
    }
}

impl StudyConfig {
    /// The paper's four cases: the three-point method on Short Hand, Long Hand
    /// and CoP, and the element-wise average of those three registrations.
    ///
    /// ```
    /// let config = framereg_bench::evaluation::StudyConfig::paper();
    /// assert_eq!(config.methods.len(), 2);
    /// ```
    pub fn paper() -> Self {
        Self {
            methods: vec![
                MethodSpec::new(MethodKind::Estimator, "three-point").on_cases(&PAPER_CASES),
                MethodSpec::new(MethodKind::Average, "elementwise").on_cases(&PAPER_CASES),
            ],
        }
    }

    /// What `framereg demo` runs: [`paper`](Self::paper), then the project's
    /// methods on the same data: least squares (`kabsch`) on each case and on
    /// all nine points pooled, a proper mean (`chordal`) of the three
    /// registrations beside the element-wise one, and the Long Hand
    /// registration re-centred at the six verification seats.
    ///
    /// ```
    /// let config = framereg_bench::evaluation::StudyConfig::demo();
    /// assert!(config.methods.len() > 2);
    /// ```
    pub fn demo() -> Self {
        let mut config = Self::paper();
        config.methods.extend([
            MethodSpec::new(MethodKind::Estimator, "kabsch").on_cases(&[
                "short-hand",
                "long-hand",
                "cop",
                "pooled",
            ]),
            MethodSpec::new(MethodKind::Average, "chordal").on_cases(&PAPER_CASES),
            MethodSpec::new(MethodKind::Recentre, "recentre").on_cases(&["long-hand"]),
        ]);
        config
    }

    /// Reads a configuration from TOML text (`source_name` names it in errors).
    ///
    /// ```
    /// let text = "[[method]]\nkind = \"estimator\"\nname = \"kabsch\"\n";
    /// let config = framereg_bench::evaluation::StudyConfig::from_toml(text, "methods.toml")?;
    /// assert_eq!(config.methods[0].name, "kabsch");
    /// # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
    /// ```
    ///
    /// # Errors
    /// [`EvaluationError::Config`] with the line and column of the problem.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, EvaluationError> {
        let config: Self = toml::from_str(text).map_err(|error| {
            let (line, column) = error
                .span()
                .map(|span| line_column(text, span.start))
                .map_or((None, None), |(l, c)| (Some(l), Some(c)));
            EvaluationError::Config {
                source_name: source_name.to_string(),
                line,
                column,
                message: error.message().to_string(),
            }
        })?;
        config.check(source_name)
    }

    /// Reads a configuration from JSON text (`{"method": [...]}` or
    /// `{"methods": [...]}`).
    ///
    /// ```
    /// let text = r#"{"methods": [{"kind": "average", "name": "chordal"}]}"#;
    /// let config = framereg_bench::evaluation::StudyConfig::from_json(text, "methods.json")?;
    /// assert_eq!(config.methods[0].inner_estimator(), "three-point");
    /// # Ok::<(), framereg_bench::evaluation::EvaluationError>(())
    /// ```
    ///
    /// # Errors
    /// [`EvaluationError::Config`] with serde_json's line and column.
    pub fn from_json(text: &str, source_name: &str) -> Result<Self, EvaluationError> {
        let config: Self = serde_json::from_str(text).map_err(|error| {
            // serde_json appends the position, which the fields already carry.
            let message = error.to_string();
            let suffix = format!(" at line {} column {}", error.line(), error.column());
            EvaluationError::Config {
                source_name: source_name.to_string(),
                line: Some(error.line()),
                column: Some(error.column()),
                message: message
                    .strip_suffix(&suffix)
                    .unwrap_or(&message)
                    .to_string(),
            }
        })?;
        config.check(source_name)
    }

    /// Reads a file: JSON when its name ends in `.json`, TOML otherwise.
    ///
    /// # Errors
    /// [`EvaluationError::Config`]: the file cannot be read or parsed.
    pub fn from_path(path: &std::path::Path) -> Result<Self, EvaluationError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|error| EvaluationError::Config {
            source_name: name.clone(),
            line: None,
            column: None,
            message: format!("cannot read it: {error}"),
        })?;
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            Self::from_json(&text, &name)
        } else {
            Self::from_toml(&text, &name)
        }
    }

    fn check(self, source_name: &str) -> Result<Self, EvaluationError> {
        if self.methods.is_empty() {
            return Err(EvaluationError::Config {
                source_name: source_name.to_string(),
                line: None,
                column: None,
                message: "no methods: add at least one [[method]]".to_string(),
            });
        }
        let mut labels = std::collections::BTreeSet::new();
        for spec in &self.methods {
            let label = spec.label();
            if !labels.insert(label.clone()) {
                return Err(EvaluationError::Config {
                    source_name: source_name.to_string(),
                    line: None,
                    column: None,
                    message: format!(
                        "two methods are labelled {label:?}: give one of them a `label`"
                    ),
                });
            }
        }
        Ok(self)
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_errors_say_where() {
        let text = "[[method]]\nkind = \"estimator\"\nname = 3\n";
        match StudyConfig::from_toml(text, "m.toml").unwrap_err() {
            EvaluationError::Config { line, column, .. } => {
                assert_eq!(line, Some(3));
                assert!(column.is_some());
            }
            other => panic!("{other}"),
        }
        let unknown = "[[method]]\nkind = \"estimator\"\nname = \"kabsch\"\ncolour = 1\n";
        let message = StudyConfig::from_toml(unknown, "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("colour") && message.contains("line 4"),
            "{message}"
        );
    }

    /// Issue 17: unknown keys are refused, in a method and at the top level,
    /// in JSON as in TOML, naming the key with its line and column.
    #[test]
    fn unknown_keys_are_refused_naming_the_key_and_where() {
        let json = "{\"method\": [\n  {\"kind\": \"estimator\", \"name\": \"kabsch\",\n   \"colour\": 1}\n]}";
        match StudyConfig::from_json(json, "m.json").unwrap_err() {
            EvaluationError::Config {
                line,
                column,
                message,
                ..
            } => {
                assert_eq!(line, Some(3));
                // The end of the key: three spaces, then `"colour"`.
                assert_eq!(column, Some(11));
                assert!(message.contains("unknown field `colour`"), "{message}");
            }
            other => panic!("{other}"),
        }
        let top = "{\"method\": [{\"kind\": \"estimator\", \"name\": \"kabsch\"}],\n \"seed\": 3}";
        let message = StudyConfig::from_json(top, "m.json")
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("seed") && message.contains("line 2"),
            "{message}"
        );
        let toml_top = "seed = 3\n[[method]]\nkind = \"estimator\"\nname = \"kabsch\"\n";
        let message = StudyConfig::from_toml(toml_top, "m.toml")
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("seed") && message.contains("line 1"),
            "{message}"
        );
    }

    #[test]
    fn duplicate_labels_and_empty_configs_are_refused() {
        let twice = r#"{"method": [{"kind": "estimator", "name": "kabsch"}, {"kind": "estimator", "name": "kabsch"}]}"#;
        assert!(StudyConfig::from_json(twice, "x").is_err());
        assert!(StudyConfig::from_json(r#"{"method": []}"#, "x").is_err());
    }

    #[test]
    fn toml_and_json_give_the_same_config() {
        let toml_text = "[[method]]\nkind = \"local\"\nname = \"local\"\nestimator = \"umeyama\"\nparams = { zones = 4, mode = \"blended\" }\ncases = [\"seat-grid\"]\n";
        let json_text = r#"{"methods": [{"kind": "local", "name": "local", "estimator": "umeyama", "params": {"zones": 4, "mode": "blended"}, "cases": ["seat-grid"]}]}"#;
        let a = StudyConfig::from_toml(toml_text, "a").unwrap();
        let b = StudyConfig::from_json(json_text, "b").unwrap();
        assert_eq!(a, b);
        assert_eq!(a.methods[0].label(), "local(umeyama)");
        assert_eq!(
            a.methods[0].param_pairs()[1],
            ("zones".to_string(), "4".to_string())
        );
    }
}
